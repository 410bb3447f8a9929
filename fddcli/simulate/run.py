"""Simulate a plant under a scenario: ``solve_ivp`` between breakpoints → labelled trajectory.

The run is integrated segment by segment between *breakpoints* (fault
starts/ends, intermittent switches, input steps), so abrupt changes are never
smeared by the step-size control. Inside a segment every fault value is affine
in t, f(t) = a + b·t, and the closed-loop right-hand side is one small closure:
nominal inputs (one :class:`Const`, :class:`Steps`, :class:`Sine` or
:class:`Samples` signal each) → the PI loops (:class:`~fddcli.plants.core.PIBlock`,
measurement through sensor faults) → actuator, stuck faults → ``plant.rhs``
with the component faults written into p → additive state faults. Where each
fault acts is one :class:`~fddcli.plants.faults.FaultInjection`, built from the
plant's faults and read by the right-hand side, the recorded inputs and
outputs and the discrete-time update alike. Noise is drawn after the solve from one seeded
generator, in a fixed order, so the same seed gives the same bytes.

There is one run (:func:`_samples`): each segment's solver is stepped by hand in ``solve_ivp``'s
own loop with ``t_eval`` (:func:`step_segment`), and the samples each step passed go through
the output stage in blocks. :func:`run_simulation` hands the blocks on as they come, in memory
bounded by the block; :func:`simulate` takes the run as one block (the rows are the same bit for
bit, ``tests/test_simulate_stream.py``).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Callable, Literal, Mapping

import numpy as np

from ..errors import Named, NumericalError, UsageError, did_you_mean
from ..plants.faults import FaultInjection, Profile, fault_matrix, intermittent_switches
from ..plants.core import PIBlock, Plant


@dataclass(frozen=True)
class Trajectory:
    """A simulated run; arrays have time on the last axis.

    Attributes
    ----------
    t : (T,) sample times.
    u : (m, T) the commanded inputs: the scenario's signals and the controllers' commands, before the
        actuator and stuck faults (eqs 1-2: the u of u_f = u + f (ū − u)); recorded noise added.
    y : (q, T) measured outputs (after sensor faults; noise added).
    x : (n, T) states (noise added only where the scenario declares state noise).
    f : (nf, T) true fault values.
    u_applied : (len(applied), T) the inputs the plant receives (u_f, after the actuator and stuck
        faults) of the inputs ``applied`` names: those a declared actuator or stuck fault acts on
        (every other input is applied as commanded); recorded noise added.
    """

    t: np.ndarray
    u: np.ndarray
    y: np.ndarray
    x: np.ndarray
    f: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    states: tuple[str, ...]
    faults: tuple[str, ...]
    u_applied: np.ndarray | None = None
    applied: tuple[str, ...] = ()

    def columns(self) -> tuple[list[str], np.ndarray]:
        """CSV columns (:func:`trajectory_columns`); data (T, k)."""
        names = trajectory_columns(self.inputs, self.outputs, self.states, self.faults, self.applied)
        parts = [self.t[None, :], self.u, self.y, self.x, self.f]
        if self.applied:
            parts.insert(2, self.u_applied)
        return names, np.vstack(parts).T

    def to_csv(self) -> str:
        """The CSV text ``fdd simulate`` writes (header, one row per sample)."""
        from ..data import table_text

        return table_text(*self.columns())


#: the column of the input a plant receives after its actuator faults: ``applied.<input>`` (the
#: input's own column holds the command, what residuals, identification and diagnosis read)
APPLIED_PREFIX = "applied."


def trajectory_columns(inputs, outputs, states, faults, applied=()) -> list[str]:
    """The columns of a simulation's table: time, the (commanded) inputs, ``applied.<input>`` of the
    inputs an actuator or stuck fault acts on, measured outputs, states, fault.<name>."""
    from ..plants.faults import fault_column

    return ["time", *inputs, *(APPLIED_PREFIX + a for a in applied), *outputs, *states,
            *(fault_column(f) for f in faults)]


def applied_inputs(plant: Plant) -> tuple[str, ...]:
    """The inputs a declared actuator or stuck fault acts on, in input order: those whose commanded
    and applied values differ under a fault, so a simulation records both (:func:`trajectory_columns`)."""
    touched = {f.input_index for f in plant.faults.values() if f.kind in ("actuator", "stuck")}
    return tuple(name for i, name in enumerate(plant.inputs) if i in touched)


class Signal:
    """An input signal: its value ``at(t)`` and the times it changes form (:meth:`breakpoints`)."""

    piecewise_constant = False

    def breakpoints(self) -> tuple:
        return ()


@dataclass(frozen=True)
class Const(Signal):
    """An input held at ``value``."""

    value: float
    piecewise_constant = True

    def at(self, t: np.ndarray):
        return self.value


@dataclass(frozen=True)
class Steps(Signal):
    """An input stepping to ``values[k]`` at ``times[k]``; ``before`` until the first step."""

    times: np.ndarray
    values: np.ndarray
    before: float
    piecewise_constant = True

    def at(self, t: np.ndarray) -> np.ndarray:
        k = np.searchsorted(self.times, t, side="right") - 1
        return np.where(k >= 0, self.values[np.maximum(k, 0)], self.before)

    def breakpoints(self) -> list[float]:
        return [float(v) for v in self.times]


@dataclass(frozen=True)
class Sine(Signal):
    """offset + amplitude · sin(2π · frequency · t + phase)."""

    amplitude: float
    frequency: float
    phase: float
    offset: float

    def at(self, t: np.ndarray) -> np.ndarray:
        return self.offset + self.amplitude * np.sin(2 * np.pi * self.frequency * t + self.phase)


@dataclass(frozen=True)
class Samples(Signal):
    """Input samples ``values`` at times ``t``, linearly interpolated."""

    t: np.ndarray
    values: np.ndarray

    def at(self, t: np.ndarray) -> np.ndarray:
        return np.interp(t, self.t, self.values)


@dataclass(frozen=True)
class Run:
    """A scenario resolved to arrays: what :func:`simulate` integrates."""

    t_eval: np.ndarray
    profiles: dict[int, Profile]
    inputs: tuple  # one Const, Steps, Sine or Samples per input
    setpoints: dict[int, float]
    noise_u: np.ndarray
    noise_y: np.ndarray
    noise_x: np.ndarray
    disturbance: np.ndarray | None  # (m, T) samples, linearly interpolated
    positions: dict[int, float] = field(default_factory=dict)  # leak faults: position along the pipe (0, 1)


def _sigmas(value, names: tuple[str, ...]) -> np.ndarray:
    if value is None:
        return np.zeros(len(names))
    if isinstance(value, dict):
        return np.array([value.get(n, 0.0) for n in names], dtype=float)
    return np.full(len(names), float(value))


def resolve(plant: Plant, scenario=None, t_eval=None, *, duration: float | None = None, dt: float | None = None,
            seed: int = 0, inputs: np.ndarray | None = None):
    """Turn a scenario (name, model, or ``{fault: value}``) into a :class:`Run`.

    ``scenario`` may be None (the ``nominal`` scenario when there is one), a
    scenario name, a :class:`~fddcli.spec.plant.Scenario`, or a mapping fault
    name -> constant value applied from the first time of ``t_eval``.
    ``inputs`` (m, T) replaces every input signal by the given samples
    (linearly interpolated; controllers are then off).

    Returns (run, generator, scenario model).
    """
    from ..plants.build import loops_from
    from ..spec.plant import Scenario

    rng = np.random.default_rng(seed)
    fault_names = tuple(plant.faults)
    const_faults: Mapping[str, float] = {}
    if scenario is None:
        sc = plant.scenarios.get("nominal", Scenario())
    elif isinstance(scenario, str):
        if scenario not in plant.scenarios:
            raise UsageError(f"unknown scenario '{scenario}'{did_you_mean(scenario, plant.scenarios)}; "
                             f"expected one of {', '.join(repr(s) for s in plant.scenarios)}")
        sc = plant.scenarios[scenario]
    elif isinstance(scenario, Scenario):
        sc = scenario
    else:
        sc = plant.scenarios.get("nominal", Scenario())
        const_faults = dict(scenario)
        sc = Scenario(inputs=sc.inputs, setpoints=sc.setpoints, duration=sc.duration, dt=sc.dt,
                      parameters=sc.parameters, nominal_inputs=sc.nominal_inputs, controllers=sc.controllers)
    if t_eval is None:
        T = duration if duration is not None else (sc.duration if sc.duration is not None else plant.duration)
        h = dt if dt is not None else (sc.dt if sc.dt is not None else plant.dt_sample)
        if plant.dt is not None:
            h = plant.dt
        if not (T >= 0 and h > 0):
            raise UsageError(f"duration must be >= 0 and dt positive, but found '{T}' and '{h}'")
        t_eval = np.arange(int(round(T / h)) + 1) * h
    # contiguous: np.interp copies a strided sample array (a CSV column's view) on every call, which made
    # driving a model with sampled inputs (fdd residuals) quadratic in the number of samples
    t_eval = np.ascontiguousarray(t_eval, dtype=float)
    t_end = float(t_eval[-1])
    profiles: dict[int, Profile] = {}
    positions: dict[int, float] = {}
    for name, ev in sc.faults.items():
        fault = plant.faults[name]
        mag = ev.value if ev.value is not None else ev.percent * fault.nominal / 100.0
        switches = np.empty(0)
        if ev.profile == "intermittent":
            end = ev.end if ev.end is not None else t_end
            switches = intermittent_switches(ev.start, end, ev.mean_on, ev.mean_off, rng)
        profiles[fault_names.index(name)] = Profile(ev.profile, float(mag), ev.start, ev.end, switches)
        if ev.position is not None and ev.position != 0.5:
            positions[fault_names.index(name)] = float(ev.position)
    for name, value in const_faults.items():
        if name not in plant.faults:
            raise UsageError(f"unknown fault '{name}'{did_you_mean(name, plant.faults)}")
        profiles[fault_names.index(name)] = Profile("abrupt", float(value), float(t_eval[0]))
    sig = []
    u_nom = [sc.nominal_inputs.get(name, float(plant.u0[i])) for i, name in enumerate(plant.inputs)]
    for i, name in enumerate(plant.inputs):
        if inputs is not None:
            sig.append(Samples(t_eval, np.ascontiguousarray(inputs[i], dtype=float)))
            continue
        s = sc.inputs.get(name)
        if s is None:
            sig.append(Const(float(u_nom[i])))
        elif isinstance(s, (int, float)):
            sig.append(Const(float(s)))
        elif s.steps is not None:
            times = np.array([p[0] for p in s.steps], dtype=float)
            vals = np.array([p[1] for p in s.steps], dtype=float)
            sig.append(Steps(times, vals, float(u_nom[i])))
        else:
            sig.append(Sine(s.sine.amplitude, s.sine.frequency, s.sine.phase, s.sine.offset))
    setpoints = {}
    run_loops = plant.loops if sc.controllers is None else loops_from(sc.controllers, plant.inputs, plant.outputs)
    for lp in run_loops:
        name = plant.inputs[lp.input]
        s = sc.setpoints.get(name)
        if isinstance(s, (int, float)):
            setpoints[lp.input] = float(s)
    disturbance = None
    if sc.disturbances and any(v > 0 for v in sc.disturbances.values()):
        sd = np.array([sc.disturbances.get(n, 0.0) for n in plant.inputs])
        disturbance = sd[:, None] * rng.standard_normal((len(plant.inputs), t_eval.size))
    noise = sc.noise
    nu = _sigmas(noise.inputs if noise else None, plant.inputs)
    ny = _sigmas(noise.outputs if noise else None, plant.measured)
    nx = _sigmas(noise.states if noise else None, plant.states)
    return Run(t_eval, profiles, tuple(sig), setpoints, nu, ny, nx, disturbance, positions), rng, sc


def operating_point(plant: Plant, sc) -> Plant:
    """The plant with a scenario's ``parameters``, ``nominal_inputs`` and ``controllers`` applied."""
    from dataclasses import replace

    from ..plants.build import loops_from

    if not (sc.parameters or sc.nominal_inputs or sc.controllers is not None):
        return plant
    params = plant.params.copy()
    for k, v in sc.parameters.items():
        params[plant.param_names.index(k)] = v
    u0 = plant.u0.copy()
    for k, v in sc.nominal_inputs.items():
        u0[plant.inputs.index(k)] = v
    loops = plant.loops if sc.controllers is None else loops_from(sc.controllers, plant.inputs, plant.outputs)
    new = replace(plant, params=params, u0=u0, loops=loops)
    if plant.equilibrium_start and plant.type != "network":
        xe = new.equilibrium(u0, plant.x0, params)
        if xe is None:
            raise NumericalError("no equilibrium found at the scenario's parameters and nominal inputs")
        new = replace(new, x0=xe)
    return new


def _input_matrix(run: Run, t: np.ndarray) -> np.ndarray:
    """Nominal input signals at times t, shape (m, len(t))."""
    out = np.empty((len(run.inputs), t.size))
    for i, s in enumerate(run.inputs):
        out[i] = s.at(t)
    if run.disturbance is not None:
        out += np.array([np.interp(t, run.t_eval, d) for d in run.disturbance])
    return out


def breakpoints(run: Run, t0: float, t1: float) -> np.ndarray:
    """The sorted times in [t0, t1] where a fault profile or an input changes form (segment ends)."""
    pts = {t0, t1}
    for prof in run.profiles.values():
        pts.update(prof.breakpoints())
    for s in run.inputs:
        pts.update(s.breakpoints())
    return np.array(sorted(p for p in pts if t0 <= p <= t1))


#: ``method`` choices: scipy's ``solve_ivp`` solvers
SOLVERS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
#: samples formatted and written at a time (at most) by a streamed run
BLOCK_ROWS = 4096


@dataclass(frozen=True, kw_only=True)
class SimulateOptions:
    """How :func:`simulate` runs (``fdd simulate``'s options): ``seed`` of the noise and intermittent
    faults, ``noise=False`` without the recorded noise, ``duration`` and ``dt`` over the scenario's,
    the solver options over the spec's. A bad value raises UsageError naming the parameter."""

    seed: int = 0
    noise: bool = True
    duration: float | None = None
    dt: float | None = None
    method: Literal["RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA"] | None = None
    rtol: float | None = None
    atol: float | None = None
    max_step: float | None = None

    def __post_init__(self):
        if self.method is not None and self.method not in SOLVERS:
            raise UsageError(f"unknown solver '{self.method}'; expected one of {', '.join(SOLVERS)}")
        for name in ("duration", "dt", "rtol", "atol", "max_step"):
            v = getattr(self, name)
            if v is not None and not v > 0:
                raise UsageError(Named(f"{{{name}}} must be positive, but found '{v}'", name))

    @classmethod
    def of(cls, options: "SimulateOptions | None", fields: dict) -> "SimulateOptions":
        """``options``, or the options made of ``fields`` (a function's keywords), not both."""
        if options is None:
            return cls(**fields)
        if fields:
            raise TypeError("give either options or the fields of SimulateOptions, not both")
        return options


def simulate(plant: Plant, scenario=None, t_eval=None, *, x0: np.ndarray | None = None,
             inputs: np.ndarray | None = None, options: SimulateOptions | None = None,
             progress: Callable[[float, float], None] | None = None, **fields) -> Trajectory:
    """Simulate ``plant`` and return its labelled :class:`Trajectory`: :func:`run_simulation`'s
    samples in one block.

    Parameters
    ----------
    plant : a built plant (``fddcli.plants.load_plant``).
    scenario : None (the ``nominal`` scenario), a scenario name, a Scenario
        model, or ``{fault name: value}`` for constant faults from ``t_eval[0]``
        (what fault estimation re-simulates with).
    t_eval : (T,) sample times; default from duration/dt of the scenario.
    x0 : initial state (n,); default the plant's (declared or equilibrium).
    inputs : (m, T) input samples to apply instead of the scenario's signals
        (linearly interpolated); controllers are bypassed.
    options : :class:`SimulateOptions`, or its fields as keywords (``seed``, ``noise``, ...).
    progress : called as ``progress(t_reached, t_end)`` after each segment.

    Raises
    ------
    NumericalError
        The solver failed or produced non-finite values (with the time reached).
    """
    options = SimulateOptions.of(options, fields)
    point, run, rng, loops, x_init = _prepare(plant, scenario, t_eval, x0, inputs, options)
    if point.type == "network":
        return _simulate_network(point, run, rng, options.noise)
    blocks: list = []
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        _samples(point, run, rng, x_init, loops, blocks.append, options, progress, math.inf)
    data = np.concatenate(blocks) if len(blocks) > 1 else blocks[0]
    sizes = np.cumsum([1, len(point.inputs), len(applied_inputs(point)), len(point.measured), len(point.states)])
    t, U, Ua, Y, X, F = (np.ascontiguousarray(v.T) for v in np.split(data, sizes, axis=1))
    return Trajectory(t[0], U, Y, X, F, point.inputs, point.measured, point.states, tuple(point.faults), Ua,
                      applied_inputs(point))


def _prepare(plant, scenario, t_eval, x0, inputs, options: SimulateOptions):
    """``(plant at the scenario's operating point, run, generator, control loops, initial state)``."""
    run, rng, sc = resolve(plant, scenario, t_eval, duration=options.duration, dt=options.dt, seed=options.seed,
                           inputs=inputs)
    point = operating_point(plant, sc)
    loops = () if inputs is not None else point.loops
    return point, run, rng, loops, point.x0 if x0 is None else np.asarray(x0, dtype=float)


@dataclass(frozen=True)
class SimulationRun:
    """What :func:`run_simulation` wrote: the columns and the number of samples."""

    columns: tuple[str, ...]
    samples: int


def streamable(plant, run) -> bool:
    """Whether :func:`run_simulation` hands a run on as it is integrated (a continuous plant
    without input disturbances)."""
    return plant.type != "network" and plant.dt is None and run.disturbance is None


def run_simulation(plant, scenario, write, options: SimulateOptions, progress=None,
                   block_rows: int = BLOCK_ROWS) -> SimulationRun:
    """:func:`simulate`'s rows handed to ``write(columns, block)`` a block at a time: a continuous
    plant's as integrated (:func:`_samples`), in memory bounded by the block; a network's, a
    discrete plant's and a run with input disturbances as one block cut into ``block_rows``."""
    point, run, rng, loops, x_init = _prepare(plant, scenario, None, None, None, options)
    if point.type == "network":
        names, data = _simulate_network(point, run, rng, options.noise).columns()
        names = tuple(names)
    else:
        names = tuple(trajectory_columns(point.inputs, point.measured, point.states, point.faults,
                                         applied_inputs(point)))
        if streamable(point, run):
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # exit 5, not warnings
                _samples(point, run, rng, x_init, loops, lambda block: write(names, block), options, progress,
                         block_rows)
            return SimulationRun(names, int(run.t_eval.size))
        blocks: list = []
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            _samples(point, run, rng, x_init, loops, blocks.append, options, progress, math.inf)
        data = blocks[0]
    for s in range(0, data.shape[0], block_rows):
        write(names, data[s:s + block_rows])
    return SimulationRun(names, int(data.shape[0]))


class _Noise:
    """Each noisy signal's normal draws, block by block: generators copied from ``rng`` where a
    whole run's ``rng.standard_normal(T)`` for that signal starts (inputs, outputs, states,
    applied inputs in turn), so a signal's draws in blocks are its draws in one call."""

    def __init__(self, rng, run, samples: int, applied_sigma=()):
        self.groups = []
        for sigma in (run.noise_u, run.noise_y, run.noise_x, np.asarray(applied_sigma, dtype=float)):
            gens = {}
            for i in np.flatnonzero(sigma > 0):
                gens[int(i)] = copy.deepcopy(rng)
                for s in range(0, samples, 1 << 16):  # move rng past this signal's draws
                    rng.standard_normal(min(1 << 16, samples - s))
            self.groups.append((sigma, gens))

    def add(self, group: int, values: np.ndarray) -> np.ndarray:
        """``values`` (k, n) plus the next n draws of each noisy signal of the group, scaled."""
        sigma, gens = self.groups[group]
        draws = np.zeros(values.shape)
        for i, g in gens.items():
            draws[i] = g.standard_normal(values.shape[1])
        return values + sigma[:, None] * draws


def _samples(plant, run, rng, x_init, loops, write, options: SimulateOptions, progress=None,
             block_rows: float = BLOCK_ROWS) -> None:
    """The run of a continuous or discrete plant at its operating point from ``x_init``: the
    samples' states (:func:`step_segment`) through the output stage (:func:`sampled_outputs`)
    and the noise (:class:`_Noise`) to ``write(block)``, rows ``[time, inputs, applied inputs,
    measured outputs, states, faults]`` at least ``block_rows`` at a time (``math.inf``: one
    block). Samples wait until every stuck input's held value is known: it applies to the whole
    record (a fault value 0 before the start, but ``u + 0·(held − u)`` is not always ``u``'s bits)."""
    inj = FaultInjection.of(plant.faults)
    held: dict[int, float] = {}
    awaited = {ii for ii, k in inj.stuck if k in run.profiles}  # stuck inputs whose held value is to come
    applied = [plant.inputs.index(a) for a in applied_inputs(plant)]
    # the applied.<input> columns are recorded with their inputs' σ
    shots = _Noise(rng, run, run.t_eval.size, run.noise_u[applied]) if options.noise else None
    pending: list = []  # (times, states) of samples not yet written
    state = {"count": 0, "record": None}

    def flush() -> None:
        ts = np.concatenate([p[0] for p in pending])
        Z = np.concatenate([p[1] for p in pending], axis=1)
        pending.clear()
        state["count"] = 0
        if state["record"] is None:  # the output stage's control block: set points from the first sample's state
            state["record"] = PIBlock(tuple(loops), tuple(loop_setpoint(plant, run, lp, Z[:len(plant.states), 0])
                                                          for lp in loops))
        F = fault_matrix(run.profiles, inj.n, ts)
        U, X, Y, Ua = sampled_outputs(plant, run, Z, ts, state["record"], F, held, inj)
        Ym, Ua = Y[plant.measured_index], Ua[applied]
        if shots is not None:
            U, Ym, X, Ua = shots.add(0, U), shots.add(1, Ym), shots.add(2, X), shots.add(3, Ua)
        write(np.vstack([ts[None, :], U, Ua, Ym, X, F]).T)

    def keep(ts: np.ndarray, Z: np.ndarray) -> None:
        pending.append((ts, Z))
        state["count"] += ts.size
        if state["count"] >= block_rows and not (awaited - held.keys()):
            flush()

    if plant.dt is not None:
        Z, found = _discrete(plant, run, x_init)
        if not np.all(np.isfinite(Z)):
            bad = run.t_eval[np.argmax(~np.all(np.isfinite(Z), axis=0))]
            raise NumericalError(f"the solution is not finite from t = {bad:.6g}")
        held.update(found)
        keep(run.t_eval, Z)
    else:
        _integrate(plant, run, x_init, loops, options, inj, held, keep, progress)
    if pending:
        flush()


def loop_setpoint(plant: Plant, run: Run, lp, x_init) -> float:
    """The set point of control loop ``lp``: the scenario's, the loop's own, else its output at ``x_init``."""
    if lp.input in run.setpoints:
        return run.setpoints[lp.input]
    if lp.setpoint is not None:
        return lp.setpoint
    y0 = plant.output(0.0, x_init, plant.u0, plant.params)
    return float(y0[lp.measurement])


def step_segment(plant, fn, span: tuple[float, float], z, ts, extra: bool, method: str, opts: dict,
                 keep) -> np.ndarray:
    """One segment, ``solve_ivp(fn, span, z, t_eval=ts)``'s loop by hand (``span = (lo, hi)``): the samples of
    ``ts`` (but the appended ``hi`` when ``extra``) go to ``keep(times, states)``; returns the
    state at ``hi`` (``solve_ivp``'s errors, except that a non-finite state is reported at the
    step that reaches it, before a failure later in the same segment)."""
    lo, hi = span
    n_out = ts.size - 1 if extra else ts.size
    done, reached, end = 0, lo, None

    def passed(solver) -> None:
        nonlocal done, reached, end
        upto = int(np.searchsorted(ts, solver.t, side="right"))
        if upto > done:
            part = ts[done:upto]
            Z = solver.dense_output()(part)
            check_solution(part, Z)
            reached, end = float(part[-1]), Z[:, -1]
            kept = min(upto, n_out) - done
            if kept > 0:
                keep(part[:kept].copy(), Z[:, :kept])
            done = upto

    try:
        solver = solver_class(method)(fn, lo, z, hi, vectorized=False, **opts)
        step_solver(solver, passed, lambda message: solver_failed(method, reached, message))
    except NotFinite as exc:
        raise not_finite(plant, "equation", exc.values, exc.t) from None
    return end  # the last step passes ts[-1] = hi


def step_solver(solver, passed, failed) -> None:
    """``solve_ivp``'s loop with ``t_eval``, by hand: step ``solver`` to its end, calling
    ``passed(solver)`` after each step (which takes the samples the step passed from its dense
    output); ``failed(message)`` is the error of a failed step. Every solver of a simulation, an
    open-loop residual and an observer is stepped here."""
    while True:
        message = solver.step()
        if solver.status == "failed":
            raise failed(message)
        passed(solver)
        if solver.status == "finished":
            return


#: right-hand-side evaluations a segment may take per sample interval it covers (the shipped plants'
#: scenarios take at most 16; a solve that needs 1000 is creeping, e.g. a tank drained by a leak
#: far outside its bounds, whose level then chatters at 0)
STEP_BUDGET = 1000
#: evaluations every segment may take whatever its length (start-up transients, implicit solvers' Jacobians)
STEP_FLOOR = 20000


class _Stalled(Exception):
    """Raised inside the solver's right-hand side: the segment's evaluation budget is spent."""

    def __init__(self, t: float, z: np.ndarray, evaluations: int):
        self.t, self.z, self.evaluations = float(t), np.array(z, dtype=float), evaluations


def budgeted(fn, lo: float, dt: float):
    """``fn`` that raises :class:`_Stalled` once its evaluations exceed
    ``STEP_FLOOR + STEP_BUDGET · (t − lo)/dt``: the solver no longer makes progress through time."""
    count = [0]
    per_time = STEP_BUDGET / dt

    def g(t, z):
        count[0] += 1
        if count[0] > STEP_FLOOR and count[0] > STEP_FLOOR + per_time * (t - lo):
            raise _Stalled(t, z, count[0])
        return fn(t, z)
    return g


def stalled(plant, run, method: str, exc: _Stalled) -> NumericalError:
    """The error of a solve that stopped making progress: the time reached, the state and the faults."""
    n = len(plant.states)
    F = fault_matrix(run.profiles, len(plant.faults), np.array([exc.t]))[:, 0]
    state = ", ".join(f"{s} = {v:.6g}" for s, v in zip(plant.states, exc.z[:n]))
    faults = ", ".join(f"{f} = {F[k]:.6g}" for k, f in enumerate(plant.faults) if F[k] != 0) or "none active"
    dt = float(run.t_eval[1] - run.t_eval[0]) if run.t_eval.size > 1 else 1.0
    return NumericalError(f"the solver '{method}' stopped making progress at t = {exc.t:.6g} ({exc.evaluations} "
                          f"evaluations of the equations, more than {STEP_BUDGET} per sample interval of {dt:g}): "
                          f"state {state}; faults {faults}; check the fault values against their bounds, or try "
                          "--method LSODA (stiff equations) or --max-step")


def _integrate(plant, run, x_init, loops, options: SimulateOptions, inj: FaultInjection, held: dict, keep,
               progress=None) -> None:
    """A continuous run between its breakpoints, a segment at a time from ``x_init`` and the control
    ``loops``' integrators at the nominal input (bumpless), each segment's samples to
    ``keep(times, states)`` (:func:`step_segment`). Where the state cannot move, a one-sample run
    and segments between breakpoints a rounding error apart, their samples keep the state they
    start from. ``progress(t_reached, t_end)`` after each segment. A segment that spends its
    evaluation budget (:func:`budgeted`) raises NumericalError (exit 5) naming the time reached,
    the state and the fault values.
    """
    t_eval = run.t_eval
    method, opts = solver_options(plant, options.method, options.rtol, options.atol, options.max_step)
    bps = breakpoints(run, float(t_eval[0]), float(t_eval[-1]))
    block = PIBlock(tuple(loops), tuple(loop_setpoint(plant, run, lp, x_init) for lp in loops))
    z = np.concatenate([x_init, [plant.u0[lp.input] for lp in loops]])
    dt = float(np.median(np.diff(t_eval))) if t_eval.size > 1 else 1.0

    def hold(mask, z) -> None:
        n = int(mask.sum())
        if n:
            keep(t_eval[mask], np.repeat(z[:, None], n, axis=1))

    if len(bps) < 2:  # one sample (a horizon shorter than the sampling step): the initial state
        hold(np.ones(t_eval.size, dtype=bool), z)
    for seg in range(len(bps) - 1):
        lo, hi = float(bps[seg]), float(bps[seg + 1])
        if hi <= lo:
            continue
        fn, mask, ts, extra = _segment(plant, run, block, inj, held, z, lo, hi, seg == len(bps) - 2)
        if hi - lo <= 1e-9 * max(1.0, abs(hi)):
            # breakpoints a rounding error apart (a fault ending at the last sample): LSODA refuses so short a
            # step, and the state cannot move in it
            hold(mask, z)
            continue
        try:
            z = step_segment(plant, budgeted(fn, lo, dt), (lo, hi), z, ts, extra, method, opts, keep)
        except _Stalled as exc:
            raise stalled(plant, run, method, exc) from None
        if progress is not None:
            progress(hi, float(t_eval[-1]))


def _segment(plant, run, block: PIBlock, inj: FaultInjection, held: dict, z: np.ndarray, lo: float, hi: float,
             last: bool):
    """The run between breakpoints ``lo < hi``: ``(rhs, mask, times, extra)``. The right-hand
    side holds the faults' values over it (``fa + fb·t``, each profile affine between
    breakpoints) and a stuck input's value taken from state ``z`` when its fault begins (added to
    ``held``); ``mask`` selects its samples of ``t_eval`` (the last segment keeps ``hi``), and
    ``times`` are those samples with ``hi`` appended when none falls on it (``extra``)."""
    nf = len(plant.faults)
    fa, fb = np.zeros(nf), np.zeros(nf)
    for k, prof in run.profiles.items():
        fa[k], fb[k] = prof.affine(lo, hi)
    u_const = all(s.piecewise_constant for s in run.inputs) and run.disturbance is None
    u_seg = _input_matrix(run, np.array([0.5 * (lo + hi)]))[:, 0] if u_const else None
    for ii, k in inj.stuck:
        if k in run.profiles and run.profiles[k].start <= lo and ii not in held:
            U = _commanded_inputs(plant, run, z[None, :].T, np.array([lo]), block, np.zeros((nf, 1)), inj)
            held[ii] = float(inj.actuate(U, np.zeros((nf, 1)), {})[ii, 0])
    fn = segment_rhs(plant, run, block, inj, held, u_seg, fa, fb)
    t_eval = run.t_eval
    mask = (t_eval >= lo) & ((t_eval < hi) | (last & (t_eval <= hi)))
    ts = t_eval[mask]
    extra = not (ts.size and ts[-1] == hi)
    return fn, mask, (np.append(ts, hi) if extra else ts), extra


def solver_options(plant, method=None, rtol=None, atol=None, max_step=None) -> tuple[str, dict]:
    """The solver and the ``solve_ivp`` options of a plant's spec, each overridden where given."""
    spec = plant.solver
    opts = {"rtol": rtol or spec.rtol, "atol": atol or spec.atol}
    ms = max_step if max_step is not None else spec.max_step
    if ms is not None:
        opts["max_step"] = ms
    return method or spec.method, opts


def solver_class(method: str):
    """The solver class ``solve_ivp`` runs for ``method`` (scipy's public classes of the same names),
    for the streams that step it by hand in ``solve_ivp``'s loop."""
    from .solvers import solver

    return solver(method)


def solver_failed(method: str, reached: float, message: str) -> NumericalError:
    """The error of a solver that stopped at sample time ``reached`` (the last it passed)."""
    return NumericalError(f"the solver '{method}' failed at t = {reached:.6g}: {message}")


def check_solution(t: np.ndarray, Z: np.ndarray) -> None:
    """Exit 5 naming the first sample time whose solution (states by column) is not finite."""
    if not np.all(np.isfinite(Z)):
        bad = t[np.argmax(~np.all(np.isfinite(Z), axis=0))]
        raise NumericalError(f"the solution is not finite from t = {bad:.6g}; "
                             "check the equations or tighten the solver's max_step")


class NotFinite(Exception):
    """Raised inside the solver's right-hand side: a state derivative is not finite."""

    def __init__(self, t: float, values: np.ndarray):
        self.t, self.values = float(t), np.asarray(values)


def not_finite(plant: Plant, what: str, values: np.ndarray, t: float) -> NumericalError:
    """The error for a non-finite equation (``what="equation"``) or output value at time ``t``.

    It names the first state (or output) whose value is not finite and the
    expression that gave it, when the plant was built from expressions.
    """
    i = int(np.argmax(~np.isfinite(values)))
    fn = plant.rhs if what == "equation" else plant.output
    names = plant.states if what == "equation" else plant.outputs
    labels = getattr(fn, "labels", ())
    expr = f" ('{labels[i]}')" if i < len(labels) and labels[i] else ""
    kind = "the equation of state" if what == "equation" else "output"
    return NumericalError(f"{kind} '{names[i]}'{expr} gives {values[i]} at t = {t:.6g}; expected a finite "
                          "value: check the domain of sqrt, log, division and powers")


def segment_rhs(plant, run, block: PIBlock, inj: FaultInjection, held: dict, u_seg, fa, fb):
    """The closed-loop right-hand side of one segment, fault values f(t) = fa + fb·t (see the module docstring)."""
    n = len(plant.states)
    rhs, output = plant.rhs, plant.output
    xmin, xmax = plant.x_min, plant.x_max
    p = plant.params.copy()
    active = bool(np.any(fa) or np.any(fb))
    rows = block.rows()
    has_loops = bool(rows)
    limits = xmin is not None and plant.type != "ode"  # ode plants compile their limits into rhs
    pf_rows = np.array([i for i, _ in inj.params], dtype=int)
    pf_cols = np.array([k for _, k in inj.params], dtype=int)
    act = inj.actuators
    act_on = active and bool(inj.actuators or inj.stuck)
    sens = inj.sensors
    sens_on = active and bool(sens) and has_loops
    # additive output faults reach the loops' measurements as the sensors report them (FaultInjection.sense)
    biases = [(oi, k, float(E[oi])) for k, E in inj.E for oi in np.flatnonzero(E)]
    bias_on = active and bool(biases) and has_loops
    Fm = inj.F
    add_on = active and Fm is not None
    add_cols = np.array(inj.additive, dtype=int)
    stuck_held = [(ii, k, held[ii]) for ii, k in inj.stuck if ii in held]
    if not active:
        f_const = None
    else:
        f_const = fa if not np.any(fb) else None
        if f_const is not None and pf_rows.size:
            p[pf_rows] = f_const[pf_cols]
    p_fixed = not (active and f_const is None and pf_rows.size)
    # with p fixed over the segment, the parameter-only subexpressions are computed once (bind)
    rhs3, out3 = (g.bind(p) if p_fixed and hasattr(g, "bind") else _at(g, p) for g in (rhs, output))
    step = PIBlock.step

    def fn(t, z):
        x = z[:n] if has_loops else z
        if limits:
            x = np.minimum(np.maximum(x, xmin), xmax)
        u = u_seg.copy() if u_seg is not None else _input_matrix(run, np.array([t]))[:, 0]
        if active:
            f = f_const if f_const is not None else fa + fb * t
            if f_const is None and pf_rows.size:
                p[pf_rows] = f[pf_cols]
        if has_loops:
            y = out3(t, x, u).tolist()
            if bias_on:
                for oi, k, e in biases:
                    y[oi] = y[oi] + e * f[k]
            if sens_on:
                for oi, k, off in sens:
                    y[oi] = y[oi] + f[k] * (off - y[oi])
            dI = step(rows, y, z[n:].tolist(), u)
        if act_on:
            for ii, k, off in act:
                u[ii] = u[ii] + f[k] * (off - u[ii])
            for ii, k, hold in stuck_held:
                u[ii] = u[ii] + f[k] * (hold - u[ii])
        dx = rhs3(t, x, u)
        # scipy's step control never ends on a NaN derivative at t = 0: stop here instead
        # (summing the floats is the cheap test; a finite sum that overflowed is confirmed)
        if not math.isfinite(sum(dx.tolist())) and not np.isfinite(dx).all():
            raise NotFinite(t, dx)
        if add_on:
            dx = dx + Fm @ f[add_cols]
        if limits:
            dx = np.where(((x >= xmax) & (dx > 0)) | ((x <= xmin) & (dx < 0)), 0.0, dx)
        if has_loops:
            return np.concatenate((dx, dI))
        return dx
    return fn


def _at(g, p):
    """``g(t, x, u, p)`` as a function of (t, x, u) at the parameter vector ``p`` (written in place)."""
    return lambda t, x, u: g(t, x, u, p)


def _commanded_inputs(plant, run, Z, t, block: PIBlock, F, inj: FaultInjection):
    """Inputs commanded at times t, shape (m, T), from states Z (n + loops, T): the scenario's signals
    and the controllers' commands, before the actuator faults."""
    n = len(plant.states)
    U = _input_matrix(run, t)
    if len(block):
        Y = plant.output(t, Z[:n], U, inj.parameters(plant.params, F))
        measurement = [lp.measurement for lp in block.loops]
        block.control(U, lambda j: inj.sense(Y[measurement[j]], F, measurement[j]), Z[n:])
    return U


def _discrete(plant, run, x_init):
    """x[k+1] = A(f_k) x[k] + B(f_k) u_f[k] (eqs 1-1, 1-4, 1-9, 1-10); a loop over samples."""
    t = run.t_eval
    nf = len(plant.faults)
    inj = FaultInjection.of(plant.faults)
    F = fault_matrix(run.profiles, nf, t)
    U = _input_matrix(run, t)
    held = {}
    for ii, k in inj.stuck:
        if k in run.profiles:
            i0 = int(np.searchsorted(t, run.profiles[k].start))
            held[ii] = float(U[ii, min(i0, t.size - 1)])
    Ua = inj.actuate(U, F, held)
    P = inj.parameters(plant.params, F)
    X = np.empty((len(plant.states), t.size))
    x = x_init.copy()
    adds = [(k, inj.F[:, c]) for c, k in enumerate(inj.additive)]
    for j in range(t.size):
        X[:, j] = x
        x = plant.rhs(t[j], x, Ua[:, j], P[:, j])
        for k, Fv in adds:
            x = x + Fv * F[k, j]
    return X, held


def sampled_outputs(plant, run, Z, t, block: PIBlock, F, held, inj: FaultInjection):
    """(U, X, Y, Ua) at the sample times t from the states Z (n + loops, T): the commanded inputs,
    the states within their limits, every output with its faults (eqs 1-5, 1-9), and the inputs
    applied to the plant (after the actuator and stuck faults). Column by column, so any split of
    the samples gives the same values."""
    n = len(plant.states)
    U = _commanded_inputs(plant, run, Z, t, block, F, inj)
    Ua = inj.actuate(U.copy(), F, held) if (inj.actuators or inj.stuck) else U
    X = Z[:n]
    if plant.x_min is not None:
        X = np.minimum(np.maximum(X, plant.x_min[:, None]), plant.x_max[:, None])
    P = inj.parameters(plant.params, F)
    Y = plant.output(t, X, Ua, P)
    if not np.isfinite(Y).all():
        j = int(np.argmax(~np.isfinite(Y).all(axis=0)))
        raise not_finite(plant, "output", Y[:, j], t[j])
    # additive output faults belong to y = Cx + Du + Ef (eq 1-9); multiplicative sensor
    # faults (eq 1-5) then act on the whole signal the sensor sees
    return U, X, inj.outputs(Y, F), Ua


def _simulate_network(plant: Plant, run, rng, noise: bool) -> Trajectory:
    """One static solve per sample time (faults may follow time profiles)."""
    from ..plants.network_build import solve_leaks, solve_leaks_at

    info = plant.network_spec
    t = run.t_eval
    F = fault_matrix(run.profiles, len(plant.faults), t)
    U = _input_matrix(run, t)
    ns = len(info.supplies)
    n_real = len(info.base.nodes)
    Y = np.empty((len(plant.outputs), t.size))
    X = np.empty((len(plant.states), t.size))
    guess = None
    for j in range(t.size):
        if run.positions:
            # leaks off the fault model's mid node: the forward model splits their pipes there (section 3.6.2)
            P, q, d = solve_leaks_at(plant, U[:ns, j], U[ns:, j], F[:, j], run.positions)
        else:
            P, q, d = solve_leaks(plant, U[:ns, j], U[ns:, j], F[:, j], guess)
            guess = P
        Y[:n_real, j] = P[:n_real]
        Y[n_real:n_real + 2 * len(info.base.pipes), j] = q
        Y[n_real + 2 * len(info.base.pipes):, j] = -d[list(info.supplies)]
        X[:, j] = P[info.mid]
    if noise:
        shots = _Noise(rng, run, t.size)
        U, Y, X = shots.add(0, U), shots.add(1, Y), shots.add(2, X)
    return Trajectory(t, U, Y, X, F, plant.inputs, plant.outputs, plant.states, tuple(plant.faults))
