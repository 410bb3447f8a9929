"""Benchmark of PCA monitoring: ``fdd detect`` streaming and ``fdd pca fit``.

Prints, in one run:

* the statistics kernel (T², SPE, scaled residual, alarm; chunked through
  ``MonitorStream``) in rows/s on ROWS x COLS with a 10-PC monitor, beside a
  scikit-learn ``StandardScaler`` + ``PCA`` + numpy computation of the same
  statistics (when scikit-learn is installed; fdd itself never needs it);
* the CSV reader of the data layer (``fddcli.data.iter_table_chunks``) on CSV_ROWS x COLS:
  polars' parser (the fast path) beside the exact row-by-row parser it falls back to;
* ``fdd detect`` end to end on a CSV file of ROWS x COLS in a subprocess
  (CSV parsing, statistics, CSV writing) with the subprocess' peak RSS;
* the ``fdd pca fit`` kernel on FIT_ROWS x FIT_COLS beside scikit-learn's
  ``PCA.fit``, and ``fdd pca fit`` end to end on that CSV.

Usage: ``python bench/bench_detect.py [--rows 1000000] [--cols 50] [--csv-rows 200000]
[--fit-rows 100000] [--fit-cols 300] [--no-e2e]``
"""
from __future__ import annotations

import argparse
import os

# per-core figures for fdd and the baseline alike (multi-threaded BLAS only adds noise on small GEMMs)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
import subprocess
import sys
import tempfile
import time

import numpy as np

from fddcli.detect.pca import fit_monitor, monitor_yaml
from fddcli.detect.stream import MonitorStream


def correlated(rows, cols, k, seed):
    rng = np.random.default_rng(seed)
    mix = np.random.default_rng(1234).standard_normal((k, cols))
    return rng.standard_normal((rows, k)) @ mix + 0.3 * rng.standard_normal((rows, cols))


def write_csv(path, y, chunk=100_000):
    with open(path, "w") as fh:
        fh.write(",".join(f"x{j}" for j in range(y.shape[1])) + "\n")
        for i in range(0, y.shape[0], chunk):
            np.savetxt(fh, y[i:i + chunk], fmt="%.7g", delimiter=",")


def best(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench_kernel(rows, cols, comps, chunk=65536):
    train = correlated(50_000, cols, comps, 0)
    model = fit_monitor(train, [f"x{j}" for j in range(cols)], 1, comps, None, 0.99, "jackson-mudholkar", "bench")
    data = correlated(rows, cols, comps, 1)

    def fdd():
        stream = MonitorStream(model, "either", 1)
        for i in range(0, rows, chunk):
            stream.push(data[i:i + chunk])

    t_fdd = best(fdd)
    print(f"detect kernel  fdd MonitorStream : {rows / t_fdd:12,.0f} rows/s  ({rows:,} x {cols}, {comps} PCs, "
          f"chunks of {chunk})")
    try:
        from sklearn.decomposition import PCA
        from sklearn.preprocessing import StandardScaler
    except ImportError:
        print("detect kernel  scikit-learn       : not installed (pip install scikit-learn for the baseline)")
        return model
    scaler = StandardScaler().fit(train)
    pca = PCA(comps, svd_solver="full").fit(scaler.transform(train))

    def sk():
        for i in range(0, rows, chunk):
            z = scaler.transform(data[i:i + chunk])
            t = pca.transform(z)
            t2 = np.sum(t ** 2 / pca.explained_variance_, axis=1)
            e = z - pca.inverse_transform(t)
            spe = np.sum(e ** 2, axis=1)
            _ = (t2 > model.t2_limit) | (spe > model.spe_limit)

    t_sk = best(sk)
    print(f"detect kernel  scikit-learn+numpy: {rows / t_sk:12,.0f} rows/s  -> fdd/sklearn = {t_sk / t_fdd:.2f}x")
    return model


def bench_csv(rows, cols, tmp):
    from fddcli.data import iter_table_chunks
    from fddcli.data import read as rd

    path = os.path.join(tmp, "parse.csv")
    write_csv(path, correlated(rows, cols, 10, 4))

    def read():
        return sum(t.data.shape[0] for t in iter_table_chunks(path))

    t_fast = best(read, 2)
    fast = rd.parse_fast
    rd.parse_fast = lambda *a: None          # the exact row-by-row parser alone (what a bad block falls back to)
    try:
        t_slow = best(read, 1)
    finally:
        rd.parse_fast = fast
    print(f"CSV reader     polars fast path  : {rows / t_fast:12,.0f} rows/s  ({rows:,} x {cols}, chunks of 65536)")
    print(f"CSV reader     row-by-row parser : {rows / t_slow:12,.0f} rows/s  -> fast/row-by-row = "
          f"{t_slow / t_fast:.2f}x")


def bench_detect_e2e(model, rows, cols, tmp):
    data = os.path.join(tmp, "data.csv")
    mon = os.path.join(tmp, "m.yaml")
    with open(mon, "w") as fh:
        fh.write(monitor_yaml(model))
    t0 = time.perf_counter()
    write_csv(data, correlated(rows, cols, model.components, 2))
    size = os.path.getsize(data) / 1e6
    print(f"(wrote {size:,.0f} MB of CSV in {time.perf_counter() - t0:.1f} s)")
    args = ["-q", "detect", "-m", mon, data, "--exit-zero"]
    runs = {}
    # the same command in a fresh interpreter: as shipped, and with the CSV fast path switched off
    for label, pre in (("fast path", ""), ("row-by-row", "fio._parse_fast = lambda *a: None; ")):
        # VmHWM, not ru_maxrss: Linux carries ru_maxrss over exec from the forked (large) parent
        code = (f"import sys; import fddcli.data as fio; {pre}from fddcli.cli.app import main; "
                f"rc = main({args!r}); hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM')]; "
                "sys.stderr.write(hwm[0].split()[1]); sys.exit(rc)")
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        wall = time.perf_counter() - t0
        if proc.returncode:
            sys.exit(proc.stderr.decode())
        runs[label] = wall
        peak = int(proc.stderr.decode().strip().splitlines()[-1])
        print(f"fdd detect end to end, {label:10}: {rows / wall:12,.0f} rows/s, {wall:.1f} s, "
              f"peak RSS {peak / 1024:.0f} MB (the CSV is {size:,.0f} MB)")
    print(f"fdd detect end to end: fast path / row-by-row = {runs['row-by-row'] / runs['fast path']:.2f}x")


def bench_fit(rows, cols, comps, tmp, e2e):
    train = correlated(rows, cols, comps, 3)
    names = [f"x{j}" for j in range(cols)]
    t_fdd = best(lambda: fit_monitor(train, names, 1, comps, None, 0.99, "jackson-mudholkar", "bench"), 2)
    print(f"pca fit kernel fdd               : {t_fdd:8.2f} s  ({rows:,} x {cols})")
    try:
        from sklearn.decomposition import PCA
        from sklearn.preprocessing import StandardScaler

        t_sk = best(lambda: PCA(svd_solver="full").fit(StandardScaler().fit_transform(train)), 2)
        print(f"pca fit kernel scikit-learn PCA  : {t_sk:8.2f} s  -> fdd/sklearn = {t_sk / t_fdd:.2f}x")
    except ImportError:
        print("pca fit kernel scikit-learn PCA  : not installed")
    if not e2e:
        return
    path = os.path.join(tmp, "train.csv")
    write_csv(path, train)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "fddcli", "-q", "pca", "fit", path, "--components", str(comps),
                           "-o", os.path.join(tmp, "fit.yaml")], capture_output=True)
    if proc.returncode:
        sys.exit(proc.stderr.decode())
    print(f"fdd pca fit end to end (CSV in)  : {time.perf_counter() - t0:8.2f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--cols", type=int, default=50)
    ap.add_argument("--components", type=int, default=10)
    ap.add_argument("--csv-rows", type=int, default=200_000)
    ap.add_argument("--fit-rows", type=int, default=100_000)
    ap.add_argument("--fit-cols", type=int, default=300)
    ap.add_argument("--no-e2e", action="store_true", help="skip the end-to-end CSV runs")
    args = ap.parse_args()
    print(f"BLAS threads: {os.environ['OPENBLAS_NUM_THREADS']}; load average {os.getloadavg()[0]:.1f} "
          f"on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        model = bench_kernel(args.rows, args.cols, args.components)
        bench_csv(args.csv_rows, args.cols, tmp)
        if not args.no_e2e:
            bench_detect_e2e(model, args.rows, args.cols, tmp)
        bench_fit(args.fit_rows, args.fit_cols, args.components, tmp, not args.no_e2e)


if __name__ == "__main__":
    main()
