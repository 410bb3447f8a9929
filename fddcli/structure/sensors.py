"""All minimal sensor sets for detectability and isolability (Krysander and Frisk 2008).

Krysander and Frisk, "Sensor placement for fault diagnosis", IEEE Trans.
SMC-A 38(6), 2008. In a model without an under-determined part, a fault that
is not detectable sits in a Hall block of the just-determined part; a new
sensor on an unknown x makes it detectable exactly when x belongs to that
block or to a block that uses its unknowns, directly or not (Theorem 2).
The minimal sensor sets for detectability are the minimal hitting sets of
these *detectability sets* over the undetectable faults. For isolability the
same is done, for every fault fi, in the model with fi's equation left out
and for the faults that must be isolable from fi, on top of each minimal
detectability set (section VI). A sensor set is a multiset: measuring one
unknown twice adds redundancy. With ``faulty`` sensors each new sensor has
its own fault, which must be isolable from every other.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from .dm import dm_parts
from .model import Structure
from .selection import minimal_hitting_sets


class UnderDetermined(Exception):
    """Sensor placement needs a model without an under-determined part; ``unknowns`` are those in it."""

    def __init__(self, unknowns: list[str]):
        self.unknowns = unknowns
        super().__init__("the model is under-determined in " + ", ".join(f"'{u}'" for u in unknowns))


def detectability_sets(s: Structure, eqs: Sequence[int], faults: Sequence[int], positions: set[int]
                       ) -> list[list[int]]:
    """For each fault of ``faults`` in the just-determined part of ``eqs``: the unknowns a sensor may measure
    to make it detectable (empty sets are dropped)."""
    eqs = list(eqs)
    adj = [list(s.rows[e]) for e in eqs]
    parts = dm_parts(adj)
    blocks = parts.blocks
    where = {eqs[r]: b for b, (rs, _) in enumerate(blocks) for r in rs}  # equation -> its block
    var_block = {x: b for b, (_, xs) in enumerate(blocks) for x in xs}
    users: dict[int, set[int]] = {b: set() for b in range(len(blocks))}  # block -> blocks that use its unknowns
    for b, (rs, _) in enumerate(blocks):
        for r in rs:
            for x in adj[r]:
                a = var_block.get(x)
                if a is not None and a != b:
                    users[a].add(b)
    out = []
    for f in faults:
        fe = [e for e in s.fault_equations(f) if e in where]
        if not fe:
            continue
        reach, todo = {where[fe[0]]}, [where[fe[0]]]
        while todo:
            for c in users[todo.pop()]:
                if c not in reach:
                    reach.add(c)
                    todo.append(c)
        d = sorted(x for b in reach for x in blocks[b][1] if x in positions)
        if d:
            out.append(d)
    return out


def _parts(s: Structure):
    """The DM parts of ``s``; UnderDetermined when it has an under-determined part."""
    parts = dm_parts([list(r) for r in s.rows], range(len(s.unknowns)))
    if parts.under_vars:
        raise UnderDetermined([s.unknowns[x] for x in parts.under_vars])
    return parts


def _minimal(sets: list[tuple[int, ...]]) -> list[tuple[int, ...]]:
    """Multisets none of which contains another, sorted by size then lexicographically."""
    from collections import Counter

    uniq = sorted(set(sets), key=lambda t: (len(t), t))
    keep: list[tuple[int, ...]] = []
    for t in uniq:
        ct = Counter(t)
        if not any(all(ct[k] >= v for k, v in Counter(o).items()) for o in keep):
            keep.append(t)
    return keep


def sensors_for_detectability(s: Structure, positions: Sequence[int]) -> list[tuple[int, ...]]:
    """All minimal sets of new sensors (unknown indices) making every fault detectable that can be."""
    over = set(_parts(s).over_eqs)
    undetected = [f for f in range(len(s.faults)) if not any(e in over for e in s.fault_equations(f))]
    sets = detectability_sets(s, range(len(s.equations)), undetected, set(positions))
    if not sets:
        return []
    return minimal_hitting_sets(sets)


def sensors_for_isolability(s: Structure, positions: Sequence[int], required: np.ndarray | None = None,
                            faulty: Sequence[int] = ()) -> list[tuple[int, ...]]:
    """All minimal sets of new sensors for the required isolability (default: every fault from every other).

    ``required[i, j]`` true asks fault i isolable from fault j (made symmetric:
    structural isolability by sensors is decided pairwise); ``faulty`` lists
    the positions whose new sensors can fail.
    """
    _parts(s)
    nf = len(s.faults)
    req = ~np.eye(nf, dtype=bool) if required is None else np.asarray(required, dtype=bool)
    req = req & req.T
    positions = list(positions)
    bases = sensors_for_detectability(s, positions) or [()]
    out: list[tuple[int, ...]] = []
    for base in bases:
        t = s
        new_faults = []
        for x in base:
            t = t.with_sensors([s.unknowns[x]], faulty=x in faulty)
            if x in faulty:
                new_faults.append(len(t.faults) - 1)
        n2 = len(t.faults)
        req2 = np.zeros((n2, n2), dtype=bool)
        req2[:nf, :nf] = req
        req2[new_faults, :] = req2[:, new_faults] = True  # a new sensor's fault: isolable from every other fault
        req2[new_faults, new_faults] = False
        sets: list[list[int]] = []
        for fi in range(n2):
            rest = [e for e in range(len(t.equations)) if fi not in t.fault_rows[e]]
            targets = [fj for fj in range(n2) if req2[fi, fj]]
            sets += detectability_sets(t, rest, targets, set(positions))
        for h in minimal_hitting_sets(sets):
            out.append(tuple(sorted(base + h)))
    return _minimal(out)
