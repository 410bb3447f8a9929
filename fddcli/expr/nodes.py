"""Expression tree nodes, tree walks and the simplifying tree builders (stdlib only).

A tree is made of :class:`Num`, :class:`Name`, :class:`Unary`, :class:`Binary`
and :class:`Call` nodes; each carries the 0-based offset ``pos`` of its token
in the source text (0 for trees the program builds itself). :class:`Const` is
a hoisted parameter-only value made by the code generator, never parsed.

The builders (:func:`add`, :func:`mul`, ...) apply the light simplification
that keeps derived trees short (0 + a = a, 0·a = 0, 1·a = a); the symbolic
derivatives (:mod:`fddcli.estimate.symbolic`) and the derivative rules of the
function table (:mod:`.functions`) build their trees with them.
"""
from __future__ import annotations

from dataclasses import dataclass


class ExprError(ValueError):
    """An expression error at a 0-based character ``offset`` (code E601-E606)."""

    def __init__(self, code: str, message: str, offset: int):
        self.code, self.message, self.offset = code, message, offset
        super().__init__(message)


@dataclass(frozen=True)
class Num:
    value: float
    pos: int


@dataclass(frozen=True)
class Name:
    id: str
    pos: int


@dataclass(frozen=True)
class Unary:
    op: str
    operand: object
    pos: int


@dataclass(frozen=True)
class Binary:
    op: str  # + - * / ** and the comparisons
    left: object
    right: object
    pos: int


@dataclass(frozen=True)
class Call:
    fn: str
    args: tuple
    pos: int


@dataclass(frozen=True)
class Const:
    """A hoisted value that depends on parameters only (made by the compiler, never parsed)."""

    index: int
    pos: int = 0


Node = Num | Name | Unary | Binary | Call


def children(node) -> tuple:
    """The direct subtrees of ``node``, left to right."""
    if isinstance(node, Unary):
        return (node.operand,)
    if isinstance(node, Binary):
        return (node.left, node.right)
    if isinstance(node, Call):
        return node.args
    return ()


def map_children(node, fn):
    """``node`` rebuilt with ``fn`` applied to each direct subtree (a leaf is returned as it is)."""
    if isinstance(node, Unary):
        return Unary(node.op, fn(node.operand), node.pos)
    if isinstance(node, Binary):
        return Binary(node.op, fn(node.left), fn(node.right), node.pos)
    if isinstance(node, Call):
        return Call(node.fn, tuple(fn(a) for a in node.args), node.pos)
    return node


def walk(node: Node):
    """Every node of the tree (iterative, so deep trees cannot overflow the stack)."""
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(reversed(children(n)))


def names(node: Node) -> list[Name]:
    """Every :class:`Name` in the tree, in source order."""
    return sorted((n for n in walk(node) if isinstance(n, Name)), key=lambda m: m.pos)


# ---------------------------------------------------------------- simplifying builders
ZERO = Num(0.0, 0)
ONE = Num(1.0, 0)


def is_zero(node) -> bool:
    return isinstance(node, Num) and node.value == 0.0


def is_one(node) -> bool:
    return isinstance(node, Num) and node.value == 1.0


def add(a, b):
    if is_zero(a):
        return b
    if is_zero(b):
        return a
    return Binary("+", a, b, 0)


def sub(a, b):
    if is_zero(b):
        return a
    if is_zero(a):
        return neg(b)
    return Binary("-", a, b, 0)


def neg(a):
    if is_zero(a):
        return ZERO
    if isinstance(a, Num):
        return Num(-a.value, 0)
    return Unary("-", a, 0)


def mul(a, b):
    if is_zero(a) or is_zero(b):
        return ZERO
    if is_one(a):
        return b
    if is_one(b):
        return a
    return Binary("*", a, b, 0)


def div(a, b):
    if is_zero(a):
        return ZERO
    if is_one(b):
        return a
    return Binary("/", a, b, 0)


def power(a, b):
    return Binary("**", a, b, 0)


def call(fn: str, *args):
    return Call(fn, tuple(args), 0)


def compare(op: str, a, b):
    return Binary(op, a, b, 0)


def where(cond, a, b):
    if is_zero(a) and is_zero(b):
        return ZERO
    return call("where", cond, a, b)
