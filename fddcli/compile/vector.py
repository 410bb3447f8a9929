"""The rule kernel in numpy, every row at once: small inputs evaluate without loading numba.

:func:`infer_rows` computes what :func:`fddcli.compile.kernels.infer_batch`
computes, step by step in the same order (fuzzify with the same scalar
membership code, the first-literal AND shortcut, rules in the kernel's fired
order, max aggregation through per-curve strengths, the support window, the
centroid's four summation lanes), as arrays over the rows: the kernel's bits
(tests/test_compile_vector.py).  Loading numba and scipy costs about half a
second of CPU; over a few thousand rows this path costs less than that, so
:class:`~fddcli.compile.program.CompiledSystem` takes it for small inputs while
numba is not loaded.
"""
from __future__ import annotations

import math

import numpy as np

from .ir import RuleBaseIR
from .membership import hedge, membership


def _min(a, b):
    """Python's (and numba's) ``min(a, b)``: ``b`` only where ``b < a`` (a NaN ``a`` stays)."""
    return np.where(b < a, b, a)


def _max(a, b):
    """Python's (and numba's) ``max(a, b)``: ``b`` only where ``b > a``."""
    return np.where(b > a, b, a)


def _literals(ir: RuleBaseIR, X: np.ndarray) -> np.ndarray:
    """Literal memberships (n, T + Hn + 2): input terms, hedged propositions, constants 1 and 0."""
    n = X.shape[0]
    T, Hn = ir.term_input.shape[0], ir.hedged_term.shape[0]
    lit = np.empty((n, T + Hn + 2))
    for t in range(T):
        xv = X[:, ir.term_input[t]]
        if ir.term_shape[t] <= 1:  # trimf/trapmf: the kernel's ramp form, division as MATLAB rounds it
            a, b, c, d, wl, wr = ir.term_trap[t]
            with np.errstate(divide="ignore", invalid="ignore"):
                left = (xv - a) / wl if wl > 0.0 else np.where(xv > a, np.inf, -np.inf)
                right = (d - xv) / wr if wr > 0.0 else np.where(xv < d, np.inf, -np.inf)
            ramp = _min(1.0, _max(0.0, _min(left, right)))
            lit[:, t] = np.where((xv >= b) & (xv <= c), 1.0, ramp)
        else:
            p0, p1, p2, p3 = (float(v) for v in ir.term_params[t])
            code = int(ir.term_shape[t])
            lit[:, t] = [membership(code, v, p0, p1, p2, p3) for v in xv.tolist()]
    for i in range(Hn):
        m = lit[:, ir.hedged_term[i]].copy()
        for h in range(ir.hedged_codes.shape[1] - 1, -1, -1):
            code = int(ir.hedged_codes[i, h])
            if code:
                m = np.array([hedge(code, v) for v in m.tolist()])
        lit[:, T + i] = m
    lit[:, T + Hn] = 1.0
    lit[:, T + Hn + 1] = 0.0
    return lit


def _strengths(ir: RuleBaseIR, lit: np.ndarray) -> np.ndarray:
    """Firing strengths (n, R): AND/OR of the literals times the weight; an AND rule whose first
    literal is not positive is 0 (the kernel's shortcut, which also fixes its NaN behaviour)."""
    n, R = lit.shape[0], ir.rule_conn.shape[0]
    A, n_and = ir.rule_lits.shape[0], ir.first_rules.shape[0]
    w = np.zeros((n, R))
    if n_and:
        m0 = lit[:, ir.rule_lits[0, :n_and]]
        v = m0
        for a in range(1, A):
            m = lit[:, ir.rule_lits[a, :n_and]]
            v = _min(v, m) if ir.and_code == 0 else v * m
        w[:, :n_and] = np.where(m0 <= 0.0, 0.0, v * ir.rule_weight[:n_and])
    if R > n_and:
        v = np.zeros((n, R - n_and))
        for a in range(A):
            m = lit[:, ir.rule_lits[a, n_and:]]
            v = _max(v, m) if ir.or_code == 0 else v + m - v * m
        w[:, n_and:] = v * ir.rule_weight[n_and:]
    return w


def defuzzify_points(a: list, x: list, code: int) -> float:
    """:func:`fddcli.compile.kernels.defuzzify` of one window (Python floats: aggregate ``a`` over points ``x``),
    sums left to right; also :mod:`fddcli.compile.scalar`'s."""
    if code == 0:  # kernels.area_moment's four lanes: point k into lane k % 4, each summed in order
        n4 = len(a) - len(a) % 4
        t0 = t1 = t2 = t3 = m0 = m1 = m2 = m3 = 0.0
        for a0, a1, a2, a3, x0, x1, x2, x3 in zip(a[0:n4:4], a[1:n4:4], a[2:n4:4], a[3:n4:4],
                                                  x[0:n4:4], x[1:n4:4], x[2:n4:4], x[3:n4:4]):
            t0 += a0
            t1 += a1
            t2 += a2
            t3 += a3
            m0 += a0 * x0
            m1 += a1 * x1
            m2 += a2 * x2
            m3 += a3 * x3
        total, num = (t0 + t1) + (t2 + t3), (m0 + m1) + (m2 + m3)
        for k in range(n4, len(a)):
            total += a[k]
            num += a[k] * x[k]
        return num / total if total > 0.0 else math.nan
    total = 0.0
    for v in a:
        total += v
    if total <= 0.0:
        return math.nan
    if code == 1:
        run = 0.0
        for v, xv in zip(a, x):
            run += v
            if run >= total / 2.0:
                return xv
        return x[-1]
    peak = 0.0
    for v in a:
        if v > peak:
            peak = v
    at = [xv for v, xv in zip(a, x) if v == peak]
    if code == 2:
        s = 0.0
        for xv in at:
            s += xv
        return s / len(at) if at else math.nan
    best = math.nan
    for xv in at:
        if best != best or (code == 3 and abs(xv) < abs(best)) or (code == 4 and abs(xv) > abs(best)):
            best = xv
    return best


def infer_rows(ir: RuleBaseIR, X: np.ndarray) -> tuple[np.ndarray, int]:
    """Outputs (n, O) of inputs ``X`` (n, N) and how many rows had an output no rule fired for."""
    X = np.ascontiguousarray(X, dtype=np.float64)
    n, N = X.shape
    O, C = ir.n_outputs, ir.curve_output.shape[0]
    lit = _literals(ir, X)
    w = _strengths(ir, lit)
    fired = w > 0.0
    # the kernel's fired order: AND rules by first literal (the CSR order), then OR rules
    order = np.r_[ir.first_rules, np.arange(ir.first_rules.shape[0], ir.rule_conn.shape[0])].astype(np.int64)
    Y = np.empty((n, O))
    missing = np.zeros(n, dtype=bool)
    for o in range(O):
        cons = ir.rule_cons[:, o]
        if ir.sugeno:
            num, den = np.zeros(n), np.zeros(n)
            for r in order:
                c = cons[r]
                if c >= C:
                    continue
                z = np.full(n, ir.curve_coef[c, N])
                for i in range(N):
                    z = z + ir.curve_coef[c, i] * X[:, i]
                f = fired[:, r]
                num = np.where(f, num + w[:, r] * z, num)
                den = np.where(f, den + w[:, r], den)
            none = den == 0.0
            with np.errstate(divide="ignore", invalid="ignore"):
                y = num if ir.defuzz_code == 6 else num / den
            Y[:, o] = np.where(none, ir.out_default[o], y)
            missing |= none
            continue
        K = ir.universe.shape[1]
        agg = np.zeros((n, K))
        klo, khi = np.full(n, K), np.zeros(n, dtype=np.int64)
        if ir.agg_code == 0:
            s = np.zeros((n, C + 1))
            for r in order:
                c = cons[r]
                s[:, c] = np.where(fired[:, r], _max(s[:, c], w[:, r]), s[:, c])
            for c in range(C):
                if ir.curve_output[c] != o:
                    continue
                on = s[:, c] > 0.0
                lo, hi = ir.curve_lo[c], ir.curve_hi[c]
                klo, khi = np.where(on, np.minimum(klo, lo), klo), np.where(on, np.maximum(khi, hi), khi)
                cv = ir.curve_values[c, lo:hi]
                sc = s[:, c:c + 1]
                imp = sc * cv if ir.imp_code != 0 else _min(sc, cv)
                agg[:, lo:hi] = np.where(on[:, None], _max(agg[:, lo:hi], imp), agg[:, lo:hi])
        else:
            for r in order:
                c = cons[r]
                if c >= C:
                    continue
                f = fired[:, r]
                lo, hi = ir.curve_lo[c], ir.curve_hi[c]
                klo, khi = np.where(f, np.minimum(klo, lo), klo), np.where(f, np.maximum(khi, hi), khi)
                cv = ir.curve_values[c, lo:hi]
                wr = w[:, r:r + 1]
                v = _min(wr, cv) if ir.imp_code == 0 else wr * cv
                a = agg[:, lo:hi]
                a = a + v if ir.agg_code == 1 else a + v - a * v
                agg[:, lo:hi] = np.where(f[:, None], a, agg[:, lo:hi])
        xs = ir.universe[o]
        y = np.array([defuzzify_points(agg[k, klo[k]:khi[k]].tolist(), xs[klo[k]:khi[k]].tolist(), ir.defuzz_code)
                      if khi[k] > klo[k] else np.nan for k in range(n)])
        none = np.isnan(y)
        Y[:, o] = np.where(none, ir.out_default[o], y)
        missing |= none
    return Y, int(missing.sum())
