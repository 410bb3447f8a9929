"""The MSO search of :func:`fddcli.structure.mso.mso_sets` compiled with numba, over 64-bit word bit sets.

The same algorithm as the Python search in :mod:`fddcli.structure.mso`
(Krysander, Åslund and Nyberg 2008, Algorithm 2 with equivalence-class
lumping; one maximum matching carried from a model to its sub-models, one
augmenting path per removed equation), with the recursion unrolled into one
frame per level: a child has redundancy one less than its parent, so the
depth is at most φ(M⁺). Rows keep their equation indices; a row's unknowns
and, once lumped, the equations it stands for are bit sets of ``W`` and
``WE`` words. The sub-models a search visits, and so its sets and its node
count, are those of the Python search (the over-determined part of a model
does not depend on the matching used to find it).

Only this module imports numba, and only the MSO search imports this module.
"""
from __future__ import annotations

import numba
import numpy as np

_JIT = dict(cache=True, nogil=True)

#: de Bruijn multiplier and table: the index of the lowest set bit of a word in three operations
_DB = np.uint64(0x03F79D71B4CB0A89)
_TABLE = np.zeros(64, dtype=np.int64)
for _i in range(64):
    _TABLE[((1 << _i) * 0x03F79D71B4CB0A89 % (1 << 64)) >> 58] = _i

#: search outcomes
DONE, TOO_MANY_SETS, TOO_MANY_NODES = 0, 1, 2


@numba.njit(**_JIT)
def _low(x):
    """Index of the lowest set bit of a nonzero uint64."""
    return _TABLE[((x & (~x + np.uint64(1))) * _DB) >> np.uint64(58)]


@numba.njit(**_JIT)
def _plus_without(frame, nrows, graph, drop, gen, bfs):
    """(M \\ {drop})⁺ of a PSO model, in place: its rows get ``keep[r] == gen`` and ``rm``/``cm`` its matching.

    ``frame`` holds the model (:func:`_frame`): ``rows[:nrows]`` are its
    rows, ``mask[r]`` row r's unknowns, ``rm``/``cm`` a maximum matching of
    the model matching every unknown and ``rep[o]`` the row that equation o
    is part of (-1: none); ``graph`` is ``(colptr, colrows)``, with
    ``colrows[colptr[c]:colptr[c + 1]]`` the equations with unknown c;
    ``bfs`` the scratch arrays ``(keep, parent, front, front2, undo, layer,
    seen)``. Returns the number of (array, index, old value) entries written
    to ``undo`` (0: rm, 1: cm) to restore the matching, or -1 when no
    augmenting path exists (not a PSO model; nothing changed).
    """
    rows, mask, _, rm, cm, rep, _ = frame
    colptr, colrows = graph
    keep, parent, front, front2, undo, layer, seen = bfs
    W = mask.shape[1]
    one = np.uint64(1)
    nu = 0
    c0 = rm[drop]
    if c0 >= 0:  # one augmenting path, breadth-first over the unknowns, for the unknown ``drop`` was matched to
        for w in range(W):
            seen[w] = 0
        seen[c0 >> 6] |= one << np.uint64(c0 & 63)
        front[0] = c0
        head, tail = 0, 1
        found = -1
        while head < tail and found < 0:
            c = front[head]
            head += 1
            b = one << np.uint64(c & 63)
            for k in range(colptr[c], colptr[c + 1]):
                r = rep[colrows[k]]
                if r < 0 or r == drop or parent[r] == gen or not mask[r, c >> 6] & b:
                    continue
                parent[r] = gen
                front2[r] = c  # the unknown row r was reached through
                mc = rm[r]
                if mc < 0:
                    found = r
                    break
                bm = one << np.uint64(mc & 63)
                if not seen[mc >> 6] & bm:
                    seen[mc >> 6] |= bm
                    front[tail] = mc
                    tail += 1
        if found < 0:
            return -1
        undo[nu, 0], undo[nu, 1], undo[nu, 2] = 0, drop, c0
        nu += 1
        undo[nu, 0], undo[nu, 1], undo[nu, 2] = 1, c0, drop
        nu += 1
        rm[drop] = -1
        cm[c0] = -1
        r = found
        while True:
            col = front2[r]
            prev = cm[col]
            undo[nu, 0], undo[nu, 1], undo[nu, 2] = 0, r, rm[r]
            nu += 1
            undo[nu, 0], undo[nu, 1], undo[nu, 2] = 1, col, prev
            nu += 1
            rm[r] = col
            cm[col] = r
            if col == c0:
                break
            r = prev
    # the over-determined part: alternating paths from the unmatched rows
    nf = 0
    for i in range(nrows):
        r = rows[i]
        if r != drop and rm[r] < 0:
            front[nf] = r
            nf += 1
            keep[r] = gen
    for w in range(W):
        seen[w] = 0
    while nf:
        for w in range(W):
            layer[w] = 0
        for k in range(nf):
            r = front[k]
            for w in range(W):
                layer[w] |= mask[r, w]
        nn = 0
        for w in range(W):
            m = layer[w] & ~seen[w]
            seen[w] |= m
            while m:
                r = cm[w * 64 + _low(m)]
                m &= m - one
                if r >= 0 and keep[r] != gen:
                    keep[r] = gen
                    front2[nn] = r
                    nn += 1
        for k in range(nn):
            front[k] = front2[k]
        nf = nn
    return nu


@numba.njit(**_JIT)
def _restore(rm, cm, undo, nu):
    """Undo the matching changes of :func:`_plus_without`, last first."""
    for k in range(nu - 1, -1, -1):
        if undo[k, 0] == 0:
            rm[undo[k, 1]] = undo[k, 2]
        else:
            cm[undo[k, 1]] = undo[k, 2]


@numba.njit(**_JIT)
def _lump(frame, nrows, nok, red, graph, gen, bfs, lumping):
    """Lump the equivalence class of every removable row of a frame: M \\ (M \\ {e})⁺ becomes the one row e.

    ``okl[:nok]`` (of ``frame``) holds the frame's removable rows on entry
    and, on return, the lumped rows that may be removed (a class holding a
    row that may not be removed may not be). With redundancy 2, ``msos[k]``
    gets the MSO set that removing the k-th of them leaves. ``graph`` and
    ``bfs`` as for :func:`_plus_without`; ``lumping`` the scratch arrays
    ``(free, intodo, todo, inside, outside, em, tot, msos)``. Returns (rows,
    removable, gen).
    """
    rl, mask, eqm, rm, cm, rep, okl = frame
    keep = bfs[0]
    free, intodo, todo, inside, outside, em, tot, msos = lumping
    W = mask.shape[1]
    WE = eqm.shape[1]
    one = np.uint64(1)
    for i in range(nok):
        todo[i] = okl[i]
    todo[:nok].sort()
    for i in range(nrows):
        free[rl[i]] = 0
        intodo[rl[i]] = 0
    for i in range(nok):
        free[todo[i]] = 1
        intodo[todo[i]] = 1
    if red == 2:
        for w in range(WE):
            tot[w] = 0
        for i in range(nrows):
            for w in range(WE):
                tot[w] |= eqm[rl[i], w]
    m = 0
    for ti in range(nok):
        e = todo[ti]
        if not intodo[e]:
            continue
        gen += 1
        _plus_without(frame, nrows, graph, e, gen, bfs)
        for w in range(W):
            inside[w] = 0
            outside[w] = 0
        for w in range(WE):
            em[w] = 0
        good = True
        nn = 0
        for i in range(nrows):
            r = rl[i]
            if keep[r] == gen:
                for w in range(W):
                    outside[w] |= mask[r, w]
                rl[nn] = r
                nn += 1
            else:
                for w in range(W):
                    inside[w] |= mask[r, w]
                for w in range(WE):  # the equations of row r are now part of row e
                    q = eqm[r, w]
                    em[w] |= q
                    while q:
                        rep[w * 64 + _low(q)] = e
                        q &= q - one
                if not free[r]:
                    good = False
                intodo[r] = 0
        rl[nn] = e
        nrows = nn + 1
        for w in range(W):
            mask[e, w] = inside[w] & outside[w]
        for w in range(WE):
            eqm[e, w] = em[w]
        rm[e] = -1
        if good:
            if red == 2:  # its child (M \\ {e})+ = M \\ class(e) is an MSO set, known now
                for w in range(WE):
                    msos[m, w] = tot[w] & ~em[w]
            okl[m] = e
            m += 1
    return nrows, m, gen


@numba.njit(**_JIT)
def _child(frame, nrows, start, nok, keep, gen, child):
    """Copy the rows with ``keep[r] == gen`` of a frame into the next (``child``); returns (rows, removable rows)."""
    rl, mask, eqm, rm, cm, rep, okl = frame
    rlc, maskc, eqmc, rmc, cmc, repc, oklc = child
    W = mask.shape[1]
    WE = eqm.shape[1]
    nn = 0
    for i in range(nrows):
        r = rl[i]
        if keep[r] == gen:
            rlc[nn] = r
            for w in range(W):
                maskc[r, w] = mask[r, w]
            for w in range(WE):
                eqmc[r, w] = eqm[r, w]
            rmc[r] = rm[r]
            nn += 1
    for x in range(cm.shape[0]):
        cmc[x] = cm[x]
    for o in range(rep.shape[0]):
        r = rep[o]
        repc[o] = r if r >= 0 and keep[r] == gen else -1
    nk = 0
    for i in range(start, nok):
        r = okl[i]
        if keep[r] == gen:
            oklc[nk] = r
            nk += 1
    return nn, nk


@numba.njit(**_JIT)
def _levels(nlevels, n, W, WE, C):
    """Every level's frame arrays, empty: (rows, masks, equation sets, rm, cm, rep, removable rows)."""
    return (np.zeros((nlevels, n), dtype=np.int64), np.zeros((nlevels, n, W), dtype=np.uint64),
            np.zeros((nlevels, n, WE), dtype=np.uint64), np.full((nlevels, n), -1, dtype=np.int64),
            np.full((nlevels, C), -1, dtype=np.int64), np.full((nlevels, n), -1, dtype=np.int64),
            np.zeros((nlevels, n), dtype=np.int64))


@numba.njit(inline="always", **_JIT)
def _frame(levels, d):
    """Level d's frame ``(rows, mask, eqm, rm, cm, rep, okl)``: views of :func:`_levels`' arrays."""
    rl, mask, eqm, rm, cm, rep, okl = levels
    return rl[d], mask[d], eqm[d], rm[d], cm[d], rep[d], okl[d]


@numba.njit(**_JIT)
def _scratch(n, C, W, WE):
    """The search's scratch arrays: ``bfs`` of :func:`_plus_without` and ``lumping`` of :func:`_lump`."""
    bfs = (np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros(max(n, C), dtype=np.int64),
           np.zeros(max(n, C), dtype=np.int64), np.zeros((4 * (n + C) + 4, 3), dtype=np.int64),
           np.zeros(W, dtype=np.uint64), np.zeros(W, dtype=np.uint64))
    lumping = (np.zeros(n, dtype=np.uint8), np.zeros(n, dtype=np.uint8), np.zeros(n, dtype=np.int64),
               np.zeros(W, dtype=np.uint64), np.zeros(W, dtype=np.uint64), np.zeros(WE, dtype=np.uint64),
               np.zeros(WE, dtype=np.uint64),
               np.zeros((n, WE), dtype=np.uint64))  # the children of the one frame of redundancy 2
    return bfs, lumping


@numba.njit(**_JIT)
def _root(levels, mask0, rows0, rm0, cm0):
    """Level 0's frame: the model M⁺ (``rows0``) with its matching; returns its redundancy."""
    rl, mask, eqm, rm, cm, rep, okl = levels
    one = np.uint64(1)
    red = 0
    for i in range(rows0.shape[0]):
        r = rows0[i]
        rl[0, i] = r
        mask[0, r] = mask0[r]
        eqm[0, r, r >> 6] = one << np.uint64(r & 63)
        rm[0, r] = rm0[r]
        rep[0, r] = r
        okl[0, i] = r
        if rm0[r] < 0:
            red += 1
    cm[0] = cm0
    return red


@numba.njit(inline="always", **_JIT)
def _append(out, nout, row):
    """``out`` with ``row`` written as its row ``nout`` (twice the rows when full)."""
    if nout == out.shape[0]:
        grown = np.zeros((2 * nout, out.shape[1]), dtype=np.uint64)
        grown[:nout] = out
        out = grown
    for w in range(out.shape[1]):
        out[nout, w] = row[w]
    return out


@numba.njit(**_JIT)
def search(mask0, rows0, rm0, cm0, colptr, colrows, nlevels, max_sets, budget):
    """Every MSO set below the PSO model ``rows0`` (equation bit sets, one row per set).

    Parameters
    ----------
    mask0 : uint64 (equations, W), each equation's unknowns.
    rows0 : int64, the equations of M⁺; ``rm0``/``cm0`` a maximum matching of it (-1 unmatched).
    colptr, colrows : int64, the equations of each unknown (compressed columns).
    nlevels : φ(M⁺) + 1, the frames needed.
    max_sets, budget : the bounds of :func:`fddcli.structure.mso.mso_sets`.

    Returns
    -------
    (status, sets, nodes): DONE, TOO_MANY_SETS or TOO_MANY_NODES; the sets
    found (uint64 (k, WE) bit sets of equations); the sub-models visited.
    """
    n, W = mask0.shape
    WE = (n + 63) // 64
    levels = _levels(nlevels, n, W, WE, cm0.shape[0])
    okl = levels[6]
    graph = (colptr, colrows)
    bfs, lumping = _scratch(n, cm0.shape[0], W, WE)
    keep, undo, msos = bfs[0], bfs[4], lumping[7]
    nr = np.zeros(nlevels, dtype=np.int64)
    red = np.zeros(nlevels, dtype=np.int64)
    nok = np.zeros(nlevels, dtype=np.int64)
    pos = np.zeros(nlevels, dtype=np.int64)
    out = np.zeros((1024, WE), dtype=np.uint64)
    nout = 0
    gen = 0

    k = rows0.shape[0]
    red[0] = _root(levels, mask0, rows0, rm0, cm0)
    nr[0] = k
    nok[0] = k
    nodes = 1
    if nodes > budget:
        return TOO_MANY_NODES, out[:nout], nodes
    if red[0] == 1:  # M+ is itself an MSO set
        for i in range(k):
            out[0] |= levels[2][0, levels[0][0, i]]
        return (TOO_MANY_SETS if 1 > max_sets else DONE), out[:1], nodes
    d = 0
    while True:
        # frame d is a model of redundancy > 1 entered now; okl[d, :nok[d]] holds its removable rows
        nr[d], nok[d], gen = _lump(_frame(levels, d), nr[d], nok[d], red[d], graph, gen, bfs, lumping)
        pos[d] = 0
        # the next child of the deepest frame with one left
        while d >= 0:
            if pos[d] < nok[d]:
                e = okl[d, pos[d]]
                pos[d] += 1
                if red[d] == 2:  # the child has redundancy 1: an MSO set, found while lumping
                    nodes += 1
                    if nodes > budget:
                        return TOO_MANY_NODES, out[:nout], nodes
                    out = _append(out, nout, msos[pos[d] - 1])
                    nout += 1
                    if nout > max_sets:
                        return TOO_MANY_SETS, out[:nout], nodes
                    continue
                gen += 1
                frame = _frame(levels, d)
                nu = _plus_without(frame, nr[d], graph, e, gen, bfs)
                if nu < 0:
                    continue
                nodes += 1
                if nodes > budget:
                    return TOO_MANY_NODES, out[:nout], nodes
                c = d + 1
                nr[c], nok[c] = _child(frame, nr[d], pos[d], nok[d], keep, gen, _frame(levels, c))
                red[c] = red[d] - 1
                _restore(frame[3], frame[4], undo, nu)
                d = c
                break
            d -= 1
        if d < 0:
            return DONE, out[:nout], nodes
