"""The rule kernel on one sample at a time in Python floats: a short recurrent run without numba.

A recurrent diagnoser (:func:`fddcli.diagnose.engine.run_rule_program`) feeds each step's places
back as rule inputs, so its steps cannot be computed as arrays over the rows the way
:mod:`fddcli.compile.vector` does. :class:`Sample` computes what
:func:`fddcli.compile.kernels.infer_one` computes, step by step in the same order (the kernel's
trimf/trapmf ramps and the same scalar membership and hedge code, the first-literal AND
shortcut, the fired-rule order, max aggregation through per-curve strengths over the union of
the supports, the centroid's four summation lanes), with Python floats, which round every
operation as the compiled code does: the kernel's bits (tests/test_compile_scalar.py). The
README's 3,001 steps of the 54-rule winding base cost 0.18 CPU-s here (at load 15), less than
loading numba and its CPU target (about 0.5 CPU-s idle, which also imports scipy.linalg).
"""
from __future__ import annotations

import math
import sys
from bisect import bisect_left, bisect_right

from .ir import RuleBaseIR
from .membership import hedge, membership
from .vector import defuzzify_points


#: work (steps x (rules + output points)) a process runs here while numba is not loaded (:func:`affordable`):
#: the README's 3,001-step winding diagnosis is 770,000; past it numba runs every later step
BUDGET = 1_000_000
_left = BUDGET


def affordable(ir: RuleBaseIR, steps: int) -> bool:
    """Whether ``steps`` samples of ``ir`` run here rather than in numba, which is not loaded (see :data:`BUDGET`)."""
    global _left
    work = steps * (ir.n_rules + ir.n_outputs * ir.universe.shape[1])
    if "numba" in sys.modules or work > _left:
        return False
    _left -= work
    return True


class Sample:
    """``infer(x, y)``: one sample ``x`` (N floats) into ``y`` (O floats); returns how many outputs got no rule.

    The IR's arrays are turned into Python lists once, here.
    """

    def __init__(self, ir: RuleBaseIR):
        self.ir = ir
        self.terms = [(int(i), int(sh), tuple(map(float, tr)), tuple(map(float, pr)))
                      for i, sh, tr, pr in zip(ir.term_input, ir.term_shape, ir.term_trap.tolist(),
                                               ir.term_params.tolist())]
        self.hedged = [(int(t), [int(c) for c in reversed(codes) if c]) for t, codes in
                       zip(ir.hedged_term, ir.hedged_codes.tolist())]
        lits = ir.rule_lits.tolist()  # (A, R)
        self.rule_lits = [list(r) for r in zip(*lits)] if lits else [[] for _ in range(ir.n_rules)]
        self.rest = [r[1:] for r in self.rule_lits]  # an AND rule's literals after its first
        self.weight = ir.rule_weight.tolist()
        self.first_ptr = ir.first_ptr.tolist()
        self.first_rules = ir.first_rules.tolist()
        self.n_and = len(self.first_rules)
        self.cons = ir.rule_cons.tolist()  # (R, O)
        self.C = int(ir.curve_output.shape[0])
        self.curve_output = ir.curve_output.tolist()
        self.lo, self.hi = ir.curve_lo.tolist(), ir.curve_hi.tolist()
        self.curves = [ir.curve_values[c, lo:hi].tolist() for c, (lo, hi) in enumerate(zip(self.lo, self.hi))]
        self.coef = ir.curve_coef.tolist()
        self.universe = ir.universe.tolist()
        self.default = ir.out_default.tolist()
        self.K = int(ir.universe.shape[1])
        self.shapes = [_unimodal(cv) for cv in self.curves]

    def clipped(self, c: int, sc: float) -> list:
        """``[min(sc, v) for v in curve c]``, by bisection on its rise and fall (:func:`_unimodal`)."""
        cv, (p, negfall) = self.curves[c], self.shapes[c]
        i = bisect_left(cv, sc, 0, p + 1)  # the rise's first point >= sc
        j = p + 1 + bisect_right(negfall, -sc)  # the fall's first point < sc
        return cv[:i] + [sc] * (j - i) + cv[j:]

    def literals(self, x: list) -> list:
        """Term memberships, hedged propositions, then the constants 1 and 0 (the kernel's ``lit``)."""
        lit = []
        for i, shape, (a, b, c, d, wl, wr), (p0, p1, p2, p3) in self.terms:
            xv = x[i]
            if shape <= 1:  # the kernel's ramp form, dividing as it does
                left = (xv - a) / wl if wl > 0.0 else (math.inf if xv > a else -math.inf)
                right = (d - xv) / wr if wr > 0.0 else (math.inf if xv < d else -math.inf)
                lit.append(1.0 if (xv >= b and xv <= c) else min(1.0, max(0.0, min(left, right))))
            else:
                lit.append(membership(shape, xv, p0, p1, p2, p3))
        for t, codes in self.hedged:
            m = lit[t]
            for code in codes:
                m = hedge(code, m)
            lit.append(m)
        lit.append(1.0)
        lit.append(0.0)
        return lit

    def strengths(self, lit: list) -> tuple[list, list]:
        """Firing strengths of every rule and the fired rules in the kernel's order."""
        ir, rule_lits, rest, weight = self.ir, self.rule_lits, self.rest, self.weight
        w = [0.0] * len(weight)
        fired = []
        ptr, first = self.first_ptr, self.first_rules
        for slot in range(len(ptr) - 1):
            m0 = lit[slot]
            if m0 <= 0.0:
                continue
            for j in range(ptr[slot], ptr[slot + 1]):
                r = first[j]
                v = m0
                if ir.and_code == 0:
                    for s in rest[r]:
                        m = lit[s]
                        if m < v:  # min(v, m)
                            v = m
                else:
                    for s in rest[r]:
                        v *= lit[s]
                v *= weight[r]
                w[r] = v
                if v > 0.0:
                    fired.append(r)
        for r in range(self.n_and, len(weight)):
            v = 0.0
            if ir.or_code == 0:
                for s in rule_lits[r]:
                    m = lit[s]
                    if m > v:  # max(v, m)
                        v = m
            else:
                for s in rule_lits[r]:
                    m = lit[s]
                    v = v + m - v * m
            v *= weight[r]
            w[r] = v
            if v > 0.0:
                fired.append(r)
        return w, fired

    def infer(self, x: list, y: list) -> int:
        ir, C = self.ir, self.C
        w, fired = self.strengths(self.literals(x))
        missing = 0
        for o in range(len(y)):
            if ir.sugeno:
                num = den = 0.0
                for r in fired:
                    c = self.cons[r][o]
                    if c >= C:
                        continue
                    coef = self.coef[c]
                    z = coef[len(x)]
                    for i in range(len(x)):
                        z += coef[i] * x[i]
                    num += w[r] * z
                    den += w[r]
                if den == 0.0:
                    y[o] = self.default[o]
                    missing += 1
                else:
                    y[o] = num if ir.defuzz_code == 6 else num / den
                continue
            klo, khi = self.K, 0
            agg = [0.0] * self.K
            if ir.agg_code == 0:
                s = [0.0] * (C + 1)
                for r in fired:
                    c = self.cons[r][o]
                    if w[r] > s[c]:  # max(s[c], w[r])
                        s[c] = w[r]
                for c in range(C):
                    if s[c] > 0.0 and self.curve_output[c] == o:
                        klo, khi = min(klo, self.lo[c]), max(khi, self.hi[c])
                hlo, hhi = self.K, 0  # the points written so far lie in [hlo, hhi); agg is 0.0 outside
                for c in range(C):
                    if s[c] <= 0.0 or self.curve_output[c] != o:
                        continue
                    lo, hi, sc = self.lo[c], self.hi[c], s[c]
                    if self.shapes[c] is None:  # kernels.imply_max: a = max(a, s * cv) or max(a, min(s, cv))
                        if ir.imp_code != 0:
                            agg[lo:hi] = [b if (b := sc * v) > a else a for a, v in zip(agg[lo:hi], self.curves[c])]
                        else:
                            agg[lo:hi] = [b if (b := (v if v < sc else sc)) > a else a
                                          for a, v in zip(agg[lo:hi], self.curves[c])]
                    else:  # the same maxima: where nothing was written, max(0.0, v) is v (v >= +0.0)
                        vals = [sc * v for v in self.curves[c]] if ir.imp_code != 0 else self.clipped(c, sc)
                        a, b = max(lo, hlo), min(hi, hhi)
                        if a >= b:
                            agg[lo:hi] = vals
                        else:
                            agg[a:b] = [v if v > x else x for x, v in zip(agg[a:b], vals[a - lo:b - lo])]
                            agg[lo:a] = vals[:a - lo]
                            agg[b:hi] = vals[b - lo:]
                    hlo, hhi = min(hlo, lo), max(hhi, hi)
            else:
                for r in fired:
                    c = self.cons[r][o]
                    if c < C:
                        klo, khi = min(klo, self.lo[c]), max(khi, self.hi[c])
                for r in fired:
                    c = self.cons[r][o]
                    if c >= C:
                        continue
                    lo, wr = self.lo[c], w[r]
                    for k, cv in enumerate(self.curves[c], lo):
                        v = min(wr, cv) if ir.imp_code == 0 else wr * cv
                        agg[k] = agg[k] + v if ir.agg_code == 1 else agg[k] + v - agg[k] * v
            out = defuzzify_points(agg[klo:khi], self.universe[o][klo:khi], ir.defuzz_code) if khi > klo else math.nan
            if out != out:
                y[o] = self.default[o]
                missing += 1
            else:
                y[o] = out
        return missing


def _unimodal(cv: list):
    """(peak index, the fall's values negated) of a curve that rises then falls, every value a finite
    float >= +0.0 (so ``max(0.0, v)`` is ``v``, bit for bit); ``None`` for any other curve."""
    if not cv or not all(v > 0.0 or (v == 0.0 and math.copysign(1.0, v) > 0.0) for v in cv):
        return None  # NaN, a negative value or -0.0
    if not all(math.isfinite(v) for v in cv):
        return None
    p = cv.index(max(cv))
    if any(cv[k] > cv[k + 1] for k in range(p)) or any(cv[k] < cv[k + 1] for k in range(p, len(cv) - 1)):
        return None
    return p, [-v for v in cv[p + 1:]]


def run_rules(data, gate, dt, q0, dynamic, gain, input_signal, output_place, ir: RuleBaseIR):
    """:func:`fddcli.diagnose.loops.run_rules` in Python: data (B, T, D), gate (B, T), dt (B, T) -> (B, T, P)."""
    import numpy as np

    B, T, D = data.shape
    sample = Sample(ir)
    signal, place = input_signal.tolist(), output_place.tolist()
    g0, gains = q0.tolist(), gain.tolist()
    hist = np.empty((B, T, len(g0)))
    y = [0.0] * len(place)
    for b in range(B):
        q = list(g0)
        rows, opened, steps = data[b].tolist(), gate[b].tolist(), dt[b].tolist()
        for t in range(T):
            if opened[t]:
                row = rows[t]
                sample.infer([row[s] if s < D else q[s - D] for s in signal], y)
                for o, p in enumerate(place):
                    v = q[p] + gains[p] * y[o] * steps[t] if dynamic else y[o]
                    q[p] = 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)
            hist[b, t] = q
    return hist
