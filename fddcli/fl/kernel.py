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
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .ops import _div, _exp, _log, _pow, _sqrt, _trig, degree, fmax, fmin, hedge, shape, snorm, tnorm, tsukamoto

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_JIT)
def fn_eval(ops, args, p0, plen, x, vals, stack):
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


@numba.njit(**_JIT)
def term_mu(t, x, ir, vals, fstack, n_in):
    """Membership of ``x`` in term ``t`` (Constant, Linear and Function read the engine's values)."""
    return _mu(t, x, ir[4], ir[5], ir[6], ir[7], ir[8], ir[9], ir[10], vals, fstack, n_in)


@numba.njit(inline="always", **_JIT)
def _mu(t, x, term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg, vals, fstack, n_in):
    # the term arrays are passed one by one: a call that copies the whole ``ir`` tuple costs ~30x more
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
        return fn_eval(fn_ops, fn_arg, p0, term_plen[t], x, vals, fstack)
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
def rule_degree(r, and_code, or_code, ir, ws, n_in):
    """Weight times the antecedent's degree (``Rule.activate_with``)."""
    var_enabled = ir[3]
    prop_var, prop_term, prop_h0, prop_hlen, hedges, ant_ops, rule_a0, rule_alen, rule_weight = (
        ir[11], ir[12], ir[13], ir[14], ir[15], ir[16], ir[17], ir[18], ir[19])
    out_agg, out_a0 = ir[36], ir[42]
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack = ws
    sp = 0
    for k in range(rule_a0[r], rule_a0[r] + rule_alen[r]):
        op = ant_ops[k]
        if op >= 0:
            v = prop_var[op]
            h0 = prop_h0[op]
            hl = prop_hlen[op]
            if var_enabled[v] == 0:
                m = 0.0
            else:
                if hl > 0 and hedges[h0 + hl - 1] == 6:  # 'any'
                    m = math.nan
                elif v < n_in:
                    m = term_mu(prop_term[op], vals[v], ir, vals, fstack, n_in)
                else:
                    o = v - n_in
                    m = grouped(o, prop_term[op], out_agg[o], out_a0[o], act_n, act_term, act_deg)
                for h in range(h0 + hl - 1, h0 - 1, -1):
                    m = hedge(hedges[h], m)
            stack[sp] = m
            sp += 1
        else:
            b = stack[sp - 1]
            a = stack[sp - 2]
            sp -= 1
            stack[sp - 1] = tnorm(and_code, a, b) if op == -1 else snorm(or_code, a, b)
    return rule_weight[r] * stack[0]


@numba.njit(**_JIT)
def trigger(r, deg, imp, ir, ws, n_in):
    """``Consequent.modify``: append the hedged degree to each enabled output (hedges carry on)."""
    var_enabled, hedges = ir[3], ir[15]
    rule_c0, rule_clen, conc_out, conc_term, conc_h0, conc_hlen = ir[20], ir[21], ir[22], ir[23], ir[24], ir[25]
    out_a0 = ir[42]
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack = ws
    for c in range(rule_c0[r], rule_c0[r] + rule_clen[r]):
        o = conc_out[c]
        if var_enabled[n_in + o] == 0:
            continue
        for h in range(conc_h0[c] + conc_hlen[c] - 1, conc_h0[c] - 1, -1):
            deg = hedge(hedges[h], deg)
        k = out_a0[o] + act_n[o]
        act_term[k] = conc_term[c]
        act_deg[k] = degree(deg)
        act_imp[k] = imp
        act_n[o] += 1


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
def activate(b, ir, ws, n_in):
    """``RuleBlock.activate`` with the block's activation method."""
    (block_enabled, block_and, block_or, block_imp, block_act, block_act_n, block_act_thr, block_act_cmp,
     block_r0, block_rlen) = ir[26:36]
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack = ws
    and_c, or_c, imp, act = block_and[b], block_or[b], block_imp[b], block_act[b]
    r0, n = block_r0[b], block_rlen[b]
    if act == 0:  # General
        for r in range(r0, r0 + n):
            trigger(r, rule_degree(r, and_c, or_c, ir, ws, n_in), imp, ir, ws, n_in)
    elif act == 1 or act == 2:  # First, Last
        done = 0
        for j in range(n):
            r = r0 + j if act == 1 else r0 + n - 1 - j
            d = rule_degree(r, and_c, or_c, ir, ws, n_in)
            if done < block_act_n[b] and d > 0.0 and d >= block_act_thr[b]:
                trigger(r, d, imp, ir, ws, n_in)
                done += 1
    elif act == 3:  # Threshold
        for r in range(r0, r0 + n):
            d = rule_degree(r, and_c, or_c, ir, ws, n_in)
            if _compare(block_act_cmp[b], d, block_act_thr[b]):
                trigger(r, d, imp, ir, ws, n_in)
    else:  # Highest, Lowest, Proportional: every degree first, then the triggers
        m = 0
        total = 0.0
        for r in range(r0, r0 + n):
            d = rule_degree(r, and_c, or_c, ir, ws, n_in)
            rule_deg[r] = d
            if d > 0.0:
                picked[m] = r
                m += 1
                total += d
        if act == 6:
            for j in range(m):
                r = picked[j]
                trigger(r, rule_deg[r] / total, imp, ir, ws, n_in)
        else:
            for _ in range(min(block_act_n[b], m)):
                best = -1
                for j in range(m):
                    r = picked[j]
                    if r < 0:
                        continue
                    if best < 0:
                        best = j
                        continue
                    rb = picked[best]
                    better = rule_deg[r] > rule_deg[rb] if act == 4 else rule_deg[r] < rule_deg[rb]
                    if better:  # ties keep the earlier rule (heapq order of (degree, index))
                        best = j
                r = picked[best]
                picked[best] = -1
                trigger(r, rule_deg[r], imp, ir, ws, n_in)


@numba.njit(**_JIT)
def _zero_safe(code):
    """Terms that are finite on every finite x (their spec checks exclude the degenerate parameters):
    an activated term of degree 0 then adds exactly nothing to the aggregate, whatever the norms."""
    return code <= 11 or code == 14 or code == 19 or code == 21


@numba.njit(**_JIT)
def defuzzify(o, ir, ws, n_in, ybuf, live):
    """The output's crisp value from its activated terms (NaN when undefined)."""
    var_lo, var_hi = ir[0], ir[1]
    out_agg, out_defuzz, out_res, out_tsukamoto, out_a0 = ir[36], ir[37], ir[38], ir[39], ir[42]
    term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg = ir[4], ir[5], ir[6], ir[7], ir[8], ir[9], ir[10]
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack = ws
    a0 = out_a0[o]
    na = act_n[o]
    code = out_defuzz[o]
    if code >= 5:  # weighted average / sum over the terms grouped by term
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
                p0 = term_p0[t]
                z = tsukamoto(term_code[t], w, params, p0, term_height[t])
            else:
                z = _mu(t, w, term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg, vals, fstack, n_in)
            ws_ = ws_ + w * z
            wsum = wsum + w
        y = _div(ws_, wsum)
        return y * wsum if code == 6 else y
    # t(0, mu) = 0 and s(y, 0) = y hold exactly for every norm: skip the degree-0 terms
    n_live = 0
    for k in range(a0, a0 + na):
        if act_deg[k] != 0.0 or not _zero_safe(term_code[act_term[k]]):
            live[n_live] = k
            n_live += 1
    lo = var_lo[n_in + o]
    hi = var_hi[n_in + o]
    N = out_res[o]
    dx = (hi - lo) / N
    agg = out_agg[o]
    sx = 0.0
    sy = 0.0
    has_nan = False
    ymax = -math.inf
    cnt = 0
    xsum = 0.0
    xfirst = math.nan
    xlast = math.nan
    for i in range(N):
        x = lo + (i + 0.5) * dx
        y = 0.0
        for j in range(n_live):
            k = live[j]
            mu = _mu(act_term[k], x, term_code, term_height, term_p0, term_plen, params, fn_ops, fn_arg, vals,
                     fstack, n_in)
            y = snorm(agg, y, tnorm(act_imp[k], act_deg[k], mu))
        if code == 0:
            sx += x * y
            sy += y
        elif code == 1:
            ybuf[i] = y
        else:
            if y != y:
                has_nan = True
            elif y > ymax:
                ymax = y
                cnt = 1
                xsum = x
                xfirst = x
                xlast = x
            elif y == ymax:
                cnt += 1
                xsum += x
                xlast = x
    if code == 0:
        return _div(sx, sy)
    if code == 1:  # bisector: |cumulative area / total - 1/2| smallest (nancumsum)
        total = 0.0
        for i in range(N):
            if ybuf[i] == ybuf[i]:
                total += ybuf[i]
        run = 0.0
        best = math.inf
        nan_area = False
        for i in range(N):
            if ybuf[i] == ybuf[i]:
                run += ybuf[i]
            a = abs(_div(run, total) - 0.5)
            ybuf[i] = a
            if a != a:
                nan_area = True
            elif a < best:
                best = a
        if nan_area:
            return math.nan
        s = 0.0
        c = 0
        for i in range(N):
            if ybuf[i] == best:
                s += lo + (i + 0.5) * dx
                c += 1
        return s / c if c > 0 else math.nan
    if has_nan or not ymax > 0.0:
        return math.nan
    if code == 2:
        return xsum / cnt
    return xfirst if code == 3 else xlast


@numba.njit(**_JIT)
def process_rows(X, Y, ws, ir, ybuf, live):
    """Run every row of ``X`` (n, inputs) through the engine state ``ws``; outputs into ``Y`` (n, outputs)."""
    var_lo, var_hi, var_lock, var_enabled = ir[0], ir[1], ir[2], ir[3]
    block_enabled = ir[26]
    out_default, out_lock_prev = ir[40], ir[41]
    vals, act_term, act_deg, act_imp, act_n, rule_deg, picked, stack, fstack = ws
    n_in = X.shape[1]
    n_out = Y.shape[1]
    for row in range(X.shape[0]):
        for i in range(n_in):
            v = X[row, i]
            if var_lock[i] == 1 and v == v:
                v = min(max(v, var_lo[i]), var_hi[i])
            vals[i] = v
        for o in range(n_out):
            act_n[o] = 0
        for b in range(block_enabled.shape[0]):
            if block_enabled[b] == 1:
                activate(b, ir, ws, n_in)
        for o in range(n_out):
            s = n_in + o
            if var_enabled[s] == 1:
                value = defuzzify(o, ir, ws, n_in, ybuf, live)
                previous = vals[s]
                if out_lock_prev[o] == 1 and value != value:
                    value = previous
                if out_default[o] == out_default[o] and value != value:
                    value = out_default[o]
                if var_lock[s] == 1 and value == value:
                    value = min(max(value, var_lo[s]), var_hi[s])
                vals[s] = value
            Y[row, o] = vals[s]


def process(ir, X, ws=None) -> np.ndarray:
    """Outputs (n, outputs) of ``ir`` (a :class:`~fddcli.fl.lower.FlIR`) for the rows of ``X`` (n, inputs).

    ``ws`` is the engine state (``ir.state()``, fresh by default) and is
    updated, so consecutive calls continue one run.
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    Y = np.empty((X.shape[0], ir.n_outputs))
    ws = ir.state() if ws is None else ws
    ybuf = np.empty(max(int(ir.out_res.max()) if ir.out_res.size else 1, 1))
    live = np.empty(max(int(ir.out_a0[-1]), 1), dtype=np.int64)
    process_rows(X, Y, ws, ir.arrays(), ybuf, live)
    return Y
