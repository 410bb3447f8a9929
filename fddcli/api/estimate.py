"""Fault estimation: system identification (``fdd identify``) and inverse models (``fdd invert``)."""
from __future__ import annotations

from typing import Callable, Sequence

from ..resources import spec_path
from .common import as_table
from .plants import load_plant
from .results import (
    AdequacyDoc, Collinear, EstimatedFault, Identification, Inversion, NoiseDoc, Onset, Root, Start, Trigger, Uncertainty,
)


def not_estimated(plant) -> list[str]:
    """Why each fault ``fdd identify`` leaves out by default cannot be estimated (one line each)."""
    from ..estimate.identify import left_out

    return left_out(load_plant(plant))


def _estimated(res, idx, a, extra: bool) -> EstimatedFault:
    from ..plants.faults import fault_column

    j = idx[a.name]
    if extra:
        return EstimatedFault(name=a.name, column=fault_column(a.name), estimate=a.estimate, unit=a.unit,
                              percent=a.percent, degree=a.degree,
                              rank=a.rank, interval=[float(v) for v in res.interval[j, -1]],
                              spread=[float(v) for v in res.spread[j, -1]],
                              segments=[float(v) for v in res.values[j]],
                              interval_method=res.uncertainty["method"])
    return EstimatedFault(name=a.name, column=fault_column(a.name), estimate=a.estimate, unit=a.unit,
                          percent=a.percent, degree=a.degree, rank=a.rank, interval=[float(v) for v in res.interval[j]])


def identification_result(plant: str, res) -> Identification:
    """The typed result of :func:`fddcli.estimate.identify.identify` for ``plant``."""
    idx = {n: j for j, n in enumerate(res.names)}
    return Identification(
        plant=plant, fit=res.fit, signals=list(res.signals), window=[res.window[0], res.window[1]],
        trigger=None if res.trigger is None else Trigger(**res.trigger),
        segments=[[float(a), float(b)] for a, b in res.seg_times], converged=res.converged, cost=float(res.cost),
        substeps=res.substeps,
        starts=[Start(start=[float(v) for v in s.x0], estimate=[float(v) for v in s.x], cost=s.cost,
                      converged=s.converged, evaluations=s.nfev) for s in res.starts],
        faults=[_estimated(res, idx, a, True) for a in res.faults],
        adequate=None if res.adequacy is None else res.adequacy.adequate,
        adequacy=None if res.adequacy is None else AdequacyDoc(**res.adequacy.to_dict()),
        noise=None if res.noise is None else NoiseDoc(**res.noise.to_dict(res.signals)),
        uncertainty=Uncertainty(**res.uncertainty), onset=None if res.onset is None else Onset(**res.onset),
        initial_state=None if res.initial_state is None else dict(zip(res.signals, res.initial_state)),
        fault_found=res.fault_found,
        collinear=[Collinear(faults=[a, b], correlation=rho) for a, b, rho in res.collinear],
        result=res)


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

    if options is None:
        options = IdentifyOptions(faults=tuple(faults), **fields)
    elif fields or faults:
        raise TypeError("give either options or the fields and faults of IdentifyOptions, not both")
    p, res = identify_spec(spec_path(plant), lambda: as_table(data), options, progress=progress)
    return identification_result(p.name, res)


def invert(plant, data, faults: Sequence[str] = (), *, measure: Sequence[str] = (), method: str | None = None,
           starts: int = 5, seed: int = 0) -> Inversion:
    """Estimate a static network plant's leaks with its inverse model (``fdd invert``, eqs 2-19 to 2-21)."""
    from ..estimate.pipeline import invert_plant

    p, table, res = invert_plant(lambda: load_plant(plant), lambda: as_table(data), faults, measure=measure,
                                 method=method, starts=starts, seed=seed)
    idx = {n: j for j, n in enumerate(res.names)}
    out = Inversion(
        plant=p.name, rows=int(res.values.shape[0]), unknowns=res.unknowns, equations=res.equations, rank=res.rank,
        solver=res.method, measured=list(res.measured), converged=res.converged, cost=float(res.cost),
        starts=res.starts, unique=res.unique, rank_leak_free=res.rank_leak_free, suggested_measurement=res.suggestion,
        roots=[Root(row=r.row + 1, leaks={n: float(v) for n, v in zip(res.names, r.values)}, cost=r.cost,
                    chosen=r.chosen) for r in res.roots],
        faults=[_estimated(res, idx, a, False) for a in res.faults],
        adequate=None if res.adequacy is None else res.adequacy.adequate,
        adequacy=None if res.adequacy is None else AdequacyDoc(**res.adequacy.to_dict()), result=res, table=table)
    return out
