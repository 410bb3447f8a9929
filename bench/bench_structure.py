"""Structural analysis: fdd against faultdiagnosistoolbox's compiled code in the same run.

1. Every shipped plant (specs/*.yaml with ``kind: plant``): building the
   structure from the spec, and the analyses — DM, detectability and
   isolability under the three causalities, MTES and minimal sensor sets —
   fdd vs the toolbox on the same incidence (ratio = fdd / toolbox; the
   issue's target is fdd's analyses under 100 ms per plant). Times are CPU
   time (``time.process_time``, best of 5), which holds on a loaded machine
   where wall time does not.
2. MSO enumeration, each case in its own process so that its peak resident
   memory is its own, fdd's sets checked equal to the toolbox's:
   the helicopter (33 equations, 19,188 sets) and a large generated model,
   :func:`ring_model` (300 equations, 17,014 sets). ``first`` is the first
   call in the process, CPU seconds (fdd: numba imported and its cached kernel loaded;
   the toolbox: its import excluded), ``warm`` the best of two more calls;
   memory is the peak traced by tracemalloc during a warm call (Python and
   numpy allocations) and the growth of the peak RSS over the whole child.
   (A chain of a few hundred unknowns measured at many points, or disjoint
   copies of the helicopter, are not usable here: with a redundancy of tens
   the search of both fdd and the toolbox visits far more sub-models than
   there are MSO sets and neither finishes in minutes.)
3. The default selection of structural residuals: the sets with an
   integral-causality generator found by one matching each against a
   generator computed for every set, the answers checked equal.

Run: python bench/bench_structure.py [--quick]   (needs the [test] extra)
"""
from __future__ import annotations

import glob
import json
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def ring_model(n: int = 300, redundancy: int = 3, seed: int = 0) -> list[list[int]]:
    """A large sparse structure: ``n`` equations in ``n - redundancy`` unknowns, three unknowns each.

    A ring of tanks: equation i links unknowns i and i+1 (mod k, k = n -
    redundancy: a pipe between neighbours, the last ``redundancy`` equations
    a second relation on the first pipes) and one unknown drawn at random (a
    cross-connection), seeded. Its over-determined part is the whole model;
    with n = 300 and redundancy 3 it has 17,014 MSO sets.
    """
    import numpy as np

    rng = np.random.default_rng(seed)
    k = n - redundancy
    rows = []
    for i in range(n):
        r = {i % k, (i + 1) % k}
        while len(r) < 3:
            r.add(int(rng.integers(k)))
        rows.append(sorted(r))
    return rows


CHILD = r"""
import json, resource, sys, time, tracemalloc, warnings
import numpy as np
warnings.filterwarnings("ignore")
sys.path.insert(0, "bench")
which, spec = sys.argv[1], json.loads(sys.argv[2])
if spec["kind"] == "plant":
    from fddcli.structure import load_structure
    rows = [sorted(r) for r in load_structure(spec["path"]).rows]
else:
    from bench_structure import ring_model
    rows = ring_model(**spec["args"])
if which == "fdd":
    from fddcli.structure.mso import mso_sets
    run = lambda: mso_sets(rows, max_sets=10**6)
else:
    import faultdiagnosistoolbox as fdt
    X = np.zeros((len(rows), 1 + max(c for r in rows for c in r)), dtype=np.int64)
    for e, r in enumerate(rows):
        X[e, r] = 1
    m = fdt.DiagnosisModel({"type": "MatrixStruc", "X": X, "F": [], "Z": []})
    run = lambda: sorted(tuple(sorted(int(v) for v in a)) for a in m.MSO())
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.process_time(); sets = run(); first = time.process_time() - t
warm = []
for _ in range(2):
    t = time.process_time(); run(); warm.append(time.process_time() - t)
warm = min(warm)
tracemalloc.start(); run(); traced = tracemalloc.get_traced_memory()[1]; tracemalloc.stop()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"n": len(sets), "first": first, "warm": warm, "traced_mb": traced / 2**20,
                  "grew_mb": (after - before) / 1024, "eqs": len(rows), "hash": hash(tuple(map(tuple, sets)))}))
"""


def child(which: str, spec: dict) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, which, json.dumps(spec)], capture_output=True, text=True,
                         cwd=REPO, timeout=3600)
    if out.returncode:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout)


def plants(repeat: int) -> None:
    import warnings

    import faultdiagnosistoolbox as fdt
    import numpy as np

    from fddcli.structure import isolability as iso
    from fddcli.structure import load_structure
    from fddcli.structure.dm import dm_parts
    from fddcli.structure.mso import mtes_sets
    from fddcli.structure.sensors import sensors_for_detectability

    warnings.filterwarnings("ignore")
    print(f"{'plant':<16} {'eqs':>4} {'build ms':>8} {'fdd ms':>8} {'toolbox ms':>10} {'ratio':>6}")
    for path in sorted(glob.glob(str(REPO / "specs" / "**" / "*.yaml"), recursive=True)):
        if "kind: plant" not in Path(path).read_text():
            continue
        s = load_structure(path)
        rows = [list(r) for r in s.rows]

        def build():
            load_structure(path)

        def ours():
            dm_parts(rows, range(len(s.unknowns)))
            for c in ("mixed", "int", "der"):
                iso.detectable(s, c)
                iso.isolability(s, c)
            mtes_sets(rows, s.fault_rows)
            sensors_for_detectability(s, range(len(s.unknowns)))

        m = fdt.DiagnosisModel({"type": "MatrixStruc", "X": s.X, "F": s.F, "Z": s.Z})

        def theirs():
            m.GetDMParts()
            for c in ("mixed", "int", "der"):
                m.DetectabilityAnalysis(causality=c)
                m.IsolabilityAnalysis(causality=c)
            m.MTES()
            m.SensorPlacementDetectability()

        times = []
        for fn in (build, ours, theirs):
            best = np.inf
            for _ in range(repeat):
                t = time.process_time()
                fn()
                best = min(best, time.process_time() - t)
            times.append(best * 1e3)
        print(f"{Path(path).stem:<16} {len(rows):>4} {times[0]:>8.1f} {times[1]:>8.1f} {times[2]:>10.1f} "
              f"{times[1] / times[2]:>6.2f}")


def msos(quick: bool) -> None:
    cases = [("helicopter", {"kind": "plant", "path": str(REPO / "specs" / "helicopter.yaml")})]
    if not quick:
        cases.append(("ring 300/3", {"kind": "ring", "args": {"n": 300, "redundancy": 3, "seed": 0}}))
    print(f"\n{'MSO model':<12} {'eqs':>4} {'sets':>6} {'fdd first':>9} {'warm s':>7} {'toolbox first':>13} "
          f"{'warm s':>7} {'ratio':>6} {'fdd MB':>14} {'toolbox MB':>14} equal")
    print(f"{'':<12} {'':>4} {'':>6} {'s':>9} {'':>7} {'s':>13} {'':>7} {'warm':>6} {'traced/RSS+':>14} "
          f"{'traced/RSS+':>14}")
    for name, spec in cases:
        a, b = child("fdd", spec), child("toolbox", spec)
        print(f"{name:<12} {a['eqs']:>4} {a['n']:>6} {a['first']:>9.3f} {a['warm']:>7.3f} {b['first']:>13.3f} "
              f"{b['warm']:>7.3f} {a['warm'] / b['warm']:>6.2f} "
              f"{a['traced_mb']:>6.1f}/{a['grew_mb']:>7.1f} {b['traced_mb']:>6.1f}/{b['grew_mb']:>7.1f} "
              f"{a['hash'] == b['hash'] and a['n'] == b['n']}")


def selections(quick: bool) -> None:
    """3. The default selection of structural residuals (``fdd structure resgen`` without --mso): which sets have
    an integral-causality generator, by one matching each (``has_generator``), against the former way, a
    generator computed for every set (``generator``: a DM decomposition per candidate residual equation), on the
    same MSO sets; CPU seconds, the MSO search itself excluded."""
    from fddcli.api.structure import sets, structure
    from fddcli.structure.generators import default_selection, generator, has_generator

    names = ["induction_motor"] + ([] if quick else ["helicopter"])
    print(f"\n{'selection':<16} {'sets':>6} {'generators':>10} {'per set s':>10} {'matching s':>10} {'ratio':>6} "
          "structural selection (before the operating-point test of fdd residuals)")
    for name in names:
        path = str(REPO / "specs" / f"{name}.yaml")
        s, doc = structure(path), sets(path)
        eqs = [[s.equations.index(e) for e in d.equations] for d in doc.sets]
        t = time.process_time()
        old = [generator(s, e)[0] is not None for e in eqs]
        before = time.process_time() - t
        t = time.process_time()
        new = [has_generator(s, e) for e in eqs]
        chosen = default_selection(s, doc)
        after = time.process_time() - t
        if old != new:
            raise SystemExit(f"{name}: the matching test and the generators disagree")
        print(f"{name:<16} {len(eqs):>6} {sum(new):>10} {before:>10.2f} {after:>10.2f} {after / before:>6.3f} "
              + ", ".join(doc.sets[k].name for k in chosen))


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    plants(1 if quick else 5)
    msos(quick)
    selections(quick)
