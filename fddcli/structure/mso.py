"""Minimal structurally overdetermined (MSO) sets and minimal test equation supports (MTES).

MSO sets: Krysander, Åslund and Nyberg (2008), "An efficient algorithm for
finding minimal overconstrained subsystems for model-based diagnosis", IEEE
Trans. SMC-A 38(1), Algorithm 2 with equivalence-class lumping: from the
over-determined part, equations are removed one equivalence class at a time
(the class of e is M \\ (M \\ {e})⁺, the equations that leave the
over-determined part with it) and a set of redundancy 1 is an MSO; each class
is removed on one branch only, so every MSO is found once.

MTES: Krysander, Åslund and Frisk (2010), "A structural algorithm for finding
testable sub-models and multiple fault isolability analysis", DX-10. A test
equation support is the over-determined part of the fault-free equations and
the equations of a fault set F; the minimal ones are those no fault can be
removed from without losing every fault. They are found by removing one fault
at a time, each support visited once.

The search is bounded: it stops with :class:`SearchLimit` when more than
``max_sets`` sets are found or ``2 × max_sets + 1000`` sub-models visited (the MTES search: ``20 × max_sets + 1000``).
"""
from __future__ import annotations

from typing import Sequence

from .dm import alternating, matching

#: default bound on the number of MSO sets an enumeration may return
MAX_SETS = 20_000


class SearchLimit(Exception):
    """The MSO or MTES search passed its stated bound (``found`` sets so far, ``limit`` the bound)."""

    def __init__(self, what: str, found: int, limit: int):
        self.what, self.found, self.limit = what, found, limit
        super().__init__(f"the {what} search passed its bound of {limit} sets ({found} found)")


def _plus(cols: Sequence[Sequence[int]]) -> list[int]:
    """Indices of the rows of the over-determined part of a structure given row-wise."""
    row_match, col_match = matching(cols)
    return sorted(alternating([r for r in range(len(cols)) if row_match[r] == -1], cols.__getitem__,
                              col_match.__getitem__)[0])


def mso_sets(rows: Sequence[Sequence[int]], max_sets: int = MAX_SETS, compiled: bool | None = None
             ) -> list[tuple[int, ...]]:
    """Every MSO set of a structure, each a sorted tuple of equation indices, in sorted order.

    Parameters
    ----------
    rows : for each equation the unknowns it contains (edge codes do not matter here).
    max_sets : the bound; more MSO sets than this, or more than ``2 × max_sets + 1000``
        subsets visited, raise :class:`SearchLimit`.
    compiled : run the search compiled (:mod:`fddcli.structure.mso_kernel`,
        numba) or in Python; by default compiled when |M⁺|^(φ−1), about
        the number of sub-models the search may visit, passes
        ``COMPILED_FROM`` (below, the search is over before numba is
        imported). Both visit the same sub-models and find the same sets.

    Notes
    -----
    Rows and unknowns are bit sets and the search carries one maximum
    matching from a model to its sub-models: the over-determined part of
    M \\ {e} needs one augmenting path (for the unknown e was matched to) and
    one closure over alternating paths, never a matching from scratch.
    """
    rows = [sorted({int(c) for c in r}) for r in rows]
    start = _plus(rows)
    out: list[tuple[int, ...]] = []
    if not start:
        return out
    model, rm, cm = _matched(rows, start)
    budget = max_sets * 2 + 1000
    redundancy = sum(1 for c in rm.values() if c < 0)
    if compiled is None:
        compiled = len(start) ** (redundancy - 1) > COMPILED_FROM
    if compiled:
        return _mso_compiled(rows, start, rm, cm, redundancy, max_sets, budget)
    _find(model, {e: 1 << e for e in start}, rm, cm, list(start), out, max_sets, [budget])
    return sorted(out)


def _matched(rows, eqs: list[int]) -> tuple[dict, dict, dict]:
    """The search's state of the equations ``eqs``: each one's unknowns as a bit mask, and a maximum
    matching (equation -> unknown or -1, unknown -> equation)."""
    row_match, col_match = matching([rows[e] for e in eqs])
    return ({e: sum(1 << c for c in set(rows[e])) for e in eqs}, {e: row_match[i] for i, e in enumerate(eqs)},
            {c: eqs[i] for c, i in col_match.items()})


#: the estimate |M⁺|^(φ−1) of sub-models above which :func:`mso_sets` runs compiled by default
COMPILED_FROM = 2000


def _mso_compiled(rows, start, rm, cm, redundancy, max_sets, budget) -> list[tuple[int, ...]]:
    """:func:`mso_sets` by :func:`fddcli.structure.mso_kernel.search` (bit sets in uint64 words)."""
    import numpy as np

    from . import mso_kernel

    n = len(rows)
    W = (1 + max((c for r in rows for c in r), default=0) + 63) // 64
    eq = np.array([e for e, r in enumerate(rows) for _ in r], dtype=np.int64)  # the edges, by equation
    col = np.array([c for r in rows for c in r], dtype=np.int64)
    mask = np.zeros((n, W), dtype=np.uint64)
    np.bitwise_or.at(mask, (eq, col >> 6), np.left_shift(np.uint64(1), (col & 63).astype(np.uint64)))
    rm_a = np.full(n, -1, dtype=np.int64)
    rm_a[list(rm)] = list(rm.values())
    cm_a = np.full(64 * W, -1, dtype=np.int64)
    cm_a[list(cm)] = list(cm.values())
    colptr = np.concatenate([[0], np.cumsum(np.bincount(col, minlength=64 * W))])
    colrows = eq[np.argsort(col, kind="stable")]  # the equations of each unknown, in order
    status, sets, _ = mso_kernel.search(mask, np.asarray(start, dtype=np.int64), rm_a, cm_a, colptr, colrows,
                                        redundancy + 1, max_sets, budget)
    if status != mso_kernel.DONE:
        raise SearchLimit("MSO", len(sets), max_sets)
    out: list[tuple[int, ...]] = []
    ints = list(range(n))  # one int object per equation, shared by every set
    for lo in range(0, len(sets), 4096):  # decoded in chunks: the bit matrix of all sets at once is large
        bits = np.unpackbits(sets[lo:lo + 4096].view(np.uint8), axis=1, bitorder="little")[:, :n]
        members = list(map(ints.__getitem__, np.nonzero(bits)[1].tolist()))
        i = 0
        for k in bits.sum(axis=1).tolist():
            out.append(tuple(members[i:i + k]))
            i += k
    out.sort()
    return out


def _members(mask: int) -> tuple[int, ...]:
    out = []
    while mask:
        b = mask & -mask
        out.append(b.bit_length() - 1)
        mask ^= b
    return tuple(out)


def _plus_without(model: dict, rm: dict, cm: dict, drop: int):
    """The over-determined part of a PSO model without row ``drop``: (rows kept, their matching).

    ``rm``/``cm`` are a maximum matching of the model that matches every
    unknown (a PSO set has one); it is repaired by one augmenting path.
    """
    rm = dict(rm)
    cm = dict(cm)
    c0 = rm.pop(drop)
    if c0 >= 0:
        del cm[c0]
        parent: dict[int, int] = {}
        layer, seen, found = 1 << c0, 1 << c0, None
        while layer and found is None:  # breadth-first, one pass over the rows per layer
            nxt = 0
            for r, m in model.items():
                hit = m & layer
                if not hit or r == drop or r in parent:
                    continue
                parent[r] = (hit & -hit).bit_length() - 1
                mc = rm[r]
                if mc < 0:
                    found = r
                    break
                b = 1 << mc
                if not seen & b:
                    seen |= b
                    nxt |= b
            layer = nxt
        if found is None:  # not a PSO set: nothing of it stays over-determined with this unknown
            return None
        r = found
        while True:
            col = parent[r]
            prev = cm.get(col)
            rm[r] = col
            cm[col] = r
            if col == c0:
                break
            r = prev
    frontier = [r for r, c in rm.items() if c < 0]
    keep = set(frontier)
    seen_cols = 0
    while frontier:
        m = 0
        for r in frontier:
            m |= model[r]
        m &= ~seen_cols
        seen_cols |= m
        frontier = []
        while m:
            b = m & -m
            m ^= b
            r = cm[b.bit_length() - 1]
            if r not in keep:
                keep.add(r)
                frontier.append(r)
    return keep, {r: rm[r] for r in keep}, {c: r for c, r in cm.items() if r in keep}


def _find(model: dict, eqs: dict, rm: dict, cm: dict, removable: list, out: list, max_sets: int,
          budget: list) -> None:
    budget[0] -= 1
    if budget[0] < 0:
        raise SearchLimit("MSO", len(out), max_sets)
    if sum(1 for c in rm.values() if c < 0) == 1:  # redundancy 1: an MSO set
        out.append(_members(sum(eqs.values())))  # the classes' equations are disjoint
        if len(out) > max_sets:
            raise SearchLimit("MSO", len(out), max_sets)
        return
    # lump the equivalence class of every removable row: M \ (M \ {e})+ becomes one row
    free = set(removable)
    todo = sorted(free)
    ok: list[int] = []
    model, eqs = dict(model), dict(eqs)
    while todo:
        e = todo.pop(0)
        keep, rm2, cm2 = _plus_without(model, rm, cm, e)
        cls = [r for r in model if r not in keep]
        inside = outside = em = 0
        for r in cls:
            inside |= model[r]
            em |= eqs[r]
        for r in keep:
            outside |= model[r]
        good = all(r in free for r in cls)
        for r in cls:
            del model[r]
            del eqs[r]
        model[e], eqs[e] = inside & outside, em
        rm, cm = rm2, cm2
        rm[e] = -1
        gone = set(cls)
        todo = [t for t in todo if t not in gone]
        if good:
            ok.append(e)
    while ok:
        e = ok.pop(0)
        res = _plus_without(model, rm, cm, e)
        if res is None:
            continue
        keep, rm2, cm2 = res
        _find({r: model[r] for r in keep}, {r: eqs[r] for r in keep}, rm2, cm2, [r for r in ok if r in keep],
              out, max_sets, budget)


def mtes_sets(rows: Sequence[Sequence[int]], fault_rows: Sequence[frozenset], max_sets: int = MAX_SETS
              ) -> list[tuple[int, ...]]:
    """Every MTES of a structure (sorted tuples of equation indices, in sorted order).

    Each support carries a maximum matching to its children: the support of
    a fault set without f is (T \\ E(f))⁺, reached from T's matching by
    removing E(f) one equation at a time (one augmenting path each,
    :func:`_plus_without`; ((T \\ {e})⁺ \\ {e'})⁺ = (T \\ {e, e'})⁺).
    """
    rows = [sorted({int(c) for c in r}) for r in rows]
    start = _plus(rows)
    out: set[tuple[int, ...]] = set()
    seen: set[tuple[int, ...]] = set()
    asked: dict[frozenset, tuple[int, ...]] = {}
    budget = [max_sets * 20 + 1000]
    state = {tuple(start): _matched(rows, start)}

    def faults(eqs) -> set:
        return {f for e in eqs for f in fault_rows[e]}

    stack = [tuple(start)] if faults(start) else []
    while stack:
        t = stack.pop()
        if t in seen:
            continue
        seen.add(t)
        budget[0] -= 1
        if budget[0] < 0:
            raise SearchLimit("MTES", len(out), max_sets)
        model, rm, cm = state.pop(t)
        minimal = True
        have = faults(t)
        tried: set[frozenset] = set()
        for f in sorted(have):
            drop = frozenset(e for e in t if f in fault_rows[e])
            if drop in tried:  # a fault in the same equations as one already removed: the same child
                continue
            tried.add(drop)
            # the child is the support of the fault set without f, whichever support it was reached from
            want = frozenset(have - {f})
            child = asked.get(want)
            if child is None:
                m2, rm2, cm2 = model, rm, cm
                for e in sorted(drop):
                    if e in m2:
                        keep, rm2, cm2 = _plus_without(m2, rm2, cm2, e)
                        m2 = {r: m2[r] for r in keep}
                child = asked[want] = tuple(sorted(m2))
                if child not in seen:
                    state.setdefault(child, (m2, rm2, cm2))
            if faults(child):
                minimal = False
                stack.append(child)
        if minimal:
            out.add(t)
            if len(out) > max_sets:
                raise SearchLimit("MTES", len(out), max_sets)
    return sorted(out)
