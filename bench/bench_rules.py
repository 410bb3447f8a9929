"""Compiled rule-base throughput: the bearing FDES (Appendix B) on 1,000,000 random inputs.

Measures fdd's compiled engine (``fdd eval``'s kernel: numba, one core) on the
73-rule, 4-input, 2-output bearing FDES rule base of ``specs/motor_bearing.yaml``
(centroid over a 101-point universe), and in the same run scikit-fuzzy's
``ControlSystemSimulation`` with the same rules on a subset, one sample at a
time; prints samples/s of both and their ratio.  Also checks that both agree.

The second baseline is pyfuzzylite 8's vectorised engine (GPL-3, never
imported by fdd; its wheel installed alone by tests/oracles.py, since it
declares numpy<2) on the same rule base written as
``.fll``: fuzzylite semantics (centroid over 101 midpoints), so it is compared
with fdd's fuzzylite-semantics kernel on that ``.fll`` (same numbers, to
1e-9), and both rates are printed beside the MATLAB-semantics one.  fdd's
fuzzylite kernel runs on all ``--samples`` (as the MATLAB one), pyfuzzylite
on ``--fuzzylite-samples`` (its arrays grow with rules x resolution x samples).

Ratios print with two significant digits below 10 (``0.42x``), whole above.

    python bench/bench_rules.py [--samples N] [--skfuzzy-samples M] [--fuzzylite-samples K] [--repeats R]
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from skfuzzy_oracle import control_simulation  # noqa: E402

from fddcli.compile.check import check_fuzzy, load_fuzzy  # noqa: E402
from fddcli.compile.program import compile_system  # noqa: E402

SPEC = Path(__file__).resolve().parent.parent / "specs" / "motor_bearing.yaml"


def ratio(r: float) -> str:
    """A ratio for the report: two significant digits below 10 (``0.42x``, ``2.4x``), whole numbers above."""
    return f"{r:.2g}x" if r < 10 else f"{r:,.0f}x"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1_000_000)
    ap.add_argument("--skfuzzy-samples", type=int, default=200)
    ap.add_argument("--fuzzylite-samples", type=int, default=5_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    checked = check_fuzzy(load_fuzzy(str(SPEC)))["fdes"]
    program = compile_system(checked)
    lo = np.array([v.range[0] for v in checked.system.inputs])
    hi = np.array([v.range[1] for v in checked.system.inputs])
    X = np.random.default_rng(0).uniform(lo, hi, (args.samples, len(lo)))
    print(f"bearing FDES: {len(checked.rules)} rules, {len(lo)} inputs, {len(checked.system.outputs)} outputs, "
          f"{checked.system.resolution}-point universe")

    import fddcli.compile.kernels  # noqa: F401  (numba loaded: evaluate() runs the kernel at any size)

    program.evaluate(X[:100])  # numba compilation (or disk cache load) before the clock
    best = float("inf")
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        Y = program.evaluate(X)
        best = min(best, time.perf_counter() - t0)
    fdd_rate = args.samples / best
    print(f"fdd compiled engine:   {fdd_rate:>14,.0f} samples/s  ({args.samples:,} samples, best of {args.repeats})")

    pyfuzzylite_baseline(checked, X, fdd_rate, args.fuzzylite_samples, args.repeats)

    try:
        sim = control_simulation(checked)
    except ImportError:
        print("scikit-fuzzy control API: skipped (not installed)")
        return
    n = args.skfuzzy_samples
    names = [v.name for v in checked.system.inputs]
    outs = [v.name for v in checked.system.outputs]
    ref = np.empty((n, len(outs)))
    skipped = 0
    t0 = time.perf_counter()
    for i in range(n):
        for j, name in enumerate(names):
            sim.input[name] = X[i, j]
        try:
            sim.compute()
            ref[i] = [sim.output[o] for o in outs]
        except (ValueError, KeyError):  # scikit-fuzzy raises when no rule fires
            ref[i] = np.nan
            skipped += 1
    sk_rate = n / (time.perf_counter() - t0)
    ok = ~np.isnan(ref[:, 0])
    diff = float(np.abs(ref[ok] - Y[:n][ok]).max()) if ok.any() else float("nan")
    print(f"scikit-fuzzy control:  {sk_rate:>14,.1f} samples/s  ({n} samples, one compute() each; "
          f"{skipped} with no rule fired)")
    print(f"ratio fdd / scikit-fuzzy: {ratio(fdd_rate / sk_rate)}   (max |difference| where both fire: {diff:.2e})")


def pyfuzzylite_baseline(checked, X, fdd_rate: float, n: int, repeats: int) -> None:
    """pyfuzzylite's vectorised engine and fdd's fuzzylite-semantics kernel on the rule base as .fll."""
    # pyfuzzylite 8.0.6 declares numpy<2, so it is in no extra: the tests' oracle installer puts its
    # wheel alone into .pytest_cache/oracles/ (tests/oracles.py) and onto sys.path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from oracles import provide

    why = provide()
    if why:
        print(f"pyfuzzylite: skipped ({why})")
        return
    import fuzzylite as fl
    import tempfile
    import warnings

    from fddcli.fl.program import compile_fl
    from fddcli.rules.fll import write_fll

    text = write_fll("bearing", checked.system, checked.rules)
    engine = fl.FllImporter().from_string(text)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bearing.fll"
        path.write_text(text)
        fl_checked = next(iter(check_fuzzy(load_fuzzy(str(path))).values()))
    program = compile_fl(fl_checked)
    Xn = X[:n]
    best = float("inf")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for _ in range(max(1, repeats // 2)):
            t0 = time.perf_counter()
            for j, var in enumerate(engine.input_variables):
                var.value = Xn[:, j]
            engine.process()
            best = min(best, time.perf_counter() - t0)
    ref = np.column_stack([np.asarray(v.value, dtype=float) for v in engine.output_variables])
    fl_rate = n / best
    program.evaluate(X[:100])  # numba compilation (or disk cache load) before the clock
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        Y = program.evaluate(X)
        best = min(best, time.perf_counter() - t0)
    fdd_fl_rate = len(X) / best
    diff = float(np.nanmax(np.abs(Y[:n] - ref) / np.maximum(np.abs(ref), 1e-300)))
    print(f"fdd, fuzzylite semantics: {fdd_fl_rate:>11,.0f} samples/s  (the rule base as .fll, centroid over "
          f"101 midpoints; {len(X):,} samples, best of {repeats})")
    print(f"pyfuzzylite vectorised:   {fl_rate:>11,.0f} samples/s  ({n:,} samples, one process() of arrays; "
          f"max relative difference to fdd {diff:.1e})")
    print(f"ratio fdd (matlab) / pyfuzzylite: {ratio(fdd_rate / fl_rate)}   "
          f"fdd (fuzzylite) / pyfuzzylite: {ratio(fdd_fl_rate / fl_rate)}   "
          f"fdd (fuzzylite) / fdd (matlab): {ratio(fdd_fl_rate / fdd_rate)}")


if __name__ == "__main__":
    main()
