"""Parsers of every rule notation into the one AST (stdlib only).

Notations (see fdd-rules(7)):

``native``
    MATLAB's rule list, ``1 3 0 -2, 1 3 (1) : 1``: one index per input
    (0 = don't care, negative = NOT), a comma, one index per output
    (0 = output unused), the weight in parentheses, a colon and the
    connection (1 = AND, 2 = OR).  The thesis prints a rule number and a
    bracket before it, ``12[1 2 1 3, 2 2 (1) : 1``, and its OCR'd appendix
    runs single-digit indices together, ``2[1122, 15 (1):1``: a lone digit
    group whose length equals the number of variables is read as one digit
    per variable.  That reading is only unambiguous while every variable has
    at most 9 terms; write spaces between indices otherwise.
``appendix_a``
    The thesis' Appendix A super-event form, ``16[0000000000000001000,2(1):1``:
    a bit string over the inputs (1 = "super event k is term 1", 0 = don't
    care; spaces and tabs inside it are ignored), then the output indices,
    weight and connection as in the native notation.
``readable``
    fuzzylite's FLL rule text, ``if r1 is zero and not r2 is big then f is
    big with 0.5``, with the hedges ``not``, ``very`` and ``somewhat``
    written after ``is`` (``r2 is not very big``) or ``not`` before the
    proposition.  One rule uses one connection; parentheses and mixed
    ``and``/``or`` are rejected because MATLAB rule lists cannot express them.

Several native rules may share a line (as pasted from the thesis appendix):
a rule ends at its ``: <connection>``.  Readable rules take one line each.
With ``notation='auto'`` each rule's notation is detected: a line starting
with ``if`` is readable; otherwise the rule is native unless its antecedent
is a 0/1 bit string that only reads as Appendix A.

Issue codes: E301 bad character, E302 native syntax, E303 input arity,
E304 output arity, E305 weight out of [0, 1], E306 connection not 1 or 2,
E307 readable syntax, E308 mixed and/or, E309 parentheses, E310 bit string
with a digit other than 0/1, E311 rule not in the declared notation,
E313 an index that is not an integer.
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

from ..errors import Issue, Span
from .ast import HEDGES, Proposition, Ref, Rule
from .lexer import NUM, PUNCT, WORD, Token, tokenize_line

#: (item, line, col), all 0-based, -> the span of that character in the spec file
SpanOf = Callable[[int, int, int], Span]
NOTATIONS = ("auto", "native", "appendix_a", "readable")
KEYWORDS = ("if", "then", "is", "and", "or", "with")
_STOP = ("and", "or", "then", "with")


class _Fail(Exception):
    """Internal: one rule failed with these issues (caught per rule)."""

    def __init__(self, issues: list[Issue]):
        super().__init__(issues)
        self.issues = issues


def parse_rules(source: str | Sequence[str], span_of: SpanOf | None = None, notation: str = "auto",
                n_inputs: int | None = None, n_outputs: int | None = None) -> tuple[list[Rule], list[Issue]]:
    """Parse a rule base in any notation, collecting every issue.

    Parameters
    ----------
    source : str or sequence of str
        The ``rules`` of a system: one block of text, or a list of strings
        (each one rule, one line, or several native rules).
    span_of : callable, optional
        ``span_of(item, line, col)`` -> :class:`~fddcli.errors.Span` of a
        character (all 0-based: list item, line within it, column); for a
        block, ``item`` is 0.  Default: ``<rules>:line:col``.
    notation : {'auto', 'native', 'appendix_a', 'readable'}
        The declared notation; ``auto`` detects it per rule.
    n_inputs, n_outputs : int, optional
        Numbers of input and output variables: the arity of native and
        Appendix A rules.  ``None`` accepts whatever count is written.

    Returns
    -------
    rules, issues
        The rules that parsed (in source order) and the issues of those that
        did not; a caller raises ``SpecError(issues)`` when there are any.
    """
    if notation not in NOTATIONS:
        raise ValueError(f"unknown notation '{notation}'")
    span_of = span_of or (lambda item, line, col: Span("<rules>", item + line + 1, col + 1))
    items = [source] if isinstance(source, str) else list(source)
    rules: list[Rule] = []
    issues: list[Issue] = []
    for item, text in enumerate(items):
        where = _Where(span_of, item)
        for line_no, line in enumerate(text.splitlines() or [""]):
            tokens, bad = tokenize_line(line, line_no)
            if bad is not None:
                issues.append(Issue("E301", f"unexpected character '{line[bad]}' in a rule", where(line_no, bad)))
                continue
            if not tokens:
                continue
            try:
                if tokens[0].kind == WORD and tokens[0].text.lower() == "if":
                    if notation in ("native", "appendix_a"):
                        raise _Fail([Issue("E311", f"this rule is in readable notation, but the system declares "
                                                   f"'notation: {notation}'; set 'notation: auto' to mix notations",
                                           where.tok(tokens[0]))])
                    rules.append(_parse_readable(tokens, where))
                    continue
                if notation == "readable":
                    raise _Fail([Issue("E311", "expected a readable rule starting with 'if' (the system declares "
                                               f"'notation: readable'), but found {tokens[0].describe()}",
                                       where.tok(tokens[0]))])
            except _Fail as fail:
                issues.extend(fail.issues)
                continue
            for chunk in _split_native(tokens):
                try:
                    rules.append(_parse_native(chunk, where, notation, n_inputs, n_outputs))
                except _Fail as fail:
                    issues.extend(fail.issues)
    return rules, issues


class _Where:
    """Maps token positions of one list item to spans."""

    def __init__(self, span_of: SpanOf, item: int):
        self.span_of, self.item = span_of, item

    def __call__(self, line: int, col: int) -> Span:
        return self.span_of(self.item, line, col)

    def tok(self, token: Token, offset: int = 0) -> Span:
        return self.span_of(self.item, token.line, token.col + offset)


def _split_native(tokens: list[Token]) -> list[list[Token]]:
    """Cut a line after each ``: <connection>``; the rest is one more chunk."""
    chunks, start = [], 0
    for i in range(1, len(tokens)):
        if tokens[i - 1].text == ":" and tokens[i].kind == NUM:
            chunks.append(tokens[start:i + 1])
            start = i + 1
    return chunks + [tokens[start:]] if start < len(tokens) else chunks


def _fail(code: str, message: str, span: Span) -> _Fail:
    return _Fail([Issue(code, message, span)])


def _found(tokens: list[Token], i: int) -> str:
    return tokens[i].describe() if i < len(tokens) else "the end of the rule"


def _parse_native(tokens: list[Token], where: _Where, notation: str,
                  n_in: int | None, n_out: int | None) -> Rule:
    """One native or Appendix A rule from its tokens."""
    end_span = where.tok(tokens[-1], len(tokens[-1].text))

    def at(i: int) -> Span:
        return where.tok(tokens[i]) if i < len(tokens) else end_span

    def expect(i: int, text: str | None, what: str) -> None:
        """E302 unless token ``i`` is ``text`` (``None``: a number)."""
        if i >= len(tokens) or (tokens[i].kind != NUM if text is None else tokens[i].text != text):
            raise _fail("E302", f"expected {what}, but found {_found(tokens, i)}", at(i))

    i, number = 0, None
    if len(tokens) >= 2 and tokens[0].kind == NUM and tokens[1].text == "[":
        if not tokens[0].is_unsigned_digits or int(tokens[0].text) < 1:
            raise _fail("E302", f"expected a positive whole rule number before '[', but found "
                                f"{tokens[0].describe()}", at(0))
        number, i = int(tokens[0].text), 2
    ante: list[Token] = []
    while i < len(tokens) and tokens[i].kind == NUM:
        ante.append(tokens[i])
        i += 1
    expect(i, ",", "a term index or ','" if ante else "a term index")
    comma = i
    i += 1
    cons: list[Token] = []
    while i < len(tokens) and tokens[i].kind == NUM:
        cons.append(tokens[i])
        i += 1
    if not cons:
        raise _fail("E302", f"expected the output indices after ',', but found {_found(tokens, i)}", at(i))
    expect(i, "(", "'(' and the rule weight after the output indices")
    expect(i + 1, None, "the rule weight after '('")
    wtok = tokens[i + 1]
    expect(i + 2, ")", "')' after the rule weight")
    i += 3
    expect(i, ":", "':' and the connection (1 = and, 2 = or)")
    if i + 1 >= len(tokens):
        raise _fail("E302", "expected the connection (1 = and, 2 = or) after ':', but found the end of the rule",
                    end_span)
    ctok = tokens[i + 1]
    if i + 2 < len(tokens):
        raise _fail("E302", f"expected the end of the rule after the connection, but found "
                            f"{tokens[i + 2].describe()}", at(i + 2))
    issues: list[Issue] = []
    weight = _weight(wtok, where, issues)
    connection = None
    if ctok.text not in ("1", "2"):
        issues.append(Issue("E306", f"expected the connection 1 (and) or 2 (or), but found {ctok.describe()}",
                            where.tok(ctok)))
    else:
        connection = "and" if ctok.text == "1" else "or"
    comma_span = where.tok(tokens[comma])
    kind = "native"
    if notation == "appendix_a" or (notation == "auto" and _looks_like_bits(ante, n_in)):
        kind = "appendix_a"
        ante_idx = _bits(ante, n_in, where, comma_span, issues)
    else:
        ante_idx = _indices(ante, n_in, "input", "E303", where, comma_span, issues)
    cons_idx = _indices(cons, n_out, "output", "E304", where, comma_span, issues)
    if issues:
        raise _Fail(sorted(issues, key=lambda x: (x.span.line, x.span.col)))
    return Rule(
        antecedent=_props(ante_idx),
        consequent=_props(cons_idx),
        connection=connection,
        weight=weight,
        number=number,
        notation=kind,
        span=at(0),
    )


def _weight(tok: Token, where: _Where, issues: list[Issue]) -> float:
    w = float(tok.text)
    if not (math.isfinite(w) and 0.0 <= w <= 1.0):
        issues.append(Issue("E305", f"expected a rule weight from 0 to 1, but found {tok.describe()}",
                            where.tok(tok)))
        return 1.0
    return w


def _looks_like_bits(ante: list[Token], n_in: int | None) -> bool:
    """Auto detection: a 0/1 digit group (or groups) rather than one index per input.

    For a single 0/1 group of the right length both readings give the same
    rule, so the choice only decides the notation recorded for formatting.
    """
    if not ante or not all(t.is_unsigned_digits and set(t.text) <= {"0", "1"} for t in ante):
        return False
    if not any(len(t.text) > 1 for t in ante):
        return False
    return n_in is None or len(ante) != n_in


def _bits(ante: list[Token], n_in: int | None, where: _Where, comma: Span,
          issues: list[Issue]) -> list[tuple[int, Span]]:
    """Indices of an Appendix A bit string: 1 -> term 1, 0 -> don't care."""
    out: list[tuple[int, Span]] = []
    for tok in ante:
        for k, ch in enumerate(tok.text):
            if ch not in "01":
                issues.append(Issue("E310", f"expected only '0' and '1' in a super-event bit string, "
                                            f"but found '{ch}'", where.tok(tok, k)))
                return []
            out.append((int(ch), where.tok(tok, k)))
    if n_in is not None and len(out) != n_in:
        issues.append(Issue("E303", f"expected {n_in} super-event bit{'s' if n_in != 1 else ''} "
                                    f"(one per input), but found {len(out)}",
                            out[0][1] if out else comma))
        return []
    return out


def _indices(toks: list[Token], arity: int | None, what: str, code: str, where: _Where, comma: Span,
             issues: list[Issue]) -> list[tuple[int, Span]]:
    """Term indices of the input or output part of a native rule."""
    if arity is not None and len(toks) != arity:
        if len(toks) == 1 and toks[0].is_unsigned_digits and len(toks[0].text) == arity and arity > 1:
            return [(int(ch), where.tok(toks[0], k)) for k, ch in enumerate(toks[0].text)]
        plural = "indices" if arity != 1 else "index"
        found = f"{len(toks)}" if not (len(toks) == 1 and len(toks[0].text) > 1 and toks[0].is_unsigned_digits) \
            else f"{toks[0].describe()} ({len(toks[0].text)} digits)"
        issues.append(Issue(code, f"expected {arity} {what} {plural} (one per {what} variable), but found {found}",
                            where.tok(toks[0]) if toks else comma))
        return []
    out: list[tuple[int, Span]] = []
    for tok in toks:
        v = float(tok.text)
        if not (math.isfinite(v) and v == int(v)):
            issues.append(Issue("E313", f"expected a whole term index, but found {tok.describe()}", where.tok(tok)))
            continue
        out.append((int(v), where.tok(tok)))
    return out


def _props(indices: list[tuple[int, Span]]) -> tuple[Proposition, ...]:
    """Propositions of the non-zero indices; variable k is the k-th position."""
    return tuple(
        Proposition(Ref(index=k), Ref(index=abs(v)), ("not",) if v < 0 else (), span)
        for k, (v, span) in enumerate(indices, start=1) if v != 0
    )


# -- readable (FLL) -----------------------------------------------------------------


def _kw(tok: Token | None) -> str | None:
    return tok.text.lower() if tok is not None and tok.kind == WORD else None


def _parse_readable(tokens: list[Token], where: _Where) -> Rule:
    """One ``if ... then ... [with w]`` rule."""
    for tok in tokens:
        if tok.text in ("(", ")"):
            raise _fail("E309", "parentheses are not supported: MATLAB rule lists cannot express grouped "
                                "propositions; write one chain of 'and' or of 'or'", where.tok(tok))
        if tok.kind == PUNCT:
            raise _fail("E307", f"unexpected {tok.describe()} in a readable rule", where.tok(tok))
    end = where.tok(tokens[-1], len(tokens[-1].text))
    pos = [1]

    def peek() -> Token | None:
        return tokens[pos[0]] if pos[0] < len(tokens) else None

    def here() -> Span:
        return where.tok(peek()) if peek() is not None else end

    def expected(what: str) -> _Fail:
        """E307 at the current token: ``expected <what>, but found <it>``."""
        return _fail("E307", f"expected {what}, but found {_found(tokens, pos[0])}", here())

    def proposition() -> Proposition:
        start = peek()
        prefix: tuple[str, ...] = ()
        while _kw(peek()) == "not":
            prefix += ("not",)
            pos[0] += 1
        var = peek()
        if var is None or var.kind != WORD or _kw(var) in KEYWORDS:
            raise expected("a variable name")
        pos[0] += 1
        if _kw(peek()) != "is":
            raise expected(f"'is' after '{var.text}'")
        pos[0] += 1
        hedges = prefix
        while (_kw(peek()) in HEDGES and pos[0] + 1 < len(tokens) and tokens[pos[0] + 1].kind == WORD
               and _kw(tokens[pos[0] + 1]) not in _STOP):
            hedges += (_kw(peek()),)
            pos[0] += 1
        term = peek()
        if term is None or term.kind != WORD or _kw(term) in _STOP:
            raise expected(f"a term after '{var.text} is'")
        pos[0] += 1
        nxt = peek()
        if (nxt is not None and nxt.kind == WORD and _kw(nxt) not in KEYWORDS
                and not (pos[0] + 1 < len(tokens) and _kw(tokens[pos[0] + 1]) == "is")):
            raise _fail("E307", f"unknown hedge '{term.text}'; expected 'not', 'very' or 'somewhat'",
                        where.tok(term))
        return Proposition(Ref(name=var.text), Ref(name=term.text), hedges, where.tok(start))

    antecedent = [proposition()]
    connection = None
    while _kw(peek()) in ("and", "or"):
        conn = _kw(peek())
        if connection is not None and conn != connection:
            raise _fail("E308", "this rule mixes 'and' and 'or', which MATLAB rule lists cannot express; "
                                "split it into rules that each use one connection", here())
        connection = conn
        pos[0] += 1
        antecedent.append(proposition())
    if _kw(peek()) != "then":
        raise expected("'and', 'or' or 'then'")
    pos[0] += 1
    consequent = [proposition()]
    while _kw(peek()) in ("and", "or"):
        if _kw(peek()) == "or":
            raise _fail("E307", "the propositions after 'then' are joined with 'and', but found 'or'", here())
        pos[0] += 1
        consequent.append(proposition())
    weight = 1.0
    if _kw(peek()) == "with":
        pos[0] += 1
        wtok = peek()
        if wtok is None or wtok.kind != NUM:
            raise expected("a rule weight after 'with'")
        issues: list[Issue] = []
        weight = _weight(wtok, where, issues)
        if issues:
            raise _Fail(issues)
        pos[0] += 1
    if peek() is not None:
        raise expected("the end of the rule")
    return Rule(tuple(antecedent), tuple(consequent), connection or "and", weight,
                notation="readable", span=where.tok(tokens[0]))
