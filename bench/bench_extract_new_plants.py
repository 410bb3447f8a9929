"""Benchmark of ``fdd extract kmeans`` with every default on the plants that are not the thesis'.

Issue 26 part 6: on specs/three_tank.yaml, specs/dc_motor.yaml and specs/cstr.yaml,
``fdd extract kmeans SPEC -o RULES`` with its defaults (spread:3, three sizes per fault and sign; three noisy
healthy runs for the detector's floor; --centres auto sweeping 2..128 over at most 2000 of the
samples, 10 restarts, N = 20) should take under 60 s on the 2-core machine. Each figure is the best of --repeats runs of the whole command
as its own process (start-up, the training simulations, the k-means sweep, writing and checking the
diagnoser on its training runs), wall clock and CPU (user + sys of the child).

Baseline, measured in the same run: ``fdd simulate`` of the plant's base scenario once per training
fault type and noisy healthy run in one process (``python -c`` over the library), the floor an extraction cannot beat
(it simulates those runs and then clusters them), and a bare ``fdd --version`` (process start).

Run: python bench/bench_extract_new_plants.py [--repeats 2] [--plants dc_motor,cstr]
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

REPO = Path(__file__).resolve().parents[1]
GOAL = 60.0


def timed(argv: list[str]) -> tuple[float, float]:
    """(wall s, CPU s of the child) of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env={**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"})
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def best(argv: list[str], repeats: int) -> tuple[float, float]:
    runs = [timed(argv) for _ in range(repeats)]
    return min(r[0] for r in runs), min(r[1] for r in runs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2, help="runs of each command; the best is kept")
    ap.add_argument("--plants", default="three_tank,dc_motor,cstr", help="shipped plant specs, comma-separated")
    args = ap.parse_args()
    py = sys.executable
    start = best([py, "-m", "fddcli", "--version"], args.repeats)
    print(f"process start (fdd --version): wall {start[0]:.2f} s, cpu {start[1]:.2f} s; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (wall over cpu is what the load adds)")
    for name in args.plants.split(","):
        spec = f"specs/{name}.yaml"
        sims = ("import fddcli.api as f; from fddcli.api.diagnosers import ExtractOptions, extraction_types\n"
                "p = f.load_plant('%s'); n = len(extraction_types(p, ExtractOptions())) + 3\n"
                "[f.simulate(p, 'nominal', noise=False) for _ in range(n)]" % spec)
        floor = best([py, "-c", sims], args.repeats)
        with tempfile.TemporaryDirectory() as tmp:
            ext = best([py, "-m", "fddcli", "-q", "extract", "kmeans", spec, "-o", str(Path(tmp) / "rules.yaml")],
                       args.repeats)
        verdict = "met" if ext[0] < GOAL else "NOT met"
        print(f"{name}: fdd extract kmeans (defaults): wall {ext[0]:.2f} s, cpu {ext[1]:.2f} s "
              f"(goal < {GOAL:.0f} s wall: {verdict})")
        print(f"{name}: baseline, the training simulations in one process: wall {floor[0]:.2f} s, "
              f"cpu {floor[1]:.2f} s; ratio extract/baseline wall {ext[0] / floor[0]:.1f}x, "
              f"cpu {ext[1] / floor[1]:.1f}x")


if __name__ == "__main__":
    main()
