"""Tuning speed: one ANFIS epoch on the Mackey–Glass example and a ``de`` run, each beside a plain numpy/scipy version.

ANFIS: fdd's epoch (``fddcli.tune.anfis.train`` for one epoch plus the
gradient step: least squares, errors, backward pass, projection) on the
16-rule grid of two ``gbellmf`` per input, and in the same run a hand-written
numpy epoch specialised to that rule base (product AND, gbell only, rules
laid out as a grid), which does the same arithmetic; the two must give the
same training error and premise step.

de: ``fdd``'s ``de`` (the compiled engine as objective) on the Mamdani
recovery problem of tests/test_tune_search.py, and scipy's
``differential_evolution`` with the same settings over a plain numpy Mamdani
evaluator (Gaussian inputs, min AND, max-min, centroid over 101 points); both
reach the same error.

    python bench/bench_tune.py [--repeats R] [--generations G]
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import itertools  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from mackey_glass import COLUMNS, pairs  # noqa: E402
from test_tune_search import MAMDANI  # noqa: E402

from fddcli.compile.check import check_fuzzy  # noqa: E402
from fddcli.source import SourceMap  # noqa: E402
from fddcli.spec.document import load_text, load_tree  # noqa: E402
from fddcli.tune import anfis  # noqa: E402
from fddcli.tune.init import initial_system  # noqa: E402
from fddcli.tune.params import Parametrisation  # noqa: E402
from fddcli.tune.search import engine_outputs, optimise  # noqa: E402


def best_of(repeats: int, fn):
    out, best = None, np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def plain_epoch(P: np.ndarray, X: np.ndarray, y: np.ndarray, step: float, lo: np.ndarray, hi: np.ndarray):
    """One hybrid epoch of the 2-gbell-per-input grid: P (inputs, 2, 3) gbell (a, b, c); returns (rmse, new P).

    The centres are kept in the inputs' ranges ``[lo, hi]``, as fdd's parametrisation keeps them.
    """
    n, N = X.shape
    u = (X[:, :, None] - P[None, :, :, 2]) / P[None, :, :, 0]
    t = np.abs(u) ** (2 * P[None, :, :, 1])
    mu = 1 / (1 + t)
    combos = np.array(list(itertools.product(range(2), repeat=N)))
    w = np.prod(mu[:, np.arange(N)[None, :], combos], axis=2)  # (n, R)
    den = w.sum(axis=1)
    wbar = w / den[:, None]
    ones = np.column_stack([X, np.ones(n)])
    A = (wbar[:, :, None] * ones[:, None, :]).reshape(n, -1)
    theta = np.linalg.lstsq(A, y, rcond=None)[0]
    f = ones @ theta.reshape(-1, N + 1).T  # (n, R)
    yhat = (wbar * f).sum(axis=1)
    err = float(np.sqrt(np.mean((yhat - y) ** 2)))
    dEdw = 2 * (yhat - y)[:, None] * (f - yhat[:, None]) / den[:, None]
    G = np.zeros((n, N, 2))
    for r, combo in enumerate(combos):
        for i, j in enumerate(combo):
            G[:, i, j] += dEdw[:, r] * w[:, r] / mu[:, i, j]
    mu2 = mu * mu
    with np.errstate(divide="ignore", invalid="ignore"):
        logu = np.where(np.abs(u) > 0, np.log(np.abs(u)), 0.0)
        dc = np.where(np.abs(u) > 0, 2 * P[None, :, :, 1] * np.abs(u) ** (2 * P[None, :, :, 1] - 1) * np.sign(u)
                      / P[None, :, :, 0], 0.0) * mu2
    grads = np.stack([(G * 2 * P[None, :, :, 1] * t * mu2 / P[None, :, :, 0]).sum(0),
                      (G * -2 * t * logu * mu2).sum(0), (G * dc).sum(0)], axis=-1)
    g = grads.reshape(-1)
    new = P - step * (g / np.linalg.norm(g)).reshape(P.shape)
    new[:, :, 2] = np.clip(new[:, :, 2], lo[:, None], hi[:, None])
    return err, new


def plain_mamdani(theta: np.ndarray, X: np.ndarray, cons: np.ndarray, curves: np.ndarray, xs: np.ndarray):
    """Gaussian inputs (theta: 2 inputs x 3 terms x (sigma, c)), min AND, max-min, centroid."""
    p = theta.reshape(2, 3, 2)
    mu = np.exp(-((X[:, :, None] - p[None, :, :, 1]) ** 2) / (2 * p[None, :, :, 0] ** 2))  # (n, 2, 3)
    w = np.minimum(mu[:, 0, :, None], mu[:, 1, None, :]).reshape(len(X), 9)
    agg = np.max(np.minimum(w[:, :, None], curves[cons][None, :, :]), axis=1)
    return (agg @ xs / agg.sum(axis=1))[:, None]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--generations", type=int, default=8)
    args = ap.parse_args()

    train, _ = pairs()
    X, Y = train[:, :4], train[:, 4:]
    tree = initial_system("grid:2", X, Y[:, 0], COLUMNS[:4], "y")
    checked = check_fuzzy(load_tree(tree, SourceMap("<bench>"), ("fuzzy",)))["tuned"]
    anfis.train(checked.system, checked.rules, X, Y, 2)  # warm up numba and the imports
    (_, hist, _, _, _), t3 = best_of(args.repeats, lambda: anfis.train(checked.system, checked.rules, X, Y, 3))
    _, t1 = best_of(args.repeats, lambda: anfis.train(checked.system, checked.rules, X, Y, 1))
    # the last epoch of a run has no backward pass: one whole epoch is (t(3 epochs) - t(1 epoch)) / 2
    t_fdd = (t3 - t1) / 2
    P = np.array([[t.params for t in var.terms] for var in checked.system.inputs])
    lo, hi = np.array([v.range for v in checked.system.inputs]).T
    (err, P1), t_plain = best_of(args.repeats, lambda: plain_epoch(P, X, Y[:, 0], 0.01, lo, hi))
    assert abs(err - hist[0].training) <= 1e-9 * err, (err, hist[0].training)
    err2, _ = plain_epoch(P1, X, Y[:, 0], 0.01, lo, hi)
    assert abs(err2 - hist[1].training) <= 1e-9 * err2, (err2, hist[1].training)
    print("one anfis epoch, Mackey-Glass (500 rows, 16 rules, 104 parameters), best of", args.repeats)
    print(f"  fdd (fddcli.tune.anfis, general rule bases)   {t_fdd * 1e3:8.2f} ms")
    print(f"  plain numpy (this grid only)                   {t_plain * 1e3:8.2f} ms")
    print(f"  ratio fdd / plain                              {t_fdd / t_plain:8.2f}x")

    truth = check_fuzzy(load_text(MAMDANI, "plant.yaml", ("fuzzy",)))["plant"]
    rng = np.random.default_rng(7)
    Xm = rng.uniform(-1, 1, (60, 2))
    Ym = engine_outputs(truth.system, truth.rules, Xm)
    par = Parametrisation(truth.system, truth.rules, ["mf"])
    sign = rng.choice([-1.0, 1.0], par.size)
    moved = par.x0 + sign * 0.2 * np.where(np.arange(par.size) % 2 == 0, par.x0, 2.0)
    start, rules = par.apply(moved)
    start_par = Parametrisation(start, rules, ["mf"])
    t0 = time.perf_counter()
    theta, dhist, _ = optimise(start_par, Xm, Ym, "de", args.generations, 3)
    t_de = time.perf_counter() - t0

    from scipy import optimize

    xs = np.linspace(-1, 1, 101)
    out = truth.system.outputs[0]
    from fddcli.compile.membership import evaluate

    curves = np.array([evaluate(t.mf, t.params, xs) for t in out.terms])
    cons = np.array([r.consequent[0].term.index - 1 for r in truth.rules])
    np.testing.assert_allclose(plain_mamdani(start_par.x0, Xm, cons, curves, xs),
                               engine_outputs(start, rules, Xm), rtol=1e-9)

    def loss(th):
        return float(np.sqrt(np.mean((plain_mamdani(th, Xm, cons, curves, xs) - Ym) ** 2)))

    t0 = time.perf_counter()
    res = optimize.differential_evolution(loss, optimize.Bounds(start_par.lower, start_par.upper),
                                          maxiter=args.generations, seed=3, x0=start_par.x0, polish=True, tol=0.0,
                                          updating="deferred", workers=1)
    t_scipy = time.perf_counter() - t0
    print(f"de, Mamdani 3x3 recovery (60 rows, 12 parameters, {args.generations} generations + polish)")
    print(f"  fdd (compiled engine objective)   {t_de:8.2f} s   RMSE {dhist[-1].training:.3g}")
    print(f"  scipy + plain numpy Mamdani        {t_scipy:8.2f} s   RMSE {res.fun:.3g}")
    print(f"  ratio fdd / plain                  {t_de / t_scipy:8.2f}x")


if __name__ == "__main__":
    main()
