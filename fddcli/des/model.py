"""Discrete-event models as index arrays, and the lowering of a spec to them.

An :class:`Automaton` holds the transition structure of Definitions 4.1 and
4.2 as one matrix per event, ``structure[e, i, j]`` = degree of the
transition from place ``i`` to place ``j`` under event ``e`` (0/1 for a crisp
DES).  Nothing after :func:`lower` looks a name up.
"""
from __future__ import annotations

import re

import numpy as np

from ..errors import IssueList, Span, did_you_mean
from .automaton import Automaton, from_edges, structure_problem  # noqa: F401  (from_edges: re-exported for callers)

NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*$")
COMPOSITIONS = ("max-min", "max-product")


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


def _sites(sites: dict, events: list, observable, smap, issues: IssueList) -> dict[str, tuple[str, ...]]:
    """The ``sites`` section: each site's events, which must be declared and observable."""
    out = {}
    for name, evs in sites.items():
        if not NAME.match(name):
            issues.add("E511", f"site name '{name}' is not valid; expected letters, digits, '_', '.' or '-'",
                       smap.key_span(("sites", name)))
        for j, e in enumerate(evs):
            span = smap.span(("sites", name, j))
            if e not in events:
                issues.add("E502", f"unknown event '{e}'{did_you_mean(e, events)}", span)
            elif not observable[events.index(e)]:
                issues.add("E513", f"site '{name}' lists event '{e}', which is unobservable; a site observes "
                           "observable events only", span)
        out[name] = tuple(evs)
    return out


def _folder(file: str):
    """The folder of a spec file (what an abstraction's plant path is relative to)."""
    from pathlib import Path

    return Path(file).parent


class _Lowering:
    """The names of a ``des``/``fdes``/``fdeds`` spec resolved to indices, every issue collected."""

    def __init__(self, spec, smap, places: list[str], events: list[str], issues: IssueList):
        self.smap, self.issues, self.places, self.events = smap, issues, places, events
        self.pidx = {p: k for k, p in enumerate(places)}
        self.eidx = {e: k for k, e in enumerate(events)}
        self.crisp = spec.kind == "des"

    def degree_ok(self, v: float, span: Span, what: str) -> bool:
        if not (0.0 <= v <= 1.0) or v != v:
            self.issues.add("E504", f"{what} must be a membership in [0, 1], but found '{v:g}'", span)
            return False
        if self.crisp and v not in (0.0, 1.0):
            self.issues.add("E505", f"{what} of a crisp 'des' model must be 0 or 1, but found '{v:g}'; "
                            "use 'kind: fdes' for fuzzy degrees", span)
            return False
        return True

    def place(self, name: str, path: tuple) -> int | None:
        if name not in self.pidx:
            self.issues.add("E501", f"unknown place '{name}'{did_you_mean(name, self.places)}", self.smap.span(path))
            return None
        return self.pidx[name]

    def event(self, name: str, path: tuple) -> int | None:
        if name not in self.eidx:
            self.issues.add("E502", f"unknown event '{name}'{did_you_mean(name, self.events)}", self.smap.span(path))
            return None
        return self.eidx[name]

    def transitions(self, spec, structure: np.ndarray) -> None:
        """The ``transitions`` list into ``structure`` (the largest degree of an edge given twice)."""
        smap = self.smap
        for k, edge in enumerate(spec.transitions):
            a = self.place(edge.from_, ("transitions", k, "from"))
            b = self.place(edge.to, ("transitions", k, "to"))
            evs = [edge.event] if isinstance(edge.event, str) else edge.event
            ids = [self.event(e, ("transitions", k, "event") if isinstance(edge.event, str)
                              else ("transitions", k, "event", j)) for j, e in enumerate(evs)]
            ok = self.degree_ok(edge.degree, smap.span(("transitions", k, "degree")), "transition degree")
            if a is not None and b is not None and ok:
                for e in ids:
                    if e is not None:
                        structure[e, a, b] = max(structure[e, a, b], edge.degree)

    def matrices(self, spec, structure: np.ndarray) -> None:
        """The ``matrices`` section (one n x n matrix per event) into ``structure``."""
        smap, n = self.smap, len(self.places)
        for ev_name, mat in spec.matrices.items():
            e = self.event(ev_name, ("matrices", ev_name))
            rows_ok = len(mat) == n and all(len(r) == n for r in mat)
            if not rows_ok:
                found = f"{len(mat)}x{max((len(r) for r in mat), default=0)}" if mat else "an empty matrix"
                bad = next((i for i, r in enumerate(mat) if len(r) != n), None)
                path = ("matrices", ev_name) if bad is None else ("matrices", ev_name, bad)
                self.issues.add("E503", f"transition matrix of event '{ev_name}' must be {n}x{n} (one row and column "
                                f"per place), but found "
                                f"{found if bad is None else _entries(len(mat[bad])) + f' in row {bad + 1}'}",
                                smap.span(path))
                continue
            arr = np.asarray(mat, dtype=float)
            for i in range(n):
                for j in range(n):
                    if not self.degree_ok(arr[i, j], smap.span(("matrices", ev_name, i, j)),
                                          f"entry ({i + 1}, {j + 1}) of the matrix of '{ev_name}'"):
                        arr[i, j] = 0.0
            if e is not None:
                structure[e] = np.maximum(structure[e], arr)

    def initial(self, init) -> np.ndarray:
        """The initial state vector: the first place, a place's name, a vector or a map of memberships."""
        smap, n = self.smap, len(self.places)
        q0 = np.zeros(n)
        if init is None:
            q0[0] = 1.0
        elif isinstance(init, str):
            p = self.place(init, ("initial",))
            if p is not None:
                q0[p] = 1.0
        elif isinstance(init, list):
            if len(init) != n:
                self.issues.add("E507", f"the initial state vector must have {n} entries (one per place), "
                                f"but found {len(init)}", smap.span(("initial",)))
            else:
                for k, v in enumerate(init):
                    if self.degree_ok(float(v), smap.span(("initial", k)),
                                      f"initial membership of '{self.places[k]}'"):
                        q0[k] = v
        else:
            for name, v in init.items():
                p = self.place(name, ("initial", name))
                if p is not None and self.degree_ok(float(v), smap.span(("initial", name)),
                                                    f"initial membership of '{name}'"):
                    q0[p] = v
        return q0


def _check_sections(spec, smap, issues: IssueList) -> None:
    """The sections that depend on the kind (``rules`` for fdeds only) or exclude each other."""
    if spec.kind != "fdeds" and spec.rules is not None:
        issues.add("E508", f"'rules' is only for 'kind: fdeds', but this is a '{spec.kind}' model",
                   smap.key_span(("rules",)))
    if spec.kind == "fdeds" and spec.rules is None:
        issues.add("E508", "an 'fdeds' model needs 'rules': a 'kind: fuzzy' rule spec giving the state "
                   "changes", smap.span(()))
    if spec.abstraction is not None and (spec.transitions or spec.matrices):
        issues.add("E510", "give either 'abstraction' or 'transitions'/'matrices', not both",
                   smap.key_span(("abstraction",)))


def _fault_labels(spec):
    """Each event's fault class (None for a normal event) and which places are fault places."""
    fault_class = []
    for e in spec.events:
        f = False if isinstance(e, str) else e.fault
        fault_class.append(None if f is False else (e.name if f is True else f))
    return tuple(fault_class), np.array([False if isinstance(p, str) else p.fault for p in spec.places])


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
    if (why := structure_problem(n, m)) is not None:
        issues.add("E512", why, smap.span(("places",)))
        issues.raise_if_any()
    structure = np.zeros((m, n, n))
    names = _Lowering(spec, smap, places, events, issues)
    names.transitions(spec, structure)
    names.matrices(spec, structure)
    q0 = names.initial(spec.initial)
    observable = np.array([True if isinstance(e, str) else e.observable for e in spec.events])
    fault_class, fault_places = _fault_labels(spec)
    _check_sections(spec, smap, issues)
    extra: dict = {"dt": spec.dt, "integrator": spec.integrator}
    if spec.sites:
        extra["sites"] = _sites(spec.sites, events, observable, smap, issues)
    if spec.abstraction is not None:
        from .two_tank import check_abstraction

        check_abstraction(spec.abstraction, places, events, smap, issues, _folder(loaded.file))
    issues.raise_if_any()
    if spec.abstraction is not None:
        from .two_tank import abstract

        result = abstract(spec.abstraction, places, events, rebuild, _folder(loaded.file),
                          model=spec.name or loaded.file, composition=spec.composition, loaded=loaded)
        structure = result.structure
        extra["abstraction"] = result
    auto = Automaton(tuple(places), tuple(events), structure, q0, observable, fault_class,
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
