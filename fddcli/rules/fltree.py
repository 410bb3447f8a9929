"""fuzzylite's rule language as a tree (stdlib only).

``if A is very a and (B is b or C is any) then Y is y and Z is not z with 0.5``

fuzzylite reads an antecedent as an infix expression whose operands are
propositions: ``and`` binds tighter than ``or``, both associate to the left,
parentheses group (``fuzzylite.rule.Antecedent.load``).  A proposition's
variable may be an input or an output variable (an output proposition reads
that output's aggregated degree for the term: chained rule blocks).  The
hedges are fuzzylite's (``not very somewhat seldom extremely any``); a
proposition whose last hedge is ``any`` has no term.  The consequent is a
list of ``output is hedges term`` joined by ``and``.

Used by engines with ``semantics: fuzzylite``; the MATLAB-semantics rule
notations are :mod:`fddcli.rules.parse`'s.  Issue code E320.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Callable, Union

from ..errors import Issue, Span

FL_HEDGES = ("not", "very", "somewhat", "seldom", "extremely", "any")
_TOKEN = re.compile(r"\(|\)|[^\s()]+")


@dataclass(frozen=True)
class FlProp:
    """``variable is hedges term`` (``term`` is None after ``any``)."""

    variable: str
    hedges: tuple[str, ...]
    term: str | None
    span: Span | None = field(default=None, compare=False)


#: the deepest nesting of parentheses an antecedent may have (a deeper one is issue E320); the
#: tree of a legal antecedent is never deeper than about twice this, so walking it recursively
#: is safe, while a chain of ``and`` (or ``or``) of any length is one node
MAX_NESTING = 64


@dataclass(frozen=True)
class FlOp:
    """``a and b and ...`` or ``a or b or ...``: ``op`` over two or more ``operands``, folded from
    the left as fuzzylite reads them (``(a and b) and c``); an operand is never an ``op`` node
    itself except where parentheses put it on the right (``a and (b and c)``)."""

    op: str
    operands: tuple["FlNode", ...]


FlNode = Union[FlProp, FlOp]


@dataclass(frozen=True)
class FlRule:
    """One fuzzylite rule."""

    antecedent: FlNode
    consequent: tuple[FlProp, ...]
    weight: float = 1.0
    span: Span | None = field(default=None, compare=False)


class _Fail(Exception):
    def __init__(self, message: str, col: int):
        self.message, self.col = message, col


def props(node: FlNode):
    """The propositions of an antecedent, left to right."""
    if isinstance(node, FlProp):
        yield node
    else:
        for x in node.operands:
            yield from props(x)


def _proposition(tokens, i: int, end_col: int, span_at) -> tuple[FlProp, int]:
    """``variable is hedges term`` from ``tokens[i]``; the proposition and the index after it."""
    if i >= len(tokens):
        raise _Fail("expected a variable", end_col)
    var, vcol = tokens[i]
    if var in ("(", ")", "and", "or", "is"):
        raise _Fail(f"expected a variable, but found '{var}'", vcol)
    if i + 1 >= len(tokens) or tokens[i + 1][0] != "is":
        col = tokens[i + 1][1] if i + 1 < len(tokens) else end_col
        raise _Fail(f"expected 'is' after '{var}'", col)
    j = i + 2
    hedges: list[str] = []
    while j < len(tokens) and tokens[j][0] in FL_HEDGES:
        hedges.append(tokens[j][0])
        j += 1
        if hedges[-1] == "any":
            return FlProp(var, tuple(hedges), None, span_at(vcol)), j
    if j >= len(tokens) or tokens[j][0] in ("(", ")", "and", "or"):
        col = tokens[j][1] if j < len(tokens) else end_col
        raise _Fail(f"expected a hedge or a term of '{var}'", col)
    return FlProp(var, tuple(hedges), tokens[j][0], span_at(vcol)), j + 1


class _Antecedent:
    """fuzzylite's infix antecedent by recursive descent: ``or`` over ``and`` over atoms."""

    def __init__(self, tokens, end: int, span_at):
        self.tokens, self.end, self.span_at, self.pos = tokens, end, span_at, 0

    def peek(self):
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def atom(self, depth: int) -> FlNode:
        t = self.peek()
        if t is not None and t[0] == "(":
            if depth == MAX_NESTING:
                raise _Fail(f"parentheses are nested too deeply: expected at most {MAX_NESTING} levels", t[1])
            self.pos += 1
            node = self.disjunction(depth + 1)
            t = self.peek()
            if t is None or t[0] != ")":
                raise _Fail("expected ')'", t[1] if t else self.end)
            self.pos += 1
            return node
        node, self.pos = _proposition(self.tokens, self.pos, self.end, self.span_at)
        return node

    def chain(self, op: str, operand, depth: int) -> FlNode:
        nodes = [operand(depth)]
        while self.peek() is not None and self.peek()[0] == op:
            self.pos += 1
            nodes.append(operand(depth))
        if len(nodes) == 1:
            return nodes[0]
        if isinstance(nodes[0], FlOp) and nodes[0].op == op:  # (a and b) and c is a and b and c
            nodes[:1] = nodes[0].operands
        return FlOp(op, tuple(nodes))

    def conjunction(self, depth: int) -> FlNode:
        return self.chain("and", self.atom, depth)

    def disjunction(self, depth: int) -> FlNode:
        return self.chain("or", self.conjunction, depth)

    def parse(self) -> FlNode:
        antecedent = self.disjunction(0)
        if self.peek() is not None:
            raise _Fail(f"expected 'and', 'or' or 'then', but found '{self.peek()[0]}'", self.peek()[1])
        return antecedent


def _weight(rest, end: int):
    """The consequent's tokens without ``with W``, and the weight ``W`` (1 without it)."""
    words = [t for t, _ in rest]
    if "with" not in words:
        return rest, 1.0
    w = words.index("with")
    tail = rest[w + 1:]
    if len(tail) != 1:
        col = tail[1][1] if len(tail) > 1 else end
        raise _Fail("expected one number after 'with'", col)
    try:
        weight = float(tail[0][0])
    except ValueError:
        raise _Fail(f"expected a number after 'with', but found '{tail[0][0]}'", tail[0][1]) from None
    return rest[:w], weight


def _consequent(rest, end: int, span_at) -> tuple[FlProp, ...]:
    """``output is hedges term and ...``: each conclusion needs a term."""
    conclusions = []
    i = 0
    while True:
        p, i = _proposition(rest, i, end, span_at)
        if p.term is None:
            raise _Fail("a consequent needs a term, not 'any'", rest[i - 1][1])
        conclusions.append(p)
        if i >= len(rest):
            return tuple(conclusions)
        if rest[i][0] != "and":
            raise _Fail(f"expected 'and' or 'with', but found '{rest[i][0]}'", rest[i][1])
        i += 1


def parse_fl_rule(text: str, span_at: Callable[[int], Span]) -> FlRule:
    """Parse one rule; ``span_at(col)`` maps a 0-based column of ``text`` to a file position.

    Raises
    ------
    ValueError
        As ``_Fail`` wrapped in an :class:`Issue` by :func:`parse_fl_rules`.
    """
    body = text.split("#", 1)[0]
    toks = [(m.group(0), m.start()) for m in _TOKEN.finditer(body)]
    if not toks or toks[0][0] != "if":
        raise _Fail(f"expected a rule 'if ... then ...', but found '{body.strip()}'", toks[0][1] if toks else 0)
    try:
        then = next(i for i, t in enumerate(toks) if t[0] == "then")
    except StopIteration:
        raise _Fail("expected 'then' after the antecedent", len(body.rstrip())) from None
    ant = toks[1:then]
    rest, weight = _weight(toks[then + 1:], len(body.rstrip()))
    if not ant:
        raise _Fail("expected an antecedent after 'if'", toks[0][1] + 2)
    if not rest:
        raise _Fail("expected a consequent after 'then'", toks[then][1] + 4)
    antecedent = _Antecedent(ant, toks[then][1], span_at).parse()
    conclusions = _consequent(rest, len(body.rstrip()), span_at)
    return FlRule(antecedent, conclusions, weight, span_at(toks[0][1]))


def parse_fl_rules(texts: list[str], span_at: Callable[[int, int], Span]) -> tuple[list[FlRule], list[Issue]]:
    """Parse rule texts; ``span_at(item, col)`` maps a position to the file. Collects every issue."""
    rules, issues = [], []
    for k, text in enumerate(texts):
        try:
            rules.append(parse_fl_rule(text, lambda col, k=k: span_at(k, col)))
        except _Fail as exc:
            issues.append(Issue("E320", exc.message, span_at(k, exc.col)))
    return rules, issues


def format_fl_node(node: FlNode, parent: str | None = None) -> str:
    """fuzzylite text of an antecedent (parentheses only where ``or`` sits under ``and``, and
    around an operand after the first with the node's own operator: left associativity)."""
    if isinstance(node, FlProp):
        return " ".join([node.variable, "is", *node.hedges] + ([node.term] if node.term is not None else []))
    first, *rest = node.operands
    parts = [format_fl_node(first, node.op)]
    for x in rest:
        text = format_fl_node(x, node.op)
        parts.append(f"({text})" if isinstance(x, FlOp) and x.op == node.op else text)
    text = f" {node.op} ".join(parts)
    return f"({text})" if (parent == "and" and node.op == "or") else text


