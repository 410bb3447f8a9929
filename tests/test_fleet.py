"""Fleet runs (issue 16): many assets in one command, local workers, and a real dask.distributed cluster."""
from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fddcli.runtime.fleet import Asset, expand, fleet_mode
from fddcli.errors import UsageError

REPO = Path(__file__).resolve().parents[1]
RULES = str(REPO / "specs/motor_winding.yaml")


def _asset(path: Path, scale: float) -> Path:
    """data/motor_residuals.csv with its residual columns scaled (0: a healthy motor)."""
    lines = (REPO / "data/motor_residuals.csv").read_text().splitlines()
    out = [lines[0]]
    for line in lines[1:]:
        t, speed, current, *rest = line.split(",")
        out.append(",".join([t, f"{float(speed) * scale:.4f}", f"{float(current) * scale:.4f}", *rest]))
    path.write_text("\n".join(out) + "\n")
    return path


@pytest.fixture
def fleet(tmp_path) -> Path:
    d = tmp_path / "assets"
    d.mkdir()
    _asset(d / "motor_a.csv", 1.0)
    _asset(d / "motor_b.csv", 0.0)
    _asset(d / "motor_c.csv", 0.8)
    return d


def _single(cli, path: Path, out: Path | None = None) -> dict:
    args = ["-q", "diagnose", "--rules", RULES, path, "--json", "--exit-zero"]
    result = cli(*args, *(["-o", out] if out else []))
    assert result.code == 0, result.err
    return json.loads(result.out)


def test_inputs_expand_to_assets(fleet, tmp_path):
    names = [a.name for a in expand([str(fleet)])]
    assert names == ["motor_a", "motor_b", "motor_c"]
    assert [a.name for a in expand([str(fleet / "motor_[ab].csv")])] == ["motor_a", "motor_b"]
    assert expand([str(fleet / "motor_a.csv"), str(fleet / "motor_c.csv")])[1] == \
        Asset("motor_c", str(fleet / "motor_c.csv"))
    # a partitioned dataset: asset=NAME/ folders
    part = tmp_path / "dataset"
    for name in ("pump1", "pump2"):
        (part / f"asset={name}").mkdir(parents=True)
        shutil.copy(fleet / "motor_a.csv", part / f"asset={name}" / "part-0.csv")
    assert [a.name for a in expand([str(part)])] == ["pump1", "pump2"]
    with pytest.raises(UsageError, match="two inputs make the asset 'motor_a'"):
        expand([str(fleet / "motor_a.csv"), str(fleet)])
    with pytest.raises(UsageError, match="matches no file"):
        expand([str(fleet / "nothing*.csv")])
    assert fleet_mode([str(fleet)]) and fleet_mode(["a.csv", "b.csv"]) and not fleet_mode([str(fleet / "motor_a.csv")])


@pytest.mark.parametrize("workers", ["1", "2"])
def test_fleet_equals_the_per_file_runs(cli, fleet, tmp_path, workers):
    out = tmp_path / "out"
    result = cli("-q", "diagnose", "--rules", RULES, fleet, "-o", f"{out}/", "--json", "--workers", workers)
    assert result.code == 1, result.err  # motor_a and motor_c have the winding fault
    doc = json.loads(result.out)
    assert [a["asset"] for a in doc["assets"]] == ["motor_a", "motor_b", "motor_c"]
    for a in doc["assets"]:
        single_out = tmp_path / f"single_{a['asset']}.csv"
        single = _single(cli, fleet / f"{a['asset']}.csv", single_out)
        assert a["faults"] == [{k: f[k] for k in ("name", "degree", "first_time", "rank")} for f in single["faults"]]
        assert a["rows"] == single["samples"]
        # each asset's output is the same file a single run writes
        assert Path(a["output"]).read_bytes() == single_out.read_bytes()
    statuses = {a["asset"]: a["status"] for a in doc["assets"]}
    assert statuses == {"motor_a": "fault", "motor_b": "ok", "motor_c": "fault"}
    assert doc["totals"] == {"assets": 3, "ok": 1, "faulty": 2, "errors": 0, "rows": 3 * doc["assets"][0]["rows"],
                             "faults": 2}
    assert doc["assets"][0]["faults"][0]["name"] == "winding"


def test_a_bad_file_is_reported_by_name_and_the_others_complete(cli, fleet, tmp_path):
    (fleet / "motor_bad.csv").write_text("time,speed_residual,current_residual\n0,zz,1\n")
    result = cli("-q", "diagnose", "--rules", RULES, fleet, "--json", "--workers", "1")
    assert result.code == 4
    doc = json.loads(result.out)
    bad = [a for a in doc["assets"] if a["asset"] == "motor_bad"][0]
    assert bad["status"] == "error" and bad["exit_code"] == 4
    assert bad["error"] == f"{fleet / 'motor_bad.csv'}:2:2: error: non-numeric value 'zz' in column 'speed_residual'"
    assert doc["totals"]["errors"] == 1 and doc["totals"]["faulty"] == 2
    assert f"asset 'motor_bad': {bad['error']}" in result.err


def test_eval_fleet_writes_one_output_per_asset(cli, fleet, tmp_path):
    out = tmp_path / "eval"
    result = cli("-q", "eval", "--rules", RULES, str(fleet / "motor_*.csv"), "-o", f"{out}/", "--json")
    assert result.code == 0, result.err
    doc = json.loads(result.out)
    assert sorted(p.name for p in out.glob("*.csv")) == ["motor_a.csv", "motor_b.csv", "motor_c.csv"]
    single = tmp_path / "one.csv"
    assert cli("-q", "eval", "--rules", RULES, fleet / "motor_b.csv", "-o", single).code == 0
    assert (out / "motor_b.csv").read_bytes() == single.read_bytes()
    assert all(a["status"] == "ok" and a["faults"] == [] for a in doc["assets"])


def test_fleet_output_must_be_a_folder(cli, fleet, tmp_path):
    f = tmp_path / "file.csv"
    f.write_text("x\n")
    result = cli("-q", "diagnose", "--rules", RULES, fleet, "-o", f)
    assert result.code == 2
    assert "a fleet writes one file per asset: -o takes a folder (DIR/)" in result.err


def test_the_runtime_runs_a_fleet_from_an_option_object_without_a_command_line(fleet, tmp_path):
    import dataclasses

    from fddcli.api import diagnose
    from fddcli.api.diagnosers import DiagnoseOptions
    from fddcli.runtime.fleet import fleet_summary, run_assets
    from fddcli.runtime.tasks import DiagnoseTask

    opts = DiagnoseTask(RULES, DiagnoseOptions(fail_on="winding", max_degree=0.7))
    with pytest.raises(dataclasses.FrozenInstanceError):
        opts.options.kind = "fdeds"
    out = tmp_path / "out"
    out.mkdir()
    results = run_assets(opts, expand([str(fleet)]), str(out), workers=1)
    for r in results:  # each asset is the API's own run of its file
        d = diagnose(RULES, fleet / f"{r.asset}.csv", str(tmp_path / "one.csv"))
        assert r.rows == d.samples and [f["name"] for f in r.faults] == [f.name for f in d.faults]
        assert Path(r.output).read_bytes() == (tmp_path / "one.csv").read_bytes()
    # the gate: winding above 0.7 fails (exit 1), a fault within --max-degree does not
    degrees = {r.asset: r.faults[0]["degree"] if r.faults else None for r in results}
    assert {r.asset: r.code for r in results} == {a: int(d is not None and d > 0.7) for a, d in degrees.items()}
    assert fleet_summary("diagnose", results)["totals"]["assets"] == 3


def test_a_fleet_on_one_worker_prints_its_table(cli, fleet):
    # each asset once replayed 'fdd -q ...', which left --quiet on for the fleet's own table
    res = cli("diagnose", "--rules", RULES, fleet, "--workers", "1")
    assert res.code == 1
    assert res.err.splitlines()[:2] == ["fdd diagnose: 3 assets, 2 with a fault, 0 bad",
                                        "asset    status  rows  faults   output or error"]


def test_an_option_error_of_an_asset_is_the_single_command_s_error_line(cli, tmp_path):
    from fddcli.api import fit_monitor
    from fddcli.detect.pca import monitor_yaml

    rng = np.random.default_rng(3)
    x = rng.standard_normal((200, 3)) @ np.array([[1.0, 0.5, 0.2], [0.0, 1.0, 0.3], [0.0, 0.0, 1.0]])
    mon = tmp_path / "monitor.yaml"
    mon.write_text(monitor_yaml(fit_monitor((["a", "b", "c"], x))))
    d = tmp_path / "in"
    d.mkdir()
    for name in ("p1", "p2"):
        (d / f"{name}.csv").write_text("a,b,c\n" + "".join(f"{r[0]},{r[1]},{r[2]}\n" for r in x[:20]))
    single = cli("-q", "detect", "-m", mon, d / "p1.csv", "--statistic", "zz")
    fleet = cli("-q", "detect", "-m", mon, d, "--statistic", "zz", "--json", "--workers", "1")
    assert (single.code, fleet.code) == (2, 4)
    doc = json.loads(fleet.out)
    assert [a["error"] for a in doc["assets"]] == [single.err.strip().splitlines()[-1]] * 2
    assert [a["exit_code"] for a in doc["assets"]] == [2, 2]


def test_a_residuals_fleet_needs_an_output_folder(cli, fleet):
    res = cli("-q", "residuals", REPO / "specs/quadruple_tank.yaml", fleet, "--workers", "1")
    assert (res.code, res.err) == (2, "error: a fleet's residuals go to one file per asset: give -o DIR/\n")


def test_workers_get_their_share_of_the_cores_and_this_process_keeps_its_environment(monkeypatch):
    from fddcli.runtime.workers import THREAD_VARIABLES, worker_pool

    for name in ("POLARS_MAX_THREADS", "NUMBA_NUM_THREADS"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "3")  # the user's own setting is kept
    with worker_pool(2) as pool:
        got = list(pool.map(os.getenv, ["POLARS_MAX_THREADS", "NUMBA_NUM_THREADS", "OMP_NUM_THREADS"]))
    assert got == [str(max(1, os.cpu_count() // 2))] * 2 + ["3"]
    assert "POLARS_MAX_THREADS" not in os.environ and os.environ["OMP_NUM_THREADS"] == "3"
    assert "MKL_NUM_THREADS" in THREAD_VARIABLES


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(port: int, seconds: float = 60.0) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.3)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port}")


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A real dask scheduler and two workers on 127.0.0.1, started and stopped by process id (one per module)."""
    pytest.importorskip("distributed")
    tmp_path = tmp_path_factory.mktemp("dask")
    port = _free_port()
    env = {**os.environ, "PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "DASK_DISTRIBUTED__WORKER__DAEMON": "False", "POLARS_MAX_THREADS": "1", "NUMBA_NUM_THREADS": "1"}
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [subprocess.Popen([*dask, "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp_path)]
    try:
        _wait_for(port)
        address = f"tcp://127.0.0.1:{port}"
        for _ in range(2):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1", "--no-dashboard",
                 "--host", "127.0.0.1", "--local-directory", str(tmp_path / "dask")],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp_path))
        from distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=120)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_dask_cluster_gives_the_local_result(cli, fleet, tmp_path, cluster):
    local = cli("-q", "diagnose", "--rules", RULES, fleet, "--json", "--workers", "1")
    remote = cli("-q", "diagnose", "--rules", RULES, fleet, "--json", "--scheduler", cluster)
    assert remote.code == local.code == 1, remote.err
    assert json.loads(remote.out) == json.loads(local.out)


# --- one long series as a chain of tasks (--task-rows) ------------------------------------------------

HELI = str(REPO / "specs/helicopter_diagnoser.yaml")


def _heli(path: Path, n: int = 300, seed: int = 4, blank_at: int | None = None, bad_at: int | None = None) -> Path:
    """Helicopter residuals with a fault from row 2n/5: super events (a sub-event history), a detector with
    persistence and latch, and a sample step from the time column all carry state across a task boundary."""
    rng = np.random.default_rng(seed)
    r = rng.normal(0, 0.001, (n, 6))  # |r| / nominal stays under the detector's 0.05 until the blip
    r[2 * n // 5:, 2] += 0.4
    r[2 * n // 5:, 3] -= 0.2
    r[n // 6:n // 6 + 2, 0] += 0.4  # two rows over the threshold: the detector's persistence (2) fires on the second
    lines = ["time," + ",".join(f"r.y_{c}" for c in "uvwpqr")]
    for k in range(n):
        # lines of one length: spans of R rows are exactly R rows, so the blip's two rows are in two tasks
        cells = [f"{k * 0.02:.6f}", *(f"{v:+.12e}" for v in r[k])]
        if k == bad_at:
            cells[3] = "zz"
        lines.append(",".join(cells))
        if k == blank_at:
            lines.append("")
    path.write_text("\n".join(lines) + "\n")
    return path


def _series(cli, spec, data, out, *extra):
    res = cli("-q", "diagnose", "--rules", spec, data, "-o", out, "--json", "--exit-zero", *extra)
    return res.code, res.out, res.err, out.read_bytes() if out.exists() else None


def test_plan_spans_cut_the_file_after_newlines(tmp_path):
    from fddcli.runtime.series import plan_spans

    data = _heli(tmp_path / "r.csv", n=1000)
    raw = data.read_bytes()
    spans = plan_spans(str(data), 64)
    assert spans[0].start == raw.index(b"\n") + 1 and spans[-1].end == len(raw) and spans[-1].last
    assert all(a.end == b.start for a, b in zip(spans, spans[1:])) and not any(s.last for s in spans[:-1])
    assert all(raw[s.start - 1:s.start] == b"\n" for s in spans)
    rows = [raw[s.start:s.end].count(b"\n") for s in spans]
    assert sum(rows) == 1000 and len(spans) == pytest.approx(1000 / 64, abs=2)
    assert max(rows) < 2 * 64
    assert plan_spans(str(data), 10_000) == [type(spans[0])(0, spans[0].start, len(raw), True)]


@pytest.mark.parametrize("task_rows,workers,rows", [("1", "1", 120), ("7", "1", 300), ("50", "2", 300)])
def test_a_series_in_chained_tasks_equals_the_single_pass_run(cli, tmp_path, task_rows, workers, rows):
    # a blank line inside the series shifts every later file row: the chain keeps counting them
    data = _heli(tmp_path / "r.csv", n=rows, blank_at=30)
    single = _series(cli, HELI, data, tmp_path / "single.csv")
    assert single[0] == 0 and json.loads(single[1])["faults"], single[2]
    chained = _series(cli, HELI, data, tmp_path / "chain.csv", "--task-rows", task_rows, "--workers", workers)
    assert chained == single[:3] + (single[3],)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chain.csv", "chain.csv.fdd.json", "r.csv", "single.csv",
                                                          "single.csv.fdd.json"]  # no part is left behind


def test_a_chained_fdeds_series_takes_its_step_from_the_time_column(cli, tmp_path):
    data = REPO / "data/motor_residuals.csv"
    single = _series(cli, RULES, data, tmp_path / "single.csv", "--kind", "fdeds")
    for rows in ("1", "3"):
        assert _series(cli, RULES, data, tmp_path / f"c{rows}.csv", "--kind", "fdeds", "--task-rows", rows) == \
            single[:3] + (single[3],)


def test_a_bad_row_in_a_later_task_is_the_single_pass_error(cli, tmp_path):
    data = _heli(tmp_path / "r.csv", blank_at=10, bad_at=250)
    one = cli("-q", "diagnose", "--rules", HELI, data, "-o", tmp_path / "one.csv")
    chain = cli("-q", "diagnose", "--rules", HELI, data, "-o", tmp_path / "chain.csv", "--task-rows", "40")
    assert chain.code == one.code == 4
    assert chain.err == one.err == f"{data}:253:4: error: non-numeric value 'zz' in column 'r.y_w'\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]  # nothing written, no part left


def test_task_rows_needs_a_file_out(cli, tmp_path):
    data = _heli(tmp_path / "r.csv", n=50)
    res = cli("-q", "diagnose", "--rules", HELI, data, "--task-rows", "10")
    assert res.code == 2 and "--task-rows writes the output in parts beside its file: give -o FILE" in res.err
    res = cli("-q", "diagnose", "--rules", HELI, data, "--task-rows", "10", "-o", tmp_path / "o.parquet")
    assert res.code == 2 and "--task-rows joins CSV or TSV outputs" in res.err


def test_a_series_in_chained_tasks_on_a_dask_cluster(cli, tmp_path, cluster):
    data = _heli(tmp_path / "r.csv", blank_at=60)
    single = _series(cli, HELI, data, tmp_path / "single.csv")
    chained = _series(cli, HELI, data, tmp_path / "chain.csv", "--task-rows", "25", "--scheduler", cluster)
    assert chained == single[:3] + (single[3],)
    assert not list(tmp_path.glob(".*.part"))
