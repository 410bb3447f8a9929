"""Lower a checked rule system (names resolved) into :class:`RuleBaseIR` arrays."""
from __future__ import annotations

import numpy as np

from .ir import AGG_CODES, AND_CODES, DEFUZZ_CODES, IMP_CODES, OR_CODES, RuleBaseIR
from .membership import HEDGE_CODE, SHAPE_CODE, evaluate, hedge


def _hedge_curve(values: np.ndarray, hedges: tuple[str, ...]) -> np.ndarray:
    out = values.copy()
    for h in reversed(hedges):  # innermost (nearest the term) first
        code = HEDGE_CODE[h]
        out = np.array([hedge(code, float(v)) for v in out])
    return out


def _hedge_codes(hedged) -> np.ndarray:
    """Per hedged literal slot its hedge codes, outermost first, padded with 0."""
    codes = np.zeros((max(len(hedged), 1), max([len(k[1]) for k in hedged] + [1])), dtype=np.int64)
    for i, (_, hs) in enumerate(hedged):
        codes[i, : len(hs)] = [HEDGE_CODE[h] for h in hs]
    return codes


def _term_trap(t_shape: list[int], t_params: list[list[float]]) -> np.ndarray:
    """Per input term (a, b, c, d, b - a, d - c) of its triangle or trapezoid (zeros for other shapes)."""
    trap = np.zeros((max(len(t_shape), 1), 6))
    for t, (shape, p) in enumerate(zip(t_shape, t_params)):
        if shape in (SHAPE_CODE["trimf"], SHAPE_CODE["trapmf"]):
            a, b, c, d = (p[0], p[1], p[1], p[2]) if shape == SHAPE_CODE["trimf"] else p[:4]
            trap[t] = [a, b, c, d, b - a, d - c]
    return trap


def lower(system, rules) -> RuleBaseIR:
    """Lower ``system`` (a :class:`~fddcli.spec.fuzzy.System`) and its resolved ``rules``.

    Every :class:`~fddcli.rules.ast.Ref` in ``rules`` must carry its 1-based
    index (``fddcli.compile.check`` resolves names).
    """
    n_in, n_out = len(system.inputs), len(system.outputs)
    term_index: dict[tuple[int, int], int] = {}
    t_input, t_shape, t_params = [], [], []
    for i, var in enumerate(system.inputs):
        for j, term in enumerate(var.terms):
            term_index[(i, j)] = len(t_input)
            t_input.append(i)
            t_shape.append(SHAPE_CODE[term.mf])
            t_params.append(list(term.params) + [0.0] * (4 - len(term.params)))

    n_terms = len(t_input)
    # AND rules first, then OR rules (the kernel fires each group in one pass);
    # aggregation is order-free, so this changes no result
    rules = sorted(rules, key=lambda r: r.connection != "and")
    hedged: dict[tuple, int] = {}  # (term, hedges) -> literal slot
    rule_lits, rule_conn, rule_weight, cons_keys = [], [], [], []
    for rule in rules:
        ids = []
        for p in rule.antecedent:
            term = term_index[(p.variable.index - 1, p.term.index - 1)]
            if p.hedges:
                ids.append(hedged.setdefault((term, tuple(p.hedges)), n_terms + len(hedged)))
            else:
                ids.append(term)
        rule_lits.append(ids)
        rule_conn.append(0 if rule.connection == "and" else 1)
        rule_weight.append(float(rule.weight))
        cons_keys.append({q.variable.index - 1: (q.variable.index - 1, q.term.index - 1, tuple(q.hedges))
                          for q in rule.consequent})
    curves: dict[tuple, int] = {}
    for keys in cons_keys:
        for key in keys.values():
            curves.setdefault(key, len(curves))
    curve_rows = list(curves)
    n_curves = len(curve_rows)
    rule_cons = [[curves[keys[o]] if o in keys else n_curves for o in range(n_out)] for keys in cons_keys]
    one_slot, zero_slot = n_terms + len(hedged), n_terms + len(hedged) + 1

    K = system.resolution
    universe = np.array([np.linspace(v.range[0], v.range[1], K) for v in system.outputs])
    n_c = max(len(curve_rows), 1)
    values = np.zeros((n_c, K))
    coef = np.zeros((n_c, n_in + 1))
    lo = np.zeros(n_c, dtype=np.int64)
    hi = np.zeros(n_c, dtype=np.int64)
    c_out = np.zeros(n_c, dtype=np.int64)
    sugeno = system.type == "sugeno"
    for c, (o, t, hedges) in enumerate(curve_rows):
        term = system.outputs[o].terms[t]
        c_out[c] = o
        if sugeno:
            if term.mf == "constant":
                coef[c, -1] = term.params[0]
            else:
                coef[c, :] = term.params
            continue
        v = _hedge_curve(evaluate(term.mf, term.params, universe[o]), hedges)
        values[c] = v
        nz = np.flatnonzero(v > 0)
        lo[c], hi[c] = (nz[0], nz[-1] + 1) if nz.size else (0, 0)

    max_a = max([len(r) for r in rule_lits] + [1])
    lits = np.empty((max_a, len(rule_lits)), dtype=np.int64)
    for r, ids in enumerate(rule_lits):
        lits[:, r] = one_slot if rule_conn[r] == 0 else zero_slot
        lits[: len(ids), r] = ids
    n_and = sum(1 for c in rule_conn if c == 0)
    n_slots = zero_slot + 1
    order = sorted(range(n_and), key=lambda r: int(lits[0, r]))
    first_rules = np.array(order, dtype=np.int64)
    first_ptr = np.searchsorted(lits[0, first_rules] if n_and else np.zeros(0, dtype=np.int64),
                                np.arange(n_slots + 1), side="left").astype(np.int64)
    return RuleBaseIR(
        n_inputs=n_in, n_outputs=n_out, sugeno=sugeno,
        and_code=AND_CODES[system.and_method], or_code=OR_CODES[system.or_method],
        imp_code=IMP_CODES[system.implication], agg_code=AGG_CODES[system.aggregation],
        defuzz_code=DEFUZZ_CODES[system.defuzzification],
        term_input=np.array(t_input, dtype=np.int64), term_shape=np.array(t_shape, dtype=np.int64),
        term_params=np.array(t_params, dtype=np.float64).reshape(-1, 4),
        hedged_term=np.array([k[0] for k in hedged], dtype=np.int64), hedged_codes=_hedge_codes(hedged),
        rule_lits=lits, rule_conn=np.array(rule_conn, dtype=np.int64),
        rule_weight=np.array(rule_weight, dtype=np.float64),
        rule_cons=np.array(rule_cons, dtype=np.int64).reshape(len(rules), n_out),
        curve_output=c_out, curve_values=values, curve_lo=lo, curve_hi=hi, curve_coef=coef,
        first_ptr=first_ptr, first_rules=first_rules, term_trap=_term_trap(t_shape, t_params),
        universe=universe, out_default=np.array([(v.range[0] + v.range[1]) / 2 for v in system.outputs]),
    )
