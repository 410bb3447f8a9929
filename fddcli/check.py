"""Semantic checks of fuzzy specs: parse and resolve every rule set.

``check_fuzzy`` turns a validated ``kind: fuzzy`` spec into
:class:`CheckedSystem` objects whose rules are fully resolved (every
:class:`~fddcli.rules.ast.Ref` holds a name and an index), which is what the
compiler (``fddcli.compile``) lowers.  Every issue of the file is collected,
with its position inside the rule strings, and raised as one ``SpecError``.
"""
from __future__ import annotations

from dataclasses import dataclass

from .errors import Issue, SpecError
from .rules.ast import Rule
from .rules.parse import SpanOf, parse_rules
from .rules.resolve import resolve_rules, var_infos
from .spec.document import Loaded, load_spec, load_tree
from .spec.fuzzy import FuzzySpec, System
from .spec.loader import SourceMap, read_text


@dataclass(frozen=True)
class CheckedSystem:
    """A rule set ready to compile: its spec model and its resolved rules."""

    name: str
    system: System
    rules: tuple[Rule, ...]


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
    if issues:
        raise SpecError(sorted(issues, key=_order))
    return out


def _order(issue: Issue) -> tuple:
    s = issue.span
    return (s.file, s.line, s.col) if s is not None else ("", 0, 0)


def load_fuzzy(path: str, display: str | None = None, fmt: str | None = None) -> Loaded:
    """Load a rule base from YAML (``kind: fuzzy``), MATLAB ``.fis`` or fuzzylite ``.fll``.

    The format is ``fmt`` ('fis', 'fll' or 'yaml') when given, else taken
    from the extension (``.fis``, ``.fll``; anything else is YAML).  Issues
    are reported at positions in the file read.
    """
    name = display or str(path)
    lower = str(path).lower()
    fmt = fmt or ("fis" if lower.endswith(".fis") else "fll" if lower.endswith(".fll") else "yaml")
    if fmt in ("fis", "fll"):
        from .rules.fis import read_fis
        from .rules.fll import read_fll

        text = read_text(path, name)
        tree, smap = (read_fis if fmt == "fis" else read_fll)(text, name)
        return load_tree(tree, smap, ("fuzzy",), text)
    return load_spec(path, ("fuzzy",), name)
