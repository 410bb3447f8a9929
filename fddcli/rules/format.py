"""Formatters of resolved rules in every notation (stdlib only).

The inverse of :mod:`fddcli.rules.parse`: for a resolved rule ``r`` of a
system, ``resolve(parse(format(r)))`` equals ``r`` in each notation that can
express it.  MATLAB's rule list (native, Appendix A, ``.fis``) has no hedges
but NOT; a rule that needs one is an E312 issue rather than a silent change.
"""
from __future__ import annotations

from typing import Sequence

from ..errors import Issue, SpecError
from .ast import Proposition, Rule


def format_number(v: float) -> str:
    """Shortest text that reads back as the same float; whole numbers without '.0'."""
    v = float(v)
    if v in (float("inf"), float("-inf")):
        return "inf" if v > 0 else "-inf"
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def _conn_code(rule: Rule) -> str:
    return "1" if rule.connection == "and" else "2"


def _native_index(prop: Proposition, rule: Rule, notation: str) -> int:
    if prop.hedges not in ((), ("not",)):
        others = [h for h in prop.hedges if h != "not"]
        hedge = others[0] if others else "not not"
        raise SpecError(Issue("E312", f"this rule uses the hedge '{hedge}', which {notation} notation cannot "
                                      "express (it has only NOT, as a negative index); use readable notation",
                              prop.span or rule.span))
    if prop.term.index is None or prop.variable.index is None:
        raise ValueError("format_native needs resolved rules (every Ref with an index)")
    return -prop.term.index if prop.hedges else prop.term.index


def _row(props: Sequence[Proposition], n: int, rule: Rule, notation: str) -> list[int]:
    row = [0] * n
    for p in props:
        row[p.variable.index - 1] = _native_index(p, rule, notation)
    return row


def format_native(rule: Rule, n_inputs: int, n_outputs: int, number: int | None = None) -> str:
    """MATLAB rule-list text, ``1 3 0 -2, 1 3 (1) : 1``.

    Parameters
    ----------
    rule : Rule
        A resolved rule.
    n_inputs, n_outputs : int
        The system's numbers of inputs and outputs.
    number : int, optional
        Write the thesis' numbered form ``12[1 3 0 -2, 1 3 (1) : 1``.

    Raises
    ------
    SpecError
        E312 when a proposition carries a hedge other than NOT.
    """
    ante = " ".join(str(v) for v in _row(rule.antecedent, n_inputs, rule, "native"))
    cons = " ".join(str(v) for v in _row(rule.consequent, n_outputs, rule, "native"))
    head = f"{number}[" if number is not None else ""
    return f"{head}{ante}, {cons} ({format_number(rule.weight)}) : {_conn_code(rule)}"


def format_appendix_a(rule: Rule, n_inputs: int, n_outputs: int, number: int | None = None) -> str:
    """The thesis' Appendix A form, ``16[0000000000000001,2(1):1``.

    Raises
    ------
    SpecError
        E312 when an antecedent proposition is not "input is term 1"
        (the bit string can only enable term 1 of an input).
    """
    bits = ["0"] * n_inputs
    for p in rule.antecedent:
        if p.hedges or p.term.index != 1:
            raise SpecError(Issue("E312", "this rule cannot be written in appendix_a notation: a bit can only "
                                          f"say 'input is term 1', but the rule says '{_readable_prop(p)}'",
                                  p.span or rule.span))
        bits[p.variable.index - 1] = "1"
    cons = " ".join(str(v) for v in _row(rule.consequent, n_outputs, rule, "appendix_a"))
    head = f"{number}[" if number is not None else ""
    return f"{head}{''.join(bits)},{cons}({format_number(rule.weight)}):{_conn_code(rule)}"


def _readable_prop(p: Proposition) -> str:
    hedges = "".join(h + " " for h in p.hedges)
    return f"{p.variable} is {hedges}{p.term}"


def format_readable(rule: Rule) -> str:
    """fuzzylite (FLL) rule text, ``if a is b and c is not d then e is f with 0.5``.

    Hedges are written after ``is``, as fuzzylite writes them; the weight
    only when it is not 1.  A rule with one antecedent proposition has no
    connection to write, so it reads back with ``and``.
    """
    if any(p.variable.name is None or p.term.name is None for p in rule.antecedent + rule.consequent):
        raise ValueError("format_readable needs resolved rules (every Ref with a name)")
    conn = f" {rule.connection} "
    text = "if " + conn.join(_readable_prop(p) for p in rule.antecedent)
    text += " then " + " and ".join(_readable_prop(p) for p in rule.consequent)
    if rule.weight != 1.0:
        text += f" with {format_number(rule.weight)}"
    return text


def format_rules(rules: Sequence[Rule], notation: str, n_inputs: int, n_outputs: int,
                 numbered: bool = False) -> list[str]:
    """Every rule as text in ``notation`` (native, appendix_a or readable).

    With ``numbered``, native and Appendix A rules carry the thesis' ``N[``
    prefix (the rule's own number, else its position).  All E312 issues are
    collected and raised together as one :class:`SpecError`.
    """
    out: list[str] = []
    issues: list[Issue] = []
    for k, rule in enumerate(rules, start=1):
        number = (rule.number or k) if numbered else None
        try:
            if notation == "native":
                out.append(format_native(rule, n_inputs, n_outputs, number))
            elif notation == "appendix_a":
                out.append(format_appendix_a(rule, n_inputs, n_outputs, number))
            elif notation == "readable":
                out.append(format_readable(rule))
            else:
                raise ValueError(f"unknown notation '{notation}'")
        except SpecError as exc:
            issues.extend(exc.issues)
    if issues:
        raise SpecError(issues)
    return out
