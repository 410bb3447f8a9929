"""Forward sensitivities of a plant's trajectory to its fault vector (the Jacobian of eq 2-18).

For x' = f(x, u, p(f_c)) + F f_c (eq 2-17) the sensitivity S = ∂x/∂f_c obeys
S' = f_x S + f_f with S(t_in) = 0; outputs y = g(x, u, p) + E f_c have
∂y/∂f_c = g_x S + g_f + E. :class:`SensitivityModel` holds f, f_x, f_f and
g, g_x, g_f as one compiled function each: symbolic derivatives of the
spec's expression trees (:mod:`fddcli.estimate.symbolic`) for ``ode``
plants, central differences of the plant's own ``rhs``/``output`` for the
others (state-space plants).

:func:`integrate` runs the classical fourth-order Runge-Kutta scheme over the
sample grid of the data (``substeps`` steps per sample interval, the inputs
linearly interpolated between samples, as ``simulate(inputs=...)`` does):
:func:`integrate_states` steps the state and keeps its stage points, and
:func:`state_sensitivities` gives what RK4 on the augmented system (x, S)
would — exactly the derivative of the discrete solution, so the
least-squares Jacobian is exact for the residual it is minimising — from one
vectorised evaluation of f_x, f_f at those points and a linear recurrence.
A Jacobian then costs about a quarter of a state integration, against the q
extra integrations of forward differences.

Identification replays the measured inputs, so controllers are off, and it
runs the equations as written: state limits (``min``/``max`` of a state) are
not applied.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ..errors import UsageError
from ..plants.core import Plant

#: fault kinds whose value enters the model smoothly: p (component, parameter), F/E (additive), the
#: applied input u_f = u + f (ū − u) (actuator, eq 1-2) and the sensed output y + f (ȳ − y) (sensor, eq 1-5)
ESTIMABLE = ("component", "parameter", "additive", "actuator", "sensor")
#: why the other kinds cannot be estimated
NOT_ESTIMABLE = {
    "stuck": "a stuck actuator holds the input it had when the fault began, an unknown time and value that "
             "the measured command does not carry; its degree is on/off (1 stuck), not a size to estimate",
    "leak": "a network leak is estimated by the static inverse model: use 'fdd invert'",
}


@dataclass(frozen=True)
class SensitivityModel:
    """f, ∂f/∂x, ∂f/∂f_c (and the same for the outputs) of a plant for chosen faults.

    ``blocks(p)`` returns ``fun(t (M,), X (n, M), U (m, M)) -> (f (n, M),
    fx (M, n, n), ff (M, n, q))`` with the parameter vector ``p`` fixed, at M
    points at once (every RK stage of a segment in one call);
    ``rhs(p)`` returns ``fun(t, x, u) -> f`` alone; ``out_blocks(p)`` gives
    ``fun(t, x, u) -> (g (r,), gx (r, n), gf (r, q))`` for the rows
    ``out_rows`` of the plant's outputs. ``param_rows`` (q,) is the row of p
    of each fault (−1 for additive faults) and ``F`` (n, q), ``E`` (r, q) the
    additive fault directions. ``input_blocks(p)`` gives
    ``fun(t (M,), X (n, M), U (m, M)) -> fu (M, n, m)``, ∂f/∂u (how noise in the
    measured inputs propagates, :func:`input_noise_gain`).
    """

    plant: Plant
    faults: tuple[str, ...]
    param_rows: np.ndarray
    F: np.ndarray
    E: np.ndarray
    out_rows: np.ndarray
    blocks: Callable
    rhs: Callable
    out_blocks: Callable
    input_blocks: Callable | None = None
    actuators: tuple[tuple[int, int, float], ...] = ()   # (fault column j, input i, ū): u_f = u + f_j (ū − u)
    sensors: tuple[tuple[int, int, float], ...] = ()     # (fault column j, row of out_rows, ȳ): y + f_j (ȳ − y)

    def params(self, values: np.ndarray) -> np.ndarray:
        """The plant's parameter vector with the fault values ``values`` (q,) written in."""
        p = self.plant.params.copy()
        rows = self.param_rows >= 0
        p[self.param_rows[rows]] = values[rows]
        return p

    def applied(self, U: np.ndarray, V: np.ndarray) -> np.ndarray:
        """The inputs the plant receives from the commanded ``U`` (m, M) under fault values ``V``
        (q, M) or (q,): u_f = u + f (ū − u) on each actuated input (eq 1-2); ``U`` itself without
        actuator faults."""
        if not self.actuators:
            return U
        Ua = np.array(U, dtype=float, copy=True)
        for j, i, off in self.actuators:
            Ua[i] = Ua[i] + V[j] * (off - Ua[i])
        return Ua


def _feedthrough(plant: Plant, spec, outputs: Sequence[str], inputs: Sequence[int]) -> str | None:
    """The first (output, input) pair of ``outputs`` that reads an actuated input directly (a D term),
    which the output sensitivities do not carry; None when there is none."""
    if not inputs or not outputs:
        return None
    if plant.matrices is not None:
        D = np.asarray(plant.matrices["D"], dtype=float) if plant.matrices.get("D") is not None else None
        if D is not None:
            for o in outputs:
                for i in inputs:
                    if D[plant.outputs.index(o), i] != 0:
                        return f"'{o}' reads input '{plant.inputs[i]}' (D)"
        return None
    if spec is not None and getattr(spec, "type", None) == "ode":
        from .. import expr as E

        for o in outputs:
            seen: set[str] = set()
            todo = [spec.outputs[o].expr]
            while todo:  # the output's names, through the definitions it uses
                for nm in E.names(E.parse(todo.pop())):
                    if nm.id not in seen:
                        seen.add(nm.id)
                        if nm.id in spec.definitions:
                            todo.append(spec.definitions[nm.id])
            for i in inputs:
                if plant.inputs[i] in seen:
                    return f"'{o}' reads input '{plant.inputs[i]}'"
    return None


def build_model(plant: Plant, faults: Sequence[str], spec=None, outputs: Sequence[str] = ()) -> SensitivityModel:
    """The sensitivity model of ``plant`` for the faults ``faults``.

    Parameters
    ----------
    plant : a built plant.
    faults : names of the estimated faults (kinds in :data:`ESTIMABLE`).
    spec : the plant's validated spec (``PlantSpec``); with an ``ode`` spec the
        derivatives are symbolic, otherwise central differences.
    outputs : the output names whose sensitivities are needed (may be empty).
    """
    fl = [plant.faults[f] for f in faults]
    for name, f in zip(faults, fl):  # UsageError for faults identification cannot estimate, saying why
        if f.kind not in ESTIMABLE:
            why = NOT_ESTIMABLE.get(f.kind, "")
            raise UsageError(f"fault '{name}' is of kind '{f.kind}', which identification cannot estimate"
                             f"{': ' + why if why else ''}; it estimates faults of kind "
                             f"{', '.join(repr(k) for k in ESTIMABLE)}")
    n = len(plant.states)
    rows = np.array([f.param_index if f.param_index is not None else -1 for f in fl], dtype=int)
    F = np.column_stack([f.F if (f.kind == "additive" and f.F is not None) else np.zeros(n) for f in fl]) \
        if fl else np.zeros((n, 0))
    out_rows = np.array([plant.outputs.index(o) for o in outputs], dtype=int)
    E = np.column_stack([f.E[out_rows] if (f.kind == "additive" and f.E is not None) else np.zeros(out_rows.size)
                         for f in fl]) if fl else np.zeros((out_rows.size, 0))
    actuators = tuple((j, f.input_index, float(f.offset)) for j, f in enumerate(fl) if f.kind == "actuator")
    reads = _feedthrough(plant, spec, outputs, [i for _, i, _ in actuators])
    if reads is not None:
        raise UsageError(f"an actuator fault on an input an output reads directly cannot be estimated yet: {reads}")
    out_index = {int(r): k for k, r in enumerate(out_rows)}
    sensors = tuple((j, out_index[f.output_index], float(f.offset)) for j, f in enumerate(fl)
                    if f.kind == "sensor" and f.output_index in out_index)
    if spec is not None and getattr(spec, "type", None) == "ode":
        funs = _symbolic(plant, spec, faults, rows, outputs)
    elif plant.matrices is not None and plant.dmatrices is not None:
        funs = _linear(plant, rows, out_rows)
    else:
        funs = _differences(plant, rows, out_rows)
    return SensitivityModel(plant, tuple(faults), rows, F, E, out_rows, *funs, actuators, sensors)


def _symbolic(plant: Plant, spec, faults, rows, outputs):
    """Compile f, f_x, f_f (and g, g_x, g_f) from the spec's trees (symbolic derivatives)."""
    from .. import expr as E
    from .symbolic import diff, is_zero

    states, inputs, params = plant.states, plant.inputs, plant.param_names
    symbols = {"t": E.Symbol("t")}
    symbols.update({s: E.Symbol("x", i) for i, s in enumerate(states)})
    symbols.update({u: E.Symbol("u", i) for i, u in enumerate(inputs)})
    symbols.update({p: E.Symbol("p", i) for i, p in enumerate(params)})
    variables = list(states) + [params[r] for r in rows if r >= 0] + list(inputs)
    defs: list[tuple[str, object]] = []
    known: dict[str, dict[str, str | None]] = {v: {} for v in variables}
    for name, text in spec.definitions.items():
        tree = E.parse(text)
        defs.append((name, tree))
        for v in variables:
            d = diff(tree, v, known[v])
            if is_zero(d):
                known[v][name] = None
            else:
                dname = f"d({name})/d({v})"
                defs.append((dname, d))
                known[v][name] = dname
    eqs = [E.parse(spec.equations[s]) for s in states]
    outs = [E.parse(spec.outputs[o].expr) for o in outputs]
    fvars = [params[r] if r >= 0 else None for r in rows]

    def jac_trees(trees):
        flat = list(trees)
        flat += [diff(t, s, known[s]) for t in trees for s in states]
        flat += [diff(t, v, known[v]) if v is not None else E.Num(0.0, 0) for t in trees for v in fvars]
        return flat

    args = ("t", "x", "u", "p")
    n, q, r = len(states), len(faults), len(outs)
    fb = E.compile_vector(jac_trees(eqs), symbols, args, defs, shape_from="x", name=f"{plant.name}_sens",
                          static="p")
    fr = E.compile_vector(eqs, symbols, args, defs, shape_from="x", name=f"{plant.name}_f", static="p")
    gb = E.compile_vector(jac_trees(outs), symbols, args, defs, shape_from="x", name=f"{plant.name}_gsens",
                          static="p") if outs else None

    def blocks(p):
        def at(t, X, U):
            M = X.shape[1]
            # one vectorised evaluation of the derivative trees at every stage point
            v = np.broadcast_to(np.asarray(fb(t, X, U, p), dtype=float), (n + n * n + n * q, M))
            return (v[:n], np.moveaxis(v[n:n + n * n].reshape(n, n, M), -1, 0),
                    np.moveaxis(v[n + n * n:].reshape(n, q, M), -1, 0))
        return at

    rhs = fr.bind

    def out_blocks(p):
        if gb is None:
            return lambda t, x, u: (np.empty(0), np.empty((0, n)), np.empty((0, q)))
        fun = gb.bind(p)

        def at(t, x, u):
            v = fun(t, x, u)
            return v[:r], v[r:r + r * n].reshape(r, n), v[r + r * n:].reshape(r, q)
        return at

    m = len(inputs)
    fu = E.compile_vector([diff(t, v, known[v]) for t in eqs for v in inputs] or [E.Num(0.0, 0)], symbols, args,
                          defs, shape_from="x", name=f"{plant.name}_usens", static="p")

    def input_blocks(p):
        def at(t, X, U):
            M = X.shape[1]
            if m == 0:
                return np.zeros((M, n, 0))
            v = np.broadcast_to(np.asarray(fu(t, X, U, p), dtype=float), (n * m, M))
            return np.moveaxis(v.reshape(n, m, M), -1, 0)
        return at

    return blocks, rhs, out_blocks, input_blocks


def _linear(plant: Plant, rows, out_rows):
    """f_x, f_f (and g_x, g_f) of a state-space plant from its matrices, exactly: with
    A(f) = A + Σ f_k ΔA_k (eq 1-10), f_x = A(f), ∂f/∂f_k = ΔA_k x + ΔB_k u, the same for C, D."""
    mat, dmat = plant.matrices, plant.dmatrices
    pf_rows = [f.param_index for f in plant.faults.values() if f.kind == "parameter"]
    pos = [pf_rows.index(r) if r in pf_rows else -1 for r in rows]  # each estimated fault's ΔM slot
    n, q = len(plant.states), rows.size

    def at(p, key):
        f = np.asarray(p, dtype=float)[pf_rows] if pf_rows else np.zeros(0)
        return mat[key] + (np.tensordot(f, dmat[key], 1) if pf_rows else 0.0)

    def blocks(p):
        A, B = at(p, "A"), at(p, "B")

        def fun(t, X, U):
            M = X.shape[1]
            ff = np.zeros((M, n, q))
            for j, k in enumerate(pos):
                if k >= 0:
                    ff[:, :, j] = (dmat["A"][k] @ X + dmat["B"][k] @ U).T
            return A @ X + B @ U, np.broadcast_to(A, (M, n, n)), ff
        return fun

    def rhs(p):
        A, B = at(p, "A"), at(p, "B")
        return lambda t, x, u: A @ x + B @ u

    def out_blocks(p):
        C, D = at(p, "C")[out_rows], at(p, "D")[out_rows]

        def fun(t, x, u):
            gf = np.zeros((out_rows.size, q))
            for j, k in enumerate(pos):
                if k >= 0:
                    gf[:, j] = dmat["C"][k][out_rows] @ x + dmat["D"][k][out_rows] @ u
            return C @ x + D @ u, C, gf
        return fun

    def input_blocks(p):
        B = at(p, "B")
        return lambda t, X, U: np.array(np.broadcast_to(B, (X.shape[1],) + B.shape))

    return blocks, rhs, out_blocks, input_blocks


def _differences(plant: Plant, rows, out_rows):
    """f_x, f_f (and g_x, g_f) by central differences of the plant's rhs/output, one batched call."""
    n, q = len(plant.states), rows.size

    def jac(fun, t, x, u, p, sel):
        hx = 1e-6 * np.maximum(1.0, np.abs(x))
        pr = rows[rows >= 0]
        hp = 1e-6 * np.maximum(1.0, np.abs(p[pr]))
        k = n + pr.size
        X = np.repeat(x[:, None], 2 * k + 1, axis=1)
        P = np.repeat(p[:, None], 2 * k + 1, axis=1)
        X[np.arange(n), 1 + np.arange(n)] += hx
        X[np.arange(n), 1 + k + np.arange(n)] -= hx
        P[pr, 1 + n + np.arange(pr.size)] += hp
        P[pr, 1 + k + n + np.arange(pr.size)] -= hp
        U = np.repeat(u[:, None], 2 * k + 1, axis=1)
        V = np.asarray(fun(t, X, U, P))[sel]
        d = (V[:, 1:1 + k] - V[:, 1 + k:]) / (2 * np.concatenate([hx, hp]))
        ff = np.zeros((V.shape[0], q))
        ff[:, rows >= 0] = d[:, n:]
        return V[:, 0], d[:, :n], ff

    def blocks(p):
        def at(t, X, U):
            parts = [jac(plant.rhs, float(t[i]), X[:, i], U[:, i], p, slice(None)) for i in range(X.shape[1])]
            return (np.stack([a for a, _, _ in parts], axis=1), np.stack([b for _, b, _ in parts]),
                    np.stack([c for _, _, c in parts]))
        return at

    def rhs(p):
        return lambda t, x, u: plant.rhs(t, x, u, p)

    def out_blocks(p):
        return lambda t, x, u: jac(plant.output, t, x, u, p, out_rows)

    def input_blocks(p):
        def at(t, X, U):
            M, m = X.shape[1], U.shape[0]
            out = np.empty((M, n, m))
            for i in range(M):
                hu = 1e-6 * np.maximum(1.0, np.abs(U[:, i]))
                Up = U[:, i][:, None] + np.diag(hu)
                Um = U[:, i][:, None] - np.diag(hu)
                Xr = np.repeat(X[:, i][:, None], m, axis=1)
                Pr = np.repeat(p[:, None], m, axis=1)
                fp = np.asarray(plant.rhs(float(t[i]), Xr, Up, Pr))
                fm = np.asarray(plant.rhs(float(t[i]), Xr, Um, Pr))
                out[i] = (fp - fm) / (2 * hu)
            return out
        return at

    return blocks, rhs, out_blocks, input_blocks


def segment_index(T: int, segments: int) -> np.ndarray:
    """Segment of each of the T − 1 sample intervals: ``segments`` nearly equal runs."""
    return np.minimum((np.arange(T - 1) * segments) // max(T - 1, 1), segments - 1)


def integrate(model: SensitivityModel, t: np.ndarray, U: np.ndarray, x0: np.ndarray, values: np.ndarray,
              seg: np.ndarray, substeps: int = 1, sensitivities: bool = True):
    """RK4 over the sample grid, with the forward sensitivities (eq 2-18's Jacobian).

    :func:`integrate_states`, then (with ``sensitivities``)
    :func:`state_sensitivities` from its stage points.

    Parameters
    ----------
    t : (T,) sample times.
    U : (m, T) input samples (linearly interpolated between samples).
    x0 : (n,) state at t[0].
    values : (q, K) fault values per segment (piecewise constant).
    seg : (T − 1,) segment of each sample interval (:func:`segment_index`).
    substeps : RK4 steps per sample interval.
    sensitivities : also integrate S = ∂x/∂values.

    Returns
    -------
    X : (n, T) states at the samples.
    S : (T, n, q·K) sensitivities (column k·q + j is fault j on segment k), or None.
    """
    X, points = integrate_states(model, t, U, x0, values, seg, substeps, record=sensitivities)
    if not sensitivities:
        return X, None
    return X, state_sensitivities(model, t, U, values, seg, substeps, points)


def integrate_states(model: SensitivityModel, t: np.ndarray, U: np.ndarray, x0: np.ndarray, values: np.ndarray,
                     seg: np.ndarray, substeps: int = 1, record: bool = False):
    """Classical RK4 of the state over the sample grid (arguments as :func:`integrate`).

    Returns X (n, T) and, with ``record``, the four stage states of every
    step ((T − 1)·substeps·4 arrays of shape (n,), in order) for
    :func:`state_sensitivities`; else None.
    """
    n = x0.size
    T = t.size
    X = np.empty((n, T))
    X[:, 0] = x0
    x = x0.astype(float).copy()
    F = model.F
    has_F = bool(F.size and np.any(F))
    points: list[np.ndarray] | None = [] if record else None
    funs = {}
    for i in range(T - 1):
        k = int(seg[i])
        if k not in funs:
            rhs = model.rhs(model.params(values[:, k]))
            funs[k] = (lambda t_, x_, u_, f=rhs, a=F @ values[:, k]: f(t_, x_, u_) + a) if has_F else rhs
        fun = funs[k]
        t0, dt = float(t[i]), float(t[i + 1] - t[i])
        # the applied inputs; u_f is affine in u, so interpolating it is interpolating u
        u0, u1 = model.applied(U[:, i], values[:, k]), model.applied(U[:, i + 1], values[:, k])
        du = u1 - u0
        h = dt / substeps
        for j in range(substeps):
            ta = t0 + j * h
            ua = u0 + du * (j / substeps)
            um = u0 + du * ((j + 0.5) / substeps)
            ub = u0 + du * ((j + 1.0) / substeps)
            x = _rk4(fun, ta, h, x, ua, um, ub, points)
        X[:, i + 1] = x
    return X, points


@dataclass(frozen=True)
class _Stages:
    """The RK4 stage times, inputs and states of every step, as :func:`integrate_states` took them."""

    steps: int
    i_s: np.ndarray        # (steps,) sample interval of each step
    h: np.ndarray          # (steps,) step length
    w: np.ndarray          # (4, steps) stage input weight of the interval's end sample
    t: np.ndarray          # (4, steps) stage times
    u: np.ndarray          # (4, m, steps) stage inputs applied to the plant
    x: np.ndarray          # (4, n, steps) stage states
    step_seg: np.ndarray   # (steps,) segment of each step
    uc: np.ndarray | None = None  # (4, m, steps) stage inputs commanded (with actuator faults)

    def groups(self):
        """Per segment k: (k, step indices, stage times (4·M,), states (n, 4·M), applied inputs (m, 4·M),
        commanded inputs (m, 4·M))."""
        n, m = self.x.shape[1], self.u.shape[1]
        uc = self.u if self.uc is None else self.uc
        for k in np.unique(self.step_seg):
            idx = np.flatnonzero(self.step_seg == k)
            yield (int(k), idx, self.t[:, idx].ravel(), self.x[:, :, idx].transpose(1, 0, 2).reshape(n, -1),
                   self.u[:, :, idx].transpose(1, 0, 2).reshape(m, -1),
                   uc[:, :, idx].transpose(1, 0, 2).reshape(m, -1))


def _stages(t: np.ndarray, U: np.ndarray, seg: np.ndarray, substeps: int, points: list, model=None,
            values=None) -> _Stages:
    """The stage points of :func:`integrate_states`' loop, batched over the steps (with ``model``'s
    actuator faults at ``values`` (q, K), the applied inputs beside the commanded)."""
    T = t.size
    steps = (T - 1) * substeps
    i_s, j_s = np.divmod(np.arange(steps), substeps)
    hs = (t[1:] - t[:-1])[i_s] / substeps
    frac = np.array([0.0, 0.5, 0.5, 1.0])[:, None]
    w = (j_s + frac) / substeps
    stage_u = U[:, i_s][None] + (U[:, i_s + 1] - U[:, i_s])[None] * w[:, None, :]  # (4, m, steps)
    n = points[0].size
    stage_x = np.array(points).reshape(steps, 4, n).transpose(1, 2, 0)            # (4, n, steps)
    step_seg = np.repeat(seg[:T - 1], substeps)
    stage_uc = None
    if model is not None and model.actuators:
        stage_uc = stage_u
        V = values[:, step_seg]  # (q, steps)
        UL = model.applied(U[:, i_s], V)
        UR = model.applied(U[:, i_s + 1], V)
        stage_u = UL[None] + (UR - UL)[None] * w[:, None, :]
    return _Stages(steps, i_s, hs, w, t[i_s] + (j_s + frac) * hs, stage_u, stage_x, step_seg, stage_uc)


def _transition(A: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Φ = I + h/6 (P1 + 2 P2 + 2 P3 + P4) of every RK4 step from the stage Jacobians A (4, steps, n, n)."""
    eye = np.eye(A.shape[-1])
    P1 = A[0]
    P2 = A[1] @ (eye + 0.5 * h * P1)
    P3 = A[2] @ (eye + 0.5 * h * P2)
    P4 = A[3] @ (eye + h * P3)
    return eye + (h / 6.0) * (P1 + 2.0 * (P2 + P3) + P4)


def _forcing(A: np.ndarray, B: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Γ = h/6 (G1 + 2 G2 + 2 G3 + G4) of every RK4 step; G is the stage recursion on the forcing
    terms B (4, steps, n, c)."""
    G1 = B[0]
    G2 = A[1] @ (0.5 * h * G1) + B[1]
    G3 = A[2] @ (0.5 * h * G2) + B[2]
    G4 = A[3] @ (h * G3) + B[3]
    return (h / 6.0) * (G1 + 2.0 * (G2 + G3) + G4)


def state_sensitivities(model: SensitivityModel, t: np.ndarray, U: np.ndarray, values: np.ndarray,
                        seg: np.ndarray, substeps: int, points: list, initial: bool = False) -> np.ndarray:
    """S = ∂x/∂values at the samples, (T, n, q·K), from the stage states of :func:`integrate_states`.

    With ``initial`` the first n columns are ∂x/∂x(t[0]) (S(t[0]) = I, the
    same recurrence without Γ), so S is (T, n, n + q·K): the initial state
    estimated with the faults.

    RK4 on the augmented system (x, S) evaluates f_x and f_f at exactly the
    state's stage points, and its S-update is linear in S:
    S_{s+1} = Φ_s S_s + Γ_s with P1 = A1, P2 = A2 (I + h/2 P1),
    P3 = A3 (I + h/2 P2), P4 = A4 (I + h P3), Φ = I + h/6 (P1 + 2 P2 + 2 P3 + P4),
    and Γ the same recursion on the f_f (+ F) terms. So f_x, f_f are evaluated
    in one vectorised call per segment, Φ and Γ batched over the steps, and
    only the (n × n)·(n × qK) recurrence is a loop — the same numbers as
    stepping (x, S) together, the exact derivative of the discrete solution.
    """
    q, K = values.shape
    T = t.size
    n = points[0].size
    st = _stages(t, U, seg, substeps, points, model, values)
    A = np.empty((4, st.steps, n, n))
    B = np.empty((4, st.steps, n, q))
    for k, idx, tt, XX, UU, UC in st.groups():
        p = model.params(values[:, k])
        _, fx, ff = model.blocks(p)(tt, XX, UU)
        if model.actuators:  # ∂f/∂f_j = ∂f/∂u_i · (ū − u_i) (eq 1-2)
            fu = model.input_blocks(p)(tt, XX, UU)
            ff = ff.copy()
            for j, i, off in model.actuators:
                ff[:, :, j] += fu[:, :, i] * (off - UC[i])[:, None]
        A[:, idx] = fx.reshape(4, idx.size, n, n)
        B[:, idx] = ff.reshape(4, idx.size, n, q) + model.F  # zeros without additive faults
    h = st.h[:, None, None]
    Phi = _transition(A, h)
    Gam = _forcing(A, B, h)
    off = n if initial else 0
    S_all = np.zeros((T, n, off + q * K))
    S = np.zeros((n, off + q * K))
    if initial:
        S[:, :n] = np.eye(n)
        S_all[0] = S
    for s in range(st.steps):
        k = int(st.step_seg[s])
        S = Phi[s] @ S
        S[:, off + k * q:off + (k + 1) * q] += Gam[s]
        if (s + 1) % substeps == 0:
            S_all[(s + 1) // substeps] = S
    return S_all


def input_noise_gain(model: SensitivityModel, t: np.ndarray, U: np.ndarray, values: np.ndarray, seg: np.ndarray,
                     substeps: int, points: list, readout: np.ndarray, keep: bool = False):
    """H = Σₜ Mₜ ∂x(tₜ)/∂u, the gain from white noise on the measured input samples to a readout (p, T·m).

    The same linearised RK4 recurrence as :func:`state_sensitivities`, with
    ∂f/∂u at the stage points and the stage inputs' linear interpolation
    weights between samples: Z ← Φ Z + Γ₀ Eᵢ + Γ₁ Eᵢ₊₁ with Z(t[0]) = 0 (the
    initial state is estimated). ``readout`` (T, p, n) maps the state at each
    sample to the estimate's score (Jₜᵀ W for a states fit), so the input
    noise's share of the estimate's covariance is A H diag(σᵤ²) Hᵀ A.
    Column i·m + k of H is input k at sample i. With ``keep`` it returns
    (H, (Φ̄, Γ̄₀, Γ̄₁)): the recurrence over each sample interval,
    z(tᵢ₊₁) = Φ̄ᵢ z(tᵢ) + Γ̄₀ᵢ δu(tᵢ) + Γ̄₁ᵢ δu(tᵢ₊₁), arrays (T − 1, n, n) and
    (T − 1, n, m) twice
    (the noise model's state-space form, for :func:`fddcli.estimate.identify.innovations`).
    """
    T = t.size
    m = U.shape[0]
    n = points[0].size
    st = _stages(t, U, seg, substeps, points, model, values)
    steps, i_s, wgt = st.steps, st.i_s, st.w
    A = np.empty((4, steps, n, n))
    Bu = np.empty((4, steps, n, m))
    for k, idx, tt, XX, UU, _ in st.groups():
        p = model.params(values[:, k])
        A[:, idx] = model.blocks(p)(tt, XX, UU)[1].reshape(4, idx.size, n, n)
        bu = model.input_blocks(p)(tt, XX, UU)
        for j, i, _off in model.actuators:  # noise on the command reaches the plant scaled by 1 − f
            bu[:, :, i] = bu[:, :, i] * (1.0 - values[j, k])
        Bu[:, idx] = bu.reshape(4, idx.size, n, m)
    h = st.h[:, None, None]
    Phi = _transition(A, h)
    # the stage inputs interpolate u[i] and u[i + 1] with weights 1 − w and w
    G0 = _forcing(A, Bu * (1.0 - wgt)[:, :, None, None], h)
    G1 = _forcing(A, Bu * wgt[:, :, None, None], h)
    Z = np.zeros((n, T * m))
    H = np.zeros((readout.shape[1], T * m))
    if keep:
        Pb = np.repeat(np.eye(n)[None], T - 1, axis=0)
        Gb0 = np.zeros((T - 1, n, m))
        Gb1 = np.zeros((T - 1, n, m))
    for s in range(steps):
        i = int(i_s[s])
        Z = Phi[s] @ Z
        Z[:, i * m:(i + 1) * m] += G0[s]
        Z[:, (i + 1) * m:(i + 2) * m] += G1[s]
        if keep:
            Pb[i] = Phi[s] @ Pb[i]
            Gb0[i] = Phi[s] @ Gb0[i] + G0[s]
            Gb1[i] = Phi[s] @ Gb1[i] + G1[s]
        if (s + 1) % substeps == 0:
            H += readout[i + 1] @ Z
    return (H, (Pb, Gb0, Gb1)) if keep else H


def _rk4(fun, t, h, x, ua, um, ub, points=None):
    """One RK4 step of x' = f + F f_c (``fun``); appends its four stage states to ``points`` when given."""
    k1 = fun(t, x, ua)
    x2 = x + 0.5 * h * k1
    k2 = fun(t + 0.5 * h, x2, um)
    x3 = x + 0.5 * h * k2
    k3 = fun(t + 0.5 * h, x3, um)
    x4 = x + h * k3
    k4 = fun(t + h, x4, ub)
    if points is not None:
        points.extend((x, x2, x3, x4))
    return x + (k1 + 2.0 * (k2 + k3) + k4) * (h / 6.0)


def choose_substeps(model: SensitivityModel, t: np.ndarray, U: np.ndarray, x0: np.ndarray, values: np.ndarray,
                    seg: np.ndarray, solver, limit: int = 64) -> int:
    """The fewest RK4 steps per sample interval (a power of 2) whose solution changes by less
    than the spec's tolerances (``solver``'s ``rtol``, ``atol``, ``max_step``: the plant's) when
    the steps are halved (step doubling)."""
    rtol, atol, max_step = solver.rtol, solver.atol, solver.max_step
    dt = float(np.max(np.diff(t))) if t.size > 1 else 1.0
    sub = 1
    if max_step:
        while dt / sub > max_step and sub < limit:
            sub *= 2
    prev, _ = integrate(model, t, U, x0, values, seg, sub, sensitivities=False)
    while sub < limit:
        nxt, _ = integrate(model, t, U, x0, values, seg, 2 * sub, sensitivities=False)
        err = np.abs(nxt - prev)
        if np.all(np.isfinite(nxt)) and np.all(err <= atol + rtol * np.abs(nxt)):
            return sub
        sub *= 2
        prev = nxt
    return sub
