"""Deterministic YAML text of a ``kind: fuzzy`` spec, rules in native notation.

The writer is hand-rolled rather than ``yaml.dump`` so that the bytes are
stable, the layout reads like a hand-written spec (one term per line as a
flow mapping), and nothing is emitted that fdd's loader reads differently
(strings that could be taken for numbers, booleans or nulls are quoted).
Rules are rewritten in MATLAB's native notation (the thesis' ``N[`` form
when the rules carry numbers); a system whose rules use hedges native
notation cannot express (``very``, ``somewhat``) keeps readable rules.
"""
from __future__ import annotations

from typing import Any

from ..errors import SpecError
from ..rules.format import format_rules
from ..rules.parse import parse_rules
from ..rules.resolve import resolve_rules, var_infos
from .base import validate
from .emit import flow, quoted, short, word
from .fuzzy import FuzzySpec, System, Variable
from .loader import SourceMap

_str = word


def _num(v: float) -> str:
    if v in (float("inf"), float("-inf")):  # YAML's infinities (fuzzylite terms may have them)
        return ".inf" if v > 0 else "-.inf"
    return short(v)


def _nums(vs) -> str:
    return flow(vs, short)


def system_rules_text(system: System) -> tuple[str, list[str]]:
    """A system's rules re-written: (notation written, rule lines).

    Raises
    ------
    SpecError
        When the rules do not parse or resolve.
    """
    rules, issues = parse_rules(system.rules, None, system.notation, len(system.inputs), len(system.outputs))
    resolved, more = resolve_rules(rules, var_infos(system.inputs), var_infos(system.outputs))
    if issues or more:
        raise SpecError(issues + more)
    numbered = any(r.number is not None for r in resolved)
    try:
        return "native", format_rules(resolved, "native", len(system.inputs), len(system.outputs), numbered)
    except SpecError:
        return "readable", format_rules(resolved, "readable", len(system.inputs), len(system.outputs))


def _variable(var: Variable, pad: str, fl: bool = False) -> list[str]:
    lines = [f"{pad}- name: {_str(var.name)}", f"{pad}  range: {_nums(var.range)}"]
    if var.description is not None:
        lines.append(f"{pad}  description: {_str(var.description)}")
    if var.unit is not None:
        lines.append(f"{pad}  unit: {_str(var.unit)}")
    if fl:
        for key, default in (("enabled", True), ("lock_range", False), ("lock_previous", False)):
            if getattr(var, key) != default:
                lines.append(f"{pad}  {key.replace('_', '-')}: {str(getattr(var, key)).lower()}")
        for key in ("aggregation", "defuzzification", "resolution", "weighted", "default"):
            value = getattr(var, key)
            if value is not None:
                lines.append(f"{pad}  {key}: {_num(value) if key == 'default' else value}")
    lines.append(f"{pad}  terms:" if var.terms else f"{pad}  terms: []")
    for t in var.terms:
        extra = f", height: {_num(t.height)}" if t.height != 1.0 else ""
        if t.mf == "function":
            lines.append(f"{pad}    - {{name: {_str(t.name)}, mf: function, expression: {quoted(t.expression)}}}")
        else:
            lines.append(f"{pad}    - {{name: {_str(t.name)}, mf: {t.mf}, params: {_nums(t.params)}{extra}}}")
    return lines


def _system(name: str, system: System) -> list[str]:
    """One system's lines; a ``semantics: fuzzylite`` system has every setting written and its rules
    as their fuzzylite text, in blocks."""
    p, fl = "    ", system.semantics == "fuzzylite"
    lines = [f"  {_str(name)}:"]
    if fl:
        lines.append(f"{p}semantics: fuzzylite")
    else:
        notation, rules = system_rules_text(system)
        lines += [f"{p}type: {system.type}", f"{p}and: {system.and_method}", f"{p}or: {system.or_method}",
                  f"{p}implication: {system.implication}", f"{p}aggregation: {system.aggregation}",
                  f"{p}defuzzification: {system.defuzzification}", f"{p}resolution: {system.resolution}"]
        if system.notation != "auto":
            lines.append(f"{p}notation: {notation}")
    if system.description is not None:
        lines.append(f"{p}description: {_str(system.description)}")
    for key, variables in (("inputs", system.inputs), ("outputs", system.outputs)):
        lines.append(f"{p}{key}:")
        for var in variables:
            lines += _variable(var, p + "  ", fl)
    if fl:
        lines.append(f"{p}blocks:")
        for block, _ in system.fl_blocks():
            lines.append(f"{p}  - name: {_str(block.name)}")
            if block.description is not None:
                lines.append(f"{p}    description: {_str(block.description)}")
            if not block.enabled:
                lines.append(f"{p}    enabled: false")
            lines += [f"{p}    and: {block.and_method}", f"{p}    or: {block.or_method}",
                      f"{p}    implication: {block.implication}", f"{p}    activation: {_str(block.activation)}",
                      f"{p}    rules:" if block.rules else f"{p}    rules: []"]
            lines += [f"{p}      - {quoted(r)}" for r in block.rules]
    else:
        lines.append(f"{p}rules:")
        lines += [f"{p}  - {quoted(r)}" for r in rules]
        if system.missing_rules:
            lines.append(f"{p}missing_rules: [{', '.join(str(n) for n in system.missing_rules)}]")
    if system.notes is not None:
        lines.append(f"{p}notes: {_str(system.notes)}")
    return lines


def dump_fuzzy(spec: FuzzySpec | dict[str, Any], systems: list[str] | None = None) -> str:
    """The YAML text of a fuzzy spec (a model, or a plain tree to validate first).

    Parameters
    ----------
    spec : FuzzySpec or dict
        The spec.
    systems : list of str, optional
        Write only these systems (default: all, in order).

    Raises
    ------
    SpecError
        When a tree does not validate or a system's rules do not check.
    """
    if not isinstance(spec, FuzzySpec):
        spec = validate(FuzzySpec, spec, SourceMap("<spec>"))
    lines = ["fdd: 1", "kind: fuzzy"]
    for key in ("name", "description", "source"):
        value = getattr(spec, key)
        if value is not None:
            lines.append(f"{key}: {_str(value)}")
    lines.append("systems:")
    for name, system in spec.systems.items():
        if systems is None or name in systems:
            lines += _system(name, system)
    return "\n".join(lines) + "\n"
