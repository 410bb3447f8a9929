"""Numba-compiled fuzzy inference over the arrays of :class:`RuleBaseIR`.

The kernel evaluates one sample in O(T + R·A + O·C·K) scalar steps with no
allocation; the batch kernel loops it over samples.  What makes it fast (the
issue's target is >= 1e6 samples/s for the 73-rule motor base; docs/engine.md
has the measurements):

* inputs are fuzzified once per term (trimf/trapmf branch-free) and rules
  read the memberships by index;
* an AND rule is 0 as soon as one literal is, so only the AND rules whose
  first literal is non-zero are evaluated (a CSR index by first literal);
* with ``max`` aggregation the aggregated output is
  ``max_r imp(w_r, mu_c(r)(x_k)) = max_c imp(s_c, mu_c(x_k))`` with
  ``s_c = max_{r: c(r)=c} w_r`` (``imp`` is monotone in its first argument),
  so the universe is swept once per firing consequent curve, not once per
  rule, and only over the union of those curves' supports, in zero-based
  loops over slices that LLVM vectorises.

Semantics are MATLAB's ``evalfis`` (see :mod:`fddcli.compile.reference`, the
slow interpreter the tests compare against).
"""
from __future__ import annotations

from .blas import blas_without_linalg

blas_without_linalg()  # before numba's first compiled call

import numba  # noqa: E402
import numpy as np  # noqa: E402

from .membership import hedge, jit_ready, membership  # noqa: E402

jit_ready()

@numba.njit(cache=True, nogil=True)
def area_moment(agg, xs):
    """``(sum agg, sum agg * xs)``: area and first moment of a sampled output.

    Summed in four fixed lanes (point ``k`` into lane ``k % 4``, the lanes added
    pairwise, the last ``K % 4`` points after them in order), without fast-math:
    the same bits on every CPU and numba version, where letting LLVM reassociate
    the sums made them follow the host's SIMD width (docs/reproducibility.md);
    as fast over the motor rule bases.  :mod:`fddcli.compile.vector` sums the same way.
    """
    K = xs.shape[0]
    t0 = t1 = t2 = t3 = 0.0
    m0 = m1 = m2 = m3 = 0.0
    n4 = K - K % 4
    for k in range(0, n4, 4):
        t0 += agg[k]
        t1 += agg[k + 1]
        t2 += agg[k + 2]
        t3 += agg[k + 3]
        m0 += agg[k] * xs[k]
        m1 += agg[k + 1] * xs[k + 1]
        m2 += agg[k + 2] * xs[k + 2]
        m3 += agg[k + 3] * xs[k + 3]
    total = (t0 + t1) + (t2 + t3)
    num = (m0 + m1) + (m2 + m3)
    for k in range(n4, K):
        total += agg[k]
        num += agg[k] * xs[k]
    return total, num


@numba.njit(cache=True, nogil=True)
def mean_at(agg, xs, value):
    """Mean of the points ``xs`` where ``agg == value``, summed in order (NaN where there is none).

    The mean of maxima here and fuzzylite's mean of maxima and bisector ties
    (:mod:`fddcli.fl.kernel`).
    """
    s = 0.0
    n = 0
    for k in range(xs.shape[0]):
        if agg[k] == value:
            s += xs[k]
            n += 1
    return s / n if n > 0 else np.nan


@numba.njit(cache=True, nogil=True)
def defuzzify(agg, xs, code):
    """Discrete defuzzification of an aggregated output (MATLAB ``defuzz``).

    The centroid sums in four fixed lanes (:func:`area_moment`); the bisector
    accumulates in order, as MATLAB does, so ties fall on the same point.
    """
    K = xs.shape[0]
    if code == 0:  # centroid
        total, num = area_moment(agg, xs)
        return num / total if total > 0.0 else np.nan
    total = 0.0
    for k in range(K):
        total += agg[k]
    if total <= 0.0:
        return np.nan
    if code == 1:  # bisector: first point where the running area reaches half
        run = 0.0
        for k in range(K):
            run += agg[k]
            if run >= total / 2.0:
                return xs[k]
        return xs[K - 1]
    peak = 0.0
    for k in range(K):
        if agg[k] > peak:
            peak = agg[k]
    if code == 2:  # mean of maxima
        return mean_at(agg, xs, peak)
    best = np.nan
    for k in range(K):
        if agg[k] == peak:
            if best != best:
                best = xs[k]
            elif code == 3 and abs(xs[k]) < abs(best):  # som: smallest |x| (MATLAB)
                best = xs[k]
            elif code == 4 and abs(xs[k]) > abs(best):  # lom: largest |x| (MATLAB)
                best = xs[k]
    return best


@numba.njit(cache=True, nogil=True, inline="always")
def imply_max(a, cv, s, prod):
    """``a = max(a, imp(s, cv))`` pointwise: a consequent curve implied by strength ``s`` and max-aggregated.

    ``a`` and ``cv`` are equal-length slices of the aggregate and of the
    curve sampled on the universe; ``imp`` is ``min`` (Mamdani, max-min
    composition) or, when ``prod``, the product (max-product).  The MATLAB
    kernel and the fuzzylite kernel (Maximum with Minimum or AlgebraicProduct)
    both sweep with it; zero-based loops over slices, which LLVM vectorises.
    """
    if prod:
        for k in range(a.shape[0]):
            a[k] = max(a[k], s * cv[k])
    else:
        for k in range(a.shape[0]):
            a[k] = max(a[k], min(s, cv[k]))


@numba.njit(cache=True, nogil=True)
def _zero(a):
    """Set a 1-D slice to 0 (zero-based loop: vectorised)."""
    for k in range(a.shape[0]):
        a[k] = 0.0


@numba.njit(cache=True, nogil=True, inline="always")
def infer_one(x, y, ws, rb):
    """Infer one sample ``x`` (N,) into ``y`` (O,); returns how many outputs got no rule.

    ``ws`` is ``RuleBaseIR.workspace()`` (literal memberships, firing
    strengths, per-curve strengths, aggregated output, fired-rule list) and
    ``rb`` is ``RuleBaseIR.arrays()``.  Firing strength = AND/OR of the
    antecedent memberships times the rule weight (MATLAB); an output no rule
    fires for takes its range midpoint.  Inlined (numba IR) into its callers:
    passing two tuples of arrays per call otherwise costs about 10 % of a sample.
    """
    (and_code, or_code, imp_code, agg_code, defuzz_code, sugeno,
     term_input, term_shape, term_params, hedged_term, hedged_codes,
     rule_lits, rule_conn, rule_weight, rule_cons,
     curve_output, curve_values, curve_lo, curve_hi, curve_coef,
     universe, out_default, first_ptr, first_rules, term_trap) = rb
    lit, w, s, agg, fired_idx = ws
    T = term_input.shape[0]
    for t in range(T):
        xv = x[term_input[t]]
        if term_shape[t] <= 1:
            # trimf/trapmf: 1 on [b, c], else the lower ramp clipped at 0; a shoulder
            # (zero width) is a vertical ramp; dividing (not multiplying by a
            # reciprocal) keeps MATLAB's rounding.  The width tests are the same
            # for every sample, so they predict perfectly.
            a, b, c, d = term_trap[t, 0], term_trap[t, 1], term_trap[t, 2], term_trap[t, 3]
            wl, wr = term_trap[t, 4], term_trap[t, 5]
            left = (xv - a) / wl if wl > 0.0 else (np.inf if xv > a else -np.inf)
            right = (d - xv) / wr if wr > 0.0 else (np.inf if xv < d else -np.inf)
            ramp = min(1.0, max(0.0, min(left, right)))
            lit[t] = 1.0 if (xv >= b and xv <= c) else ramp
        else:
            lit[t] = membership(term_shape[t], xv, term_params[t, 0],
                                term_params[t, 1], term_params[t, 2], term_params[t, 3])
    Hn = hedged_term.shape[0]
    H = hedged_codes.shape[1]
    for i in range(Hn):
        m = lit[hedged_term[i]]
        for h in range(H - 1, -1, -1):
            if hedged_codes[i, h] != 0:
                m = hedge(hedged_codes[i, h], m)
        lit[T + i] = m
    lit[T + Hn] = 1.0  # pads AND rules
    lit[T + Hn + 1] = 0.0  # pads OR rules
    R = rule_conn.shape[0]
    A = rule_lits.shape[0]
    n_and = first_rules.shape[0]
    # AND rules: an AND is 0 as soon as one literal is, so only the rules whose
    # first literal is non-zero are evaluated (found through the first-literal
    # index); with partition-like terms that is a small fraction of the table
    for r in range(n_and):
        w[r] = 0.0
    n_fired = 0
    for slot in range(first_ptr.shape[0] - 1):
        m0 = lit[slot]
        if m0 <= 0.0:
            continue
        for j in range(first_ptr[slot], first_ptr[slot + 1]):
            r = first_rules[j]
            v = m0
            if and_code == 0:
                for a in range(1, A):
                    v = min(v, lit[rule_lits[a, r]])
            else:
                for a in range(1, A):
                    v *= lit[rule_lits[a, r]]
            v *= rule_weight[r]
            w[r] = v
            if v > 0.0:
                fired_idx[n_fired] = r
                n_fired += 1
    for r in range(n_and, R):
        if or_code == 0:
            v = 0.0
            for a in range(A):
                v = max(v, lit[rule_lits[a, r]])
        else:
            v = 0.0
            for a in range(A):
                m = lit[rule_lits[a, r]]
                v = v + m - v * m
        v *= rule_weight[r]
        w[r] = v
        if v > 0.0:
            fired_idx[n_fired] = r
            n_fired += 1
    O = y.shape[0]
    C = curve_output.shape[0]
    missing = 0
    for o in range(O):
        if sugeno == 1:
            num = 0.0
            den = 0.0
            for f in range(n_fired):
                r = fired_idx[f]
                c = rule_cons[r, o]
                if c >= C:
                    continue
                z = curve_coef[c, x.shape[0]]
                for i in range(x.shape[0]):
                    z += curve_coef[c, i] * x[i]
                num += w[r] * z
                den += w[r]
            if den == 0.0:
                y[o] = out_default[o]
                missing += 1
            elif defuzz_code == 6:
                y[o] = num
            else:
                y[o] = num / den
            continue
        # the aggregated output can be non-zero only on the union [klo, khi) of the
        # supports of the curves that fire; sweep, zero and defuzzify only there
        klo = universe.shape[1]
        khi = 0
        if agg_code == 0:
            for c in range(C + 1):
                s[c] = 0.0
            for f in range(n_fired):
                r = fired_idx[f]
                c = rule_cons[r, o]
                s[c] = max(s[c], w[r])
            for c in range(C):
                if s[c] > 0.0 and curve_output[c] == o:
                    klo = min(klo, curve_lo[c])
                    khi = max(khi, curve_hi[c])
            _zero(agg[klo:khi])
            for c in range(C):
                if s[c] <= 0.0 or curve_output[c] != o:
                    continue
                # zero-based loops over slices: no negative-index checks, so LLVM
                # vectorises them (about 6x faster than range(lo, hi) indexing)
                imply_max(agg[curve_lo[c]:curve_hi[c]], curve_values[c, curve_lo[c]:curve_hi[c]], s[c], imp_code != 0)
        else:
            for f in range(n_fired):
                c = rule_cons[fired_idx[f], o]
                if c < C:
                    klo = min(klo, curve_lo[c])
                    khi = max(khi, curve_hi[c])
            _zero(agg[klo:khi])
            for f in range(n_fired):
                r = fired_idx[f]
                c = rule_cons[r, o]
                if c >= C:
                    continue
                a = agg[curve_lo[c]:curve_hi[c]]
                cv = curve_values[c, curve_lo[c]:curve_hi[c]]
                wr = w[r]
                for k in range(a.shape[0]):
                    v = min(wr, cv[k]) if imp_code == 0 else wr * cv[k]
                    if agg_code == 1:
                        a[k] += v
                    else:
                        a[k] = a[k] + v - a[k] * v
        out = defuzzify(agg[klo:khi], universe[o, klo:khi], defuzz_code) if khi > klo else np.nan
        if out != out:
            y[o] = out_default[o]
            missing += 1
        else:
            y[o] = out
    return missing


@numba.njit(cache=True, nogil=True)
def infer_batch(X, Y, ws, rb):
    """Infer every row of ``X`` (n, N) into ``Y`` (n, O); returns how many rows had an
    output that no rule fired for."""
    missing = 0
    for i in range(X.shape[0]):
        if infer_one(X[i], Y[i], ws, rb) > 0:
            missing += 1
    return missing


_KERNELS = {"infer_one": infer_one, "infer_batch": infer_batch, "defuzzify": defuzzify}


def kernel(name: str):
    """The compiled kernel ``infer_one``, ``infer_batch`` or ``defuzzify`` (numba dispatchers).

    ``infer_one(x, y, ws, rb)`` can be called from other numba code (the
    recurrent diagnosers) with ``ws = ir.workspace()`` and ``rb = ir.arrays()``.
    """
    return _KERNELS[name]
