"""The index arrays the co-diagnosability verifier runs on: one failure class's normal automaton,
tracker and plant (shared by the fault-event and the specification-language problems)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .automaton import Automaton


def csr(n: int, m: int, src, ev, dst):
    """Transitions (src, ev, dst) as CSR rows per (state, event): row pointers (n*m + 1) and targets."""
    order = np.lexsort((dst, ev, src))
    sp = np.zeros(n * m + 1, np.int64)
    np.add.at(sp, src[order] * m + ev[order] + 1, 1)
    return np.cumsum(sp), np.asarray(dst[order], np.int64)


@dataclass(frozen=True)
class Problem:
    """The verifier's index arrays for one failure class: normal automaton N, tracker T, plant G."""

    name: str
    nN: int
    spN: np.ndarray
    dN: np.ndarray
    initN: np.ndarray
    nT: int
    tT: np.ndarray
    initT: int
    nG: int
    spG: np.ndarray
    dG: np.ndarray
    initG: np.ndarray


def fault_parts(auto: Automaton, fault: str):
    """What a problem for fault class ``fault`` is built from: which events are in the class, the
    plant without them (N, as CSR successors) and the whole plant (G), and the initial places."""
    src, ev, dst = auto.edges()
    n, m = auto.n_places, auto.n_events
    in_class = np.array([c == fault for c in auto.fault_class])
    spG, dG = csr(n, m, src, ev, dst)
    keep = ~in_class[ev]
    spN, dN = csr(n, m, src[keep], ev[keep], dst[keep])
    init = np.flatnonzero(auto.initial > 0).astype(np.int64)
    return in_class, (spN, dN), (spG, dG), init
