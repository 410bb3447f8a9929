"""System-identification based fault estimation (eqs 2-17, 2-18).

The unknown fault vector f_c ≥ 0 of the fault model x' = f(x, u) + f_c
(eq 2-17; here any fault of kind component/parameter/additive of the plant)
is the minimiser of the mismatch between the simulated and the measured
states (eq 2-18, as least squares over the samples of [t_in, t_f]), or the
measured outputs when the data lacks some state. f_c is constant over the
window or piecewise constant over K segments (incipient faults).

The optimiser is ``scipy.optimize.least_squares`` (trust-region reflective,
bounds from the spec) with the exact Jacobian of the forward sensitivities
(:mod:`fddcli.estimate.sensitivity`), from several seeded starting points
drawn uniformly inside the bounds, as the thesis restarts from random
points. Every start is kept: the result reports how many converged and the
spread of their estimates, the convergence problem section 3.2.2 warns of.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from ..errors import DataError, UsageError, did_you_mean
from ..plants.core import Plant
from ..priority import FaultAssessment, rank_faults
from .sensitivity import (SensitivityModel, choose_substeps, integrate, integrate_states, segment_index,
                          state_sensitivities)


@dataclass(frozen=True)
class Start:
    """One optimiser run: its starting point, end point, cost and status."""

    x0: np.ndarray
    x: np.ndarray
    cost: float
    converged: bool
    status: int
    message: str
    nfev: int


@dataclass(frozen=True)
class Identification:
    """The result of :func:`identify`.

    ``values`` (q, K) are the best start's estimates per segment; ``faults``
    the shared priority/degree model, ranked by the last segment's degree.
    """

    faults: list[FaultAssessment]
    names: tuple[str, ...]
    values: np.ndarray
    interval: np.ndarray      # (q, K, 2) 95 % intervals from the Jacobian
    spread: np.ndarray        # (q, K, 2) min/max over the converged starts
    seg_times: np.ndarray     # (K, 2) start/end time of each segment
    window: tuple[float, float]
    cost: float
    converged: bool
    starts: list[Start]
    fit: str                  # "states" or "outputs"
    signals: tuple[str, ...]
    substeps: int
    message: str = ""
    trigger: dict | None = field(default=None)


def parse_window(text: str) -> tuple[float, float]:
    """``T_IN:T_F`` → (t_in, t_f); UsageError on anything else."""
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        lo, hi = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(f"--window expects 'T_IN:T_F' (two numbers), but found '{text}'") from None
    if not hi > lo:
        raise UsageError(f"--window needs T_IN < T_F, but found '{text}'")
    return lo, hi


def parse_bounds(items: Sequence[str], plant: Plant) -> dict[str, tuple[float, float]]:
    """``NAME=LO:HI`` items → {fault: (lo, hi)}; UsageError for bad names or lo > hi."""
    out = {}
    for item in items:
        name, sep, rng = item.partition("=")
        lo_s, sep2, hi_s = rng.partition(":")
        try:
            if not (sep and sep2):
                raise ValueError
            lo, hi = float(lo_s), float(hi_s)
        except ValueError:
            raise UsageError(f"--bounds expects 'FAULT=LO:HI', but found '{item}'") from None
        if name not in plant.faults:
            raise UsageError(f"unknown fault '{name}' in --bounds{did_you_mean(name, plant.faults)}")
        if lo > hi:
            raise UsageError(f"--bounds for '{name}': lower bound '{lo:g}' is greater than upper bound '{hi:g}'")
        out[name] = (lo, hi)
    return out


def select_faults(plant: Plant, names: Sequence[str] | None) -> tuple[str, ...]:
    """The faults to estimate (default: all of the plant's); UsageError for unknown names.

    A name may also be given as its output column, ``fault.<name>`` (what
    ``fdd simulate`` writes).
    """
    from ..faults import FAULT_PREFIX

    if not names:
        return tuple(plant.faults)
    names = [n[len(FAULT_PREFIX):] if n.startswith(FAULT_PREFIX) and n not in plant.faults else n for n in names]
    for n in names:
        if n not in plant.faults:
            raise UsageError(f"unknown fault '{n}'{did_you_mean(n, plant.faults)}; the spec declares "
                             f"{', '.join(repr(f) for f in plant.faults)}")
    if len(set(names)) != len(names):
        raise UsageError("--faults names a fault twice")
    return tuple(names)


def fault_scale(plant: Plant, name: str, bounds: tuple[float, float]) -> float:
    """What a degree of 1 means for a fault: its nominal scale, else the width of its bounds, else 1."""
    f = plant.faults[name]
    if f.nominal:
        return abs(float(f.nominal))
    if np.isfinite(bounds[1] - bounds[0]) and bounds[1] > bounds[0]:
        return float(bounds[1] - bounds[0])
    return 1.0


def _data(plant: Plant, table):
    """(t, U, Y, signals, fit) from a measurement table; DataError on missing columns."""
    t = table.select(["time"])[:, 0]
    U = table.select(list(plant.inputs)).T
    if all(s in table.columns for s in plant.states):
        signals, fit = plant.states, "states"
    elif all(o in table.columns for o in plant.measured):
        signals, fit = plant.measured, "outputs"
    else:
        missing = [s for s in plant.states if s not in table.columns]
        missing_o = [o for o in plant.measured if o not in table.columns]
        raise DataError(f"the measurements need every state ({', '.join(repr(s) for s in missing)} missing) "
                        f"or every measured output ({', '.join(repr(o) for o in missing_o)} missing)",
                        table.file, 1)
    Y = table.select(list(signals)).T
    if t.size < 3:
        raise DataError(f"expected at least 3 samples, but found {t.size}", table.file)
    if not np.all(np.diff(t) > 0):
        row = int(np.argmax(np.diff(t) <= 0)) + 3
        raise DataError("column 'time' must increase from row to row", table.file, row)
    return t, U, Y, tuple(signals), fit


def _outputs(model: SensitivityModel, t, U, X, values, seg, S=None):
    """The measured outputs (r, T) along a state trajectory, and with S their Jacobian (T, r, q·K)."""
    q, K = values.shape
    r = model.out_rows.size
    Y = np.empty((r, t.size))
    J = np.zeros((t.size, r, q * K)) if S is not None else None
    funs = {}
    for i in range(t.size):
        k = int(seg[min(i, seg.size - 1)]) if i else int(seg[0])
        if k not in funs:
            funs[k] = model.out_blocks(model.params(values[:, k]))
        g, gx, gf = funs[k](float(t[i]), X[:, i], U[:, i])
        Y[:, i] = g + model.E @ values[:, k]
        if S is not None:
            J[i] = gx @ S[i]
            J[i, :, k * q:(k + 1) * q] += gf + model.E
    return Y, J


def _predict(model: SensitivityModel, fit, t, U, x0, values, seg, sub, sens):
    """The fitted signals (states or outputs) and, with ``sens``, their Jacobian (T, r, q·K)."""
    X, S = integrate(model, t, U, x0, values, seg, sub, sensitivities=sens)
    if fit == "states":
        return X, S
    return _outputs(model, t, U, X, values, seg, S)


def nominal_residual(model: SensitivityModel, fit, t, U, Y, x0, scale, substeps) -> np.ndarray:
    """|measured − fault-free simulation| / scale, the largest over the signals, per sample (T,)."""
    q = len(model.faults)
    seg = segment_index(t.size, 1)
    Yh, _ = _predict(model, fit, t, U, x0, np.zeros((q, 1)), seg, substeps, False)
    return np.max(np.abs(Y - Yh) / scale[:, None], axis=0)


def identify(plant: Plant, model: SensitivityModel, table, *, window: tuple[float, float] | None = None,
             trigger: float | None = None, length: float | None = None, segments: int = 1, starts: int = 5,
             seed: int = 0, bounds: dict[str, tuple[float, float]] | None = None, normalize: bool = False,
             max_nfev: int = 100, jacobian: str = "sensitivity", progress=None) -> Identification:
    """Estimate the fault vector of ``model.faults`` from a measurement table (eq 2-18).

    Parameters
    ----------
    plant, model : the plant and its sensitivity model (:func:`~fddcli.estimate.sensitivity.build_model`).
    table : an :class:`fddcli.io.Table` with ``time``, every input, and every
        state (or every measured output).
    window : (t_in, t_f); or ``trigger``: t_in is the first sample where the
        fault-free simulation's residual exceeds this threshold, and the window
        runs for ``length`` (default: to the end of the data).
    segments : K, the number of piecewise-constant segments of f_c.
    starts, seed : multi-start count and the seed of the uniform starting points.
    bounds : per-fault (lo, hi) overriding the spec's.
    progress : optional callback ``progress(starts_done, starts)`` after each start.
    normalize : divide each signal's residual by its RMS over the window.
    max_nfev : evaluation budget of each start.
    jacobian : ``"sensitivity"`` (exact) or ``"2-point"`` (forward differences; benchmarks).
    """
    from scipy.optimize import least_squares

    names = model.faults
    q = len(names)
    if q == 0:
        raise UsageError("no fault to estimate")
    if segments < 1:
        raise UsageError(f"--segments must be at least 1, but found '{segments}'")
    if starts < 1:
        raise UsageError(f"--starts must be at least 1, but found '{starts}'")
    t_all, U_all, Y_all, signals, fit = _data(plant, table)
    lo = np.empty(q)
    hi = np.empty(q)
    for j, n in enumerate(names):
        b = (bounds or {}).get(n) or plant.faults[n].bounds or (0.0, np.inf)
        lo[j], hi[j] = b
    scale_fault = np.array([fault_scale(plant, n, (lo[j], hi[j])) for j, n in enumerate(names)])
    # the fault-free run of the trigger (and of output fits) starts from the plant's initial state when
    # the data start at t = 0: a noisy measured x(0) would leave a slowly decaying residual of its own;
    # data that start later (a running plant) start it from their first measured state
    x_start = Y_all[:, 0].copy() if fit == "states" and t_all[0] > 0 else plant.x0
    rtol, atol = plant.solver.rtol, plant.solver.atol
    trig = None
    sig_scale = np.ones(len(signals))
    if normalize:
        sig_scale = np.sqrt(np.mean(Y_all ** 2, axis=1))
        sig_scale[sig_scale == 0] = 1.0
    if window is None:
        if trigger is None:
            raise UsageError("give the estimation window with --window T_IN:T_F or a residual threshold "
                             "with --trigger")
        seg1 = segment_index(t_all.size, 1)
        sub_all = choose_substeps(model, t_all, U_all, x_start, np.zeros((q, 1)), seg1, rtol, atol,
                                  plant.solver.max_step)
        res = nominal_residual(model, fit, t_all, U_all, Y_all, x_start, sig_scale, sub_all)
        over = np.flatnonzero(res > trigger)
        if over.size == 0:
            k = int(np.argmax(res))
            raise DataError(f"the residual never exceeds the trigger threshold '{trigger:g}' (largest: "
                            f"{res[k]:.4g} at t = {t_all[k]:g}); there is no window to estimate over", table.file)
        t_in = float(t_all[over[0]])
        t_f = float(t_all[-1]) if length is None else t_in + length
        trig = {"threshold": float(trigger), "time": t_in}
        window = (t_in, min(t_f, float(t_all[-1])))
    t_in, t_f = window
    if t_in < t_all[0] or t_f > t_all[-1] + 1e-9 * max(1.0, abs(t_all[-1])):
        raise DataError(f"the window [{t_in:g}, {t_f:g}] lies outside the data, which covers "
                        f"[{t_all[0]:g}, {t_all[-1]:g}]", table.file)
    sel = (t_all >= t_in) & (t_all <= t_f)
    if sel.sum() < 2 * segments + 1 or sel.sum() * len(signals) <= q * segments:
        raise DataError(f"the window [{t_in:g}, {t_f:g}] holds {int(sel.sum())} samples, too few for "
                        f"{q * segments} unknowns", table.file)
    t, U, Y = t_all[sel], U_all[:, sel], Y_all[:, sel]
    if fit == "states":
        x0 = Y[:, 0].copy()
    else:
        seg1 = segment_index(t_all.size, 1)
        Xn, _ = integrate(model, t_all, U_all, x_start, np.zeros((q, 1)), seg1, 1, sensitivities=False)
        x0 = Xn[:, np.flatnonzero(sel)[0]]
    if normalize:
        sig_scale = np.sqrt(np.mean(Y ** 2, axis=1))
        sig_scale[sig_scale == 0] = 1.0
    K = segments
    seg = segment_index(t.size, K)
    mid = np.clip(0.5 * (lo + np.where(np.isfinite(hi), hi, lo + scale_fault)), lo, hi)
    sub = choose_substeps(model, t, U, x0, np.repeat(mid[:, None], K, axis=1), seg, rtol, atol,
                          plant.solver.max_step)
    w = 1.0 / sig_scale
    exact = jacobian == "sensitivity"
    cache: dict = {}

    def simulate_at(theta, record=exact):
        """The residual at theta, keeping the stage states for a Jacobian at the same point (one entry)."""
        key = theta.tobytes()
        if cache.get("key") != key or (record and cache["points"] is None):
            vals = theta.reshape(K, q).T
            with np.errstate(invalid="ignore", over="ignore"):  # trial points may blow the model up
                X, points = integrate_states(model, t, U, x0, vals, seg, sub, record=record)
                Yh = X if fit == "states" else _outputs(model, t, U, X, vals, seg)[0]
            r = ((Yh - Y) * w[:, None]).T.ravel()  # sample-major: (T·r,)
            finite = bool(np.all(np.isfinite(r)))
            if not finite:  # the model blew up at this trial point: a huge, flat cost
                r = np.where(np.isfinite(r), r, 1e150)
            cache.clear()
            cache.update(key=key, vals=vals, X=X, points=points, r=r, finite=finite, jac=None)
        return cache

    def fun(theta):
        return simulate_at(theta)["r"]

    def jac(theta):
        """The exact Jacobian from the forward sensitivities at the stage states fun kept."""
        c = simulate_at(theta, True)
        if c["jac"] is None:
            with np.errstate(invalid="ignore", over="ignore"):
                S = state_sensitivities(model, t, U, c["vals"], seg, sub, c["points"])
                J = S if fit == "states" else _outputs(model, t, U, c["X"], c["vals"], seg, S)[1]
            J = (J * w[None, :, None]).reshape(-1, q * K)
            c["jac"] = J if c["finite"] else np.nan_to_num(J, nan=0.0, posinf=0.0, neginf=0.0)
        return c["jac"]

    def evaluate(theta):
        """Residual and exact Jacobian at theta (after a 2-point run too: the intervals use it)."""
        J = jac(theta)
        return cache["r"], J

    lo_t, hi_t = np.tile(lo, K), np.tile(hi, K)
    rng = np.random.default_rng(seed)
    finite_hi = np.where(np.isfinite(hi_t), hi_t, lo_t + np.tile(scale_fault, K))
    runs: list[Start] = []
    for i in range(starts):
        x0s = lo_t + rng.uniform(size=q * K) * (finite_hi - lo_t)
        sol = least_squares(fun, x0s, jac=jac if exact else "2-point",
                            bounds=(lo_t, hi_t), method="trf", x_scale=np.tile(scale_fault, K),
                            max_nfev=max_nfev, xtol=1e-10, ftol=1e-10, gtol=1e-10)
        runs.append(Start(x0s, sol.x.copy(), float(sol.cost), bool(sol.status > 0), int(sol.status),
                          str(sol.message), int(sol.nfev)))
        if progress:
            progress(i + 1, starts)
    ok = [s for s in runs if s.converged]
    best = min(ok or runs, key=lambda s: s.cost)
    values = best.x.reshape(K, q).T
    r, Jb = evaluate(best.x)
    interval = _intervals(r, Jb, best.x, lo_t, hi_t).reshape(K, q, 2).transpose(1, 0, 2)
    pool = np.array([s.x for s in ok]) if ok else best.x[None, :]
    spread = np.stack([pool.min(axis=0), pool.max(axis=0)], axis=-1).reshape(K, q, 2).transpose(1, 0, 2)
    bounds_t = np.flatnonzero(np.diff(seg)) + 1
    edges = np.concatenate([[0], bounds_t, [t.size - 1]])
    seg_times = np.array([[t[edges[k]], t[edges[k + 1]]] for k in range(K)])
    last = values[:, -1]
    degrees = last / scale_fault
    ranked = rank_faults(list(names), degrees, degrees, [t_in] * q, "identification",
                         intervals=[tuple(interval[j, -1] / scale_fault[j]) for j in range(q)])
    idx = {n: j for j, n in enumerate(names)}
    faults = [replace(a, estimate=float(last[idx[a.name]]), unit=plant.faults[a.name].unit) for a in ranked]
    message = best.message
    return Identification(faults, tuple(names), values, interval, spread, seg_times, (float(t[0]), float(t[-1])),
                          best.cost, bool(ok), runs, fit, tuple(signals), sub, message, trig)


def _intervals(r, J, x, lo, hi) -> np.ndarray:
    """95 % intervals x ± 1.96 σ from cov = s² (JᵀJ)⁺, s² = |r|²/(m − n), clipped to the bounds; (n, 2)."""
    m, n = J.shape
    dof = max(m - n, 1)
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.pinv(J.T @ J)
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return np.stack([np.clip(x - 1.96 * sd, lo, hi), np.clip(x + 1.96 * sd, lo, hi)], axis=-1)
