"""fuzzylite 8's scalar operations: terms, t-norms, s-norms, hedges, Tsukamoto inverses.

Each function is plain scalar arithmetic marked ``register_jitable``, so the
same source runs as Python (the reference interpreter,
:mod:`fddcli.fl.reference`) and is compiled by numba into the kernel
(:mod:`fddcli.fl.kernel`).  The formulas are fuzzylite 8's (``fuzzylite/term.py``,
``norm.py``, ``hedge.py``), including its NaN and IEEE behaviour: numpy
divides by zero to ``inf``/``nan`` and takes the square root of a negative
number as ``nan`` where Python raises, so those operations go through the
``_div``/``_sqrt``/``_exp``/``_pow``/``_log`` helpers below.

Term parameters are in fuzzylite's order (``Gaussian mean sd``), one row per
term, with the term's height beside them.
"""
from __future__ import annotations

import math

from numba.extending import register_jitable

from ..compile.membership import hedge as matlab_hedge
from ..compile.membership import jit_ready

jit_ready()  # matlab_hedge is called from the functions below

NAN = math.nan
INF = math.inf

#: fuzzylite term class -> code (the order of :data:`TERM_CLASSES`)
TERM_CLASSES = ("Triangle", "Trapezoid", "Gaussian", "GaussianProduct", "Bell", "Sigmoid",
                "SigmoidDifference", "SigmoidProduct", "ZShape", "SShape", "PiShape", "Constant",
                "Linear", "Ramp", "Rectangle", "Cosine", "Concave", "Spike", "Arc", "Binary",
                "SemiEllipse", "Discrete", "Function")
TERM_CODE = {name: i for i, name in enumerate(TERM_CLASSES)}
#: terms fuzzylite's Tsukamoto defuzzifier can invert (``Term.is_monotonic``)
MONOTONIC = ("Arc", "Concave", "Ramp", "Sigmoid", "SShape", "ZShape")
#: terms a Takagi-Sugeno weighted defuzzifier evaluates
TAKAGI_SUGENO = ("Constant", "Linear", "Function")

#: t-norms (conjunction, implication); code 0 means "none" (an error when used)
TNORMS = ("none", "min", "prod", "bounded_difference", "drastic_product", "einstein_product",
          "hamacher_product", "nilpotent_minimum")
#: s-norms (disjunction, aggregation)
SNORMS = ("none", "max", "probor", "bounded_sum", "drastic_sum", "einstein_sum", "hamacher_sum",
          "nilpotent_maximum", "normalized_sum", "sum")
TNORM_CODE = {n: i for i, n in enumerate(TNORMS)}
SNORM_CODE = {n: i for i, n in enumerate(SNORMS)}
#: hedges (0 = none in padded arrays); the first three codes are the MATLAB kernel's (``compile.membership``)
HEDGES = ("", "not", "very", "somewhat", "seldom", "extremely", "any")
HEDGE_CODE = {n: i for i, n in enumerate(HEDGES) if n}


@register_jitable
def _div(a, b):
    """``a / b`` as numpy computes it (``x/0`` is ``±inf``, ``0/0`` is ``nan``)."""
    if b == 0.0:
        if a == 0.0 or a != a:
            return NAN
        return INF if (a > 0.0) == (math.copysign(1.0, b) > 0.0) else -INF
    return a / b


@register_jitable
def _sqrt(v):
    return math.sqrt(v) if v >= 0.0 else NAN


@register_jitable
def _exp(z):
    if z > 709.0:
        return INF if z > 709.782712893384 else math.exp(z)
    return math.exp(z)


@register_jitable
def _log(v):
    if v > 0.0:
        return math.log(v)
    if v == 0.0:
        return -INF
    return NAN


@register_jitable
def _pow(a, b):
    """``np.float_power(a, b)``: NaN for a negative base and a fractional power, overflow is ``inf``."""
    if b == 0.0:
        return 1.0
    if a != a or b != b:
        return NAN
    if a < 0.0 and b != math.floor(b):
        return NAN
    if a == 0.0:
        return 0.0 if b > 0.0 else INF
    if b * math.log(abs(a)) > 709.782712893384:
        odd = a < 0.0 and abs(b) < 9e15 and (b % 2.0) == 1.0
        return -INF if odd else INF
    return a ** b


@register_jitable
def _trig(code, v):
    """``np.sin``/``np.cos``/``np.tanh``: NaN (not an exception) for an infinite argument."""
    if code == 2:
        return math.tanh(v)
    if v != v or v == INF or v == -INF:
        return NAN
    return math.sin(v) if code == 0 else math.cos(v)


@register_jitable
def _min(a, b):
    """``np.minimum``: NaN propagates."""
    if a != a or b != b:
        return NAN
    return a if a < b else b


@register_jitable
def _max(a, b):
    if a != a or b != b:
        return NAN
    return a if a > b else b


@register_jitable
def fmin(a, b):
    """A Function formula's ``min``: Python's builtin (fuzzylite's), ``a`` unless ``b < a``."""
    return b if b < a else a


@register_jitable
def fmax(a, b):
    """A Function formula's ``max``: ``a`` unless ``b > a`` (so ``max(0, nan)`` is 0, ``max(nan, 0)`` NaN)."""
    return b if b > a else a


@register_jitable
def degree(d):
    """An activated term's degree as fuzzylite stores it (``Activated.degree``: NaN and -inf are 0, inf is 1)."""
    if d != d or d == -INF:
        return 0.0
    if d == INF:
        return 1.0
    return d


@register_jitable
def sigmoid(x, inflection, slope):
    return _div(1.0, 1.0 + _exp(-slope * (x - inflection)))


@register_jitable
def gaussian(x, mean, sd):
    return _exp(_div(-((x - mean) * (x - mean)), 2.0 * sd * sd))


@register_jitable
def sshape(x, s, e):
    if x <= s:
        return 0.0
    if x <= 0.5 * (s + e):
        r = _div(x - s, e - s)
        return 2.0 * r * r
    if x < e:
        r = _div(x - e, e - s)
        return 1.0 - 2.0 * r * r
    return 1.0 if x == x else NAN


@register_jitable
def zshape(x, s, e):
    if x <= s:
        return 1.0
    if x < 0.5 * (s + e):
        r = _div(x - s, e - s)
        return 1.0 - 2.0 * r * r
    if x < e:
        r = _div(x - e, e - s)
        return 2.0 * r * r
    return 0.0 if x == x else NAN


@register_jitable
def trapezoid(x, a, b, c, d):
    """fuzzylite's Trapezoid (and Triangle, ``b == c``): infinite feet make a shoulder, NaN stays NaN."""
    if x < a or x > d:
        return 0.0
    if (b <= x and x <= c) or (a == -INF and x < b) or (d == INF and x > c):
        return 1.0
    if x < b:
        return _div(x - a, b - a)
    if x > c:
        return _div(d - x, d - c)
    return NAN


@register_jitable
def shape(code, x, p, o, n, h):
    """Membership of ``x`` in the parametric term ``code`` with parameters ``p[o:o+n]`` and height ``h``.

    The parameters are in fuzzylite's order (an offset into one flat array,
    not a slice: a slice costs a reference count per call in numba);
    Constant, Linear and Function are evaluated by the callers (they read
    the engine's variables).
    """
    nf = NAN if x != x else 1.0
    if code == 0:  # Triangle left top right: fuzzylite's formula is the trapezoid's with b == c
        return h * nf * trapezoid(x, p[o + 0], p[o + 1], p[o + 1], p[o + 2])
    if code == 1:  # Trapezoid
        return h * nf * trapezoid(x, p[o + 0], p[o + 1], p[o + 2], p[o + 3])
    if code == 2:  # Gaussian mean sd
        return h * nf * gaussian(x, p[o + 0], p[o + 1])
    if code == 3:  # GaussianProduct mean_a sd_a mean_b sd_b
        a = gaussian(x, p[o + 0], p[o + 1]) if x < p[o + 0] else 1.0
        b = gaussian(x, p[o + 2], p[o + 3]) if x > p[o + 2] else 1.0
        return h * nf * a * b
    if code == 4:  # Bell center width slope
        return h * nf * _div(1.0, 1.0 + _pow(abs(_div(x - p[o + 0], p[o + 1])), 2.0 * p[o + 2]))
    if code == 5:  # Sigmoid inflection slope
        return h * nf * sigmoid(x, p[o + 0], p[o + 1])
    if code == 6:  # SigmoidDifference left rising falling right
        return h * nf * abs(sigmoid(x, p[o + 0], p[o + 1]) - sigmoid(x, p[o + 3], p[o + 2]))
    if code == 7:  # SigmoidProduct
        return h * nf * (sigmoid(x, p[o + 0], p[o + 1]) * sigmoid(x, p[o + 3], p[o + 2]))
    if code == 8:  # ZShape start end
        return h * nf * zshape(x, p[o + 0], p[o + 1])
    if code == 9:  # SShape
        return h * nf * sshape(x, p[o + 0], p[o + 1])
    if code == 10:  # PiShape bottom_left top_left top_right bottom_right
        return h * nf * sshape(x, p[o + 0], p[o + 1]) * zshape(x, p[o + 2], p[o + 3])
    if code == 13:  # Ramp start end (nan when start == end)
        s, e = p[o + 0], p[o + 1]
        inc = s < e
        dec = s > e
        if inc == dec:
            return NAN
        if inc and e > x and x > s:
            y = _div(x - s, e - s)
        elif dec and e < x and x < s:
            y = _div(s - x, s - e)
        else:
            y = 1.0 if ((inc and x >= e) or (dec and x <= e)) else 0.0
        return h * nf * y
    if code == 14:  # Rectangle start end
        s, e = min(p[o + 0], p[o + 1]), max(p[o + 0], p[o + 1])
        return h * nf * (1.0 if (s <= x and x <= e) else 0.0)
    if code == 15:  # Cosine center width
        c, w = p[o + 0], p[o + 1]
        within = x >= c - 0.5 * w and x <= c + 0.5 * w
        finite = x == x and x != INF and x != -INF
        y = 0.5 * (1.0 + math.cos(_div(2.0, w) * math.pi * (x - c))) if (finite and within) else 0.0
        return h * nf * y
    if code == 16:  # Concave inflection end
        i, e = p[o + 0], p[o + 1]
        if i <= e and x < e:
            y = _div(e - i, 2.0 * e - i - x)
        elif i >= e and x > e:
            y = _div(i - e, i - 2.0 * e + x)
        else:
            y = 1.0
        return h * nf * y
    if code == 17:  # Spike center width
        return h * nf * _exp(-abs(_div(10.0, p[o + 1]) * (x - p[o + 0])))
    if code == 18:  # Arc start end
        s, e = p[o + 0], p[o + 1]
        r = e - s
        c = s + r
        left = s > e
        right = s < e
        if (left and c <= x and x <= s) or (right and s <= x and x <= c):
            y = _div(_sqrt(r * r - (x - c) * (x - c)), abs(r))
        else:
            y = 1.0 if ((left and x < e) or (right and x > e)) else 0.0
        return h * nf * y
    if code == 19:  # Binary start direction
        s, d = p[o + 0], p[o + 1]
        on = (d > s and x >= s) or (d < s and x <= s)
        return h * nf * (1.0 if on else 0.0)
    if code == 20:  # SemiEllipse start end
        s, e = min(p[o + 0], p[o + 1]), max(p[o + 0], p[o + 1])
        r = (e - s) / 2.0
        c = s + r
        y = _div(_sqrt(r * r - (x - c) * (x - c)), r) if (x >= s and x <= e) else 0.0
        return h * nf * y
    if code == 21:  # Discrete x1 y1 x2 y2 ... (np.interp)
        return h * discrete(x, p, o, n)
    return NAN


@register_jitable
def discrete(x, p, o, m):
    """``np.interp(x, xs, ys)`` over the pairs ``p[o:o+m] = x1 y1 x2 y2 ...``."""
    n = m // 2
    if x != x:
        return NAN
    if x <= p[o + 0]:
        return p[o + 1]
    if x >= p[o + 2 * (n - 1)]:
        return p[o + 2 * (n - 1) + 1]
    for k in range(1, n):
        x1 = p[o + 2 * k]
        if x < x1:
            x0, y0, y1 = p[o + 2 * (k - 1)], p[o + 2 * (k - 1) + 1], p[o + 2 * k + 1]
            if x1 == x0:
                return y1
            slope = (y1 - y0) / (x1 - x0)
            return slope * (x - x0) + y0
        if x == x1:
            return p[o + 2 * k + 1]
    return p[o + 2 * (n - 1) + 1]


@register_jitable
def tsukamoto(code, y, p, o, h):
    """fuzzylite's inverse ``x`` with ``membership(x) = y`` of a monotonic term."""
    if code == 18:  # Arc
        s, e = p[o + 0], p[o + 1]
        r = e - s
        c = s + r
        sign = -1.0 if s < e else 1.0
        t = _div(y * r, h)
        return c + sign * _sqrt(r * r - t * t)
    if code == 16:  # Concave
        return _div(h * (p[o + 0] - p[o + 1]), y) + 2.0 * p[o + 1] - p[o + 0]
    if code == 13:  # Ramp
        return p[o + 0] + _div((p[o + 1] - p[o + 0]) * y, h)
    if code == 5:  # Sigmoid
        return p[o + 0] + _div(_log(_div(h, y) - 1.0), -p[o + 1])
    if code == 9:  # SShape
        s, e = p[o + 0], p[o + 1]
        if y <= h / 2.0:
            return s + (e - s) * _sqrt(_div(y, 2.0 * h))
        return e - (e - s) * _sqrt(_div(h - y, 2.0 * h))
    if code == 8:  # ZShape
        s, e = p[o + 0], p[o + 1]
        if y <= h / 2.0:
            return e - (e - s) * _sqrt(_div(y, 2.0 * h))
        return s + (e - s) * _sqrt(_div(h - y, 2.0 * h))
    return NAN


@register_jitable
def norm(code, a, b):
    """fuzzylite's t-norm ``code`` (:data:`TNORMS`) or, for ``-code``, s-norm (:data:`SNORMS`).

    One table: each t-norm beside its dual s-norm (NormalizedSum and
    UnboundedSum have none), in fuzzylite's formulas.
    """
    if code == 1:  # Minimum
        return _min(a, b)
    if code == -1:  # Maximum
        return _max(a, b)
    if code == 2:  # AlgebraicProduct
        return a * b
    if code == -2:  # AlgebraicSum
        return a + b - a * b
    if code == 3:  # BoundedDifference
        return _max(0.0, a + b - 1.0)
    if code == -3:  # BoundedSum
        return _min(1.0, a + b)
    if code == 4:  # DrasticProduct
        return _min(a, b) if _max(a, b) == 1.0 else 0.0
    if code == -4:  # DrasticSum
        return _max(a, b) if _min(a, b) == 0.0 else 1.0
    if code == 5:  # EinsteinProduct
        return _div(a * b, 2.0 - (a + b - a * b))
    if code == -5:  # EinsteinSum
        return _div(a + b, 1.0 + a * b)
    if code == 6:  # HamacherProduct
        return _div(a * b, a + b - a * b) if a + b != 0.0 else 0.0
    if code == -6:  # HamacherSum
        return _div(a + b - 2.0 * a * b, 1.0 - a * b) if a * b != 1.0 else 1.0
    if code == 7:  # NilpotentMinimum
        return _min(a, b) if a + b > 1.0 else 0.0
    if code == -7:  # NilpotentMaximum
        return _max(a, b) if a + b < 1.0 else 1.0
    if code == -8:  # NormalizedSum
        return _div(a + b, _max(1.0, a + b))
    if code == -9:  # UnboundedSum
        return a + b
    return NAN


@register_jitable
def tnorm(code, a, b):
    """fuzzylite's t-norms (:data:`TNORMS`; 0, ``none``, is NaN)."""
    return norm(code, a, b) if code > 0 else NAN


@register_jitable
def snorm(code, a, b):
    """fuzzylite's s-norms (:data:`SNORMS`; 0, ``none``, is NaN)."""
    return norm(-code, a, b) if code > 0 else NAN


@register_jitable
def hedge(code, x):
    """fuzzylite's hedges (:data:`HEDGES`); ``not``, ``very`` and ``somewhat`` are the MATLAB kernel's."""
    if code == 4:  # seldom
        return _sqrt(0.5 * x) if x <= 0.5 else 1.0 - _sqrt(0.5 * (1.0 - x))
    if code == 5:  # extremely
        return 2.0 * x * x if x <= 0.5 else 1.0 - 2.0 * (1.0 - x) * (1.0 - x)
    if code == 6:  # any
        return 1.0
    return matlab_hedge(code, x)
