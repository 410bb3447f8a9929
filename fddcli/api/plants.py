"""Plants: load, describe (``fdd plant check``) and simulate (``fdd simulate``)."""
from __future__ import annotations

from typing import Callable

from ..errors import did_you_mean, UsageError
from ..resources import spec_path
from .common import is_loaded, open_first_block
from .results import PlantReport


def commanded_inputs(plant) -> tuple[tuple[str, str], ...]:
    """The inputs an actuator or stuck fault of ``plant`` acts on, as (command column, applied column):
    a simulation records each twice, the command under the input's name and what reached the plant
    under ``applied.<input>``."""
    from ..simulate.run import APPLIED_PREFIX, applied_inputs

    return tuple((name, APPLIED_PREFIX + name) for name in applied_inputs(plant))


def load_plant(path_or_name):
    """Load, check and compile a plant spec: a path or a shipped spec's name (``"quadruple_tank"``)."""
    from ..plants import load_plant as _load

    if is_loaded(path_or_name):
        return path_or_name
    return _load(spec_path(path_or_name))


def describe_plant(plant) -> PlantReport:
    """States, inputs, outputs, parameters, equilibrium, linearisation and ranks (``fdd plant check``).

    Each fault's ``detectable`` and ``not_isolable_from`` come from the
    structural analysis (:func:`fddcli.api.structure.fault_summary`, mixed
    causality); they are null for a plant given as a loaded object.
    """
    from ..plants.inspect import describe
    from .structure import fault_summary

    doc = describe(load_plant(plant))
    summary = None if is_loaded(plant) else fault_summary(plant)
    for entry in doc["faults"]:
        entry.pop("diagnosable", None)
        det, alike = (None, None) if summary is None else summary[entry["name"]]
        entry["detectable"], entry["not_isolable_from"] = det, alike
    return PlantReport(**doc)


SOLVERS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def simulate(plant, scenario: str | None = None, seed: int = 0, duration: float | None = None, *,
             dt: float | None = None, noise: bool = True, method: str | None = None, rtol: float | None = None,
             atol: float | None = None, max_step: float | None = None, progress: Callable | None = None):
    """Simulate a plant under a scenario (``fdd simulate``).

    Returns
    -------
    fddcli.simulate.run.Trajectory
        Labelled arrays with time on the last axis; ``.columns()`` and ``.to_csv()``.
    """
    from ..simulate.run import simulate as _simulate

    plant = load_plant(plant)
    scenario = _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step)
    kw = {} if progress is None else {"progress": progress}
    return _simulate(plant, scenario, duration=duration, dt=dt, seed=seed, noise=noise, method=method, rtol=rtol,
                     atol=atol, max_step=max_step, **kw)


def write_simulation(plant, scenario: str | None = None, output=None, *, seed: int = 0,
                     duration: float | None = None, dt: float | None = None, noise: bool = True,
                     method: str | None = None, rtol: float | None = None, atol: float | None = None,
                     max_step: float | None = None, fmt: str | None = None, chunk_rows: int = 65536,
                     progress: Callable | None = None):
    """:func:`simulate`, its rows written to ``output`` (a path, or ``None``/``-`` for stdout, in
    format ``fmt``) a block at a time (``fdd simulate``). A continuous plant is stepped and
    written in memory bounded by the block, the one pass's rows bit for bit
    (:mod:`fddcli.simulate.stream`); discrete and network plants and scenarios with input
    disturbances are simulated in one pass, then written.

    Returns
    -------
    fddcli.simulate.stream.SimulationRun
        The columns and the number of samples written.
    """
    import contextlib

    from ..simulate.stream import BLOCK_ROWS, run_simulation

    plant = load_plant(plant)
    scenario = _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step)
    with contextlib.ExitStack() as stack:
        return run_simulation(plant, scenario, open_first_block(stack, output, fmt), seed=seed, duration=duration,
                              dt=dt, noise=noise, method=method, rtol=rtol, atol=atol, max_step=max_step,
                              progress=progress, block_rows=min(chunk_rows, BLOCK_ROWS))


def _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step) -> str:
    """The scenario's name (``nominal`` by default), the options checked (exit 2)."""
    scenario = "nominal" if scenario is None else scenario
    if method is not None and method not in SOLVERS:
        raise UsageError(f"unknown solver '{method}'; expected one of {', '.join(SOLVERS)}")
    for name, v in (("--duration", duration), ("--dt", dt), ("--rtol", rtol), ("--atol", atol),
                    ("--max-step", max_step)):
        if v is not None and not v > 0:
            raise UsageError(f"{name} must be positive, but found '{v}'")
    if scenario not in plant.scenarios:
        raise UsageError(f"unknown scenario '{scenario}'{did_you_mean(scenario, plant.scenarios)}; "
                         f"the spec has {', '.join(repr(s) for s in plant.scenarios)}")
    return scenario
