"""Fleet runs: many assets in one command, 1 vs 2 local workers, the per-asset overhead once warm,
and one long series as a chain of tasks.

Generates residual files of ``--rows`` rows each (the motor residual sample tiled, with seeded
noise; 8 distinct files, hard-linked to make larger fleets), runs ``fdd diagnose --rules
specs/motor_winding.yaml DIR/ -o OUT/ --json`` with ``--workers 1`` and ``--workers 2`` for each
fleet size of ``--assets`` and prints wall time, CPU time (the fdd process and its workers,
``RUSAGE_CHILDREN``) and the speed-up. On a shared machine the wall ratio is what the other
jobs left over; the CPU ratio ``2 * cpu1 / cpu2`` is what two idle cores would give at best
(every CPU-second of the 2-worker run spread evenly over both cores), and ``2 * wall1 / cpu2``
the wall speed-up they allow, since the 1-worker run already keeps more than one core busy.

The overhead per asset is measured on ``--tiny`` one-row assets in one in-process fleet, against
the baseline of the same run: one ``python -m fddcli diagnose`` process per file (what a shell
loop pays), over ``--processes`` files.

The long series is the 8 distinct files joined into one of ``8 * --rows`` rows, diagnosed in one
pass and as a chain of tasks of ``--rows`` rows (``--task-rows``; in this process, and in a local
worker with the state pickled between tasks as on a cluster); the outputs must be equal.

    python bench/bench_fleet.py [--assets 8,64] [--rows R] [--tiny K] [--processes P]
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
CPU: list[float] = []  # CPU seconds (user + system) of each _fdd run, its worker processes included


def _fdd(*args: str) -> float:
    """Wall seconds of one ``fdd`` process; its CPU seconds (children and grandchildren) go to CPU."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "fddcli", "-q", *args], capture_output=True, text=True, env=ENV,
                         cwd=REPO)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    if run.returncode not in (0, 1):
        raise SystemExit(run.stderr)
    return wall


def _load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--assets", default="8,64", help="fleet sizes, separated by commas")
    ap.add_argument("--rows", type=int, default=150_000)
    ap.add_argument("--tiny", type=int, default=200)
    ap.add_argument("--processes", type=int, default=5)
    args = ap.parse_args()
    sizes = [int(a) for a in args.assets.split(",")]
    print(f"{os.cpu_count()} cores; {_load()} at the start")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for n in sizes:
            big = tmp / f"big{n}"
            _write_assets(big, n, args.rows)
            total = n * args.rows
            _fdd("diagnose", "--rules", RULES, str(big / "asset0000.csv"), "--json")  # warm numba's cache
            t1 = _fdd("diagnose", "--rules", RULES, str(big), "-o", str(tmp / f"o1-{n}") + "/", "--json",
                      "--workers", "1")
            c1 = CPU[-1]
            t2 = _fdd("diagnose", "--rules", RULES, str(big), "-o", str(tmp / f"o2-{n}") + "/", "--json",
                      "--workers", "2")
            c2 = CPU[-1]
            print(f"{n} assets x {args.rows} rows, --workers 1: {t1:.2f} s wall, {c1:.2f} s CPU "
                  f"({total / t1:,.0f} rows/s, {total / c1:,.0f} rows per CPU-s)")
            print(f"{n} assets x {args.rows} rows, --workers 2: {t2:.2f} s wall, {c2:.2f} s CPU; "
                  f"speed-up {t1 / t2:.2f}x wall, {2 * c1 / c2:.2f}x by CPU time (2 idle cores at best); {_load()}")
            # the 1-worker run is not one core: polars' reader threads and the data layer's read-ahead and
            # write-behind threads overlap; two cores cannot finish the 2-worker run's CPU-s faster than c2 / 2
            print(f"  --workers 1 keeps {c1 / t1:.2f} cores busy; the wall speed-up two cores allow for the "
                  f"2-worker run's CPU time is 2 x {t1:.2f} / {c2:.2f} = {2 * t1 / c2:.2f}x")
        _write_assets(tmp / "tiny", args.tiny, 1)
        t_small = _fdd("diagnose", "--rules", RULES, str(tmp / "tiny" / "asset0000.csv"), "--json")
        t_fleet = _fdd("diagnose", "--rules", RULES, str(tmp / "tiny"), "--json", "--workers", "1")
        per_asset = (t_fleet - t_small) / max(args.tiny - 1, 1)
        procs = [_fdd("diagnose", "--rules", RULES, str(tmp / "tiny" / f"asset{k:04d}.csv"), "--json")
                 for k in range(args.processes)]
        per_process = float(np.median(procs))
        print(f"per-asset overhead once warm: {1000 * per_asset:.1f} ms ({args.tiny} one-row assets in one "
              f"fleet); baseline, one process per file: {1000 * per_process:.0f} ms "
              f"(ratio {per_process / max(per_asset, 1e-9):.0f}x)")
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
