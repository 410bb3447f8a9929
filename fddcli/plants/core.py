"""The compiled plant: names, nominal vectors and the pure functions ``rhs`` and ``output``."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .faults import Fault


@dataclass(frozen=True)
class Loop:
    """A PI loop resolved to indices: u[input] = sat(K·e + I), e = r − y[measurement].

    The integrator state I obeys dI/dt = K/Ti·e + (sat(v) − v)/Tt
    (back-calculation anti-windup, Åström & Hägglund).
    """

    input: int
    measurement: int
    setpoint: float | None  # None: the measurement at the initial state
    K: float
    Ti: float
    Tt: float
    lo: float
    hi: float


@dataclass(frozen=True)
class PIBlock:
    """The plant's PI loops as one block between the measured outputs y and the inputs u.

    Its state is the loops' integrators I (one per loop, appended to the plant
    state by the simulator); ``refs`` are the setpoints r. For every loop j,
    v = K e + I, u[input] = sat(v) and dI/dt = K/Ti e + (sat(v) − v)/Tt with
    e = r − y[measurement] (back-calculation anti-windup, Åström & Hägglund).
    """

    loops: tuple[Loop, ...]
    refs: tuple[float, ...]

    def __len__(self) -> int:
        return len(self.loops)

    def rows(self) -> list[tuple]:
        """Per loop (input, measurement, K, Ti, Tt, lo, hi, r): the scalars the right-hand side reads."""
        return [(lp.input, lp.measurement, lp.K, lp.Ti, lp.Tt, lp.lo, lp.hi, float(r))
                for lp, r in zip(self.loops, self.refs)]

    @staticmethod
    def step(rows, y: list, integ: list, u) -> list:
        """One evaluation at a time instant: writes the loop inputs into ``u``; returns dI/dt."""
        dI = []
        for j, (ii, yi, Kj, Tij, Ttj, loj, hij, rj) in enumerate(rows):
            e = rj - y[yi]
            v = Kj * e + integ[j]
            us = min(max(v, loj), hij)
            u[ii] = us
            dI.append(Kj / Tij * e + (us - v) / Ttj)
        return dI

    def control(self, U: np.ndarray, measured, integ: np.ndarray) -> np.ndarray:
        """The loop inputs over time, in place: U (m, T), ``measured(j)`` the sensed y of loop j, I (loops, T)."""
        for j, lp in enumerate(self.loops):
            v = lp.K * (self.refs[j] - measured(j)) + integ[j]
            U[lp.input] = np.clip(v, lp.lo, lp.hi)
        return U


@dataclass(frozen=True)
class Plant:
    """A plant ready to simulate.

    ``rhs(t, x, u, p) -> dx`` and ``output(t, x, u, p) -> y`` take x of shape
    (n,) or (n, B) (a batch on the last axis), u of shape (m,) or (m, B) and the
    parameter vector p (parameters, then the parameter-like faults) and return
    (n,)/(n, B) and (ny,)/(ny, B). For a discrete state-space plant (``dt``
    set) ``rhs`` gives x[k+1].
    """

    name: str
    type: str
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    measured: tuple[str, ...]
    param_names: tuple[str, ...]
    params: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    rhs: Callable | None
    output: Callable | None
    faults: dict[str, Fault]
    scenarios: dict
    solver: object
    duration: float
    dt_sample: float
    description: str = ""
    source: str = ""
    dt: float | None = None
    x_min: np.ndarray | None = None
    x_max: np.ndarray | None = None
    loops: tuple[Loop, ...] = ()
    output_nominal: dict[str, float] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    matrices: dict[str, np.ndarray] | None = None
    dmatrices: dict[str, np.ndarray] | None = None  # parameter faults: ∂(A,B,C,D)/∂f, shape (nf, …)
    network: object | None = None
    network_spec: object | None = None
    equilibrium_start: bool = False

    @property
    def measured_index(self) -> np.ndarray:
        """Rows of ``output`` that are measured."""
        return np.array([self.outputs.index(m) for m in self.measured], dtype=int)

    def linearize(self, x: np.ndarray | None = None, u: np.ndarray | None = None,
                  p: np.ndarray | None = None, t: float = 0.0, eps: float = 1e-6):
        """(A, B, C, D) at (x, u) by central differences (exact for linear plants)."""
        x = self.x0 if x is None else np.asarray(x, float)
        u = self.u0 if u is None else np.asarray(u, float)
        p = self.params if p is None else p
        n, m = x.size, u.size
        hx = eps * np.maximum(1.0, np.abs(x))
        hu = eps * np.maximum(1.0, np.abs(u))
        X = np.concatenate([x[:, None] + np.diag(hx), x[:, None] - np.diag(hx),
                            np.repeat(x[:, None], 2 * m, axis=1)], axis=1)
        U = np.concatenate([np.repeat(u[:, None], 2 * n, axis=1), u[:, None] + np.diag(hu),
                            u[:, None] - np.diag(hu)], axis=1)
        with np.errstate(all="ignore"):  # a difference step may leave a square root's domain
            F = self.rhs(t, X, U, p)
            Y = self.output(t, X, U, p)
            A = (F[:, :n] - F[:, n:2 * n]) / (2 * hx)
            B = (F[:, 2 * n:2 * n + m] - F[:, 2 * n + m:]) / (2 * hu)
            C = (Y[:, :n] - Y[:, n:2 * n]) / (2 * hx)
            D = (Y[:, 2 * n:2 * n + m] - Y[:, 2 * n + m:]) / (2 * hu)
        return A, B, C, D

    def equilibrium(self, u: np.ndarray | None = None, x_guess: np.ndarray | None = None,
                    p: np.ndarray | None = None):
        """A state x* with rhs(x*, u) = 0 (x* = f(x*) for discrete plants), or None."""
        from scipy.optimize import root

        u = self.u0 if u is None else u
        p = self.params if p is None else p
        x0 = self.x0 if x_guess is None else x_guess
        if self.dt is not None:
            def fun(x):
                return self.rhs(0.0, x, u, p) - x
        else:
            def fun(x):
                return self.rhs(0.0, x, u, p)
        with np.errstate(all="ignore"):  # a trial point may leave a square root's domain: no equilibrium there
            sol = root(fun, x0, method="hybr")
            bad = (not sol.success or not np.all(np.isfinite(sol.x))
                   or not np.abs(fun(sol.x)).max() <= 1e-8 * max(1.0, np.abs(sol.x).max()))
        if bad:
            return None
        return sol.x
