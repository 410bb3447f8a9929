"""Jang's hybrid learning of a Sugeno rule base (ANFIS), with MATLAB ``anfis``'s step size and check-set rules.

Each epoch (Jang 1993, section IV, "off-line learning"): the forward pass
solves the consequents by least squares with the premises fixed
(:mod:`fddcli.tune.lse`), the epoch's training and check errors are taken
with that rule base, then the backward pass moves the premise parameters
``alpha`` one step down the gradient of the squared error,
``d alpha = -kappa * dE/d alpha / ||dE/d alpha||`` (eq. 15: the step size
``kappa`` is the length of the move in parameter space), and projects them
back into their valid box (:class:`fddcli.tune.params.Parametrisation`).

The step size starts at 0.01 (MATLAB's ``InitialStepSize``) and changes as
MATLAB's ``anfis`` does: it grows by 1.1 after the error decreased four
times in a row, and shrinks by 0.9 after the error went up then down twice in
a row; after each change the count starts again from that epoch.

The result is the rule base of the epoch with the least check error when a
check set is given (MATLAB's ``chkFIS``), else of the epoch with the least
training error (MATLAB's returned ``fis``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import lse
from .firing import Structure, firing, memberships, normalised, sugeno_outputs, sugeno_rule_outputs
from .params import Parametrisation

INITIAL_STEP = 0.01
GROW, SHRINK = 1.1, 0.9


@dataclass(frozen=True)
class Epoch:
    """One epoch's errors (RMSE over every target value) and the step size its backward pass used."""

    epoch: int
    training: float
    validation: float | None
    step: float


def rmse(Y: np.ndarray, Yhat: np.ndarray) -> float:
    """Root mean squared error over every value."""
    return float(np.sqrt(np.mean((Yhat - Y) ** 2)))


class StepSize:
    """MATLAB ``anfis``'s step-size rule, fed one training error per epoch.

    Over the errors since the last change (that epoch's error included): four
    decreases in a row grow the step by :data:`GROW`; an increase followed by
    a decrease, twice in a row, shrinks it by :data:`SHRINK`.
    """

    def __init__(self, step: float = INITIAL_STEP):
        self.step = step
        self._since: list[float] = []

    def update(self, error: float) -> float:
        """Record an epoch's error; the step size for the next epoch."""
        self._since.append(error)
        if len(self._since) >= 5:
            d = np.diff(self._since[-5:])
            if np.all(d < 0.0):
                self.step *= GROW
                self._since = [error]
            elif d[0] > 0.0 and d[1] < 0.0 and d[2] > 0.0 and d[3] < 0.0:
                self.step *= SHRINK
                self._since = [error]
        return self.step


def with_consequents(system, solved: dict[tuple[int, int], list[float]]):
    """``system`` with the output terms ``solved`` (``{(output, term): params}``) replaced."""
    outputs = []
    for o, var in enumerate(system.outputs):
        terms = [t.model_copy(update={"params": solved[(o, j)]}) if (o, j) in solved else t
                 for j, t in enumerate(var.terms)]
        outputs.append(var.model_copy(update={"terms": terms}))
    return system.model_copy(update={"outputs": outputs})


def premise_gradient(system, structure: Structure, X: np.ndarray, Y: np.ndarray, forward=None) -> np.ndarray:
    """``dE/d alpha`` of the squared error ``E = sum (yhat - y)^2`` over every input term's parameters.

    The order is input by input, term by term, each term's parameters in
    MATLAB's order (that of ``Parametrisation(..., ['mf'])``).  ``forward``
    is ``(mu, dmu, w, parts)`` of layers 1-2 when the caller has them.
    """
    if forward is None:
        mu, dmu = memberships(system, structure, X, grad=True)
        w, parts = firing(structure, mu, grad=True)
    else:
        mu, dmu, w, parts = forward
    dEdw = np.zeros_like(w)
    for o in range(structure.n_outputs):
        wbar, den, fired = normalised(structure, w, o)
        f = sugeno_rule_outputs(system, structure, X, o)
        yhat = (wbar * f).sum(axis=1)
        e = np.where(fired, 2.0 * (yhat - Y[:, o]), 0.0)
        uses = np.array([row.cons[o] >= 0 for row in structure.rules])
        dydw = f if structure.wtsum else (f - yhat[:, None]) / np.where(fired, den, 1.0)[:, None]
        dEdw += np.where(uses[None, :], e[:, None] * dydw, 0.0)
    G = np.zeros_like(mu)
    for r, own in enumerate(parts):
        for slot, dw in own:
            G[:, slot] += dEdw[:, r] * dw
    return np.concatenate([G[:, t] @ dmu[t] for t in range(len(dmu))]) if dmu else np.zeros(0)


@dataclass(frozen=True)
class Hybrid:
    """The settings of hybrid learning: how many epochs, which passes, the initial step size.

    Attributes
    ----------
    epochs : int
        Number of epochs (>= 1).
    consequents, premises : bool
        Solve the consequents by least squares (forward pass) / move the premises by gradient
        (backward pass).
    step : float
        The initial step size ``kappa`` (eq. 15).
    """

    epochs: int
    consequents: bool = True
    premises: bool = True
    step: float = INITIAL_STEP


def train(system, rules, X: np.ndarray, Y: np.ndarray, hybrid: Hybrid, *, check: tuple | None = None,
          progress: Callable[[Epoch], None] | None = None):
    """Hybrid learning for ``hybrid.epochs`` epochs.

    Parameters
    ----------
    system, rules : System, sequence of Rule
        A MATLAB-semantics Sugeno system and its resolved rules.
    X, Y : (n, N), (n, O) float64
        Training inputs and targets.
    hybrid : Hybrid
        Epochs, passes and initial step size.
    check : (Xc, Yc), optional
        The check (validation) set.
    progress : callable, optional
        Called with each :class:`Epoch` as it ends.

    Returns
    -------
    best_system, history, chosen, parametrisation, theta
        The rule base of the chosen epoch, every epoch's errors, the chosen
        epoch (1-based), the premise parametrisation and the chosen premises.
    """
    structure = Structure.of(system, rules)
    par = Parametrisation(system, rules, ["mf"])
    theta = par.x0.copy()
    history: list[Epoch] = []
    rule = StepSize(hybrid.step)
    best = (np.inf, 0, system, theta)
    for k in range(1, hybrid.epochs + 1):
        current, _ = par.apply(theta)
        mu, dmu = memberships(current, structure, X, grad=True)  # layers 1-2 once per epoch
        w, parts = firing(structure, mu, grad=True)
        if hybrid.consequents:
            current = with_consequents(current, lse.solve(current, structure, X, Y, w))
        trn = rmse(Y, sugeno_outputs(current, structure, X, w))
        chk = rmse(check[1], sugeno_outputs(current, structure, check[0])) if check is not None else None
        score = chk if chk is not None else trn
        if score < best[0]:
            best = (score, k, current, theta.copy())
        epoch = Epoch(k, trn, chk, rule.step)
        history.append(epoch)
        if progress is not None:
            progress(epoch)
        if hybrid.premises and par.size and k < hybrid.epochs:
            g = premise_gradient(current, structure, X, Y, (mu, dmu, w, parts))
            norm = float(np.linalg.norm(g))
            if norm > 0.0 and np.isfinite(norm):
                theta = par.project(theta - rule.step * g / norm)
            rule.update(trn)
    return best[2], history, best[1], par, best[3]
