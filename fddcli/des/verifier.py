"""On-the-fly verifier search: a compiled depth-first search that stops at the first confusing cycle.

The verifier of one fault class F (Yoo & Lafortune 2002) has the states
(x_N, x_F, ℓ): x_N a state of the plant that has executed no F event, x_F
one that may have, ℓ = 1 once it has.  Its transitions:

* an unobservable event outside F moves the normal copy alone;
* an unobservable event moves the faulty copy alone (an F event sets ℓ = 1);
* an observable event outside F moves both copies together.

F is diagnosable iff no reachable cycle has ℓ = 1 (the language being live
and without unobservable cycles).  ℓ never falls back to 0, so the ℓ = 1
states are closed under successors: a depth-first search that finds an edge
back to a state on its stack with ℓ = 1 has found such a cycle — it runs
entirely through ℓ = 1 states — and stops there; a search that ends without
one has proved diagnosability.  No verifier edge list and no index table
are ever built.

State sets are bit-packed: a verifier state is the integer code
``(x_N·n + x_F)·2 + ℓ`` and two bits per code, side by side in one array
(one memory access answers both), say whether it was seen and whether it is
on the search stack (2n²·2 bits: 50 MB for n = 10,000).
The stack itself holds one code and one successor cursor per level and grows
on demand; its peak is reported with the bitsets as the memory used.

The label-0 part is symmetric — (x, y, 0) is reachable iff (y, x, 0) is, and
both have the same label-0 successors up to the swap — so the deciding search
stores each label-0 pair once, as (min, max), and lets it take the fault
edges of either copy: on random plants, where label-0 pairs are most of the
verifier, that roughly halves the states.  Only when it finds a confusing
cycle does the plain verifier run, stopping at its first cycle, for a witness
whose two traces need no un-swapping.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

#: the most memory the two bits per verifier code may take (n ≈ 46,000 plant states)
MAX_BITSET_BYTES = 2**30

#: event kinds for the search, per fault class
UO_NORMAL, UO_FAULT, OBS_NORMAL, BLOCKED = 0, 1, 2, 3


@dataclass(frozen=True)
class Search:
    """Result of one search: the lasso when a confusing cycle exists, and what it cost."""

    found: bool
    states: int                 # verifier states reached
    memory_bytes: int           # bitsets plus the peak stack
    prefix: list | None = None  # [(event index, who)]; who 0 normal, 1 faulty, 2 both
    cycle: list | None = None


@numba.njit(cache=True, nogil=True)
def _canon(a, b, lab, n, sym):
    """The code of (a, b, lab); with ``sym`` a label-0 pair is stored as (min, max)."""
    if sym and lab == 0 and a > b:
        return (b * n + a) * 2
    return (a * n + b) * 2 + lab


@numba.njit(cache=True, nogil=True)
def _succ(c, i, j, plant, sym):
    """The first successor of verifier state c at or after slot (i, j): (code, i, j) or -1.

    Slots 0..dn-1 are the edges of x_N (normal copy alone, or both copies), dn..dn+df-1 the
    edges of x_F (faulty copy alone).  With ``sym`` (label-0 pairs stored once, as (min, max)),
    a label-0 state (x, y) also stands for (y, x), whose faulty copy x may execute the fault:
    slots dn+df..dn+df+dn-1 are those fault edges of x. ``plant`` is ``(n, m, sp, edst, eev, kind)``:
    n states, m events, the CSR successors (``sp`` row pointers per (state, event), targets ``edst``
    and events ``eev``) and each event's kind for the fault class.
    """
    n, m, sp, edst, eev, kind = plant
    xn = c // 2 // n
    xf = (c // 2) % n
    lab = c & 1
    lo_n = sp[xn * m]
    dn = sp[xn * m + m] - lo_n
    lo_f = sp[xf * m]
    df = sp[xf * m + m] - lo_f
    while i < dn:
        g = lo_n + i
        e = eev[g]
        k = kind[e]
        if k == UO_NORMAL and j == 0:
            return _canon(edst[g], xf, lab, n, sym), i, 1
        if k == OBS_NORMAL:
            r0 = sp[xf * m + e]
            r1 = sp[xf * m + e + 1]
            if r0 + j < r1:
                return _canon(edst[g], edst[r0 + j], lab, n, sym), i, j + 1
        i += 1
        j = 0
    while i < dn + df:
        g = lo_f + (i - dn)
        e = eev[g]
        k = kind[e]
        if k == UO_NORMAL:
            return _canon(xn, edst[g], lab, n, sym), i + 1, 0
        if k == UO_FAULT:
            return (xn * n + edst[g]) * 2 + 1, i + 1, 0
        i += 1
    if sym and lab == 0 and xn != xf:
        while i < dn + df + dn:
            g = lo_n + (i - dn - df)
            if kind[eev[g]] == UO_FAULT:
                return (xf * n + edst[g]) * 2 + 1, i + 1, 0
            i += 1
    return -1, i, 0


@numba.njit(cache=True, nogil=True)
def _search(plant, starts, marks, cap, sym):
    """Iterative DFS; returns (found, stack codes, cursors i, j, depth, back target, states).

    ``marks`` holds two bits per verifier code, side by side so one memory word answers both:
    bit 2c seen, bit 2c + 1 on the stack.
    """
    code = np.empty(cap, np.int64)
    ci = np.empty(cap, np.int32)
    cj = np.empty(cap, np.int32)
    seen_bit = np.uint64(1)
    stack_bit = np.uint64(2)
    states = 0
    for s in starts:
        if (marks[s >> 5] >> np.uint64(2 * (s & 31))) & seen_bit:
            continue
        marks[s >> 5] |= (seen_bit | stack_bit) << np.uint64(2 * (s & 31))
        states += 1
        top = 0
        code[0] = s
        ci[0] = 0
        cj[0] = 0
        while top >= 0:
            c = code[top]
            nxt, i, j = _succ(c, ci[top], cj[top], plant, sym)
            if nxt < 0:
                marks[c >> 5] &= ~(stack_bit << np.uint64(2 * (c & 31)))
                top -= 1
                continue
            ci[top] = i
            cj[top] = j
            w = nxt >> 5
            sh = np.uint64(2 * (nxt & 31))
            mk = (marks[w] >> sh) & np.uint64(3)
            if mk & stack_bit:
                if nxt & 1:
                    return True, code, ci, cj, top, nxt, states
                continue
            if mk & seen_bit:
                continue
            marks[w] |= (seen_bit | stack_bit) << sh
            states += 1
            top += 1
            if top == len(code):
                grow = len(code) * 2
                code2 = np.empty(grow, np.int64)
                code2[:top] = code[:top]
                ci2 = np.empty(grow, np.int32)
                ci2[:top] = ci[:top]
                cj2 = np.empty(grow, np.int32)
                cj2[:top] = cj[:top]
                code, ci, cj = code2, ci2, cj2
            code[top] = nxt
            ci[top] = 0
            cj[top] = 0
    return False, code, ci, cj, -1, -1, states


@numba.njit(cache=True, nogil=True)
def _steps(codes, ci, cj, n, m, sp, eev, kind):
    """(event, who) of the step each stack level took (its cursor points just past it)."""
    out_e = np.empty(len(codes), np.int64)
    out_w = np.empty(len(codes), np.int8)
    for k in range(len(codes)):
        c = codes[k]
        xn = c // 2 // n
        xf = (c // 2) % n
        dn = sp[xn * m + m] - sp[xn * m]
        i, j = ci[k], cj[k]
        if j > 0 and i < dn:           # an observable step of both copies (or an unobservable normal one)
            e = eev[sp[xn * m] + i]
            out_e[k] = e
            out_w[k] = 0 if kind[e] == UO_NORMAL else 2
        else:                          # the faulty copy's slot i - 1
            e = eev[sp[xf * m] + (i - 1 - dn)]
            out_e[k] = e
            out_w[k] = 1
    return out_e, out_w


def bitset_bytes(n: int) -> int:
    """Bytes of the two bits (seen, on the stack) of each of the 2n² verifier codes."""
    return 8 * ((2 * n * n + 31) // 32)


def search_class(n: int, m: int, sp: np.ndarray, dst: np.ndarray, ev: np.ndarray, initial: np.ndarray,
                 kind: np.ndarray) -> Search:
    """Search the verifier of one fault class (``kind[e]``: UO_NORMAL, UO_FAULT, OBS_NORMAL or BLOCKED).

    Parameters
    ----------
    n, m : int
        Plant states and events.
    sp, dst, ev : int64 arrays
        The plant's edges as CSR rows per (state, event): row pointers (n*m + 1), then each edge's
        target and event, ordered by state and event.
    initial : int64 array
        Initial plant states.

    Raises ``DataError`` when the state marks of the 2n² verifier codes would exceed
    ``MAX_BITSET_BYTES``.
    """
    if bitset_bytes(n) > MAX_BITSET_BYTES:
        from ..errors import DataError

        raise DataError(f"the automaton has {n:,} states: its verifier has {2 * n * n:,} possible states, whose "
                        f"marks would take {bitset_bytes(n) / 2**30:.1f} GiB (at most "
                        f"{MAX_BITSET_BYTES / 2**30:.0f} GiB); split the model or abstract it first")
    a, b = np.meshgrid(initial, initial, indexing="ij")
    starts = np.unique((a.ravel() * n + b.ravel()) * 2).astype(np.int64)
    edst, eev, kind = dst.astype(np.int64), ev.astype(np.int64), kind.astype(np.int64)
    # first with the label-0 pairs stored once: the verdict (and, when diagnosable, all the work)
    marks = np.zeros((2 * n * n + 31) // 32, np.uint64)
    canon = np.unique(np.minimum(a.ravel(), b.ravel()) * n + np.maximum(a.ravel(), b.ravel())) * 2
    plant = (n, m, sp, edst, eev, kind)
    found, code, ci, cj, top, back, states = _search(plant, canon.astype(np.int64), marks, 1024, True)
    memory = bitset_bytes(n) + len(code) * (8 + 4 + 4)
    if not found:
        return Search(False, int(states), int(memory))
    # then the plain verifier, whose stack is the witness lasso (it stops at the first cycle too)
    marks[:] = 0
    found, code, ci, cj, top, back, states = _search(plant, starts, marks, 1024, False)
    memory = max(memory, bitset_bytes(n) + len(code) * (8 + 4 + 4))
    codes = code[: top + 1]
    e, w = _steps(codes, ci[: top + 1], cj[: top + 1], n, m, sp, eev, kind)
    p = int(np.flatnonzero(codes == back)[0])
    path = list(zip(e.tolist(), w.tolist()))
    return Search(True, int(states), int(memory), path[:p], path[p:])
