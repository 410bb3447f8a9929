"""Modular diagnosability of a chain of components: fdd's modular test, the same question on the full product,
and libFAUDES' IsModularDiagnosable, same plants, same run.

Component i of k has n states in a ring: 0 -s_{i-1}-> 1 -p_i-> 2 … -p_i-> n-1 -s_i-> 0 (component 0 starts
with p_0, the last one closes with p_i), s_i shared with component i+1; its unobservable fault f_i leaves
state 1 for a faulty state that shows z_i and rejoins at n-1 (every component diagnosable), or, without
the signature (--quiet), shows p_i like a sound step and rejoins at 2 (no component diagnosable). The full
product has up to n^k states; each modular check has the component's n states times the others'
abstractions onto their shared events.
libFAUDES runs in a subprocess on the .gen files it wrote, with a time limit (--faudes-timeout).

Run: python bench/bench_modular.py [--k 2,3,4,5] [--n 8] [--quiet] [--faudes-timeout 120] [--max-product 20000]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ORACLE = """
import sys, time, faudes
gv, kv = faudes.SystemVector(), faudes.GeneratorVector()
for p in sys.argv[1].split(","):
    gv.Append(faudes.System(p))
for p in sys.argv[2].split(","):
    kv.Append(faudes.Generator(p))
t = time.perf_counter()
v = faudes.IsModularDiagnosable(gv, kv)
print(int(bool(v)), time.perf_counter() - t)
"""


def component(i: int, k: int, n: int, quiet: bool):
    """Edges, events and unobservable events of component i (states '0'..'n-1' and 'x')."""
    first = f"p{i}" if i == 0 else f"s{i - 1}"
    last = f"p{i}" if i == k - 1 else f"s{i}"
    edges = [("0", first, "1")] + [(str(x), f"p{i}", str(x + 1)) for x in range(1, n - 1)] + [(str(n - 1), last, "0")]
    edges += [("1", f"f{i}", "x"), ("x", f"p{i}", "2") if quiet else ("x", f"z{i}", str(n - 1))]
    events = sorted({e for _, e, _ in edges})
    return edges, events, {f"f{i}"}


def write(tmp: Path, i: int, edges, events, unobs):
    import faudes

    paths = []
    for kind, es in (("g", edges), ("k", [x for x in edges if x[1] not in unobs])):
        g = faudes.System()
        for e in events:
            g.InsEvent(e)
            if kind == "g" and e in unobs:
                g.ClrObservable(e)
        for s in sorted({a for a, _, _ in edges} | {b for _, _, b in edges}):
            g.InsState(s)
        for a, e, b in es:
            g.SetTransition(a, e, b)
        g.SetInitState("0")
        path = tmp / f"{kind}{i}.gen"
        g.Write(str(path))
        paths.append(str(path))
    return paths


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--k", default="2,3,4,5")
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--faudes-timeout", type=float, default=120)
    ap.add_argument("--max-product", type=int, default=20_000,
                    help="skip the check on the full product above this many product states (n^k)")
    args = ap.parse_args()
    from fddcli.des.codiagnosability import search_problem, site_bits
    from fddcli.des.gen import read_gen
    from fddcli.des.language import spec_problem
    from fddcli.des.modular import lift, modular_diagnosability, parallel
    from fddcli.errors import DataError

    warm = [read_gen(write(Path(tempfile.mkdtemp()), i, *component(i, 2, 3, False))[0]).with_overrides(
        faults=[f"f{i}"]) for i in range(2)]
    modular_diagnosability(warm)       # compile the verifier before timing
    print("| k | product states | modular verdict | fdd modular | largest check | fdd on the product | "
          "libFAUDES | product / modular | libFAUDES / modular |")
    print("|---:|---:|---|---:|---:|---:|---:|---:|---:|")
    for k in [int(x) for x in args.k.split(",")]:
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            gs, ks = [], []
            for i in range(k):
                g, kk = write(tmp, i, *component(i, k, args.n, args.quiet))
                gs.append(g)
                ks.append(kk)
            comps = [read_gen(g).with_overrides(faults=[f"f{i}"]) for i, g in enumerate(gs)]
            specs = [read_gen(p) for p in ks]
            t = time.perf_counter()
            v = modular_diagnosability(comps, specs)
            t_mod = time.perf_counter() - t
            largest = max(c["verification_states"] for c in v.components)
            t = time.perf_counter()
            full, refused = args.n ** k, False
            for c, kk in (zip(comps, specs) if args.n ** k <= args.max_product else ()):
                obs = {e for e, o in zip(c.events, c.observable) if o}
                g = parallel(comps, obs, "G")
                full = g.n_places
                bits = site_bits(g, {"c": tuple(e for e in g.events if e in obs)})
                try:
                    search_problem(spec_problem(g, lift(kk, g.events)), bits, 1, g.n_events, "G", False)
                except DataError:
                    refused = True
                    break
            t_full = time.perf_counter() - t
            try:
                out = subprocess.run([sys.executable, "-c", ORACLE, ",".join(gs), ",".join(ks)], capture_output=True,
                                     text=True, timeout=args.faudes_timeout, check=True).stdout.split()
                t_lib = float(out[1])
                lib = f"{t_lib:.3f} s" + ("" if (out[0] == "1") is v.diagnosable else " (other verdict)")
                ratio = f"{t_lib / t_mod:.2f}×"
            except subprocess.TimeoutExpired:
                lib, ratio = f"> {args.faudes_timeout:.0f} s (stopped)", f"> {args.faudes_timeout / t_mod:.0f}×"
            except subprocess.CalledProcessError as exc:
                lib, ratio = f"crashed (exit {exc.returncode})", "–"
            product = (f"refused after {t_full:.1f} s (verifier > 1 GiB)" if refused else f"{t_full:.3f} s"
                       if full <= args.max_product else "not run")
            print(f"| {k} | {full:,} | {v.verdict} | {t_mod:.3f} s | {largest:,} | {product} | {lib} | "
                  f"{'–' if refused or full > args.max_product else f'{t_full / t_mod:.2f}×'} | {ratio} |", flush=True)


if __name__ == "__main__":
    main()
