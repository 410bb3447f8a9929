"""Reference interpreter and constant checking of expression trees (stdlib only).

:func:`evaluate` is the slow, obvious scalar interpreter that the compiled
code is tested against. :func:`constant_errors` evaluates every subtree that
holds no name (a constant such as ``9^9^9``, ``1/0`` or ``(-8)^(1/3)``) once,
over Python floats, which are bounded: an overflow, a division by zero or a
value with no real result is an E606 error at the operator's position, before
anything is compiled.
"""
from __future__ import annotations

import math
import operator
from typing import Callable, Mapping

from .functions import FUNCTIONS
from .nodes import Call, ExprError, Name, Node, Num, Unary, children

_ARITH = {"+": operator.add, "-": operator.sub, "*": operator.mul}
_CMPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge, "==": operator.eq, "!=": operator.ne}


def _binary(op: str, a: float, b: float, div: Callable = operator.truediv, power: Callable = operator.pow) -> float:
    if op == "/":
        return div(a, b)
    if op == "**":
        return power(a, b)
    if op in _ARITH:
        return _ARITH[op](a, b)
    return float(_CMPS[op](a, b))


def evaluate(node: Node, env: Mapping[str, float], *, div: Callable = operator.truediv,
             power: Callable = operator.pow, functions: Mapping[str, Callable] | None = None) -> float:
    """Slow, obvious scalar interpreter: the oracle the compiled code is tested against.

    ``div``, ``power`` and ``functions`` (name -> scalar, in place of the
    table's ``scalar`` for those names) let an engine with other numeric
    rules walk the same trees: fuzzylite's, where ``1/0`` is ``inf`` and
    ``sqrt(-1)`` NaN as in numpy (:mod:`fddcli.fl.reference`).
    """
    def walk(n: Node) -> float:
        if isinstance(n, Num):
            return n.value
        if isinstance(n, Name):
            return float(env[n.id])
        if isinstance(n, Unary):
            v = walk(n.operand)
            return -v if n.op == "-" else v
        if isinstance(n, Call):
            fn = functions.get(n.fn) if functions else None
            return float((fn or FUNCTIONS[n.fn].scalar)(*(walk(a) for a in n.args)))
        return _binary(n.op, walk(n.left), walk(n.right), div, power)

    return walk(node)


_LARGEST = f"{1.7976931348623157e308:.2g}"


def _constant(node, values: list) -> float:
    """The value of a constant node from its children's values; raise ExprError (E606) if none."""
    if isinstance(node, Num):
        if not math.isfinite(node.value):
            raise ExprError("E606", f"number is out of range: expected at most {_LARGEST} in magnitude", node.pos)
        return node.value
    if isinstance(node, Unary):
        return -values[0] if node.op == "-" else values[0]
    if isinstance(node, Call):
        try:
            v = FUNCTIONS[node.fn].scalar(*values)
        except (ValueError, OverflowError, ZeroDivisionError):
            v = math.nan
        if not math.isfinite(v):
            args = ", ".join(f"{a:g}" for a in values)
            raise ExprError("E606", f"'{node.fn}({args})' has no finite value", node.pos)
        return float(v)
    a, b = values
    op = node.op
    if op == "**" and a < 0 and b != int(b):
        raise ExprError("E606", f"'({a:g}) ** {b:g}' has no real value (a negative number to a fractional power)",
                        node.pos)
    try:
        v = _binary(op, a, b)
    except ZeroDivisionError:
        raise ExprError("E606", "division by zero in a constant expression", node.pos) from None
    except OverflowError:
        v = math.inf
    if not math.isfinite(v):
        raise ExprError("E606", f"constant expression overflows: its value is beyond ±{_LARGEST}", node.pos)
    return v


def constant_errors(node: Node) -> list[ExprError]:
    """An E606 error for each constant subtree of ``node`` with no finite real value.

    A subtree counts as constant when it holds no name; only the innermost
    failing subtree of each branch is reported. Iterative (post-order), so the
    height of the tree does not matter.
    """
    errors: list[ExprError] = []
    value: dict[int, float | None] = {}  # id(node) -> its value, None where not constant
    stack: list[tuple[object, bool]] = [(node, False)]
    while stack:
        n, done = stack.pop()
        kids = children(n)
        if not done:
            stack.append((n, True))
            stack.extend((k, False) for k in reversed(kids))
            continue
        if isinstance(n, Name) or any(value[id(k)] is None for k in kids):
            value[id(n)] = None
            continue
        try:
            value[id(n)] = _constant(n, [value[id(k)] for k in kids])
        except ExprError as exc:
            errors.append(exc)
            value[id(n)] = None
    return errors
