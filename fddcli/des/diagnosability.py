"""Crisp diagnosability by the verifier (twin-plant) test, in polynomial time.

For each fault class F the verifier pairs a copy of the plant that never
executes an F event (the normal copy) with a copy that tracks whether an F
event has occurred (the faulty copy); observable events move both copies
together, unobservable events move one copy alone (Yoo & Lafortune 2002;
Jiang, Huang, Chandra & Kumar 2001).  The language is F-diagnosable iff no
reachable cycle of the verifier stays in states whose faulty copy is labelled
F — provided the language is live and has no cycle of unobservable events
(Sampath et al. 1995).  Those assumptions are checked first and a violation
is reported as its own verdict.

The verifier has at most 2·|X|² states and O(|X|²·|Σ|) transitions for a
deterministic plant; :mod:`.verifier` searches it on the fly (compiled
depth-first search over bit-packed state sets) and stops at the first
confusing cycle.
"""
from __future__ import annotations

import numpy as np

from .model import Automaton
from .problem import csr
from .results import Lasso, Verdict, Witness


class _Plant:
    """Edge arrays of a crisp automaton ordered by (state, event), with their CSR index (:func:`.problem.csr`)."""

    def __init__(self, auto: Automaton):
        src, ev, dst = auto.edges()
        self.n, self.m = auto.n_places, auto.n_events
        order = np.lexsort((ev, src))
        self.src, self.ev, self.dst = src[order], ev[order], dst[order]
        self.indptr, _ = csr(self.n, self.m, src, ev, dst)
        self.initial = np.flatnonzero(auto.initial > 0)


def _reachable(plant: _Plant) -> np.ndarray:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order

    n = plant.n
    # a virtual source n linked to every initial state
    rows = np.concatenate([plant.src, np.full(len(plant.initial), n)])
    cols = np.concatenate([plant.dst, plant.initial])
    g = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n + 1, n + 1))
    order = breadth_first_order(g, n, directed=True, return_predecessors=False)
    mask = np.zeros(n + 1, bool)
    mask[order] = True
    return mask[:n]


def _cycle_in(nodes_mask: np.ndarray, src: np.ndarray, dst: np.ndarray, n: int) -> list[int] | None:
    """A cycle (list of nodes, first == last omitted) in the subgraph induced by ``nodes_mask``."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order, connected_components

    keep = nodes_mask[src] & nodes_mask[dst]
    s, d = src[keep], dst[keep]
    loops = s[s == d]
    if len(loops):
        return [int(loops[0])]
    if not len(s):
        return None
    g = csr_matrix((np.ones(len(s)), (s, d)), shape=(n, n))
    _, labels = connected_components(g, directed=True, connection="strong")
    sizes = np.bincount(labels[s][labels[s] == labels[d]], minlength=labels.max() + 1)
    big = np.flatnonzero(sizes > 0)
    if not len(big):
        return None
    comp = big[0]
    inside = (labels[s] == comp) & (labels[d] == comp)
    s2, d2 = s[inside], d[inside]
    v = int(s2[0])
    sub = csr_matrix((np.ones(len(s2)), (s2, d2)), shape=(n, n))
    _, pred = breadth_first_order(sub, v, directed=True, return_predecessors=True)
    # a predecessor u of v inside the component closes the cycle v -> ... -> u -> v
    u = int(next(a for a, b in zip(s2, d2) if b == v and (a == v or pred[a] >= 0)))
    path = [u]
    while path[-1] != v:
        path.append(int(pred[path[-1]]))
    return path[::-1]


def check_assumptions(auto: Automaton) -> str | None:
    """Why the verifier's assumptions fail (not live, unobservable cycle), or None."""
    plant = _Plant(auto)
    reach = _reachable(plant)
    outdeg = np.bincount(plant.src, minlength=plant.n)
    dead = np.flatnonzero(reach & (outdeg == 0))
    if len(dead):
        return (f"the language is not live: state '{auto.places[dead[0]]}' is reachable and has no "
                "outgoing transition")
    unobs = ~auto.observable[plant.ev]
    cyc = _cycle_in(reach, plant.src[unobs], plant.dst[unobs], plant.n)
    if cyc is not None:
        names = " -> ".join(auto.places[c] for c in cyc + [cyc[0]])
        return f"there is a cycle of unobservable events through the states {names}"
    return None


def _traces(steps, events):
    normal, faulty, observed = [], [], []
    for e, who in steps:
        name = events[e]
        if who in (0, 2):
            normal.append(name)
        if who in (1, 2):
            faulty.append(name)
        if who == 2:
            observed.append(name)
    return normal, faulty, observed


def diagnose_class(auto: Automaton, plant: _Plant, fault: str) -> tuple[bool, Witness | None, int, int]:
    """Verifier test for one fault class: (diagnosable, witness, verifier states reached, bytes used)."""
    from .verifier import BLOCKED, OBS_NORMAL, UO_FAULT, UO_NORMAL, search_class

    in_class = np.array([c == fault for c in auto.fault_class])
    obs = np.asarray(auto.observable, bool)
    kind = np.where(in_class, np.where(obs, BLOCKED, UO_FAULT), np.where(obs, OBS_NORMAL, UO_NORMAL))
    res = search_class(plant.n, plant.m, plant.indptr, plant.dst, plant.ev, plant.initial, kind)
    if not res.found:
        return True, None, res.states, res.memory_bytes
    pn, pf, po = _traces(res.prefix, auto.events)
    cn, cf, co = _traces(res.cycle, auto.events)
    witness = Witness(fault=fault, faulty=Lasso(prefix=pf, cycle=cf), normal=Lasso(prefix=pn, cycle=cn),
                      observation=Lasso(prefix=po, cycle=co))
    return False, witness, res.states, res.memory_bytes


def diagnosability(auto: Automaton) -> Verdict:
    """Decide diagnosability of every fault class of a crisp automaton (verifier test).

    Parameters
    ----------
    auto : Automaton
        A crisp model (non-zero structure entries are transitions) with fault events marked.

    Returns
    -------
    Verdict
    """
    classes = auto.fault_classes()
    reason = check_assumptions(auto)
    if reason is not None:
        return assumption_violated(reason)
    plant = _Plant(auto)
    per, witness, total, memory = {}, None, 0, 0
    for c in classes:
        ok, w, size, used = diagnose_class(auto, plant, c)
        total += size
        memory = max(memory, used)
        per[c] = "diagnosable" if ok else "not-diagnosable"
        if not ok and witness is None:
            witness = w
    ok = witness is None
    return Verdict(verdict="diagnosable" if ok else "not-diagnosable", diagnosable=ok, witness=witness,
                   reason="no cycle of the verifier confuses a faulty and a normal trace" if ok else
                          f"an arbitrarily long trace after fault '{witness.fault}' has the same observation as a "
                          "normal trace", faults=per, verifier_states=total, memory_bytes=memory)


def assumption_violated(reason: str, **echo) -> Verdict:
    """The verdict when the language is not live or has a cycle of unobservable events (``reason``);
    ``echo`` holds the inputs the document repeats (``indicators``)."""
    return Verdict(verdict="assumption-violated", diagnosable=None, witness=None, reason=reason, faults={},
                   verifier_states=0, memory_bytes=0, **echo)
