"""Decentralised diagnosis: per-site diagnosers and their online fusion (``fdd diagnoser build --site``,
``fdd des diagnose``); co-diagnosability itself is :func:`fddcli.api.des.diagnosability` with ``sites``."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..errors import DataError, Named, UsageError
from .common import is_loaded
from .des import load_model


#: the command-line options whose names differ from this module's parameters
FLAGS = {"sites": "--site"}


def _spec(auto, spec):
    """The failure problems: each fault class, or leaving the specification ``spec`` (path or automaton)."""
    from ..des.codiagnosability import failure_problems

    if spec is None:
        return failure_problems(auto)
    k = load_model(spec)
    return failure_problems(auto, k, k.name if is_loaded(spec) else Path(str(spec)).stem)


def site_diagnosers(model, site: str, events: Sequence[str], spec=None, max_states: int = 100_000) -> list:
    """The diagnosers of one site (one per fault class, or one for ``spec``), as libFAUDES'
    ``DecentralizedDiagnoser`` builds them.

    Returns
    -------
    list of fddcli.des.sites.SiteDiagnoser
    """
    from ..des.codiagnosability import site_bits
    from ..des.sites import build_site_diagnoser

    auto = load_model(model)
    site_bits(auto, {site: tuple(events)})   # unknown or unobservable events are refused here
    return [build_site_diagnoser(auto, p, site, tuple(events), max_states) for p in _spec(auto, spec)]


def fuse_sites(model, events, sites: Mapping[str, Sequence[str]] | None = None, spec=None):
    """Run every site's diagnoser over an event file; the alarm is the first site certain of a failure.

    Parameters
    ----------
    events : str
        A CSV (``-`` for stdin) with an ``event`` column of names (or one 0/1 column per event).
    sites : mapping, optional
        Site name -> observed events (default: the model's ``sites:`` section).

    Returns
    -------
    fddcli.des.sites.Fusion
    """
    from ..des.codiagnosability import site_bits
    from ..des.run import read_events
    from ..des.sites import fuse

    auto = load_model(model)
    if not auto.is_crisp():
        raise UsageError("online site diagnosis needs a crisp (des) model")
    sites = sites if sites is not None else auto.sites
    if not sites:
        raise UsageError(Named("no sites: give {sites} NAME=E1,E2 or declare 'sites:' in the model", "sites",
                               flags=FLAGS))
    sites = {str(n): tuple(e) for n, e in sites.items()}
    site_bits(auto, sites)
    mu, _, name = read_events(events, auto)
    ones = mu == 1.0
    bad = np.flatnonzero((ones.sum(axis=1) != 1) | ((mu > 0) & ~ones).any(axis=1))
    if len(bad):
        raise DataError("expected exactly one event per row (an 'event' column, or 0/1 columns)", name,
                        int(bad[0]) + 2)
    return fuse(auto, _spec(auto, spec), sites, np.argmax(ones, axis=1).tolist())


def modular_diagnosability(components: Sequence, specs: Sequence | None = None, faults: Sequence[str] | None = None,
                           unobservable: Sequence[str] | None = None):
    """Modular diagnosability of a plant given as components (``fdd diagnosability --component``), without
    their product: each component against its local specification, the others replaced by their
    loop-preserving observer abstractions (:mod:`fddcli.des.modular`).

    Parameters
    ----------
    components : sequence of paths or automata
        The crisp components (.yaml, .gen, .fsm).
    specs : sequence of paths or automata, optional
        One local specification per component (default: each component's fault-free behaviour).
    faults, unobservable : sequence of str, optional
        Override each component's fault / unobservable events (the names it declares).

    Returns
    -------
    fddcli.des.results.ModularVerdict
    """
    from ..des.modular import modular_diagnosability as decide

    autos, names = [], []
    for c in components:
        a = load_model(c)
        if faults is not None or unobservable is not None:
            a = a.with_overrides(None if faults is None else [e for e in faults if e in a.events],
                                 None if unobservable is None else [e for e in unobservable if e in a.events])
        if not a.is_crisp():
            raise UsageError(f"component '{a.name}' is fuzzy; modular diagnosability needs crisp components")
        autos.append(a)
        names.append(a.name if is_loaded(c) else Path(str(c)).stem)
    if len(set(names)) < len(names):
        names = [f"{n}#{i + 1}" for i, n in enumerate(names)]
    ks = None if not specs else [load_model(k) for k in specs]
    return decide(autos, ks, names)
