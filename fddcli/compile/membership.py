"""Membership functions with MATLAB Fuzzy Logic Toolbox semantics.

Each shape is a scalar function of ``(x, p0, p1, p2, p3)`` written in plain
arithmetic, so the same source runs as Python (the reference interpreter and
:func:`evaluate`) and is compiled by numba into the inference kernels.  The
shape codes index :data:`SHAPES`; parameters follow MATLAB's order.
"""
from __future__ import annotations

import functools
import math

#: the scalar functions numba compiles into the kernels; :func:`jit_ready` registers them, so that
#: importing this module (the reference interpreter, :mod:`fddcli.compile.vector`) loads no numba
_JITABLE: list = []


def register_jitable(fn):
    """Mark ``fn`` for numba's ``register_jitable`` (done by :func:`jit_ready`); Python calls it as it is."""
    _JITABLE.append(fn)
    return fn


def jit_ready() -> None:
    """Register every marked function with numba, once: modules that compile code calling them
    call this first (:mod:`fddcli.compile.kernels`, :mod:`fddcli.fl.ops`)."""
    if _JITABLE:
        from numba.extending import register_jitable as register

        while _JITABLE:
            register(_JITABLE.pop(0))

#: shape name -> code used in the lowered index arrays
SHAPES = ("trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
          "psigmf", "zmf", "smf", "pimf", "constant", "linear")
SHAPE_CODE = {name: i for i, name in enumerate(SHAPES)}
#: hedge name -> code (0 means "no hedge" in padded arrays)
HEDGE_CODE = {"not": 1, "very": 2, "somewhat": 3}


@register_jitable
def trimf(x, a, b, c):
    """Triangle: 0 at a and c, 1 at b (MATLAB ``trimf``; a == b or b == c are shoulders)."""
    if x == b:
        return 1.0
    if x < b:
        return (x - a) / (b - a) if x > a else 0.0
    return (c - x) / (c - b) if x < c else 0.0


@register_jitable
def trapmf(x, a, b, c, d):
    """Trapezoid with feet a, d and shoulders b, c (MATLAB ``trapmf``)."""
    if x >= b:
        y1 = 1.0
    elif x < a:
        y1 = 0.0
    else:
        y1 = (x - a) / (b - a)
    if x <= c:
        y2 = 1.0
    elif x > d:
        y2 = 0.0
    else:
        y2 = (d - x) / (d - c)
    return y1 if y1 < y2 else y2


@register_jitable
def gaussmf(x, sigma, c):
    """Gaussian ``exp(-(x - c)^2 / (2 sigma^2))`` (MATLAB ``gaussmf``)."""
    d = x - c  # squared by a product, as numba compiles ``** 2``: Python's pow can round otherwise
    return math.exp(-(d * d) / (2.0 * sigma * sigma))


@register_jitable
def gauss2mf(x, s1, c1, s2, c2):
    """Two-sided Gaussian: left flank (s1, c1), right flank (s2, c2), 1 between."""
    y1 = gaussmf(x, s1, c1) if x <= c1 else 1.0
    y2 = gaussmf(x, s2, c2) if x >= c2 else 1.0
    return y1 * y2


@register_jitable
def gbellmf(x, a, b, c):
    """Generalised bell ``1 / (1 + |(x - c)/a|^(2b))``."""
    return 1.0 / (1.0 + abs((x - c) / a) ** (2.0 * b))


@register_jitable
def sigmf(x, a, c):
    """Sigmoid ``1 / (1 + exp(-a (x - c)))``."""
    z = -a * (x - c)
    if z > 700.0:
        return 0.0
    return 1.0 / (1.0 + math.exp(z))


@register_jitable
def dsigmf(x, a1, c1, a2, c2):
    """Difference of two sigmoids, ``|sig1 - sig2|`` (MATLAB ``dsigmf``)."""
    return abs(sigmf(x, a1, c1) - sigmf(x, a2, c2))


@register_jitable
def psigmf(x, a1, c1, a2, c2):
    """Product of two sigmoids (MATLAB ``psigmf``)."""
    return sigmf(x, a1, c1) * sigmf(x, a2, c2)


@register_jitable
def zmf(x, a, b):
    """Z-shaped spline from 1 at a to 0 at b (MATLAB ``zmf``)."""
    if x <= a:
        return 1.0
    if x >= b:
        return 0.0
    m = (a + b) / 2.0
    u = (x - a) / (b - a) if x <= m else (x - b) / (b - a)  # squared by a product (see gaussmf)
    return 1.0 - 2.0 * (u * u) if x <= m else 2.0 * (u * u)


@register_jitable
def smf(x, a, b):
    """S-shaped spline from 0 at a to 1 at b (MATLAB ``smf``)."""
    if x <= a:
        return 0.0
    if x >= b:
        return 1.0
    m = (a + b) / 2.0
    u = (x - a) / (b - a) if x <= m else (x - b) / (b - a)  # squared by a product (see gaussmf)
    return 2.0 * (u * u) if x <= m else 1.0 - 2.0 * (u * u)


@register_jitable
def pimf(x, a, b, c, d):
    """Pi-shaped curve ``smf(a, b) * zmf(c, d)`` (MATLAB ``pimf``)."""
    return smf(x, a, b) * zmf(x, c, d)


@register_jitable
def membership(code, x, p0, p1, p2, p3):
    """Membership of ``x`` in the shape ``code`` with parameters ``p0..p3``.

    Sugeno shapes (``constant``, ``linear``) are not memberships and return 0.
    """
    if code == 0:
        return trimf(x, p0, p1, p2)
    if code == 1:
        return trapmf(x, p0, p1, p2, p3)
    if code == 2:
        return gaussmf(x, p0, p1)
    if code == 3:
        return gauss2mf(x, p0, p1, p2, p3)
    if code == 4:
        return gbellmf(x, p0, p1, p2)
    if code == 5:
        return sigmf(x, p0, p1)
    if code == 6:
        return dsigmf(x, p0, p1, p2, p3)
    if code == 7:
        return psigmf(x, p0, p1, p2, p3)
    if code == 8:
        return zmf(x, p0, p1)
    if code == 9:
        return smf(x, p0, p1)
    if code == 10:
        return pimf(x, p0, p1, p2, p3)
    return 0.0


@register_jitable
def hedge(code, mu):
    """Apply one hedge: ``not`` 1 - mu, ``very`` mu^2, ``somewhat`` sqrt(mu) (fuzzylite; NaN below 0, as numpy)."""
    if code == 1:
        return 1.0 - mu
    if code == 2:
        return mu * mu
    if code == 3:
        return math.sqrt(mu) if mu >= 0.0 else math.nan
    return mu


#: up to this many points :func:`evaluate` loops in Python (lowering an output universe needs no numba);
#: the scalar code is the same either way, and so are the bits (tests/test_compile_vector.py)
PYTHON_POINTS = 4096


def evaluate(shape: str, params, x):
    """Vectorised membership of an array ``x`` (any shape) in one term."""
    import numpy as np

    p = [float(v) for v in params] + [0.0] * (4 - len(params))
    xs = np.ascontiguousarray(x, dtype=np.float64)
    if xs.size <= PYTHON_POINTS:
        code = SHAPE_CODE[shape]
        out = np.array([membership(code, v, p[0], p[1], p[2], p[3]) for v in xs.reshape(-1).tolist()], dtype=np.float64)
        return out.reshape(xs.shape)
    out = np.empty(xs.size)
    _jit_evaluate()(SHAPE_CODE[shape], xs.reshape(-1), p[0], p[1], p[2], p[3], out)
    return out.reshape(xs.shape)


@register_jitable
def _evaluate_into(code, xs, p0, p1, p2, p3, out):
    for i in range(xs.size):
        out[i] = membership(code, xs[i], p0, p1, p2, p3)


@functools.cache
def _jit_evaluate():
    import numba

    jit_ready()
    return numba.njit(cache=True)(_evaluate_into)
