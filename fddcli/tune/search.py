"""Derivative-free tuning with scipy: differential evolution, dual annealing, Powell.

The objective is the training RMSE of the rule base a parameter vector
stands for (:class:`fddcli.tune.params.Parametrisation`), evaluated by the
compiled MATLAB-semantics engine itself, so Mamdani rule bases (centroid and
the other defuzzifiers, which have no useful gradient) tune as well as Sugeno
ones.  The search stays in the parametrisation's box, so every candidate is
valid.  Each optimiser runs with a fixed seed and one worker: the same seed
gives the same result, byte for byte.  An iteration (a generation of ``de``,
an annealing step, a Powell sweep) is one "epoch" of the history; with a
validation set the result is the best vector at the iteration whose best
vector had the least validation error.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .anfis import Epoch, rmse
from .params import Parametrisation

METHODS = ("de", "anneal", "powell")


def engine_outputs(system, rules, X: np.ndarray, ir=None) -> np.ndarray:
    """Outputs (n, O) of ``system`` with ``rules`` (or of their lowered arrays ``ir``) by the compiled
    engine (MATLAB semantics)."""
    from ..compile.kernels import kernel
    from ..compile.lower import lower

    ir = lower(system, rules) if ir is None else ir
    Y = np.empty((X.shape[0], ir.n_outputs))
    kernel("infer_batch")(np.ascontiguousarray(X, dtype=np.float64), Y, ir.workspace(), ir.arrays())
    return Y


class Evaluator:
    """Outputs of the rule base a vector stands for, by the compiled engine.

    When only input membership functions and rule weights are tuned the
    lowered arrays are built once and each candidate replaces just the term
    parameters, the trimf/trapmf ramp table and the weights (what
    :func:`fddcli.compile.lower.lower` derives from them); otherwise each
    candidate is lowered afresh.
    """

    def __init__(self, par: Parametrisation):
        from ..compile.lower import lower

        self.par = par
        self.ir = lower(par.system, par.rules)
        self.fast = set(par.parts) <= {"mf", "weights"}
        # the engine puts AND rules first (a stable sort), so weights follow that order
        self.order = sorted(range(len(par.rules)), key=lambda r: par.rules[r].connection != "and")

    def __call__(self, theta: np.ndarray, X: np.ndarray) -> np.ndarray:
        from dataclasses import replace

        from ..compile.membership import SHAPE_CODE

        if not self.fast:
            system, rules = self.par.apply(theta)
            return engine_outputs(system, rules, X)
        theta = self.par.project(theta)
        params = self.ir.term_params.copy()
        weights = self.ir.rule_weight
        t = 0
        for s in self.par.slots:
            if s.role == "input":
                params[t, :s.size] = theta[s.start:s.start + s.size]
                t += 1
            elif s.role == "weights":
                weights = np.ascontiguousarray(theta[s.start:s.start + s.size][self.order])
        trap = np.zeros_like(self.ir.term_trap)
        shapes = self.ir.term_shape
        tri, tra = shapes == SHAPE_CODE["trimf"], shapes == SHAPE_CODE["trapmf"]
        abcd = np.where(tri[:, None], params[:, [0, 1, 1, 2]], params[:, :4])
        ramps = np.stack([abcd[:, 1] - abcd[:, 0], abcd[:, 3] - abcd[:, 2]], axis=1)
        trap[tri | tra] = np.concatenate([abcd, ramps], axis=1)[tri | tra]
        return engine_outputs(None, None, X, replace(self.ir, term_params=params, term_trap=trap, rule_weight=weights))


@dataclass
class _Track:
    """Best vector per iteration, with its errors."""

    par: Parametrisation
    outputs: Evaluator
    check: tuple | None
    progress: Callable[[Epoch], None] | None
    history: list
    snapshots: list

    def record(self, x: np.ndarray, f: float) -> None:
        x = self.par.project(x)
        chk = rmse(self.check[1], self.outputs(x, self.check[0])) if self.check is not None else None
        epoch = Epoch(len(self.history) + 1, float(f), chk, float("nan"))
        self.history.append(epoch)
        self.snapshots.append(x.copy())
        if self.progress is not None:
            self.progress(epoch)


def optimise(par: Parametrisation, X: np.ndarray, Y: np.ndarray, method: str, iterations: int, seed: int, *,
             check: tuple | None = None, progress: Callable[[Epoch], None] | None = None):
    """Minimise the training RMSE over ``par``'s box.

    Parameters
    ----------
    par : Parametrisation
        What to tune.
    X, Y : (n, N), (n, O) float64
        Training inputs and targets.
    method : {'de', 'anneal', 'powell'}
        ``scipy.optimize.differential_evolution`` (started from a Latin
        hypercube that includes the current rule base), ``dual_annealing``
        (from the current rule base) or ``minimize(method='Powell')`` with
        bounds.
    iterations : int
        Generations, annealing iterations or Powell sweeps.
    seed : int
        The optimiser's seed.
    check : (Xc, Yc), optional
        Validation set.
    progress : callable, optional
        Called with each iteration's :class:`Epoch`.

    Returns
    -------
    theta, history, chosen
        The chosen vector, every iteration's errors and the chosen iteration (1-based).
    """
    from scipy import optimize

    outputs = Evaluator(par)

    def loss(theta: np.ndarray) -> float:
        return rmse(Y, outputs(theta, X))

    track = _Track(par, outputs, check, progress, [], [])
    bounds = optimize.Bounds(par.lower, par.upper)
    x0 = par.project(par.x0)

    def on_step(intermediate_result):  # a generation of de, a sweep of Powell
        track.record(intermediate_result.x, intermediate_result.fun)

    if method == "de":
        res = optimize.differential_evolution(loss, bounds, maxiter=iterations, seed=seed, x0=x0, polish=True,
                                              tol=0.0, callback=on_step, updating="deferred", workers=1)
        if not track.history or res.fun < track.history[-1].training:  # the polishing step (L-BFGS-B) helped
            track.record(res.x, res.fun)
    elif method == "anneal":
        best = {"x": x0, "f": loss(x0)}

        def on_anneal(x, f, context):
            if f < best["f"]:
                best.update(x=np.array(x), f=f)
            track.record(best["x"], best["f"])

        optimize.dual_annealing(loss, bounds, maxiter=iterations, seed=seed, x0=x0, callback=on_anneal)
    elif method == "powell":
        optimize.minimize(loss, x0, method="Powell", bounds=bounds, callback=on_step,
                          options={"maxiter": iterations, "xtol": 1e-10, "ftol": 1e-12})
    else:
        raise ValueError(f"unknown method '{method}'; expected one of {', '.join(METHODS)}")
    if not track.history:
        track.record(x0, loss(x0))
    scores = [e.validation if e.validation is not None else e.training for e in track.history]
    k = int(np.argmin(scores)) if check is not None else len(scores) - 1
    return track.snapshots[k], track.history, k + 1
