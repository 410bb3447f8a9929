"""Fleet runs: many assets in one command, 2 local workers against one pinned core, the per-asset
overhead once warm, and one long series as a chain of tasks.

Generates residual files of ``--rows`` rows each (the motor residual sample tiled, with seeded
noise; 8 distinct files, hard-linked to make larger fleets) and runs ``fdd diagnose --rules
specs/motor_winding.yaml DIR/ -o OUT/ --json`` for each fleet size of ``--assets``:

* the baseline: ``--workers 1`` pinned to one core (``os.sched_setaffinity`` on the fdd process,
  inherited by every thread it starts) with ``POLARS_MAX_THREADS``, ``NUMBA_NUM_THREADS``,
  ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` and ``MKL_NUM_THREADS`` at 1, so that polars'
  reader threads and the data layer's read-ahead and write-behind threads cannot borrow the
  second core;
* ``--workers 2`` on both cores (each worker's thread pools capped at 1 thread, the fleet's
  default on 2 cores);
* ``--workers 1`` unpinned, for reference (its threads overlap on the second core);

each ``--repeat`` times, interleaved, printing every run's wall and CPU time (the fdd process and
its workers, ``RUSAGE_CHILDREN``), the load average, and the medians; the speed-up is
``median(pinned wall) / median(2-worker wall)``.

The per-asset overhead is measured in this process on ``--tiny`` assets of the 50-row motor
residuals: the fleet (:func:`fddcli.runtime.fleet.run_assets`, one worker, outputs to a folder)
against the sum of the in-process per-asset work, the API call itself
(:func:`fddcli.api.diagnose` of the loaded diagnoser to the same output file) over the
same assets; overhead = (fleet - sum of work) / assets, the median of ``--repeat`` runs. Beside
it, one ``python -m fddcli diagnose`` process per file (what a shell loop pays), over
``--processes`` files.

The long series is the 8 distinct files joined into one of ``8 * --rows`` rows, diagnosed in one
pass and as a chain of tasks of ``--rows`` rows (``--task-rows``; in this process, and in a local
worker with the state pickled between tasks as on a cluster); the outputs must be equal.

    python bench/bench_fleet.py [--assets 64] [--rows R] [--repeat N] [--tiny K] [--processes P]
"""
from __future__ import annotations

import argparse
import filecmp
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
RULES = str(REPO / "specs" / "motor_winding.yaml")
DISTINCT = 8


def _write_assets(folder: Path, n: int, rows: int, seed: int = 0) -> None:
    base = np.loadtxt(REPO / "data" / "motor_residuals.csv", delimiter=",", skiprows=1)[:, :3]
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    reps = -(-rows // base.shape[0])
    for k in range(min(n, DISTINCT)):
        data = np.tile(base, (reps, 1))[:rows].copy()
        data[:, 0] = np.arange(rows) * 0.01
        data[:, 1:] = np.clip(data[:, 1:] * rng.uniform(0, 1) + 0.01 * rng.standard_normal((rows, 2)), -1, 1)
        np.savetxt(folder / f"asset{k:04d}.csv", data, delimiter=",", fmt="%.10g",
                   header="time,speed_residual,current_residual", comments="")
    for k in range(DISTINCT, n):  # larger fleets: the distinct files again, under new names
        os.link(folder / f"asset{k % DISTINCT:04d}.csv", folder / f"asset{k:04d}.csv")


def _long_series(src: Path, out: Path, rows: int) -> int:
    """The distinct assets one after the other, time running on: one series of DISTINCT * rows rows."""
    with open(out, "w") as fh:
        fh.write("time,speed_residual,current_residual\n")
        n = 0
        for k in range(DISTINCT):
            data = np.loadtxt(src / f"asset{k:04d}.csv", delimiter=",", skiprows=1)
            data[:, 0] = (np.arange(data.shape[0]) + n) * 0.01
            np.savetxt(fh, data, delimiter=",", fmt="%.10g")
            n += data.shape[0]
    return n


#: fdd runs as an installation does: with its modules' bytecode cached (see bench_io.py)
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
#: the thread pools of the one-core baseline
ONE_THREAD = {k: "1" for k in ("POLARS_MAX_THREADS", "NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                               "MKL_NUM_THREADS")}
CPU: list[float] = []  # CPU seconds (user + system) of each _fdd run, its worker processes included


def _fdd(*args: str, pin: bool = False) -> float:
    """Wall seconds of one ``fdd`` process; its CPU seconds (children and grandchildren) go to CPU.

    ``pin``: the process runs on one core (the affinity is inherited by its threads and any
    child) with every library thread pool at one thread.
    """
    env = {**ENV, **ONE_THREAD} if pin else ENV
    core = min(os.sched_getaffinity(0))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "fddcli", "-q", *args], capture_output=True, text=True, env=env,
                         cwd=REPO, preexec_fn=(lambda: os.sched_setaffinity(0, {core})) if pin else None)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    if run.returncode not in (0, 1):
        raise SystemExit(run.stderr)
    return wall


def _load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def _speedup(n: int, rows: int, big: Path, out: Path, repeat: int) -> None:
    """The fleet of ``n`` assets: pinned 1-worker, 2-worker and unpinned 1-worker runs, interleaved."""
    runs: dict[str, list[tuple[float, float]]] = {"pinned": [], "w2": [], "w1": []}
    loads = []
    for k in range(repeat):
        for name, extra, pin in (("pinned", ("--workers", "1"), True), ("w2", ("--workers", "2"), False),
                                 ("w1", ("--workers", "1"), False)):
            wall = _fdd("diagnose", "--rules", RULES, str(big), "-o", f"{out}-{name}/", "--json", *extra, pin=pin)
            runs[name].append((wall, CPU[-1]))
        loads.append(os.getloadavg()[0])
        print(f"  run {k + 1}: pinned 1 worker {runs['pinned'][-1][0]:.2f} s wall ({runs['pinned'][-1][1]:.2f} CPU-s), "
              f"2 workers {runs['w2'][-1][0]:.2f} s ({runs['w2'][-1][1]:.2f} CPU-s), unpinned 1 worker "
              f"{runs['w1'][-1][0]:.2f} s ({runs['w1'][-1][1]:.2f} CPU-s): "
              f"{runs['pinned'][-1][0] / runs['w2'][-1][0]:.2f}x; {_load()}", flush=True)
    med = {name: (float(np.median([w for w, _ in r])), float(np.median([c for _, c in r]))) for name, r in runs.items()}
    total = n * rows
    print(f"{n} assets x {rows} rows, medians of {repeat}: pinned 1 worker {med['pinned'][0]:.2f} s wall "
          f"({med['pinned'][1]:.2f} CPU-s, {total / med['pinned'][0]:,.0f} rows/s); 2 workers {med['w2'][0]:.2f} s "
          f"({med['w2'][1]:.2f} CPU-s); unpinned 1 worker {med['w1'][0]:.2f} s ({med['w1'][1]:.2f} CPU-s)")
    print(f"  speed-up of 2 workers: {med['pinned'][0] / med['w2'][0]:.2f}x the pinned 1-worker wall "
          f"(goal >= 1.6x), {med['w1'][0] / med['w2'][0]:.2f}x the unpinned; by CPU time "
          f"2 x {med['pinned'][1]:.2f} / {med['w2'][1]:.2f} = {2 * med['pinned'][1] / med['w2'][1]:.2f}x at best; "
          f"1-minute load average {min(loads):.1f}-{max(loads):.1f} during the runs")


def _overhead(tmp: Path, tiny: int, repeat: int) -> tuple[float, float]:
    """Medians over ``repeat`` runs of (fleet - sum of the bare API calls) / assets in ms, in this process,
    by wall time and by CPU time (every thread of this process; a loaded machine disturbs it less)."""
    from fddcli.api import diagnose, load_diagnoser
    from fddcli.runtime.fleet import expand, run_assets
    from fddcli.runtime.tasks import DiagnoseTask

    folder = tmp / "tiny"
    folder.mkdir()
    for k in range(tiny):
        os.link(REPO / "data" / "motor_residuals.csv", folder / f"asset{k:04d}.csv")
    assets = expand([str(folder)])
    opts = DiagnoseTask(RULES)
    out_fleet, out_bare = tmp / "tiny-fleet", tmp / "tiny-bare"
    out_fleet.mkdir()
    out_bare.mkdir()
    run_assets(opts, assets[:2], str(out_fleet), workers=1)  # numba's cached kernels loaded, imports done
    per, per_cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        results = run_assets(opts, assets, str(out_fleet), workers=1)
        fleet, fleet_cpu = time.perf_counter() - t0, time.process_time() - c0
        assert all(r.status == "fault" for r in results), results[0]
        diag = load_diagnoser(RULES)  # loaded once, as the warm fleet holds it
        work = work_cpu = 0.0
        for a in assets:
            t0, c0 = time.perf_counter(), time.process_time()
            diagnose(diag, a.path, str(out_bare / f"{a.name}.csv"))
            work, work_cpu = work + time.perf_counter() - t0, work_cpu + time.process_time() - c0
        per.append((fleet - work) / len(assets))
        per_cpu.append((fleet_cpu - work_cpu) / len(assets))
        print(f"  {tiny} assets: fleet {fleet:.3f} s wall ({fleet_cpu:.3f} CPU-s), sum of the API calls {work:.3f} s "
              f"({work_cpu:.3f} CPU-s): {1000 * per[-1]:.2f} ms per asset by wall, {1000 * per_cpu[-1]:.2f} ms by CPU; "
              f"{_load()}", flush=True)
    same = all(filecmp.cmp(out_fleet / f"{a.name}.csv", out_bare / f"{a.name}.csv", shallow=False) for a in assets)
    print(f"  outputs of the fleet and of the bare calls equal: {same}")
    return 1000 * float(np.median(per)), 1000 * float(np.median(per_cpu))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--assets", default="64", help="fleet sizes, separated by commas")
    ap.add_argument("--rows", type=int, default=150_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--tiny", type=int, default=200)
    ap.add_argument("--processes", type=int, default=5)
    ap.add_argument("--no-series", action="store_true", help="skip the long series")
    args = ap.parse_args()
    sizes = [int(a) for a in args.assets.split(",") if a]  # --assets '': the overhead only
    print(f"{os.cpu_count()} cores; {_load()} at the start")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for n in sizes:
            big = tmp / f"big{n}"
            _write_assets(big, n, args.rows)
            _fdd("diagnose", "--rules", RULES, str(big / "asset0000.csv"), "--json")  # warm numba's cache
            _speedup(n, args.rows, big, tmp / f"o{n}", args.repeat)
        per_asset = _overhead(tmp, args.tiny, args.repeat)
        procs = [_fdd("diagnose", "--rules", RULES, str(tmp / "tiny" / f"asset{k:04d}.csv"), "--json")
                 for k in range(args.processes)]
        per_process = float(np.median(procs))
        print(f"per-asset overhead once warm: {per_asset[0]:.2f} ms by wall, {per_asset[1]:.2f} ms by CPU (medians "
              f"of {args.repeat}; goal < 20 ms); one process per file: {1000 * per_process:.0f} ms")
        if args.no_series or not sizes:
            return
        series = tmp / "series.csv"
        rows = _long_series(tmp / f"big{sizes[0]}", series, args.rows)
        ts = _fdd("diagnose", "--rules", RULES, str(series), "-o", str(tmp / "s1.csv"), "--json")
        cs = CPU[-1]
        tc = _fdd("diagnose", "--rules", RULES, str(series), "-o", str(tmp / "s2.csv"), "--json",
                  "--task-rows", str(args.rows))
        cc = CPU[-1]
        tw = _fdd("diagnose", "--rules", RULES, str(series), "-o", str(tmp / "s3.csv"), "--json",
                  "--task-rows", str(args.rows), "--workers", "2")
        cw = CPU[-1]
        same = filecmp.cmp(tmp / "s1.csv", tmp / "s2.csv", shallow=False) and \
            filecmp.cmp(tmp / "s1.csv", tmp / "s3.csv", shallow=False)
        print(f"one series of {rows} rows: one pass {ts:.2f} s wall, {cs:.2f} s CPU; {DISTINCT} chained tasks "
              f"in-process {tc:.2f} s wall, {cc:.2f} s CPU (ratio {tc / ts:.2f}x); in a local worker "
              f"{tw:.2f} s wall, {cw:.2f} s CPU (ratio {tw / ts:.2f}x); outputs equal: {same}; {_load()}")


if __name__ == "__main__":
    main()
