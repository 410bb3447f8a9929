"""Structural analysis of a plant spec (``fdd structure``): the functions that build its typed results.

Every function takes a plant spec (a path or a shipped spec's name) or an
already built :class:`fddcli.structure.Structure`; the results are
:mod:`fddcli.structure.results`, the residual generators :mod:`fddcli.structure.generators`.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import Named, OptionError, Span, SpecError, did_you_mean, spec_error
from ..structure.generators import check_causality, default_selection, generator
from ..structure.results import (
    BlockDoc, ConsistencyDiagnosis, ConsistencyResidualDoc, DMDoc, EquationDoc, GeneratorDoc, IsolabilityReport,
    RequirementDoc, ResgenReport, SensorReport, SetDoc, SetsReport, StepDoc, StructuralResidualDoc,
    StructuralResiduals, StructureReport,
)

#: the command-line options whose names differ from the parameters of this module's functions
FLAGS = {"candidates": "--candidate", "names": "--mso", "rule": "--match"}


def structure(spec):
    """The structural model of a plant spec (path, shipped name or Structure)."""
    from ..resources import spec_path
    from ..structure import Structure, load_structure

    if isinstance(spec, Structure):
        return spec
    return load_structure(spec_path(spec))


def _names(s, idx) -> list[str]:
    return [s.unknowns[i] for i in idx]


def _root(s) -> Span:
    return Span(s.file or s.name, 1, 1)


def with_unknown_inputs(s, names: list[str]):
    """The structure with known signals ``names`` (inputs not recorded, disturbances) made unknowns."""
    from dataclasses import replace

    bad = [n for n in names if n not in s.known]
    if bad:
        raise OptionError(f"'{bad[0]}' is not a known signal of plant '{s.name}'{did_you_mean(bad[0], s.known)}; "
                          "expected one of '" + "', '".join(s.known) + "'", "unknown")
    if not names:
        return s
    moved = [s.known.index(n) for n in names]
    new_unknowns = s.unknowns + tuple(names)
    keep = [k for k in range(len(s.known)) if k not in moved]
    remap = {k: i for i, k in enumerate(keep)}
    rows, krows = [], []
    for row, kr in zip(s.rows, s.known_rows):
        r = dict(row)
        for j, k in enumerate(moved):
            if k in kr:
                r[len(s.unknowns) + j] = 1
        rows.append(r)
        krows.append(frozenset(remap[k] for k in kr if k in remap))
    return replace(s, unknowns=new_unknowns, known=tuple(s.known[k] for k in keep), rows=tuple(rows),
                   known_rows=tuple(krows))


def show(spec, unknown: list[str] = ()) -> StructureReport:
    """The structural model and its Dulmage-Mendelsohn decomposition (``fdd structure show``)."""
    from ..structure.dm import dm_parts

    s = with_unknown_inputs(structure(spec), list(unknown))
    eqs = []
    for e, name in enumerate(s.equations):
        row = s.rows[e]
        der = next((s.unknowns[x] for x, k in row.items() if k == 3), None)
        itg = next((s.unknowns[x] for x, k in row.items() if k == 2), None)
        eqs.append(EquationDoc(name=name, unknowns=_names(s, row), known=[s.known[k] for k in sorted(s.known_rows[e])],
                               faults=[s.faults[f] for f in sorted(s.fault_rows[e])], derivative=der, integral=itg))
    p = dm_parts([list(r) for r in s.rows], range(len(s.unknowns)))
    en = s.equations
    dm = DMDoc(under=BlockDoc(equations=[en[e] for e in p.under_eqs], unknowns=_names(s, p.under_vars)),
               blocks=[BlockDoc(equations=[en[e] for e in r], unknowns=_names(s, c)) for r, c in p.blocks],
               over=BlockDoc(equations=[en[e] for e in p.over_eqs], unknowns=_names(s, p.over_vars)),
               redundancy=p.redundancy)
    return StructureReport(plant=s.name, equations=eqs, unknowns=list(s.unknowns), known=list(s.known),
                           faults=list(s.faults), dm=dm)


def isolability(spec, causality: str = "mixed", unknown: list[str] = (), require=None) -> IsolabilityReport:
    """Detectability, isolability and ambiguity groups under a causality (``fdd structure isolability``).

    ``require``: a :class:`Requirements` (from :func:`load_requirements`) checked against the result.
    """
    from ..structure import isolability as iso

    causality = check_causality(causality)
    s = with_unknown_inputs(structure(spec), list(unknown))
    det = iso.detectable(s, causality)
    I = iso.isolability(s, causality)
    groups = [[s.faults[f] for f in g] for g in iso.ambiguity_groups(I, det)]
    extra = {}
    if require is not None:
        extra["requirements"] = [RequirementDoc(requirement=text, met=ok) for text, ok in require.check(s, det, I)]
    return IsolabilityReport(plant=s.name, causality=causality, faults=list(s.faults),
                             detectable=[f for f, d in zip(s.faults, det) if d],
                             undetectable=[f for f, d in zip(s.faults, det) if not d],
                             isolable=I.tolist(), ambiguity_groups=groups, **extra)


def _limit(s, exc) -> SpecError:
    return spec_error("E631", Named(f"the {exc.what} search of plant '{s.name}' passed its bound of {exc.limit} sets "
                                    f"({exc.found} found before it stopped); raise {{max_sets}} or analyse a smaller "
                                    "part of the plant", "max_sets"), _root(s))


def sets(spec, kind: str = "mso", max_sets: int | None = None, select: bool = False,
         unknown: list[str] = ()) -> SetsReport:
    """MSO sets or MTES with their fault signature matrix (``fdd structure mso``).

    ``select``: also all minimal selections of sets keeping the isolability
    and detectability the sets give (minimal hitting sets).
    """
    from ..structure import isolability as iso
    from ..structure.mso import MAX_SETS, SearchLimit, mso_sets, mtes_sets
    from ..structure.selection import select_tests

    if kind not in ("mso", "mtes"):
        raise OptionError(f"expected 'mso' or 'mtes', but found '{kind}'", "kind")
    bound = MAX_SETS if max_sets is None else max_sets
    if bound < 1:
        raise OptionError(f"expected a positive number of sets, but found '{bound}'", "max_sets")
    s = with_unknown_inputs(structure(spec), list(unknown))
    rows = [list(r) for r in s.rows]
    try:
        found = mso_sets(rows, bound) if kind == "mso" else mtes_sets(rows, s.fault_rows, bound)
    except SearchLimit as exc:
        raise _limit(s, exc) from None
    S = iso.fsm(s, found)
    I = iso.isolability_of_tests(S) if len(found) else iso.isolability_of_tests(S.reshape(0, len(s.faults)))
    docs = []
    prefix = "MSO" if kind == "mso" else "MTES"
    for k, eqs in enumerate(found):
        nvars = len({x for e in eqs for x in s.rows[e]})
        docs.append(SetDoc(name=f"{prefix}{k + 1}", equations=[s.equations[e] for e in eqs],
                           faults=[f for f, on in zip(s.faults, S[k]) if on], redundancy=len(eqs) - nvars))
    extra = {}
    if select:
        try:
            chosen = select_tests(S, I, S.any(axis=0))
        except SearchLimit as exc:
            raise _limit(s, exc) from None
        extra["selected"] = [[docs[t].name for t in c] for c in chosen]
    return SetsReport(plant=s.name, kind=kind, bound=bound, faults=list(s.faults), sets=docs, fsm=S.tolist(),
                      isolable=I.tolist(), **extra)


def sensors(spec, goal: str = "detectability", candidates: list[str] | None = None, faulty: bool = False,
            unknown: list[str] = ()) -> SensorReport:
    """All minimal sets of new sensors for detectability or isolability (``fdd structure sensors``).

    ``candidates`` are unknowns a sensor may measure (default: the plant's
    states and unmeasured outputs, the pressures and flows of a network).
    """
    from ..structure import isolability as iso
    from ..structure.sensors import UnderDetermined, sensors_for_detectability, sensors_for_isolability

    if goal not in ("detectability", "isolability"):
        raise OptionError(f"expected 'detectability' or 'isolability', but found '{goal}'", "goal")
    s = with_unknown_inputs(structure(spec), list(unknown))
    cands = list(s.candidates) if not candidates else list(candidates)
    for c in cands:
        if c not in s.unknowns:
            raise OptionError(f"unknown sensor candidate '{c}' for plant '{s.name}'{did_you_mean(c, s.unknowns)}; "
                              "expected one of its unknowns '" + "', '".join(s.unknowns) + "'", "candidates",
                              FLAGS["candidates"])
    pos = [s.unknowns.index(c) for c in cands]
    try:
        if goal == "detectability":
            found = sensors_for_detectability(s, pos)
        else:
            found = sensors_for_isolability(s, pos, faulty=pos if faulty else ())
    except UnderDetermined as exc:
        raise spec_error("E632", Named(f"sensor placement needs a model without an under-determined part, but "
                                       f"plant '{s.name}' cannot determine "
                                       + ", ".join(f"'{u}'" for u in exc.unknowns)
                                       + "; measure one of them or leave it out of {unknown}", "unknown"),
                         _root(s)) from None
    found = [t for t in found if t]  # the empty set: no new sensor is needed, or none helps
    after = s.with_sensors([s.unknowns[x] for x in found[0]], faulty=faulty) if found else s
    det = iso.detectable(after)
    return SensorReport(plant=s.name, goal=goal, candidates=cands, faulty=faulty,
                        sets=[[s.unknowns[x] for x in t] for t in found],
                        detectable=[f for f, d in zip(after.faults, det) if d])


def fault_summary(spec) -> dict[str, tuple[bool, list[str]]]:
    """Per fault: detectable (mixed causality) and the other faults it is not isolable from (``fdd plant check``).

    A fault entering no equation (E630) is undetectable and isolable from none.
    """
    from ..structure import isolability as iso

    try:
        s = structure(spec)
    except SpecError as exc:
        if any(i.code != "E630" for i in exc.issues):
            raise
        from ..plants import load_plant as _load
        from ..resources import spec_path

        faults = list(_load(spec_path(spec)).faults)
        return {f: (False, [g for g in faults if g != f]) for f in faults}
    det = iso.detectable(s)
    I = iso.isolability(s)
    return {f: (bool(det[i]), [g for j, g in enumerate(s.faults) if j != i and not I[i, j]])
            for i, f in enumerate(s.faults)}


@dataclass(frozen=True)
class Requirements:
    """Required detectability and isolability from a ``--require`` file.

    The file is YAML: ``detectable: all`` or a list of faults; ``isolable:
    all`` or a list of pairs ``[fi, fj]`` (fi isolable from fj); optional
    ``causality``.
    """

    detectable: tuple[str, ...]
    isolable: tuple[tuple[str, str], ...]
    causality: str = "mixed"

    def check(self, s, det, I) -> list[tuple[str, bool]]:
        out = [(f"{f} detectable", bool(det[s.faults.index(f)])) for f in self.detectable]
        out += [(f"{a} isolable from {b}", bool(I[s.faults.index(a), s.faults.index(b)])) for a, b in self.isolable]
        return out


def load_requirements(path: str, spec) -> Requirements:
    """Read and check a ``--require`` file against the plant's faults (SpecError E633 at the position)."""
    from ..errors import IssueList
    from ..spec.loader import load_file

    s = structure(spec)
    tree, smap = load_file(path)
    issues = IssueList()
    if not isinstance(tree, dict):
        raise spec_error("E633", "a requirement file is a mapping with 'detectable' and/or 'isolable'", smap.span(()))
    for key in tree:
        if key not in ("detectable", "isolable", "causality"):
            issues.add("E633", f"unknown key '{key}'{did_you_mean(str(key), ('detectable', 'isolable', 'causality'))}; "
                               "expected 'detectable', 'isolable' or 'causality'", smap.key_span((key,)))

    def fault(name, path):
        if name not in s.faults:
            issues.add("E633", f"unknown fault '{name}' of plant '{s.name}'{did_you_mean(str(name), s.faults)}",
                       smap.span(path))
            return False
        return True

    det: list[str] = []
    raw = tree.get("detectable", [])
    if raw == "all":
        det = list(s.faults)
    elif isinstance(raw, list):
        det = [f for i, f in enumerate(raw) if fault(f, ("detectable", i))]
    else:
        issues.add("E633", "'detectable' must be 'all' or a list of faults", smap.span(("detectable",)))
    pairs: list[tuple[str, str]] = []
    raw = tree.get("isolable", [])
    if raw == "all":
        pairs = [(a, b) for a in s.faults for b in s.faults if a != b]
    elif isinstance(raw, list):
        for i, p in enumerate(raw):
            if not (isinstance(p, list) and len(p) == 2):
                issues.add("E633", "each entry of 'isolable' is a pair [fi, fj]: fi isolable from fj",
                           smap.span(("isolable", i)))
            elif fault(p[0], ("isolable", i, 0)) & fault(p[1], ("isolable", i, 1)):
                pairs.append((p[0], p[1]))
    else:
        issues.add("E633", "'isolable' must be 'all' or a list of pairs [fi, fj]", smap.span(("isolable",)))
    causality = tree.get("causality", "mixed")
    if causality not in ("mixed", "int", "der"):
        issues.add("E633", f"'causality' must be 'mixed', 'int' or 'der', but found '{causality}'",
                   smap.span(("causality",)))
    issues.raise_if_any()
    return Requirements(tuple(det), tuple(pairs), causality)


def _static(s) -> bool:
    """Whether a structure is static: no differential constraint, so every MSO set has a generator of
    solve steps under any causality (a network)."""
    return all(k == 1 for row in s.rows for k in row.values())


@dataclass(frozen=True)
class _Candidates:
    """MSO sets a selection chooses from (``sets``, :class:`SetDoc`) and their fault signature matrix."""

    sets: list
    fsm: list


def _targeted(s) -> _Candidates:
    """MSO sets found for the plant's detectability and isolability (mixed causality) without enumerating
    them all (:func:`fddcli.structure.targeted.targeted_sets`), named ``T1``, ``T2``, ... in sorted order."""
    from ..structure import isolability as iso
    from ..structure.targeted import targeted_sets

    found = targeted_sets(s, iso.detectable(s), iso.isolability(s))
    S = iso.fsm(s, found)
    docs = [SetDoc(name=f"T{k + 1}", equations=[s.equations[e] for e in eqs],
                   faults=[f for f, on in zip(s.faults, S[k]) if on], redundancy=1) for k, eqs in enumerate(found)]
    return _Candidates(docs, S.tolist())


def resgen(spec, names: list[str] = (), causality: str = "int", unknown: list[str] = (), *,
           usable=None, rank=None, cost=None) -> ResgenReport:
    """Sequential residual generators for the named MSO sets, or for a minimal selection.

    Without names, the selection is the first minimal one (:func:`sets`) among
    the MSO sets that have a generator under the causality, keeping the
    isolability those sets give (:func:`default_selection`; ``usable(set)``, a
    :class:`SetDoc`, a further test a selected set must pass; ``cost(sets)``, their costs, to choose among
    the smallest selections; ``rank``, to choose a set's generator, :func:`generator`).
    """
    s = with_unknown_inputs(structure(spec), list(unknown))
    doc = _targeted(s) if _static(s) else sets(s, "mso", None)  # a static plant's: T1, ..., not all sets
    by_name = {d.name: d for d in doc.sets}
    chosen = list(names)
    if not names:
        picks = default_selection(s, doc, causality, None if usable is None else lambda k: usable(doc.sets[k]),
                                  None if cost is None else lambda ks: dict(zip(ks, cost([doc.sets[k] for k in ks]))))
        chosen = [doc.sets[k].name for k in picks]
    for n in chosen:
        if n not in by_name:
            raise OptionError(f"no MSO set '{n}' in plant '{s.name}'{did_you_mean(n, by_name)}; "
                              + (f"the targeted search finds {len(by_name)} sets T1 to T{len(by_name)}" if _static(s)
                                 else f"'fdd structure mso' numbers {len(by_name)} sets MSO1 to MSO{len(by_name)}"),
                              "names", FLAGS["names"])
    gens = []
    for n in chosen:
        d = by_name[n]
        eqs = [s.equations.index(e) for e in d.equations]
        r, steps = generator(s, eqs, causality, rank)
        gens.append(GeneratorDoc(mso=n, faults=d.faults, residual=None if r is None else s.equations[r],
                                 steps=[StepDoc(how=h, unknowns=u, equations=e) for h, u, e in steps]))
    return ResgenReport(plant=s.name, causality=causality, generators=gens)


__all__ = ["Requirements", "diagnose_consistency", "fault_summary", "isolability", "load_requirements", "resgen",
           "residual_bank", "sensors", "sets", "show", "signatures_for", "structural_report", "structure",
           "with_unknown_inputs", "write_structural_residuals"]


def residual_bank(spec, mso: list[str] = (), calibrate: bool = True):
    """The numerical residual generators of MSO sets (:class:`fddcli.structure.residuals.Bank`).

    ``mso`` names the sets (``fdd structure mso`` numbering); by default the
    first minimal selection that keeps the isolability the sets with an
    integral-causality generator give (:func:`resgen`), each of whose generators
    computes its unknowns at the operating point (:meth:`Bank.starts`). A set
    without such a generator, or whose residual equation is a differential
    constraint (it would differentiate a measured signal), is refused (exit 2).
    ``calibrate``: compute the default thresholds
    (:func:`fddcli.structure.residuals.calibrated`; else ``threshold`` is None).
    """
    from ..plants.build import build
    from ..resources import spec_path
    from ..spec.document import load_spec
    from ..structure.model import structure_of
    from ..structure.residuals import Bank, Plan, calibrated, equation_trees, plans_from, varying_unknowns

    loaded = load_spec(spec_path(spec), expected=("plant",))
    plant = build(loaded.model, loaded.smap)
    if plant.dt is not None:
        raise OptionError(Named(f"structural residuals need a continuous-time or static plant, but "
                                f"'{plant.name}' is discrete; use {{method}} model", "method"), "method")
    s = structure_of(loaded.model, plant, loaded.smap)
    shared: dict = {"trees": equation_trees(loaded.model, plant, s)}

    signals = set(s.unknowns) | set(s.known)

    def rank(steps) -> int:  # a set's generator: the fewest unknowns solved with a varying Jacobian
        return varying_unknowns(shared["trees"], signals, steps)

    def alone(d) -> Bank:
        r, steps = generator(s, [s.equations.index(e) for e in d.equations], "int", rank)
        plan = Plan(d.name, tuple(d.faults), s.equations[r], tuple((h, tuple(u), tuple(e)) for h, u, e in steps))
        return Bank(loaded.model, plant, s, [plan], calibrate=False, shared=shared)

    def usable(d) -> bool:  # a default set's generator computes its unknowns at the operating point
        b = alone(d)
        return not b.plans[0].residual.startswith("diff:") and b.starts()

    def cost(ds) -> list[float]:  # the default sets' calibrated thresholds
        return [float(calibrated(alone(d), loaded.text)[0]) for d in ds]

    # a set named twice is one residual
    rep = resgen(s, list(dict.fromkeys(mso)), "int", usable=usable, rank=rank, cost=cost)
    for g in rep.generators:
        if g.residual is None or g.residual.startswith("diff:"):
            raise OptionError(Named(f"MSO set '{g.mso}' of plant '{s.name}' has no residual generator under "
                                    "integral causality (" + ("its residual would differentiate a measured signal"
                                                              if g.residual else
                                                              "no computation order integrates its states") +
                                    "); name other sets with {mso}", "mso"), "mso")
    if not rep.generators:
        raise OptionError(f"plant '{s.name}' has no MSO set with a residual generator under integral causality",
                          "method")
    plans = plans_from(rep)
    return Bank(loaded.model, plant, s, plans, key=loaded.text, calibrate=calibrate, shared=shared), s


def structural_report(bank, s, samples: int, peak, raw: bool) -> StructuralResiduals:
    """The ``--json`` document (and sidecar content) of structural residuals written."""
    import math

    rows = [[f in p.faults for f in s.faults] for p in bank.plans]
    docs = [StructuralResidualDoc(name=n, mso=p.name, equation=p.residual, faults=list(p.faults),
                                  scale=float(sc), threshold=float(th),
                                  peak=(float(pk) if math.isfinite(pk) else None))
            for n, p, sc, th, pk in zip(bank.names, bank.plans, bank.scale, bank.threshold, peak)]
    return StructuralResiduals(plant=s.name, samples=samples, normalised=not raw, faults=list(s.faults),
                               residuals=docs, fsm=rows)


def write_structural_residuals(spec, data, output=None, *, mso: list[str] = (), raw: bool = False,
                               fmt: str | None = None, chunk_rows: int = 65536) -> StructuralResiduals:
    """Structural residuals (``fdd residuals --method structural``) of ``data`` written to ``output``.

    Streamed chunk by chunk in bounded memory from a plain CSV or TSV file (its
    last time read from its tail), or from a spool of standard input or a
    compressed or binary table; a :class:`fddcli.data.Table` is one chunk.
    Columns ``time`` and ``r.<MSO>``, each divided by its scale and clipped
    into [−1, 1] unless ``raw``; ``output`` a path, None or '-' for stdout,
    False for nothing.
    """
    import contextlib
    import os

    from ..data import iter_table_chunks
    from ..data.spool import Spool
    from ..detect.open_loop import plain_end, plain_text
    from ..detect.residuals import signal_columns
    from ..errors import DataError, NumericalError
    from ..structure.residuals import SolveFailed, stream_bank
    from .common import as_table, open_first_block

    bank, s = residual_bank(spec, mso)
    names = ("time", *bank.names)

    def run(columns, t_end, chunks, file):
        missing = [c for c in signal_columns(bank.plant) if c not in columns]
        if missing:
            raise DataError(f"missing column{'s' if len(missing) > 1 else ''} "
                            f"{', '.join(repr(c) for c in missing)} that plant '{bank.plant.name}' needs (time, "
                            "its inputs and its measured outputs)", file, 1)
        with contextlib.ExitStack() as stack:
            opened = (lambda columns, block: None) if output is False else open_first_block(stack, output, fmt)
            try:
                samples, peak = stream_bank(bank, t_end, iter(chunks), file, raw, lambda b: opened(names, b),
                                            chunk_rows)
            except SolveFailed as exc:
                raise NumericalError(str(exc)) from None
        return structural_report(bank, s, samples, peak, raw)

    if not isinstance(data, (str, os.PathLike)):
        table = as_table(data)
        t = table.column("time") if "time" in table.columns else None
        return run(table.columns, float(t[-1]) if t is not None and t.size else 0.0, [table], table.file)
    path = os.fspath(data)
    if plain_text(path):
        end = plain_end(path)
        if end is not None:
            return run(end[0], end[1], iter_table_chunks(path, chunk_rows), path)
        table = as_table(path)
        return run(table.columns, float(table.column("time")[-1]) if "time" in table.columns else 0.0, [table],
                   table.file)
    with Spool(path, chunk_rows) as spool:
        last = float(spool.last[spool.columns.index("time")]) if "time" in spool.columns else 0.0
        return run(spool.columns, last, spool.chunks(chunk_rows), spool.file)


def signatures_for(data: str, signatures: str | None = None):
    """The fault signatures ``fdd diagnose DATA`` reads without --rules: from ``signatures`` (a JSON file), else
    DATA's sidecar when ``fdd residuals --method structural`` wrote it; None when neither holds them."""
    from ..data.sidecar import read_sidecar, sidecar_path
    from ..diagnose.consistency import load_signatures, signatures_from

    if signatures is not None:
        return load_signatures(signatures)
    doc = read_sidecar(data) if data != "-" else None
    if doc is not None and doc.get("method") == "structural":
        return signatures_from(doc, str(sidecar_path(data)))
    return None


def diagnose_consistency(signatures, data, output=None, *, threshold: float | None = None, persistence: int = 1,
                         rule: str = "consistent", fmt: str | None = None,
                         chunk_rows: int = 65536) -> ConsistencyDiagnosis:
    """Isolate faults by consistency of structured residuals with their fault signature matrix.

    ``signatures``: a :class:`fddcli.diagnose.consistency.Signatures`, a JSON
    path (sidecar or ``--json`` of ``fdd residuals --method structural``) or
    such a document. ``threshold`` replaces every residual's own. Writes
    ``time``, ``alarm.<residual>`` (0/1) and ``consistent.<fault>`` (0/1) per
    row to ``output`` (False: nothing), chunk by chunk.
    """
    import contextlib
    import os

    import numpy as np

    from ..data import iter_table_chunks
    from ..diagnose.consistency import RULES, ConsistencyStream, Signatures, load_signatures, signatures_from
    from ..errors import DataError
    from .common import as_table, open_first_block

    if rule not in RULES:
        raise OptionError(f"expected 'consistent' or 'exact', but found '{rule}'", "rule", FLAGS["rule"])
    if threshold is not None and not threshold > 0:
        raise OptionError(f"expected a positive threshold, but found '{threshold}'", "threshold")
    if persistence < 1:
        raise OptionError(f"expected at least 1 sample, but found '{persistence}'", "persistence")
    sig = signatures if isinstance(signatures, Signatures) else (
        load_signatures(os.fspath(signatures)) if isinstance(signatures, (str, os.PathLike))
        else signatures_from(signatures, "<signatures>"))
    tau = sig.thresholds if threshold is None else np.full(len(sig.residuals), float(threshold))
    stream = ConsistencyStream(sig, tau, persistence, rule)
    chunks = iter_table_chunks(os.fspath(data), chunk_rows) if isinstance(data, (str, os.PathLike)) \
        else [as_table(data)]
    names = ("time", *(f"alarm.{r}" for r in sig.residuals), *(f"consistent.{f}" for f in sig.faults))
    since = np.full(len(sig.faults), np.nan)
    last = np.zeros(len(sig.faults), dtype=bool)
    with contextlib.ExitStack() as stack:
        write = (lambda columns, block: None) if output is False else open_first_block(stack, output, fmt)
        idx = None
        for chunk in chunks:
            if idx is None:
                missing = [r for r in ("time", *sig.residuals) if r not in chunk.columns]
                if missing:
                    raise DataError(f"missing residual column{'s' if len(missing) > 1 else ''} "
                                    f"{', '.join(repr(c) for c in missing)} named by the fault signatures",
                                    chunk.file, 1)
                idx = [chunk.columns.index(r) for r in sig.residuals]
            t = chunk.column("time")
            alarms, cons = stream.push(t, chunk.data[:, idx])
            for j in range(len(sig.faults)):
                col = np.concatenate([[last[j]], cons[:, j]])
                starts = np.flatnonzero(col[1:] & ~col[:-1])  # the last rising edge starts the current run
                if starts.size:
                    since[j] = t[starts[-1]]
            if cons.shape[0]:
                last = cons[-1].copy()
            write(names, np.column_stack([t, alarms.astype(np.float64), cons.astype(np.float64)]))
    docs = [ConsistencyResidualDoc(name=r, threshold=float(tau[k]),
                                   faults=[f for f, on in zip(sig.faults, sig.fsm[k]) if on],
                                   first_alarm=stream.first[k]) for k, r in enumerate(sig.residuals)]
    found = [j for j in range(len(sig.faults)) if last[j]]
    return ConsistencyDiagnosis(rule=rule, samples=stream.samples, residuals=docs,
                                alarmed=[r for r, a in zip(sig.residuals, stream.latched) if a],
                                faults=[sig.faults[j] for j in found],
                                consistent_since=[float(since[j]) for j in found])
