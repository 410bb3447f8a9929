"""Expression syntax: tokenizer and recursive-descent parser (stdlib only).

Grammar (precedence from low to high)::

    expr       := additive (CMP additive)?          CMP: < <= > >= == !=
    additive   := term (('+' | '-') term)*
    term       := unary (('*' | '/') unary)*
    unary      := ('-' | '+') unary | power
    power      := atom (('**' | '^') unary)?        right-associative; -x**2 is -(x**2)
    atom       := NUMBER | NAME | FUNC '(' expr (',' expr)* ')' | '(' expr ')'

Only declared names and the functions of :data:`~.functions.FUNCTIONS` are
accepted; there is no attribute access, indexing, string, keyword or call of
anything else. Two bounds keep every later tree walk (the interpreter, the
code generator, the symbolic derivatives, Python's own compiler) within the
stack: nesting (parentheses, calls, unary operators and powers) at most
:data:`MAX_DEPTH`, and the height of the tree, which also counts each operator
of a chain such as ``a/b/c/...``, at most :data:`MAX_HEIGHT`. Every error
carries the 0-based offset of the offending character.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from .functions import FUNCTIONS
from .nodes import Binary, Call, ExprError, Name, Node, Num, Unary, children, names

#: nesting bound (parentheses, calls, unary operators and powers all count)
MAX_DEPTH = 64
#: height bound of a tree: every operator of a chain counts (``a+b+c`` has height 3)
MAX_HEIGHT = 200
#: length bound of one expression, in characters
MAX_LENGTH = 20000

_CMP = ("<=", ">=", "==", "!=", "<", ">")


# ---------------------------------------------------------------- tokenizer
@dataclass(frozen=True)
class Token:
    kind: str  # num name op ( ) , end
    text: str
    pos: int


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into tokens; an unknown character is an :class:`ExprError`."""
    if len(text) > MAX_LENGTH:
        raise ExprError("E605", f"expression is too long: expected at most {MAX_LENGTH} characters, "
                                f"but found {len(text)}", 0)
    out: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in " \t\r\n":
            i += 1
            continue
        if c.isdigit() or (c == "." and i + 1 < n and text[i + 1].isdigit()):
            j = i
            while j < n and text[j].isdigit():
                j += 1
            if j < n and text[j] == ".":
                j += 1
                while j < n and text[j].isdigit():
                    j += 1
            if j < n and text[j] in "eE":
                k = j + 1
                if k < n and text[k] in "+-":
                    k += 1
                if k < n and text[k].isdigit():
                    while k < n and text[k].isdigit():
                        k += 1
                    j = k
                else:
                    raise ExprError("E601", f"malformed number '{text[i:k]}': expected digits after the exponent", i)
            if j < n and (text[j].isalpha() or text[j] == "_"):
                raise ExprError("E601", f"malformed number '{text[i:j + 1]}'", i)
            out.append(Token("num", text[i:j], i))
            i = j
            continue
        if c.isalpha() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            out.append(Token("name", text[i:j], i))
            i = j
            continue
        two = text[i:i + 2]
        if two in ("**", "<=", ">=", "==", "!="):
            out.append(Token("op", two, i))
            i += 2
            continue
        if c in "+-*/^<>":
            out.append(Token("op", "**" if c == "^" else c, i))
            i += 1
            continue
        if c in "(),":
            out.append(Token(c, c, i))
            i += 1
            continue
        if c == ".":
            raise ExprError("E604", "attribute access is not allowed in an expression", i)
        if c == "[":
            raise ExprError("E604", "indexing is not allowed in an expression", i)
        if c in "'\"":
            raise ExprError("E604", "strings are not allowed in an expression", i)
        if c == "=":
            raise ExprError("E601", "unexpected '='; use '==' to compare", i)
        raise ExprError("E601", f"unexpected character '{c}'", i)
    out.append(Token("end", "", n))
    return out


# ---------------------------------------------------------------- parser
class _Parser:
    def __init__(self, text: str):
        self.toks = tokenize(text)
        self.i = 0
        self.depth = 0
        self.height: dict[int, int] = {}  # id(node) -> height of its subtree

    def made(self, node: Node) -> Node:
        """Record the height of a new node; a tree over :data:`MAX_HEIGHT` is an E605 error."""
        h = 1 + max((self.height.get(id(c), 1) for c in children(node)), default=0)
        if h > MAX_HEIGHT:
            raise ExprError("E605", f"expression is too deep: expected a tree of at most {MAX_HEIGHT} levels "
                                    "(each operator of a chain counts); split it into definitions", node.pos)
        self.height[id(node)] = h
        return node

    def peek(self) -> Token:
        return self.toks[self.i]

    def take(self) -> Token:
        t = self.toks[self.i]
        self.i += 1
        return t

    def _enter(self, pos: int) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExprError("E605", f"expression is nested too deeply: expected at most {MAX_DEPTH} levels", pos)

    def parse(self) -> Node:
        node = self.expr()
        t = self.peek()
        if t.kind != "end":
            raise ExprError("E601", f"unexpected {_describe(t)} after a complete expression", t.pos)
        return node

    def expr(self) -> Node:
        left = self.additive()
        t = self.peek()
        if t.kind == "op" and t.text in _CMP:
            self.take()
            right = self.additive()
            nt = self.peek()
            if nt.kind == "op" and nt.text in _CMP:
                raise ExprError("E601", "chained comparisons are not allowed; combine them with where()", nt.pos)
            return self.made(Binary(t.text, left, right, t.pos))
        return left

    def additive(self) -> Node:
        node = self.term()
        while (t := self.peek()).kind == "op" and t.text in "+-" and len(t.text) == 1:
            self.take()
            node = self.made(Binary(t.text, node, self.term(), t.pos))
        return node

    def term(self) -> Node:
        node = self.unary()
        while (t := self.peek()).kind == "op" and t.text in ("*", "/"):
            self.take()
            node = self.made(Binary(t.text, node, self.unary(), t.pos))
        return node

    def unary(self) -> Node:
        t = self.peek()
        if t.kind == "op" and t.text in ("-", "+"):
            self.take()
            self._enter(t.pos)
            node = self.made(Unary(t.text, self.unary(), t.pos))
            self.depth -= 1
            return node
        return self.power()

    def power(self) -> Node:
        base = self.atom()
        t = self.peek()
        if t.kind == "op" and t.text == "**":
            self.take()
            self._enter(t.pos)
            node = self.made(Binary("**", base, self.unary(), t.pos))
            self.depth -= 1
            return node
        return base

    def atom(self) -> Node:
        t = self.take()
        if t.kind == "num":
            return Num(float(t.text), t.pos)
        if t.kind == "name":
            if self.peek().kind == "(":
                return self.call(t)
            return Name(t.text, t.pos)
        if t.kind == "(":
            self._enter(t.pos)
            node = self.expr()
            close = self.take()
            if close.kind != ")":
                raise ExprError("E601", f"expected ')', but found {_describe(close)}", close.pos)
            self.depth -= 1
            return node
        raise ExprError("E601", f"expected a number, a name or '(', but found {_describe(t)}", t.pos)

    def call(self, name: Token) -> Node:
        from ..errors import did_you_mean

        if name.text not in FUNCTIONS:
            hint = did_you_mean(name.text, FUNCTIONS)
            raise ExprError("E603", f"unknown function '{name.text}'{hint}; expected one of "
                                    f"{', '.join(FUNCTIONS)}", name.pos)
        self.take()  # (
        self._enter(name.pos)
        args = [self.expr()]
        while self.peek().kind == ",":
            self.take()
            args.append(self.expr())
        close = self.take()
        if close.kind != ")":
            raise ExprError("E601", f"expected ',' or ')', but found {_describe(close)}", close.pos)
        self.depth -= 1
        lo, hi = FUNCTIONS[name.text].min_args, FUNCTIONS[name.text].max_args
        if len(args) < lo or (hi is not None and len(args) > hi):
            want = f"{lo}" if lo == hi else (f"at least {lo}" if hi is None else f"{lo} to {hi}")
            raise ExprError("E603", f"function '{name.text}' takes {want} argument{'s' if want != '1' else ''}, "
                                    f"but found {len(args)}", name.pos)
        return self.made(Call(name.text, tuple(args), name.pos))


def _describe(t: Token) -> str:
    return "the end of the expression" if t.kind == "end" else f"'{t.text}'"


def parse(text: str) -> Node:
    """Parse ``text`` into a tree; raise :class:`ExprError` with an offset."""
    return _Parser(text).parse()


def check_names(node: Node, declared: Mapping[str, object] | Sequence[str]) -> list[ExprError]:
    """An E602 error for every name of ``node`` not in ``declared``."""
    from ..errors import did_you_mean

    errs = []
    for n in names(node):
        if n.id not in declared:
            hint = did_you_mean(n.id, declared)
            errs.append(ExprError("E602", f"undeclared name '{n.id}'{hint}", n.pos))
    return errs


