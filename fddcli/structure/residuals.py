"""Numerical residual generators from MSO sets: the sequential plans of ``fdd structure resgen``, evaluated.

An MSO set has one equation more than unknowns. Its sequential residual
generator (Frisk, Krysander and Åslund, faultdiagnosistoolbox's
``SeqResGen``; Blanke et al., *Diagnosis and Fault-Tolerant Control*) computes the unknowns from the known signals with every
equation but one, in the order of the Hall blocks of the just-determined
rest, and evaluates the remaining equation as the residual, r = g(z, x),
which is zero on fault-free data: with an output equation left over, the
r_y = y − ŷ of section 2.2.1, and each residual one of the "structured
residuals" that section asks for (sensitive to the faults of its set only).

Integral causality only. A block ``integrate x from diff:x`` makes x a state
of the generator: the generators of the selected sets are one ODE whose
right-hand side runs the other blocks in order and returns the derivatives
the ``dyn:x`` blocks computed; it is integrated with the plant's own solver
and tolerances, stepped by hand as ``solve_ivp`` steps it
(:mod:`fddcli.detect.open_loop`), so the residuals stream in bounded memory.
Between samples the known signals are read as :class:`Interval` says (a
cubic where smooth, a zero-order hold at a step), and the default thresholds
come from the model's own healthy runs (:func:`calibrated`).
A block of one equation whose unknown is the one it defines (ẋ of ``dyn:x``,
d of ``def:d``, the applied input of ``act:u``) is evaluated; any other
block (an output equation solved for a state, an algebraic loop of several
equations) is solved by Newton's method with the Jacobian of the symbolic
derivatives of :func:`fddcli.estimate.symbolic.diff`, started at the
operating point. Derivative causality (a block that differentiates a
measured signal) is not done: a set whose generator needs it is refused.

Equations are the spec's own expression trees (never ``eval``), read
fault-free: every fault at 0 (component and parameter faults at 0, applied
inputs equal to their commands, additive and sensor faults absent). The
state limits of a spec (``min``/``max``) are not part of the structure; the
integrated states keep them, as the plant does.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..detect.open_loop import Window

#: Newton iterations per solved block before the solve counts as failed
NEWTON_STEPS = 50


class SolveFailed(ArithmeticError):
    """Newton's method did not converge on a block (``equations``) at time ``t``, or met a singular Jacobian."""

    def __init__(self, equations: tuple[str, ...], t: float):
        self.equations, self.t = equations, t
        super().__init__(f"Newton's method did not converge on {', '.join(equations)} at t = {t:.6g} (a singular "
                         "or non-finite Jacobian, or no solution near the operating point); name other MSO sets "
                         "with --mso")


@dataclass(frozen=True)
class Plan:
    """One MSO set's sequential generator as ``fdd structure resgen`` prints it.

    ``steps`` are ``(how, unknowns, equations)`` in computation order, ``how``
    one of ``integrate`` and ``solve``; ``residual`` the equation evaluated.
    """

    name: str
    faults: tuple[str, ...]
    residual: str
    steps: tuple[tuple[str, tuple[str, ...], tuple[str, ...]], ...]


def equation_trees(spec, plant, structure) -> dict[str, tuple[str | None, object, object]]:
    """The fault-free numerical form of every equation of a structure: name -> (defined, lhs, rhs).

    Each equation is ``lhs - rhs = 0`` over expression trees whose names are
    the structure's unknowns and known signals, the parameters and the
    constant definitions; ``defined`` is the unknown the equation defines
    explicitly (``lhs`` is that name), or None (a measured output, solved for
    what it contains). Differential constraints are left out: they are
    integrated, never evaluated.
    """
    from .. import expr as E

    if spec.type == "network":
        from .static import network_trees

        return network_trees(plant)
    zero = E.Num(0.0, 0)
    faults = {f: zero for f in spec.faults}
    states = list(plant.states)
    dname = {s: f"{s}+" if plant.dt is not None else f"{s}'" for s in states}
    signal = {u: (f"applied:{u}" if f"applied:{u}" in structure.unknowns else u) for u in plant.inputs}
    out: dict[str, tuple] = {}
    if spec.type == "ode":
        def tree(text):
            return _substitute(E.parse(text), {**faults, **{u: E.Name(v, 0) for u, v in signal.items() if u != v}})

        for s in states:
            out[f"dyn:{s}"] = (dname[s], E.Name(dname[s], 0), tree(spec.equations[s]))
        for o, d in spec.outputs.items():
            measured = o in plant.measured
            out[f"out:{o}"] = (None if measured else o, E.Name(o, 0), tree(d.expr))
        for n, text in spec.definitions.items():
            if n in structure.unknowns:
                out[f"def:{n}"] = (n, E.Name(n, 0), tree(text))
    else:
        M = plant.matrices
        names = [E.Name(s, 0) for s in states]
        ins = [E.Name(signal[u], 0) for u in plant.inputs]
        for r, s in enumerate(states):
            out[f"dyn:{s}"] = (dname[s], E.Name(dname[s], 0), _linear(M["A"][r], names, M["B"][r], ins))
        for r, o in enumerate(plant.outputs):
            out[f"out:{o}"] = (None if o in plant.measured else o, E.Name(o, 0),
                               _linear(M["C"][r], names, M["D"][r], ins))
    for u, v in signal.items():
        if u != v:
            out[f"act:{u}"] = (v, E.Name(v, 0), E.Name(u, 0))
    for f in spec.faults:
        if f"effect:{f}" in structure.unknowns:
            out[f"fault:{f}"] = (f"effect:{f}", E.Name(f"effect:{f}", 0), zero)
    return out


def varying_unknowns(trees: dict, signals, steps) -> int:
    """How many unknowns a generator's ``steps`` solve from equations whose Jacobian in them varies.

    A step that integrates, evaluates a definition, or solves equations whose
    Jacobian in its unknowns is constant (no name of ``signals``, the unknowns
    and known signals, in it: linear with constant coefficients) computes them
    wherever the model holds; any other solve has a Jacobian that depends on the
    operating point and can be singular there, as the stator currents solved
    from the torque Te = np M/Lr (ψ_ra i_sb − ψ_rb i_sa), linear in them with
    the flux as coefficient, are at a standstill's zero flux.
    """
    from ..estimate.symbolic import diff
    from .. import expr as E
    from ..expr.nodes import names

    signals = set(signals) | {"t"}
    count = 0
    for how, unknowns, eqs in steps:
        if how != "solve" or (len(eqs) == 1 and trees[eqs[0]][0] == unknowns[0]):
            continue
        g = [E.Binary("-", trees[e][1], trees[e][2], 0) for e in eqs]
        if any(n.id in signals for gi in g for u in unknowns for n in names(diff(gi, u, {}))):
            count += len(unknowns)
    return count


def _substitute(node, table: dict):
    from .. import expr as E

    if isinstance(node, E.Name) and node.id in table:
        return table[node.id]
    return E.map_children(node, lambda child: _substitute(child, table))


def _linear(row_x, names, row_u, ins):
    """The tree of Σ a_c x_c + Σ b_c u_c over the nonzero entries of a state-space row."""
    from .. import expr as E
    from ..expr.nodes import add, mul

    acc = E.Num(0.0, 0)
    for coef, name in list(zip(row_x, names)) + list(zip(row_u, ins)):
        if coef != 0:
            acc = add(acc, mul(E.Num(float(coef), 0), name))
    return acc


class _Block:
    """One solve step: explicit (``fn`` gives the unknowns) or implicit (``fn`` the residual, ``jac`` its
    Jacobian; ``linear`` when the Jacobian does not depend on the unknowns, so one Newton step is exact;
    ``constant`` when it depends on no variable at all, so it is evaluated once, into ``J``)."""

    def __init__(self, idx, names, fn, jac=None, linear=False, constant=False):
        self.idx, self.names, self.fn, self.jac, self.linear, self.constant = idx, names, fn, jac, linear, constant
        self.J = None


class Bank:
    """The residual generators of several MSO sets, stacked into one ODE.

    Attributes
    ----------
    names : the residual columns, ``r.<MSO name>``.
    known : the known signals the generators read (the plant's inputs, then its measured outputs).
    states : the generators' integrated unknowns, ``<MSO name>:<state>``.
    z0 : their initial values (the plant's initial state, its operating point).
    scale : each residual's normalisation (the nominal of its residual equation's output).
    """

    def __init__(self, spec, plant, structure, plans: list[Plan], key=None, calibrate: bool = True,
                 shared: dict | None = None):
        from .. import expr as E

        # what banks of the same spec, plant and structure have in common: the equations, the operating point
        # and the compiled solve steps (the default selection builds a bank per candidate set)
        self._shared = shared = {} if shared is None else shared
        self._args = spec, plant, structure
        if "trees" not in shared:
            shared["trees"] = equation_trees(spec, plant, structure)
        trees = shared["trees"]
        self.plant, self.plans = plant, plans
        self.names = tuple(f"r.{p.name}" for p in plans)
        self.known = tuple(plant.inputs) + tuple(plant.measured)
        variables = list(structure.unknowns) + list(self.known)
        self._vi = {v: i for i, v in enumerate(variables)}
        self._ki = np.array([self._vi[k] for k in self.known], dtype=np.intp)
        symbols = {v: E.Symbol("v", i) for i, v in enumerate(variables)}
        symbols["t"] = E.Symbol("t")
        pnames = list(spec.parameters)
        symbols.update({n: E.Symbol("p", i) for i, n in enumerate(pnames)})
        self._p = np.array([float(spec.parameters[n]) for n in pnames])
        consts = []
        if spec.type == "ode":
            consts = [(n, _substitute(E.parse(t), {f: E.Num(0.0, 0) for f in spec.faults}))
                      for n, t in spec.definitions.items() if n not in structure.unknowns]
        self._compile = lambda exprs, label, chain=(): E.compile_vector(
            exprs, symbols, ("t", "v", "p"), list(consts) + list(chain), shape_from="v", name=label)
        if "v0" not in shared:
            shared["v0"] = self._operating_point(trees)
        self._v0 = shared["v0"]
        self._gens = []
        states, z0 = [], []
        x0 = dict(zip(plant.states, plant.x0))
        for plan in plans:
            integ = [u for how, us, _ in plan.steps if how == "integrate" for u in us]
            dvars = [self._vi[f"{x}'"] for x in integ]
            blocks = self._blocks(trees, [(us, eqs) for how, us, eqs in plan.steps if how == "solve"])
            _, lhs, rhs = trees[plan.residual]
            res = self._compile([E.Binary("-", lhs, rhs, 0)], "residual")
            self._gens.append((len(states), [self._vi[x] for x in integ], dvars, blocks, res))
            states += [f"{plan.name}:{x}" for x in integ]
            z0 += [x0[x] for x in integ]
        self.states = tuple(states)
        self.z0 = np.array(z0, dtype=np.float64)
        # the spec's state limits, as the plant applies them (fddcli.plants.build._with_limits)
        names = [st.split(":", 1)[1] for st in states]
        lo = plant.x_min if plant.x_min is not None else np.full(len(plant.states), -np.inf)
        hi = plant.x_max if plant.x_max is not None else np.full(len(plant.states), np.inf)
        self._lo = np.array([lo[plant.states.index(x)] for x in names], dtype=np.float64)
        self._hi = np.array([hi[plant.states.index(x)] for x in names], dtype=np.float64)
        self.scale = np.array([self._scale(p) for p in plans], dtype=np.float64)
        self.stepping, self.fed = can_step(structure, self.known)
        self.threshold = calibrated(self, key) if calibrate else None

    def _blocks(self, trees, steps) -> list[_Block]:
        """The solve steps compiled: each run of explicit blocks into one function (the chain of its
        definitions, in order), each implicit block into its residual and Jacobian."""
        from ..estimate.symbolic import diff
        from .. import expr as E
        from ..expr.nodes import is_zero

        out: list[_Block] = []
        run: list[tuple[str, str]] = []
        done = self._shared.setdefault("blocks", {})

        def close():
            if run:
                key = tuple(run)
                if key not in done:
                    chain = [(u, trees[e][2]) for u, e in run]
                    fn = self._compile([E.Name(u, 0) for u, _ in run], "chain", chain)
                    done[key] = _Block([self._vi[u] for u, _ in run], tuple(e for _, e in run), fn)
                out.append(done[key])
                run.clear()

        for unknowns, eqs in steps:
            if len(eqs) == 1 and trees[eqs[0]][0] == unknowns[0]:
                run.append((unknowns[0], eqs[0]))
                continue
            close()
            key = (tuple(unknowns), tuple(eqs))
            if key not in done:
                g = [E.Binary("-", trees[e][1], trees[e][2], 0) for e in eqs]
                jac = [diff(gi, u, {}) for gi in g for u in unknowns]
                linear = all(is_zero(diff(j, u, {})) for j in jac for u in unknowns)
                constant = not any(n.id in self._vi or n.id == "t" for j in jac for n in E.names(j))
                done[key] = _Block([self._vi[u] for u in unknowns], tuple(eqs), self._compile(g, "block"),
                                   self._compile(jac, "jacobian"), linear, constant)
            out.append(done[key])
        close()
        return out

    def _operating_point(self, trees) -> np.ndarray:
        """Every variable at the plant's operating point: the start of each Newton solve and the value of an
        unknown an equation names but does not depend on (an edge left out of the structure)."""
        plant = self.plant
        if plant.type == "network":
            from .static import network_point

            return network_point(plant, self._vi)
        v = np.zeros(len(self._vi))
        for s, x in zip(plant.states, plant.x0):
            v[self._vi[s]] = x
        for u, x in zip(plant.inputs, plant.u0):
            v[self._vi[u]] = x
            if f"applied:{u}" in self._vi:
                v[self._vi[f"applied:{u}"]] = x
        with np.errstate(all="ignore"):
            y0 = plant.output(0.0, plant.x0, plant.u0, plant.params)
        for o, y in zip(plant.outputs, y0):
            if o in self._vi:
                v[self._vi[o]] = y
        # definitions in the order written (each may use the earlier ones)
        for e, (defined, _, rhs) in trees.items():
            if e.startswith("def:"):
                with np.errstate(all="ignore"):
                    val = float(self._compile([rhs], e)(0.0, v[:, None], self._p)[0, 0])
                v[self._vi[defined]] = val if np.isfinite(val) else 0.0
        return v

    def _scale(self, plan: Plan) -> float:
        """The nominal of the residual equation's output (1 without one, or for another kind of equation;
        a network's output: its value at the operating point)."""
        eq = plan.residual
        if eq.startswith("out:"):
            nominal = (self._v0[self._vi[eq[4:]]] if self.plant.type == "network"
                       else self.plant.output_nominal.get(eq[4:]))
            return abs(nominal) if nominal else 1.0
        return 1.0

    def alone(self, plan: Plan) -> "Bank":
        """A bank of one of this bank's generators, uncalibrated, sharing what this one has compiled."""
        return Bank(*self._args, [plan], calibrate=False, shared=self._shared)

    def starts(self) -> bool:
        """Whether every generator computes its unknowns at the operating point (t = 0, the states at the
        plant's initial state, the known signals at their nominal values): no singular Jacobian there,
        as solving a current from a torque proportional to a flux is at a standstill's zero flux."""
        for _, sidx, _, blocks, _ in self._gens:
            v = self._v0.copy()
            try:
                with np.errstate(all="ignore"):
                    self._fill(0.0, v, blocks)
            except SolveFailed:
                return False
            if not np.all(np.isfinite(v)):
                return False
        return True

    def _fill(self, t, v: np.ndarray, blocks) -> None:
        """Run the solve blocks in order over v, (variables,) or (variables, B), in place."""
        with np.errstate(all="ignore"):
            for b in blocks:
                if b.jac is None:
                    v[b.idx] = b.fn(t, v, self._p)
                    continue
                k = len(b.idx)
                for _ in range(NEWTON_STEPS):
                    g = b.fn(t, v, self._p).reshape(k, -1)
                    if b.J is not None:
                        J = b.J
                    else:
                        J = b.jac(t, v, self._p).reshape(k, k, -1)
                        if b.constant:
                            b.J = J = J[..., :1].copy()
                    if k == 1:
                        dx = g / J[0]
                    else:
                        try:
                            dx = np.linalg.solve(np.moveaxis(J, -1, 0), np.moveaxis(g, -1, 0)[..., None])[..., 0].T
                        except np.linalg.LinAlgError:  # a singular Jacobian: the block has no unique solution here
                            raise SolveFailed(b.names, float(np.atleast_1d(t)[0])) from None
                    if not np.all(np.isfinite(dx)):
                        raise SolveFailed(b.names, float(np.atleast_1d(t)[0]))
                    v[b.idx] -= dx.reshape(v[b.idx].shape)
                    if b.linear or np.all(np.abs(dx) <= 1e-10 * (1.0 + np.abs(v[b.idx]))):
                        break
                else:
                    raise SolveFailed(b.names, float(np.atleast_1d(t)[0]))

    def continued(self, before: np.ndarray, after: np.ndarray, y: np.ndarray, which: np.ndarray) -> np.ndarray:
        """The measured outputs ``which`` as they would have gone on with the inputs ``before`` a step, at the
        rows after it (inputs ``after`` (m, R), their values ``y`` (k, R)).

        Such an output reads an input (a phase voltage V cos θ), so it jumps with it where the simulator
        stepped the input, a sample time; the interval before the step needs its values from before the
        step, on both sides of that sample. At each row the plant's states are fitted to the outputs by
        least squares (Gauss-Newton from the initial state, the minimum-norm step: states the outputs do not
        read stay), y = h(x, u), and h(x, u_before) is read; a row it does not fit keeps its values. The fit
        is unique where the outputs determine the states they read (the three phase voltages the angle θ);
        where they do not, the minimum-norm fit is taken as it comes (not detected).
        """
        plant = self.plant
        plant_rows = plant.measured_index[which]
        out = y.copy()
        x = np.asarray(plant.x0, dtype=np.float64).copy()
        h = 1e-6 * np.maximum(1.0, np.abs(x))
        n = x.size
        with np.errstate(all="ignore"):
            for j in range(after.shape[1]):
                u = after[:, j]
                for _ in range(NEWTON_STEPS):
                    X = np.concatenate([x[:, None], x[:, None] + np.diag(h), x[:, None] - np.diag(h)], axis=1)
                    Y = plant.output(0.0, X, np.repeat(u[:, None], 2 * n + 1, axis=1), plant.params)[plant_rows]
                    g = Y[:, 0] - y[:, j]
                    J = (Y[:, 1:n + 1] - Y[:, n + 1:]) / (2 * h)
                    dx = np.linalg.lstsq(J, g, rcond=None)[0]
                    if not np.all(np.isfinite(dx)):
                        break
                    x = x - dx
                    if np.all(np.abs(dx) <= 1e-10 * (1.0 + np.abs(x))):
                        break
                fit = plant.output(0.0, x[:, None], u[:, None], plant.params)[plant_rows, 0]
                if np.all(np.abs(fit - y[:, j]) <= 1e-6 * (1.0 + np.abs(y[:, j])) + 1e-3 * np.abs(y).max()):
                    out[:, j] = plant.output(0.0, x[:, None], before[:, None], plant.params)[plant_rows, 0]
        return out

    def _variables(self, known) -> np.ndarray:
        """The variables, (variables,) for known (k,) or (variables, B) for known (k, B), knowns set."""
        v = self._v0.copy() if known.ndim == 1 else np.repeat(self._v0[:, None], known.shape[1], axis=1)
        v[self._ki] = known
        return v

    def rhs(self, t: float, z: np.ndarray, known: np.ndarray) -> np.ndarray:
        """The generators' state derivatives at time t, states z (n,), known signals (k,)."""
        out = np.empty_like(z)
        v = self._variables(known)  # 1-D: the compiled equations take their float fast path
        zc = np.minimum(np.maximum(z, self._lo), self._hi)
        for start, sidx, dvars, blocks, _ in self._gens:
            n = len(sidx)
            v[sidx] = zc[start:start + n]
            self._fill(t, v, blocks)
            out[start:start + n] = v[dvars]
        # a limited state does not move further out of its limits
        out[((zc >= self._hi) & (out > 0)) | ((zc <= self._lo) & (out < 0))] = 0.0
        return out

    def residuals(self, t: np.ndarray, Z: np.ndarray, known: np.ndarray) -> np.ndarray:
        """The raw residuals (generators, T) at sample times t (T,), states Z (n, T), known signals (k, T)."""
        out = np.empty((len(self._gens), t.size))
        Z = np.minimum(np.maximum(Z, self._lo[:, None]), self._hi[:, None])
        for g, (start, sidx, _, blocks, res) in enumerate(self._gens):
            v = self._variables(known)
            v[sidx] = Z[start:start + len(sidx)]
            self._fill(t, v, blocks)
            out[g] = res(t, v, self._p)[0]
        return out


def can_step(structure, known) -> tuple[np.ndarray, np.ndarray]:
    """Which of the ``known`` signals can step between two samples: an input (a command recorded at
    sample times), and a measured output whose equation reaches an input or a fault through the
    unknowns that are not states (definitions, applied inputs, fault effects): a direct feedthrough, a
    sensor fault, a component fault in a definition it reads. Any other output is a continuous
    function of the states. Also which are inputs or reach one (steps with an input)."""
    s = structure
    ui = {u: i for i, u in enumerate(s.unknowns)}
    defining = {}  # an algebraic unknown -> the equation that defines it
    for e, name in enumerate(s.equations):
        kind, _, x = name.partition(":")
        target = {"def": x, "act": f"applied:{x}", "fault": f"effect:{x}"}.get(kind)
        if target in ui:
            defining[ui[target]] = e
    inputs = {z for z, k in enumerate(s.known) if f"out:{k}" not in s.equations}

    def steps(e: int, seen: set, faults: bool) -> bool:
        if (faults and s.fault_rows[e]) or s.known_rows[e] & inputs:
            return True
        seen.add(e)
        return any(steps(defining[x], seen, faults) for x in s.rows[e] if x in defining and defining[x] not in seen)

    return tuple(np.array([f"out:{k}" not in s.equations or steps(s.equations.index(f"out:{k}"), set(), faults)
                           for k in known], dtype=bool) for faults in (True, False))


#: the thresholds are calibrated on the first this many samples of the nominal scenario
CALIBRATION_ROWS = 501
#: a residual alarms past its healthy peak plus this many standard deviations of its noise
SIGMAS = 6.0
_CALIBRATED: dict = {}


def calibrated(bank: Bank, key=None) -> np.ndarray:
    """Default alarm threshold of each normalised residual, from the model's own healthy runs.

    The plant's nominal scenario (its first :data:`CALIBRATION_ROWS` samples) is simulated
    fault-free without and with its declared noise (on the recorded inputs and sensors, and
    disturbances on the inputs; seed 0; once when it declares none), and each generator is run
    alone on both as on data (its threshold does not depend on the sets selected with it). The
    threshold is twice the noise-free run's peak |r| (the generator's numerical and interpolation
    error there) plus :data:`SIGMAS` times the RMS of the difference of the two runs (every declared
    noise propagated through the generator: the sensors it reads, the inputs it integrates), and at
    least 100 × the solver's rtol. ``key`` (the spec's text) keeps a generator's calibration for the
    process: the same generator of the same spec gets it again.
    """
    out = []
    for plan in bank.plans:
        k = None if key is None else (key, plan)
        if k not in _CALIBRATED:
            level = _calibrate(bank if len(bank.plans) == 1 else bank.alone(plan))
            if k is None:
                out.append(level)
                continue
            _CALIBRATED[k] = level
        out.append(_CALIBRATED[k])
    return np.array(out, dtype=np.float64)


def _calibrate(bank: Bank) -> float:
    """The threshold of the one generator of ``bank`` (:func:`calibrated`); the healthy runs are simulated
    once for the banks that share theirs."""
    from ..data import Table
    from ..simulate.run import resolve, simulate

    plant = bank.plant
    if "calibration" not in bank._shared:
        n = int(round(plant.duration / plant.dt_sample)) + 1
        t = np.arange(min(n, CALIBRATION_ROWS)) * plant.dt_sample
        run = resolve(plant, None, t)[0]
        noisy = any(np.any(a > 0) for a in (run.noise_u, run.noise_y)) or run.disturbance is not None
        # without declared noise the noisy run is the noise-free one
        bank._shared["calibration"] = [(float(t[-1]), simulate(plant, None, t, seed=0, noise=noise).columns())
                                       for noise in (False, True)[:1 + noisy]]
    runs = []
    for t_end, (cols, data) in bank._shared["calibration"]:
        out: list = []
        stream_bank(bank, t_end, iter([Table(tuple(cols), data, "<calibration>")]), "<calibration>", True,
                    out.append)
        runs.append(np.vstack(out)[:, 1] / bank.scale[0])
    free, noisy = runs[0], runs[-1]
    level = 2.0 * np.abs(free).max() + SIGMAS * np.sqrt(np.mean((noisy - free) ** 2))
    return max(float(level), 100.0 * float(plant.solver.rtol))


def plans_from(report) -> list[Plan]:
    """The plans of a ``fdd structure resgen`` report (:class:`fddcli.structure.results.ResgenReport`)."""
    return [Plan(g.mso, tuple(g.faults), g.residual, tuple((s.how, tuple(s.unknowns), tuple(s.equations))
                                                          for s in g.steps)) for g in report.generators]


#: an increment between two rows larger than this many times both neighbouring increments is a step
STEP_RATIO = 4.0


class _Window(Window):
    """The rows of :class:`fddcli.detect.open_loop.Window`, keeping three more rows before the solver's time:
    an interval (:class:`Interval`) reads the three rows before it."""

    def drop_before(self, t: float) -> None:
        k = int(np.searchsorted(self.t, t, side="right")) - 4
        if k > 0:
            super().drop_before(float(self.t[k]))


class Interval:
    """The known signals (inputs, then measured outputs) in the interval of rows i and i + 1, at the times t
    the solver asks (its rows read once: the solver evaluates many times in one interval).

    Each signal by the increments of its rows i − 2 to i + 3, an increment a *step* when it is more
    than :data:`STEP_RATIO` times both increments next to it (none at the ends of the data) and the
    signal can step (``stepping``, :func:`can_step`: a motor's current rising from 0 at switch-on
    reads as a step at ten samples a period, but it is an output of the states):

    - its own increment a step (a set-point or valve command, a controller's proportional kick at a
      sensor fault): held at row i until row i + 1, the zero-order hold of a sampled
      piecewise-constant signal (u(t) = u_k on [t_k, t_k+1), as a simulation records its input steps
      and fault onsets at sample times). Read linearly, such a step is a ramp over one interval, and
      an integrated state drifts from it by half the interval times the step;
    - a step next to it (the cubic through a step rings): linearly;
    - else (a smooth stretch, an extremum in it): the cubic through rows i − 1 to i + 2 (the first or
      last four rows at the ends of the data; Lagrange), whose error is O(h⁴) against the O(h²) of
      the chord: a 60 Hz current sampled ten times a period is read to 0.4 % of its amplitude
      instead of 5 %, at its peaks too, where the chord cuts off most.

    An output that reads an input (``fed``) jumps with it, at the sample where an input steps: in the
    two intervals before that sample its rows from the step on are those the output would have had
    without the step (``continued``, :meth:`Bank.continued`), so its cubic reads one smooth signal (the
    cubic through the jump of a phase voltage read part of it into the intervals before, and the motor's
    current generator alarmed 10x on a healthy voltage step).
    """

    def __init__(self, window, i: int, stepping: np.ndarray, fed: np.ndarray, continued=None):
        ts = window.t
        lo, hi = max(i - 3, 0), min(i + 4, ts.size)
        rows = np.concatenate([window.u[:, lo:hi], window.y[:, lo:hi]])
        k, m = i - lo, hi - lo  # the column of row i, the rows
        self.key = (float(ts[i]), hi - i)
        self.a, self.b = rows[:, k], rows[:, k + 1]
        self.ends = float(ts[i]), float(ts[i + 1])
        d = np.abs(np.diff(rows, axis=1))
        nxt = np.full((d.shape[0], d.shape[1] + 2), np.inf)  # the increments next to each one
        nxt[:, 1:-1] = d
        step = (d > STEP_RATIO * np.maximum(nxt[:, :-2], nxt[:, 2:])) & stepping[:, None]
        self.hold = step[:, k]
        self.cubic = None
        if m >= 4:
            c0 = min(max(k - 1, 0), m - 4)  # the first of the cubic's four rows
            self.c = np.full(rows.shape[0], c0)
            self.cubic = step[:, c0:c0 + 3].sum(axis=1) <= step[:, k]  # no step next to it
            nu = window.u.shape[0]
            out = np.arange(rows.shape[0]) >= nu  # the outputs
            moved = step[:nu].any(axis=0)  # an input steps at that increment
            ahead = [p for p in (k + 1, k + 2) if p < m and moved[p - 1]]  # the first row after a step
            if ahead and continued is not None and (out & fed).any():
                # an output through the input jumps with it: its rows after the step by the model before it
                p, jump = ahead[0], out & fed
                rows = rows.copy()
                rows[jump, p:] = continued(rows[:nu, p - 1], rows[:nu, p:], rows[jump, p:], jump[nu:])
                self.a, self.b = rows[:, k], rows[:, k + 1]
                self.cubic[jump], self.hold[jump] = True, False
            if moved[k]:  # at row i + 1: an output of the states from rows i - 2 to i + 1, its side of the kink
                use = out & ~fed & (k >= 2)
                self.c[use] = k - 2
            elif k >= 1 and moved[k - 1] and k + 4 <= m:  # at row i: the outputs from row i on
                use = out
                self.c[use] = k
            else:
                use = np.zeros_like(out)
            self.cubic[use], self.hold[use] = True, False
            self.x = ts[lo:hi].tolist()
            self.rows = rows

    def __call__(self, t: float) -> np.ndarray:
        (t0, t1), a, b = self.ends, self.a, self.b
        tc = min(max(t, t0), t1)
        out = a + (tc - t0) / (t1 - t0) * (b - a)
        if self.cubic is not None:
            for c in set(self.c[self.cubic].tolist()):
                x = self.x[c:c + 4]
                e = [tc - xm for xm in x]
                lag = np.array([e[1] * e[2] * e[3] / ((x[0] - x[1]) * (x[0] - x[2]) * (x[0] - x[3])),
                                e[0] * e[2] * e[3] / ((x[1] - x[0]) * (x[1] - x[2]) * (x[1] - x[3])),
                                e[0] * e[1] * e[3] / ((x[2] - x[0]) * (x[2] - x[1]) * (x[2] - x[3])),
                                e[0] * e[1] * e[2] / ((x[3] - x[0]) * (x[3] - x[1]) * (x[3] - x[2]))])
                use = self.cubic & (self.c == c)
                out[use] = self.rows[use, c:c + 4] @ lag
        return np.where(self.hold, a, out)


def stream_bank(bank: Bank, t_end: float, chunks, file: str, raw: bool, write, block_rows: int = 65536):
    """The residuals of ``bank`` over a table given in ``chunks`` (ending at time ``t_end``); ``write(block)``
    gets blocks of rows ``[time, r...]``, each residual divided by its scale and clipped into [−1, 1] unless
    ``raw``. The one loop of :func:`fddcli.detect.open_loop.step_through`, with the plant's solver.

    Returns ``(samples, peak |r| per residual)``.
    """
    from ..detect.open_loop import SampleBuffer, step_through
    from ..simulate.run import check_solution, solver_class, solver_failed, solver_options

    plant = bank.plant
    window = _Window(chunks, plant, file)
    if bank.z0.size:
        t0 = window.begin()
    else:  # algebraic generators only (a static plant): one row is a run
        while not window.t.size and window.pull():
            pass
        if not window.t.size:
            from ..errors import DataError

            raise DataError("expected at least 1 row of data", file, 2)
    method, opts = solver_options(plant)
    peak = np.full(len(bank.names), -np.inf)

    last: list = [None]  # the interval read last

    def known_at(t: float) -> np.ndarray:
        """The known signals at time t (:class:`Interval`; held past the ends)."""
        if t > window.t[-1] and not window.done:
            window.cover(t)
        i = min(max(int(np.searchsorted(window.t, t, side="right")) - 1, 0), window.t.size - 2)
        while window.t.size < max(i + 4, 4) and window.pull():  # the rows after the interval: its cubic
            pass
        if last[0] is None or last[0].key != (float(window.t[i]), min(i + 4, window.t.size) - i):
            last[0] = Interval(window, i, bank.stepping, bank.fed, bank.continued)
        return last[0](t)

    def fn(t, z):
        return bank.rhs(t, z, known_at(t))

    def emit(ts, Z, u, y) -> None:
        check_solution(ts, Z)
        r = bank.residuals(ts, Z, np.vstack([u, y]))
        if not raw:
            r = np.clip(r / bank.scale[:, None], -1.0, 1.0)
        if r.size:
            np.fmax(peak, np.abs(r).max(axis=1), out=peak)
        write(np.vstack([ts[None, :], r]).T)

    buffer = SampleBuffer(window, block_rows, emit)
    z = bank.z0
    if not z.size:  # algebraic generators only: each chunk as it comes
        while True:
            buffer.passed(float(window.t[-1]), lambda ts: np.zeros((0, ts.size)))
            window.drop_before(float(window.t[-1]))
            if not window.pull():
                break
    elif t_end - t0 <= 1e-9 * max(1.0, abs(t_end)):
        window.cover(t_end)  # no horizon to integrate over: the states hold their initial values
        buffer.passed(t_end, lambda ts: np.repeat(z[:, None], ts.size, axis=1))
    else:
        solver = solver_class(method)(fn, t0, bank.z0.copy(), float(t_end), vectorized=False, **opts)
        step_through(solver, window, buffer, lambda message: solver_failed(method, buffer.reached, message))
    buffer.flush()
    window.check_end(t_end, buffer.emitted)
    return buffer.emitted, tuple(float(p) for p in peak)
