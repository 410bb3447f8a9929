"""Lower a checked ``semantics: fuzzylite`` system into flat index arrays (:class:`FlIR`).

Variables get slots (inputs first, then outputs) in one value vector that
persists from sample to sample, which is what fuzzylite's engine state is:
``lock-previous`` reads an output's previous value, a chained rule reads an
output's aggregated degree, and a ``Function`` term reads any variable's
current value.  Terms are parameter rows in fuzzylite's order; antecedents
are postfix programs over propositions; ``Function`` formulas (fdd's
expression language, checked by :func:`fddcli.expr.parse`) become
postfix byte code that the kernel interprets, so no spec text is ever
executed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cached_property, partial

import numpy as np

from ..errors import Issue, Span, SpecError
from ..rules.fll import fl_params
from ..rules.fltree import FlProp
from .ops import HEDGE_CODE, MONOTONIC, SNORM_CODE, TAKAGI_SUGENO, TERM_CODE, TNORM_CODE

#: activation method -> code; Threshold comparators -> code
ACTIVATION_CODE = {"general": 0, "first": 1, "last": 2, "threshold": 3, "highest": 4, "lowest": 5, "proportional": 6}
COMPARATOR_CODE = {"<": 0, "<=": 1, "==": 2, "!=": 3, ">=": 4, ">": 5}
INTEGRAL = {"centroid": 0, "bisector": 1, "mom": 2, "som": 3, "lom": 4}
#: terms whose membership reads the engine's values (Linear, Function): never sampled in advance
DYNAMIC = ("Linear", "Function")
#: at most this many output-term samples are kept (a resolution of 1e6 over many terms is evaluated per point)
MAX_SAMPLES = 1 << 22
WEIGHTED = {"wtaver": 5, "wtsum": 6}
#: byte code of Function formulas: ops below 10 push, 10-25 binary, 30+ calls
OP_CONST, OP_VAR, OP_X, OP_NEG = 0, 1, 2, 3
_BIN = {"+": 10, "-": 11, "*": 12, "/": 13, "**": 14, "<": 20, "<=": 21, ">": 22, ">=": 23, "==": 24, "!=": 25}
_CALL = {"sqrt": 30, "exp": 31, "log": 32, "sin": 33, "cos": 34, "tanh": 35, "abs": 36, "min": 37, "max": 38,
         "clip": 39, "where": 40, "sign": 41}


@dataclass(frozen=True, eq=False)
class FlIR:
    """A fuzzylite engine as arrays (``V`` variables, ``T`` terms, ``R`` rules, ``B`` blocks, ``O`` outputs).

    Attributes (all numpy arrays unless noted)
    ------------------------------------------
    var_lo, var_hi, var_lock, var_enabled : (V,) — range, lock-range, enabled.
    term_code, term_height, term_p0, term_plen : (T,) — class code (``ops.TERM_CLASSES``),
        height and the slice of ``params`` (Function: of ``fn_ops``/``fn_arg``).
    term_var : (T,) — the variable slot of each term (an input's terms come first, in slot order).
    term_curve : (T,) — the row of :attr:`derived`'s curves that holds the term sampled at its
        output's defuzzifier midpoints; -1 for input terms, terms of weighted outputs and
        Linear/Function terms (they read the engine's values, so they are evaluated per point).
    params : flat parameters; fn_ops (int64), fn_arg (float64): Function byte code.
    prop_var, prop_term, prop_h0, prop_hlen : antecedent propositions (term -1 after ``any``),
        hedges ``hedges[h0:h0+hlen]`` as written (applied last to first).
    ant_ops : postfix programs, ``>= 0`` a proposition, -1 AND, -2 OR; rule_a0, rule_alen slice it.
    rule_chain : (R,) — 1 when the antecedent is ``p1 and p2 and ...`` over input propositions and
        the weight is finite: while every input membership is in [0, 1] (and so every hedged one),
        the degree is 0 from the first proposition that is (``t(0, mu) = 0`` for each t-norm).
    rule_weight, rule_c0, rule_clen : weight and conclusions ``conc_*[c0:c0+clen]``.
    conc_out, conc_term, conc_h0, conc_hlen : consequent propositions.
    block_* : enabled, and/or/implication codes (``ops.TNORMS``/``SNORMS``), activation code,
        its rule count and threshold, comparator, and the rules ``[r0, r0+rlen)``.
    out_agg, out_defuzz, out_res, out_tsukamoto, out_default, out_lock_prev, out_a0 :
        per output: aggregation code, defuzzifier code (``INTEGRAL``/``WEIGHTED``),
        resolution, 1 when weighted by Tsukamoto inverses, default (NaN: none),
        lock-previous, and the start of its activated-term buffer.
    out_imp : (O,) — the implication of every rule block that concludes on the output when they
        all share one (``ops.TNORMS`` code), else 0.
    out_read : (O,) — 1 when a proposition reads the output (chained rules), else 0.
    """

    n_inputs: int
    n_outputs: int
    n_rules: int
    var_lo: np.ndarray
    var_hi: np.ndarray
    var_lock: np.ndarray
    var_enabled: np.ndarray
    term_code: np.ndarray
    term_height: np.ndarray
    term_p0: np.ndarray
    term_plen: np.ndarray
    params: np.ndarray
    fn_ops: np.ndarray
    fn_arg: np.ndarray
    prop_var: np.ndarray
    prop_term: np.ndarray
    prop_h0: np.ndarray
    prop_hlen: np.ndarray
    hedges: np.ndarray
    ant_ops: np.ndarray
    rule_a0: np.ndarray
    rule_alen: np.ndarray
    rule_weight: np.ndarray
    rule_c0: np.ndarray
    rule_clen: np.ndarray
    conc_out: np.ndarray
    conc_term: np.ndarray
    conc_h0: np.ndarray
    conc_hlen: np.ndarray
    block_enabled: np.ndarray
    block_and: np.ndarray
    block_or: np.ndarray
    block_imp: np.ndarray
    block_act: np.ndarray
    block_act_n: np.ndarray
    block_act_thr: np.ndarray
    block_act_cmp: np.ndarray
    block_r0: np.ndarray
    block_rlen: np.ndarray
    out_agg: np.ndarray
    out_defuzz: np.ndarray
    out_res: np.ndarray
    out_tsukamoto: np.ndarray
    out_default: np.ndarray
    out_lock_prev: np.ndarray
    out_a0: np.ndarray
    term_var: np.ndarray
    term_curve: np.ndarray
    out_imp: np.ndarray
    rule_chain: np.ndarray
    out_read: np.ndarray

    def arrays(self) -> tuple:
        """The arrays (every field after the three counts, in order) as one tuple, the ``ir`` argument of the kernel."""
        return tuple(getattr(self, f.name) for f in fields(self)[3:])

    @cached_property
    def derived(self) -> tuple:
        """Arrays the kernel derives once: sampled output terms, the rule index (``kernel.derive``)."""
        from .kernel import derive

        return derive(self)

    def state(self) -> tuple:
        """Fresh engine state and work buffers, the ``ws`` argument of the kernel.

        ``vals`` (V,) holds every variable's current value (NaN at start, as
        fuzzylite's ``Engine.restart``); the rest are scratch: the activated
        terms (term, degree, implication, count per output), rule degrees and
        picks, the two postfix stacks, the input terms' memberships (T,), the
        aggregate and one curve over the universe (K,), and the per-term
        strengths (T,), the rules to visit (R,).
        """
        V = self.var_lo.shape[0]
        n_act = max(int(self.out_a0[-1]), 1)
        R = max(self.n_rules, 1)
        S = max(int(self.ant_ops.shape[0]), int(self.fn_ops.shape[0]), 1) + 1
        T = max(int(self.term_code.shape[0]), 1)
        K = max(int(self.out_res.max()) if self.out_res.size else 1, 1)
        return (np.full(V, np.nan), np.zeros(n_act, dtype=np.int64), np.zeros(n_act),
                np.zeros(n_act, dtype=np.int64), np.zeros(max(self.n_outputs, 1), dtype=np.int64),
                np.zeros(R), np.zeros(R, dtype=np.int64), np.zeros(S), np.zeros(S),
                np.zeros(T), np.zeros(K), np.zeros(K), np.zeros(T), np.zeros(R, dtype=np.int64))


def _activation(text: str) -> tuple[int, int, float, int]:
    words = text.split()
    code = ACTIVATION_CODE[words[0]]
    n, thr, cmp = 1, 0.0, 5
    if words[0] in ("first", "last"):
        n = int(words[1]) if len(words) > 1 else 1
        thr = float(words[2]) if len(words) > 2 else 0.0
    elif words[0] in ("highest", "lowest"):
        n = int(words[1]) if len(words) > 1 else 1
    elif words[0] == "threshold":
        cmp, thr = COMPARATOR_CODE[words[1]], float(words[2])
    return code, n, thr, cmp


def _bytecode(node, slots: dict[str, int], ops: list[int], args: list[float]) -> None:
    from .. import expr as E

    def emit(op: int, arg: float = 0.0) -> None:
        ops.append(op)
        args.append(arg)

    if isinstance(node, E.Num):
        emit(OP_CONST, float(node.value))
    elif isinstance(node, E.Name) and node.id == "x":
        emit(OP_X)
    elif isinstance(node, E.Name):
        emit(OP_VAR, float(slots[node.id]))
    elif isinstance(node, E.Unary):
        _bytecode(node.operand, slots, ops, args)
        if node.op == "-":
            emit(OP_NEG)
    elif isinstance(node, E.Binary):
        _bytecode(node.left, slots, ops, args)
        _bytecode(node.right, slots, ops, args)
        emit(_BIN[node.op])
    elif isinstance(node, E.Call):
        variadic = node.fn in ("min", "max")  # folded left: a b min c min
        for k, a in enumerate(node.args):
            _bytecode(a, slots, ops, args)
            if variadic and k:
                emit(_CALL[node.fn])
        if not variadic:
            emit(_CALL[node.fn])
    else:
        raise TypeError(f"unexpected expression node {node!r}")


def parse_function(expression: str, names: list[str], span: Span | None):
    """The checked tree of a Function term's formula (variables: ``names`` and ``x``).

    Raises
    ------
    SpecError
        E60x issues of fdd's expression language, at the term.
    """
    from .. import expr as E

    try:
        tree = E.parse(expression)
    except E.ExprError as exc:
        raise SpecError(Issue(exc.code, f"in the formula '{expression}': {exc.message}", span)) from None
    errors = E.check_names(tree, list(names) + ["x"])
    if errors:
        raise SpecError([Issue(e.code, f"in the formula '{expression}': {e.message}", span) for e in errors])
    return tree


class _Terms:
    """Every variable's terms as parameter rows, in slot order (the first step of :func:`lower_fl`)."""

    def __init__(self):
        self.index: dict[tuple[int, str], int] = {}  # (slot, term name) -> term row
        self.classes: list[str] = []  # fuzzylite class names
        self.codes, self.heights, self.p0, self.plen, self.params, self.fn_ops, self.fn_arg = ([] for _ in range(7))


def _lower_terms(variables, slots, where, n_in, issues) -> _Terms:
    """Terms as rows of parameters in fuzzylite's order; ``Function`` formulas as byte code."""
    names = [v.name for v in variables]
    terms = _Terms()
    for k, var in enumerate(variables):
        part = ("inputs", k) if k < n_in else ("outputs", k - n_in)
        for j, t in enumerate(var.terms):
            cls, row = fl_params(t.mf, t.params)
            terms.index[(k, t.name)] = len(terms.codes)  # a later term of the same name wins (fuzzylite)
            terms.codes.append(TERM_CODE[cls])
            terms.classes.append(cls)
            terms.heights.append(t.height)
            if cls == "Function":
                try:
                    tree = parse_function(t.expression, names, where(part + ("terms", j)))
                except SpecError as exc:
                    issues += exc.issues
                    tree = None
                terms.p0.append(len(terms.fn_ops))
                if tree is not None:
                    _bytecode(tree, slots, terms.fn_ops, terms.fn_arg)
                terms.plen.append(len(terms.fn_ops) - terms.p0[-1])
                continue
            terms.p0.append(len(terms.params))
            terms.params.extend(row)
            terms.plen.append(len(row))
    return terms


class _Rules:
    """The rule blocks as postfix antecedents, consequents and block rows (the second step of :func:`lower_fl`).

    ``props`` and ``concs`` hold ``(slot or output, term, hedge start, hedge count)``; ``uses[o]``
    the ``(term, block, rule span)`` of output ``o``'s consequents.
    """

    def __init__(self, n_out: int):
        (self.props, self.hedges, self.ant_ops, self.a0, self.alen, self.chain, self.weights, self.c0, self.clen,
         self.concs, self.blocks) = ([] for _ in range(11))
        self.uses: list[list[tuple]] = [[] for _ in range(n_out)]

    def antecedent(self, node, block, rule, slots, term_index, issues) -> None:
        """Append ``node``'s postfix program; E410 for a connective its block does not have."""
        if isinstance(node, FlProp):
            k = slots[node.variable]
            term = -1 if node.term is None else term_index[(k, node.term)]
            self.ant_ops.append(len(self.props))
            self.props.append((k, term, len(self.hedges), len(node.hedges)))
            self.hedges.extend(HEDGE_CODE[h] for h in node.hedges)
            return
        self.antecedent(node.operands[0], block, rule, slots, term_index, issues)
        for x in node.operands[1:]:  # folded from the left: a b and c and
            self.antecedent(x, block, rule, slots, term_index, issues)
            self.ant_ops.append(-1 if node.op == "and" else -2)
            connective = block.and_method if node.op == "and" else block.or_method
            if connective == "none":
                kind = "conjunction ('and')" if node.op == "and" else "disjunction ('or')"
                issues.append(Issue("E410", f"this rule uses '{node.op}', but its rule block has no {kind}; "
                                            f"set the block's '{node.op}'", rule.span))


def _lower_rules(system, checked, slots, term_index, n_in, issues) -> _Rules:
    """Every block's rules: antecedent programs, weights, consequents; a block row per block."""
    rules = _Rules(len(system.outputs))
    for b, ((block, _), block_rules) in enumerate(zip(system.fl_blocks(), checked.blocks)):
        r0 = len(rules.weights)
        for rule in block_rules:
            rules.a0.append(len(rules.ant_ops))
            rules.antecedent(rule.antecedent, block, rule, slots, term_index, issues)
            rules.alen.append(len(rules.ant_ops) - rules.a0[-1])
            program = rules.ant_ops[rules.a0[-1]:]
            # a conjunction of input propositions with a finite weight: its activation is precomputed
            rules.chain.append(int(all(op >= 0 and rules.props[op][0] < n_in for op in program[:1] + program[1::2])
                                   and all(op == -1 for op in program[2::2]) and len(program) % 2 == 1
                                   and math.isfinite(rule.weight)))
            rules.weights.append(rule.weight)
            rules.c0.append(len(rules.concs))
            for q in rule.consequent:
                o = slots[q.variable] - n_in
                t = term_index[(o + n_in, q.term)]
                rules.concs.append((o, t, len(rules.hedges), len(q.hedges)))
                rules.hedges.extend(HEDGE_CODE[h] for h in q.hedges)
                rules.uses[o].append((t, b, rule.span))
            rules.clen.append(len(rules.concs) - rules.c0[-1])
        act = _activation(block.activation)
        rules.blocks.append((int(block.enabled), TNORM_CODE[block.and_method], SNORM_CODE[block.or_method],
                             TNORM_CODE[block.implication], *act, r0, len(rules.weights) - r0))
    return rules


def _weighted_kind(var, wtype, uses, term_cls, vpath, where, issues) -> int:
    """1 for a Tsukamoto weighted output, else 0; E410 for mixed or non-monotonic terms."""
    kinds = set()
    for t, _, _ in uses:
        cls = term_cls[t]
        kinds.add("takagi_sugeno" if cls in TAKAGI_SUGENO else "tsukamoto" if cls in MONOTONIC else "automatic")
    kind = wtype
    if wtype == "automatic":
        if len(kinds) > 1:
            issues.append(Issue("E410", f"output '{var.name}': weighted defuzzification cannot infer one "
                                        f"type from terms of types {', '.join(sorted(kinds))}; set "
                                        "'weighted'", where(vpath)))
        kind = kinds.pop() if len(kinds) == 1 else "automatic"
    if kind != "tsukamoto":
        return 0
    bad = sorted({term_cls[t] for t, _, _ in uses if term_cls[t] not in MONOTONIC})
    if bad:
        issues.append(Issue("E410", f"output '{var.name}': Tsukamoto's defuzzification needs monotonic "
                                    f"terms ({', '.join(MONOTONIC)}), but found {', '.join(bad)}", where(vpath)))
    return 1


def _lower_outputs(system, uses, term_cls, term_var, n_in, where, issues) -> dict:
    """Each output's aggregation, defuzzifier, resolution and default; which terms are sampled in advance
    (the ``out_*`` and ``term_curve`` arrays of :class:`FlIR`)."""
    rows, a0, term_curve, curve_terms = [], [0], [-1] * len(term_cls), []
    blocks = system.fl_blocks()
    for o, var in enumerate(system.outputs):
        agg, method, res, wtype = system.fl_output(var)
        mine_uses = uses[o]
        vpath = ("outputs", o)
        tsukamoto = 0
        if method in INTEGRAL and mine_uses:
            if agg == "none":
                issues.append(Issue("E410", f"output '{var.name}' is defuzzified by '{method}' over its aggregated "
                                            "terms, but has no aggregation; set its 'aggregation'",
                                    where(vpath)))
            for t, b, span in mine_uses:
                if blocks[b][0].implication == "none":
                    issues.append(Issue("E410", f"this rule implies output '{var.name}' (defuzzified by '{method}'), "
                                                "but its rule block has no implication; set the block's "
                                                "'implication'", span))
                    break
        if method in WEIGHTED:
            tsukamoto = _weighted_kind(var, wtype, mine_uses, term_cls, vpath, where, issues)
        imps = {TNORM_CODE[blocks[b][0].implication] for _, b, _ in mine_uses}
        rows.append((SNORM_CODE[agg], INTEGRAL.get(method, WEIGHTED.get(method, 0)), res, tsukamoto,
                     np.nan if var.default is None else var.default, int(var.lock_previous),
                     imps.pop() if len(imps) == 1 else 0))
        a0.append(a0[-1] + len(mine_uses))
        if method in INTEGRAL:  # its fixed terms are sampled once at the midpoints (Linear/Function read values)
            mine = [t for t, cls in enumerate(term_cls) if term_var[t] == n_in + o and cls not in DYNAMIC]
            curve_terms += [(t, res) for t in mine]
    if len(curve_terms) * max((res for _, res in curve_terms), default=0) <= MAX_SAMPLES:  # a (C, K) array
        for row, (t, _) in enumerate(curve_terms):
            term_curve[t] = row
    names = ("agg", "defuzz", "res", "tsukamoto", "default", "lock_prev", "imp")
    out = {f"out_{k}": np.array(col, dtype=np.float64 if k == "default" else np.int64)
           for k, col in zip(names, zip(*rows))}
    return out | {"out_a0": np.array(a0, dtype=np.int64), "term_curve": np.array(term_curve, dtype=np.int64)}


def lower_fl(checked, span_of=None) -> FlIR:
    """Lower a checked fuzzylite system (``fddcli.compile.check.CheckedSystem`` with ``blocks``).

    ``span_of(path)`` (optional) locates a spec path for messages. The steps: terms, rules,
    outputs, each collecting its issues, then the arrays.

    Raises
    ------
    SpecError
        E410 when the engine could not run in fuzzylite (a connective,
        implication or aggregation that is ``none`` where a rule needs it, a
        Tsukamoto defuzzifier over a non-monotonic term, mixed weighted
        terms), E60x in a Function formula.
    """
    system = checked.system
    spath = ("systems", checked.name)
    where = (lambda path: span_of(spath + path)) if span_of else (lambda path: None)
    variables = list(system.inputs) + list(system.outputs)
    n_in, n_out = len(system.inputs), len(system.outputs)
    slots = {v.name: k for k, v in enumerate(variables)}
    issues: list[Issue] = []
    terms = _lower_terms(variables, slots, where, n_in, issues)
    rules = _lower_rules(system, checked, slots, terms.index, n_in, issues)
    term_var = [k for k, var in enumerate(variables) for _ in var.terms]
    out = _lower_outputs(system, rules.uses, terms.classes, term_var, n_in, where, issues)
    if issues:
        raise SpecError(issues)
    props_a = np.array(rules.props, dtype=np.int64).reshape(-1, 4)
    concs_a = np.array(rules.concs, dtype=np.int64).reshape(-1, 4)
    i64, f64 = partial(np.array, dtype=np.int64), partial(np.array, dtype=np.float64)
    return FlIR(
        n_inputs=n_in, n_outputs=n_out, n_rules=len(rules.weights),
        var_lo=f64([v.range[0] for v in variables]), var_hi=f64([v.range[1] for v in variables]),
        var_lock=i64([int(v.lock_range) for v in variables]), var_enabled=i64([int(v.enabled) for v in variables]),
        term_code=i64(terms.codes), term_height=f64(terms.heights), term_p0=i64(terms.p0),
        term_plen=i64(terms.plen), params=f64(terms.params), fn_ops=i64(terms.fn_ops), fn_arg=f64(terms.fn_arg),
        **{f"prop_{k}": props_a[:, j].copy() for j, k in enumerate(("var", "term", "h0", "hlen"))},
        hedges=i64(rules.hedges), ant_ops=i64(rules.ant_ops),
        rule_a0=i64(rules.a0), rule_alen=i64(rules.alen), rule_weight=f64(rules.weights), rule_c0=i64(rules.c0),
        rule_clen=i64(rules.clen),
        **{f"conc_{k}": concs_a[:, j].copy() for j, k in enumerate(("out", "term", "h0", "hlen"))},
        **{f"block_{k}": (f64 if k == "act_thr" else i64)(col) for k, col in zip(
            ("enabled", "and", "or", "imp", "act", "act_n", "act_thr", "act_cmp", "r0", "rlen"), zip(*rules.blocks))},
        **out, term_var=i64(term_var), rule_chain=i64(rules.chain),
        out_read=i64([int(any(p[0] == n_in + o for p in rules.props)) for o in range(n_out)]),
    )
