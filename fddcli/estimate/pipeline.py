"""Fault estimation from a plant spec and a measurement table: the checks, then one estimator.

The one place that turns the command-line settings of ``fdd identify`` /
``fdd invert`` into a call of :func:`fddcli.estimate.identify.identify` or
:func:`fddcli.estimate.invert.invert`, whose typed results (:mod:`fddcli.estimate.results`)
:mod:`fddcli.api` returns as they are; ``fdd reproduce`` calls these directly.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from ..errors import UsageError
from .identify import IdentifyOptions
from .invert import InvertOptions


def identify_spec(spec, table, options: IdentifyOptions = IdentifyOptions(), *, progress: Callable | None = None):
    """System identification of a plant spec's faults (eqs 2-17, 2-18): (plant, Identification).

    ``table`` may be a zero-argument function that reads it (after the spec is checked);
    ``options`` (:class:`~fddcli.estimate.identify.IdentifyOptions`) were checked where they were made.
    """
    from ..plants.build import build
    from ..spec.document import load_spec
    from .identify import check_bounds, identify, select_faults
    from .sensitivity import build_model

    loaded = load_spec(spec, ("plant",))
    plant = build(loaded.model, loaded.smap)
    if plant.type == "network":
        raise UsageError(f"'{plant.name}' is a static network plant; use 'fdd invert'")
    names = select_faults(plant, list(options.faults))
    check_bounds(plant, options.bounds)
    table = _value(table)
    model = build_model(plant, names, loaded.model, plant.measured)
    return plant, identify(plant, model, table, options, progress=progress)


def invert_plant(plant, table, options: InvertOptions = InvertOptions()):
    """Inverse-model leak estimation of a network plant (eqs 2-19 to 2-21): (plant, table, Inversion).

    ``plant`` and ``table`` may be zero-argument functions that load them, so the spec is read and
    the candidate leaks checked before the data; ``options``
    (:class:`~fddcli.estimate.invert.InvertOptions`) were checked where they were made.
    """
    from .identify import select_faults
    from .invert import invert

    plant = _value(plant)
    if plant.type == "network":
        options = replace(options, faults=select_faults(plant, list(options.faults)))
    table = _value(table)
    return plant, table, invert(plant, table, options)


def _value(x):
    """``x()`` for a loader function, else ``x``."""
    return x() if callable(x) else x
