"""fuzzylite conformance: every ``.fll``/``.fld`` pair the installed pyfuzzylite ships.

pyfuzzylite (GPL-3, a test-only dependency) is found through importlib; its
files are read where they are installed, never copied.  Each ``.fld`` holds
fuzzylite's own outputs over a grid of inputs.  fdd must reproduce them —
the compiled kernel on every row, the reference interpreter on a sample of
rows — to 1e-6 relative (plus half a unit of the 9th decimal the file
prints), NaN where fuzzylite gives NaN; and ``.fll -> YAML -> .fll`` must
give the same numbers bit for bit.

The ``.fld`` prints inputs to 9 decimals, but fuzzylite computed the outputs
on its exact grid (``lo + i (hi - lo) / (k - 1)`` per input); the test
restores that grid, without which a steep point of ``tank2`` moves by 1.5e-6.
One pair cannot match from the files as shipped: ``terms/discrete.fll``
prints its Discrete points to 3 decimals, while its ``.fld`` was computed
from the unrounded points (pyfuzzylite 8 itself misses it the same way).
For that pair the test requires agreement with pyfuzzylite 8 evaluating the
same ``.fll`` (to 1e-9) and with the ``.fld`` to 2e-4 relative (the largest
deviation is 1.5e-4 relative, 7.6e-5 absolute).
"""
from __future__ import annotations

import importlib.util
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from oracles import MISSING

from fddcli.compile.check import check_fuzzy, load_fuzzy
from fddcli.fl.program import compile_fl
from fddcli.fl.reference import FlReference
from fddcli.rules.fll import write_fll
from fddcli.spec.document import load_text
from fddcli.spec.dump import dump_fuzzy

_SPEC = importlib.util.find_spec("fuzzylite")
EXAMPLES = Path(_SPEC.origin).parent / "examples" if _SPEC and _SPEC.origin else None
PAIRS = sorted(p.relative_to(EXAMPLES).as_posix() for p in EXAMPLES.rglob("*.fll")) if EXAMPLES else []
#: pairs whose .fld cannot be reproduced from the shipped .fll (see the module docstring)
ROUNDED_FLL = {"terms/discrete.fll"}

pytestmark = pytest.mark.skipif(not PAIRS, reason=MISSING.get("pyfuzzylite", "pyfuzzylite ships no examples"))


def _fld(path: Path) -> tuple[list[str], np.ndarray]:
    lines = path.read_text().splitlines()
    return lines[0].split(), np.array([[float(v) for v in ln.split()] for ln in lines[1:] if ln.strip()])


def _exact_grid(X: np.ndarray, system) -> np.ndarray:
    """The inputs as fuzzylite generated them: each column snapped to its regular grid over the range."""
    X = X.copy()
    for j, var in enumerate(system.inputs):
        lo, hi = var.range
        k = np.unique(X[:, j]).size
        if k < 2 or hi <= lo:
            continue
        grid = lo + np.arange(k) * ((hi - lo) / (k - 1))
        idx = np.clip(np.rint((X[:, j] - lo) / (hi - lo) * (k - 1)).astype(int), 0, k - 1)
        if np.all(np.abs(grid[idx] - X[:, j]) <= 6e-10):
            X[:, j] = grid[idx]
    return X


def _close(got: np.ndarray, want: np.ndarray, rtol: float = 1e-6) -> np.ndarray:
    same = (got == want) | (np.isnan(got) & np.isnan(want))
    return same | (np.abs(got - want) <= rtol * np.abs(want) + 5e-10)


def _load(rel: str):
    loaded = load_fuzzy(str(EXAMPLES / rel))
    checked = next(iter(check_fuzzy(loaded).values()))
    return loaded, checked


def _pyfuzzylite(rel: str, X: np.ndarray) -> np.ndarray:
    import fuzzylite as fl

    engine = fl.FllImporter().from_file(EXAMPLES / rel)
    for j, var in enumerate(engine.input_variables):
        var.value = X[:, j]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        engine.process()
    return np.column_stack([np.broadcast_to(np.asarray(v.value, dtype=float), X.shape[:1])
                            for v in engine.output_variables])


def test_pyfuzzylite_ships_the_61_examples():
    assert len(PAIRS) == 61 and all((EXAMPLES / p).with_suffix(".fld").is_file() for p in PAIRS)


@pytest.mark.parametrize("rel", PAIRS)
def test_kernel_matches_fuzzylite(rel):
    loaded, checked = _load(rel)
    program = compile_fl(checked, loaded.smap.span)
    names, data = _fld((EXAMPLES / rel).with_suffix(".fld"))
    n_in = len(program.input_names)
    assert names == list(program.input_names + program.output_names)
    X, Y = _exact_grid(data[:, :n_in], checked.system), data[:, n_in:]
    Z = program.evaluate(X)
    if rel in ROUNDED_FLL:
        np.testing.assert_allclose(Z, _pyfuzzylite(rel, X), rtol=1e-9, atol=1e-12)
        assert _close(Z, Y, rtol=2e-4).all()
        assert not _close(Z, Y).all(), f"{rel} now matches its .fld: remove it from ROUNDED_FLL"
        return
    bad = ~_close(Z, Y)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        pytest.fail(f"{rel}: {bad.sum()} values differ; row {r} inputs {X[r]}: fuzzylite {Y[r, c]!r}, "
                    f"fdd {Z[r, c]!r}")


@pytest.mark.parametrize("rel", PAIRS)
def test_reference_interpreter_matches_fuzzylite(rel):
    """The reference on every 64th row (its state seeded with the .fld's previous row)."""
    _, checked = _load(rel)
    names, data = _fld((EXAMPLES / rel).with_suffix(".fld"))
    n_in = len(checked.system.inputs)
    X, Y = _exact_grid(data[:, :n_in], checked.system), data[:, n_in:]
    ref = FlReference(checked)
    rtol = 2e-4 if rel in ROUNDED_FLL else 1e-6
    for row in sorted({0, 1, *range(5, len(X), 64)}):
        if row > 0:
            ref.values.update({v.name: float(y) for v, y in zip(checked.system.outputs, Y[row - 1])})
        got = np.array(ref.process(X[row]))
        assert _close(got, Y[row], rtol).all(), f"{rel} row {row}: fuzzylite {Y[row]}, reference {got}"


@pytest.mark.parametrize("rel", PAIRS)
def test_fll_yaml_fll_round_trip_keeps_the_numbers(rel, tmp_path):
    loaded, checked = _load(rel)
    yaml_text = dump_fuzzy(loaded.model)
    again = load_text(yaml_text, "r.yaml", ("fuzzy",))
    checked_yaml = next(iter(check_fuzzy(again).values()))
    fll = tmp_path / "r.fll"
    fll.write_text(write_fll(checked_yaml.name, checked_yaml.system, ()))
    _, checked_fll = _load_path(fll)
    assert checked_fll.system == checked.system
    _, data = _fld((EXAMPLES / rel).with_suffix(".fld"))
    X = data[::4, :len(checked.system.inputs)]
    first = compile_fl(checked).evaluate(X)
    for other in (checked_yaml, checked_fll):
        np.testing.assert_array_equal(compile_fl(other).evaluate(X), first)


def _load_path(path: Path):
    loaded = load_fuzzy(str(path))
    return loaded, next(iter(check_fuzzy(loaded).values()))


def test_the_exact_grid_is_what_fuzzylite_evaluated():
    """tank2's steep row: the printed inputs miss fuzzylite's output by 1.5e-6, the grid hits it."""
    rel = "mamdani/matlab/tank2.fll"
    loaded, checked = _load(rel)
    _, data = _fld((EXAMPLES / rel).with_suffix(".fld"))
    program = compile_fl(checked)
    row = data[528:529]
    printed = program.evaluate(row[:, :2])[0, 0]
    exact = program.evaluate(_exact_grid(data[:, :2], checked.system)[528:529])[0, 0]
    assert math.isclose(exact, row[0, 2], rel_tol=1e-7) and not math.isclose(printed, row[0, 2], rel_tol=1e-6)
