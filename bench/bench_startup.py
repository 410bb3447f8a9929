"""Start-up of small commands: ``fdd`` processes on small inputs vs ``python -c "import numpy, polars"``.

Prints, in one run, the wall time (and user + system CPU time) of each command, the best and
the median of REPEATS runs, and the ratio fdd / baseline of the medians, where the baseline is
the interpreter importing numpy and polars (what reading data with a dataframe library costs);
then each of issue 31's goals and whether the run met it:

* ``fdd --help``: within 1x of the baseline;
* ``fdd check specs/motor_winding.yaml``: within 1x;
* ``fdd eval --rules specs/motor_winding.yaml data/motor_residuals.csv`` (50 rows): within 1.5x;
* the README pipeline ``fdd simulate specs/induction_motor.yaml --scenario diag_winding |
  fdd -q residuals specs/induction_motor.yaml - | fdd diagnose --rules specs/motor_winding.yaml -``
  (3,001 rows): under 3 s wall on 2 cores. Its CPU time (the three processes together) and
  each stage alone on the files the pipeline passes on are printed too.

The commands run round-robin (one run of each, REPEATS times), so a change in the machine's
load during the run falls on all of them alike. Every command runs once before the clock starts
(numba's on-disk cache, Python's bytecode cache and the OS file cache warm;
``PYTHONDONTWRITEBYTECODE`` is dropped from the commands' environment, since an installed fdd
has its bytecode compiled: with it set, every process compiles the sources it imports, 0.3 s for
the CLI's modules). Each command also reports which of numba, scipy, matplotlib and polars its
processes imported (``-X importtime``'s module list, a separate run). The load average at the
start and the end is printed: other jobs on a shared machine inflate every wall time; the
ratios, and CPU times, far less.

``--tree DIR`` runs the fdd of another checkout of the repository (for example a copy of an
earlier commit, ``git archive COMMIT | tar -x -C DIR``) beside this one, round-robin in the same
run, so a before/after comparison sees the same load.

Usage: ``python bench/bench_startup.py [--repeats 7] [--tree DIR]``
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BASELINE = f'{sys.executable} -c "import numpy, polars"'
HEAVY = ("numba", "scipy", "matplotlib", "polars")
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
#: name -> (goal, "ratio" (to the baseline's median wall) or "seconds" (median wall))
GOALS = {"fdd --help": (1.0, "ratio"), "fdd check SPEC": (1.0, "ratio"), "fdd eval (50 rows)": (1.5, "ratio"),
         "README pipeline": (3.0, "seconds")}


def commands(tmp: str) -> dict[str, str]:
    """The measured commands; ``tmp`` holds the pipeline's intermediate files for the per-stage runs."""
    fdd = f"{sys.executable} -m fddcli"
    return {
        "fdd --help": f"{fdd} --help",
        "fdd check SPEC": f"{fdd} check specs/motor_winding.yaml",
        "fdd eval (50 rows)": f"{fdd} eval --rules specs/motor_winding.yaml data/motor_residuals.csv",
        "README pipeline": (f"{fdd} simulate specs/induction_motor.yaml --scenario diag_winding"
                            f" | {fdd} -q residuals specs/induction_motor.yaml -"
                            f" | {fdd} diagnose --rules specs/motor_winding.yaml - --exit-zero"),
        "  stage: simulate": f"{fdd} simulate specs/induction_motor.yaml --scenario diag_winding -o {tmp}/m.csv",
        "  stage: residuals": f"{fdd} -q residuals specs/induction_motor.yaml - < {tmp}/m.csv > {tmp}/r.csv",
        "  stage: diagnose": f"{fdd} diagnose --rules specs/motor_winding.yaml {tmp}/r.csv --exit-zero",
    }


def run(command: str, cwd: Path) -> tuple[float, float]:
    """Wall and CPU seconds (user + system of the shell and its children) of one run of ``command``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=cwd, env=ENV, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"'{command}' in {cwd} exited {proc.returncode}:\n{proc.stderr}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def heavy_imports(command: str, cwd: Path) -> list[str]:
    """Which of :data:`HEAVY` the command's fdd processes import (``python -X importtime``)."""
    env = {**ENV, "PYTHONPROFILEIMPORTTIME": "1"}
    proc = subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    names = {line.rsplit("|", 1)[-1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    return [m for m in HEAVY if m in names]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--tree", type=Path, help="another checkout whose fdd runs beside this one (before/after)")
    args = ap.parse_args()
    trees = {"": REPO} if args.tree is None else {"": REPO, f" [{args.tree}]": args.tree.resolve()}
    load0 = os.getloadavg()
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in load0)}; {os.cpu_count()} cores; "
          f"{args.repeats} runs each, round-robin; best / median")
    with tempfile.TemporaryDirectory(prefix="fdd-bench-startup.") as tmp:
        jobs = {"baseline: import numpy, polars": (BASELINE, REPO)}
        for suffix, tree in trees.items():
            jobs.update({name + suffix: (command, tree) for name, command in commands(tmp).items()})
        for name, (command, cwd) in jobs.items():
            run(command, cwd)  # warm: numba's cache, the file cache, the stages' input files
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in jobs}
        for _ in range(args.repeats):
            for name, (command, cwd) in jobs.items():
                times[name].append(run(command, cwd))
        imports = {name: heavy_imports(command, cwd) for name, (command, cwd) in jobs.items()
                   if not name.startswith("baseline")}
    stats = {name: (min(w for w, _ in t), statistics.median(w for w, _ in t), statistics.median(c for _, c in t))
             for name, t in times.items()}
    base = stats["baseline: import numpy, polars"]
    for name, (best, median, cpu) in stats.items():
        line = f"{name:<40} wall {best:6.3f} / {median:6.3f} s  CPU {cpu:6.3f} s"
        if not name.startswith("baseline"):
            line += f"  ratio {median / base[1]:5.2f}x (CPU {cpu / base[2]:5.2f}x)"
            line += f"  imports: {', '.join(imports[name]) or 'none of ' + '/'.join(HEAVY)}"
        print(line)
    print("goals (issue 31 part 3):")
    for suffix in trees:
        for name, (goal, kind) in GOALS.items():
            _, median, cpu = stats[name + suffix]
            got = median / base[1] if kind == "ratio" else median
            unit = "x the baseline's wall" if kind == "ratio" else "s wall"
            print(f"  {name + suffix:<40} {got:6.2f} {unit} (goal {'<=' if kind == 'ratio' else '<'} {goal:g}): "
                  f"{'met' if (got <= goal if kind == 'ratio' else got < goal) else 'NOT met'}")
    print(f"load average at end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
