"""The lowering of a spec to a discrete-event model, the :class:`~.automaton.Automaton` of Definitions
4.1 and 4.2.  :func:`check_des` collects every issue of a spec; nothing after :func:`lower_des` looks a
name up.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import Issue, IssueList, Span, SpecError, did_you_mean
from .automaton import Automaton, from_edges, structure_problem  # noqa: F401  (from_edges: re-exported for callers)

NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*$")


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


def _check_sites(sites: dict, events: list, observable, smap, issues: IssueList) -> None:
    """The ``sites`` section: each site's events, which must be declared and observable."""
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


class _Checker:
    """The names and degrees of a ``des``/``fdes``/``fdeds`` spec checked, every issue collected."""

    def __init__(self, spec, smap, places: list[str], events: list[str], issues: IssueList):
        self.smap, self.issues, self.places, self.events = smap, issues, places, events
        self.crisp = spec.kind == "des"

    def degree_ok(self, v: float, span: Span, what: str) -> None:
        if not (0.0 <= v <= 1.0) or v != v:
            self.issues.add("E504", f"{what} must be a membership in [0, 1], but found '{v:g}'", span)
        elif self.crisp and v not in (0.0, 1.0):
            self.issues.add("E505", f"{what} of a crisp 'des' model must be 0 or 1, but found '{v:g}'; "
                            "use 'kind: fdes' for fuzzy degrees", span)

    def known(self, name: str, path: tuple, names: list[str], code: str, what: str) -> None:
        if name not in names:
            self.issues.add(code, f"unknown {what} '{name}'{did_you_mean(name, names)}", self.smap.span(path))

    def transitions(self, spec) -> None:
        """The ``transitions`` list: known places and events, degrees in [0, 1]."""
        for k, edge in enumerate(spec.transitions):
            self.known(edge.from_, ("transitions", k, "from"), self.places, "E501", "place")
            self.known(edge.to, ("transitions", k, "to"), self.places, "E501", "place")
            for j, e in enumerate([edge.event] if isinstance(edge.event, str) else edge.event):
                self.known(e, ("transitions", k, "event") if isinstance(edge.event, str)
                           else ("transitions", k, "event", j), self.events, "E502", "event")
            self.degree_ok(edge.degree, self.smap.span(("transitions", k, "degree")), "transition degree")

    def matrices(self, spec) -> None:
        """The ``matrices`` section: one n x n matrix of degrees per known event."""
        smap, n = self.smap, len(self.places)
        for ev_name, mat in spec.matrices.items():
            self.known(ev_name, ("matrices", ev_name), self.events, "E502", "event")
            if not (len(mat) == n and all(len(r) == n for r in mat)):
                found = f"{len(mat)}x{max((len(r) for r in mat), default=0)}" if mat else "an empty matrix"
                bad = next((i for i, r in enumerate(mat) if len(r) != n), None)
                if bad is not None:
                    found = f"{len(mat[bad])} entr{'y' if len(mat[bad]) == 1 else 'ies'} in row {bad + 1}"
                path = ("matrices", ev_name) if bad is None else ("matrices", ev_name, bad)
                self.issues.add("E503", f"transition matrix of event '{ev_name}' must be {n}x{n} (one row and column "
                                f"per place), but found {found}", smap.span(path))
                continue
            for i in range(n):
                for j in range(n):
                    self.degree_ok(float(mat[i][j]), smap.span(("matrices", ev_name, i, j)),
                                   f"entry ({i + 1}, {j + 1}) of the matrix of '{ev_name}'")

    def initial(self, init) -> None:
        """The initial state: a known place, a vector of n memberships or a map of memberships."""
        if isinstance(init, str):
            self.known(init, ("initial",), self.places, "E501", "place")
        elif isinstance(init, list):
            if len(init) != len(self.places):
                self.issues.add("E507", f"the initial state vector must have {len(self.places)} entries (one per "
                                f"place), but found {len(init)}", self.smap.span(("initial",)))
                return
            for k, v in enumerate(init):
                self.degree_ok(float(v), self.smap.span(("initial", k)), f"initial membership of '{self.places[k]}'")
        elif init is not None:
            for name, v in init.items():
                self.known(name, ("initial", name), self.places, "E501", "place")
                if name in self.places:
                    self.degree_ok(float(v), self.smap.span(("initial", name)), f"initial membership of '{name}'")


def _initial(init, places: list[str]) -> np.ndarray:
    """The initial state vector: the first place, a place's name, a vector or a map of memberships."""
    q0 = np.zeros(len(places))
    if init is None:
        q0[0] = 1.0
    elif isinstance(init, str):
        q0[places.index(init)] = 1.0
    elif isinstance(init, list):
        q0[:] = init
    else:
        for name, v in init.items():
            q0[places.index(name)] = v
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
    """Check a loaded ``des``/``fdes``/``fdeds`` spec (:func:`check_des`) and lower it (:func:`lower_des`).

    Raises
    ------
    SpecError
        With every issue of the file.
    """
    issues = check_des(loaded)
    if issues:
        raise SpecError(issues)
    return lower_des(loaded, rebuild)


def check_des(loaded) -> list[Issue]:
    """Every issue of a loaded ``des``/``fdes``/``fdeds`` spec (E501-E513), in file order.

    An ``fdeds`` model with no other issue then has its rule spec checked and
    bound (:func:`fddcli.des.fdeds.check_rules`).
    """
    spec, smap = loaded.model, loaded.smap
    issues = IssueList()
    places = _names(spec.places, "place", "places", smap, issues)
    events = _names(spec.events, "event", "events", smap, issues)
    if (why := structure_problem(len(places), len(events))) is not None:
        issues.add("E512", why, smap.span(("places",)))
        return issues.issues
    checker = _Checker(spec, smap, places, events, issues)
    checker.transitions(spec)
    checker.matrices(spec)
    checker.initial(spec.initial)
    _check_sections(spec, smap, issues)
    if spec.sites:
        _check_sites(spec.sites, events, _observable(spec), smap, issues)
    if spec.abstraction is not None:
        from .two_tank import check_abstraction

        check_abstraction(spec.abstraction, places, events, smap, issues, Path(loaded.file).parent)
    if issues.issues or spec.kind != "fdeds":
        return issues.issues
    from .fdeds import check_rules

    return check_rules(loaded, places, events)


def _observable(spec) -> np.ndarray:
    return np.array([True if isinstance(e, str) else e.observable for e in spec.events])


def lower_des(loaded, rebuild: bool = False) -> Automaton:
    """The :class:`Automaton` of a checked spec (:func:`check_des` found no issue); nothing after this
    looks a name up.  An ``abstraction`` uses its stored result when current, unless ``rebuild``."""
    spec = loaded.model
    places = [p if isinstance(p, str) else p.name for p in spec.places]
    events = [e if isinstance(e, str) else e.name for e in spec.events]
    structure = np.zeros((len(events), len(places), len(places)))
    for edge in spec.transitions:
        a, b = places.index(edge.from_), places.index(edge.to)
        for e in [edge.event] if isinstance(edge.event, str) else edge.event:
            k = events.index(e)
            structure[k, a, b] = max(structure[k, a, b], edge.degree)
    for ev_name, mat in spec.matrices.items():
        k = events.index(ev_name)
        structure[k] = np.maximum(structure[k], np.asarray(mat, dtype=float))
    abstraction = rules = None
    if spec.abstraction is not None:
        from .two_tank import abstract

        abstraction = abstract(spec.abstraction, places, events, rebuild, Path(loaded.file).parent,
                               model=spec.name or loaded.file, composition=spec.composition, loaded=loaded)
        structure = abstraction.structure
    if spec.kind == "fdeds":
        from .fdeds import bind_rules

        rules = bind_rules(loaded, places, events)
    fault_class, fault_places = _fault_labels(spec)
    return Automaton(tuple(places), tuple(events), structure, _initial(spec.initial, places), _observable(spec),
                     fault_class, fault_places, spec.composition, spec.kind, spec.name or loaded.file,
                     dt=spec.dt, integrator=spec.integrator,
                     sites={name: tuple(evs) for name, evs in spec.sites.items()} if spec.sites else None,
                     abstraction=abstraction, rules=rules)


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
