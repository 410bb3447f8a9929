"""The event-based Luenberger observer of an FDEDS (thesis eq. 5-11).

An FDEDS is the nonlinear system q' = f̃(q, e) of eq. 5-10, its state
changes given by a compiled fuzzy rule base (:mod:`fddcli.des.fdeds`). The
observer runs the same model with the events it can see and corrects it with
the measured places::

    q̃' = f̃(q̃, e) + L (y − ỹ),    ỹ = h(q̃) = q̃[measured]

Fault events and unobservable events are the unknown inputs of section 5.2.2
(eq. 5-1): the observer gives them membership 0, so a fault event that moves
the system shows up in the residual r = y − ỹ. The observer is integrated by
the FDEDS integrator itself (:func:`fddcli.des.fdeds.integrate`, Euler
eq. 4-17 or ``solve_ivp`` eq. 4-20, clipped into [0, 1]); the measured places
ride along as extra event columns of the integrator's input so that the
correction term is held over each sample interval like the events.

The constant gain L is designed on the linearised rule base (Kalman, pole
placement) or trained by steepest descent on the squared output error over
fault-free data (eqs 5-8, 5-9, :func:`train_fdeds_gain`), with the
sensitivity ∂q̃/∂L carried through the same integration as the observer.

Arrays: ``mu`` (T, m) over the model's events, ``y`` (T, p) over the
measured places, ``L`` (n, p), time on the first axis as in the des layer.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError, NumericalError, did_you_mean


@dataclass(frozen=True, eq=False)
class CorrectedRules:
    """The observer's right-hand side in the shape :func:`fddcli.des.fdeds.integrate` expects.

    ``rate(q, z)`` with ``z = [mu, y]`` (B, m + p) returns
    f̃(q, mu) + (y − q[:, measured]) Lᵀ, shape (B, n) (eq. 5-11).
    """

    rules: object          # fddcli.des.fdeds.BoundRules
    n_events: int
    measured: np.ndarray   # (p,) place indices
    gain: np.ndarray       # (n, p)

    def rate(self, q: np.ndarray, z: np.ndarray) -> np.ndarray:
        m = self.n_events
        return self.rules.rate(q, z[:, :m]) + (z[:, m:] - q[:, self.measured]) @ self.gain.T


def known_events(model) -> np.ndarray:
    """Events the observer reads, shape (m,) bool: observable and not a fault event."""
    return np.array([bool(o) and c is None for o, c in zip(model.observable, model.fault_class)])


def linearize(model, q: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """∂f̃/∂q (n, n) of the rule base at one state ``q`` (n,) and events ``mu`` (m,), central differences.

    All 2n perturbed states go through the compiled rule base in one batch (:func:`_rate_and_jacobian`).
    """
    return _rate_and_jacobian(model.rules, q, mu)[1]


def design_fdeds_gain(model, measured: np.ndarray, mu0: np.ndarray, method: str = "kalman",
                      poles=None) -> np.ndarray:
    """A constant gain L (n, p) on the linearisation of f̃ at the model's initial state and events ``mu0``.

    ``kalman``: steady-state Kalman gain with Q = I and R = I (memberships
    share one scale); ``place``: eig(A − L C) at ``poles``. C selects the
    measured places.
    """
    from .observers import kalman_gain, place_gain

    a = linearize(model, np.asarray(model.initial, float), mu0)
    c = np.eye(model.n_places)[measured]
    if method == "place":
        return place_gain(a, c, poles)
    return kalman_gain(a, c, np.eye(model.n_places), np.eye(len(measured)), False)


@dataclass(frozen=True)
class FdedsData:
    """Observer inputs from a CSV table: ``t`` (T,), ``mu`` (T, m) with unknown events 0, ``y`` (T, p)."""

    t: np.ndarray
    mu: np.ndarray
    y: np.ndarray
    measured: np.ndarray
    dt: float


def fdeds_data(model, table, measured: list[str] | None = None) -> FdedsData:
    """Read ``time``, the known events and the measured places from a table (exit 4 on bad data).

    ``measured`` defaults to every place with a column in the table. Every
    value read must be a membership in [0, 1]; ``time`` must increase by a
    constant step (the integrator's Δt).
    """
    measured = observer_columns(model, table.columns, table.file, measured)
    t = table.column("time")
    if t.size < 2:
        raise DataError("expected at least 2 rows of data", table.file, 2)
    dt = float(t[1] - t[0])
    mu, y = observer_block(model, table, measured, None, dt, 0)
    return FdedsData(t, mu, y, np.array([list(model.places).index(p) for p in measured], np.int64), dt)


def observer_columns(model, columns, file: str, measured: list[str] | None = None) -> list[str]:
    """The measured places, ``measured`` or by default every place with a column; exit 4 naming
    the columns missing (time, the observable events, the measured places)."""
    places, events = list(model.places), list(model.events)
    if measured is None:
        measured = [p for p in places if p in columns]
        if not measured:
            raise DataError(f"no measured place: the data has no column named after a place of model "
                            f"'{model.name}' ({', '.join(repr(p) for p in places)})", file, 1)
    need = ["time", *(e for e, k in zip(events, known_events(model)) if k), *measured]
    missing = [c for c in need if c not in columns]
    if missing:
        raise DataError(f"missing column{'s' if len(missing) > 1 else ''} {', '.join(repr(c) for c in missing)} "
                        f"that the observer of model '{model.name}' needs (time, its observable events and "
                        "the measured places)", file, 1)
    return measured


def observer_block(model, table, measured: list[str], t_prev: float | None, dt: float, start: int):
    """The events ``mu`` (T, m, unknown ones 0) and measured places ``y`` (T, p) of rows ``start``…
    of a table (``table`` holds them), checked: each time step equal to ``dt`` (relative 1e-6;
    ``t_prev`` is the time of the row before, None for the first), each value a membership."""
    t = table.column("time")
    steps = np.diff(t) if t_prev is None else np.diff(np.concatenate([[t_prev], t]))
    first = start if t_prev is None else start - 1  # global index of the row each step starts from
    close = np.isclose(steps, dt, rtol=1e-6, atol=0)
    if not dt > 0 or not close.all():
        bad = 3 if not dt > 0 else first + int(np.argmax(~close)) + 3
        raise DataError("the fdeds observer needs 'time' to increase by a constant step (its integration "
                        "step), but the step changes here", table.file, bad)
    events, known = list(model.events), known_events(model)
    mu = np.zeros((t.size, len(events)))
    for j, e in enumerate(events):
        if known[j]:
            mu[:, j] = table.column(e)
    y = table.select(measured)
    for name, block in (("event", mu), ("place", y)):
        outside = (block < 0) | (block > 1)
        if outside.any():
            r, c = np.argwhere(outside)[0]
            col = (events if name == "event" else measured)[c]
            raise DataError(f"membership '{block[r, c]:g}' of {name} '{col}' is outside [0, 1]", table.file,
                            start + int(r) + 2)
    return mu, y


def check_measured(model, names: list[str]) -> list[str]:
    """The names of ``--measured``, each a place of the model (ValueError naming an unknown one)."""
    for n in names:
        if n not in model.places:
            raise ValueError(f"unknown place '{n}'{did_you_mean(n, model.places)}; the model declares "
                             f"{', '.join(repr(p) for p in model.places)}")
    return names


def run_fdeds_observer(model, data: FdedsData, gain: np.ndarray, q0: np.ndarray | None = None,
                       integrator: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Run the FDEDS Luenberger observer of eq. 5-11 over the data.

    Parameters
    ----------
    model : Automaton
        A lowered ``kind: fdeds`` model.
    data : FdedsData
    gain : ndarray, shape (n, p)
    q0 : ndarray, shape (n,), optional
        Initial estimate (default: the model's initial state).
    integrator : {'euler', 'solve_ivp'}, optional
        Default from the model spec.

    Returns
    -------
    q_hat : ndarray, shape (T, n)
        The estimate at each sample, before that sample's output corrects it.
    y_hat : ndarray, shape (T, p)
        ỹ = q̃[measured]; the residual is ``data.y - y_hat``.
    """
    rhs = CorrectedRules(model.rules, model.n_events, data.measured, np.asarray(gain, np.float64))
    start = np.asarray(model.initial if q0 is None else q0, np.float64)
    q_hat, _ = _observe(rhs, start, data.mu, data.y, data.dt, integrator or model.integrator)
    return q_hat, q_hat[:, data.measured]


def _observe(rhs: CorrectedRules, q0: np.ndarray, mu: np.ndarray, y: np.ndarray, dt: float, integrator: str,
             first: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The estimates before each sample's correction (T, n) and the state after the last (n,),
    from state ``q0`` (n,) over samples ``first``… (eq. 5-11); each step depends only on the state
    before it, so a table cut into blocks gives the one pass's estimates."""
    from ..des.fdeds import integrate

    out = integrate(rhs, q0[None, :], np.hstack([mu, y])[None], dt, integrator, first)[0]
    return out[:-1], out[-1]


def stream_fdeds_observer(model, chunks, gain_of, write, measured: list[str] | None = None, states: bool = False,
                          integrator: str | None = None):
    """The observer of eq. 5-11 over ``chunks`` (tables), chunk by chunk: :func:`fdeds_data` and
    :func:`run_fdeds_observer`'s numbers and messages, the state carried from chunk to chunk.

    ``gain_of(measured names, measured indices, mu0)`` gives L (n, p) once the first rows are read
    (``mu0``: the first row's events); ``write(columns, block)`` gets the rows
    ``[time, r.<place>..., (q.<place>...)]``.

    Returns
    -------
    fddcli.detect.residuals.ResidualRun
    """
    from .residuals import ResidualRun

    rows = 0
    t_prev = dt = rhs = q = peak = None
    columns: tuple[str, ...] = ()
    integ = integrator or model.integrator
    pending = None  # a first chunk of one row waits for the second row, which gives dt
    for table in chunks:
        if pending is not None:
            table = type(table)(table.columns, np.concatenate([pending.data, table.data]), table.file, 2)
            pending = None
        if rhs is None:
            measured = observer_columns(model, table.columns, table.file, measured)
            if table.data.shape[0] < 2:
                pending = table
                continue
            first = fdeds_data(model, table, measured)
            t, mu, y, dt = first.t, first.mu, first.y, first.dt
            gain = np.asarray(gain_of(measured, first.measured, mu[0]), np.float64)
            rhs = CorrectedRules(model.rules, model.n_events, first.measured, gain)
            q = np.asarray(model.initial, np.float64)
            columns = ("time", *(f"r.{m}" for m in measured)) + (
                tuple(f"q.{p}" for p in model.places) if states else ())
            peak = np.zeros(len(measured))
        else:
            t = table.column("time")
            mu, y = observer_block(model, table, measured, t_prev, dt, rows)
        q_hat, q = _observe(rhs, q, mu, y, dt, integ, rows)
        r = y - q_hat[:, rhs.measured]
        np.maximum(peak, np.abs(r).max(axis=0), out=peak)
        write(columns, np.hstack([t[:, None], r] + ([q_hat] if states else [])))
        rows += t.size
        t_prev = float(t[-1])
    if rhs is None:
        raise DataError("expected at least 2 rows of data", pending.file if pending is not None else "", 2)
    return ResidualRun(columns, rows, tuple(float(v) for v in peak), model.name, dt)


def _rate_and_jacobian(rules, q: np.ndarray, mu: np.ndarray, h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """f̃(q, mu) (n,) and ∂f̃/∂q (n, n) by central differences, the 2n + 1 states in one batch of the rules."""
    n = q.size
    eye = h * np.eye(n)
    f = rules.rate(np.concatenate([q[None, :], q[None, :] + eye, q[None, :] - eye]),
                   np.repeat(mu[None, :], 2 * n + 1, axis=0))
    return f[0], ((f[1:n + 1] - f[n + 1:]) / (2 * h)).T


def fdeds_loss_and_gradient(model, data: FdedsData, gain: np.ndarray,
                            integrator: str | None = None) -> tuple[float, np.ndarray]:
    """J and ∂J/∂L (eqs 5-8, 5-9) of the observer of eq. 5-11 with the sensitivity S = ∂q̃/∂L.

    J is the mean over the T samples of ‖y[k] − ỹ[k]‖², ỹ[k] = q̃[k][measured]
    as returned by :func:`run_fdeds_observer` (memberships share one scale, so
    no weighting); ∂J/∂L = −2 mean (y − ỹ)ᵀ S[measured]. S (n, n·p) obeys the
    sensitivity equation of eq. 5-9, ``dS/dt = (∂f̃/∂q − L C) S + E`` with
    ``E`` holding e_j in row i for entry L_ij and S(t0) = 0, integrated the way
    the observer is:

    * ``euler``: the derivative of the Euler step itself,
      ``S[k+1] = D (S[k] + Δt((∂f̃/∂q − L C) S[k] + E[k]))`` — the exact
      gradient of the discrete J;
    * ``solve_ivp``: [q̃, S] integrated together over each sample interval.

    D zeroes the rows of the places clipped to 0 or 1 (the clip's derivative),
    so J is only piecewise smooth: at a gain where a place just touches a bound
    (L = 0 with the initial state on the boundary, say) the gradient is one-sided.
    ∂f̃/∂q is taken by central differences through the compiled rule base at
    every state the observer visits.

    Returns
    -------
    loss : float
    grad : ndarray, shape (n, p)
    """
    rules = model.rules
    method = integrator or model.integrator
    gain = np.asarray(gain, np.float64)
    n, p = gain.shape
    nl = n * p
    meas, dt = data.measured, data.dt
    rows, cols, entries = np.repeat(np.arange(n), p), np.tile(np.arange(p), n), np.arange(nl)

    def derivatives(q, s, mu, y):
        e = y - q[meas]
        f, fq = _rate_and_jacobian(rules, q, mu)
        ds = fq @ s - gain @ s[meas]
        ds[rows, entries] += e[cols]
        return f + gain @ e, ds

    q = np.clip(np.asarray(model.initial, np.float64), 0.0, 1.0)
    s = np.zeros((n, nl))
    big_t = data.t.size
    loss, grad = 0.0, np.zeros(nl)
    if method != "euler":
        from scipy.integrate import solve_ivp
    for k in range(big_t):
        e = data.y[k] - q[meas]
        loss += float(e @ e)
        grad += e @ s[meas]
        if k == big_t - 1:
            break
        if method == "euler":
            dq, ds = derivatives(q, s, data.mu[k], data.y[k])
            q_next, s_next = q + dt * dq, s + dt * ds
        else:
            def fn(_t, z, mu=data.mu[k], y=data.y[k]):
                zq = z[:n]
                inside = ((zq >= 0.0) & (zq <= 1.0))[:, None]
                dq, ds = derivatives(np.clip(zq, 0.0, 1.0), z[n:].reshape(n, nl) * inside, mu, y)
                return np.concatenate([dq, ds.ravel()])

            sol = solve_ivp(fn, (0.0, dt), np.concatenate([q, s.ravel()]), rtol=1e-6, atol=1e-9)
            if not sol.success:
                raise NumericalError(f"solve_ivp failed at step {k + 1}: {sol.message}")
            q_next, s_next = sol.y[:n, -1], sol.y[n:, -1].reshape(n, nl)
        q = np.clip(q_next, 0.0, 1.0)
        s = s_next * ((q_next >= 0.0) & (q_next <= 1.0))[:, None]
    return loss / big_t, (-2.0 * grad / big_t).reshape(n, p)


def train_fdeds_gain(model, data: FdedsData, gain0: np.ndarray, learning_rate: float, epochs: int, tol: float,
                     report=None):
    """Steepest descent on J of :func:`fdeds_loss_and_gradient` over fault-free data (eqs 5-8, 5-9, 5-11).

    Returns a :class:`fddcli.detect.observers.Training`. Divergence raises
    NumericalError naming the epoch and the loss (:func:`fddcli.detect.observers.descend`)
    when the loss exceeds twice its best value: the clip into [0, 1] bounds J
    by p, so a gain that makes the observer unstable gives a bounded
    oscillation (J ≈ 0.1–0.2 on the shipped example, against 0.02 for L = 0),
    never the hundredfold growth that marks divergence of a plant observer.
    """
    from .observers import descend

    return descend(lambda gain: fdeds_loss_and_gradient(model, data, gain), gain0, learning_rate, epochs, tol,
                   report, growth=2.0)
