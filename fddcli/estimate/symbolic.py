"""Symbolic derivatives of plant expression trees (forward sensitivities, eq 2-18).

The plant's equations are trees of :mod:`fddcli.expr` (numbers, names,
unary/binary operators, calls of the whitelisted functions). :func:`diff`
returns the tree of ∂e/∂v with the usual rules and light simplification
(0 + a = a, 0·a = 0, 1·a = a), so the compiled sensitivity right-hand side
is about as short as a hand-written one. Definitions are differentiated once
each and referred to by name (the chain rule through ``definitions``).

Each function's derivative rule is in the language's one function table
(:data:`fddcli.expr.FUNCTIONS`); the non-smooth ones give one-sided
derivatives there, and comparisons here give 0.
"""
from __future__ import annotations

from typing import Mapping

from .. import expr as E
from ..expr.nodes import ONE, ZERO, add, call, div, is_zero, mul, neg, power, sub


def diff(node, var: str, known: Mapping[str, str | None]):
    """The tree of ∂``node``/∂``var``.

    Parameters
    ----------
    node : an expression tree (``fddcli.expr`` nodes).
    var : the name differentiated by.
    known : definition name -> the name of its derivative by ``var`` (a
        definition already differentiated), or None where that derivative is 0.
        Names not in ``known`` are independent symbols.
    """
    if isinstance(node, E.Num):
        return ZERO
    if isinstance(node, E.Name):
        if node.id == var:
            return ONE
        d = known.get(node.id)
        return E.Name(d, 0) if d is not None else ZERO
    if isinstance(node, E.Unary):
        d = diff(node.operand, var, known)
        return neg(d) if node.op == "-" else d
    if isinstance(node, E.Binary):
        op = node.op
        a, b = node.left, node.right
        if op not in ("+", "-", "*", "/", "**"):
            return ZERO  # comparisons are piecewise constant
        da, db = diff(a, var, known), diff(b, var, known)
        if op == "+":
            return add(da, db)
        if op == "-":
            return sub(da, db)
        if op == "*":
            return add(mul(da, b), mul(a, db))
        if op == "/":
            return sub(div(da, b), div(mul(a, db), power(b, E.Num(2.0, 0))))
        # a ** b
        if is_zero(db):
            if is_zero(da):
                return ZERO
            if isinstance(b, E.Num):
                lower = a if b.value == 2.0 else power(a, E.Num(b.value - 1.0, 0))
                return mul(mul(b, lower), da)
            return mul(mul(b, power(a, sub(b, ONE))), da)
        return mul(node, add(mul(db, call("log", a)), div(mul(b, da), a)))
    if isinstance(node, E.Call):
        ds = [diff(a, var, known) for a in node.args]
        return ZERO if all(is_zero(d) for d in ds) else E.FUNCTIONS[node.fn].derivative(node.args, ds, node)
    raise TypeError(f"unexpected node {node!r}")
