"""Build a runnable diagnoser from a ``kind: diagnoser`` or ``kind: fuzzy`` spec.

``build`` checks every name of the spec against the others (sources, events,
places, super events, rule-base variables; codes E801-E814, all issues of the file
collected), loads the referenced rule bases, and lowers the rule form into
one :class:`~fddcli.diagnose.engine.RuleProgram` per diagnoser kind.

Signals.  Per sample the data signals are the normalised sources
(``0 .. S-1``), the product-alphabet events (``S .. S+E-1``) and the
super events (``S+E .. S+E+Z-1``, section 6.3.2.2); place ``p`` is signal
``S + E + Z + p``.

A ``kind: fuzzy`` spec given directly becomes a diagnoser with one rule base
(``--kind`` picks the system): an input named like an output (or like an
output without its ``_next`` suffix) is a place, every other input a source
read from the column of its name (or ``r.<name>``) as is; the output
``<place>_next`` (FDES) or ``<place>_change`` (FDEDS) writes ``<place>``.  Places named ``zero_*`` start at 1 and
carry no alarm threshold; the other places start at 0 with threshold 0.5.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..compile.check import place_of
from ..errors import Issue, IssueList, SpecError, did_you_mean

if TYPE_CHECKING:
    from .engine import Binding, RuleProgram

#: kind -> section of the diagnoser spec
KINDS = ("fdes", "fdeds")
DEFAULT_FAULT_THRESHOLD = 0.5


@dataclass(frozen=True, eq=False)
class RuleForm:
    """A lowered rule-form diagnoser (FDES or FDEDS)."""

    program: RuleProgram
    dynamic: bool
    gain: np.ndarray  # (P,)
    rules: int


@dataclass(frozen=True, eq=False)
class SuperEventForm:
    """The super-event generator (6.3.2.2): sub-event centres over some sources and the sequences."""

    sources: np.ndarray  # (n,) int64 source indices, the centres' coordinates
    centres: np.ndarray  # (K, n)
    sequences: np.ndarray  # (Z, N) 0-based sub-event indices, oldest first
    sub_cut: float
    cut: float
    spacing: int = 1  # samples between consecutive sub-events of a sequence

    @property
    def span(self) -> int:
        """Samples a super event covers: ``(N - 1) spacing + 1``."""
        return (self.sequences.shape[1] - 1) * self.spacing + 1


@dataclass(frozen=True, eq=False)
class TransitionForm:
    """A transition-matrix FDES diagnoser (section 6.2.4)."""

    matrices: np.ndarray  # (E, P, P)
    composition: str


@dataclass(frozen=True, eq=False)
class DetectorForm:
    """The residual detector (section 6.2.1): per watched source a threshold, persistence and hysteresis."""

    index: np.ndarray  # (s,) int64 source indices
    threshold: np.ndarray  # (s,)
    persistence: np.ndarray  # (s,)
    hysteresis: np.ndarray  # (s,)
    combine: str  # "any" or "all"
    latch: bool


@dataclass(frozen=True, eq=False)
class Diagnoser:
    """Everything needed to run a diagnoser; no names are looked up while running."""

    name: str
    file: str
    time_column: str
    sample_time: float | None
    source_names: tuple[str, ...]
    source_reads: tuple[tuple[object, ...], ...]  # per source: binding.ColumnBinding candidates, tried in order
    labels: tuple[tuple[tuple[str, list[float]], ...], ...]
    event_sources: tuple[int, ...]
    event_names: tuple[str, ...]
    tnorm: str
    detector: DetectorForm | None
    place_names: tuple[str, ...]
    q0: np.ndarray
    thresholds: np.ndarray  # nan = no alarm
    super_events: SuperEventForm | None = None
    super_names: tuple[str, ...] = ()
    forms: dict[tuple[str, str], RuleForm | TransitionForm] = field(default_factory=dict)  # (kind, form) -> form
    origin: str = "diagnoser"  # "diagnoser" or "rules" (a kind: fuzzy spec run as a diagnoser)
    #: per place, the plant faults of an ambiguity group it answers with (:func:`is_group`; its verdict
    #: is :func:`group_reading`), else (); () when no place is a group
    groups: tuple[tuple[str, ...], ...] = ()
    readings: tuple[str, ...] = ()  # per place, its group_reading ('' for none); () when no place has a group

    def reading(self, p: int) -> str:
        """How a verdict names place ``p``: its :func:`group_reading`, else its name."""
        return (self.readings[p] if self.readings else "") or self.place_names[p]

    def missing_hint(self, sources: list[str]) -> str:
        """What a missing-column error for ``sources`` suggests (bind the inputs, or a diagnoser that maps them)."""
        if self.origin != "rules":
            return ""
        from .binding import rule_hint

        return rule_hint(self.file, [s.split("@")[0] for s in sources])

    def form(self, kind: str, form: str | None = None):
        """The runnable form for ``kind`` (``form``: "rules" or "transitions", default rules first)."""
        for f in ("rules", "transitions") if form is None else (form,):
            if (kind, f) in self.forms:
                return f, self.forms[(kind, f)]
        have = ", ".join(f"'{k} {f}'" for k, f in self.forms) or "none"
        want = f"'{kind}'" if form is None else f"'{kind} {form}'"
        from ..errors import UsageError

        raise UsageError(f"the diagnoser '{self.name}' has no {want} form; it has {have}")


def is_group(name: str, faults) -> bool:
    """True for a place that answers with an ambiguity group: two or more plant faults no residual
    tells apart, the place named after them joined by ``_or_`` (``a_leak1_or_pump1``), as
    ``fdd extract`` writes it. A place standing for several faults under a name of its own (the
    motor's 'winding' place: xM, Rs or xLS) is a fault class of the diagnoser, not a group."""
    return len(faults) > 1 and name == "_or_".join(faults)


def group_reading(name: str, faults, description: str | None = None) -> str:
    """How a verdict names a group place (:func:`is_group`): ``'a_leak1 or pump1'``, then the place's
    description in parentheses (``'a_leak1 or pump1 (not isolable with these sensors)'``); ``''`` for
    any other place."""
    if not is_group(name, faults):
        return ""
    return " or ".join(faults) + (f" ({description})" if description else "")


def _table_system(table, events_used: list[str]):
    """The Mamdani system and rules of an event table (``IF event THEN place is term``).

    With ``table.when`` (places q_a, q_b, ...) each row becomes one rule per
    place, ``IF event AND q_a THEN ...``; under max aggregation their union
    fires with ``min(mu_event, max(q_a, q_b, ...))``, the rule "IF event occurs
    and state is q_i" of section 6.2.3.  The inputs are the events, then the
    ``when`` places.
    """
    from ..rules.ast import Proposition, Ref, Rule
    from ..spec.fuzzy import System, Term, Variable

    occurs = [Term(name="occurs", mf="trimf", params=[0.0, 1.0, 1.0])]
    inputs = [Variable(name=f"ev_{e}", range=(0.0, 1.0), terms=occurs) for e in events_used]
    inputs += [Variable(name=f"in_{p}", range=(0.0, 1.0), terms=occurs) for p in table.when]
    out = Variable(name="out", range=table.range, terms=table.terms)
    system = System(inputs=inputs, outputs=[out], rules=[], resolution=table.resolution)
    tnames = [t.name for t in table.terms]
    n_ev = len(events_used)
    rules = []
    for i, (e, term) in enumerate(table.rules.items()):
        event = Proposition(Ref(f"ev_{e}", i + 1), Ref("occurs", 1))
        then = (Proposition(Ref("out", 1), Ref(term, tnames.index(term) + 1)),)
        if not table.when:
            rules.append(Rule((event,), then))
        for k, p in enumerate(table.when):
            rules.append(Rule((event, Proposition(Ref(f"in_{p}", n_ev + k + 1), Ref("occurs", 1))), then))
    return system, tuple(rules)


def _reverse_labels(system, rules, names: list[str]):
    """Rules with the term indices of variables ``names`` read in reverse order (k of n -> n + 1 - k)."""
    from ..rules.ast import Ref

    flip = {}
    for group, vars_ in ((0, system.inputs), (1, system.outputs)):
        for i, v in enumerate(vars_):
            if v.name in names:
                flip[(group, i + 1)] = [t.name for t in v.terms]

    def turned(p, group):
        terms = flip.get((group, p.variable.index))
        if terms is None or p.term.index is None:
            return p
        k = len(terms) + 1 - p.term.index
        return p.__class__(p.variable, Ref(terms[k - 1], k), p.hedges, p.span)

    return tuple(r.with_(antecedent=tuple(turned(p, 0) for p in r.antecedent),
                         consequent=tuple(turned(p, 1) for p in r.consequent)) for r in rules)


def build(loaded, binds: list[str] | None = None) -> Diagnoser:
    """Check a loaded ``kind: diagnoser`` or ``kind: fuzzy`` spec (:func:`check_diagnoser`) and lower it
    (:func:`lower_diagnoser`).

    ``binds`` are ``INPUT=COLUMN[:SCALE]`` overrides of source bindings
    (:func:`fddcli.diagnose.binding.apply_binds`).

    Raises
    ------
    SpecError
        With every naming or range issue of the file (E801-E814).
    UsageError
        For a malformed ``--bind`` or one naming no source.
    """
    checked, issues = _check(loaded)
    if issues:
        raise SpecError(issues)
    return lower_diagnoser(checked, binds)


def check_diagnoser(loaded) -> list[Issue]:
    """Every issue of a loaded ``kind: diagnoser`` or ``kind: fuzzy`` spec run as a diagnoser (E801-E814,
    and the issues of the rule specs it reads), in the order the sections are read."""
    return _check(loaded)[1]


def _check(loaded):
    """The checked spec (names resolved, rule bases bound: what :func:`lower_diagnoser` takes) and its issues."""
    if loaded.kind == "fuzzy":
        return _check_rule_spec(loaded)
    spec, smap, file = loaded.model, loaded.smap, loaded.file
    names, super_form = _declared(spec, smap, Path(file).parent if file not in ("-", "<stdin>") else Path("."))
    detector = _detector(names)
    sections = {kind: _section(names, kind, getattr(spec, kind)) for kind in KINDS if getattr(spec, kind) is not None}
    if spec.fdes is None and spec.fdeds is None:
        names.issues.add("E811", "the diagnoser declares neither 'fdes' nor 'fdeds'; add at least one", smap.span(()))
    return _Checked(loaded, names, super_form, detector, sections), names.issues.issues


def lower_diagnoser(checked, binds: list[str] | None = None) -> Diagnoser:
    """The :class:`Diagnoser` of a checked spec: each section's rule bases merged and lowered into one
    :class:`~fddcli.diagnose.engine.RuleProgram`, its transition form beside it; ``binds`` as in :func:`build`."""
    if isinstance(checked, _RuleSpec):
        return _lower_rule_spec(checked, binds)
    from .binding import apply_binds, from_source
    from .engine import lower_rules

    loaded, names = checked.loaded, checked.names
    spec, file = loaded.model, loaded.file
    forms: dict = {}
    for kind, (bindings, gain, n_rules, transitions) in checked.sections.items():
        if bindings:
            program = lower_rules(bindings, len(names.src_names) + len(names.event_names) + len(names.super_names),
                                  len(names.place_names), share=kind == "fdes")
            forms[(kind, "rules")] = RuleForm(program, kind == "fdeds", gain, n_rules)
        if transitions is not None:
            forms[(kind, "transitions")] = transitions
    src, ev = spec.sources, spec.events
    declared = [from_source(s) for s in src]
    bound = apply_binds(tuple(names.src_names), declared, binds)
    return Diagnoser(
        name=spec.name or Path(file).stem, file=file, time_column=spec.time, sample_time=spec.sample_time,
        source_names=tuple(names.src_names),
        source_reads=tuple((bound.get(k, b),) for k, b in enumerate(declared)),
        labels=tuple(tuple((t.mf, list(t.params)) for t in s.labels) for s in src),
        event_sources=tuple(names.src_names.index(n) for n in names.ev_src), event_names=tuple(names.event_names),
        tnorm=ev.tnorm if ev else "product", detector=checked.detector, place_names=tuple(names.place_names),
        q0=np.asarray([p.initial for p in spec.places]),
        thresholds=np.asarray([np.nan if p.threshold is None else p.threshold for p in spec.places]),
        super_events=checked.super_form, super_names=tuple(names.super_names), forms=forms,
        **_groups(spec.places))


@dataclass
class _Names:
    """What a diagnoser spec declares, with the signal index every rule input reads (sources, events,
    super events, places, in that order) and the issues found so far."""

    spec: object
    smap: object
    issues: IssueList
    base: Path
    src_names: list[str]
    ev_src: list[str]
    event_names: list[str]
    super_names: list[str]
    place_names: list[str]
    signal: dict[str, int]
    place_index: dict[str, int]

    def dup_check(self, names, path, what) -> None:
        seen = set()
        for i, n in enumerate(names):
            if n in seen:
                self.issues.add("E809", f"{what} '{n}' is declared twice", self.smap.span(path + (i, "name")))
            seen.add(n)


@dataclass(frozen=True, eq=False)
class _Checked:
    """A checked ``kind: diagnoser`` spec: per section its bindings, gains, rule count and transition form."""

    loaded: object
    names: _Names
    super_form: SuperEventForm | None
    detector: DetectorForm | None
    sections: dict[str, tuple[list[Binding], np.ndarray, int, TransitionForm | None]]


@dataclass(frozen=True, eq=False)
class _RuleSpec:
    """A checked ``kind: fuzzy`` spec run as a diagnoser: its systems, the kinds it has, the inputs
    they read and the places they write."""

    loaded: object
    systems: dict
    kinds: list[str]
    inputs: tuple[str, ...]
    places: tuple[str, ...]


def _groups(places) -> dict:
    """The ``groups`` and ``readings`` of a diagnoser's places (none when no place is a group, :func:`is_group`)."""
    if not any(is_group(p.name, p.faults) for p in places):
        return {}
    return {"groups": tuple(tuple(p.faults) if is_group(p.name, p.faults) else () for p in places),
            "readings": tuple(group_reading(p.name, p.faults, p.description) for p in places)}


def _declared(spec, smap, base: Path) -> tuple[_Names, object]:
    """Sources, places, events (the product alphabet of the labelled sources) and super events, checked."""
    from .events import alphabet_names

    issues = IssueList()
    names = _Names(spec, smap, issues, base, [s.name for s in spec.sources], [], [], [],
                   [p.name for p in spec.places], {}, {})
    src_names, place_names = names.src_names, names.place_names
    names.dup_check(src_names, ("sources",), "source")
    names.dup_check(place_names, ("places",), "place")
    from ..compile.check import place_issues, source_issues

    for i, s in enumerate(spec.sources):
        issues.extend(source_issues(s, ("sources", i), smap))
    for i, p in enumerate(spec.places):
        issues.extend(place_issues(p, ("places", i), smap))
    ev = spec.events
    labelled = [s.name for s in spec.sources if s.labels]
    ev_src = list(ev.sources) if ev and ev.sources else labelled
    for k, n in enumerate(ev_src):
        if n not in src_names:
            issues.add("E801", f"events use unknown source '{n}'{did_you_mean(n, src_names)}",
                       smap.span(("events", "sources", k)))
        elif not spec.sources[src_names.index(n)].labels:
            issues.add("E801", f"events use source '{n}', which declares no labels",
                       smap.span(("events", "sources", k)))
    ev_src = [n for n in ev_src if n in src_names and spec.sources[src_names.index(n)].labels]
    label_names = [[t.name for t in spec.sources[src_names.index(n)].labels] for n in ev_src]
    n_events = int(np.prod([len(x) for x in label_names])) if ev_src else 0
    event_names = alphabet_names(label_names) if ev_src else []
    if ev and ev.names is not None:
        if len(ev.names) != n_events:
            issues.add("E807", f"events list {len(ev.names)} names, but the product alphabet of "
                               f"{', '.join(repr(n) for n in ev_src)} has {n_events} events",
                       smap.span(("events", "names")))
        else:
            event_names = list(ev.names)
    names.dup_check(event_names, ("events", "names"), "event")
    super_form, super_names = _super_events(spec, src_names, issues, smap)
    groups = (set(src_names), set(event_names), set(place_names), set(super_names))
    for n in sorted(set().union(*groups)):
        if sum(n in g for g in groups) > 1:
            issues.add("E809", f"name '{n}' is used by more than one source, event, super event or place",
                       smap.span(("places",)))
    signal = {n: i for i, n in enumerate([*src_names, *event_names, *super_names, *place_names])}  # the signal order
    names.ev_src, names.event_names, names.super_names = ev_src, event_names, super_names
    names.signal, names.place_index = signal, {n: i for i, n in enumerate(place_names)}
    return names, super_form


def _detector(names: _Names) -> DetectorForm | None:
    """The residual detector (section 6.2.1): thresholds, persistence and hysteresis per source (E808, E803)."""
    spec, smap, issues, src_names = names.spec, names.smap, names.issues, names.src_names
    if spec.detector is None:
        return None
    idx, tau, pers, hyst = [], [], [], []
    for name, d in spec.detector.residuals.items():
        path = ("detector", "residuals", name)
        if name not in src_names:
            issues.add("E808", f"detector names unknown source '{name}'{did_you_mean(name, src_names)}",
                       smap.key_span(path))
            continue
        if not (d.threshold > 0 and d.hysteresis <= d.threshold):
            issues.add("E803", f"detector '{name}': expected 0 < hysteresis <= threshold and threshold > 0, "
                               f"but found threshold '{d.threshold:g}' and hysteresis '{d.hysteresis:g}'",
                       smap.span(path + ("threshold",)))
        idx.append(src_names.index(name))
        tau.append(d.threshold)
        pers.append(d.persistence)
        hyst.append(d.hysteresis)
    return DetectorForm(np.asarray(idx, np.int64), np.asarray(tau), np.asarray(pers), np.asarray(hyst),
                        spec.detector.combine, spec.detector.latch)


def _bind(names: _Names, rb, path, counts: list[int]):
    """The Binding of a rule-base file wired to the diagnoser's signals and places, or None (E801, E802, E804)."""
    from ..compile.check import check_fuzzy
    from ..spec.document import load_spec
    from .engine import Binding

    smap, issues, signal, place_index = names.smap, names.issues, names.signal, names.place_index
    file = names.base / rb.file
    try:
        systems = check_fuzzy(load_spec(file, expected=("fuzzy",), display=str(file)))
    except SpecError as exc:
        issues.extend(exc.issues)
        return None
    if rb.system not in systems:
        issues.add("E804", f"rule spec '{file}' has no system '{rb.system}'{did_you_mean(rb.system, systems)}; "
                           f"expected one of {', '.join(repr(k) for k in systems)}", smap.span(path + ("system",)))
        return None
    checked = systems[rb.system]
    sysm = checked.system
    in_names = [v.name for v in sysm.inputs]
    out_names = [v.name for v in sysm.outputs]
    found = len(issues.issues)  # any issue from here on leaves the rule base unbound
    for k, var in enumerate(rb.reverse_labels):
        if var not in in_names + out_names:
            issues.add("E801", f"rule base '{rb.system}' of '{rb.file}' has no variable '{var}' to reverse the "
                               f"labels of{did_you_mean(var, in_names + out_names)}",
                       smap.span(path + ("reverse_labels", k)))
    for key, declared, p in (("inputs", in_names, path + ("inputs",)), ("outputs", out_names, path + ("outputs",))):
        for var in getattr(rb, key):
            if var not in declared:
                issues.add("E801", f"rule base '{rb.system}' of '{rb.file}' has no {key[:-1]} variable "
                                   f"'{var}'{did_you_mean(var, declared)}", smap.key_span(p + (var,)))
    ins = _wired(names, rb, path, "inputs", in_names, signal, lambda v: v, "E801",
                 "reads '{}', which is no source, event or place")
    outs = _wired(names, rb, path, "outputs", out_names, place_index,
                  lambda v: v if v in place_index else place_of(v), "E802", "writes '{}', which is not a place")
    if len(issues.issues) > found:
        return None
    counts.append(len(checked.rules))
    rules = _reverse_labels(sysm, checked.rules, rb.reverse_labels) if rb.reverse_labels else checked.rules
    return Binding(sysm, rules, ins, outs)


def _wired(names: _Names, rb, path, key: str, variables: list[str], index: dict[str, int], default, code: str,
           what: str) -> tuple[int, ...] | None:
    """The signal or place each of a rule base's ``variables`` (its inputs or outputs) is wired to through
    ``rb.<key>`` (else ``default(variable)``), or None when one names none (an issue ``code`` each)."""
    mapping, out = getattr(rb, key), []
    for v in variables:
        target = mapping.get(v, default(v))
        if target in index:
            out.append(index[target])
            continue
        where = names.smap.span(path + (key, v)) if v in mapping else names.smap.span(path + ("file",))
        names.issues.add(code, f"rule base {key[:-1]} '{v}' {what.format(target)} of the diagnoser"
                               f"{did_you_mean(target, index)}", where)
    return tuple(out) if len(out) == len(variables) else None


def _table_binding(names: _Names, tb, path, counts: list[int]):
    """The Binding of an inline event table ``IF event THEN place is term``, or None (E802, E805)."""
    from .engine import Binding

    smap, issues, place_index, event_names = names.smap, names.issues, names.place_index, names.event_names
    found = len(issues.issues)  # any issue from here on leaves the table unbound
    if tb.place not in place_index:
        issues.add("E802", f"event table writes '{tb.place}', which is not a place of the diagnoser"
                           f"{did_you_mean(tb.place, place_index)}", smap.span(path + ("place",)))
    for k, p in enumerate(tb.when):
        if p not in place_index:
            issues.add("E802", f"event table holds in '{p}', which is not a place of the diagnoser"
                               f"{did_you_mean(p, place_index)}", smap.span(path + ("when", k)))
    tnames = [t.name for t in tb.terms]
    for e, term in tb.rules.items():
        if e not in event_names:
            issues.add("E805", f"event table names unknown event '{e}'{did_you_mean(e, event_names)}",
                       smap.key_span(path + ("rules", e)))
        if term not in tnames:
            issues.add("E805", f"event table: unknown term '{term}' for place '{tb.place}'"
                               f"{did_you_mean(term, tnames)}; expected one of "
                               f"{', '.join(repr(t) for t in tnames)}", smap.span(path + ("rules", e)))
    if len(issues.issues) > found:
        return None
    used = list(tb.rules)
    system, rules = _table_system(tb, used)
    counts.append(len(tb.rules))
    return Binding(system, rules, tuple(names.signal[e] for e in used) + tuple(names.signal[p] for p in tb.when),
                   (place_index[tb.place],))


def _section(names: _Names, kind: str, sec):
    """The bound rule bases (eqs 4-8, 4-9), gains, rule count and transition form (eq 4-1) of one section,
    'fdes' or 'fdeds', checked (the rule bases must merge into one program, E810)."""
    from .engine import merge_problem

    smap, issues, place_index = names.smap, names.issues, names.place_index
    counts: list[int] = []
    bindings = [_bind(names, rb, (kind, "rules", i), counts) for i, rb in enumerate(sec.rules)]
    bindings += [_table_binding(names, tb, (kind, "tables", i), counts) for i, tb in enumerate(sec.tables)]
    gain = np.ones(len(names.place_names))
    if kind == "fdeds":
        if isinstance(sec.gain, dict):
            for name, g in sec.gain.items():
                if name not in place_index:
                    issues.add("E802", f"gain names unknown place '{name}'{did_you_mean(name, place_index)}",
                               smap.key_span((kind, "gain", name)))
                else:
                    gain[place_index[name]] = g
        else:
            gain[:] = sec.gain
    if bindings and all(b is not None for b in bindings):
        if (why := merge_problem(bindings, share=kind == "fdes")) is not None:
            issues.add("E810", why, smap.span((kind, "rules")))
    tr = getattr(sec, "transitions", None)
    transitions = None if tr is None else TransitionForm(_transition_matrices(names, kind, tr), tr.composition)
    return bindings, gain, sum(counts), transitions


def _transition_matrices(names: _Names, kind: str, tr) -> np.ndarray:
    """F_e (E, P, P) from the spec's per-event matrices (E806: unknown event, shape, degrees outside [0, 1])."""
    smap, issues, event_names = names.smap, names.issues, names.event_names
    P = len(names.place_names)
    mats = np.zeros((len(event_names), P, P))
    for name, m in tr.events.items():
        path = (kind, "transitions", "events", name)
        if name not in event_names:
            issues.add("E806", f"transition matrix for unknown event '{name}'{did_you_mean(name, event_names)}",
                       smap.key_span(path))
            continue
        a = np.asarray(m, dtype=float) if all(len(r) == len(m[0]) for r in m) else None
        if a is None or a.shape != (P, P):
            shape = f"{len(m)}x{len(m[0]) if m else 0}" if a is not None else "ragged rows"
            issues.add("E806", f"transition matrix of event '{name}' must be {P}x{P} (one row and column "
                               f"per place), but found {shape}", smap.span(path))
            continue
        if not np.all((a >= 0) & (a <= 1)):
            issues.add("E806", f"transition matrix of event '{name}' must hold degrees in [0, 1]", smap.span(path))
            continue
        mats[event_names.index(name)] = a
    return mats


def _super_events(spec, src_names: list[str], issues: IssueList, smap):
    """The super-event generator of a diagnoser spec and its event names (E813, E814)."""
    se = spec.super_events
    if se is None:
        return None, []
    path = ("super_events",)
    names = list(se.sources) if se.sources else [s.name for s in spec.sources if not s.heuristic]
    for k, n in enumerate(se.sources or []):
        if n not in src_names:
            issues.add("E801", f"super events use unknown source '{n}'{did_you_mean(n, src_names)}",
                       smap.span(path + ("sources", k)))
    width = len(names)
    K = len(se.centres)
    for k, c in enumerate(se.centres):
        if len(c) != width or not all(math.isfinite(v) for v in c):
            issues.add("E813", f"sub-event centre {k + 1} must hold {width} finite numbers (one per source), "
                               f"but found {len(c)}", smap.span(path + ("centres", k)))
    rows = []
    for name, seq in se.events.items():
        where = smap.span(path + ("events", name))
        if len(seq) != se.sequence:
            issues.add("E814", f"super event '{name}' must list {se.sequence} sub-events (the sequence length), "
                               f"but found {len(seq)}", where)
        elif not all(1 <= v <= K for v in seq):
            bad = next(v for v in seq if not 1 <= v <= K)
            issues.add("E814", f"super event '{name}': expected sub-events from 1 to {K} (the centres), but found "
                               f"'{bad}'", where)
        else:
            rows.append([v - 1 for v in seq])
    if len(rows) != len(se.events) or any(len(c) != width for c in se.centres) or \
            any(n not in src_names for n in names):
        return None, list(se.events)
    form = SuperEventForm(np.asarray([src_names.index(n) for n in names], np.int64), np.asarray(se.centres, float),
                          np.asarray(rows, np.int64), se.sub_cut, se.cut, se.spacing)
    return form, list(se.events)


def _check_rule_spec(loaded):
    """A ``kind: fuzzy`` spec run as a diagnoser, checked: its systems 'fdes' and/or 'fdeds', which read
    the same inputs and write the same places (E811, E812)."""
    from ..compile.check import check_fuzzy

    try:
        checked = check_fuzzy(loaded)
    except SpecError as exc:
        return None, exc.issues
    kinds = [k for k in KINDS if k in checked]
    if not kinds:
        names = ", ".join(repr(k) for k in checked)
        return None, [Issue("E811", f"rule spec '{loaded.file}' has no system 'fdes' or 'fdeds' to run as a "
                                    f"diagnoser; it has {names}", loaded.smap.span(("systems",)))]
    plan = None
    for kind in kinds:
        sysm = checked[kind].system
        places = [place_of(v.name) for v in sysm.outputs]
        this = (tuple(v.name for v in sysm.inputs if v.name not in places), tuple(places))
        if plan is None:
            plan = this
        elif plan != this:
            return None, [Issue("E812", f"systems 'fdes' and 'fdeds' of '{loaded.file}' must read the same "
                                        "residuals and write the same places to be run as one diagnoser",
                                loaded.smap.span(("systems",)))]
    return _RuleSpec(loaded, checked, kinds, *plan), []


def _lower_rule_spec(c: _RuleSpec, binds: list[str] | None = None) -> Diagnoser:
    """A one-rule-base diagnoser around each system of a checked ``kind: fuzzy`` spec.

    Each input that is not a place is a source: it reads its binding from
    the spec's ``sources`` (for that system), else the column of its name as
    is, else ``r.<name>`` as is; ``binds`` replace all of that.  When
    'fdes' and 'fdeds' bind an input differently, each reads its own source.
    """
    from .binding import ColumnBinding, apply_binds, from_source
    from .engine import Binding, lower_rules

    loaded, checked, kinds, inputs, places = c.loaded, c.systems, c.kinds, c.inputs, c.places
    spec = loaded.model
    first = checked[kinds[0]].system
    lo = {v.name: v.range[0] for v in first.inputs}

    def declared(kind: str, name: str):
        return next((from_source(s) for s in spec.sources if s.name == name and
                     (s.systems is None or kind in s.systems)), None)

    # the --bind overrides, checked once against the inputs; an input on a range
    # starting at 0 or above reads the magnitude (the motor rule bases' 'labels are magnitudes')
    over = {kind: apply_binds(inputs, [declared(kind, n) for n in inputs], binds, lambda n: lo[n] >= 0)
            for kind in kinds}
    src_names: list[str] = []
    src_reads: list[tuple] = []
    seen: dict[tuple, int] = {}  # (input, its bindings) -> source index: a kind reading an input alike shares it
    per_kind: dict[str, list[int]] = {kind: [] for kind in kinds}
    for kind in kinds:
        for k, name in enumerate(inputs):
            d = declared(kind, name)
            if k in over[kind]:
                reads = (over[kind][k],)
            else:
                reads = (d, ColumnBinding((name,))) if d is not None else \
                    (ColumnBinding((name,)), ColumnBinding((f"r.{name}",)))
            if (name, reads) not in seen:
                seen[(name, reads)] = len(src_names)
                src_names.append(f"{name}@{kind}" if any(n.split("@")[0] == name for n in src_names) else name)
                src_reads.append(reads)
            per_kind[kind].append(seen[(name, reads)])
    S, P = len(src_names), len(places)
    forms = {}
    for kind in kinds:
        cs = checked[kind]
        sig = tuple(per_kind[kind][inputs.index(v.name)] if v.name in inputs else S + places.index(v.name)
                    for v in cs.system.inputs)
        program = lower_rules([Binding(cs.system, cs.rules, sig, tuple(range(P)))], S, P, share=kind == "fdes")
        forms[(kind, "rules")] = RuleForm(program, kind == "fdeds", np.ones(P), len(cs.rules))
    return Diagnoser(
        name=spec.name or Path(loaded.file).stem, file=loaded.file, time_column="time", sample_time=None,
        source_names=tuple(src_names), source_reads=tuple(src_reads), labels=tuple(() for _ in src_names),
        event_sources=(), event_names=(), tnorm="product", detector=None, place_names=places,
        q0=np.asarray([_place_setting(spec, p, "initial", 1.0 if p.startswith("zero_") else 0.0) for p in places]),
        thresholds=np.asarray([_place_setting(spec, p, "threshold", np.nan if p.startswith("zero_")
                                              else DEFAULT_FAULT_THRESHOLD) for p in places], float),
        forms=forms, origin="rules")


def _place_setting(spec, place: str, key: str, default: float) -> float:
    """A place's ``initial``/``threshold`` from a rule spec's ``places`` when given there, else the default."""
    p = next((p for p in spec.places if p.name == place), None)
    if p is None or key not in p.model_fields_set:
        return default
    v = getattr(p, key)
    return np.nan if v is None else float(v)


__all__ = ["Diagnoser", "RuleForm", "SuperEventForm", "TransitionForm", "build", "group_reading", "is_group"]
