"""MSO sets found for a required detectability and isolability, without enumerating them all.

A model of high redundancy has far more MSO sets than a search can list (the
gas network's fault model, φ = 18), yet a residual selection needs only one
set per property. Krysander's reduction finds it directly: for "fault i
isolable from fault j" take the over-determined part of the model without
fault j's equations, M = (M₀ \\ E(fj))⁺, which holds an equation of fault i
exactly when the property is structurally possible (:mod:`.isolability`);
then remove equations one at a time, each time the one whose removal leaves
the smallest over-determined part that still holds an equation of fault i,
until the redundancy is 1. A proper subset is never lost: fault i's equation
lies in some MSO set M₁ ⊊ M while φ(M) > 1, and removing an equation outside
M₁ keeps M₁ (Krysander, Åslund and Nyberg 2008, section IV: an MSO set is a
PSO set of redundancy 1, and removing an equation of a PSO set lowers its
redundancy by exactly one). Each step costs |M| matchings; a set costs
φ − 1 steps.

The selection asks, per detectable fault, for one set that keeps the fault
and leaves out every fault it is isolable from; when no set does, one set per
pair still unmet. The sets found are deduplicated and sorted.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from .mso import _matched, _plus, _plus_without


def reduce_to_mso(rows: Sequence[Sequence[int]], model: Sequence[int], keep: set) -> tuple[int, ...]:
    """An MSO set inside the PSO set ``model`` that holds an equation of ``keep`` (Krysander's reduction).

    Parameters
    ----------
    rows : for each equation of the structure the unknowns it contains.
    model : a PSO set (its own over-determined part) meeting ``keep``.
    keep : equations of which the result must hold one (a fault's equations).

    Each step removes the equation whose removal leaves the smallest
    over-determined part still meeting ``keep`` (the lowest index on a tie);
    the parts come from one maximum matching carried from step to step
    (:func:`fddcli.structure.mso._plus_without`: one augmenting path each).
    """
    part, rm, cm = _matched(rows, sorted(model))
    while sum(1 for c in rm.values() if c < 0) > 1:
        best = None
        for e in sorted(part):
            kept, rm2, cm2 = _plus_without(part, rm, cm, e)
            if keep.intersection(kept) and (best is None or len(kept) < len(best[0])):
                best = kept, rm2, cm2
        kept, rm, cm = best
        part = {r: part[r] for r in kept}
    return tuple(sorted(part))


def targeted_sets(s, detect: Sequence[bool], isolable: np.ndarray) -> list[tuple[int, ...]]:
    """MSO sets of structure ``s`` meeting every required detectability and isolability, sorted.

    ``detect[f]`` requires fault f detectable, ``isolable[i, j]`` fault i isolable from fault j; a
    requirement the structure cannot meet is left out (the caller compares what the sets give).
    """
    nf = len(s.faults)
    rows = [list(r) for r in s.rows]
    E = [set(s.fault_equations(f)) for f in range(nf)]
    found: list[tuple[int, ...]] = []

    def met(i, j) -> bool:
        return any(E[i] & set(m) and not (j is not None and E[j] & set(m)) for m in found)

    def seek(i, without) -> bool:
        rest = [e for e in range(len(rows)) if not any(e in E[j] for j in without)]
        model = [rest[k] for k in _plus([rows[e] for e in rest])]
        if not E[i] & set(model):
            return False
        found.append(reduce_to_mso(rows, model, E[i]))
        return True

    for i in range(nf):
        need = [j for j in range(nf) if j != i and isolable[i, j] and not met(i, j)]
        if need and seek(i, need):
            continue
        for j in need:
            if not met(i, j):
                seek(i, [j])
        if detect[i] and not met(i, None):
            seek(i, [])
    return sorted(set(found))
