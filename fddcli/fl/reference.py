"""Slow, obvious fuzzylite-semantics interpreter straight from the spec and the rule trees (the tests' oracle).

It follows fuzzylite 8's ``Engine.process`` object by object — variables
hold values, rule blocks activate rules over their antecedent trees, outputs
keep a list of activated terms, defuzzifiers loop over them — with Python
floats and dictionaries instead of the kernel's index arrays, so the
compiled kernel (:mod:`fddcli.fl.kernel`) can be checked against it.  The
scalar term, norm and hedge formulas are shared (:mod:`fddcli.fl.ops`);
Function formulas are walked as trees here, as byte code there.
"""
from __future__ import annotations

import math

from ..rules.fll import fl_params
from ..rules.fltree import FlProp
from . import ops
from .lower import parse_function


class _Term:
    def __init__(self, term, names):
        self.name = term.name
        self.cls, self.p = fl_params(term.mf, term.params)
        self.code = ops.TERM_CODE[self.cls]
        self.height = term.height
        self.tree = parse_function(term.expression, names, None) if self.cls == "Function" else None


#: a Function formula's functions where fuzzylite's numbers differ from Python's (NaN or inf, not an exception);
#: min, max, clip, where and abs are the expression language's own (Python's builtins, as fuzzylite's)
_FL_FUNCTIONS = {"sqrt": ops._sqrt, "exp": ops._exp, "log": ops._log, "sin": lambda v: ops._trig(0, v),
                 "cos": lambda v: ops._trig(1, v), "tanh": lambda v: ops._trig(2, v)}


def _formula_value(node, env: dict) -> float:
    """A Function formula's value: the expression language's tree walk with fuzzylite's numeric rules."""
    from .. import expr as E

    return E.evaluate(node, env, div=ops._div, power=ops._pow, functions=_FL_FUNCTIONS)


class FlReference:
    """One fuzzylite engine with its state; :meth:`process` evaluates one row."""

    def __init__(self, checked):
        self.system = s = checked.system
        self.blocks = [(b, rules) for (b, _), rules in zip(s.fl_blocks(), checked.blocks)]
        self.inputs = list(s.inputs)
        self.outputs = list(s.outputs)
        names = [v.name for v in self.inputs + self.outputs]
        self.terms = {v.name: [_Term(t, names) for t in v.terms] for v in self.inputs + self.outputs}
        self.values = {n: math.nan for n in names}
        self.fuzzy: dict[str, list[tuple[_Term, float, str]]] = {}

    # ---------------------------------------------------------------- terms
    def term(self, var: str, name: str) -> _Term:
        return [t for t in self.terms[var] if t.name == name][-1]  # fuzzylite: the last of that name

    def membership(self, t: _Term, x: float) -> float:
        if t.cls == "Constant":
            return t.p[0]
        if t.cls == "Linear":
            return sum(c * self.values[v.name] for c, v in zip(t.p, self.inputs)) + t.p[-1]
        if t.cls == "Function":
            return _formula_value(t.tree, {**self.values, "x": x})
        return ops.shape(t.code, x, t.p, 0, len(t.p), t.height)

    # ---------------------------------------------------------------- rules
    def grouped(self, var: str) -> dict[str, tuple[_Term, float]]:
        """``Aggregated.grouped_terms``: degree per term name, aggregated (``none``: summed)."""
        agg = self.system.fl_output(self._out(var))[0]
        code = ops.SNORM_CODE["sum" if agg == "none" else agg]
        groups: dict[str, tuple[_Term, float]] = {}
        for t, d, _ in self.fuzzy[var]:
            groups[t.name] = (t, ops.degree(ops.snorm(code, groups[t.name][1], d))) if t.name in groups else (t, d)
        return groups

    def _out(self, name: str):
        return next(v for v in self.outputs if v.name == name)

    def degree(self, node, block) -> float:
        if isinstance(node, FlProp):
            var = next(v for v in self.inputs + self.outputs if v.name == node.variable)
            if not var.enabled:
                return 0.0
            if node.hedges and node.hedges[-1] == "any":
                mu = math.nan
            elif var in self.inputs:
                mu = self.membership(self.term(var.name, node.term), self.values[var.name])
            else:
                g = self.grouped(var.name).get(node.term)
                mu = g[1] if g else 0.0
            for h in reversed(node.hedges):
                mu = ops.hedge(ops.HEDGE_CODE[h], mu)
            return mu
        a = self.degree(node.operands[0], block)
        for x in node.operands[1:]:  # folded from the left, as fuzzylite's binary tree
            b = self.degree(x, block)
            if node.op == "and":
                a = ops.tnorm(ops.TNORM_CODE[block.and_method], a, b)
            else:
                a = ops.snorm(ops.SNORM_CODE[block.or_method], a, b)
        return a

    def trigger(self, rule, degree: float, block) -> None:
        for q in rule.consequent:
            var = self._out(q.variable)
            if not var.enabled:
                continue
            for h in reversed(q.hedges):
                degree = ops.hedge(ops.HEDGE_CODE[h], degree)  # carries on to the next conclusion, as fuzzylite
            stored = ops.degree(degree)  # Activated.degree: NaN and -inf are 0, inf is 1
            self.fuzzy[q.variable].append((self.term(q.variable, q.term), stored, block.implication))

    def activate(self, block, rules) -> None:
        words = block.activation.split()
        method = words[0]
        deg = lambda r: r.weight * self.degree(r.antecedent, block)  # noqa: E731
        if method == "general":
            for r in rules:
                self.trigger(r, deg(r), block)
        elif method in ("first", "last"):
            n = int(words[1]) if len(words) > 1 else 1
            thr = float(words[2]) if len(words) > 2 else 0.0
            done = 0
            for r in (rules if method == "first" else list(reversed(rules))):
                d = deg(r)
                if done < n and d > 0.0 and d >= thr:
                    self.trigger(r, d, block)
                    done += 1
        elif method == "threshold":
            import operator

            cmp = {"<": operator.lt, "<=": operator.le, "==": operator.eq, "!=": operator.ne, ">=": operator.ge,
                   ">": operator.gt}[words[1]]
            for r in rules:
                d = deg(r)
                if cmp(d, float(words[2])):
                    self.trigger(r, d, block)
        else:
            ds = [(deg(r), k, r) for k, r in enumerate(rules)]
            fired = [t for t in ds if t[0] > 0.0]
            if method == "proportional":
                total = sum(d for d, _, _ in fired)
                for d, _, r in fired:
                    self.trigger(r, d / total, block)
                return
            n = int(words[1]) if len(words) > 1 else 1
            key = (lambda t: (-t[0], t[1])) if method == "highest" else (lambda t: (t[0], t[1]))
            for d, _, r in sorted(fired, key=key)[:n]:
                self.trigger(r, d, block)

    # ---------------------------------------------------------------- defuzzify
    def defuzzify(self, var) -> float:
        agg, method, res, wtype = self.system.fl_output(var)
        fuzzy = self.fuzzy[var.name]
        if method in ("wtaver", "wtsum"):
            if not fuzzy:
                return math.nan
            kinds = {"takagi_sugeno" if t.cls in ops.TAKAGI_SUGENO else "tsukamoto" if t.cls in ops.MONOTONIC
                     else "automatic" for t, _, _ in fuzzy}
            tsukamoto = wtype == "tsukamoto" or (wtype == "automatic" and kinds == {"tsukamoto"})
            num = den = 0.0
            for t, w in self.grouped(var.name).values():
                z = ops.tsukamoto(t.code, w, t.p, 0, t.height) if tsukamoto else self.membership(t, w)
                num, den = num + w * z, den + w
            y = ops._div(num, den)
            return y * den if method == "wtsum" else y
        lo, hi = var.range
        dx = (hi - lo) / res
        xs = [lo + (i + 0.5) * dx for i in range(res)]
        ys = []
        for x in xs:
            y = 0.0
            for t, d, imp in fuzzy:
                y = ops.snorm(ops.SNORM_CODE[agg], y, ops.tnorm(ops.TNORM_CODE[imp], d, self.membership(t, x)))
            ys.append(y)
        if method == "centroid":
            return ops._div(sum(x * y for x, y in zip(xs, ys)), sum(ys))
        if method == "bisector":
            total = sum(y for y in ys if y == y)
            run, area = 0.0, []
            for y in ys:
                run += y if y == y else 0.0
                area.append(abs(ops._div(run, total) - 0.5))
            if any(a != a for a in area):
                return math.nan
            at = [x for x, a in zip(xs, area) if a == min(area)]
            return sum(at) / len(at)
        if any(y != y for y in ys):
            return math.nan
        peak = max(ys)
        at = [x for x, y in zip(xs, ys) if y > 0.0 and y == peak]
        if not at:
            return math.nan
        return {"mom": sum(at) / len(at), "som": min(at), "lom": max(at)}[method]

    def process(self, x) -> list[float]:
        """Evaluate one row of inputs; returns the outputs and keeps the state."""
        for v, xi in zip(self.inputs, x):
            xi = float(xi)
            self.values[v.name] = min(max(xi, v.range[0]), v.range[1]) if v.lock_range and xi == xi else xi
        self.fuzzy = {v.name: [] for v in self.outputs}
        for block, rules in self.blocks:
            if block.enabled:
                self.activate(block, rules)
        for var in self.outputs:
            if not var.enabled:
                continue
            value = self.defuzzify(var)
            if var.lock_previous and value != value:
                value = self.values[var.name]
            if var.default is not None and value != value:
                value = var.default
            if var.lock_range and value == value:
                value = min(max(value, var.range[0]), var.range[1])
            self.values[var.name] = value
        return [self.values[v.name] for v in self.outputs]
