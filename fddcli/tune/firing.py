"""A MATLAB-semantics rule base as a differentiable function of its parameters (numpy, vectorised over samples).

The layers of Jang's ANFIS (1993, section III): input-term memberships
(layer 1), rule firing strengths ``w_r = weight_r * AND/OR(literals)``
(layer 2), normalised strengths ``w_r / sum w`` (layer 3) and the Sugeno
weighted average ``sum w_r f_r / sum w_r`` (layers 4-5, MATLAB's ``wtaver``;
``wtsum`` drops the division).  Each layer also returns its derivative with
respect to the layer below, so :mod:`fddcli.tune.anfis` can back-propagate.
The values equal the compiled engine's (:mod:`fddcli.compile.kernels`):
a rule base no rule fires for on a sample takes its output's range midpoint
there, and that sample carries no gradient.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gradients import mf_grad


@dataclass(frozen=True)
class RuleRow:
    """One rule by indices: literals ``(input term slot, hedges)``, connection, weight, consequent term per output."""

    literals: tuple[tuple[int, tuple[str, ...]], ...]
    conn: str
    weight: float
    cons: tuple[int, ...]  # per output: 0-based term index, -1 when the rule does not set that output


@dataclass(frozen=True)
class Structure:
    """The rule structure of a system (what tuning never changes).

    ``slots`` lists ``(input, term)`` of every input term in the order the
    engine lowers them (input by input, term by term).
    """

    slots: tuple[tuple[int, int], ...]
    rules: tuple[RuleRow, ...]
    and_method: str
    or_method: str
    sugeno: bool
    wtsum: bool
    n_inputs: int
    n_outputs: int

    @classmethod
    def of(cls, system, rules) -> Structure:
        """The structure of a checked system (``system`` model and its resolved ``rules``)."""
        slots, index = [], {}
        for i, var in enumerate(system.inputs):
            for j, _ in enumerate(var.terms):
                index[(i, j)] = len(slots)
                slots.append((i, j))
        rows = []
        for rule in rules:
            lits = tuple((index[(p.variable.index - 1, p.term.index - 1)], tuple(p.hedges)) for p in rule.antecedent)
            cons = [-1] * len(system.outputs)
            for q in rule.consequent:
                cons[q.variable.index - 1] = q.term.index - 1
            rows.append(RuleRow(lits, rule.connection, float(rule.weight), tuple(cons)))
        return cls(tuple(slots), tuple(rows), system.and_method, system.or_method, system.type == "sugeno",
                   system.defuzzification == "wtsum", len(system.inputs), len(system.outputs))


def memberships(system, structure: Structure, X: np.ndarray, grad: bool = False):
    """Layer 1: ``mu`` (n, T) of every input term, and with ``grad`` the list of ``d mu_t / d p_t`` (n, k_t)."""
    n = X.shape[0]
    mu = np.empty((n, len(structure.slots)))
    grads = []
    for t, (i, j) in enumerate(structure.slots):
        term = system.inputs[i].terms[j]
        mu[:, t], g = mf_grad(term.mf, term.params, X[:, i])
        grads.append(g)
    return (mu, grads) if grad else mu


def _hedged(m: np.ndarray, hedges: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """A hedged literal and its derivative in the term's membership (hedges applied innermost first)."""
    d = np.ones_like(m)
    for h in reversed(hedges):
        if h == "not":
            m, d = 1.0 - m, -d
        elif h == "very":
            m, d = m * m, 2.0 * m * d
        else:  # somewhat
            root = np.sqrt(m)
            with np.errstate(divide="ignore"):
                m, d = root, np.where(root > 0.0, 0.5 / np.where(root > 0.0, root, 1.0), 0.0) * d
    return m, d


def firing(structure: Structure, mu: np.ndarray, weights=None, grad: bool = False):
    """Layer 2: firing strengths (n, R), and with ``grad`` per rule the pairs ``(slot, d w_r / d mu_slot)``.

    ``weights`` (R,) overrides the rule weights.  AND is ``min`` or ``prod``
    and OR ``max`` or ``probor``, as the system says; ``min``/``max`` pass the
    derivative to the first literal that attains the extreme.
    """
    n = mu.shape[0]
    R = len(structure.rules)
    w = np.empty((n, R))
    parts: list[list[tuple[int, np.ndarray]]] = []
    for r, row in enumerate(structure.rules):
        weight = row.weight if weights is None else float(weights[r])
        lits, dlits = zip(*(_hedged(mu[:, s], h) for s, h in row.literals)) if row.literals else ((), ())
        L = np.stack(lits, axis=1) if lits else np.ones((n, 1))
        method = structure.and_method if row.conn == "and" else structure.or_method
        if method == "min":
            v = L.min(axis=1)
            pick = np.argmin(L, axis=1)
        elif method == "max":
            v = L.max(axis=1)
            pick = np.argmax(L, axis=1)
        elif method == "prod":
            v = L.prod(axis=1)
        else:  # probor
            v = 1.0 - (1.0 - L).prod(axis=1)
        w[:, r] = weight * v
        if not grad:
            continue
        own = []
        for a, (s, _) in enumerate(row.literals):
            if method in ("min", "max"):
                dv = (pick == a).astype(np.float64)
            elif method == "prod":
                dv = np.delete(L, a, axis=1).prod(axis=1)
            else:
                dv = (1.0 - np.delete(L, a, axis=1)).prod(axis=1)
            own.append((s, weight * dv * dlits[a]))
        parts.append(own)
    return (w, parts) if grad else w


def sugeno_rule_outputs(system, structure: Structure, X: np.ndarray, o: int) -> np.ndarray:
    """Layer 4 before weighting: each rule's consequent ``f_r(x)`` for output ``o`` (n, R); 0 where unused."""
    n = X.shape[0]
    f = np.zeros((n, len(structure.rules)))
    terms = system.outputs[o].terms
    for r, row in enumerate(structure.rules):
        c = row.cons[o]
        if c < 0:
            continue
        p = terms[c].params
        f[:, r] = p[0] if terms[c].mf == "constant" else X @ np.asarray(p[:-1]) + p[-1]
    return f


def normalised(structure: Structure, w: np.ndarray, o: int):
    """Layer 3 for output ``o``: the weights ``w_r / sum w`` (or ``w_r`` for ``wtsum``) of the rules setting it.

    Returns ``(wbar, den, fired)``: (n, R) weights (0 for rules not setting
    ``o`` and on samples where none fires), the denominator (n,) and the
    samples where some rule fired.
    """
    uses = np.array([row.cons[o] >= 0 for row in structure.rules])
    wo = np.where(uses[None, :], w, 0.0)
    den = wo.sum(axis=1)
    fired = den != 0.0
    wbar = wo if structure.wtsum else wo / np.where(fired, den, 1.0)[:, None]
    return np.where(fired[:, None], wbar, 0.0), den, fired


def sugeno_outputs(system, structure: Structure, X: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
    """Outputs (n, O) of a Sugeno system, as the compiled engine computes them (``w``: firing strengths, if known)."""
    if w is None:
        w = firing(structure, memberships(system, structure, X))
    Y = np.empty((X.shape[0], structure.n_outputs))
    for o, var in enumerate(system.outputs):
        wbar, _, fired = normalised(structure, w, o)
        f = sugeno_rule_outputs(system, structure, X, o)
        Y[:, o] = np.where(fired, (wbar * f).sum(axis=1), (var.range[0] + var.range[1]) / 2.0)
    return Y
