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

import itertools
from dataclasses import dataclass
from typing import Literal, Mapping, Sequence

import numpy as np

from ..errors import DataError, Named, UsageError, did_you_mean
from ..plants.core import Plant
from .sensitivity import (ESTIMABLE, NOT_ESTIMABLE, SensitivityModel, choose_substeps, input_noise_gain,
                          integrate_states, segment_index, state_sensitivities)
from .results import Collinear, Identification, NoiseLevel, Onset, Start, Trigger, Uncertainty, ranked

#: the trigger threshold, in noise levels (RMS of the fault-free residual over the baseline)
DEFAULT_TRIGGER = 5.0
#: consecutive samples above the threshold that open the window
DEFAULT_PERSISTENCE = 3
#: the default baseline: this fraction of the record's first samples, at least MIN_BASELINE of them
BASELINE_FRACTION = 0.2
MIN_BASELINE = 10
#: how the intervals are computed (named in the JSON)
INTERVAL_METHOD = "newey-west"
#: two faults whose estimates correlate beyond this (|ρ| of (JᵀJ)⁻¹) are named as nearly collinear
COLLINEAR = 0.95


def parse_window(text: str) -> tuple[float, float]:
    """``T_IN:T_F`` → (t_in, t_f); UsageError on anything else."""
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        lo, hi = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(Named(f"{{window}} expects 'T_IN:T_F' (two numbers), but found '{text}'", "window")) from None
    if not hi > lo:
        raise UsageError(Named(f"{{window}} needs T_IN < T_F, but found '{text}'", "window"))
    return lo, hi


def parse_bounds(items: Sequence[str] | Mapping[str, tuple[float, float]]) -> tuple[tuple[str, float, float], ...]:
    """``NAME=LO:HI`` items (or a {fault: (lo, hi)} mapping) → ((fault, lo, hi), ...); UsageError for
    a bad item or lo > hi. :func:`check_bounds` checks the names against a plant."""
    pairs = []
    for item in (items.items() if isinstance(items, Mapping) else items):
        if isinstance(item, str):
            name, sep, rng = item.partition("=")
            lo_s, sep2, hi_s = rng.partition(":")
            try:
                if not (sep and sep2):
                    raise ValueError
                lo, hi = float(lo_s), float(hi_s)
            except ValueError:
                raise UsageError(Named(f"{{bounds}} expects 'FAULT=LO:HI', but found '{item}'", "bounds")) from None
        else:
            name, (lo, hi) = item[0], map(float, item[1])
        if lo > hi:
            raise UsageError(Named(f"{{bounds}} for '{name}': lower bound '{lo:g}' is greater than upper bound "
                                   f"'{hi:g}'", "bounds"))
        pairs.append((name, lo, hi))
    return tuple(pairs)


def check_bounds(plant: Plant, bounds: tuple[tuple[str, float, float], ...]) -> dict[str, tuple[float, float]]:
    """The bound overrides as {fault: (lo, hi)}; UsageError for a fault the plant does not declare."""
    for name, _, _ in bounds:
        if name not in plant.faults:
            raise UsageError(Named(f"unknown fault '{name}' in {{bounds}}{did_you_mean(name, plant.faults)}",
                                   "bounds"))
    return {name: (lo, hi) for name, lo, hi in bounds}


@dataclass(frozen=True, kw_only=True)
class IdentifyOptions:
    """How :func:`identify` estimates: ``fdd identify``'s options, checked once, where they are made.

    ``faults`` to estimate (default: every estimable fault, :func:`select_faults`); ``window`` and
    ``baseline`` are (t0, t1) or 'T0:T1'; without a window the trigger opens it (``trigger`` noise
    levels, default :data:`DEFAULT_TRIGGER`, for ``persistence`` samples) for ``length`` seconds;
    ``segments`` piecewise-constant segments of f_c, or ``fit_onset``; ``starts`` seeded by ``seed``;
    ``bounds`` 'FAULT=LO:HI' overrides (or a mapping); ``normalize`` each signal by its RMS;
    ``max_nfev`` per start; ``jacobian`` 'sensitivity' (exact) or '2-point' (benchmarks). A bad value
    raises UsageError naming the parameter (:class:`~fddcli.errors.Named`: a command prints its flag).
    """

    faults: tuple[str, ...] = ()
    window: tuple[float, float] | None = None
    trigger: float | None = None
    length: float | None = None
    segments: int = 1
    starts: int = 5
    seed: int = 0
    bounds: tuple[tuple[str, float, float], ...] = ()
    normalize: bool = False
    max_nfev: int = 100
    baseline: tuple[float, float] | None = None
    persistence: int = DEFAULT_PERSISTENCE
    fit_onset: bool = False
    jacobian: Literal["sensitivity", "2-point"] = "sensitivity"

    def __post_init__(self):
        def set_(name, value):  # normalised values on a frozen dataclass
            object.__setattr__(self, name, value)

        if self.window is not None and self.trigger is not None:
            raise UsageError(Named("give either {window} or {trigger}, not both", "window", "trigger"))
        if self.length is not None and self.window is not None:
            raise UsageError(Named("{length} goes with the trigger, not with {window}", "length", "window"))
        if self.length is not None and not self.length > 0:
            raise UsageError(Named(f"{{length}} must be positive, but found '{self.length}'", "length"))
        for name in ("max_nfev", "segments", "starts", "persistence"):
            if getattr(self, name) < 1:
                raise UsageError(Named(f"{{{name}}} must be at least 1, but found '{getattr(self, name)}'", name))
        if self.fit_onset and self.segments > 1:
            raise UsageError(Named("{fit_onset} fits one abrupt fault; it cannot be combined with {segments}",
                                   "fit_onset", "segments"))
        if self.trigger is not None and not self.trigger > 0:
            raise UsageError(Named(f"{{trigger}} must be positive, but found '{self.trigger:g}'", "trigger"))
        if self.jacobian not in ("sensitivity", "2-point"):
            raise UsageError(Named(f"{{jacobian}} must be 'sensitivity' or '2-point', but found '{self.jacobian}'",
                                   "jacobian"))
        set_("faults", tuple(self.faults))
        set_("window", parse_window(self.window) if isinstance(self.window, str) else self.window)
        set_("baseline", parse_baseline(self.baseline) if isinstance(self.baseline, str) else self.baseline)
        set_("bounds", parse_bounds(self.bounds))


def left_out(plant: Plant) -> list[str]:
    """Why each fault the default selection leaves out cannot be estimated (one line each)."""
    return [f"fault '{n}' ({f.kind}) is not estimated: {NOT_ESTIMABLE.get(f.kind, 'not an estimable kind')}"
            for n, f in plant.faults.items() if f.kind not in ESTIMABLE]


def select_faults(plant: Plant, names: Sequence[str] | None) -> tuple[str, ...]:
    """The faults to estimate (default: every fault of the plant of an estimable kind,
    :func:`left_out` says why the others are not); UsageError for unknown names.

    A name may also be given as its output column, ``fault.<name>`` (what
    ``fdd simulate`` writes).
    """
    from ..plants.faults import FAULT_PREFIX

    if not names:
        if plant.type == "network":  # fdd invert: every leak
            return tuple(plant.faults)
        return tuple(n for n, f in plant.faults.items() if f.kind in ESTIMABLE)
    names = [n[len(FAULT_PREFIX):] if n.startswith(FAULT_PREFIX) and n not in plant.faults else n for n in names]
    for n in names:
        if n not in plant.faults:
            raise UsageError(f"unknown fault '{n}'{did_you_mean(n, plant.faults)}; the spec declares "
                             f"{', '.join(repr(f) for f in plant.faults)}")
    if len(set(names)) != len(names):
        raise UsageError(Named("{faults} names a fault twice", "faults"))
    return tuple(names)


def fault_scale(plant: Plant, name: str, bounds: tuple[float, float]) -> float:
    """What a degree of 1 means for a fault: its nominal scale, else the width of its bounds, else 1."""
    f = plant.faults[name]
    if f.nominal:
        return abs(float(f.nominal))
    if np.isfinite(bounds[1] - bounds[0]) and bounds[1] > bounds[0]:
        return float(bounds[1] - bounds[0])
    return 1.0


def _data(plant: Plant, table, outputs_first: bool = False):
    """(t, U, Y, signals, fit) from a measurement table; DataError on missing columns. The states are
    fitted when the table has them all, unless ``outputs_first`` and it has every measured output."""
    t = table.select(["time"])[:, 0]
    U = table.select(list(plant.inputs)).T
    if outputs_first and all(o in table.columns for o in plant.measured):
        signals, fit = plant.measured, "outputs"
    elif all(s in table.columns for s in plant.states):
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

def _observable(plant: Plant, x: np.ndarray, u: np.ndarray) -> bool:
    """Whether the measured outputs observe the state of the plant linearised at (x, u) (full rank)."""
    from ..plants.inspect import observability_rank

    try:
        A, _, C, _ = plant.linearize(x, u)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        return False
    C = np.asarray(C, dtype=float)
    if C.shape[0] == len(plant.outputs):
        C = C[list(plant.measured_index)]
    A = np.asarray(A, dtype=float)
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(C))):
        return False
    return observability_rank(A, C) == A.shape[0]


def _outputs(model: SensitivityModel, t, U, X, values, seg, S=None, off: int = 0):
    """The measured outputs (r, T) along a state trajectory, and with S their Jacobian (T, r, columns of S).

    ``off`` is the column of S where the fault columns start (n when the first
    n columns are the initial-state sensitivities)."""
    q, K = values.shape
    r = model.out_rows.size
    Y = np.empty((r, t.size))
    J = np.zeros((t.size, r, S.shape[2])) if S is not None else None
    funs = {}
    for i in range(t.size):
        k = int(seg[min(i, seg.size - 1)]) if i else int(seg[0])
        if k not in funs:
            funs[k] = model.out_blocks(model.params(values[:, k]))
        g, gx, gf = funs[k](float(t[i]), X[:, i], U[:, i])
        Y[:, i] = g + model.E @ values[:, k]
        if S is not None:
            J[i] = gx @ S[i]
            J[i, :, off + k * q:off + (k + 1) * q] += gf + model.E
        for j, row, ybar in model.sensors:  # y_f = y + f (ȳ − y) (eq 1-5)
            f = values[j, k]
            if S is not None:
                J[i, row] *= 1.0 - f
                J[i, row, off + k * q + j] += ybar - Y[row, i]
            Y[row, i] = Y[row, i] + f * (ybar - Y[row, i])
    return Y, J


def parse_baseline(text: str) -> tuple[float, float]:
    """``T0:T1`` → (t0, t1) for ``--baseline``; UsageError on anything else."""
    try:
        return parse_window(text)
    except UsageError:
        raise UsageError(Named(f"{{baseline}} expects 'T0:T1' (two numbers, T0 < T1), but found '{text}'",
                               "baseline")) from None


def baseline_samples(t: np.ndarray, baseline: tuple[float, float] | None,
                     before: float | None = None) -> np.ndarray | None:
    """The fault-free baseline's samples (T,) bool: ``baseline``, else the first
    :data:`BASELINE_FRACTION` of the record (ending before ``before``, a given
    window's start); None when that leaves fewer than :data:`MIN_BASELINE` samples."""
    if baseline is not None:
        return (t >= baseline[0]) & (t <= baseline[1])
    n = max(MIN_BASELINE, int(np.ceil(BASELINE_FRACTION * t.size)))
    sel = np.zeros(t.size, dtype=bool)
    sel[:n] = True
    if before is not None:
        sel &= t < before
    return sel if sel.sum() >= MIN_BASELINE else None


def input_noise(U: np.ndarray) -> np.ndarray:
    """White-noise level of each measured input (m,) from second differences: 1.4826 · median|Δ²u| / √6.

    Δ² of white noise of variance σ² has variance 6σ²; a true input that is
    smooth at the sample rate contributes ~u''·Δt² and the median ignores the
    few samples of a step. Zero for noise-free (or piecewise-linear) inputs.
    """
    if U.shape[1] < 3:
        return np.zeros(U.shape[0])
    d2 = U[:, 2:] - 2.0 * U[:, 1:-1] + U[:, :-2]
    return 1.4826 * np.median(np.abs(d2), axis=1) / np.sqrt(6.0)


def innovations(r: np.ndarray, steps, sigma_u: np.ndarray, sigma_w: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The fit residual r (T, s) whitened by a Kalman filter of the noise the model predicts; (s, T).

    Noise model (a states fit): the residual is z + v, v white measurement
    noise of σ_w per state (second differences of the data), z the response of
    the linearised model to white noise of σᵤ on the measured inputs, in
    state-space form over each sample interval with the input noise as a
    state: ξ = (z, δu), ξᵢ₊₁ = [[Φ̄ᵢ, Γ̄₀ᵢ], [0, 0]] ξᵢ + [[Γ̄₁ᵢ], [I]] δuᵢ₊₁
    (``steps`` from :func:`~fddcli.estimate.sensitivity.input_noise_gain`),
    z₀ = 0 (the initial state is estimated). The innovations, each
    normalised by the Cholesky factor of its covariance, are white with unit
    variance when the fault model is right, whatever the plant's time
    constants — which an AR model fitted to a short baseline is not.
    ``w`` (s,) are the residual's signal weights.
    """
    Pb, Gb0, Gb1 = steps
    T, s = r.shape
    n, m = Pb.shape[1], Gb0.shape[2]
    k = n + m
    Hm = np.zeros((s, k))
    Hm[:, :n] = np.diag(w)
    Rv = np.diag((np.maximum(sigma_w, 1e-12) * w) ** 2)
    Qu = np.diag(np.maximum(sigma_u, 0.0) ** 2)
    x = np.zeros(k)
    P = np.zeros((k, k))
    P[n:, n:] = Qu
    out = np.empty((s, T))
    for i in range(T):
        S = Hm @ P @ Hm.T + Rv
        L = np.linalg.cholesky(S)
        e = r[i] - Hm @ x
        out[:, i] = np.linalg.solve(L, e)
        K = np.linalg.solve(S, Hm @ P).T
        x = x + K @ e
        P = P - K @ Hm @ P
        if i < T - 1:
            F = np.zeros((k, k))
            F[:n, :n] = Pb[i]
            F[:n, n:] = Gb0[i]
            B = np.vstack([Gb1[i], np.eye(m)])
            x = F @ x
            P = F @ P @ F.T + B @ Qu @ B.T
    return out


def first_run(above: np.ndarray, persistence: int) -> int | None:
    """Index of the first sample that starts ``persistence`` consecutive True values of ``above`` (T,)."""
    if above.size < persistence:
        return None
    runs = np.convolve(above.astype(np.int64), np.ones(persistence, dtype=np.int64), mode="valid")
    hit = np.flatnonzero(runs == persistence)
    return int(hit[0]) if hit.size else None


@dataclass(frozen=True)
class _WindowFit:
    """The weighted least-squares problem of eq 2-18 over the estimation window: what every start shares.

    ``w`` weighs each signal (1 / its RMS with ``normalize``); ``x0m`` is the window's measured (or
    fault-free simulated) initial state, estimated with the faults when ``est_x0``; the fault vector
    has ``K`` segments of which ``free`` are estimated; ``exact`` takes the Jacobian from the forward
    sensitivities (else scipy's 2-point differences).
    """

    model: SensitivityModel
    fit: str
    t: np.ndarray
    U: np.ndarray
    Y: np.ndarray
    w: np.ndarray
    x0m: np.ndarray
    est_x0: bool
    K: int
    free: tuple[int, ...]
    sub: int
    exact: bool

    @property
    def off(self) -> int:
        """Where the fault sizes start in the parameter vector (after the initial state when estimated)."""
        return self.x0m.size if self.est_x0 else 0

    @property
    def cols(self) -> np.ndarray:
        """The parameters' columns of the full sensitivity matrix (state, then the free segments' faults)."""
        q, off = len(self.model.faults), self.off
        return np.concatenate([np.arange(off),
                               off + np.concatenate([np.arange(k * q, (k + 1) * q) for k in self.free])])

    def problem(self, seg):
        """fun, jac and evaluate of the weighted residual for the segment index ``seg`` (T − 1,)."""
        model, fit, t, U, Y, w = self.model, self.fit, self.t, self.U, self.Y, self.w
        x0m, est_x0 = self.x0m, self.est_x0
        K, free, sub, exact, off, cols = self.K, list(self.free), self.sub, self.exact, self.off, self.cols
        q, n = len(model.faults), x0m.size
        cache: dict = {}

        def unpack(theta):
            vals = np.zeros((q, K))
            vals[:, free] = theta[off:].reshape(len(free), q).T
            return (theta[:n] if est_x0 else x0m), vals

        def simulate_at(theta, record=exact):
            """The residual at theta, keeping the stage states for a Jacobian at the same point (one entry)."""
            key = theta.tobytes()
            if cache.get("key") != key or (record and cache["points"] is None):
                x0, vals = unpack(theta)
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
                    S = state_sensitivities(model, t, U, c["vals"], seg, sub, c["points"], initial=est_x0)
                    J = S if fit == "states" else _outputs(model, t, U, c["X"], c["vals"], seg, S, off)[1]
                J = (J * w[None, :, None])[:, :, cols].reshape(-1, cols.size)
                c["jac"] = J if c["finite"] else np.nan_to_num(J, nan=0.0, posinf=0.0, neginf=0.0)
            return c["jac"]

        def evaluate(theta):
            """Residual, exact Jacobian (after a 2-point run too: the intervals use it) and the run at theta."""
            J = jac(theta)
            return cache["r"], J, cache

        return fun, jac, evaluate

    def covariance(self, seg, r: np.ndarray, J: np.ndarray, run: dict, floor: np.ndarray):
        """The estimate's covariance at the best start (residual ``r``, Jacobian ``J``, its ``run``).

        Newey–West over the samples (:func:`~fddcli.estimate.uncertainty.hac_covariance`); when the
        measured inputs replayed into the model carry noise the residual cannot show (errors in
        variables), that noise is propagated through the linearised model to the estimate, and the
        residual is whitened by the innovations for the adequacy test. Returns (cov, iid cov, lags,
        input noise σ_u, interval method, whitened residual or None).
        """
        from .uncertainty import hac_covariance

        model, t, U, Y, w = self.model, self.t, self.U, self.Y, self.w
        Tn, s = t.size, Y.shape[0]
        J3 = J.reshape(Tn, s, J.shape[1])
        cov, iid, lags = hac_covariance(r.reshape(Tn, s), J3)
        sigma_u = input_noise(U)
        method, whitened = INTERVAL_METHOD, None
        if self.exact and self.fit == "states" and model.input_blocks is not None and np.any(sigma_u > 0):
            H, steps = input_noise_gain(model, t, U, run["vals"], seg, self.sub, run["points"],
                                        np.transpose(J3 * w[None, :, None], (0, 2, 1)), keep=True)
            Hs = H * np.tile(sigma_u, Tn)[None, :]
            A = np.linalg.pinv(J.T @ J)
            cov = cov + A @ (Hs @ Hs.T) @ A
            method = INTERVAL_METHOD + "+input-noise"
            try:
                whitened = innovations(r.reshape(Tn, s), steps, sigma_u, np.maximum(input_noise(Y), floor), w)
            except np.linalg.LinAlgError:  # a singular innovation covariance: fall back to the baseline's AR model
                whitened = None
        return cov, iid, lags, sigma_u, method, whitened


def _open_window(options: IdentifyOptions, t_all: np.ndarray, R: np.ndarray, noise: NoiseLevel | None,
                 base_sel: np.ndarray | None, file) -> tuple[tuple[float, float] | None, Trigger | None, str]:
    """The window the trigger opens: the first of ``options.persistence`` samples where the fault-free
    residual ``R``, in noise levels of the baseline, exceeds ``options.trigger``; it runs for
    ``options.length`` (to the end of the data by default) and, with ``fit_onset``, starts at the
    baseline's end. Returns (window, trigger, ''), or (None, None, why) for a record the
    trigger never fires on."""
    if noise is None:
        raise UsageError(Named("the trigger needs a fault-free baseline of at least "
                               f"{MIN_BASELINE} samples; give it with {{baseline}} T0:T1, or give {{window}}",
                               "baseline", "window"))
    persistence = options.persistence
    thr = DEFAULT_TRIGGER if options.trigger is None else float(options.trigger)
    z = np.max(np.abs(R) / noise.levels[:, None], axis=0)
    k = first_run(z > thr, persistence)
    if k is None:
        i = int(np.argmax(z))
        return None, None, (f"no fault to estimate: the residual never exceeds the trigger threshold '{thr:g}' "
                            f"(noise levels) for {persistence} samples running (largest: {z[i]:.4g} at "
                            f"t = {t_all[i]:g})")
    b_end = int(np.flatnonzero(base_sel)[-1])
    if k <= b_end or k < persistence:
        where = (f"within the fault-free baseline [{noise.baseline[0]:g}, {noise.baseline[1]:g}]" if k <= b_end
                 else "in the first samples of the record")
        raise DataError(Named(f"the trigger fires {where}, at t = {t_all[k]:g} (residual {z[k]:.4g} noise "
                              f"levels, threshold '{thr:g}', {persistence} samples running): the baseline is "
                              "not fault-free or the threshold is within the noise; give {baseline} over a "
                              "fault-free part, a larger {trigger}, or {window}", "baseline", "trigger", "window"),
                        file)
    t_in = float(t_all[k])
    t_f = float(t_all[-1]) if options.length is None else t_in + options.length
    trig = Trigger(threshold=thr, time=t_in, detected=float(t_all[k + persistence - 1]), persistence=persistence,
                   residual=float(z[k]), baseline=list(noise.baseline))
    start = float(t_all[b_end + 1]) if options.fit_onset else t_in
    return (start, min(t_f, float(t_all[-1]))), trig, ""


def identify(plant: Plant, model: SensitivityModel, table, options: IdentifyOptions = IdentifyOptions(), *,
             progress=None) -> Identification:
    """Estimate the fault vector of ``model.faults`` from a measurement table (eq 2-18).

    Parameters
    ----------
    plant, model : the plant and its sensitivity model (:func:`~fddcli.estimate.sensitivity.build_model`).
    table : an :class:`fddcli.data.Table` with ``time``, every input, and every
        state (or every measured output).
    options : :class:`IdentifyOptions`. Without ``window`` the window opens at the
        trigger: the first of ``persistence`` consecutive samples where the residual
        against the fault-free simulation, divided per signal by its noise level over
        the fault-free ``baseline`` (default: the first part of the record), exceeds
        ``trigger``; it runs for ``length`` (default: to the end of the data).
        DataError when the trigger fires within the baseline or the first samples
        (the record is not fault-free there, or the threshold is below the noise).
        ``segments`` is K, the number of piecewise-constant segments of f_c;
        ``fit_onset`` estimates the onset time t₀ with the sizes (the abrupt model
        f_c(t) = f_c·1[t ≥ t₀]): by the profile of the cost over the sample times
        of the window, with a likelihood-ratio interval (with a trigger the window
        then starts at the baseline's end).
    progress : optional callback ``progress(starts_done, starts, detail)`` as the starts begin (0 done,
        ``detail`` the window) and after each start (``detail``: its cost, and whether it converged).

    When every state is measured the window's initial state is estimated with
    the faults (from the measured one): fixing it at a noisy sample biases
    the sizes. Intervals are Newey–West (:func:`~fddcli.estimate.uncertainty.hac_covariance`);
    ``adequacy`` tests the residual (:func:`~fddcli.estimate.uncertainty.adequacy`).
    """
    if not model.faults:
        raise UsageError("no fault to estimate")
    rec = _record(plant, model, table, options)
    window, trig = options.window, None
    if window is None:
        window, trig, healthy = _open_window(options, rec.t, rec.R, rec.noise, rec.base_sel, table.file)
        if healthy:  # a healthy record: nothing to estimate, which is a result, not bad data
            return _healthy(plant, model.faults, rec, healthy)
    wf, mid, sel = _window_fit(plant, model, rec, window, options, table.file)
    box = _Box.of(rec, wf, options.max_nfev)
    seg, onset = segment_index(wf.t.size, wf.K), None
    if options.fit_onset:
        seg, onset = _profile_onset(wf, box, mid, trig.time if trig is not None else _trigger_bound(rec, sel, options))
    runs = _starts(wf, box, seg, options, progress)
    return _identification(plant, rec, wf, box, runs, seg, onset, trig, window[0])


@dataclass(frozen=True)
class _Record:
    """The whole measurement record and what every window of it shares: the samples ``t``, inputs
    ``U`` and fitted signals ``Y`` (states or outputs, ``fit``), the faults' bounds ``lo``/``hi`` and
    ``scale``, the fault-free run's start ``x_start``, substeps and residual ``R``, the baseline's
    samples ``base_sel`` and its ``noise`` level, and the solver's noise ``floor`` per signal."""

    t: np.ndarray
    U: np.ndarray
    Y: np.ndarray
    signals: tuple[str, ...]
    fit: str
    lo: np.ndarray
    hi: np.ndarray
    scale: np.ndarray
    x_start: np.ndarray
    base_sel: np.ndarray | None
    substeps: int
    R: np.ndarray
    floor: np.ndarray
    noise: NoiseLevel | None


def _record(plant: Plant, model: SensitivityModel, table, options: IdentifyOptions) -> _Record:
    """The record's checks, the faults' bounds and the fault-free run over the whole record."""
    from .uncertainty import baseline_noise

    names, baseline = model.faults, options.baseline
    q = len(names)
    bounds = check_bounds(plant, options.bounds)
    # sensor faults and additive faults without a state direction change the measured outputs but no
    # state: a states fit cannot see them
    only_outputs = [n for n, f in ((n, plant.faults[n]) for n in names)
                    if f.kind == "sensor" or (f.kind == "additive" and (f.F is None or not np.any(f.F)))]
    t_all, U_all, Y_all, signals, fit = _data(plant, table, bool(only_outputs))
    if fit == "states" and only_outputs:
        raise DataError(f"fault{'s' if len(only_outputs) > 1 else ''} "
                        f"{', '.join(repr(n) for n in only_outputs)} change the measured outputs "
                        "but no state, so they are estimated from the outputs: the data need every measured "
                        f"output ({', '.join(repr(o) for o in plant.measured)})", table.file, 1)
    lo, hi = np.array([bounds.get(n) or plant.faults[n].bounds or (0.0, np.inf) for n in names],
                      dtype=float).reshape(q, 2).T.copy()
    scale_fault = np.array([fault_scale(plant, n, (lo[j], hi[j])) for j, n in enumerate(names)])
    # the fault-free run of the trigger (and of output fits) starts from the plant's initial state when
    # the data start at t = 0: a noisy measured x(0) would leave a slowly decaying residual of its own;
    # data that start later (a running plant) start it from their first measured state
    x_start = Y_all[:, 0].copy() if fit == "states" and t_all[0] > 0 else plant.x0
    if baseline is not None and (baseline[0] < t_all[0] or baseline[1] > t_all[-1] + 1e-9 * max(1.0, abs(t_all[-1]))):
        raise DataError(f"the baseline [{baseline[0]:g}, {baseline[1]:g}] lies outside the data, which covers "
                        f"[{t_all[0]:g}, {t_all[-1]:g}]", table.file)
    base_sel = baseline_samples(t_all, baseline, options.window[0] if options.window is not None else None)
    if base_sel is not None and base_sel.sum() < 3:
        raise DataError(f"the baseline [{baseline[0]:g}, {baseline[1]:g}] holds {int(base_sel.sum())} samples; "
                        "the noise level needs at least 3", table.file)
    zero, seg = np.zeros((q, 1)), segment_index(t_all.size, 1)
    sub_all = choose_substeps(model, t_all, U_all, x_start, zero, seg, plant.solver)
    X, _ = integrate_states(model, t_all, U_all, x_start, zero, seg, sub_all)
    R = Y_all - (X if fit == "states" else _outputs(model, t_all, U_all, X, zero, seg)[0])  # the fault-free residual
    floor = plant.solver.atol + plant.solver.rtol * np.sqrt(np.mean(Y_all ** 2, axis=1))
    noise = None
    if base_sel is not None:
        bt = t_all[base_sel]
        noise = baseline_noise(R, base_sel, floor, (float(bt[0]), float(bt[-1])), signals)
    return _Record(t_all, U_all, Y_all, signals, fit, lo, hi, scale_fault, x_start, base_sel, sub_all, R, floor,
                   noise)


def _healthy(plant: Plant, names: tuple[str, ...], rec: _Record, message: str) -> Identification:
    """The result for a record the trigger never fires on: no fault found, nothing estimated."""
    q = len(names)
    return Identification(
        plant=plant.name, fit=rec.fit, signals=list(rec.signals), window=[float(rec.t[0]), float(rec.t[-1])],
        trigger=None, segments=[], converged=True, cost=0.0, substeps=rec.substeps, starts=[], faults=[],
        adequate=None, adequacy=None, noise=rec.noise,
        uncertainty=Uncertainty(method=INTERVAL_METHOD, level=0.95, lags=0, input_noise={}, inflation={}),
        onset=None, initial_state=None, fault_found=False, collinear=[], names=tuple(names),
        values=np.zeros((q, 0)), interval=np.zeros((q, 0, 2)), spread=np.zeros((q, 0, 2)), message=message,
        undetermined=())


def _window_fit(plant: Plant, model: SensitivityModel, rec: _Record, window, options: IdentifyOptions, file):
    """The least-squares problem over ``window`` (:class:`_WindowFit`), the faults' mid-range and the
    window's samples of the record; DataError when the window lies outside the data or is too short."""
    t_all, q, segments = rec.t, len(model.faults), options.segments
    t_in, t_f = window
    if t_in < t_all[0] or t_f > t_all[-1] + 1e-9 * max(1.0, abs(t_all[-1])):
        raise DataError(f"the window [{t_in:g}, {t_f:g}] lies outside the data, which covers "
                        f"[{t_all[0]:g}, {t_all[-1]:g}]", file)
    sel = (t_all >= t_in) & (t_all <= t_f)
    if sel.sum() < 2 * segments + 1 or sel.sum() * len(rec.signals) <= q * segments:
        raise DataError(f"the window [{t_in:g}, {t_f:g}] holds {int(sel.sum())} samples, too few for "
                        f"{q * segments} unknowns", file)
    t, U, Y = t_all[sel], rec.U[:, sel], rec.Y[:, sel]
    if rec.fit == "states":
        x0m = Y[:, 0].copy()
    else:
        Xn, _ = integrate_states(model, t_all, rec.U, rec.x_start, np.zeros((q, 1)), segment_index(t_all.size, 1))
        x0m = Xn[:, np.flatnonzero(sel)[0]]
    # the window's initial state is estimated with the faults whenever the data determine it: every state
    # measured, or outputs that observe it. Fixing it (at a noisy sample, or at the fault-free simulation's
    # state when the fault began before the window) biases the sizes and colours the residual
    est_x0 = rec.fit == "states" or _observable(plant, x0m, U[:, 0])
    sig_scale = np.ones(len(rec.signals))
    if options.normalize:
        sig_scale = np.sqrt(np.mean(Y ** 2, axis=1))
        sig_scale[sig_scale == 0] = 1.0
    K = 2 if options.fit_onset else segments
    free = [1] if options.fit_onset else list(range(K))
    lo, hi = rec.lo, rec.hi
    mid = np.clip(0.5 * (lo + np.where(np.isfinite(hi), hi, lo + rec.scale)), lo, hi)
    sub = choose_substeps(model, t, U, x0m, np.repeat(mid[:, None], K, axis=1), segment_index(t.size, K),
                          plant.solver)
    exact = options.jacobian == "sensitivity"
    return _WindowFit(model, rec.fit, t, U, Y, 1.0 / sig_scale, x0m, est_x0, K, tuple(free), sub, exact), mid, sel


@dataclass(frozen=True)
class _Box:
    """The bounds ``lo``/``hi`` and scales of the parameter vector (initial state, then the free
    segments' faults), where the starts are drawn (``finite_hi`` for open bounds), and ``max_nfev``."""

    lo: np.ndarray
    hi: np.ndarray
    x_scale: np.ndarray
    finite_hi: np.ndarray
    max_nfev: int

    @classmethod
    def of(cls, rec: _Record, wf: "_WindowFit", max_nfev: int) -> "_Box":
        lo, hi, off, kf = rec.lo, rec.hi, wf.off, len(wf.free)
        x_noise = (rec.noise.levels if (rec.noise is not None and rec.fit == "states")
                   else np.maximum(np.abs(wf.x0m), 1.0) * 1e-3)
        return cls(np.concatenate([np.full(off, -np.inf), np.tile(lo, kf)]),
                   np.concatenate([np.full(off, np.inf), np.tile(hi, kf)]),
                   np.concatenate([np.maximum(x_noise, 1e-12)[:off], np.tile(rec.scale, kf)]),
                   np.where(np.isfinite(hi), hi, lo + rec.scale), max_nfev)

    def solve(self, wf: "_WindowFit", seg, theta0, nfev: int | None = None):
        """Bounded trust-region least squares of ``wf``'s problem for the segment index ``seg`` from ``theta0``."""
        from scipy.optimize import least_squares

        fun, jac, _ = wf.problem(seg)
        return least_squares(fun, theta0, jac=jac if wf.exact else "2-point", bounds=(self.lo, self.hi),
                             method="trf", x_scale=self.x_scale, max_nfev=self.max_nfev if nfev is None else nfev,
                             xtol=1e-10, ftol=1e-10, gtol=1e-10)


def _trigger_bound(rec: _Record, sel: np.ndarray, options: IdentifyOptions) -> float | None:
    """For an onset fit in a given window: the first time the fault-free residual crosses the trigger
    there (the fault had started by then), or None (no baseline, or it never crosses)."""
    if rec.noise is None:
        return None
    z = np.max(np.abs(rec.R) / rec.noise.levels[:, None], axis=0)[sel]
    k = first_run(z > (DEFAULT_TRIGGER if options.trigger is None else float(options.trigger)), options.persistence)
    return float(rec.t[sel][k]) if k is not None else None


def _starts(wf: "_WindowFit", box: _Box, seg, options: IdentifyOptions, progress) -> list[Start]:
    """The optimiser run from ``options.starts`` points drawn uniformly in the bounds (``options.seed``)."""
    q, off, kf, t = len(wf.model.faults), wf.off, len(wf.free), wf.t
    lo = box.lo[off:off + q]  # the faults' lower bounds (the first free segment's)
    rng = np.random.default_rng(options.seed)
    runs: list[Start] = []
    if progress:  # the window is open: the optimisation starts
        progress(0, options.starts, f"window [{t[0]:g}, {t[-1]:g}]")
    for i in range(options.starts):
        f0 = np.tile(lo, kf) + rng.uniform(size=q * kf) * (np.tile(box.finite_hi, kf) - np.tile(lo, kf))
        sol = box.solve(wf, seg, np.concatenate([wf.x0m[:off], f0]))
        runs.append(Start(start=[float(v) for v in f0], estimate=[float(v) for v in sol.x[off:]],
                          cost=float(sol.cost), converged=bool(sol.status > 0), evaluations=int(sol.nfev),
                          status=int(sol.status), message=str(sol.message),
                          initial=sol.x[:off].copy() if wf.est_x0 else None))
        if progress:
            progress(i + 1, options.starts, f"cost {sol.cost:.4g}{'' if sol.status > 0 else ', not converged'}")
    return runs


def _identification(plant: Plant, rec: _Record, wf: "_WindowFit", box: _Box, runs: list[Start], seg,
                    onset: Onset | None, trig: Trigger | None, t_in: float) -> Identification:
    """The result at the best start: intervals from the covariance (bounds for the faults the data do
    not determine), the spread of the converged starts, adequacy and collinear pairs."""
    from .uncertainty import adequacy

    names, t, off, K = wf.model.faults, wf.t, wf.off, wf.K
    q = len(names)
    ok = [s for s in runs if s.converged]
    best = min(ok or runs, key=lambda s: s.cost)
    x0_best = best.initial if wf.est_x0 else None
    x_best = np.array(best.estimate)
    theta_best = np.concatenate([x0_best if wf.est_x0 else np.empty(0), x_best])
    _, _, evaluate = wf.problem(seg)
    r, Jb, run = evaluate(theta_best)
    cov, iid, lags, sigma_u, method, whitened = wf.covariance(seg, r, Jb, run, rec.floor)
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))[off:]
    sd_iid = np.sqrt(np.maximum(np.diag(iid), 0.0))[off:]
    Kf = len(wf.free)
    # a fault the fitted signals do not depend on (a zero Jacobian column: an actuator on a zero column
    # of B, a sensor fault in a states fit) is not determined by the data: its interval is its bounds
    norms = np.sqrt(np.sum(Jb[:, off:] ** 2, axis=0))
    blind = norms <= 1e-12 * max(float(norms.max(initial=0.0)), 1e-300)
    lo_t, hi_t = box.lo[off:], box.hi[off:]
    box_hi = np.tile(box.finite_hi, Kf)  # the bounds, or where the starts were drawn when the bounds are open
    interval = np.stack([np.clip(np.where(blind, lo_t, x_best - 1.96 * sd), lo_t, hi_t),
                         np.clip(np.where(blind, box_hi, x_best + 1.96 * sd), lo_t, hi_t)], axis=-1)
    undetermined = tuple(sorted({names[j % q] for j in np.flatnonzero(blind)}, key=names.index))
    interval = interval.reshape(Kf, q, 2).transpose(1, 0, 2)
    values = x_best.reshape(Kf, q).T
    with np.errstate(invalid="ignore", divide="ignore"):
        inflation = np.where(sd_iid > 0, sd / np.where(sd_iid > 0, sd_iid, 1.0), 1.0).reshape(Kf, q)[-1]
    pool = np.array([s_.estimate for s_ in ok]) if ok else x_best[None, :]
    spread = np.stack([pool.min(axis=0), pool.max(axis=0)], axis=-1).reshape(Kf, q, 2).transpose(1, 0, 2)
    if onset is not None:
        seg_times = np.array([[onset.time, t[-1]]])
    else:
        edges = np.concatenate([[0], np.flatnonzero(np.diff(seg)) + 1, [t.size - 1]])
        seg_times = np.array([[t[edges[k]], t[edges[k + 1]]] for k in range(K)])
    adq = adequacy((r.reshape(t.size, len(rec.signals)) / wf.w[None, :]).T, rec.noise, wf.cols.size, whitened)
    collinear = collinear_pairs(iid[off:, off:][(Kf - 1) * q:, (Kf - 1) * q:], names)
    uncertainty = Uncertainty(method=method, level=0.95, lags=lags,
                              input_noise={u: float(v) for u, v in zip(plant.inputs, sigma_u)},
                              inflation={nm: float(inflation[j]) for j, nm in enumerate(names)})
    return Identification(
        plant=plant.name, fit=rec.fit, signals=list(rec.signals), window=[float(t[0]), float(t[-1])], trigger=trig,
        segments=[[float(a), float(b)] for a, b in seg_times], converged=bool(ok), cost=best.cost, substeps=wf.sub,
        starts=runs,
        faults=ranked(plant, names, values[:, -1], rec.scale, onset.time if onset else t_in, "identification",
                      interval[:, -1], spread=[[float(v) for v in r] for r in spread[:, -1]],
                      segments=[[float(v) for v in r] for r in values], interval_method=[method] * q),
        adequate=adq.adequate, adequacy=adq, noise=rec.noise, uncertainty=uncertainty, onset=onset,
        initial_state=None if x0_best is None else dict(zip(rec.signals, (float(v) for v in x0_best))),
        fault_found=True, collinear=[Collinear(faults=[a, b], correlation=rho) for a, b, rho in collinear],
        names=tuple(names), values=values, interval=interval, spread=spread, message=best.message,
        undetermined=undetermined)


def collinear_pairs(cov: np.ndarray, names: Sequence[str], limit: float = COLLINEAR):
    """Pairs of faults whose estimates are nearly collinear: |ρ| > ``limit`` in the covariance ``cov``
    (q, q) of their estimates. Their columns of the Jacobian nearly coincide, so the data hardly
    tell them apart and the fit trades one size for the other (segment estimates flip between them).
    Returns ((a, b, ρ), ...), the most correlated first; a fault with no sensitivity is in no pair."""
    d = np.sqrt(np.maximum(np.diag(cov), 0.0))
    pairs = [(names[a], names[b], float(cov[a, b] / (d[a] * d[b])))
             for a, b in itertools.combinations(range(len(names)), 2) if d[a] > 0 and d[b] > 0]
    return tuple(sorted((p for p in pairs if abs(p[2]) > limit), key=lambda x: -abs(x[2])))


def _profile_onset(wf: _WindowFit, box: _Box, mid: np.ndarray, stop: float | None):
    """The onset index i₀ minimising the cost (profile over the window's sample times) and its interval.

    Abrupt model: the fault vector is 0 before t[i₀] and constant after. The
    cost C(i₀) = ½|r|² is minimised over the sizes (warm-started) at a coarse
    grid of 9 onsets, then at half the spacing around the best, down to one
    sample; the 95 % interval holds the onsets with 2 (C − C_min)/ŝ² ≤
    χ²₁(0.95) = 3.84 (the likelihood ratio), ŝ² = 2 C_min/(m − p) inflated by
    the Newey–West/iid variance ratio of the sizes, its edges found by
    bisection (the profile taken as unimodal). The search ends at ``stop``,
    the trigger's first sample, when there is one: the fault had started by then.
    Returns (segment index, :class:`Onset`).
    """
    from .uncertainty import hac_covariance

    t, off, p = wf.t, wf.off, wf.cols.size
    T = t.size
    last = T - 3 if stop is None else int(min(T - 3, np.searchsorted(t, stop, side="right") - 1))
    last = max(last, 0)
    costs: dict[int, tuple[float, np.ndarray]] = {}
    theta_first = np.concatenate([wf.x0m[:off], np.tile(mid, len(wf.free)) * 0.5])

    def seg_of(i0):
        return (np.arange(T - 1) >= i0).astype(int)

    def cost(i0):
        if i0 not in costs:
            near = min(costs, key=lambda i: abs(i - i0), default=None)  # warm start from the nearest onset
            sol = box.solve(wf, seg_of(i0), theta_first if near is None else costs[near][1], 50)
            costs[i0] = (float(sol.cost), sol.x.copy())
        return costs[i0][0]

    step = max(1, (last + 1) // 8)
    for i0 in sorted({*range(0, last + 1, step), last}):  # a coarse grid of onsets, the last one included
        cost(i0)
    best = min(costs, key=lambda i: costs[i][0])
    while step > 1:  # coarse to fine around the best onset so far
        step = max(1, step // 2)
        for i0 in (best - step, best + step):
            if 0 <= i0 <= last:
                cost(i0)
        best = min(costs, key=lambda i: costs[i][0])
    r, J, _ = wf.problem(seg_of(best))[2](costs[best][1])
    cmin = costs[best][0]
    s2 = 2 * cmin / max(r.size - p, 1)
    s_n = J.shape[0] // T
    cov, iid, _ = hac_covariance(r.reshape(T, s_n), J.reshape(T, s_n, p))
    d, di = np.diag(cov)[off:], np.diag(iid)[off:]
    infl = float(np.max(np.where(di > 0, d / np.where(di > 0, di, 1.0), 1.0))) if d.size else 1.0
    crit = 3.841458820694124 * s2 * max(infl, 1.0) / 2.0  # C − C_min ≤ χ²₁(0.95) ŝ²/2

    def inside(i0):
        return cost(i0) - cmin <= crit

    def edge(inner, outer):
        """The last onset inside the interval between ``inner`` (inside) and ``outer`` (bisection)."""
        if inside(outer):
            return outer
        while abs(outer - inner) > 1:
            mid_i = (inner + outer) // 2
            inner, outer = (mid_i, outer) if inside(mid_i) else (inner, mid_i)
        return inner

    a = edge(best, 0) if best > 0 else 0
    b = edge(best, last) if best < last else last
    lo_t = float(t[a - 1]) if a > 0 else float(t[0])  # the onset lies after the last excluded sample
    return seg_of(best), Onset(time=float(t[best]), interval=[lo_t, float(t[b])], method="profile-likelihood",
                               evaluated=len(costs), at_window_start=best == 0)

