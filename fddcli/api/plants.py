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


def simulate(plant, scenario: str | None = None, output=None, *, options=None, fmt: str | None = None,
             chunk_rows: int = 65536, progress: Callable | None = None, **fields):
    """Simulate a plant under a scenario (``nominal`` by default; ``fdd simulate``).

    ``options`` is a :class:`~fddcli.simulate.run.SimulateOptions`, or its fields are given as
    keywords (``seed``, ``noise``, ``duration``, ``dt``, ``method``, ``rtol``, ``atol``,
    ``max_step``); ``progress(t_reached, t_end)`` after each segment. Without ``output`` the
    run is returned; with ``output`` (a path, or ``-`` for stdout, in format ``fmt``) its rows
    are written a block at a time (:func:`fddcli.simulate.run.run_simulation`: a continuous
    plant's as it is integrated, in memory bounded by the block) and what was written is returned.

    Returns
    -------
    fddcli.simulate.run.Trajectory or fddcli.simulate.run.SimulationRun
        Labelled arrays with time on the last axis (``.columns()``, ``.to_csv()``); with
        ``output``, the columns and the number of samples written.
    """
    from ..simulate.run import BLOCK_ROWS, SimulateOptions, run_simulation, simulate as _simulate

    plant = load_plant(plant)
    options = SimulateOptions.of(options, fields)
    scenario = "nominal" if scenario is None else scenario
    if scenario not in plant.scenarios:
        raise UsageError(f"unknown scenario '{scenario}'{did_you_mean(scenario, plant.scenarios)}; "
                         f"the spec has {', '.join(repr(s) for s in plant.scenarios)}")
    if output is None:
        return _simulate(plant, scenario, options=options, progress=progress)
    import contextlib

    with contextlib.ExitStack() as stack:
        return run_simulation(plant, scenario, open_first_block(stack, output, fmt), options, progress,
                              min(chunk_rows, BLOCK_ROWS))
