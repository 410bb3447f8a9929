"""Semantic checks of fuzzy specs: parse and resolve every rule set.

``check_fuzzy`` turns a validated ``kind: fuzzy`` spec into
:class:`CheckedSystem` objects whose rules are fully resolved (every
:class:`~fddcli.rules.ast.Ref` holds a name and an index), which is what the
compiler (``fddcli.compile``) lowers.  Every issue of the file is collected,
with its position inside the rule strings, and raised as one ``SpecError``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import Issue, SpecError, did_you_mean
from ..rules.ast import Rule
from ..rules.fltree import FlRule, parse_fl_rules, props
from ..rules.parse import SpanOf, parse_rules
from ..rules.resolve import resolve_rules, var_infos
from ..spec.document import Loaded, load_spec
from ..spec.fuzzy import FuzzySpec, System
from ..spec.loader import SourceMap


@dataclass(frozen=True)
class CheckedSystem:
    """A rule set ready to compile: its spec model and its resolved rules."""

    name: str
    system: System
    rules: tuple[Rule, ...]
    #: ``semantics: fuzzylite``: each rule block's rules (``rules`` is then empty)
    blocks: tuple[tuple[FlRule, ...], ...] = ()


def rule_span_of(smap: SourceMap, path: tuple, rules: list[str] | str) -> SpanOf:
    """Map (item, line, col) inside a system's ``rules`` to file positions."""
    if isinstance(rules, str):
        return lambda item, line, col: smap.string_span(path, col, line)
    return lambda item, line, col: smap.string_span(path + (item,), col, line)


def check_system(name: str, system: System, smap: SourceMap,
                 path: tuple | None = None) -> tuple[CheckedSystem | None, list[Issue]]:
    """Parse and resolve one system's rules.

    Parameters
    ----------
    name : str
        The system's key under ``systems``.
    system : System
        The validated model.
    smap : SourceMap
        Source map of the file the system came from.
    path : tuple, optional
        Tree path of the system (default ``('systems', name)``).

    Returns
    -------
    checked, issues
        The checked system (``None`` when there are issues) and the issues.
    """
    path = ("systems", name) if path is None else path
    if system.semantics == "fuzzylite":
        return _check_fl(name, system, smap, path)
    rpath = path + ("rules",)
    rules, issues = parse_rules(system.rules, rule_span_of(smap, rpath, system.rules), system.notation,
                                len(system.inputs), len(system.outputs))
    resolved, more = resolve_rules(rules, var_infos(system.inputs), var_infos(system.outputs),
                                   smap.key_span(rpath))
    if not rules and issues:
        more = [i for i in more if i.code != "E406"]
    issues += more
    numbers = {r.number for r in rules if r.number is not None}
    for k, n in enumerate(system.missing_rules):
        if n in numbers:
            issues.append(Issue("E409", f"rule {n} is listed in 'missing_rules', but the rule base has a rule {n}",
                                smap.span(path + ("missing_rules", k))))
    if issues:
        return None, issues
    return CheckedSystem(name, system, resolved), []


def _check_fl(name: str, system: System, smap: SourceMap, path: tuple) -> tuple[CheckedSystem | None, list[Issue]]:
    """Parse a fuzzylite-semantics system's rule blocks and resolve their names."""
    issues: list[Issue] = []
    inputs = {v.name: v for v in system.inputs}
    outputs = {v.name: v for v in system.outputs}
    blocks = []
    n_rules = 0
    for block, sub in system.fl_blocks():
        rpath = path + sub
        span_of = rule_span_of(smap, rpath, block.rules)
        rules, found = parse_fl_rules(block.rules, lambda k, col, f=span_of: f(k, 0, col))
        issues += found
        for rule in rules:
            for p in props(rule.antecedent):
                _resolve_fl(p, {**inputs, **outputs}, "variable", issues)
            for q in rule.consequent:
                _resolve_fl(q, outputs, "output variable", issues, inputs)
        blocks.append(tuple(rules))
        n_rules += len(block.rules)
    if not n_rules:
        issues.append(Issue("E406", "the rule base is empty; expected at least one rule", smap.key_span(path)))
    if issues:
        return None, issues
    return CheckedSystem(name, system, (), tuple(blocks)), []


def _resolve_fl(p, variables: dict, role: str, issues: list[Issue], wrong: dict | None = None) -> None:
    var = variables.get(p.variable)
    if var is None:
        if wrong and p.variable in wrong:
            issues.append(Issue("E404", f"input variable '{p.variable}' cannot appear in the consequent; expected "
                                        f"one of the outputs {', '.join(repr(v) for v in variables)}", p.span))
            return
        tail = did_you_mean(p.variable, list(variables)) or f"; expected one of {', '.join(repr(v) for v in variables)}"
        issues.append(Issue("E401", f"unknown {role} '{p.variable}'{tail}", p.span))
        return
    if p.term is not None and p.term not in var.term_names():
        names = var.term_names()
        tail = did_you_mean(p.term, names) or f"; expected one of {', '.join(repr(t) for t in names)}"
        issues.append(Issue("E402", f"unknown term '{p.term}' for variable '{p.variable}'{tail}", p.span))


def check_fuzzy(loaded: Loaded) -> dict[str, CheckedSystem]:
    """Check every system of a loaded ``kind: fuzzy`` spec.

    Raises
    ------
    SpecError
        With every issue of every system, in file order.
    """
    spec = loaded.model
    if not isinstance(spec, FuzzySpec):
        raise TypeError("check_fuzzy needs a 'kind: fuzzy' spec")
    out: dict[str, CheckedSystem] = {}
    issues: list[Issue] = []
    for name, system in spec.systems.items():
        checked, found = check_system(name, system, loaded.smap)
        issues += found
        if checked is not None:
            out[name] = checked
    issues += check_rule_sources(spec, loaded.smap)
    if issues:
        raise SpecError(sorted(issues, key=lambda i: (i.span.file, i.span.line, i.span.col) if i.span else ("", 0, 0)))
    return out


def source_issues(src, path: tuple, smap: SourceMap) -> list[Issue]:
    """Issues of one source binding (a diagnoser's or a rule spec's ``sources`` entry; E803)."""
    out = []
    if src.column and src.columns:
        out.append(Issue("E803", f"source '{src.name}': give 'column' or 'columns', not both",
                         smap.key_span(path + ("columns",))))
    if not (math.isfinite(src.nominal) and src.nominal > 0):
        out.append(Issue("E803", f"source '{src.name}': nominal value must be a positive number, but found "
                                 f"'{src.nominal:g}'", smap.span(path + ("nominal",))))
    return out


def place_of(output: str) -> str:
    """The place an output variable writes by default: its name without ``_next`` / ``_change``."""
    for suffix in ("_next", "_change"):
        if output.endswith(suffix):
            return output[: -len(suffix)]
    return output


def place_issues(place, path: tuple, smap: SourceMap) -> list[Issue]:
    """Issues of one place (initial degree and threshold in [0, 1]; E803)."""
    return [Issue("E803", f"place '{place.name}': {key} must be in [0, 1], but found '{v:g}'", smap.span(path + (key,)))
            for key, v in (("initial", place.initial), ("threshold", place.threshold))
            if v is not None and not (0.0 <= v <= 1.0)]


def check_rule_sources(spec: FuzzySpec, smap: SourceMap) -> list[Issue]:
    """Issues of a rule spec's ``sources`` and ``places`` (E803, E430).

    Each source binds an input variable of the systems it names, at most once
    per system; each place is one a system writes (an output without its
    ``_next``/``_change`` suffix).
    """
    issues: list[Issue] = []
    places = {place_of(v.name) for s in spec.systems.values() for v in s.outputs}
    for i, p in enumerate(spec.places):
        issues += place_issues(p, ("places", i), smap)
        if p.name not in places:
            issues.append(Issue("E430", f"place '{p.name}' is written by no system{did_you_mean(p.name, places)}; "
                                        f"expected one of {', '.join(repr(n) for n in sorted(places))}",
                                smap.span(("places", i, "name"))))
    seen: dict[tuple[str, str], int] = {}
    for i, src in enumerate(spec.sources):
        path = ("sources", i)
        issues += source_issues(src, path, smap)
        for k, sysname in enumerate(src.systems or ()):
            if sysname not in spec.systems:
                issues.append(Issue("E430", f"source '{src.name}' names unknown system '{sysname}'"
                                            f"{did_you_mean(sysname, spec.systems)}; expected one of "
                                            f"{', '.join(repr(n) for n in spec.systems)}",
                                    smap.span(path + ("systems", k))))
        systems = [n for n in (src.systems or spec.systems) if n in spec.systems]
        inputs = {v.name for n in systems for v in spec.systems[n].inputs}
        if src.name not in inputs:
            issues.append(Issue("E430", f"source '{src.name}' binds no input variable of "
                                        f"{', '.join(repr(n) for n in systems)}{did_you_mean(src.name, inputs)}",
                                smap.span(path + ("name",))))
        for n in systems:
            if (n, src.name) in seen:
                issues.append(Issue("E430", f"input '{src.name}' of system '{n}' is bound twice (first in source "
                                            f"{seen[(n, src.name)] + 1}); give each binding its 'systems'",
                                    smap.span(path + ("name",))))
            seen.setdefault((n, src.name), i)
    return issues


def load_fuzzy(path: str, display: str | None = None, fmt: str | None = None) -> Loaded:
    """Load a rule base from YAML (``kind: fuzzy``), MATLAB ``.fis`` or fuzzylite ``.fll``.

    The format is ``fmt`` ('fis', 'fll' or 'yaml') when given, else taken
    from the extension or the content (``[System]``, ``Engine:``); see
    :func:`fddcli.spec.document.load_spec`.  Issues are reported at positions
    in the file read.
    """
    name = display or str(path)
    if fmt in ("fis", "fll"):
        from ..rules.fis import read_fis
        from ..rules.fll import read_fll
        from ..spec.document import load_tree
        from ..spec.loader import read_text

        text = read_text(path, name)
        tree, smap = (read_fis if fmt == "fis" else read_fll)(text, name)
        return load_tree(tree, smap, ("fuzzy",), text)
    return load_spec(path, ("fuzzy",), name)
