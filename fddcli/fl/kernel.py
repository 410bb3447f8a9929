"""Numba kernel: fuzzylite 8's ``Engine.process`` over the arrays of :class:`~fddcli.fl.lower.FlIR`.

One call runs the rows of ``X`` in order through one engine state (fuzzylite
evaluates a data set the same way: ``lock-previous`` and chained rules see
the previous row).  Per row, as ``fuzzylite.engine.Engine.process``:

1. inputs take the row's values (clipped to the range under ``lock-range``);
2. every output's list of activated terms is cleared;
3. each enabled rule block activates its rules with its activation method:
   a rule's degree is its weight times its antecedent (hedges, then the
   block's conjunction/disjunction over the postfix program; a proposition
   on an output reads that output's aggregated degree for the term so far);
   a triggered rule appends ``(term, hedged degree, implication)`` to each
   enabled output of its consequent (fuzzylite stores that degree with NaN
   and -inf as 0, inf as 1);
4. each enabled output is defuzzified — integral defuzzifiers sample the
   aggregate at ``resolution`` midpoints ``lo + (i + 1/2)(hi - lo)/N``,
   weighted ones take the activated terms grouped by term — then
   ``lock-previous``, ``default`` and ``lock-range`` apply.

Divisions and the other IEEE corner cases follow numpy (``error_model="numpy"``
and :mod:`fddcli.fl.ops`).

What makes it fast, without changing a result (bench/bench_rules.py; the
numbers are in docs/engine.md):

* each row fuzzifies every input term once and the propositions read those
  memberships by index (fuzzylite computes one per proposition; the values
  are the same, since no variable changes while the rules activate);
* in a row whose memberships are all in [0, 1], a conjunction chain is 0
  from its first proposition that is 0 (``t(0, mu) = 0`` for every t-norm),
  and under General activation the rules that could then add nothing are
  not visited when their first proposition is 0 (the index of
  :func:`derive`), as the MATLAB kernel skips AND rules by first literal;
* the terms of an integral defuzzifier's output that read no engine value
  (all but Linear and Function) are sampled once, at its midpoints
  (:func:`derive`), and the aggregate is built term by term from those
  curves: the same operations per point as fuzzylite, in its order;
* with Maximum aggregation and one Minimum or AlgebraicProduct implication
  the aggregate is ``max_t imp(s_t, mu_t(x))`` with ``s_t`` the largest
  degree of term ``t`` (both implications are monotone in the degree, also
  in floating point), so each term that fires is swept once, over its
  support, by the MATLAB kernel's :func:`~fddcli.compile.kernels.imply_max`,
  and the centroid is that kernel's :func:`~fddcli.compile.kernels.area_moment`.

Only the order of the centroid's sums differs from fuzzylite's (which
numpy sums pairwise): a few units in the last place.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from ..compile.kernels import area_moment, imply_max, mean_at
from .ops import (HEDGE_CODE, SNORM_CODE, TNORM_CODE, _div, _exp, _log, _pow, _sqrt, _trig, degree, fmax, fmin, hedge,
                  shape, snorm, tnorm, tsukamoto)

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_JIT)
def fn_value(ops, args, p0, plen, x, vals, stack):
    """Interpret a Function term's byte code at ``x`` (variables read from ``vals``)."""
    sp = 0
    for k in range(p0, p0 + plen):
        op = ops[k]
        if op == 0:
            stack[sp] = args[k]
            sp += 1
        elif op == 1:
            stack[sp] = vals[int(args[k])]
            sp += 1
        elif op == 2:
            stack[sp] = x
            sp += 1
        elif op == 3:
            stack[sp - 1] = -stack[sp - 1]
        elif op < 30:
            b = stack[sp - 1]
            a = stack[sp - 2]
            sp -= 1
            if op == 10:
                r = a + b
            elif op == 11:
                r = a - b
            elif op == 12:
                r = a * b
            elif op == 13:
                r = _div(a, b)
            elif op == 14:
                r = _pow(a, b)
            elif op == 20:
                r = 1.0 if a < b else 0.0
            elif op == 21:
                r = 1.0 if a <= b else 0.0
            elif op == 22:
                r = 1.0 if a > b else 0.0
            elif op == 23:
                r = 1.0 if a >= b else 0.0
            elif op == 24:
                r = 1.0 if a == b else 0.0
            else:
                r = 1.0 if a != b else 0.0
            stack[sp - 1] = r
        elif op <= 36:
            a = stack[sp - 1]
            if op == 30:
                r = _sqrt(a)
            elif op == 31:
                r = _exp(a)
            elif op == 32:
                r = _log(a)
            elif op == 33:
                r = _trig(0, a)
            elif op == 34:
                r = _trig(1, a)
            elif op == 35:
                r = _trig(2, a)
            else:
                r = abs(a)
            stack[sp - 1] = r
        elif op <= 38:
            b = stack[sp - 1]
            a = stack[sp - 2]
            sp -= 1
            stack[sp - 1] = fmin(a, b) if op == 37 else fmax(a, b)
        elif op == 41:
            a = stack[sp - 1]
            stack[sp - 1] = a if a != a else float((a > 0.0) - (a < 0.0))
        else:
            c = stack[sp - 1]
            b = stack[sp - 2]
            a = stack[sp - 3]
            sp -= 2
            if op == 39:
                stack[sp - 1] = fmin(fmax(a, b), c)
            else:
                stack[sp - 1] = b if a != 0.0 else c
    return stack[0]


@numba.njit(inline="always", **_JIT)
def _mu(t, x, terms, vals, fstack, n_in):
    """Membership of ``x`` in term ``t`` (Constant, Linear and Function read the engine's values).

    ``terms`` is ``ir[4:11]``, the term arrays, bound once outside the loops
    that call it: a call that copies the whole ``ir`` tuple costs ~30x more.
    """
    term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg = terms
    code = term_code[t]
    p0 = term_p0[t]
    if code == 11:
        return params[p0]
    if code == 12:
        s = 0.0
        for i in range(n_in):
            s += params[p0 + i] * vals[i]
        return s + params[p0 + n_in]
    if code == 22:
        return fn_value(fn_ops, fn_arg, p0, term_plen[t], x, vals, fstack)
    return shape(code, x, params, p0, term_plen[t], term_height[t])


@numba.njit(**_JIT)
def grouped(o, term, agg, a0, act_n, act_term, act_deg):
    """fuzzylite ``Aggregated.activation_degree``: the degrees of ``term`` aggregated (``none``: summed)."""
    code = agg if agg != 0 else 9
    found = False
    d = 0.0
    for k in range(a0, a0 + act_n[o]):
        if act_term[k] == term:
            if found:
                d = degree(snorm(code, d, act_deg[k]))
            else:
                d = act_deg[k]
                found = True
    return d


@numba.njit(**_JIT)
def _compare(code, a, b):
    if code == 0:
        return a < b
    if code == 1:
        return a <= b
    if code == 2:
        return a == b
    if code == 3:
        return a != b
    if code == 4:
        return a >= b
    return a > b


@numba.njit(**_JIT)
def _zero_safe(code):
    """Terms that are finite on every finite x (their spec checks exclude the degenerate parameters):
    an activated term of degree 0 then adds exactly nothing to the aggregate, whatever the norms."""
    return code <= 11 or code == 14 or code == 19 or code == 21


@numba.njit(**_JIT)
def _weighted(o, code, ir, ws, n_in):
    """Weighted average / sum over the activated terms grouped by term (Takagi-Sugeno or Tsukamoto)."""
    out_agg, out_tsukamoto, out_a0 = ir[36], ir[39], ir[42]
    terms = ir[4:11]
    term_code, term_height, term_p0, params = ir[4], ir[5], ir[6], ir[8]
    vals, act_term, act_deg, act_imp, act_n = ws[:5]
    fstack = ws[8]
    a0 = out_a0[o]
    na = act_n[o]
    if na == 0:
        return math.nan
    agg = out_agg[o] if out_agg[o] != 0 else 9
    ws_ = 0.0
    wsum = 0.0
    for k in range(a0, a0 + na):
        t = act_term[k]
        first = True
        for q in range(a0, k):
            if act_term[q] == t:
                first = False
                break
        if not first:
            continue
        w = act_deg[k]
        for q in range(k + 1, a0 + na):
            if act_term[q] == t:
                w = degree(snorm(agg, w, act_deg[q]))
        if out_tsukamoto[o] == 1:
            z = tsukamoto(term_code[t], w, params, term_p0[t], term_height[t])
        else:
            z = _mu(t, w, terms, vals, fstack, n_in)
        ws_ = ws_ + w * z
        wsum = wsum + w
    y = _div(ws_, wsum)
    return y * wsum if code == 6 else y


@numba.njit(**_JIT)
def _bisector(y, xs):
    """The midpoint where ``|cumulative area / total - 1/2|`` is smallest (fuzzylite's nancumsum); ``y`` is spent."""
    N = y.shape[0]
    total = 0.0
    for i in range(N):
        if y[i] == y[i]:
            total += y[i]
    run = 0.0
    best = math.inf
    nan_area = False
    for i in range(N):
        if y[i] == y[i]:
            run += y[i]
        a = abs(_div(run, total) - 0.5)
        y[i] = a
        if a != a:
            nan_area = True
        elif a < best:
            best = a
    return math.nan if nan_area else mean_at(y, xs, best)


@numba.njit(**_JIT)
def _maxima(y, xs, code):
    """Mean (2), smallest (3) or largest (4) of the midpoints where ``y`` peaks; NaN if a NaN or no peak > 0."""
    N = y.shape[0]
    ymax = -math.inf
    for i in range(N):
        if y[i] != y[i]:
            return math.nan
        if y[i] > ymax:
            ymax = y[i]
    if not ymax > 0.0:
        return math.nan
    if code == 2:
        return mean_at(y, xs, ymax)
    for j in range(N):
        i = j if code == 3 else N - 1 - j
        if y[i] == ymax:
            return xs[i]
    return math.nan


@numba.njit(**_JIT)
def process_rows(X, Y, ws, ir, derived):
    """Run every row of ``X`` (n, inputs) through the engine state ``ws``; outputs into ``Y`` (n, outputs).

    One function with every array bound once before the row loop: a call, or
    an inlined helper, that takes arrays costs a reference count per array
    and call, which was most of the time per row.
    """
    (var_lo, var_hi, var_lock, var_enabled, term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg,
     prop_var, prop_term, prop_h0, prop_hlen, hedges, ant_ops, rule_a0, rule_alen, rule_weight, rule_c0,
     rule_clen, conc_out, conc_term, conc_h0, conc_hlen, block_enabled, block_and, block_or, block_imp, block_act,
     block_act_n, block_act_thr, block_act_cmp, block_r0, block_rlen, out_agg, out_defuzz, out_res,
     out_tsukamoto, out_default, out_lock_prev, out_a0, term_var, term_curve, out_imp, rule_chain, out_read) = ir
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack, tmu, ybuf, cbuf, strength, visit = ws
    xs_all, curves, curve_lo, curve_hi, out_fast, skip_ptr, skip_rules, rest_ptr, rest_rules = derived
    terms = ir[4:11]
    n_in = X.shape[1]
    n_out = Y.shape[1]
    n_in_terms = 0  # the inputs' terms come first
    while n_in_terms < term_var.shape[0] and term_var[n_in_terms] < n_in:
        n_in_terms += 1
    for row in range(X.shape[0]):
        # 1. inputs
        for i in range(n_in):
            v = X[row, i]
            if var_lock[i] == 1 and v == v:
                v = min(max(v, var_lo[i]), var_hi[i])
            vals[i] = v
        # no value changes while the rules activate: each input term is fuzzified once
        unit = True  # every input membership in [0, 1] (no NaN)
        for t in range(n_in_terms):
            code = term_code[t]
            if code == 11 or code == 12 or code == 22:
                mu = _mu(t, vals[term_var[t]], terms, vals, fstack, n_in)
            else:
                mu = shape(code, vals[term_var[t]], params, term_p0[t], term_plen[t], term_height[t])
            tmu[t] = mu
            unit = unit and mu >= 0.0 and mu <= 1.0
        # 2. activated terms cleared; 3. rule blocks
        for o in range(n_out):
            act_n[o] = 0
        for b in range(block_enabled.shape[0]):
            if block_enabled[b] == 0:
                continue
            and_c, or_c, imp, act = block_and[b], block_or[b], block_imp[b], block_act[b]
            r0, n = block_r0[b], block_rlen[b]
            # the rules to visit, in order: all of them, unless (General activation, memberships in [0, 1])
            # a rule of ``derived``'s index can be left out when its first proposition's term is 0
            if act == 0 and unit:
                n = 0
                for j in range(rest_ptr[b], rest_ptr[b + 1]):
                    visit[n] = rest_rules[j]
                    n += 1
                for t in range(n_in_terms):
                    if tmu[t] > 0.0:
                        for j in range(skip_ptr[b * n_in_terms + t], skip_ptr[b * n_in_terms + t + 1]):
                            visit[n] = skip_rules[j]
                            n += 1
            else:
                for j in range(n):
                    visit[j] = r0 + n - 1 - j if act == 2 else r0 + j
            # General, First, Last, Threshold: each rule's degree sees the terms activated before it;
            # Highest, Lowest, Proportional: every degree first (steps 0..n-1), then the picks (steps n..)
            m = 0
            total = 0.0
            done = 0
            n_pick = 0
            for step in range(2 * n):
                if step < n:
                    r = visit[step]
                    sp = 0  # Rule.activate_with: weight times the antecedent's postfix program
                    chain = unit and rule_chain[r] == 1
                    for k in range(rule_a0[r], rule_a0[r] + rule_alen[r]):
                        op = ant_ops[k]
                        if op >= 0:
                            if chain and sp == 1 and stack[0] == 0.0:  # the rest of the chain keeps it 0
                                break
                            v = prop_var[op]
                            h0 = prop_h0[op]
                            hl = prop_hlen[op]
                            if var_enabled[v] == 0:
                                mu = 0.0
                            else:
                                if hl > 0 and hedges[h0 + hl - 1] == 6:  # 'any'
                                    mu = math.nan
                                elif v < n_in:
                                    mu = tmu[prop_term[op]]
                                else:  # a chained output: its aggregated degree for the term so far
                                    mu = grouped(v - n_in, prop_term[op], out_agg[v - n_in], out_a0[v - n_in],
                                                 act_n, act_term, act_deg)
                                for h in range(h0 + hl - 1, h0 - 1, -1):
                                    mu = hedge(hedges[h], mu)
                            stack[sp] = mu
                            sp += 1
                        else:
                            sp -= 1
                            stack[sp - 1] = (tnorm(and_c, stack[sp - 1], stack[sp]) if op == -1
                                             else snorm(or_c, stack[sp - 1], stack[sp]))
                    d = rule_weight[r] * stack[0]
                    if act >= 4:
                        rule_deg[r] = d
                        if d > 0.0:
                            picked[m] = r
                            m += 1
                            total += d
                        if step == n - 1:
                            n_pick = m if act == 6 else min(block_act_n[b], m)
                        continue
                    if act == 3 and not _compare(block_act_cmp[b], d, block_act_thr[b]):
                        continue
                    if (act == 1 or act == 2) and not (done < block_act_n[b] and d > 0.0 and d >= block_act_thr[b]):
                        continue
                else:
                    q = step - n
                    if q >= n_pick:
                        break
                    if act == 6:  # Proportional
                        r = picked[q]
                        d = rule_deg[r] / total
                    else:  # Highest, Lowest: ties keep the earlier rule (heapq order of (degree, index))
                        best = -1
                        for j in range(m):
                            if picked[j] >= 0 and (best < 0 or (rule_deg[picked[j]] > rule_deg[picked[best]]
                                                                if act == 4 else
                                                                rule_deg[picked[j]] < rule_deg[picked[best]])):
                                best = j
                        r = picked[best]
                        picked[best] = -1
                        d = rule_deg[r]
                # Consequent.modify: the hedged degree to each enabled output (hedges carry on)
                done += 1
                for c in range(rule_c0[r], rule_c0[r] + rule_clen[r]):
                    o = conc_out[c]
                    if var_enabled[n_in + o] == 0:
                        continue
                    for h in range(conc_h0[c] + conc_hlen[c] - 1, conc_h0[c] - 1, -1):
                        d = hedge(hedges[h], d)
                    dk = degree(d)
                    if dk == 0.0 and out_fast[o] == 1 and out_read[o] == 0:  # adds nothing (see step 4)
                        continue
                    k = out_a0[o] + act_n[o]
                    act_term[k] = conc_term[c]
                    act_deg[k] = dk
                    act_imp[k] = imp
                    act_n[o] += 1
        # 4. outputs
        for o in range(n_out):
            s = n_in + o
            if var_enabled[s] == 0:
                Y[row, o] = vals[s]
                continue
            code = out_defuzz[o]
            a0 = out_a0[o]
            na = act_n[o]
            if code >= 5:
                value = _weighted(o, code, ir, ws, n_in)
            else:
                N = out_res[o]
                for i in range(N):
                    ybuf[i] = 0.0
                if out_fast[o] == 1:  # max_t imp(s_t, mu_t): each term once, at its largest degree, on its support
                    for k in range(a0, a0 + na):
                        strength[act_term[k]] = 0.0
                    for k in range(a0, a0 + na):
                        if act_deg[k] > strength[act_term[k]]:
                            strength[act_term[k]] = act_deg[k]
                    for k in range(a0, a0 + na):
                        t = act_term[k]
                        st = strength[t]
                        if st > 0.0:  # a degree <= 0 implies a curve >= 0 to at most 0: the aggregate (>= 0) stays
                            strength[t] = 0.0
                            c = term_curve[t]
                            imply_max(ybuf[curve_lo[c]:curve_hi[c]], curves[c, curve_lo[c]:curve_hi[c]], st,
                                      out_imp[o] == 2)
                else:  # fuzzylite's order: y = S(y, I(d_k, mu_k(x))) over the activated terms k, term by term
                    agg = out_agg[o]
                    for k in range(a0, a0 + na):
                        t = act_term[k]
                        dk = act_deg[k]
                        ik = act_imp[k]
                        if dk == 0.0 and _zero_safe(term_code[t]):  # t(0, mu) = 0 and s(y, 0) = y: every norm
                            continue
                        c = term_curve[t]
                        if c < 0:
                            for i in range(N):
                                cbuf[i] = _mu(t, xs_all[o, i], terms, vals, fstack, n_in)
                            for i in range(N):
                                ybuf[i] = snorm(agg, ybuf[i], tnorm(ik, dk, cbuf[i]))
                        else:
                            for i in range(N):
                                ybuf[i] = snorm(agg, ybuf[i], tnorm(ik, dk, curves[c, i]))
                if code == 0:  # centroid
                    area, moment = area_moment(ybuf[:N], xs_all[o, :N])
                    value = _div(moment, area)
                elif code == 1:
                    value = _bisector(ybuf[:N], xs_all[o, :N])
                else:
                    value = _maxima(ybuf[:N], xs_all[o, :N], code)
            previous = vals[s]
            if out_lock_prev[o] == 1 and value != value:
                value = previous
            if out_default[o] == out_default[o] and value != value:
                value = out_default[o]
            if var_lock[s] == 1 and value == value:
                value = min(max(value, var_lo[s]), var_hi[s])
            vals[s] = value
            Y[row, o] = value


@numba.njit(**_JIT)
def _sample(xs, curves, ir, vals, fstack, n_in):
    """Each output's midpoints into ``xs`` and the sampled terms (``term_curve >= 0``) at them into ``curves``."""
    var_lo, var_hi = ir[0], ir[1]
    terms = ir[4:11]
    out_res, term_var, term_curve = ir[38], ir[43], ir[44]
    for o in range(out_res.shape[0]):
        lo = var_lo[n_in + o]
        dx = (var_hi[n_in + o] - lo) / out_res[o]
        for i in range(out_res[o]):
            xs[o, i] = lo + (i + 0.5) * dx
    for t in range(term_curve.shape[0]):
        c = term_curve[t]
        if c >= 0:
            o = term_var[t] - n_in
            for i in range(out_res[o]):
                curves[c, i] = _mu(t, xs[o, i], terms, vals, fstack, n_in)


def derive(ir) -> tuple:
    """The ``derived`` argument of the kernel: arrays computed once per engine from ``ir``.

    Returns ``(xs, curves, curve_lo, curve_hi, out_fast, skip_ptr,
    skip_rules, rest_ptr, rest_rules)``:

    * ``xs`` (O, K): each output's midpoints ``lo + (i + 1/2)(hi - lo)/N``;
    * ``curves`` (C, K): the terms with ``ir.term_curve >= 0`` sampled there
      by the kernel's own membership code, and their non-zero supports
      ``[curve_lo, curve_hi)``;
    * ``out_fast`` (O,): 1 when the aggregate is ``max_t imp(s_t, mu_t)``
      exactly (Maximum aggregation, an integral defuzzifier, one Minimum or
      AlgebraicProduct implication, every term sampled, finite and >= 0):
      an activated term of degree 0 then adds nothing, and the kernel does
      not store it unless a proposition reads the output;
    * the rules of each General block that add nothing when their first
      proposition's input term is 0 in a row whose memberships are all in
      [0, 1] (``rule_chain``, the first proposition unhedged, every
      conclusion on an output that stores no 0 and hedged only by hedges
      that keep 0 at 0), indexed by block and that term: block ``b``, term
      ``t`` has ``skip_rules[skip_ptr[b*Ti + t]:skip_ptr[b*Ti + t + 1]]``
      (``Ti`` input terms); ``rest_rules[rest_ptr[b]:rest_ptr[b + 1]]`` are
      the block's other rules, in order.  Visiting those first and then the
      indexed ones of the non-zero terms gives the same aggregates: the
      indexed rules touch only outputs whose aggregate does not depend on
      the order and that no proposition reads.
    """
    n_in, n_out = ir.n_inputs, ir.n_outputs
    K = max(int(ir.out_res.max()) if ir.out_res.size else 1, 1)
    C = int(ir.term_curve.max()) + 1 if ir.term_curve.size else 0
    xs = np.zeros((max(n_out, 1), K))
    curves = np.zeros((max(C, 1), K))
    _sample(xs, curves, ir.arrays(), np.zeros(ir.var_lo.shape[0]), np.zeros(1), n_in)
    curve_lo = np.zeros(max(C, 1), dtype=np.int64)
    curve_hi = np.zeros(max(C, 1), dtype=np.int64)
    good = np.zeros(max(C, 1), dtype=bool)
    for t in np.flatnonzero(ir.term_curve >= 0):
        c = ir.term_curve[t]
        row = curves[c, :ir.out_res[ir.term_var[t] - n_in]]
        nz = np.flatnonzero(row != 0.0)
        curve_lo[c], curve_hi[c] = (nz[0], nz[-1] + 1) if nz.size else (0, 0)
        good[c] = bool(np.all(np.isfinite(row) & (row >= 0.0)))
    out_fast = np.zeros(max(n_out, 1), dtype=np.int64)
    for o in range(n_out):
        mine = ir.term_curve[ir.term_var == n_in + o]
        out_fast[o] = int(ir.out_agg[o] == SNORM_CODE["max"] and ir.out_defuzz[o] < 5
                          and ir.out_imp[o] in (TNORM_CODE["min"], TNORM_CODE["prod"])
                          and bool(np.all(mine >= 0)) and bool(np.all(good[mine])))
    n_terms = int(np.count_nonzero(ir.term_var < n_in))
    keeps_zero = {HEDGE_CODE[h] for h in ("very", "somewhat", "seldom", "extremely")}
    B = ir.block_r0.shape[0]
    skip: list[list[int]] = [[] for _ in range(B * n_terms)]
    rest: list[list[int]] = [[] for _ in range(B)]
    for b in range(B):
        for r in range(ir.block_r0[b], ir.block_r0[b] + ir.block_rlen[b]):
            first = ir.ant_ops[ir.rule_a0[r]] if ir.rule_alen[r] else -1
            concs = range(ir.rule_c0[r], ir.rule_c0[r] + ir.rule_clen[r])
            ok = (ir.block_act[b] == 0 and ir.rule_chain[r] == 1 and ir.prop_hlen[first] == 0
                  and ir.var_enabled[ir.prop_var[first]] == 1
                  and all(ir.var_enabled[n_in + ir.conc_out[c]] == 0
                          or (out_fast[ir.conc_out[c]] == 1 and ir.out_read[ir.conc_out[c]] == 0
                              and set(ir.hedges[ir.conc_h0[c]:ir.conc_h0[c] + ir.conc_hlen[c]]) <= keeps_zero)
                          for c in concs))
            (skip[b * n_terms + ir.prop_term[first]] if ok else rest[b]).append(r)

    def csr(lists):
        ptr = np.zeros(len(lists) + 1, dtype=np.int64)
        ptr[1:] = np.cumsum([len(x) for x in lists])
        flat = np.array([r for x in lists for r in x], dtype=np.int64)
        return ptr, flat if flat.size else np.zeros(1, dtype=np.int64)

    return (xs, curves, curve_lo, curve_hi, out_fast) + csr(skip) + csr(rest)


def process(ir, X, ws=None) -> np.ndarray:
    """Outputs (n, outputs) of ``ir`` (a :class:`~fddcli.fl.lower.FlIR`) for the rows of ``X`` (n, inputs).

    ``ws`` is the engine state (``ir.state()``, fresh by default) and is
    updated, so consecutive calls continue one run.
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    Y = np.empty((X.shape[0], ir.n_outputs))
    ws = ir.state() if ws is None else ws
    process_rows(X, Y, ws, ir.arrays(), ir.derived)
    return Y
