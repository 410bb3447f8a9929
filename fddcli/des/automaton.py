"""The discrete-event model as index arrays: :class:`Automaton` and :func:`from_edges`.

An :class:`Automaton` holds the transition structure of Definitions 4.1 and
4.2 as one matrix per event, ``structure[e, i, j]`` = degree of the
transition from place ``i`` to place ``j`` under event ``e`` (0/1 for a crisp
DES).  A crisp automaton read from a file keeps only its edge list
(``sparse``) and builds the dense matrices on first use, so a
10,000-state plant (6·10⁸ matrix entries) can be checked for
diagnosability or converted without ever holding them.

This module sits below both :mod:`.model` (spec lowering, ``load_model``)
and :mod:`.formats` (file readers and writers), so neither imports the other
back.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from ..errors import DataError, did_you_mean

if TYPE_CHECKING:
    from .fdeds import BoundRules

#: dense (m, n, n) matrices beyond this many entries (400 MB of float64) are refused
MAX_DENSE_ENTRIES = 50_000_000


def structure_problem(n_places: int, n_events: int) -> str | None:
    """Why dense matrices of ``n_events`` × ``n_places``² are refused (too large), else None.

    Checked before allocating, so a 200,000-state model is refused at once
    instead of asking numpy for hundreds of GiB.
    """
    need = n_events * n_places * n_places
    if need <= MAX_DENSE_ENTRIES:
        return None
    events = f"{n_events:,} event" + ("" if n_events == 1 else "s")
    return (f"the model is too large: {n_places:,} states and {events} need {8 * need / 2**30:,.1f} GiB "
            f"for the transition matrices (|events|·|states|² numbers), more than the "
            f"{8 * MAX_DENSE_ENTRIES / 2**30:.1f} GiB allowed")


@dataclass(frozen=True)
class Automaton:
    """A crisp or fuzzy discrete-event model over ``n`` places and ``m`` events.

    Attributes
    ----------
    places, events : tuple of str
        Names, in the order of the array axes.
    dense : ndarray, shape (m, n, n), or None
        The transition degrees when built from a spec; None for a crisp automaton
        given by its edge list (``sparse``); read it through ``structure``.
    initial : ndarray, shape (n,)
        Initial state vector q0 (memberships of the places).
    observable : ndarray of bool, shape (m,)
    fault_class : tuple of (str or None), length m
        Fault class of each event (None for a normal event).
    fault_places : ndarray of bool, shape (n,)
    composition : str
        'max-min' or 'max-product' (eq 4-1 and Example 4.5).
    kind : str
        'des', 'fdes' or 'fdeds'.
    dt, integrator, rules : float, str, BoundRules or None
        An ``fdeds`` model's step, integrator (eq 4-17 or 4-20) and bound rule base.
    sites, abstraction, gen_flags
        The spec's ``sites`` (site -> its events), the abstraction its structure came from, and a
        libFAUDES file's event flags (written back by ``to_gen``).
    sparse : tuple of three int64 arrays, or None
        Crisp edge list ``(src, event, dst)`` without repeats, ordered by event, source, target.
    """

    places: tuple[str, ...]
    events: tuple[str, ...]
    dense: np.ndarray | None
    initial: np.ndarray
    observable: np.ndarray
    fault_class: tuple
    fault_places: np.ndarray
    composition: str = "max-min"
    kind: str = "des"
    name: str = "model"
    marked: tuple[str, ...] = ()
    dt: float = field(default=0.1, compare=False)
    integrator: str = field(default="euler", compare=False)
    sites: dict[str, tuple[str, ...]] | None = field(default=None, compare=False)
    # a des.results.Abstraction, named and not imported: that module imports this one
    abstraction: Abstraction | None = field(default=None, compare=False)  # noqa: F821
    rules: BoundRules | None = field(default=None, compare=False)
    gen_flags: dict[str, str] = field(default_factory=dict, compare=False)
    sparse: tuple | None = field(default=None, compare=False)

    @property
    def n_places(self) -> int:
        return len(self.places)

    @property
    def n_events(self) -> int:
        return len(self.events)

    @property
    def structure(self) -> np.ndarray:
        """Transition degrees, shape (m, n, n); built from the edge list on first use.

        Raises ``DataError`` when :func:`structure_problem` refuses the size.
        """
        if self.dense is None:
            m, n = self.n_events, self.n_places
            if (why := structure_problem(n, m)) is not None:
                raise DataError(why + "; 'fdd diagnosability', 'fdd des convert' and 'fdd des dot' work on it "
                                "without them", self.name)
            s = np.zeros((m, n, n))
            src, ev, dst = self.sparse
            s[ev, src, dst] = 1.0
            object.__setattr__(self, "dense", s)  # a cache: the value follows from `sparse`
        return self.dense

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Crisp edge list ``(src, event, dst)`` of every transition with a non-zero degree."""
        if self.sparse is not None:
            return self.sparse
        e, i, j = np.nonzero(self.dense > 0)
        return i.astype(np.int64), e.astype(np.int64), j.astype(np.int64)

    def degree(self, e: int, i: int, j: int) -> float:
        """Degree of the transition from place ``i`` to ``j`` under event ``e``."""
        return 1.0 if self.sparse is not None else float(self.dense[e, i, j])

    def is_crisp(self) -> bool:
        """True when every transition degree and initial membership is 0 or 1."""
        degrees = {1.0} if self.sparse is not None else set(np.unique(self.dense).tolist())
        return degrees <= {0.0, 1.0} and set(np.unique(self.initial).tolist()) <= {0.0, 1.0}

    def require_crisp(self, what: str) -> None:
        """``DataError`` unless :meth:`is_crisp`: ``what`` (a file format) holds crisp automata only."""
        if not self.is_crisp():
            raise DataError(f"{what} holds crisp automata only, but the model has fuzzy transition degrees", self.name)

    def fault_classes(self) -> list[str]:
        """Fault class names in order of first appearance."""
        return list(dict.fromkeys(c for c in self.fault_class if c is not None))

    def with_overrides(self, faults: list[str] | None = None,
                       unobservable: list[str] | None = None) -> Automaton:
        """A copy whose fault events and/or unobservable events are replaced.

        Raises ``ValueError`` naming an event the model does not declare.
        """
        for names in (faults or [], unobservable or []):
            for n in names:
                if n not in self.events:
                    raise ValueError(f"unknown event '{n}'{did_you_mean(n, self.events)}; "
                                     f"the model declares {', '.join(repr(e) for e in self.events)}")
        fc = self.fault_class
        obs = self.observable
        if faults is not None:
            fc = tuple(e if e in faults else None for e in self.events)
        if unobservable is not None:
            obs = np.array([e not in unobservable for e in self.events])
        return replace(self, observable=obs, fault_class=fc)


def from_edges(places, events, edges, initial, observable=None, faults=None, name="model",
               marked=(), gen_flags=None) -> Automaton:
    """Build a crisp :class:`Automaton` from an edge list of names (kept sparse).

    Parameters
    ----------
    places, events : sequence of str
    edges : iterable of (from, event, to)
    initial : sequence of str
        Initial places (membership 1).
    observable : sequence of bool, optional (default: all observable)
    faults : sequence of (str or None), optional (default: no fault events)
    """
    places, events = tuple(places), tuple(events)
    pi = {p: k for k, p in enumerate(places)}
    ei = {e: k for k, e in enumerate(events)}
    triples = np.array([(pi[a], ei[e], pi[b]) for a, e, b in edges], np.int64).reshape(-1, 3)
    return from_index_edges(places, events, (triples[:, 0], triples[:, 1], triples[:, 2]),
                            [pi[p] for p in initial], observable, faults, name, marked, gen_flags)


def from_index_edges(places, events, edges, initial, observable=None, faults=None, name="model",
                     marked=(), gen_flags=None) -> Automaton:
    """Build a crisp :class:`Automaton` from index arrays: ``edges`` is ``(src, ev, dst)``, one entry per
    transition, and ``initial`` holds place indices."""
    src, ev, dst = edges
    places, events = tuple(places), tuple(events)
    n, m = len(places), len(events)
    # the order of np.nonzero(structure): by event, then source, then target
    key = np.unique((np.asarray(ev, np.int64) * n + np.asarray(src, np.int64)) * n + np.asarray(dst, np.int64))
    sparse = (key // n % n, key // n // n, key % n)
    q0 = np.zeros(n)
    q0[np.asarray(list(initial), np.int64)] = 1.0
    obs = np.ones(m, bool) if observable is None else np.asarray(observable, bool)
    fc = tuple([None] * m) if faults is None else tuple(faults)
    return Automaton(places, events, None, q0, obs, fc, np.zeros(n, bool), name=name, marked=tuple(marked),
                     gen_flags=dict(gen_flags or {}), sparse=sparse)
