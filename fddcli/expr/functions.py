"""The one table of the expression language's functions (stdlib only).

Each :class:`Function` says everything the language knows about a name: its
arity (checked by the parser), its value over Python floats (the reference
interpreter, constant checking and the compiled fast path), its numpy form
(the compiled batch path) and its derivative rule (forward sensitivities,
:mod:`fddcli.estimate.symbolic`). Adding a function means adding one entry.

The non-smooth functions get their one-sided derivatives: ``abs`` → sign,
``min``/``max``/``clip``/``where`` → the derivative of the selected branch,
``sign`` → 0 (its derivative almost everywhere; the jump at 0 has none).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from . import nodes as N


@dataclass(frozen=True)
class Function:
    """A function of the expression language.

    Attributes
    ----------
    name : the name written in expressions.
    min_args, max_args : the arity (``max_args`` None: variadic).
    scalar : the value over Python floats; raises ``ValueError`` or
        ``OverflowError`` outside its domain, as :mod:`math` does.
    vector : ``numpy module -> ufunc`` (numpy is imported only when compiling).
    derivative : ``(args, ds, node) -> tree`` of the derivative, given the
        argument trees, their derivative trees and the call node itself.
    """

    name: str
    min_args: int
    max_args: int | None
    scalar: Callable
    vector: Callable
    derivative: Callable


def _clip(x, lo, hi):
    return min(max(x, lo), hi)


def _sign(x):
    """-1, 0 or 1 as ``numpy.sign`` (NaN stays NaN); a Torricelli pipe's flow direction."""
    if x != x:
        return x
    return float((x > 0) - (x < 0))


def _np_clip(np):
    def clip(x, lo, hi):
        return np.minimum(np.maximum(x, lo), hi)
    return clip


def _d_minmax(cmp: str, fn: str):
    def rule(args, ds, node):
        acc, dacc = args[0], ds[0]
        for a, d in zip(args[1:], ds[1:]):
            dacc = N.where(N.compare(cmp, acc, a), dacc, d)
            acc = N.call(fn, acc, a)
        return dacc
    return rule


def _d_clip(args, ds, node):
    x, lo, hi = args
    inner = N.where(N.compare(">", x, hi), ds[2], ds[0])
    return N.where(N.compare("<", x, lo), ds[1], inner)


_TABLE = (
    Function("sqrt", 1, 1, math.sqrt, lambda np: np.sqrt,
             lambda a, d, node: N.div(d[0], N.mul(N.Num(2.0, 0), node))),
    Function("exp", 1, 1, math.exp, lambda np: np.exp, lambda a, d, node: N.mul(node, d[0])),
    Function("log", 1, 1, math.log, lambda np: np.log, lambda a, d, node: N.div(d[0], a[0])),
    Function("sin", 1, 1, math.sin, lambda np: np.sin, lambda a, d, node: N.mul(N.call("cos", a[0]), d[0])),
    Function("cos", 1, 1, math.cos, lambda np: np.cos,
             lambda a, d, node: N.neg(N.mul(N.call("sin", a[0]), d[0]))),
    Function("tanh", 1, 1, math.tanh, lambda np: np.tanh,
             lambda a, d, node: N.mul(N.sub(N.ONE, N.power(node, N.Num(2.0, 0))), d[0])),
    Function("abs", 1, 1, abs, lambda np: np.abs,
             lambda a, d, node: N.mul(N.where(N.compare("<", a[0], N.ZERO), N.Num(-1.0, 0), N.ONE), d[0])),
    Function("sign", 1, 1, _sign, lambda np: np.sign, lambda a, d, node: N.ZERO),
    Function("min", 2, None, min, lambda np: np.minimum, _d_minmax("<=", "min")),
    Function("max", 2, None, max, lambda np: np.maximum, _d_minmax(">=", "max")),
    Function("clip", 3, 3, _clip, _np_clip, _d_clip),
    Function("where", 3, 3, lambda c, a, b: a if c else b, lambda np: np.where,
             lambda a, d, node: N.where(a[0], d[1], d[2])),
)

#: function name -> :class:`Function`, in the order error messages list them
FUNCTIONS: dict[str, Function] = {f.name: f for f in _TABLE}
