"""Fault estimation from a plant spec and a measurement table: the checks, then one estimator.

The one place that turns the command-line settings of ``fdd identify`` /
``fdd invert`` into a call of :func:`fddcli.estimate.identify.identify` or
:func:`fddcli.estimate.invert.invert`; :mod:`fddcli.api` wraps the results
in their typed models and ``fdd reproduce`` calls these directly.
"""
from __future__ import annotations

from typing import Callable, Sequence

from ..errors import UsageError


def identify_spec(spec, table, faults: Sequence[str] = (), *, window=None, trigger: float | None = None,
                  length: float | None = None, segments: int = 1, starts: int = 5, seed: int = 0,
                  bounds: Sequence[str] = (), normalize: bool = False, max_nfev: int = 100,
                  progress: Callable | None = None):
    """System identification of a plant spec's faults (eqs 2-17, 2-18): (plant, Identification).

    ``window`` is 'T_IN:T_F' or (t_in, t_f); ``bounds`` are 'FAULT=LO:HI' overrides;
    ``table`` may be a zero-argument function that reads it (after the spec is checked).
    """
    from ..plants.build import build
    from ..spec.document import load_spec
    from .identify import identify, parse_bounds, parse_window, select_faults
    from .sensitivity import build_model

    if window is not None and trigger is not None:
        raise UsageError("give either --window or --trigger, not both")
    if length is not None and trigger is None:
        raise UsageError("--length needs --trigger")
    if length is not None and not length > 0:
        raise UsageError(f"--length must be positive, but found '{length}'")
    if max_nfev < 1:
        raise UsageError(f"--max-nfev must be at least 1, but found '{max_nfev}'")
    loaded = load_spec(spec, ("plant",))
    plant = build(loaded.model, loaded.smap)
    if plant.type == "network":
        raise UsageError(f"'{plant.name}' is a static network plant; use 'fdd invert'")
    names = select_faults(plant, list(faults))
    over = parse_bounds(list(bounds), plant)
    win = parse_window(window) if isinstance(window, str) else window
    table = _value(table)
    model = build_model(plant, names, loaded.model, plant.measured)
    kw = {} if progress is None else {"progress": progress}
    return plant, identify(plant, model, table, window=win, trigger=trigger, length=length, segments=segments,
                           starts=starts, seed=seed, bounds=over, normalize=normalize, max_nfev=max_nfev, **kw)


def invert_plant(plant, table, faults: Sequence[str] = (), *, measure: Sequence[str] = (), method: str | None = None,
                 starts: int = 5, seed: int = 0):
    """Inverse-model leak estimation of a network plant (eqs 2-19 to 2-21): (plant, table, Inversion).

    ``plant`` and ``table`` may be zero-argument functions that load them, so
    the option checks run first and the spec is read before the data.
    """
    from .identify import select_faults
    from .invert import invert

    if method not in (None, "hybr", "lm"):
        raise UsageError(f"--method must be 'hybr' or 'lm', but found '{method}'")
    plant = _value(plant)
    names = select_faults(plant, list(faults)) if plant.type == "network" else ()
    table = _value(table)
    return plant, table, invert(plant, table, names, list(measure), method, starts=starts, seed=seed)


def _value(x):
    """``x()`` for a loader function, else ``x``."""
    return x() if callable(x) else x
