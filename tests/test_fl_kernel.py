"""The fuzzylite kernel's shortcuts give fuzzylite's numbers: against the reference interpreter and pyfuzzylite.

The kernel (:mod:`fddcli.fl.kernel`) fuzzifies each input term once per row,
samples output terms once, sweeps a Maximum aggregate term by term with the
MATLAB kernel's ``imply_max``, stops a conjunction chain at its first 0 and
leaves out the General rules whose first proposition is 0.  Each shortcut is
exact under conditions the kernel checks (memberships in [0, 1], finite
weights, unhedged first propositions, hedges that keep 0 at 0, outputs no
proposition reads); these tests build engines on both sides of every
condition and require the kernel to agree with the slow, obvious reference
interpreter (which takes none of the shortcuts) to 1e-12 and with
pyfuzzylite 8 (the test-only oracle) to 1e-9, row by row, NaN for NaN.
They also check that the shortcuts are taken where they should be, so the
comparison is not between two copies of the general path.
"""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from fddcli.compile.check import check_fuzzy, load_fuzzy
from fddcli.fl.program import compile_fl
from fddcli.fl.reference import FlReference
from fddcli.rules.fll import read_fll, write_fll
from fddcli.spec.document import load_tree


def _checked(text: str):
    return next(iter(check_fuzzy(load_tree(*read_fll(text, "k.fll"), ("fuzzy",), text)).values()))


def _pyfuzzylite(text: str, X: np.ndarray) -> np.ndarray | None:
    """pyfuzzylite's outputs: one ``process()`` of arrays (these engines keep no state between rows), or row by
    row where an activation method other than General needs scalars."""
    try:
        import fuzzylite as fl
    except ImportError:
        return None
    engine = fl.FllImporter().from_string(text)
    general = all(ln.split()[1] == "General" for ln in text.splitlines() if ln.strip().startswith("activation:"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rows = []
        for batch in ([X] if general else [x[None, :] for x in X]):
            for var, column in zip(engine.input_variables, batch.T):
                var.value = column.copy() if general else float(column[0])
            engine.process()
            rows.append(np.column_stack([np.broadcast_to(np.asarray(v.value, dtype=float), batch.shape[:1])
                                         for v in engine.output_variables]))
    return np.vstack(rows)


def _agree(text: str, X: np.ndarray, n_ref: int | None = None):
    """Kernel outputs for ``X``, checked against the reference interpreter (the first ``n_ref`` rows: it is slow)
    and pyfuzzylite (every row)."""
    checked = _checked(text)
    program = compile_fl(checked)
    got = program.evaluate(X)
    ref = FlReference(checked)
    want = np.array([ref.process(x) for x in X[:n_ref]])
    np.testing.assert_allclose(got[:n_ref], want, rtol=1e-12, atol=1e-12)
    oracle = _pyfuzzylite(text, X)
    if oracle is not None:
        np.testing.assert_allclose(got, oracle, rtol=1e-9, atol=1e-12)
    return program


# ---------------------------------------------------------------- the bench's rule base
def test_bearing_fdes_as_fll_takes_every_shortcut_and_matches(tmp_path):
    spec = load_fuzzy(str(Path(__file__).resolve().parent.parent / "specs" / "motor_bearing.yaml"))
    fdes = check_fuzzy(spec)["fdes"]
    path = tmp_path / "bearing.fll"
    path.write_text(write_fll("bearing", fdes.system, fdes.rules))
    text = path.read_text()
    rng = np.random.default_rng(3)
    X = rng.uniform(-0.05, 1.05, (300, 4))
    X[::7, 2] = np.nan  # rows where a membership is NaN: the general path
    program = _agree(text, X, n_ref=50)
    ir = program.ir
    xs, curves, lo, hi, out_fast, skip_ptr, skip_rules, rest_ptr, rest_rules = ir.derived
    assert out_fast.tolist() == [1, 1]  # Maximum, Minimum, triangles: swept term by term
    assert ir.rule_chain.all() and skip_ptr[-1] == ir.n_rules and rest_ptr[-1] == 0  # every rule indexed
    # the .fll path and the YAML-with-semantics path are one engine
    assert np.array_equal(program.evaluate(X), compile_fl(next(iter(check_fuzzy(load_fuzzy(str(path))).values())))
                          .evaluate(X), equal_nan=True)


# ---------------------------------------------------------------- random Mamdani engines
_IN_TERMS = ("Triangle {a} {b} {c}", "Trapezoid {a} {b} {c} {d}", "Gaussian {b} {w}", "Ramp {a} {c}",
             "Bell {b} {w} 2.000")
_OUT_TERMS = ("Triangle {a} {b} {c}", "Gaussian {b} {w}", "Ramp {c} {a}", "Trapezoid {a} {b} {c} {d}")


def _term(rng, forms, name: str, height: bool) -> str:
    a, b, c, d = np.sort(rng.uniform(-0.2, 1.2, 4)).round(3)
    form = forms[rng.integers(len(forms))]
    h = f" {rng.choice([0.8, 1.5]):.3f}" if height and rng.random() < 0.3 else ""
    return f"  term: {name} " + form.format(a=a, b=b, c=c, d=d, w=round(max(0.05, float(d - a) / 4), 3)) + h


def _engine(seed: int) -> str:
    """A random engine: 3 inputs, 2 outputs, AND chains, ORs, hedges, weights, chained rules and blocks."""
    rng = np.random.default_rng(seed)
    agg = ["Maximum", "Maximum", "AlgebraicSum"][seed % 3]
    imp = ["Minimum", "AlgebraicProduct"][(seed // 3) % 2]
    act = ["General", "General", "General", "Highest 3", "First 4 0.05", "Threshold >= 0.2"][seed % 6]
    defuzz = ["Centroid 101", "Centroid 101", "Bisector 101", "MeanOfMaximum 101"][(seed // 2) % 4]
    heights = seed % 4 == 1  # input memberships above 1: no row takes the chain shortcut
    chained = seed % 5 == 2  # a second block reads y: y stores its 0-degree terms
    reads_y = seed % 5 == 3  # the main block's last rule reads y: it must see every rule before it
    lines = [f"Engine: random{seed}"]
    for v in "abc":
        lines += [f"InputVariable: {v}", "  enabled: true", "  range: 0.000 1.000", "  lock-range: false"]
        lines += [_term(rng, _IN_TERMS, f"t{k}", heights) for k in range(3)]
    for v in "yz":
        lines += [f"OutputVariable: {v}", "  enabled: true", "  range: 0.000 1.000", "  lock-range: false",
                  f"  aggregation: {agg}", f"  defuzzifier: {defuzz}", "  default: nan", "  lock-previous: false"]
        lines += [_term(rng, _OUT_TERMS, f"o{k}", True) for k in range(3)]
    lines += ["RuleBlock: main", "  enabled: true", f"  conjunction: {['Minimum', 'AlgebraicProduct'][seed % 2]}",
              "  disjunction: Maximum", f"  implication: {imp}", f"  activation: {act}"]
    for _ in range(10):
        props = []
        for j, v in enumerate(rng.choice(list("abc"), rng.integers(1, 4), replace=False)):
            hedge = rng.choice(["", "", "", "very ", "not "]) if j or rng.random() < 0.2 else ""
            props.append(f"{v} is {hedge}t{rng.integers(3)}")
        joint = " or " if rng.random() < 0.15 else " and "
        concl = [f"{o} is {rng.choice(['', '', '', 'very ', 'not '])}o{rng.integers(3)}"
                 for o in rng.choice(list("yz"), rng.integers(1, 3), replace=False)]
        weight = rng.choice(["", "", " with 0.500", " with 1.500"])
        lines.append(f"  rule: if {joint.join(props)} then {' and '.join(concl)}{weight}")
    if reads_y:
        lines.append("  rule: if y is o1 or y is o2 and a is somewhat t0 then z is o0")
    if chained:
        lines += ["RuleBlock: chained", "  enabled: true", "  conjunction: Minimum", "  disjunction: Maximum",
                  f"  implication: {imp}", "  activation: General", "  rule: if y is o0 or y is very o1 then z is o2"]
    return "\n".join(lines) + "\n"


SEEDS = range(24)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_engine_matches_reference_and_pyfuzzylite(seed):
    rng = np.random.default_rng(100 + seed)
    X = rng.uniform(-0.1, 1.1, (40, 3))
    X[::9, 1] = np.nan
    X[5] = [0.5, 0.5, 0.5]
    _agree(_engine(seed), X)


def test_random_engines_cover_both_sides_of_each_shortcut():
    """Across the seeds: sweeps by term and in fuzzylite's order, indexed and visited rules, outputs read."""
    seen = {"fast": 0, "ordered": 0, "indexed": 0, "visited": 0, "read": 0}
    for seed in SEEDS:
        ir = compile_fl(_checked(_engine(seed))).ir
        out_fast, skip_ptr, rest_ptr = ir.derived[4], ir.derived[5], ir.derived[7]
        seen["fast"] += int(out_fast.any())
        seen["ordered"] += int(not out_fast.all())
        seen["indexed"] += int(skip_ptr[-1] > 0)
        seen["visited"] += int(rest_ptr[-1] > 0)
        seen["read"] += int(ir.out_read.any())
    assert min(seen.values()) >= 3, seen


def test_state_carries_over_between_calls_as_one_run():
    """``lock-previous`` sees the previous row across calls that share one engine state."""
    from fddcli.fl.kernel import process

    text = _engine(0).replace("lock-previous: false", "lock-previous: true")
    program = compile_fl(_checked(text))
    X = np.random.default_rng(1).uniform(-0.1, 1.1, (30, 3))
    whole = process(program.ir, X)
    ws = program.ir.state()
    parts = np.vstack([process(program.ir, X[:11], ws), process(program.ir, X[11:], ws)])
    np.testing.assert_array_equal(parts, whole)
    ref = FlReference(_checked(text))
    np.testing.assert_allclose(whole, [ref.process(x) for x in X], rtol=1e-12, atol=1e-12)
