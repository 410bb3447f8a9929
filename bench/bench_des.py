"""Throughput of the discrete-event kernels, each beside a baseline measured in the same run.

* FDES evolution, 1,000,000 steps of a 6-place / 16-event model: the compiled kernel (events
  collapsed into one matrix per step) vs the previous per-element numba loop and the numpy
  reference, with fuzzy (all 16 events active) and crisp (one-hot) sequences;
* FO (eq 4-31) over 1,000,000 rows x 10 places, closed form vs the literal W(q) composition;
* diagnosability of a 1,000-state automaton by the verifier vs the Sampath diagnoser on the
  same family (whose size doubles with every two more plant states);
* diagnosability of random live automata (tests/des_factory.py: 6 events, with and without an
  observable fault signature) by fdd vs libFAUDES' IsEventDiagnosable (the `faudes` package) on
  the same automata, written to a .gen file by libFAUDES itself; fdd both in-process and as a whole
  `fdd diagnosability FILE --faults f` process; then fdd alone up to 10,000 states (the issue's
  goal: under 10 s), with verifier states reached and memory.

Run: python bench/bench_des.py [--faudes-sizes 50,100,150] [--scale-sizes 1000,3000,10000] [--only-diagnosability]
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fddcli.des.diagnosability import diagnosability
from fddcli.des.diagnoser import build_diagnoser
from fddcli.des.evolve import evolve, evolve_reference
from fddcli.des.model import from_edges
from fddcli.des.observability import fo_reference, fuzzy_observability


def per_element_kernel():
    """The evolution kernel before the collapse (kept here as the 'before' of the benchmark):
    four nested loops over steps, events, source and target places, indexing 3-d arrays."""
    import numba

    @numba.njit(cache=True)
    def run(structure, q0, mu, code, out):
        m, n, _ = structure.shape
        bsz, tlen, _ = mu.shape
        for b in range(bsz):
            for j in range(n):
                out[b, 0, j] = q0[b, j]
            for k in range(tlen):
                for j in range(n):
                    out[b, k + 1, j] = 0.0
                for e in range(m):
                    w = mu[b, k, e]
                    if w <= 0.0:
                        continue
                    for i in range(n):
                        qi = out[b, k, i]
                        if qi <= 0.0:
                            continue
                        a = min(qi, w) if code == 0 else qi * w
                        for j in range(n):
                            f = structure[e, i, j]
                            if f > 0.0:
                                v = min(a, f) if code == 0 else a * f
                                if v > out[b, k + 1, j]:
                                    out[b, k + 1, j] = v
        return out

    def evolve_before(structure, q0, mu, composition="max-min"):
        out = np.empty((1, mu.shape[0] + 1, len(q0)))
        run(structure, q0[None], mu[None], 0 if composition == "max-min" else 1, out)
        return out[0]

    return evolve_before


def best_of(k, fn, *args):
    """Smallest CPU time of the process over k runs (single-threaded kernels on a shared machine,
    where wall time also counts the time other processes hold the core)."""
    out, best = None, float("inf")
    for _ in range(k):
        t = time.process_time()
        out = fn(*args)
        best = min(best, time.process_time() - t)
    return out, best


def timed(fn, *args):
    t = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - t


def family(n: int):
    """Chain 0 -u-> 1 -a-> 2 -a|b-> ... -> n-1 -a|b-> 0 with a|b self-loops at 0 (u unobservable):
    the observer must remember the last n-2 symbols (2^(n-2) estimates). The fault f leads to a copy
    of the chain that emits c once per lap, so the plant (2n states) is diagnosable."""
    edges = [("0", "a", "0"), ("0", "b", "0"), ("0", "u", "1"), ("1", "a", "2")]
    edges += [(str(i), e, str(i + 1)) for i in range(2, n - 1) for e in "ab"]
    edges += [(str(n - 1), e, "0") for e in "ab"]
    edges += [("0", "f", "F0"), ("F0", "u", "F1"), ("F1", "a", "F2")]
    edges += [(f"F{i}", e, f"F{i + 1}") for i in range(2, n - 1) for e in "ab"]
    edges += [(f"F{n - 1}", "c", "F0")]
    states = [str(i) for i in range(n)] + [f"F{i}" for i in range(n)]
    events = ["a", "b", "c", "f", "u"]
    return from_edges(states, events, edges, ["0"], [e in "abc" for e in events],
                      [e if e == "f" else None for e in events])


REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))   # tests/des_factory.py draws the random automata


def _random(n: int, signature: bool):
    from des_factory import EVENTS, UNOBSERVABLE, random_live

    edges = random_live(n, 1, signature)
    return edges, from_edges([str(i) for i in range(n)], EVENTS, edges, ["0"],
                             [e not in UNOBSERVABLE for e in EVENTS], [e if e == "f" else None for e in EVENTS])


def bench_faudes(sizes) -> None:
    """fdd vs libFAUDES IsEventDiagnosable on the same random live automata, side by side."""
    if not _has_faudes():
        print("libFAUDES baseline skipped: the 'faudes' package is not installed (pip install -e '.[test]')")
        return
    from des_factory import faudes_diagnosable, faudes_system

    print("CPU seconds; ratio = libFAUDES / fdd in-process (the process adds Python, numpy, scipy and numba start-up)")
    print(f"{'states':>7} {'signature':>9} {'verdict':>16} {'libFAUDES s':>12} {'fdd s':>9} {'fdd process s':>14} "
          f"{'ratio':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            for signature in (False, True):
                edges, auto = _random(n, signature)
                g = faudes_system(edges)
                path = Path(tmp) / f"r{n}.gen"
                g.Write(str(path))
                t = time.process_time()
                ref = faudes_diagnosable(g)
                t_ref = time.process_time() - t
                v, t_fdd = best_of(3, diagnosability, auto)
                import resource

                c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                run = subprocess.run([sys.executable, "-m", "fddcli", "diagnosability", str(path), "--faults", "f"],
                                     capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(REPO)})
                c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t_proc = (c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime)
                same = run.stdout.strip() == ("diagnosable" if ref else "not-diagnosable") == v.verdict
                print(f"{n:7d} {str(signature):>9} {v.verdict:>16} {t_ref:12.3f} {t_fdd:9.4f} {t_proc:14.2f} "
                      f"{t_ref / max(t_fdd, 1e-6):7.0f}x{'' if same else '  VERDICTS DIFFER'}")


def bench_scale(sizes) -> None:
    """fdd alone on large random live automata: CPU time, verifier states reached, memory."""
    diagnosability(_random(20, True)[1])   # load the compiled search outside the timing
    for n in sizes:
        for signature in (False, True):
            _, auto = _random(n, signature)
            v, t = best_of(1, diagnosability, auto)
            print(f"fdd diagnosability {n:6d} states, signature {str(signature):5}: {v.verdict:16} "
                  f"{t:7.2f} s CPU, {v.verifier_states:11,} verifier states reached, "
                  f"{v.memory_bytes / 2**20:7.1f} MiB (bitsets + stack)")
    if sizes and _has_faudes():
        # the whole process on the largest plant, as libFAUDES writes it
        import resource

        from des_factory import faudes_system

        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "big.gen"
            faudes_system(_random(max(sizes), True)[0]).Write(str(path))
            c0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
            run = subprocess.run([sys.executable, "-m", "fddcli", "diagnosability", str(path), "--faults", "f"],
                                 capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(REPO)})
            wall, c1 = time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_CHILDREN)
            print(f"fdd diagnosability FILE --faults f, {max(sizes)} states written by libFAUDES: "
                  f"{run.stdout.strip()}, {(c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime):.2f} s CPU, "
                  f"{wall:.2f} s wall, peak RSS {c1.ru_maxrss / 1024:.0f} MiB")


def _has_faudes() -> bool:
    try:
        import faudes  # noqa: F401
    except ImportError:
        return False
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--faudes-sizes", default="50,100,150",
                    help="states of the automata checked by both tools (libFAUDES takes ~30 s at 200)")
    ap.add_argument("--scale-sizes", default="1000,3000,10000", help="states of the automata fdd checks alone")
    ap.add_argument("--only-diagnosability", action="store_true", help="skip the FDES/FO kernel benchmarks")
    args = ap.parse_args()
    if not args.only_diagnosability:
        kernels()
    bench_faudes([int(x) for x in args.faudes_sizes.split(",") if x])
    bench_scale([int(x) for x in args.scale_sizes.split(",") if x])


def kernels() -> None:
    rng = np.random.default_rng(0)
    s = (rng.random((16, 6, 6)) < 0.3) * rng.random((16, 6, 6))
    # a crisp sequence on s soon hits an event with no transition from the current places and the
    # state dies (every membership 0, which both kernels then skip); one permutation per event with
    # degree 1 keeps a crisp run alive
    live = s.copy()
    for e in range(16):
        live[e, np.arange(6), rng.permutation(6)] = 1.0
    q0 = rng.random(6)
    steps = 1_000_000
    fuzzy = rng.dirichlet(np.ones(16), size=steps)
    crisp = np.eye(16)[rng.integers(0, 16, steps)]
    before = per_element_kernel()
    ref_steps = 20_000
    cases = [("max-min", "fuzzy, all 16 events active", s, fuzzy),
             ("max-min", "crisp, one event per step", live, crisp),
             ("max-product", "fuzzy, all 16 events active", s, fuzzy),
             ("max-product", "crisp, one event per step", live, crisp)]
    for comp, label, model, mu in cases:
        evolve(model, q0, mu[:10], comp)    # compile (or load the cache) outside the timing
        before(model, q0, mu[:10], comp)
        out, t_fast = best_of(5, evolve, model, q0, mu, comp)
        old, t_old = best_of(5, before, model, q0, mu, comp)
        ref, t_ref = best_of(1, evolve_reference, model, q0[None], mu[None, :ref_steps], comp)
        same = np.array_equal(out[: ref_steps + 1], ref[0]) and np.allclose(out, old, rtol=0, atol=1e-15)
        dead = np.mean(out.max(axis=1) == 0)
        r_fast, r_old, r_ref = steps / t_fast, steps / t_old, ref_steps / t_ref
        print(f"FDES evolution 6 places x 16 events, {comp}, {label}: {r_fast:,.0f} steps/s "
              f"({t_fast:.2f} s CPU); previous kernel {r_old:,.0f} steps/s ({r_fast / r_old:,.1f}x); numpy "
              f"reference {r_ref:,.0f} steps/s ({r_fast / r_ref:,.0f}x); same states: {same}; "
              f"dead steps {dead:.1%}")

    q = rng.random((1_000_000, 10))
    _, t_fo = timed(fuzzy_observability, q)
    ref_rows = 100_000
    _, t_fo_ref = timed(fo_reference, q[:ref_rows])
    f_fast, f_ref = len(q) / t_fo, ref_rows / t_fo_ref
    print(f"FO (eq 4-31) 1,000,000 rows x 10 places: {t_fo:.3f} s = {f_fast:,.0f} rows/s; literal W(q) "
          f"composition {f_ref:,.0f} rows/s; ratio {f_fast / f_ref:,.1f}x")

    big = family(500)
    v, t_ver = timed(diagnosability, big)
    print(f"verifier on {big.n_places} states: {v.verdict}, {v.verifier_states:,} verifier states, {t_ver:.2f} s")
    for n in (8, 10, 12, 14, 16):
        a = family(n)
        v, t_v = timed(diagnosability, a)
        d, t_d = timed(build_diagnoser, a, 1_000_000)
        print(f"  family n={n:3d} ({a.n_places:3d} states): verifier {t_v * 1e3:8.1f} ms "
              f"({v.verifier_states:5d} states, {v.verdict}); diagnoser {t_d * 1e3:9.1f} ms "
              f"({len(d.states):6d} states); ratio {t_d / t_v:,.1f}x")


if __name__ == "__main__":
    main()
