"""Detectability, isolability, ambiguity groups and fault signature matrices of a structure.

Convention (fdd's, stated once): ``isolable[i][j]`` is true when fault i is
isolable from fault j, that is fault i is detectable in the model with the
equations of fault j left out (Krysander and Frisk 2008, Definition 2); the
diagonal is false. faultdiagnosistoolbox's ``IsolabilityAnalysis`` returns
the complement as integers (its ``im[i, j]`` is 1 when fault i is *not*
isolable from fault j, its docstring says the opposite); ``1 - isolable``
is its matrix.

Detectability under a causality uses the over-determined part of
:func:`fddcli.structure.dm.over_determined` (mixed, integral or derivative
causality; Frisk et al. 2012).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from .dm import over_determined
from .model import Structure

CAUSALITIES = ("mixed", "int", "der")


def detectable(s: Structure, causality: str = "mixed", eqs: Sequence[int] | None = None) -> tuple[bool, ...]:
    """Per fault: whether it enters the over-determined part of ``eqs`` (default: all equations)."""
    eqs = range(len(s.equations)) if eqs is None else eqs
    plus = over_determined(s.rows, eqs, causality)
    hit = {f for e in plus for f in s.fault_rows[e]}
    return tuple(f in hit for f in range(len(s.faults)))


def isolability(s: Structure, causality: str = "mixed") -> np.ndarray:
    """The single-fault isolability matrix, bool (faults, faults): [i, j] true iff fi is isolable from fj."""
    nf = len(s.faults)
    out = np.zeros((nf, nf), dtype=bool)
    for j in range(nf):
        rest = [e for e in range(len(s.equations)) if j not in s.fault_rows[e]]
        out[:, j] = detectable(s, causality, rest)
        out[j, j] = False
    return out


def fsm(s: Structure, sets: Sequence[Sequence[int]]) -> np.ndarray:
    """The fault signature matrix of equation sets, bool (sets, faults): [k, f] iff f enters set k."""
    F = s.F.astype(bool)  # the faults of each equation
    return np.array([F[list(eqs)].any(axis=0) for eqs in sets], dtype=bool).reshape(len(sets), len(s.faults))


def isolability_of_tests(signatures: np.ndarray) -> np.ndarray:
    """Isolability achieved by residuals with a fault signature matrix (tests, faults).

    [i, j] true iff some residual is sensitive to fault i and not to fault j
    (structured residuals: a single fault i alarms only residuals of its column).
    """
    S = np.asarray(signatures, dtype=bool)
    return (S[:, :, None] & ~S[:, None, :]).any(axis=0)


def ambiguity_groups(isol: np.ndarray, det: Sequence[bool]) -> list[list[int]]:
    """Detectable faults that cannot be told apart: connected components of "neither isolable from the other".

    Singletons are included (a fully isolable fault is its own group); the
    undetectable faults are left out (they form no group: nothing sees them).
    """
    from scipy.sparse.csgraph import connected_components

    seen = np.flatnonzero(det)
    both = ~isol & ~isol.T
    labels = connected_components(both[np.ix_(seen, seen)], directed=False)[1]
    groups: dict[int, list[int]] = {}
    for label, f in zip(labels.tolist(), seen.tolist()):
        groups.setdefault(label, []).append(f)
    return list(groups.values())
