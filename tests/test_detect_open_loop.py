"""Streamed open-loop residuals (fddcli.detect.open_loop): the one pass's bytes, in bounded memory."""
from __future__ import annotations

import gzip
import io
import tempfile
from pathlib import Path

import numpy as np
import pytest

from fddcli import api
from fddcli.data import write_table
from fddcli.detect import open_loop
from fddcli.errors import DataError

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _one_pass(spec: str, data: str, tmp_path: Path, raw: bool = False) -> str:
    """The residuals of the simulator's own run over the whole table (fddcli.detect.residuals.open_loop),
    the reference the stream is held to."""
    from fddcli.detect.residuals import normalise, open_loop as simulated, signals_from_table

    plant = api.load_plant(spec)
    sig = signals_from_table(plant, api.read_table(data))
    r = sig.y - simulated(plant, sig)
    write_table(["time", *(f"r.{m}" for m in plant.measured)], np.vstack([sig.t[None, :], r if raw else
                                                                          normalise(r, plant)]).T,
                str(tmp_path / "one_pass.csv"))
    return (tmp_path / "one_pass.csv").read_text()


def _streamed(spec: str, data: str, tmp_path: Path, chunk_rows: int, raw: bool = False) -> tuple[str, object]:
    out = tmp_path / f"streamed_{chunk_rows}.csv"
    run = api.residuals(spec, data, str(out), raw=raw, chunk_rows=chunk_rows)
    return out.read_text(), run


def _simulated(tmp_path: Path, spec: str, **kw) -> str:
    path = tmp_path / "sim.csv"
    path.write_text(api.simulate(api.load_plant(spec), **kw).to_csv())
    return str(path)


@pytest.mark.parametrize("spec,kw,chunks", [
    ("induction_motor.yaml", {"scenario": "diag_winding", "duration": 1.0}, (7, 65536)),  # LSODA, the README pipeline
    ("helicopter.yaml", {"duration": 0.5}, (1, 7, 65536)),  # a state-space model, RK45
    ("quadruple_tank.yaml", {"scenario": "leak_tank1", "duration": 200}, (1, 7, 65536)),
])
def test_the_stream_writes_the_one_pass_bytes_in_any_chunking(tmp_path, spec, kw, chunks):
    spec = str(SPECS / spec)
    data = _simulated(tmp_path, spec, **kw)
    assert open_loop.plan(api.load_plant(spec), *open_loop.plain_end(data)) is not None  # streamed
    want = _one_pass(spec, data, tmp_path)
    rows = len(want.splitlines()) - 1
    for n in chunks:
        got, run = _streamed(spec, data, tmp_path, n)
        assert got == want, n
        assert run.samples == rows and run.columns == tuple(want.splitlines()[0].split(","))
        r = np.loadtxt(io.StringIO(want), delimiter=",", skiprows=1)[:, 1:]
        assert run.peak == tuple(np.abs(r).max(axis=0))
    raw, _ = _streamed(spec, data, tmp_path, 7, raw=True)
    assert raw == _one_pass(spec, data, tmp_path, raw=True)


def test_the_window_holds_a_few_chunks_not_the_table(tmp_path, window_rows):
    spec = str(SPECS / "quadruple_tank.yaml")
    data = _simulated(tmp_path, spec, scenario="leak_tank1", duration=1000)
    got, run = _streamed(spec, data, tmp_path, 50)
    assert run.samples == 1001 and len(window_rows) > 20
    assert max(window_rows) <= 150  # three chunks of 50 at most, against 1,001 rows
    assert got == _one_pass(spec, data, tmp_path)


def test_stdin_gzip_and_parquet_are_spooled_then_streamed_with_the_same_bytes(tmp_path, cli, monkeypatch):
    spec = str(SPECS / "two_tank.yaml")
    data = _simulated(tmp_path, spec, duration=20.0)
    plant = api.load_plant(spec)
    want = _one_pass(spec, data, tmp_path)
    gz = tmp_path / "sim.csv.gz"
    gz.write_bytes(gzip.compress(Path(data).read_bytes()))
    pq = tmp_path / "sim.parquet"
    table = api.read_table(data)
    write_table(list(table.columns), table.data, str(pq))
    for path in (str(gz), str(pq), "-"):
        assert not open_loop.plain_text(path)
    streamed = []
    real = open_loop.stream_open_loop
    monkeypatch.setattr(open_loop, "stream_open_loop", lambda *a: streamed.append(a[4]) or real(*a))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "spools"))
    (tmp_path / "spools").mkdir()
    for path in (gz, pq):
        assert _streamed(spec, str(path), tmp_path, 7)[0] == want
    res = cli("residuals", spec, "-", "--chunk-rows", "7", stdin=Path(data).read_text())
    assert res.code == 0 and res.out == want
    assert streamed == [str(gz), str(pq), "<stdin>"]  # streamed, and stdin's messages name it
    assert list((tmp_path / "spools").iterdir()) == []  # each spool is removed
    bad = Path(data).read_text().replace("\n10,", "\n10,x", 1)
    res = cli("residuals", spec, "-", stdin=bad)  # a bad cell is found while spooling: nothing written
    assert res.code == 4 and res.out == ""
    assert res.err.strip() == "<stdin>:102:2: error: non-numeric value 'x1' in column 'u1'"
    assert list((tmp_path / "spools").iterdir()) == []


def test_runs_the_stream_cannot_take_are_one_pass_also_from_stdin(tmp_path, cli):
    spec = str(SPECS / "gas_pipeline.yaml")  # a network plant: never streamed, stdin read as it is
    data = _simulated(tmp_path, spec, duration=20.0)
    assert not open_loop.spoolable(api.load_plant(spec))
    res = cli("residuals", spec, "-", stdin=Path(data).read_text())
    assert res.code == 0 and res.out == _one_pass(spec, data, tmp_path)
    spec = str(SPECS / "two_tank.yaml")
    missing = Path(_simulated(tmp_path, spec, duration=2.0)).read_text().replace("time,", "t,", 1)
    res = cli("residuals", spec, "-", stdin=missing)  # spooled, then the one pass names what is missing
    assert res.code == 4 and res.out == "" and "<stdin>:1: error: missing column 'time'" in res.err


def test_bad_tables_get_the_one_pass_messages(tmp_path, cli):
    spec = str(SPECS / "two_tank.yaml")
    data = Path(_simulated(tmp_path, spec, duration=20.0))
    lines = data.read_text().splitlines()
    one = tmp_path / "one.csv"
    one.write_text("\n".join(lines[:2]) + "\n")
    back = tmp_path / "back.csv"
    back.write_text("\n".join(lines[:120] + [lines[60]] + lines[120:]) + "\n")  # time goes back at row 121
    short = tmp_path / "short.csv"
    short.write_text("\n".join([lines[0].replace(",y2,", ",level2,")] + lines[1:]) + "\n")  # no measured y2
    for bad in (one, back, short):
        with pytest.raises(DataError) as want:
            api.residuals(spec, str(bad), method="model")
        res = cli("residuals", spec, str(bad), "--chunk-rows", "7", "-o", str(tmp_path / "out.csv"))
        assert res.code == 4 and want.value.render() in res.err
        assert not (tmp_path / "out.csv").exists()
    res = cli("residuals", spec, str(back))  # on stdout: the first chunk fails, so not even the header
    assert res.out == "" and "back.csv:121: error: 'time' must increase from row to row" in res.err


def test_last_time_reads_the_tail():
    def last(text: str, column: int = 0):
        path = Path(__file__).parent / ".last_time.csv"
        try:
            path.write_bytes(text.encode())
            return open_loop.last_time(str(path), column)
        finally:
            path.unlink()

    assert last("time,x\n0,1\n2.5,3\n") == 2.5
    assert last("time,x\r\n0,1\r\n2.5,3\r\n\r\n\n") == 2.5
    assert last("x,time\n1,0\n3,7e-1\n", 1) == 0.7
    assert last('time,x\n0,1\n"2.5",3\n') is None  # quoted: the reader decides
    assert last("time,x\n") is None and last("time,x\n0,1\n1,\n", 1) is None


def test_a_file_whose_end_moved_while_it_was_read_is_a_data_error(tmp_path, cli, monkeypatch):
    spec = str(SPECS / "two_tank.yaml")
    data = _simulated(tmp_path, spec, duration=20.0)
    real = open_loop.last_time
    monkeypatch.setattr(open_loop, "last_time", lambda *a: real(*a) - 5.0)  # as if 50 rows came after the tail was read
    res = cli("residuals", spec, data, "-o", str(tmp_path / "out.csv"))
    assert res.code == 4 and "the file changed while it was read: its last time was 15.0" in res.err
    assert not (tmp_path / "out.csv").exists()


def test_the_residual_options_are_checked_where_made_and_the_table_in_memory_is_the_stream(tmp_path):
    from fddcli.detect.residuals import ResidualOptions
    from fddcli.errors import OptionError

    with pytest.raises(OptionError) as err:
        ResidualOptions(method="kalman")
    assert err.value.param == "method" and err.value.option == "--method"
    assert ResidualOptions(poles=[-1, -2], q=[1.0]).poles == (-1, -2)
    spec = str(SPECS / "two_tank.yaml")
    data = _simulated(tmp_path, spec, duration=30.0)
    in_memory = api.residuals(spec, api.read_table(data), raw=True)  # a table in memory: one chunk of the stream
    assert _streamed(spec, data, tmp_path, 7, raw=True)[0] == _one_pass(spec, data, tmp_path, raw=True)
    write_table(list(in_memory.columns), in_memory.data, str(tmp_path / "memory.csv"))
    assert (tmp_path / "memory.csv").read_text() == _one_pass(spec, data, tmp_path, raw=True)
