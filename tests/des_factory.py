"""Random live automata for the libFAUDES oracle test and bench/bench_des.py.

A plant of ``n`` states: the normal part 0..k-1 and the faulty part k..n-1,
entered only by the unobservable fault ``f``.  Every state has one to three
observable events (``a``, ``b``, ``c``; deterministic per event), so the
language is live; the unobservable normal event ``u`` only goes to a higher
state, so there is no unobservable cycle.  With ``signature`` every edge of
the faulty part that does not go to a higher state is labelled ``s``, an
event the normal part never shows: every faulty cycle then shows ``s`` and
the plant is diagnosable.  Without it the faulty part uses the normal
events and the verdict depends on the draw.
"""
from __future__ import annotations

import numpy as np

EVENTS = ("a", "b", "c", "f", "s", "u")
UNOBSERVABLE = ("f", "u")


def random_live(n: int, seed: int, signature: bool, fault_share: float = 0.5):
    """Edges ``[(from, event, to)]`` over the states '0'..'n-1' (initial '0')."""
    rng = np.random.default_rng(seed)
    k = max(1, min(n - 1, int(round(n * (1 - fault_share)))))
    edges = []
    for x in range(n):
        lo, hi = (0, k) if x < k else (k, n)
        for e in rng.choice(["a", "b", "c"], size=int(rng.integers(1, 4)), replace=False):
            y = int(rng.integers(lo, hi))
            if signature and x >= k and y <= x:
                e = "s"
            edges.append((x, str(e), y))
        if x + 1 < hi and rng.random() < 0.3:
            edges.append((x, "u", int(rng.integers(x + 1, hi))))
    for _ in range(max(1, k // 20)):
        edges.append((int(rng.integers(0, k)), "f", int(rng.integers(k, n))))
    # keep only one edge per (state, event): a deterministic plant
    seen, out = set(), []
    for x, e, y in edges:
        if (x, e) not in seen:
            seen.add((x, e))
            out.append((str(x), e, str(y)))
    return out


def faudes_system(edges, unobservable=UNOBSERVABLE):
    """The same plant as a libFAUDES System (states named as in ``edges``, 's' prefixed)."""
    import faudes

    g = faudes.System()
    for e in EVENTS:
        g.InsEvent(e)
        if e in unobservable:
            g.ClrObservable(e)
    for s in sorted({a for a, _, _ in edges} | {b for _, _, b in edges}, key=int):
        g.InsState("s" + s)
    for a, e, b in edges:
        g.SetTransition("s" + a, e, "s" + b)
    g.SetInitState("s0")
    return g


def faudes_diagnosable(g, faults=("f",)) -> bool:
    """libFAUDES' IsEventDiagnosable with one failure type holding ``faults``."""
    import faudes

    ftm = faudes.FailureTypeMap()
    es = faudes.EventSet()
    for f in faults:
        es.Insert(f)
    ftm.AddFailureTypeMapping("F", es)
    return bool(faudes.IsEventDiagnosable(g, ftm))
