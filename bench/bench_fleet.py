"""Fleet runs: many assets in one command, 1 vs 2 local workers, and the per-asset overhead once warm.

Generates ``--assets`` residual files of ``--rows`` rows each (the motor
residual sample tiled, with seeded noise), runs ``fdd diagnose --rules
specs/motor_winding.yaml DIR/ -o OUT/ --json`` with ``--workers 1`` and
``--workers 2`` and prints rows/s and the speed-up. The overhead per asset is
measured on ``--tiny`` one-row assets in one in-process fleet, against the
baseline of the same run: one ``python -m fddcli diagnose`` process per file
(what a shell loop pays), over ``--processes`` files.

    python bench/bench_fleet.py [--assets N] [--rows R] [--tiny K] [--processes P]
"""
from __future__ import annotations

import argparse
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


def _write_assets(folder: Path, n: int, rows: int, seed: int = 0) -> None:
    base = np.loadtxt(REPO / "data" / "motor_residuals.csv", delimiter=",", skiprows=1)[:, :3]
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    reps = -(-rows // base.shape[0])
    for k in range(n):
        data = np.tile(base, (reps, 1))[:rows].copy()
        data[:, 0] = np.arange(rows) * 0.01
        data[:, 1:] = np.clip(data[:, 1:] * rng.uniform(0, 1) + 0.01 * rng.standard_normal((rows, 2)), -1, 1)
        np.savetxt(folder / f"asset{k:04d}.csv", data, delimiter=",", fmt="%.10g",
                   header="time,speed_residual,current_residual", comments="")


CPU: list[float] = []  # CPU seconds (user + system) of each _fdd run, its worker processes included


def _fdd(*args: str) -> float:
    """Wall seconds of one ``fdd`` process; its CPU seconds (children and grandchildren) go to CPU."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "fddcli", "-q", *args], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    if run.returncode not in (0, 1):
        raise SystemExit(run.stderr)
    return wall


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--assets", type=int, default=8)
    ap.add_argument("--rows", type=int, default=150_000)
    ap.add_argument("--tiny", type=int, default=200)
    ap.add_argument("--processes", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        _write_assets(tmp / "big", args.assets, args.rows)
        total = args.assets * args.rows
        _fdd("diagnose", "--rules", RULES, str(tmp / "big" / "asset0000.csv"), "--json")  # warm numba's cache
        t1 = _fdd("diagnose", "--rules", RULES, str(tmp / "big"), "-o", str(tmp / "o1") + "/", "--json",
                  "--workers", "1")
        t2 = _fdd("diagnose", "--rules", RULES, str(tmp / "big"), "-o", str(tmp / "o2") + "/", "--json",
                  "--workers", "2")
        print(f"{args.assets} assets x {args.rows} rows, --workers 1: {t1:.2f} s ({total / t1:,.0f} rows/s)")
        print(f"{args.assets} assets x {args.rows} rows, --workers 2: {t2:.2f} s ({total / t2:,.0f} rows/s); "
              f"speed-up {t1 / t2:.2f}x on {os.cpu_count()} cores")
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


if __name__ == "__main__":
    main()
