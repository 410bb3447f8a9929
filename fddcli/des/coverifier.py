"""On-the-fly co-diagnosability verifier: a compiled Tarjan search over k normal copies and the plant.

The verifier of Moreira, Jesus & Basilio (2011) for k sites has the states
(c_1, ..., c_k, s, x, ℓ): c_i a state of the normal automaton N (the plant
without the fault events, or the plant restricted to the specification K)
that site i believes in, x the plant's state, s the state of the
deterministic tracker T that says whether the plant's string is still normal
(the specification K; for fault events a one-state automaton without them),
ℓ = 1 once the string has left it (then s is 0).  Its transitions there:

* copy i alone executes an event that site i does not observe (weight 0);
* the plant executes an event, and every copy whose site observes it
  executes the same event at the same time (the step exists only when each
  of them can); from a state with ℓ = 1 this step has weight 1.

A copy's lone steps commute with everything the others do, so this verifier
folds them into the copy's next observed event: its only step is the plant
executing an event e while each copy whose site observes e takes a *copy
move* — any run of events its site does not observe, then e
(:func:`copy_moves`, precomputed per site) — and the other copies stay.  A
path of the original verifier maps to one with the same plant string, the
same ℓ and the same weight-1 count (the lone steps before a copy's next
observed event join that move; lone steps after its last one are dropped,
the normal language being prefix-closed), and back; so cycles, deadlocks
and delays are the same, and the states between lone steps are never made.
Witnesses expand each copy move again by a shortest unobserved run.

The system is co-diagnosable iff no reachable cycle holds a weight-1 step
(the plant moving forever after the failure while every site still has a
normal string with the same observation) and, as in libFAUDES'
``IsCoDiagnosable``, no reachable state with ℓ = 1 deadlocks in the plant.

ℓ never falls back to 0, so one depth-first search decides it: Tarjan's
algorithm, which knows for every edge it follows whether it stays inside a
strongly connected component (an edge to a state still on Tarjan's stack,
or a tree edge to a child that is not the root of its component), stops at
the first weight-1 edge inside a component.  When the search ends without
one, the components it completed, in reverse topological order, give the
longest weight-1 count after the failure (the detection delay) in the same
pass.  States live in an open-addressing hash table of their integer codes
(mixed radix over the components), which grows on demand; table, copy moves
and search path stay within ``MAX_TABLE_BYTES``, and the code space itself
is bounded before anything is allocated.
"""
from __future__ import annotations

import numba
import numpy as np

#: the most memory the verifier's hash table, copy moves and search path may take together (with 8-byte
#: slots at load 3/4 the table alone holds up to 100 million states)
MAX_TABLE_BYTES = 2**30

#: search outcomes
DONE, CYCLE, DEADLOCK, TOO_BIG = 0, 1, 2, 3

# The kernels below take the verifier as one tuple ``verifier = (k, m, nN, mSP, mD, nT, tT, nG, spG,
# dG, sitebits)`` (:func:`fddcli.des.codiagnosability._args`): k sites, m events; nN normal states and
# each site's copy moves (``mSP`` row pointers per site, ``mD`` targets); the tracker's nT states and
# successor table ``tT``; the plant's nG states as CSR successors (``spG``, ``dG``); which sites observe
# each event (``sitebits``).


@numba.njit(cache=True, nogil=True)
def _mix(c):
    z = np.uint64(c) + np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@numba.njit(cache=True, nogil=True)
def _find(keys, c):
    """The slot of code c, or of the empty slot where it would go."""
    mask = np.uint64(len(keys) - 1)
    h = _mix(c) & mask
    while True:
        k = keys[h]
        if k == c or k == -1:
            return np.int64(h)
        h = (h + np.uint64(1)) & mask


@numba.njit(cache=True, nogil=True)
def _decode(c, k, nN, nT, nG, comp):
    """comp[0..k-1] the copies, comp[k] the tracker, comp[k+1] the plant; returns ℓ."""
    lab = c & 1
    c >>= 1
    comp[k + 1] = c % nG
    c //= nG
    comp[k] = c % nT
    c //= nT
    for i in range(k - 1, -1, -1):
        comp[i] = c % nN
        c //= nN
    return lab


@numba.njit(cache=True, nogil=True)
def _encode(comp, k, nN, nT, nG, lab):
    c = np.int64(0)
    for i in range(k):
        c = c * nN + comp[i]
    c = (c * nT + comp[k]) * nG + comp[k + 1]
    return c * 2 + lab


@numba.njit(cache=True, nogil=True)
def copy_moves(nN, m, spN, dN, alone, seen, max_entries):
    """One site's copy moves: for an N-state c and an event e the site observes, every N-state that e
    reaches after any run of events the site does not observe (``alone``), sorted.

    Returns CSR row pointers per (c, e) (nN·m + 1) and the targets; empty pointers when there would
    be more than ``max_entries`` targets.
    """
    sp = np.zeros(nN * m + 1, np.int64)
    d = np.empty(1024, np.int64)
    nd = 0
    stamp = np.full(nN, -1, np.int64)     # c when in c's closure
    mark = np.full(nN, -1, np.int64)      # c·m + e when already a target of (c, e)
    stack = np.empty(nN, np.int64)
    cl = np.empty(nN, np.int64)
    for c in range(nN):
        ncl = 0
        stamp[c] = c
        stack[0] = c
        top = 1
        while top > 0:
            top -= 1
            q = stack[top]
            cl[ncl] = q
            ncl += 1
            for e in range(m):
                if alone[e]:
                    for g in range(spN[q * m + e], spN[q * m + e + 1]):
                        y = dN[g]
                        if stamp[y] != c:
                            stamp[y] = c
                            stack[top] = y
                            top += 1
        for e in range(m):
            start = nd
            if seen[e]:
                key = c * m + e
                for j in range(ncl):
                    q = cl[j]
                    for g in range(spN[q * m + e], spN[q * m + e + 1]):
                        y = dN[g]
                        if mark[y] != key:
                            mark[y] = key
                            if nd == len(d):
                                if nd >= max_entries:
                                    return sp[:0], d[:0]
                                d2 = np.empty(2 * nd, np.int64)
                                d2[:nd] = d
                                d = d2
                            d[nd] = y
                            nd += 1
                d[start:nd] = np.sort(d[start:nd])
            sp[c * m + e + 1] = nd
    return sp, d[:nd].copy()


@numba.njit(cache=True, nogil=True)
def _successors(c, verifier, comp, tmp, lo, out, n0):
    """Append the successors of code c to ``out`` (rows: code, weight, source code c, event) from row n0.

    A step is the plant executing an event; each copy whose site observes it takes one of its copy
    moves on it (``mSP``/``mD``, :func:`copy_moves`), the others stay.
    Returns the new row count, or -(rows needed) when ``out`` is too small.
    """
    k, m, nN, mSP, mD, nT, tT, nG, spG, dG, sitebits = verifier
    lab = _decode(c, k, nN, nT, nG, comp)
    n = n0
    cap = out.shape[0]
    x = comp[k + 1]
    for ev in range(m):
        r0 = spG[x * m + ev]
        r1 = spG[x * m + ev + 1]
        if r0 == r1:
            continue
        bits = sitebits[ev]
        ok = True
        for i in range(k):
            if (bits >> i) & 1:
                if mSP[i, comp[i] * m + ev] == mSP[i, comp[i] * m + ev + 1]:
                    ok = False
                    break
        if not ok:
            continue
        if lab == 1:
            nlab = 1
            ns = 0
        else:
            t = tT[comp[k] * m + ev]
            if t < 0:
                nlab = 1
                ns = 0
            else:
                nlab = 0
                ns = t
        for g in range(r0, r1):
            # odometer over the observing copies' moves
            for i in range(k):
                lo[i] = mSP[i, comp[i] * m + ev] if (bits >> i) & 1 else -1
            while True:
                if n < cap:
                    for j in range(k):
                        tmp[j] = mD[lo[j]] if lo[j] >= 0 else comp[j]
                    tmp[k] = ns
                    tmp[k + 1] = dG[g]
                    out[n, 0] = _encode(tmp, k, nN, nT, nG, nlab)
                    out[n, 1] = lab
                    out[n, 2] = c
                    out[n, 3] = ev
                n += 1
                j = k - 1
                while j >= 0:
                    if lo[j] >= 0:
                        lo[j] += 1
                        if lo[j] < mSP[j, comp[j] * m + ev + 1]:
                            break
                        lo[j] = mSP[j, comp[j] * m + ev]
                    j -= 1
                if j < 0:
                    break
    if n > cap:
        return -(n - n0)
    return n


@numba.njit(cache=True, nogil=True)
def successor_rows(c, verifier):
    """Every successor of code c as rows (code, weight, source code, event)."""
    k = verifier[0]
    comp = np.empty(k + 2, np.int64)
    tmp = np.empty(k + 2, np.int64)
    lo = np.empty(max(k, 1), np.int64)
    out = np.empty((16, 4), np.int64)
    while True:
        n = _successors(c, verifier, comp, tmp, lo, out, 0)
        if n >= 0:
            return out[:n].copy()
        out = np.empty((-n, 4), np.int64)


@numba.njit(cache=True, nogil=True)
def _slot(tab, c):
    """The slot of code c in the table (slot h: key tab[2h], value tab[2h + 1]), or of the empty slot
    where it would go."""
    mask = np.uint64((len(tab) >> 1) - 1)
    h = _mix(c) & mask
    while True:
        k = tab[2 * h]
        if k == c or k == -1:
            return np.int64(h)
        h = (h + np.uint64(1)) & mask


@numba.njit(cache=True, nogil=True)
def _regrow(tab, a, na, b, nb):
    """The table at twice the slots; the first na slots in ``a`` and nb in ``b`` move to their new slots."""
    nt = np.empty(2 * len(tab), tab.dtype)
    nt[:] = -1
    for s in range(len(tab) >> 1):
        if tab[2 * s] != -1:
            h = _slot(nt, tab[2 * s])
            nt[2 * h] = tab[2 * s]
            nt[2 * h + 1] = tab[2 * s + 1]
    for j in range(na):
        a[j] = _slot(nt, tab[2 * a[j]])
    for j in range(nb):
        b[j] = _slot(nt, tab[2 * b[j]])
    return nt


@numba.njit(cache=True, nogil=True)
def _room(a, need):
    """``a`` with at least ``need`` entries (doubled as often as needed, the old ones kept)."""
    if need <= len(a):
        return a
    size = len(a)
    while size < need:
        size *= 2
    b = np.empty(size, a.dtype)
    b[:len(a)] = a
    return b


@numba.njit(cache=True, nogil=True)
def _expand(c, verifier, comp, tmp, lo, out):
    """The successor rows of c in ``out`` (grown when too small): (rows, out)."""
    while True:
        n = _successors(c, verifier, comp, tmp, lo, out, 0)
        if n >= 0:
            return n, out
        out = np.empty((2 * (-n), 4), np.int64)


@numba.njit(cache=True, nogil=True)
def _path_of(tab, fslot, fcur, fstart, depth):
    """The search path's codes and cursors (cursor j: the level left by its successor row j - 1)."""
    codes = np.empty(depth, np.int64)
    cursors = np.empty(depth, np.int32)
    for j in range(depth):
        codes[j] = tab[2 * fslot[j]]
        cursors[j] = fcur[j] - fstart[j]
    return codes, cursors


@numba.njit(cache=True, nogil=True)
def search(verifier, starts, max_bytes, tab):
    """Tarjan's search of the verifier from ``starts``.

    ``tab`` is the empty table to start from (1024 slots of -1 pairs; int32 when every code is below
    2^31, else int64): slot h holds a reached state's code in tab[2h] and in tab[2h + 1] its
    Tarjan index while the state is on Tarjan's stack, -(1 + its delay count) once its component
    is complete (at load 3/4).  The successors of the states on the search path sit in one arena, as
    codes of the table's width, generated once when the state is entered; a level keeps its slot,
    the start of its successors and its cursor, low link and delay count.  Table, arena and levels
    together stay within ``max_bytes``.

    Returns (status, path codes, path cursors, last code, states, delay, delay source, delay target,
    delay path codes, delay path cursors, table, peak bytes): for CYCLE the search path from a start
    to the state v that has a weight-1 edge to ``last`` inside its component; for DEADLOCK the path
    to the deadlocking state ``last``; for TOO_BIG the path when the memory would exceed
    ``max_bytes``; for DONE the longest weight-1 count after an entering step (delay, -1 when no
    state with ℓ = 1 is reachable), that step's source and target and the search path to its
    source as it was when found.
    """
    k, m, spG = verifier[0], verifier[1], verifier[8]
    comp = np.empty(k + 2, np.int64)
    tmp = np.empty(k + 2, np.int64)
    lo = np.empty(max(k, 1), np.int64)
    out = np.empty((64, 4), np.int64)
    count = 0
    fslot = np.empty(256, np.int32)
    fstart = np.empty(256, np.int32)
    fcur = np.empty(256, np.int32)
    flow = np.empty(256, np.int32)
    fbest = np.empty(256, np.int32)
    tstack = np.empty(256, np.int32)           # slots of the states on Tarjan's stack
    arena = np.empty(1024, tab.dtype)
    atop = 0                                   # the arena's end: the top level's successors end here
    ntst = 0
    counter = 0
    dmax = -1
    dsrc = np.int64(-1)
    dtgt = np.int64(-1)
    dcodes, dcurs = _path_of(tab, fslot, fcur, fstart, 0)
    peak = len(tab) * tab.itemsize + len(arena) * arena.itemsize + 20 * len(fslot) + 4 * len(tstack)
    for s0 in starts:
        if tab[2 * _slot(tab, s0)] != -1:
            continue
        depth = 0
        pending = s0
        pending_new = True
        while True:
            if pending_new:
                n, out = _expand(pending, verifier, comp, tmp, lo, out)
                a0 = atop
                grow_t = 4 * (count + 1) > 3 * (len(tab) >> 1)
                grow_f = depth == len(fslot)
                grow_a = a0 + n > len(arena)
                grow_s = ntst == len(tstack)
                if grow_t or grow_f or grow_a or grow_s:
                    # the memory after growing (a table grows by rehashing into one twice its size)
                    used = (len(tab) * tab.itemsize * (3 if grow_t else 1)
                            + len(arena) * arena.itemsize * (2 if grow_a else 1)
                            + 20 * len(fslot) * (2 if grow_f else 1) + 4 * len(tstack) * (2 if grow_s else 1))
                    if used > max_bytes:
                        pc, pu = _path_of(tab, fslot, fcur, fstart, depth)
                        return TOO_BIG, pc, pu, pending, count, dmax, dsrc, dtgt, dcodes, dcurs, tab, peak
                    if grow_t:
                        tab = _regrow(tab, tstack, ntst, fslot, depth)
                    if grow_f:
                        fslot = _room(fslot, depth + 1)
                        fstart = _room(fstart, depth + 1)
                        fcur = _room(fcur, depth + 1)
                        flow = _room(flow, depth + 1)
                        fbest = _room(fbest, depth + 1)
                    arena = _room(arena, a0 + n)
                    tstack = _room(tstack, ntst + 1)
                    if used > peak:
                        peak = used
                h = _slot(tab, pending)
                tab[2 * h] = pending
                tab[2 * h + 1] = counter
                count += 1
                if (pending & 1) == 1:
                    x = comp[k + 1]
                    if spG[x * m + m] == spG[x * m]:
                        pc, pu = _path_of(tab, fslot, fcur, fstart, depth)
                        return DEADLOCK, pc, pu, pending, count, dmax, dsrc, dtgt, dcodes, dcurs, tab, peak
                tstack[ntst] = h
                ntst += 1
                for r in range(n):
                    arena[a0 + r] = out[r, 0]
                fslot[depth] = h
                fstart[depth] = a0
                atop = a0 + n
                fcur[depth] = a0
                flow[depth] = counter
                fbest[depth] = 0
                counter += 1
                depth += 1
                pending_new = False
            top = depth - 1
            ctop = np.int64(tab[2 * fslot[top]])
            if fcur[top] < atop:
                w = arena[fcur[top]]
                fcur[top] += 1
                wt = ctop & 1
                hw = _slot(tab, w)
                if tab[2 * hw] == -1:
                    pending = w
                    pending_new = True
                    continue
                iw = tab[2 * hw + 1]
                if iw >= 0:                       # on Tarjan's stack: inside the component
                    if wt == 1:
                        pc, pu = _path_of(tab, fslot, fcur, fstart, depth)
                        return CYCLE, pc, pu, w, count, dmax, dsrc, dtgt, dcodes, dcurs, tab, peak
                    if iw < flow[top]:
                        flow[top] = iw
                else:                             # a completed component
                    bw = -1 - iw
                    b = wt + bw
                    if b > fbest[top]:
                        fbest[top] = b
                    if (ctop & 1) == 0 and (w & 1) == 1 and bw > dmax:
                        dmax = bw
                        dsrc = ctop
                        dtgt = w
                        dcodes, dcurs = _path_of(tab, fslot, fcur, fstart, depth)
                continue
            # the state at the top is finished
            hv = fslot[top]
            root = flow[top] == tab[2 * hv + 1]
            if root:
                while True:
                    ntst -= 1
                    hu = tstack[ntst]
                    tab[2 * hu + 1] = -1 - fbest[top]
                    if hu == hv:
                        break
            depth -= 1
            atop = fstart[top]
            if depth == 0:
                break
            p = depth - 1
            cp = np.int64(tab[2 * fslot[p]])
            wt = cp & 1
            if not root:                          # a tree edge inside the component
                if wt == 1:
                    pc, pu = _path_of(tab, fslot, fcur, fstart, depth)
                    return CYCLE, pc, pu, ctop, count, dmax, dsrc, dtgt, dcodes, dcurs, tab, peak
                if flow[top] < flow[p]:
                    flow[p] = flow[top]
                if fbest[top] > fbest[p]:
                    fbest[p] = fbest[top]
            else:
                b = wt + fbest[top]
                if b > fbest[p]:
                    fbest[p] = b
                if (cp & 1) == 0 and (ctop & 1) == 1 and fbest[top] > dmax:
                    dmax = fbest[top]
                    dsrc = cp
                    dtgt = ctop
                    dcodes, dcurs = _path_of(tab, fslot, fcur, fstart, depth)
    pc, pu = _path_of(tab, fslot, fcur, fstart, 0)
    return DONE, pc, pu, -1, count, dmax, dsrc, dtgt, dcodes, dcurs, tab, peak


@numba.njit(cache=True, nogil=True)
def best_of(tab, c):
    """The delay count stored for code c (after a DONE search), or -1 when c was not reached."""
    h = _slot(tab, c)
    if tab[2 * h] == -1:
        return -1
    return -1 - np.int64(tab[2 * h + 1])


@numba.njit(cache=True, nogil=True)
def bfs_path(verifier, starts, target, max_slots, stab, goal_best):
    """Rows (code, weight, source code, event) of a shortest path from one of ``starts`` to ``target``.

    With a non-empty ``stab`` (a search's table) and ``goal_best`` < 0, only states still on its
    Tarjan stack (index ≥ 0) are entered: a cycle's way back stays inside its component.  With
    ``goal_best`` ≥ 0 (and the table of a completed search) the target is instead the first state
    entering the failure (ℓ rising) whose delay count is ``goal_best``.  Returns an empty array when
    no target is reachable or the search would outgrow ``max_slots``.
    """
    k = verifier[0]
    comp = np.empty(k + 2, np.int64)
    tmp = np.empty(k + 2, np.int64)
    lo = np.empty(max(k, 1), np.int64)
    keys = np.full(1024, -1, np.int64)
    par = np.empty((1024, 4), np.int64)   # parent code, weight, source code, event
    queue = np.empty(1024, np.int64)
    head = 0
    tail = 0
    count = 0
    out = np.empty((16, 4), np.int64)
    found = False
    for s in starts:
        h = _find(keys, s)
        if keys[h] == -1:
            keys[h] = s
            par[h, 0] = -1
            count += 1
            if tail == len(queue):
                queue = np.concatenate((queue, np.empty(tail, np.int64)))
            queue[tail] = s
            tail += 1
        if s == target:
            found = True
    while head < tail and not found:
        c = queue[head]
        head += 1
        while True:
            n = _successors(c, verifier, comp, tmp, lo, out, 0)
            if n >= 0:
                break
            out = np.empty((-n, 4), np.int64)
        for r in range(n):
            w = out[r, 0]
            hit = w == target
            if goal_best >= 0:
                hit = (c & 1) == 0 and (w & 1) == 1 and best_of(stab, w) == goal_best
            elif len(stab) > 0:
                hs = _slot(stab, w)
                if stab[2 * hs] == -1 or stab[2 * hs + 1] < 0:
                    continue
            if 2 * (count + 1) > len(keys):
                if 2 * len(keys) > max_slots:
                    return out[:0].copy()
                nk = np.full(2 * len(keys), -1, np.int64)
                npar = np.empty((2 * len(keys), 4), np.int64)
                for s2 in range(len(keys)):
                    if keys[s2] != -1:
                        h2 = _find(nk, keys[s2])
                        nk[h2] = keys[s2]
                        npar[h2] = par[s2]
                keys, par = nk, npar
            h = _find(keys, w)
            if keys[h] != -1:
                continue
            keys[h] = w
            par[h, 0] = c
            par[h, 1] = out[r, 1]
            par[h, 2] = out[r, 2]
            par[h, 3] = out[r, 3]
            count += 1
            if tail == len(queue):
                queue = np.concatenate((queue, np.empty(tail, np.int64)))
            queue[tail] = w
            tail += 1
            if hit:
                found = True
                target = w
                break
    if not found:
        return out[:0].copy()
    rows = []
    c = target
    while True:
        h = _find(keys, c)
        if par[h, 0] == -1:
            break
        rows.append((c, par[h, 1], par[h, 2], par[h, 3]))
        c = par[h, 0]
    res = np.empty((len(rows), 4), np.int64)
    for r in range(len(rows)):
        a, b, cc, d = rows[len(rows) - 1 - r]
        res[r, 0] = a
        res[r, 1] = b
        res[r, 2] = cc
        res[r, 3] = d
    return res


@numba.njit(cache=True, nogil=True)
def path_rows(verifier, codes, cursors):
    """The successor row each search level left by (row cursor - 1 of its state's rows)."""
    k = verifier[0]
    comp = np.empty(k + 2, np.int64)
    tmp = np.empty(k + 2, np.int64)
    lo = np.empty(max(k, 1), np.int64)
    out = np.empty((64, 4), np.int64)
    res = np.empty((len(codes), 4), np.int64)
    for j in range(len(codes)):
        n, out = _expand(codes[j], verifier, comp, tmp, lo, out)
        res[j] = out[cursors[j] - 1]
    return res
