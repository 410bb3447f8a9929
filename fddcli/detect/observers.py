"""Luenberger observers (section 5.2.2): gain design and the observer run.

* linear observer of eq. 5-5 for state-space plants, gain by pole placement
  (``scipy.signal.place_poles``) or the steady-state Kalman gain;
* nonlinear observer of eq. 5-7, ``dx̃/dt = f(x̃, u) + L (y − h(x̃, u))``,
  with a constant gain ``L`` designed on the linearisation or trained by
  steepest descent on the squared output error (eqs 5-8, 5-9) with the
  sensitivity ``∂x̃/∂L`` integrated alongside the observer (:func:`descend` is
  the descent itself, shared with the FDEDS observer of eq. 5-11).

Arrays: ``L`` (n, q) over the plant's states and measured outputs; signals
with time on the last axis (``u`` (m, T), ``y`` (q, T)).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import Named, NumericalError
from .residuals import Signals, nominal_scale, normalise


def place_gain(a: np.ndarray, c: np.ndarray, poles) -> np.ndarray:
    """Observer gain L with eig(A − L C) at ``poles`` (duality: place_poles(Aᵀ, Cᵀ)).

    Parameters
    ----------
    a : (n, n); c : (q, n); poles : n complex values (conjugate pairs)

    Returns
    -------
    ndarray, shape (n, q)
    """
    from scipy.signal import place_poles

    try:
        return place_poles(a.T, c.T, np.asarray(poles)).gain_matrix.T
    except ValueError as exc:
        raise NumericalError(f"pole placement failed: {str(exc).rstrip('.').lower()}") from None


def kalman_gain(a: np.ndarray, c: np.ndarray, q: np.ndarray, r: np.ndarray, discrete: bool) -> np.ndarray:
    """Steady-state Kalman gain (n, q) for process noise covariance ``q`` and measurement noise ``r``.

    Continuous: ``L = P Cᵀ R⁻¹`` with ``A P + P Aᵀ − P Cᵀ R⁻¹ C P + Q = 0``.
    Discrete (predictor form of eq. 5-5): ``L = A P Cᵀ (C P Cᵀ + R)⁻¹``.
    """
    from scipy.linalg import solve_continuous_are, solve_discrete_are

    try:
        if discrete:
            p = solve_discrete_are(a.T, c.T, q, r)
            return a @ p @ c.T @ np.linalg.inv(c @ p @ c.T + r)
        p = solve_continuous_are(a.T, c.T, q, r)
        return p @ c.T @ np.linalg.inv(r)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise NumericalError(f"the Riccati equation of the Kalman gain has no stabilising solution: "
                             f"{str(exc).rstrip('.').lower()}") from None


def state_scale(plant, c: np.ndarray | None = None) -> np.ndarray:
    """The magnitude of each state, shape (n,): its nominal value ``|x0|`` (declared initial or
    equilibrium), else the larger end of its declared ``min``/``max``, else the smallest change
    that moves a measured output by its nominal value (``nominal_j / |C_ji|``, with ``c`` the
    measured rows of C), else 1 (the state's unit)."""
    x0 = np.abs(np.asarray(plant.x0, dtype=np.float64))
    ends = [np.abs(np.asarray(v, dtype=np.float64)) for v in (plant.x_min, plant.x_max) if v is not None]
    bound = np.max(np.where(np.isfinite(ends), ends, 0.0), axis=0) if ends else np.zeros_like(x0)
    seen = np.ones_like(x0)
    if c is not None:
        gain = np.abs(np.asarray(c, dtype=np.float64))
        with np.errstate(divide="ignore"):
            per = np.where(gain > 0, nominal_scale(plant)[:, None] / gain, np.inf).min(axis=0)
        seen = np.where(np.isfinite(per), per, 1.0)
    return np.where(x0 > 0, x0, np.where(bound > 0, bound, seen))


def plant_rate(a: np.ndarray, dt: float | None, horizon: float) -> float:
    """The plant's slowest decay rate (1/s): the smallest ``−Re λ`` of the stable eigenvalues of A
    (a discrete plant: ``−ln|λ| / dt``); ``1 / horizon`` when no mode decays (integrators only)."""
    lam = np.linalg.eigvals(a)
    rates = -np.log(np.maximum(np.abs(lam), 1e-300)) / dt if dt is not None else -lam.real
    rates = rates[rates > 1e-12 * max(1.0, float(np.max(np.abs(rates), initial=0.0)))]
    return float(rates.min()) if rates.size else 1.0 / horizon


#: the fraction of a constant state-entering fault's open-loop residual the default gain keeps
RETAINED = 1.0 / np.sqrt(2.0)


def kalman_weights(plant, a: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The largest default Q (n, n) and R (q, q) of the Kalman gain, from the plant's own magnitudes.

    In the coordinates where every state is divided by its magnitude (:func:`state_scale`) and
    every measured output by its nominal value (the residuals' normalisation, section 6.2.1),
    ``Q = ω² I`` and ``R = I``, with ω the plant's slowest decay rate (:func:`plant_rate`; a
    discrete plant: ``1 − e^(−ω dt)``). For a first-order mode of rate α the observer's pole is
    then ``−√(α² + ω²)`` and a constant fault entering the state keeps a fraction
    ``α / √(α² + ω²) ≥ 1/√2`` of its open-loop residual: the observer corrects the initial state
    error at the plant's own pace without absorbing faults. Back in the plant's units,
    ``Q = ω² diag(x_scale²)`` and ``R = diag(nominal²)``, so the gain does not depend on the
    units a spec is written in.
    """
    sx, sy = state_scale(plant, c), nominal_scale(plant)
    omega = plant_rate(a, plant.dt, plant.duration)
    if plant.dt is not None:
        omega = 1.0 - np.exp(-omega * plant.dt)
    return np.diag((omega * sx) ** 2), np.diag(sy ** 2)


def retained_fraction(a: np.ndarray, c: np.ndarray, gain: np.ndarray, sy: np.ndarray, discrete: bool) -> float:
    """The smallest fraction of its open-loop residual that a constant fault entering one state
    keeps under the observer: ``min_i ‖W C (A − LC)⁻¹ e_i‖ / ‖W C A⁻¹ e_i‖`` (``W = diag(1/sy)``;
    a discrete plant: ``(I − A)⁻¹``), over the states whose fault the open-loop model sees at all;
    inf for a plant that is not open-loop stable (no open-loop residual to keep)."""
    n = a.shape[0]
    base = np.eye(n) if discrete else np.zeros((n, n))
    lam = np.linalg.eigvals(a)
    if np.any(np.abs(lam) >= 1.0) if discrete else np.any(lam.real >= 0.0):
        return float("inf")
    w = c / sy[:, None]
    open_dc = np.linalg.norm(w @ np.linalg.inv(base - a), axis=0)
    closed_dc = np.linalg.norm(w @ np.linalg.inv(base - (a - gain @ c)), axis=0)
    seen = open_dc > 1e-9 * open_dc.max()
    return float(np.min(closed_dc[seen] / open_dc[seen])) if seen.any() else float("inf")


def _kalman(plant, a, c, qm, rm) -> np.ndarray:
    """:func:`kalman_gain`, designed on A shifted by a hair into the stable region when the
    Riccati equation has no stabilising solution at A itself."""
    discrete = plant.dt is not None
    try:
        return kalman_gain(a, c, qm, rm, discrete)
    except NumericalError:
        # an unobservable mode on the stability boundary (a heading no output measures, λ = 0)
        # leaves the Riccati equation without a stabilising solution; designed on A shifted by a
        # hair, the gain moves every observable mode and leaves that one where no gain moves it
        shift = 1e-3 * plant_rate(a, plant.dt, plant.duration)
        a_shift = a * np.exp(-shift * plant.dt) if discrete else a - shift * np.eye(a.shape[0])
        try:
            return kalman_gain(a_shift, c, qm, rm, discrete)
        except NumericalError:
            pass
        raise


def default_gain(plant, a: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The default Kalman gain: Q, R of :func:`kalman_weights`, Q scaled down (by bisection over
    ``ρ² Q``, ρ in [1e-6, 1]) until a constant fault entering any state keeps at least 1/√2 of its
    open-loop residual (:func:`retained_fraction`); a strongly coupled plant (a reactor whose
    temperature and concentration drive each other) needs a smaller Q than a diagonal one."""
    qm, rm = kalman_weights(plant, a, c)
    sy, discrete = nominal_scale(plant), plant.dt is not None
    gain = _kalman(plant, a, c, qm, rm)
    if retained_fraction(a, c, gain, sy, discrete) >= RETAINED:
        return gain
    lo, hi = -6.0, 0.0  # log10 ρ: ρ = 1e-6 keeps (nearly) the open-loop residual
    best = _kalman(plant, a, c, qm * 1e-12, rm)
    for _ in range(10):  # ρ to within 1.4 % (6 decades / 2¹⁰)
        mid = 0.5 * (lo + hi)
        g = _kalman(plant, a, c, qm * 10.0 ** (2 * mid), rm)
        if retained_fraction(a, c, g, sy, discrete) >= RETAINED:
            lo, best = mid, g
        else:
            hi = mid
    return best


def design_gain(plant, method: str = "kalman", poles=None, q=None, r=None) -> np.ndarray:
    """A constant observer gain on the plant's (linearised) model at its initial point.

    ``kalman``: the steady-state Kalman gain; with ``q`` and/or ``r`` given, for process-noise
    covariance ``Q = diag(q)`` (one value per state, in the state's unit squared per second) and
    measurement-noise covariance ``R = diag(r)`` (one per measured output, in its unit squared),
    the one left out taking its value of :func:`kalman_weights`; with neither, the plant-scaled
    default of :func:`default_gain`.
    ``place``: the given ``poles`` (continuous-time, or z-plane for a discrete plant).
    """
    if plant.matrices is not None:
        a = np.asarray(plant.matrices["A"], float)
        c = np.asarray(plant.matrices["C"], float)[plant.measured_index]
    else:
        a, _, c_all, _ = plant.linearize()
        c = c_all[plant.measured_index]
    if method == "place":
        return place_gain(a, c, poles)
    if q is None and r is None:
        return default_gain(plant, a, c)
    q_default, r_default = kalman_weights(plant, a, c)
    qm = q_default if q is None else np.diag(np.asarray(q, dtype=np.float64))
    rm = r_default if r is None else np.diag(np.asarray(r, dtype=np.float64))
    return _kalman(plant, a, c, qm, rm)


def _lerp(t: np.ndarray, v: np.ndarray, tt: float) -> np.ndarray:
    """Linear interpolation of the rows of ``v`` (k, T) at the time ``tt`` (held outside [t0, tN])."""
    i = min(max(int(np.searchsorted(t, tt, side="right")) - 1, 0), t.size - 2)
    w = min(max((tt - t[i]) / (t[i + 1] - t[i]), 0.0), 1.0)
    return v[:, i] * (1.0 - w) + v[:, i + 1] * w


def run_observer(plant, sig: Signals, gain: np.ndarray, x0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Run the Luenberger observer (eq. 5-5 linear, 5-7 nonlinear) over measured signals; a
    continuous plant's is :func:`stream_observer`'s run fed the signals as one block.

    Returns
    -------
    x_hat : ndarray, shape (n, T)
    y_hat : ndarray, shape (q, T)  — the estimate of the measured outputs.
    """
    from ..data import Table
    from .residuals import signal_columns

    x0 = plant.x0 if x0 is None else x0
    if plant.dt is not None:
        return _run_discrete(plant, sig, gain, x0)
    table = Table(signal_columns(plant), np.vstack([sig.t[None, :], sig.u, sig.y]).T, "")
    blocks: list = []
    _observe(plant, gain, float(sig.t[-1]), iter([table]), "", x0, lambda ts, x_hat, u, y: blocks.append(x_hat))
    x_hat = np.concatenate(blocks, axis=1)
    return x_hat, output_estimate(plant, sig.t, x_hat, sig.u)


def _observer_rhs(plant, gain, u_at, y_at):
    """dx̃/dt = f(x̃, u) + L (y − h(x̃, u)) of eq. 5-7, u and y interpolated at the time."""
    p, meas = plant.params, plant.measured_index
    rhs, output = plant.rhs, plant.output

    def fn(tt, x):
        u = u_at(tt)
        return rhs(tt, x, u, p) + gain @ (y_at(tt) - output(tt, x, u, p)[meas])
    return fn


def output_estimate(plant, t, x_hat, u) -> np.ndarray:
    """ỹ = h(x̃, u) of the measured outputs at the samples (q, T), sample by sample."""
    return plant.output(t, x_hat, u, plant.params)[plant.measured_index]


def _window_interpolator(window, rows: str) -> Callable[[float], np.ndarray]:
    """:func:`_lerp` over the rows of a :class:`fddcli.detect.open_loop.Window` (``'u'`` or
    ``'y'``): rows are read until the window passes the time, so the interval and the weights are
    those of the whole table."""
    def at(tt: float) -> np.ndarray:
        w = window
        while not w.done and w.t[-1] <= tt:
            w.pull()
        if tt < w.t[0] and w.start:
            raise RuntimeError("the solver asked for a row already dropped")
        return _lerp(w.t, getattr(w, rows), tt)
    return at


def stream_observer(plant, gain: np.ndarray, t_end: float, chunks, file: str, raw: bool, write,
                    block_rows: int = 65536) -> tuple[int, tuple[float, ...]]:
    """The residuals y − ỹ of the continuous observer (eq. 5-7) over ``chunks`` of a table that
    ends at ``t_end``, chunk by chunk (:func:`_observe`). ``write(block)`` gets rows
    ``[time, r...]`` (normalised unless ``raw``).

    Returns ``(samples, peak |r| per residual)``.
    """
    peak = np.full(len(plant.measured), -np.inf)

    def emit(ts, x_hat, u, y) -> None:
        r = y - output_estimate(plant, ts, x_hat, u)
        if not raw:
            r = normalise(r, plant)
        np.fmax(peak, np.abs(r).max(axis=1), out=peak)
        write(np.vstack([ts[None, :], r]).T)

    return _observe(plant, gain, t_end, chunks, file, plant.x0, emit, block_rows), tuple(float(v) for v in peak)


def _observe(plant, gain: np.ndarray, t_end: float, chunks, file: str, x0, emit, block_rows: int = 65536) -> int:
    """The continuous observer (eq. 5-7) from ``x0`` over ``chunks`` of a table ending at ``t_end``:
    ``solve_ivp``'s loop with ``t_eval`` stepped by hand (:func:`fddcli.detect.open_loop.step_through`),
    reading rows as the solver reaches them. ``emit(t, x_hat, u, y)`` gets blocks of samples with
    their (finite) state estimates; returns the number of samples."""
    from ..simulate.run import solver_class, solver_options
    from .open_loop import SampleBuffer, Window, step_through

    window = Window(chunks, plant, file)
    t0 = window.begin()
    fn = _observer_rhs(plant, gain, _window_interpolator(window, "u"), _window_interpolator(window, "y"))

    def checked(ts, x_hat, u, y) -> None:
        if not np.all(np.isfinite(x_hat)):  # exit 5 naming the first sample whose estimate is not finite
            bad = ts[np.argmax(~np.all(np.isfinite(x_hat), axis=0))]
            raise NumericalError(f"the observer diverged: its state estimate is not finite from t = {bad:.6g}")
        emit(ts, x_hat, u, y)

    def failed(message: str) -> NumericalError:  # the solver stopped at the sample time buffer.reached
        return NumericalError(f"the observer diverged or its solver failed at t = {buffer.reached:.6g}: {message}")

    buffer = SampleBuffer(window, block_rows, checked)
    method, opts = solver_options(plant)
    solver = solver_class(method)(fn, t0, x0, float(t_end), vectorized=False, **opts)
    step_through(solver, window, buffer, failed)
    buffer.flush()
    window.check_end(t_end, buffer.emitted)
    return buffer.emitted


def _run_discrete(plant, sig, gain, x0):
    """x̃[k+1] = A x̃[k] + B u[k] + L (y[k] − ŷ[k]) as one linear system over [u; y] (scipy.signal.dlsim)."""
    from scipy.signal import dlsim

    meas = plant.measured_index
    a, b = np.asarray(plant.matrices["A"], float), np.asarray(plant.matrices["B"], float)
    c, d = np.asarray(plant.matrices["C"], float)[meas], np.asarray(plant.matrices["D"], float)[meas]
    ao, bo = a - gain @ c, np.hstack([b - gain @ d, gain])
    n = a.shape[0]
    _, _, x = dlsim((ao, bo, np.eye(n), np.zeros((n, bo.shape[1])), plant.dt),
                    np.vstack([sig.u, sig.y]).T, x0=x0)
    x = x.T
    return x, c @ x + d @ sig.u


def _jacobians(fun, t, x, u, p, k):
    """Central-difference Jacobian of ``fun(t, x, u, p)`` (k rows) at x (n,) → (k, n), batched in one call."""
    n = x.size
    h = 1e-6 * np.maximum(1.0, np.abs(x))
    xs = np.concatenate([x[:, None] + np.diag(h), x[:, None] - np.diag(h)], axis=1)
    us = np.repeat(u[:, None], 2 * n, axis=1)
    f = fun(t, xs, us, p)
    return (f[:k, :n] - f[:k, n:]) / (2 * h)


def _jacobians_over_time(fun, t, x, u, p):
    """Central-difference Jacobians of ``fun`` at every sample: x (n, T), u (m, T) → (k, n, T), one batched call."""
    n, big_t = x.shape
    h = 1e-6 * np.maximum(1.0, np.abs(x))                       # (n, T)
    eye = np.eye(n)[:, :, None] * h[None, :, :]                # (n, n, T): column i perturbs state i
    xs = np.concatenate([x[:, None, :] + eye, x[:, None, :] - eye], axis=1).reshape(n, 2 * n * big_t)
    us = np.repeat(u[:, None, :], 2 * n, axis=1).reshape(u.shape[0], 2 * n * big_t)
    ts = np.tile(t, 2 * n)
    f = fun(ts, xs, us, p).reshape(-1, 2 * n, big_t)
    return (f[:, :n] - f[:, n:]) / (2 * h[None, :, :])


@dataclass
class Training:
    """Result of :func:`train_gain`: the gain, the loss per epoch and whether it converged
    (stopped changing after falling by more than the tolerance, :func:`descend`)."""

    gain: np.ndarray
    losses: list[float] = field(default_factory=list)
    converged: bool = False


def _loss_and_gradient(plant, sig: Signals, gain: np.ndarray) -> tuple[float, np.ndarray]:
    """J and ∂J/∂L (eqs 5-8, 5-9) with the sensitivity S = ∂x̃/∂L integrated alongside the observer.

    J is the time average of ‖W (y − ỹ)‖², W = diag(1 / nominal). The
    sensitivity obeys ``dS/dt = (∂f/∂x − L ∂h/∂x) S + E`` with ``E`` the
    derivative of ``L e`` with respect to each entry of L (entry (i, j) gives
    ``e_j`` in row i), ``S(t0) = 0``; then ``∂ỹ/∂L = ∂h/∂x S``.
    """
    from scipy.integrate import solve_ivp

    from ..simulate.run import solver_options

    p, meas = plant.params, plant.measured_index
    n, q = gain.shape
    nl = n * q
    rhs, output = plant.rhs, plant.output
    rows = np.repeat(np.arange(n), q)  # entry (i, j) of L, row-major
    cols = np.tile(np.arange(q), n)

    def full(tt, xs, us, pp):
        return np.vstack([rhs(tt, xs, us, pp), output(tt, xs, us, pp)[meas]])

    def fn(tt, z):
        x, s = z[:n], z[n:].reshape(n, nl)
        u = _lerp(sig.t, sig.u, tt)
        e = _lerp(sig.t, sig.y, tt) - output(tt, x, u, p)[meas]
        jac = _jacobians(full, tt, x, u, p, n + q)
        fx, hx = jac[:n], jac[n:]
        ds = (fx - gain @ hx) @ s
        ds[rows, np.arange(nl)] += e[cols]
        return np.concatenate([rhs(tt, x, u, p) + gain @ e, ds.ravel()])

    z0 = np.concatenate([plant.x0, np.zeros(n * nl)])
    method, opts = solver_options(plant)
    sol = solve_ivp(fn, (sig.t[0], sig.t[-1]), z0, t_eval=sig.t, method=method, **opts)
    if sol.status < 0 or sol.t.size != sig.t.size or not np.all(np.isfinite(sol.y)):
        return float("inf"), np.zeros_like(gain)
    x, s = sol.y[:n], sol.y[n:].reshape(n, nl, -1)
    e = sig.y - output(sig.t, x, sig.u, p)[meas]                   # (q, T)
    w2 = 1.0 / nominal_scale(plant) ** 2
    loss = float(np.mean(np.sum(w2[:, None] * e ** 2, axis=0)))
    hx = _jacobians_over_time(lambda tt, xs, us, pp: output(tt, xs, us, pp)[meas], sig.t, x, sig.u, p)  # (q, n, T)
    dy = np.einsum("qnt,nlt->qlt", hx, s)                           # ∂ỹ/∂L, (q, nl, T)
    grad = -2.0 * np.mean(np.einsum("qt,qlt->lt", w2[:, None] * e, dy), axis=-1)
    return loss, grad.reshape(n, q)


def train_gain(plant, sig: Signals, gain0: np.ndarray, learning_rate: float, epochs: int, tol: float,
               report: Callable[[int, float], None] | None = None) -> Training:
    """Steepest descent ``L ← L − η ∂J/∂L`` (eqs 5-8, 5-9) over a fault-free training trajectory of a plant.

    See :func:`descend` for the stopping rule and the divergence error.
    """
    return descend(lambda gain: _loss_and_gradient(plant, sig, gain), gain0, learning_rate, epochs, tol, report)


def descend(objective: Callable[[np.ndarray], tuple[float, np.ndarray]], gain0: np.ndarray, learning_rate: float,
            epochs: int, tol: float, report: Callable[[int, float], None] | None = None,
            growth: float = 100.0) -> Training:
    """Steepest descent ``L ← L − η ∂J/∂L`` (eq. 5-8) on ``objective(L) -> (J, ∂J/∂L)``.

    Stops when the loss changes by less than ``tol`` relative to its value, or after ``epochs``.
    It has converged only when it stopped so *and* the loss fell, from the first epoch to the
    last, by more than ``tol`` of its first value: a gradient too small to move the gain (the loss
    flat from the first step) stops the descent as well, but that is no convergence.

    Raises
    ------
    NumericalError
        The loss became non-finite or grew above ``growth`` times its best value
        (the learning rate is too large): the message names the epoch and the loss.
    """
    res = Training(np.array(gain0, dtype=np.float64))
    best = float("inf")
    for epoch in range(1, epochs + 1):
        loss, grad = objective(res.gain)
        res.losses.append(loss)
        if report is not None:
            report(epoch, loss)
        if not np.isfinite(loss) or loss > growth * best:
            raise NumericalError(Named(f"observer training diverged at epoch {epoch}: loss '{loss:.6g}' "
                                       f"(best '{best:.6g}'); lower {{learning_rate}}", "learning_rate"))
        if len(res.losses) > 1 and abs(res.losses[-2] - loss) <= tol * max(loss, 1e-300):
            res.converged = res.losses[0] - loss > tol * res.losses[0]
            break
        best = min(best, loss)
        if epoch < epochs:  # the returned gain is always one whose loss was measured
            res.gain = res.gain - learning_rate * grad
    return res
