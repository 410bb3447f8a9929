"""The data layer end to end: fdd commands on ROWS-row files vs the polars read+write floor.

Prints, in one run:

* ``fdd detect`` (8 columns, a 4-PC monitor), ``fdd eval`` (the 73-rule bearing FDES of
  ``specs/motor_bearing.yaml``, 4 inputs) and ``fdd observability`` (10 places) end to end on
  a CSV of ROWS rows, each in a subprocess (start-up, parsing, kernel, writing), in rows/s;
  beside each, the floor: polars reading the same file and writing a CSV of the same shape as
  fdd's output, in this process, and the ratio fdd / floor (the issue's goal: within 2x);
* beside each, the same command run again in one process (start-up excluded: imports and numba's
  cached kernels; the best of three runs after the first), against the same floor: what is left
  once start-up is cut;
* the same three commands on Parquet in and out (the formats' cost beside CSV);
* peak RSS of ``fdd observability`` (10 places), ``fdd eval`` and ``fdd detect`` at each of MEM_ROWS rows
  (the goal: flat in the input length, under 300 MB), and the same runs against the floor of the
  same file (fdd's start-up a small share there; polars' floor holds the whole table in memory,
  and costs more per row at 10 M rows than at 1 M);
* for ``eval``, a second line against the floor as issue 31 states it, "read+write plus the
  in-process kernel": the read+write floor plus fdd's rule kernel run on the whole input in this
  process, warm (numba's kernel loaded before the clock starts), CPU and wall; today's columns
  (against read+write alone) stay as they were;
* ``--follow`` latency: a producer writes one row at a time to ``fdd eval - --follow``; the
  time from writing a row to reading its result, median and worst of LATENCY_ROWS rows.

Throughput is per CPU-second (user + system time of fdd's process, of every polars thread for the
floor), which a loaded machine disturbs far less than wall time; wall times are printed beside
(issue 31 states its ratios by wall time: on an idle machine both matter, on a shared one only the CPU
ratios are reliable).
fdd's figure includes its start-up (Python, typer, pydantic, numpy and polars: ~0.8 CPU-s; eval also
loads numba's cached kernels). The load average at the start and the end is printed: other jobs on
the machine inflate both figures.

``--tree DIR`` runs the fdd of another checkout (for example ``git archive COMMIT | tar -x -C DIR``)
beside this one on the same inputs, one after the other for each command, so a before/after
comparison sees the same load and the same floor.

Usage: ``python bench/bench_io.py [--rows 1000000] [--mem-rows 3000000,10000000]
[--latency-rows 50] [--no-mem] [--tree DIR]``
"""
from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
#: fdd runs as an installation does: with its modules' bytecode cached (PYTHONDONTWRITEBYTECODE would
#: have every run compile the modules changed since the last cache from source, ~0.1-0.3 CPU-s)
ENV = {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}, "PYTHONPATH": str(REPO)}
FDD = [sys.executable, "-m", "fddcli", "-q"]


def write_frame(path: str, columns: list[str], make, rows: int, chunk: int = 500_000) -> None:
    """Write ROWS rows made chunk by chunk by ``make(start, n)`` (bounded memory), any format."""
    from fddcli.data import open_table

    with open_table(path, columns) as w:
        for s in range(0, rows, chunk):
            w.write(make(s, min(chunk, rows - s)))


#: runs fdd and prints its peak RSS from a small process: a child forked straight from this one
#: would report this process's RSS (hundreds of MB of test data) as its own until it execs
_RSS_PROBE = ("import resource, subprocess, sys; rc = subprocess.call(sys.argv[1:], stdout=subprocess.DEVNULL); "
              "sys.stderr.write('\\nfdd-peak-rss-kb %d\\n' % resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); "
              "sys.exit(rc)")


def run_fdd(args: list[str], tree: Path = REPO) -> tuple[float, float, float]:
    """(wall seconds, CPU seconds, peak RSS in MB) of one fdd subprocess (the fdd of checkout ``tree``)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-c", _RSS_PROBE, *FDD, *args], env={**ENV, "PYTHONPATH": str(tree)},
                            cwd=tree,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)  # CPU of the probe and of fdd (the probe's is ~0.02 s)
    dt = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode()
    if proc.returncode != 0:
        raise SystemExit(f"fdd {' '.join(args)} failed ({proc.returncode}): {err}")
    rss_kb = int(err.rsplit("fdd-peak-rss-kb ", 1)[1].split()[0])
    return dt, usage.ru_utime + usage.ru_stime, rss_kb / 1024


#: runs one fdd command twice in one process and prints the second run's wall and CPU seconds (every
#: thread): the command without start-up (imports, numba's cached kernels), what a warm worker pays
_WARM_PROBE = ("import os, sys, time; from fddcli.cli.app import main; args = sys.argv[1:]; main(args); runs = []\n"
               "for _ in range(3):\n"
               "    w, c = time.perf_counter(), time.process_time(); main(args)\n"
               "    runs.append((time.perf_counter() - w, time.process_time() - c))\n"
               "sys.stderr.write('\\nfdd-warm %r %r\\n' % min(runs))")


def run_warm(args: list[str], tree: Path = REPO) -> tuple[float, float]:
    """(wall, CPU seconds) of an fdd command run in a process that has run it once already: the best
    of three such runs (a single one varies by up to 2x with what the first run left in memory)."""
    proc = subprocess.run([sys.executable, "-c", _WARM_PROBE, "-q", *args], env={**ENV, "PYTHONPATH": str(tree)},
                          cwd=tree,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if "fdd-warm " not in proc.stderr:
        raise SystemExit(f"fdd {' '.join(args)} failed: {proc.stderr}")
    wall, cpu = proc.stderr.rsplit("fdd-warm ", 1)[1].split()[:2]
    return float(wall), float(cpu)


def floor(path: str, out_cols: int, out: str) -> tuple[float, float]:
    """(wall, CPU seconds of every thread) of polars reading ``path`` and writing a float table of
    ``out_cols`` columns of the same length."""
    import polars as pl

    t0, c0 = time.perf_counter(), time.process_time()
    df = pl.read_parquet(path) if path.endswith(".parquet") else pl.read_csv(path)
    cols = df.columns
    res = df.select([pl.col(cols[j % len(cols)]).alias(f"o{j}") for j in range(out_cols)])
    if out.endswith(".parquet"):
        res.write_parquet(out)
    else:
        res.write_csv(out)
    return time.perf_counter() - t0, time.process_time() - c0


def kernel_floor(path: str, rules: str) -> tuple[float, float]:
    """(wall, CPU seconds) of fdd's rule kernel on the whole of ``path`` in this process, warm (numba's
    kernel loaded first): what issue 31 adds to eval's read+write floor ("plus the in-process kernel")."""
    import polars as pl

    from fddcli.api.rules import load_rules

    program = load_rules(rules)
    df = pl.read_parquet(path) if path.endswith(".parquet") else pl.read_csv(path)
    X = np.ascontiguousarray(df.select(list(program.input_names)).to_numpy(), dtype=np.float64)
    program.evaluate_counted(X[:5000])  # > NUMPY_ROWS: loads numba and the cached kernel
    t0, c0 = time.perf_counter(), time.process_time()
    program.evaluate_counted(X)
    return time.perf_counter() - t0, time.process_time() - c0


def inputs(tmp: str, rows: int, ext: str) -> dict:
    """The three commands' inputs (and the monitor), written once per format."""
    from fddcli.detect.pca import fit_monitor, monitor_yaml

    rng = np.random.default_rng(0)
    mix = np.random.default_rng(1).standard_normal((4, 8))
    mon = os.path.join(tmp, "monitor.yaml")
    if not os.path.exists(mon):
        train = rng.standard_normal((20_000, 4)) @ mix + 0.3 * rng.standard_normal((20_000, 8))
        model = fit_monitor(train, [f"x{j}" for j in range(8)], 1, 4, None, 0.99, "jackson-mudholkar", "bench")
        Path(mon).write_text(monitor_yaml(model))

    def detect_rows(s, n):
        r = np.random.default_rng(s)
        return r.standard_normal((n, 4)) @ mix + 0.3 * r.standard_normal((n, 8))

    def eval_rows(s, n):
        r = np.random.default_rng(s + 1)
        return np.column_stack([r.uniform(-1, 1, (n, 2)), r.random((n, 2))])

    def fo_rows(s, n):
        r = np.random.default_rng(s + 2)
        return np.column_stack([np.arange(s, s + n) * 0.01, r.random((n, 10))])

    paths = {}
    for name, cols, make in (("detect", [f"x{j}" for j in range(8)], detect_rows),
                             ("eval", ["speed_residual", "current_residual", "zero_bearing", "bearing"], eval_rows),
                             ("fo", ["time"] + [f"q{j}" for j in range(10)], fo_rows)):
        p = os.path.join(tmp, f"{name}_{rows}{ext}")
        if not os.path.exists(p):
            write_frame(p, cols, make, rows)
        paths[name] = p
    paths["monitor"] = mon
    return paths


def bench_e2e(tmp: str, rows: int, ext: str, trees: dict[str, Path]) -> None:
    p = inputs(tmp, rows, ext)
    out = os.path.join(tmp, f"out{ext}")
    rules = str(REPO / "specs" / "motor_bearing.yaml")
    cases = [("detect", ["detect", p["detect"], "-m", p["monitor"], "--exit-zero", "-o", out], p["detect"], 6),
             ("eval", ["eval", p["eval"], "-r", rules, "-o", out], p["eval"], 6),
             ("observability", ["observability", p["fo"], "-o", out], p["fo"], 2)]
    for name, args, src, out_cols in cases:
        flo = min((floor(src, out_cols, os.path.join(tmp, f"floor{ext}")) for _ in range(2)), key=lambda r: r[1])
        # eval's floor as issue 31 states it: the read+write floor plus fdd's kernel in this process
        ker = min((kernel_floor(src, rules) for _ in range(2)), key=lambda r: r[1]) if name == "eval" else None
        for label, tree in trees.items():
            fdd = min((run_fdd(args, tree)[:2] for _ in range(2)), key=lambda r: r[1])
            warm = run_warm(args, tree)
            print(f"{name + label:14s} {ext[1:]:7s} fdd {rows / fdd[1]:10,.0f} rows/CPU-s (wall {fdd[0]:5.2f} s)   polars "
                  f"read+write floor {rows / flo[1]:10,.0f} rows/CPU-s (wall {flo[0]:5.2f} s)   "
                  f"fdd/floor CPU {fdd[1] / flo[1]:.2f}x, wall {fdd[0] / flo[0]:.2f}x   without start-up "
                  f"{warm[1]:.2f} CPU-s ({warm[0]:.2f} s wall): {warm[1] / flo[1]:.2f}x CPU, "
                  f"{warm[0] / flo[0]:.2f}x wall; load {os.getloadavg()[0]:.1f}", flush=True)
            if ker is not None:
                both = (flo[0] + ker[0], flo[1] + ker[1])
                print(f"{'':14s} {ext[1:]:7s} floor + in-process kernel ({ker[1]:.2f} CPU-s, {ker[0]:.2f} s wall): "
                      f"{both[1]:.2f} CPU-s ({both[0]:.2f} s wall)   fdd/(floor+kernel) CPU {fdd[1] / both[1]:.2f}x, "
                      f"wall {fdd[0] / both[0]:.2f}x   without start-up {warm[1] / both[1]:.2f}x CPU, "
                      f"{warm[0] / both[0]:.2f}x wall", flush=True)


def bench_memory(tmp: str, sizes: list[int], trees: dict[str, Path]) -> None:
    rules = str(REPO / "specs" / "motor_bearing.yaml")
    for rows in sizes:
        p = inputs(tmp, rows, ".csv")
        floors = {key: floor(p[key], out_cols, os.path.join(tmp, "floor.csv")) for key, out_cols in
                  (("detect", 6), ("eval", 6), ("fo", 2))}
        ker = kernel_floor(p["eval"], rules)
        for label, tree in trees.items():
            t_fo, c_fo, rss_fo = run_fdd(["observability", p["fo"], "-o", os.path.join(tmp, "fo_out.csv")], tree)
            t_ev, c_ev, rss_ev = run_fdd(["eval", p["eval"], "-r", rules, "-o", os.path.join(tmp, "ev_out.csv")], tree)
            t_de, c_de, rss_de = run_fdd(["detect", p["detect"], "-m", p["monitor"], "--exit-zero", "-o",
                                          os.path.join(tmp, "de_out.csv")], tree)
            print(f"peak RSS{label}  {rows:>12,} rows   observability (10 places) {rss_fo:6.0f} MB ({t_fo:5.1f} s)   "
                  f"eval {rss_ev:6.0f} MB ({t_ev:5.1f} s)   detect {rss_de:6.0f} MB ({t_de:5.1f} s)")
            # the same runs against the floor of the same file: fdd's start-up is then a small share
            for name, key, (wall, cpu) in (("detect", "detect", (t_de, c_de)), ("eval", "eval", (t_ev, c_ev)),
                                           ("observability", "fo", (t_fo, c_fo))):
                flo = floors[key]
                print(f"  {name + label:14s} {rows:>12,} rows   fdd {rows / wall:10,.0f} rows/s wall ({cpu:6.2f} CPU-s)   "
                      f"floor {flo[1]:6.2f} CPU-s ({flo[0]:5.2f} s)   fdd/floor CPU {cpu / flo[1]:.2f}x, "
                      f"wall {wall / flo[0]:.2f}x; load {os.getloadavg()[0]:.1f}", flush=True)
                if name == "eval":
                    both = (flo[0] + ker[0], flo[1] + ker[1])
                    print(f"  {'':14s} {rows:>12,} rows   floor + in-process kernel {both[1]:6.2f} CPU-s ({both[0]:5.2f} s)"
                          f"   fdd/(floor+kernel) CPU {cpu / both[1]:.2f}x, wall {wall / both[0]:.2f}x", flush=True)
        for name in ("fo", "eval", "detect"):
            os.unlink(p[name])


def bench_latency(n: int) -> None:
    rules = str(REPO / "specs" / "motor_bearing.yaml")
    proc = subprocess.Popen(FDD + ["eval", "-", "-r", rules, "--follow"], env=ENV, cwd=REPO,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdin.write(b"speed_residual,current_residual,zero_bearing,bearing\n")
    proc.stdin.flush()
    lat = []
    for k in range(n + 1):
        t0 = time.perf_counter()
        proc.stdin.write(f"{(k % 7) / 10},0.2,0.5,0.5\n".encode())
        proc.stdin.flush()
        if k == 0:
            proc.stdout.readline()  # the header, written with the first result
        proc.stdout.readline()
        if k:  # the first row also pays the start-up (numba kernels loading)
            lat.append(time.perf_counter() - t0)
        time.sleep(0.02)
    proc.stdin.close()
    proc.wait()
    print(f"--follow eval latency over {n} rows: median {1e3 * statistics.median(lat):.1f} ms, "
          f"worst {1e3 * max(lat):.1f} ms (row written -> its result read)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--mem-rows", default="3000000,10000000")
    ap.add_argument("--latency-rows", type=int, default=50)
    ap.add_argument("--no-mem", action="store_true")
    ap.add_argument("--tree", type=Path, help="another checkout whose fdd runs beside this one (before/after)")
    args = ap.parse_args()
    trees = {"": REPO} if args.tree is None else {"": REPO, f" [{args.tree.name}]": args.tree.resolve()}
    print("load average at the start: %.2f %.2f %.2f (1, 5, 15 min; %d cores)" % (*os.getloadavg(), os.cpu_count()))
    with tempfile.TemporaryDirectory(prefix="fdd-bench-io.") as tmp:
        for ext in (".csv", ".parquet"):
            bench_e2e(tmp, args.rows, ext, trees)
        bench_latency(args.latency_rows)
        if not args.no_mem:
            bench_memory(tmp, [int(x) for x in args.mem_rows.split(",")], trees)
    print("load average at the end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
