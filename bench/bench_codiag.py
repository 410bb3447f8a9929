"""Co-diagnosability of 2 sites: fdd's on-the-fly verifier beside libFAUDES' IsCoDiagnosable, same plants, same run.

Plants: a deterministic live normal part over the observable events a, b, c with a few
unobservable normal steps u (to higher states only), entered by the unobservable fault f into a
faulty part of the same shape whose cycles show 's' (seen by site A only) or 't' (site B only)
when ``signature``, and the normal events otherwise. Sites (--layout): 'narrow', A observes a, b,
s and B b, c, t (each copy moves alone on the event its site misses: the verifier grows like
|X|³); 'wide', A observes a, b, c, s and B a, b, c, t (the copies move alone on u only).
libFAUDES gets the same plant written to a .gen file by libFAUDES itself, and K = the plant without
f; it runs in a subprocess (its time limit: --faudes-timeout; an unlimited stack, which its
recursive SCC search needs) so that its peak RSS is its own.
fdd's memory is its verifier table, successor arena and search levels (Verdict.memory_bytes, the
largest search's); the process peak RSS of both is printed too.

Run: python bench/bench_codiag.py [--sizes 100,300,1000] [--layout narrow,wide] [--signature no,yes]
     [--faudes-timeout 300]
"""
from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

EVENTS = ("a", "b", "c", "f", "s", "t", "u")
OBS = ("a", "b", "c", "s", "t")
#: two site layouts: 'narrow' (each site misses one normal event) and 'wide' (both see a, b, c)
LAYOUTS = {"narrow": {"A": ("a", "b", "s"), "B": ("b", "c", "t")},
           "wide": {"A": ("a", "b", "c", "s"), "B": ("a", "b", "c", "t")}}


def plant(n: int, seed: int, signature: bool):
    rng = np.random.default_rng(seed)
    k = n // 2
    edges, seen = [], set()
    for x in range(n):
        lo, hi = (0, k) if x < k else (k, n)
        for e in rng.choice(["a", "b", "c"], size=int(rng.integers(1, 4)), replace=False):
            y = int(rng.integers(lo, hi))
            if signature and x >= k and y <= x:
                e = "s" if y % 2 == 0 else "t"
            if (x, e) not in seen:
                seen.add((x, e))
                edges.append((x, str(e), y))
        if x + 1 < hi and rng.random() < 0.05:
            edges.append((x, "u", int(rng.integers(x + 1, hi))))
    for _ in range(max(1, k // 50)):
        edges.append((int(rng.integers(0, k)), "f", int(rng.integers(k, n))))
    uniq, out = set(), []
    for x, e, y in edges:
        if (x, e) not in uniq:
            uniq.add((x, e))
            out.append((str(x), e, str(y)))
    return out


FAUDES_CHILD = r"""
import json, resource, sys, time
import faudes
g = faudes.System(sys.argv[1]); k = faudes.System(sys.argv[2])
av = faudes.EventSetVector()
for events in json.loads(sys.argv[3]):
    es = faudes.EventSet()
    for e in events:
        es.Insert(e)
    av.Append(es)
t, c = time.perf_counter(), time.process_time()
ok = bool(faudes.IsCoDiagnosable(g, k, av))
print(json.dumps({"ok": ok, "seconds": time.perf_counter() - t, "cpu": time.process_time() - c,
                  "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))
"""


def write_gen(edges, n, path, drop=()):
    import faudes

    g = faudes.System()
    for e in EVENTS:
        g.InsEvent(e)
        if e not in OBS:
            g.ClrObservable(e)
    for i in range(n):
        g.InsState("s" + str(i))
    for x, e, y in edges:
        if e not in drop:
            g.SetTransition("s" + x, e, "s" + y)
    g.SetInitState("s0")
    g.Write(str(path))


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _times(r: float) -> str:
    """A speed ratio libFAUDES / fdd (below 1: libFAUDES is faster)."""
    return f"{r:,.0f}×" if r >= 10 else f"{r:.2f}×"


def _unlimited_stack() -> None:
    # libFAUDES' SCC search (SearchScc) recurses once per verifier state: with the default 8 MiB
    # stack IsCoDiagnosable dies of a segmentation fault on a 100-state plant of this family
    resource.setrlimit(resource.RLIMIT_STACK, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="100,300,1000")
    ap.add_argument("--layout", default="narrow,wide")
    ap.add_argument("--faudes-timeout", type=float, default=300.0, help="libFAUDES' wall-clock limit per plant")
    ap.add_argument("--signature", default="no,yes", help="the faulty part without / with signature events")
    args = ap.parse_args()
    from fddcli.errors import DataError
    from fddcli.des.codiagnosability import codiagnosability
    from fddcli.des.gen import read_gen

    # compile (numba caches) before timing
    warm = plant(20, 0, True)
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "w.gen"
        write_gen(warm, 20, p)
        codiagnosability(read_gen(str(p)).with_overrides(faults=["f"]), LAYOUTS["narrow"])
        # times are wall (CPU) seconds, the ratio libFAUDES / fdd by CPU: the machine is shared
        print("| sites | states | signature | verdict | fdd | verifier states | fdd memory | libFAUDES | "
              "libFAUDES RSS | ratio |")
        print("|---|---:|---|---|---:|---:|---:|---:|---:|---:|")
        for layout, n, signature in [(lay, int(s), sig) for lay in args.layout.split(",")
                                     for s in args.sizes.split(",")
                                     for sig in [x == "yes" for x in args.signature.split(",")]]:
            sites = LAYOUTS[layout]
            edges = plant(n, n, signature)
            g, k = Path(tmp) / f"g{n}.gen", Path(tmp) / f"k{n}.gen"
            write_gen(edges, n, g)
            write_gen(edges, n, k, drop=("f",))
            auto = read_gen(str(g)).with_overrides(faults=["f"])
            t, c = time.perf_counter(), time.process_time()
            try:
                v = codiagnosability(auto, sites)
            except DataError as exc:     # beyond the table's bound: refused, in bounded memory
                print(f"| {layout} | {n:,} | {'yes' if signature else 'no'} | refused after "
                      f"{time.perf_counter() - t:.0f} s: {exc} | | | | | | |", flush=True)
                continue
            ours, ours_cpu = time.perf_counter() - t, time.process_time() - c
            c0 = _cpu_children()
            try:
                proc = subprocess.run([sys.executable, "-c", FAUDES_CHILD, str(g), str(k),
                                       json.dumps(list(sites.values()))], capture_output=True, text=True,
                                      timeout=args.faudes_timeout, preexec_fn=_unlimited_stack)
                if proc.returncode != 0:
                    raise RuntimeError(f"crashed (exit {proc.returncode})")
                lib = json.loads(proc.stdout.strip().splitlines()[-1])
                agree = "" if lib["ok"] is v.diagnosable else " (DISAGREE)"
                cpu = lib["cpu"]
                theirs = f"{lib['seconds']:.2f} s ({cpu:.2f} s){agree}"
                rss = f"{lib['rss'] / 2**20:.0f} MiB"
                ratio = _times(cpu / ours_cpu)
            except subprocess.TimeoutExpired:     # its CPU includes the ~1 s start and file reading
                cpu = _cpu_children() - c0
                theirs, rss, ratio = f"> {args.faudes_timeout:.0f} s ({cpu:.0f} s, stopped)", "-", \
                    "> " + _times(cpu / ours_cpu)
            except RuntimeError as exc:
                theirs, rss, ratio = str(exc), "-", "-"
            print(f"| {layout} | {n:,} | {'yes' if signature else 'no'} | {v.verdict} | {ours:.2f} s ({ours_cpu:.2f} s) | "
                  f"{v.verifier_states:,} | {v.memory_bytes / 2**20:.1f} MiB | {theirs} | {rss} | {ratio} |",
                  flush=True)
    print(f"fdd process peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**10:.0f} MiB")


if __name__ == "__main__":
    main()
