"""Discrete-event models as index arrays, and the lowering of a spec to them.

An :class:`Automaton` holds the transition structure of Definitions 4.1 and
4.2 as one matrix per event, ``structure[e, i, j]`` = degree of the
transition from place ``i`` to place ``j`` under event ``e`` (0/1 for a crisp
DES).  Nothing after :func:`lower` looks a name up.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from ..errors import IssueList, Span, did_you_mean

NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*$")
COMPOSITIONS = ("max-min", "max-product")


@dataclass(frozen=True)
class Automaton:
    """A crisp or fuzzy discrete-event model over ``n`` places and ``m`` events.

    Attributes
    ----------
    places, events : tuple of str
        Names, in the order of the array axes.
    structure : ndarray, shape (m, n, n)
        ``structure[e, i, j]`` in [0, 1]: transition degree from place i to j under event e.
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
    """

    places: tuple[str, ...]
    events: tuple[str, ...]
    structure: np.ndarray
    initial: np.ndarray
    observable: np.ndarray
    fault_class: tuple
    fault_places: np.ndarray
    composition: str = "max-min"
    kind: str = "des"
    name: str = "model"
    marked: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict, compare=False)

    @property
    def n_places(self) -> int:
        return len(self.places)

    @property
    def n_events(self) -> int:
        return len(self.events)

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Crisp edge list ``(src, event, dst)`` of every transition with a non-zero degree."""
        e, i, j = np.nonzero(self.structure > 0)
        return i.astype(np.int64), e.astype(np.int64), j.astype(np.int64)

    def fault_classes(self) -> list[str]:
        """Fault class names in order of first appearance."""
        out: list[str] = []
        for c in self.fault_class:
            if c is not None and c not in out:
                out.append(c)
        return out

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
        return Automaton(self.places, self.events, self.structure, self.initial, obs, fc,
                         self.fault_places, self.composition, self.kind, self.name, self.marked, self.extra)


#: the largest transition structure (|Σ|·|X|² float64 entries) a model may allocate
MAX_STRUCTURE_BYTES = 8 * 2**30


def structure_problem(n_places: int, n_events: int) -> str | None:
    """Why a dense structure of ``n_events`` × ``n_places``² is refused (too large), else None.

    Checked before allocating, so a 200,000-state file is refused at once
    instead of asking numpy for hundreds of GiB.
    """
    need = 8 * n_events * n_places * n_places
    if need <= MAX_STRUCTURE_BYTES:
        return None
    events = f"{n_events:,} event" + ("" if n_events == 1 else "s")
    return (f"the model is too large: {n_places:,} states and {events} need {need / 2**30:,.1f} GiB "
            f"for the transition structure (|events|·|states|² numbers), more than the "
            f"{MAX_STRUCTURE_BYTES / 2**30:.0f} GiB allowed; reduce the model first")


def from_edges(places, events, edges, initial, observable=None, faults=None, name="model",
               marked=(), kind="des") -> Automaton:
    """Build a crisp :class:`Automaton` from an edge list of names.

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
    if (why := structure_problem(len(places), len(events))) is not None:
        from ..errors import DataError

        raise DataError(why)
    s = np.zeros((len(events), len(places), len(places)))
    for a, e, b in edges:
        s[ei[e], pi[a], pi[b]] = 1.0
    q0 = np.zeros(len(places))
    for p in initial:
        q0[pi[p]] = 1.0
    obs = np.ones(len(events), bool) if observable is None else np.asarray(observable, bool)
    fc = tuple([None] * len(events)) if faults is None else tuple(faults)
    return Automaton(places, events, s, q0, obs, fc, np.zeros(len(places), bool), "max-min", kind, name,
                     tuple(marked))


def _entries(k: int) -> str:
    return f"{k} entry" if k == 1 else f"{k} entries"


def _names(items, what: str, path: str, smap, issues: IssueList):
    out, seen = [], {}
    for k, it in enumerate(items):
        name = it if isinstance(it, str) else it.name
        sub = (path, k) if isinstance(it, str) else (path, k, "name")
        span = smap.span(sub)
        if not NAME.match(name):
            issues.add("E511", f"{what} name '{name}' is not valid; expected letters, digits, '_', '.' or '-'",
                       span)
        if name in seen:
            issues.add("E506", f"{what} '{name}' is declared twice (first at line {seen[name].line})", span)
        seen.setdefault(name, span)
        out.append(name)
    return out


def lower(loaded, rebuild: bool = False) -> Automaton:
    """Check a loaded ``des``/``fdes``/``fdeds`` spec and lower it to an :class:`Automaton`.

    Every issue of the file is collected before raising one ``SpecError``.  An
    ``abstraction`` uses its stored result when current, unless ``rebuild``.
    """
    spec, smap = loaded.model, loaded.smap
    issues = IssueList()
    places = _names(spec.places, "place", "places", smap, issues)
    events = _names(spec.events, "event", "events", smap, issues)
    n, m = len(places), len(events)
    pidx = {p: k for k, p in enumerate(places)}
    eidx = {e: k for k, e in enumerate(events)}
    if (why := structure_problem(n, m)) is not None:
        issues.add("E512", why, smap.span(("places",)))
        issues.raise_if_any()
    structure = np.zeros((m, n, n))
    crisp = spec.kind == "des"

    def degree_ok(v: float, span: Span, what: str) -> bool:
        if not (0.0 <= v <= 1.0) or v != v:
            issues.add("E504", f"{what} must be a membership in [0, 1], but found '{v:g}'", span)
            return False
        if crisp and v not in (0.0, 1.0):
            issues.add("E505", f"{what} of a crisp 'des' model must be 0 or 1, but found '{v:g}'; "
                       "use 'kind: fdes' for fuzzy degrees", span)
            return False
        return True

    def place(name: str, path: tuple) -> int | None:
        if name not in pidx:
            issues.add("E501", f"unknown place '{name}'{did_you_mean(name, places)}", smap.span(path))
            return None
        return pidx[name]

    def event(name: str, path: tuple) -> int | None:
        if name not in eidx:
            issues.add("E502", f"unknown event '{name}'{did_you_mean(name, events)}", smap.span(path))
            return None
        return eidx[name]

    for k, edge in enumerate(spec.transitions):
        a = place(edge.from_, ("transitions", k, "from"))
        b = place(edge.to, ("transitions", k, "to"))
        evs = [edge.event] if isinstance(edge.event, str) else edge.event
        ids = [event(e, ("transitions", k, "event") if isinstance(edge.event, str)
                     else ("transitions", k, "event", j)) for j, e in enumerate(evs)]
        ok = degree_ok(edge.degree, smap.span(("transitions", k, "degree")), "transition degree")
        if a is not None and b is not None and ok:
            for e in ids:
                if e is not None:
                    structure[e, a, b] = max(structure[e, a, b], edge.degree)

    for ev_name, mat in spec.matrices.items():
        e = event(ev_name, ("matrices", ev_name))
        rows_ok = len(mat) == n and all(len(r) == n for r in mat)
        if not rows_ok:
            found = f"{len(mat)}x{max((len(r) for r in mat), default=0)}" if mat else "an empty matrix"
            bad = next((i for i, r in enumerate(mat) if len(r) != n), None)
            path = ("matrices", ev_name) if bad is None else ("matrices", ev_name, bad)
            issues.add("E503", f"transition matrix of event '{ev_name}' must be {n}x{n} (one row and column "
                       f"per place), but found {found if bad is None else _entries(len(mat[bad])) + f' in row {bad + 1}'}",
                       smap.span(path))
            continue
        arr = np.asarray(mat, dtype=float)
        for i in range(n):
            for j in range(n):
                if not degree_ok(arr[i, j], smap.span(("matrices", ev_name, i, j)),
                                 f"entry ({i + 1}, {j + 1}) of the matrix of '{ev_name}'"):
                    arr[i, j] = 0.0
        if e is not None:
            structure[e] = np.maximum(structure[e], arr)

    q0 = np.zeros(n)
    init = spec.initial
    if init is None:
        q0[0] = 1.0
    elif isinstance(init, str):
        p = place(init, ("initial",))
        if p is not None:
            q0[p] = 1.0
    elif isinstance(init, list):
        if len(init) != n:
            issues.add("E507", f"the initial state vector must have {n} entries (one per place), "
                       f"but found {len(init)}", smap.span(("initial",)))
        else:
            for k, v in enumerate(init):
                if degree_ok(float(v), smap.span(("initial", k)), f"initial membership of '{places[k]}'"):
                    q0[k] = v
    else:
        for name, v in init.items():
            p = place(name, ("initial", name))
            if p is not None and degree_ok(float(v), smap.span(("initial", name)),
                                           f"initial membership of '{name}'"):
                q0[p] = v

    observable = np.array([True if isinstance(e, str) else e.observable for e in spec.events])
    fault_class = []
    for e in spec.events:
        f = False if isinstance(e, str) else e.fault
        fault_class.append(None if f is False else (e.name if f is True else f))
    fault_places = np.array([False if isinstance(p, str) else p.fault for p in spec.places])

    if spec.kind != "fdeds" and spec.rules is not None:
        issues.add("E508", f"'rules' is only for 'kind: fdeds', but this is a '{spec.kind}' model",
                   smap.key_span(("rules",)))
    if spec.kind == "fdeds" and spec.rules is None:
        issues.add("E508", "an 'fdeds' model needs 'rules': a 'kind: fuzzy' rule spec giving the state "
                   "changes", smap.span(()))
    if spec.abstraction is not None and (spec.transitions or spec.matrices):
        issues.add("E510", "give either 'abstraction' or 'transitions'/'matrices', not both",
                   smap.key_span(("abstraction",)))
    extra: dict = {"dt": spec.dt, "integrator": spec.integrator}
    if spec.abstraction is not None:
        from .two_tank import check_abstraction

        check_abstraction(spec.abstraction, places, events, smap, issues)
    issues.raise_if_any()
    if spec.abstraction is not None:
        from .two_tank import abstract

        result = abstract(spec.abstraction, places, events, rebuild)
        structure = result.structure
        extra["abstraction"] = result
    auto = Automaton(tuple(places), tuple(events), structure, q0, observable, tuple(fault_class),
                     fault_places, spec.composition, spec.kind, spec.name or loaded.file, (), extra)
    if spec.kind == "fdeds":
        from .fdeds import bind_rules

        extra["rules"] = bind_rules(loaded, auto)
    return auto


def load_model(path: str, display: str | None = None, rebuild: bool = False) -> Automaton:
    """Load a model file: a ``.yaml`` spec, a libFAUDES ``.gen`` or a UMDES ``.fsm`` file.

    ``rebuild`` simulates a spec's ``abstraction`` even when it stores a current result.
    """
    low = str(path).lower()
    if low.endswith(".gen") or low.endswith(".fsm"):
        from .formats import read_fsm, read_gen

        return read_gen(path) if low.endswith(".gen") else read_fsm(path)
    from ..spec.document import load_spec

    return lower(load_spec(path, expected=("des", "fdes", "fdeds"), display=display), rebuild)
