"""The answer a report gives first: which faults, when, how sure, and whether that matches the truth.

:func:`assess` reads the report's inputs (diagnoses, estimates, detections
and, when there is one, the simulation that made the data) and returns a
:class:`Verdict`: one :class:`Finding` per fault fdd reported or the
simulation held, and every warning a reader must see before the figures
(alarms before the known onset, samples where no rule fired, intervals that
exclude the true value, fits that did not converge or do not explain the data).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .inputs import Input

#: an estimated fault counts as reported when its degree (size relative to its nominal) reaches this
REPORTED_DEGREE = 0.05
#: an estimate within this relative error of the simulated value matches it (when no interval says so)
MATCH_TOLERANCE = 0.10


@dataclass(frozen=True)
class Truth:
    """A fault the simulation held: its size at the end and when it started."""

    name: str
    value: float
    onset: float | None
    unit: str = ""


@dataclass(frozen=True)
class Finding:
    """One line of the verdict: a fault fdd reported (or missed), with its evidence."""

    fault: str
    what: str  # "isolated", "estimated", "missed"
    detail: str  # degree or estimate with its interval, and when
    truth: str | None = None  # "matches", "missed", "false", or None when no truth is known
    truth_detail: str = ""


@dataclass(frozen=True)
class Verdict:
    headline: str
    findings: list[Finding] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: the rule bases among the inputs (:class:`fddcli.report.rule_sections.SystemView`), one per system shown
    rule_bases: list = field(default_factory=list)
    #: ``(sentence, [(label, anchor)])``: a diagnosis and the sections of the rule bases it ran
    links: list = field(default_factory=list)


def _g(v: float) -> str:
    return f"{v:.4g}"


def simulated_faults(inputs: list[Input]) -> dict[str, Truth]:
    """The faults of the simulations among the inputs: ``fault.<name>`` columns that leave zero."""
    out: dict[str, Truth] = {}
    for inp in (i for i in inputs if i.kind == "simulation"):
        tab = inp.table
        t = tab.column("time") if "time" in tab.columns else np.arange(tab.data.shape[0], dtype=np.float64)
        for c in (c for c in tab.columns if c.startswith("fault.")):
            v = tab.column(c)
            moved = np.flatnonzero(v != v[0])
            final = float(v[-1])
            onset = float(t[moved[0]]) if moved.size else (float(t[0]) if v[0] != 0 else None)
            out[c[len("fault."):]] = Truth(c[len("fault."):], final if final != 0 else float(np.max(np.abs(v))),
                                           onset, inp.units.get(c, ""))
    return out


def _active(truth: dict[str, Truth]) -> set[str]:
    return {n for n, tr in truth.items() if tr.value != 0}


def _onset(truth: dict[str, Truth]) -> float | None:
    times = [tr.onset for tr in truth.values() if tr.value != 0 and tr.onset is not None]
    return min(times) if times else None


def _diagnosis(inp: Input, truth: dict[str, Truth], place_faults: dict[str, list[str]], v: "_Builder",
               readings: dict[str, str] | None = None) -> None:
    """The findings of one diagnosis. An isolated place matches the simulation when a fault it stands for
    was simulated: the fault itself, or, for a place of an ambiguity group (two or more faults no
    residual tells apart, written by ``fdd extract``), the group that holds it, named by its reading
    ('a_leak1 or pump1 (not isolable with these sensors)')."""
    d = inp.document
    isolated = {f["name"]: f for f in d.get("faults", [])}
    readings = {**(readings or {}), **{n: f["reading"] for n, f in isolated.items() if f.get("reading")}}
    groups = {n: f["group"] for n, f in isolated.items() if f.get("group")}
    active = _active(truth)
    for name, f in isolated.items():
        when = f"isolated at t = {_g(f['first_time'])} s" if f.get("first_time") is not None else "isolated"
        detail = f"degree {f['degree']:.2f} (peak {f['peak']:.2f}), {when}"
        status, tdetail = None, ""
        if truth:
            stands = groups.get(name) or place_faults.get(name)
            if stands is None:
                v.note(f"the place '{name}' declares no plant faults ('faults:' in the diagnoser spec), "
                       "so fdd cannot compare it with the simulation")
            elif set(stands) & active:
                hit = sorted(set(stands) & active)
                status = "matches"
                tdetail = "simulated " + ", ".join(f"'{h}' from {_g(truth[h].onset)} s" for h in hit
                                                   if truth[h].onset is not None)
                if name in readings:
                    tdetail += f", one of the group {' or '.join(stands)}"
            else:
                status, tdetail = "false", "the simulation has no fault that this place stands for"
        v.findings.append(Finding(readings.get(name, name), "isolated", detail, status, tdetail))
    if truth:
        for place, stands in place_faults.items():
            if place not in isolated and set(stands) & active:
                hit = sorted(set(stands) & active)
                v.findings.append(Finding(readings.get(place, place), "missed", "not isolated", "missed",
                                          "simulated " + ", ".join(f"'{h}'" for h in hit)))
    onset = _onset(truth)
    at = d.get("detected_at")
    if onset is not None and at is not None and at < onset:
        v.warn(f"the detector of '{inp.file}' fired at t = {_g(at)} s, before the known fault onset at "
               f"{_g(onset)} s: a false alarm")
    if d.get("no_rule_fired"):
        v.warn(f"in '{inp.file}' no rule fired on {d['no_rule_fired']} samples (their output is the no-rule "
               "default)")


def _estimation(inp: Input, truth: dict[str, Truth], v: "_Builder") -> None:
    d = inp.document
    window = d.get("window") or (d.get("segments") or [[None]])[0]
    start = d.get("onset", {}).get("estimate") if isinstance(d.get("onset"), dict) else None
    start = start if start is not None else (window[0] if window else None)
    for f in d.get("faults", []):
        name, est, unit = f["name"], float(f["estimate"]), f.get("unit", "")
        iv = f.get("interval")
        reported = f.get("degree", 0.0) >= REPORTED_DEGREE
        detail = f"estimated {_g(est)} {unit}".rstrip()
        if iv is not None:
            detail += f" (95 % interval {_g(iv[0])} … {_g(iv[1])})"
        if start is not None:
            detail += f", fault window from {_g(start)} s"
        tr = truth.get(name)
        status, tdetail = None, ""
        if tr is not None:
            inside = iv is not None and iv[0] <= tr.value <= iv[1]
            close = tr.value != 0 and abs(est - tr.value) <= MATCH_TOLERANCE * abs(tr.value)
            tdetail = f"simulated {_g(tr.value)} {unit}".rstrip() + (f" from {_g(tr.onset)} s"
                                                                     if tr.onset is not None else "")
            if tr.value != 0:
                status = "matches" if (inside or close) and reported else "missed"
                if iv is not None and not inside:
                    v.warn(f"the 95 % interval of '{name}' ({_g(iv[0])} … {_g(iv[1])}) excludes the simulated "
                           f"value {_g(tr.value)}")
            elif reported:
                status = "false"
        if reported or status is not None:  # an unreported estimate is a finding only as a missed fault
            v.findings.append(Finding(name, "estimated" if reported else "missed", detail, status, tdetail))
    if d.get("converged") is False:
        v.warn(f"the fit of '{inp.file}' did not converge: its estimates are not reliable")
    if d.get("adequate") is False:
        v.warn(f"the fault model of '{inp.file}' does not explain the data (its residuals are not white "
               "noise at the noise level)")


def _detection(inp: Input, truth: dict[str, Truth], v: "_Builder") -> None:
    onset = _onset(truth)
    if inp.kind == "detect-summary":
        fa = inp.document.get("first_alarm")
        first = None if not fa else fa.get("time")
    else:
        alarm = inp.table.column("alarm") > 0.5
        t = inp.table.column("time") if "time" in inp.table.columns else np.arange(alarm.size, dtype=np.float64)
        on = np.flatnonzero(alarm)
        first = float(t[on[0]]) if on.size else None
        if onset is not None and on.size:
            before = int(np.sum(alarm & (t < onset)))
            after = np.flatnonzero(alarm & (t >= onset))
            if before:
                v.warn(f"'{inp.file}' raises {before} alarm{'s' * (before != 1)} before the known fault onset at "
                       f"{_g(onset)} s (first at t = {_g(first)} s): false alarms"
                       + (f"; the first alarm after the onset is at t = {_g(float(t[after[0]]))} s"
                          if after.size else "; none after it"))
    if first is None:
        v.findings.append(Finding("PCA", "detected", "no alarm", "missed" if onset is not None else None))
        return
    if onset is not None and first < onset and inp.kind == "detect-summary":
        v.warn(f"the first alarm of '{inp.file}' at t = {_g(first)} s comes before the known fault onset at "
               f"{_g(onset)} s: a false alarm, and its contributions do not describe the fault")
    v.findings.append(Finding("PCA", "detected", f"first alarm at t = {_g(first)} s", None))


class _Builder:
    def __init__(self):
        self.findings: list[Finding] = []
        self.warnings: list[str] = []
        self.notes: list[str] = []
        self.links: list = []

    def warn(self, text: str) -> None:
        if text not in self.warnings:
            self.warnings.append(text)

    def note(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)


def _headline(v: _Builder, truth: dict[str, Truth]) -> str:
    faults = [f for f in v.findings if f.what in ("isolated", "estimated")]
    if not v.findings:
        return "no diagnosis, estimate or detection among the inputs" + (
            "; the simulated faults are listed below" if truth else "")
    if not faults:
        detected = [f for f in v.findings if f.what == "detected" and "no alarm" not in f.detail]
        return ("fault detected, not isolated: " + detected[0].detail) if detected else "no fault found"
    parts = [f"{f.fault} {f.detail}" for f in faults]
    head = "fault" + ("s" if len(faults) > 1 else "") + ": " + "; ".join(parts)
    judged = [f for f in v.findings if f.truth is not None]
    if judged:
        ok = sum(f.truth == "matches" for f in judged)
        head += (" — matches the simulated fault" if len(judged) == 1 == ok else
                 f" — {ok} of {len(judged)} match the simulated faults")
    return head


def _same_file(path: str, spec: str | None, sha: str | None) -> bool:
    """True when ``spec`` (as a sidecar names it, relative to where fdd ran) or its SHA-256 ``sha`` is ``path``."""
    import os

    from ..data.sidecar import spec_hash

    if spec and os.path.exists(spec) and os.path.realpath(spec) == os.path.realpath(path):
        return True
    return bool(sha) and spec_hash(path) == sha


def rules_used(inp: Input, views: list) -> list:
    """The rule-base systems among ``views`` that the diagnosis ``inp`` ran.

    A diagnosis CSV's sidecar names the spec given to ``--rules`` and the
    diagnoser kind; a ``--json`` summary names the diagnoser and its kind.  A
    diagnoser spec runs the systems its section of that kind lists; a rule
    spec run as a diagnoser runs its system of that name (fdes or fdeds).
    """
    meta = inp.sidecar or {}
    spec, sha = meta.get("spec"), meta.get("spec_sha256")
    if inp.kind == "diagnosis":
        name, kind = None, meta.get("diagnoser_kind") or "fdes"
    else:
        d = inp.document or {}
        name, kind = d.get("diagnoser"), d.get("kind") or "fdes"
    def ran(kind_: str, file: str, name_: str) -> bool:  # a system of this kind, from this spec or diagnoser
        return kind_ == kind and (_same_file(file, spec, sha) or (name is not None and name_ == name))

    return [view for view in views if (any(ran(u.kind, u.diagnoser, u.name) for u in view.uses) if view.uses
                                       else ran(view.system, view.file, view.name))]


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'s' * (n != 1)}"


def _rules_headline(views: list) -> str:
    """What the rule bases are, in one line: one system in full, several by their count (the table has them)."""
    def rules(view) -> str:
        return "rules that do not resolve" if view.rules is None else _count(view.rules, "rule")

    semantics = " and ".join(dict.fromkeys(v.semantics for v in views)) + " semantics"
    if len(views) == 1:
        view = views[0]
        return (f"rule base '{view.name}' ('{view.file}'), system '{view.system}': {view.type}, {semantics}, "
                f"{_count(len(view.inputs), 'input')}, {_count(len(view.outputs), 'output')}, {rules(view)}")
    files = list(dict.fromkeys(v.file for v in views))
    diagnosers = list(dict.fromkeys(u.name for v in views for u in v.uses))
    total = sum(v.rules or 0 for v in views)
    what = (f"rule base '{views[0].name}' ('{files[0]}')" if len(files) == 1 else
            f"{_count(len(files), 'rule file')} ({', '.join(repr(f) for f in files)})")
    types = " and ".join(dict.fromkeys(v.type for v in views))
    return (f"{what}" + (f" run by the diagnoser '{', '.join(diagnosers)}'" if diagnosers else "")
            + f": {_count(len(views), 'system')} ({types}, {semantics}), {_count(total, 'rule')}")


def _rule_bases(inputs: list[Input], views: list, v: "_Builder") -> None:
    """Rule-base warnings and links; beside a diagnosis or estimate, the warnings are one line naming the
    systems (the verdict answers for the diagnosis, each rule section has its own warnings in full)."""
    import os

    if v.findings:
        gaps = [f"'{w.system}' of '{os.path.basename(w.file)}'" for w in views if w.warnings and w.rules is not None]
        broken = [f"'{w.system}' of '{os.path.basename(w.file)}'" for w in views if w.rules is None]
        if gaps:
            v.warn(f"the rule base{'s' * (len(gaps) != 1)} {', '.join(gaps)} "
                   f"{'have' if len(gaps) != 1 else 'has'} inputs where no rule fires: see their sections")
        if broken:
            v.warn(f"the rules of {', '.join(broken)} do not resolve ('fdd rules check' findings): see their sections")
    else:
        for view in views:
            for w in view.warnings:
                v.warn(f"'{view.system}' of '{view.file}': {w}")
    for inp in (i for i in inputs if i.kind in ("diagnosis", "diagnosis-summary")):
        used = rules_used(inp, views)
        if used:
            v.links.append((f"the diagnosis '{inp.file}' ran the rule base{'s' * (len(used) != 1)}",
                            [(f"{u.system} ({os.path.basename(u.file)})", u.anchor) for u in used]))


def assess(inputs: list[Input], place_faults: dict[str, list[str]] | None = None,
           rule_views: list | None = None, readings: dict[str, str] | None = None) -> Verdict:
    """The verdict of a report over ``inputs``.

    Parameters
    ----------
    inputs : list of Input
    place_faults : dict, optional
        Diagnoser place -> the plant faults it stands for (the places'
        ``faults:`` in the diagnoser spec), for comparing a diagnosis with a
        simulation.
    rule_views : list of SystemView, optional
        The rule-base systems the report shows (:mod:`fddcli.report.rule_sections`):
        their warnings join the verdict's, a diagnosis that ran them links to
        their sections, and without any diagnosis or estimate the headline
        says what the rule bases are.
    readings : dict, optional
        Diagnoser place -> its verdict when it stands for an ambiguity group
        ('a_leak1 or pump1 (not isolable with these sensors)'); a ``--json``
        summary carries its own.
    """
    truth = simulated_faults(inputs)
    v = _Builder()
    views = list(rule_views or [])
    for inp in inputs:
        if inp.kind == "diagnosis-summary":
            _diagnosis(inp, truth, place_faults or {}, v, readings)
        elif inp.kind == "estimation":
            _estimation(inp, truth, v)
        elif inp.kind in ("detect", "detect-summary"):
            _detection(inp, truth, v)
    if not any(i.kind == "diagnosis-summary" for i in inputs):
        for inp in (i for i in inputs if i.kind == "diagnosis"):
            _diagnosis(Input(inp.file, "diagnosis-summary", document=diagnosis_document(inp)), truth,
                       place_faults or {}, v, readings)
    if truth:
        v.note("simulated: " + ", ".join(
            f"'{n}' = {_g(tr.value)} {tr.unit}".rstrip() + (f" from {_g(tr.onset)} s" if tr.onset is not None else "")
            for n, tr in truth.items() if tr.value != 0) if _active(truth) else "the simulation holds no fault")
    _rule_bases(inputs, views, v)
    headline = _rules_headline(views) if views and not v.findings else _headline(v, truth)
    # beside a diagnosis the rule bases are linked, not tabulated: the verdict's table is the diagnosis'
    return Verdict(headline, v.findings, v.warnings, v.notes, [] if v.findings else views, v.links)


def diagnosis_document(inp: Input) -> dict:
    """The faults of a diagnosis CSV (places with an alarm column) in the ``--json`` summary's shape.

    As ``fdd diagnose`` ranks them (:func:`fddcli.diagnose.stream.diagnosis`): a place that alarmed and
    whose final degree is back below half its threshold (the sidecar's) is not an isolated fault."""
    tab = inp.table
    t = tab.column("time")
    thresholds = (inp.sidecar or {}).get("thresholds") or {}
    faults = []
    for c in (c for c in tab.columns if c.startswith("alarm.")):
        name = c[len("alarm."):]
        on = np.flatnonzero(tab.column(c) > 0.5)
        if on.size and name in tab.columns:
            q = tab.column(name)
            if name in thresholds and q[-1] < 0.5 * float(thresholds[name]):
                continue
            faults.append({"name": name, "degree": float(q[-1]), "peak": float(q.max()),
                           "first_time": float(t[on[0]])})
    return {"faults": faults, "detected_at": None}


__all__ = ["MATCH_TOLERANCE", "REPORTED_DEGREE", "Finding", "Truth", "Verdict", "assess", "diagnosis_document",
           "rules_used", "simulated_faults"]
