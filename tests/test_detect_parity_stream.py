"""Streamed parity residuals (eq 2-3): a spool read twice, the one pass's bytes at any chunk size."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fddcli import api
from fddcli.data import write_table
from fddcli.detect.residuals import (ParityStream, discrete_matrices, parity_matrices, signals_from_table,
                                     uniform_step)
from fddcli.errors import DataError

SPECS = Path(__file__).resolve().parents[1] / "specs"
HELI = str(SPECS / "helicopter.yaml")


@pytest.fixture(scope="module")
def heli(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("heli") / "sim.csv"
    path.write_text(api.simulate(api.load_plant(HELI), duration=0.4).to_csv())
    return str(path)


def _one_pass(tmp_path: Path, data: str, order: int) -> str:
    table = api.residuals(HELI, data, method="parity", order=order)
    write_table(list(table.columns), table.data, str(tmp_path / "one.csv"))
    return (tmp_path / "one.csv").read_text()


@pytest.mark.parametrize("order", [2, 4])
def test_the_parity_stream_gives_the_one_pass_bytes_in_any_chunking(tmp_path, cli, heli, order):
    want = _one_pass(tmp_path, heli, order)
    assert want.splitlines()[0].startswith("time,r.parity1,")
    for n in ("1", "3", "7", "65536"):
        res = cli("residuals", HELI, heli, "--method", "parity", "--order", str(order), "--chunk-rows", n)
        assert res.code == 0 and res.out == want, n
    res = cli("residuals", HELI, "-", "--method", "parity", "--order", str(order), "--chunk-rows", "7",
              stdin=Path(heli).read_text())
    assert res.code == 0 and res.out == want
    # the row-wise sums are BLAS's products up to rounding: r = Wᵀ(Y_k − H U_k) of eq 2-3
    plant = api.load_plant(HELI)
    sig = signals_from_table(plant, api.read_table(heli))
    w, h = parity_matrices(*discrete_matrices(plant, float(np.median(np.diff(sig.t)))), order)
    from fddcli.detect.pca import lagged_matrix

    blas = (lagged_matrix(sig.y.T, order) - lagged_matrix(sig.u.T, order) @ h.T) @ w
    got = np.array([[float(v) if v else np.nan for v in ln.split(",")[1:]] for ln in want.splitlines()[1:]])
    assert np.isnan(got[:order - 1]).all() and not np.isnan(got[order - 1:]).any()
    assert np.allclose(got[order - 1:], blas, rtol=1e-9, atol=1e-12) and np.abs(blas).max() > 0


def test_the_median_step_from_counts_is_numpys():
    rng = np.random.default_rng(5)
    for n in (1, 2, 5, 6, 101):
        steps = 0.1 + rng.integers(-3, 4, n) * 1e-12
        values, counts = np.unique(steps, return_counts=True)
        assert uniform_step(dict(zip(values.tolist(), counts.tolist())), "f") == float(np.median(steps))
    with pytest.raises(DataError, match="uniformly sampled"):
        uniform_step({0.1: 5, 0.2: 1}, "f")


def test_parity_errors_are_the_one_pass_ones(tmp_path, cli, heli):
    lines = Path(heli).read_text().splitlines()
    t30 = lines[30].split(",")[0]
    cases = {  # name: (text, order, the message)
        "back.csv": ("\n".join(lines[:60] + [lines[20]] + lines[60:]), 2, ":61: error: 'time' must increase from row to row"),
        "jitter.csv": ("\n".join(lines[:30] + [lines[30].replace(t30, str(float(t30) + 1e-4), 1)] + lines[31:]), 2,
                       ": error: the parity space method needs uniformly sampled data; 'time' steps vary"),
        "short.csv": ("\n".join(lines[:3]), 4, ": error: parity order '4' needs at least 4 rows, but the data has 2"),
    }
    for name, (text, order, message) in cases.items():
        path = tmp_path / name
        path.write_text(text + "\n")
        with pytest.raises(DataError) as one:
            api.residuals(HELI, str(path), method="parity", order=order)
        assert one.value.render() == f"{path}{message}", name
        res = cli("residuals", HELI, str(path), "--method", "parity", "--chunk-rows", "7", "--order", str(order),
                  "-o", str(tmp_path / "out.csv"))
        assert res.code == 4 and res.err.strip() == one.value.render(), name
        assert not (tmp_path / "out.csv").exists()


def test_a_parity_stream_cut_anywhere_is_one_push():
    plant = api.load_plant(HELI)
    rng = np.random.default_rng(1)
    u, y = rng.standard_normal((len(plant.inputs), 50)), rng.standard_normal((len(plant.measured), 50))
    whole = ParityStream(plant, 0.002, 3, 50).push(u, y)
    s = ParityStream(plant, 0.002, 3, 50)
    cut = np.hstack([s.push(u[:, a:b], y[:, a:b]) for a, b in ((0, 1), (1, 2), (2, 9), (9, 50))])
    assert np.array_equal(whole, cut, equal_nan=True) and np.isnan(whole[:, :2]).all()
