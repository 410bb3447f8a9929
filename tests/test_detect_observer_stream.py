"""Streamed Luenberger residuals (fddcli.detect.observers.stream_observer): the one pass's bytes in bounded memory."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fddcli import api
from fddcli.data import write_table
from fddcli.detect import observers
from fddcli.spec.observer import observer_yaml

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _simulated(tmp_path: Path, spec: str, **kw) -> str:
    path = tmp_path / "sim.csv"
    path.write_text(api.simulate(api.load_plant(spec), **kw).to_csv())
    return str(path)


def _one_pass(tmp_path: Path, spec: str, data: str, **kw) -> str:
    table = api.residuals(spec, data, method="luenberger", **kw)
    write_table(list(table.columns), table.data, str(tmp_path / "one_pass.csv"))
    return (tmp_path / "one_pass.csv").read_text()


def _streamed(tmp_path: Path, spec: str, data: str, chunk_rows: int, **kw) -> tuple[str, object]:
    out = tmp_path / f"streamed_{chunk_rows}.csv"
    run = api.residuals(spec, data, str(out), method="luenberger", chunk_rows=chunk_rows, **kw)
    return out.read_text(), run


@pytest.mark.parametrize("spec,sim,kw,chunks", [
    ("quadruple_tank.yaml", {"scenario": "leak_tank1", "duration": 600}, {}, (1, 7, 65536)),  # the leak at 350 s
    ("induction_motor.yaml", {"scenario": "diag_winding", "duration": 0.5}, {}, (7, 65536)),  # LSODA
    ("helicopter.yaml", {"duration": 0.3}, {"observer": "C.T"}, (1, 7, 65536)),  # state space, a gain file
    ("two_tank.yaml", {"duration": 30.0}, {"raw": True}, (7,)),
])
def test_the_observer_stream_writes_the_one_pass_bytes_in_any_chunking(tmp_path, spec, sim, kw, chunks, monkeypatch):
    spec = str(SPECS / spec)
    data = _simulated(tmp_path, spec, **sim)
    if "observer" in kw:  # L = 2 Cᵀ over the measured outputs, written as `fdd observer train` writes it
        plant = api.load_plant(spec)
        c = np.asarray(plant.matrices["C"], float)[plant.measured_index]
        (tmp_path / "obs.yaml").write_text(observer_yaml(plant, 2.0 * c.T, "place"))
        kw = {"observer": str(tmp_path / "obs.yaml")}
    want = _one_pass(tmp_path, spec, data, **kw)
    rows = len(want.splitlines()) - 1
    streamed = []
    real = observers.stream_observer
    monkeypatch.setattr(observers, "stream_observer", lambda *a: streamed.append(a[4]) or real(*a))
    r = np.loadtxt(want.splitlines()[1:], delimiter=",")[:, 1:]
    assert np.abs(r).max() > 0  # the observer's estimate differs from the measurements somewhere
    for n in chunks:
        got, run = _streamed(tmp_path, spec, data, n, **kw)
        assert got == want, n
        assert run.samples == rows and run.columns == tuple(want.splitlines()[0].split(","))
        assert run.peak == tuple(np.abs(r).max(axis=0))
    assert streamed == [data] * len(chunks)


def test_the_observer_window_holds_a_few_chunks_and_stdin_is_spooled(tmp_path, window_rows, cli):
    spec = str(SPECS / "quadruple_tank.yaml")
    data = _simulated(tmp_path, spec, scenario="leak_tank1", duration=800)
    want = _one_pass(tmp_path, spec, data)
    window_rows.clear()  # the one pass is the stream fed the table as one block: its window holds it all
    got, run = _streamed(tmp_path, spec, data, 40)
    assert got == want and run.samples == 801 and len(window_rows) > 20
    assert max(window_rows) <= 120  # three chunks of 40 at most, against 801 rows
    window_rows.clear()
    res = cli("residuals", spec, "-", "--method", "luenberger", "--chunk-rows", "40", stdin=Path(data).read_text())
    assert res.code == 0 and res.out == want and 0 < max(window_rows) <= 120


def test_observer_errors_are_the_one_pass_ones(tmp_path, cli):
    spec = str(SPECS / "two_tank.yaml")
    lines = Path(_simulated(tmp_path, spec, duration=20.0)).read_text().splitlines()
    back = tmp_path / "back.csv"
    back.write_text("\n".join(lines[:90] + [lines[30]] + lines[90:]) + "\n")  # time goes back at row 91
    res = cli("residuals", spec, str(back), "--method", "luenberger", "--chunk-rows", "7", "-o",
              str(tmp_path / "out.csv"))
    assert res.code == 4 and "back.csv:91: error: 'time' must increase from row to row" in res.err
    assert not (tmp_path / "out.csv").exists()
    res = cli("residuals", spec, str(back), "--method", "luenberger", "--gain", "place")
    assert res.code == 2 and "--gain place needs --poles with 2 values, one per state" in res.err
