"""A continuous plant's simulation written block by block, in memory bounded by the block.

Both this and :func:`fddcli.simulate.run.simulate` integrate each segment between breakpoints
with :func:`fddcli.simulate.run.step_segment`: the solvers created as ``solve_ivp`` creates them
and stepped by hand in ``solve_ivp``'s own loop with ``t_eval``, the states at the samples a
step passed taken from the step's dense output. The one pass records the whole run, then adds
the measurement noise, each noisy signal's draws over the whole horizon in turn. Here each
block of samples goes through the simulator's own output stage
(:func:`fddcli.simulate.run.sampled_outputs`) and gets
its noise from a generator per noisy signal, positioned where the one pass's draws for that
signal begin: the draws of one signal in blocks are its draws in one call. So the rows are the
one pass's bit for bit (``tests/test_simulate_stream.py``), and memory holds the sample times
and a block.

A stuck actuator holds the input it had when its fault began; samples wait until every such
value is known, since the one pass applies it to the whole record (a fault value 0 before the
start, but ``u + 0·(held − u)`` is not always ``u``'s bits). Discrete-time and network plants
and scenarios with input disturbances (drawn over the whole horizon and interpolated inside
the right-hand side) are simulated in one pass.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

#: samples formatted and written at a time (at most)
BLOCK_ROWS = 4096


def streamable(plant, run) -> bool:
    """Whether :func:`stream_simulation` takes this run (else :func:`fddcli.simulate.run.simulate`)."""
    return plant.type != "network" and plant.dt is None and run.disturbance is None


class _Noise:
    """Each noisy signal's normal draws, block by block: generators copied from ``rng`` where the
    one pass's ``rng.standard_normal(T)`` for that signal starts (inputs, outputs, states, applied
    inputs in turn)."""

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


def stream_simulation(plant, run, rng, x_init, loops, noise: bool, write, method=None, rtol=None, atol=None,
                      max_step=None, progress=None, block_rows: int = BLOCK_ROWS) -> int:
    """Simulate ``run`` (:func:`fddcli.simulate.run.resolve`'s) of a continuous plant at its operating
    point; ``write(block)`` gets the rows ``[time, inputs, applied inputs, measured outputs, states,
    faults]`` (:meth:`fddcli.simulate.run.Trajectory.columns`). Returns the number of samples."""
    from ..plants.faults import fault_matrix
    from .run import (PIBlock, applied_inputs, applied_noise, integrate_segments, integration_start, loop_setpoint,
                      sampled_outputs, step_segment)

    inj, method, opts, bps, block, z = integration_start(plant, run, x_init, loops, method, rtol, atol, max_step)
    t_eval = run.t_eval
    held: dict[int, float] = {}
    awaited = {ii for ii, k in inj.stuck if k in run.profiles}  # stuck inputs whose held value is to come
    shots = _Noise(rng, run, t_eval.size, applied_noise(plant, run)) if noise else None
    applied = [plant.inputs.index(a) for a in applied_inputs(plant)]
    pending: list = []  # (times, states) of samples not yet written
    state = {"count": 0, "record": None}

    def flush() -> None:
        if not pending:
            return
        ts = np.concatenate([p[0] for p in pending])
        Z = np.concatenate([p[1] for p in pending], axis=1)
        pending.clear()
        state["count"] = 0
        if state["record"] is None:  # the one pass's output block: set points from the first sample's state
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

    def hold(mask, z) -> None:
        n = int(mask.sum())
        if n:
            keep(t_eval[mask], np.repeat(z[:, None], n, axis=1))

    def solve(fn, lo, hi, z, ts, extra, mask) -> np.ndarray:
        return step_segment(plant, fn, (lo, hi), z, ts, extra, method, opts, keep)

    integrate_segments(plant, run, block, inj, held, bps, z, solve, hold, progress, method)
    flush()
    return int(t_eval.size)


@dataclass(frozen=True)
class SimulationRun:
    """What :func:`run_simulation` wrote: the columns and the number of samples."""

    columns: tuple[str, ...]
    samples: int


def run_simulation(plant, scenario, write, *, seed: int = 0, duration=None, dt=None, noise: bool = True,
                   method=None, rtol=None, atol=None, max_step=None, progress=None,
                   block_rows: int = BLOCK_ROWS) -> SimulationRun:
    """:func:`fddcli.simulate.run.simulate`'s run handed to ``write(columns, block)`` a block of rows at
    a time (the columns of :meth:`fddcli.simulate.run.Trajectory.columns`): streamed
    (:func:`stream_simulation`) where it can be, else simulated in one pass and handed on in blocks."""
    from .run import applied_inputs, operating_point, resolve, simulate_resolved, trajectory_columns

    run, rng, sc = resolve(plant, scenario, None, duration=duration, dt=dt, seed=seed)
    point = operating_point(plant, sc)
    if not streamable(point, run):
        names, data = simulate_resolved(point, run, rng, point.x0, point.loops, noise, method, rtol, atol, max_step,
                                        progress).columns()
        for s in range(0, data.shape[0], block_rows):
            write(names, data[s:s + block_rows])
        return SimulationRun(tuple(names), int(data.shape[0]))
    names = tuple(trajectory_columns(point.inputs, point.measured, point.states, point.faults, applied_inputs(point)))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # as the one pass: exit 5, not warnings
        samples = stream_simulation(point, run, rng, point.x0, point.loops, noise, lambda block: write(names, block),
                                    method, rtol, atol, max_step, progress, block_rows)
    return SimulationRun(names, samples)
