"""Fault estimation: system identification (``fdd identify``) and inverse models (``fdd invert``)."""
from __future__ import annotations

from typing import Callable, Sequence

from ..resources import spec_path
from .common import as_table, options_of
from .plants import load_plant
from ..estimate.results import Identification, Inversion


def not_estimated(plant) -> list[str]:
    """Why each fault ``fdd identify`` leaves out by default cannot be estimated (one line each)."""
    from ..estimate.identify import left_out

    return left_out(load_plant(plant))


def identify(plant, data, faults: Sequence[str] = (), *, options=None, progress: Callable | None = None,
             **fields) -> Identification:
    """Estimate each fault's size by system identification (``fdd identify``, eqs 2-17, 2-18).

    ``options`` is an :class:`~fddcli.estimate.identify.IdentifyOptions`, or its fields are given
    as keywords (``window='T0:T1'`` or (t0, t1), ``trigger``, ``length``, ``baseline``,
    ``persistence``, ``fit_onset``, ``segments``, ``starts``, ``seed``, ``bounds`` as
    'FAULT=LO:HI' overrides, ``normalize``, ``max_nfev``). Without a window the trigger opens
    it: ``trigger`` (default 5) noise levels of the fault-free baseline for ``persistence``
    samples. An unconverged result is returned (``converged`` False), not raised; whether the
    model explains the data is ``adequate``.
    """
    from ..estimate.identify import IdentifyOptions
    from ..estimate.pipeline import identify_spec

    options = options_of(IdentifyOptions, options, _with_faults(fields, faults))
    return identify_spec(spec_path(plant), lambda: as_table(data), options, progress=progress)[1]


def invert(plant, data, faults: Sequence[str] = (), *, options=None, **fields) -> Inversion:
    """Estimate a static network plant's leaks with its inverse model (``fdd invert``, eqs 2-19 to 2-21).

    ``options`` is an :class:`~fddcli.estimate.invert.InvertOptions`, or its fields are given as
    keywords (``measure`` columns or shell patterns, ``method`` 'hybr' or 'lm', ``starts``, ``seed``).
    """
    from ..estimate.invert import InvertOptions
    from ..estimate.pipeline import invert_plant

    options = options_of(InvertOptions, options, _with_faults(fields, faults))
    return invert_plant(lambda: load_plant(plant), lambda: as_table(data), options)[2]


def _with_faults(fields: dict, faults: Sequence[str]) -> dict:
    """The option fields with the ``faults`` argument among them (when given)."""
    return {**fields, "faults": tuple(faults)} if faults else fields
