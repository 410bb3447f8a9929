"""The results of the discrete-event algorithms: abstraction, observability, diagnosability.

What :mod:`fddcli.des` returns, ``to_dict()`` being the ``--json`` document of ``fdd des abstract``,
``fdd observability`` and ``fdd diagnosability`` (frozen result models, :mod:`fddcli.result`);
arrays and loaded objects ride along as ``meta(json=False)`` fields. Standard library only.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from ..result import Result, meta, result, unit

if TYPE_CHECKING:  # the non-JSON fields' types (their hints are never evaluated at run time)
    import numpy as np

    from ..data import Table
    from ..spec.document import Loaded
    from .abstraction import Cells
    from .automaton import Automaton

Composition = Literal["max-min", "max-product"]


@result
class TransitionEntry(Result):
    """One (from, to) entry of the abstraction against Table 4.3."""

    from_: str = meta(key="from")
    to: str
    fdd: list[str]
    thesis: list[str]
    agree: bool


@result
class SelfLoop(Result):
    """The events under which a place stays where it is."""

    place: str
    events: list[str]


@result
class Abstraction(Result):
    """The abstraction's transitions compared entry by entry with the thesis' Table 4.3.

    Beyond the document: the ``cells`` (transition structure and how each cell behaved, also as the
    properties ``structure``, ``stays``, ``leaves_domain``, ``places``, ``events``); ``stale``, the spec
    stored a result for other settings (ignored); the des ``spec`` it was built from; the lowered
    ``automaton`` whose structure it is (``fddcli.api.abstract``; None in the automaton's own copy).
    """

    version: Literal[1] = 1
    model: str
    composition: Composition
    source: Literal["stored", "simulated", "qualitative"] = meta(
        description="read from the spec's abstraction.computed block, simulated now, or the sign abstraction "
                    "(--method qualitative)")
    key: str = meta(pattern="^[0-9a-f]{16}$", description="fingerprint of the abstraction settings")
    transitions: list[TransitionEntry]
    agree: int = meta(minimum=0)
    differ: int = meta(minimum=0)
    self_loops: list[SelfLoop]
    cells: Cells = meta(json=False)
    stale: bool = meta(json=False)
    spec: Loaded | None = meta(json=False)
    automaton: Automaton | None = meta(json=False)

    def __getattr__(self, name: str):
        if name in ("structure", "stays", "leaves_domain", "places", "events"):
            return getattr(self.cells, name)
        raise AttributeError(name)


@result
class Observability(Result):
    """The fuzzy observability summary of a state CSV (eq 4-31).

    ``fo`` (not in the document) is the FO per row, NaN where undefined.
    """

    version: Literal[1] = 1
    composition: Composition
    rows: int = meta(minimum=0)
    places: list[str]
    min: float | None = meta(minimum=0, maximum=1, description="null when every row is undefined (--empty nan)")
    mean: float | None = unit()
    max: float | None = unit()
    threshold: float = unit()
    below_threshold: int = meta(minimum=0)
    rows_below: list[int] = meta(description="file rows (header = 1) with FO below the threshold; the first 1000")
    undefined_rows: list[int] = meta(description="file rows whose places are all 0; the first 1000")
    fo: np.ndarray | None = meta(json=False)  # None when streamed
    table: Table | None = meta(json=False)


@result
class AlphaBetaRow(Result):
    """One level of the sampled alpha-beta table."""

    alpha: float = unit()
    beta: float = unit()
    pairs: int = meta(minimum=0)


@result
class SampledTable(Result):
    """The head of a table sampled over random event sequences of a model: which model, how sampled."""

    version: Literal[1] = 1
    model: str
    composition: Composition
    horizon: int = meta(minimum=1)
    samples: int = meta(minimum=1)
    seed: int


@result
class AlphaBeta(SampledTable):
    """The sampled alpha-beta observability table of a model (Definition 4.7)."""

    table: list[AlphaBetaRow]


@result
class Lasso(Result):
    """A trace as a prefix followed by a cycle repeated forever."""

    prefix: list[str]
    cycle: list[str]


@result
class Witness(Result):
    """A faulty and a normal trace with the same observation."""

    fault: str = meta(description="the fault class")
    faulty: Lasso
    normal: Lasso
    observation: Lasso


@result
class SiteLasso(Result):
    """One site's normal trace with the faulty trace's projection onto the site's events, and that projection."""

    normal: Lasso
    observation: Lasso


@result
class CoWitness(Result):
    """A faulty lasso and, per site, a fault-free lasso with the same projection onto that site's events."""

    fault: str = meta(description="the fault class, or the specification the faulty trace leaves")
    faulty: Lasso
    sites: dict[str, SiteLasso]


@result
class SiteTrace(Result):
    """One site's fault-free string with the same projection as the faulty string, and that projection."""

    normal: list[str]
    observation: list[str]


@result
class DelayWitness(Result):
    """A failure followed by the most events with no site certain yet (one less than the delay); without
    sites the one site is 'observer', every observable event."""

    fault: str
    faulty: list[str]
    after_fault: int = meta(minimum=0, description="events of 'faulty' after the failure")
    sites: dict[str, SiteTrace]


@result
class SiteVerdict(Result):
    """A site: the events it observes and whether it diagnoses every failure alone."""

    events: list[str]
    alone: Literal["diagnosable", "not-diagnosable"]


@result
class Verdict(Result):
    """A crisp model's verifier verdict on diagnosability, with a witness when it is not diagnosable."""

    version: Literal[1] = 1
    verdict: Literal["diagnosable", "not-diagnosable", "assumption-violated", "co-diagnosable", "not-co-diagnosable"]
    diagnosable: bool | None = meta(description="null when an assumption is violated")
    witness: Witness | CoWitness | None
    reason: str
    faults: dict[str, Literal["diagnosable", "not-diagnosable", "co-diagnosable", "not-co-diagnosable"]] = meta(
        description="verdict per fault class (empty when an assumption is violated)")
    verifier_states: int = meta(minimum=0)
    memory_bytes: int = meta(json=False)  # the largest search's bitsets and stack (stderr only)
    spec: str = meta(required=False, description="the specification K whose leaving is the failure (--spec)")
    sites: dict[str, SiteVerdict] = meta(required=False, description="with sites: co-diagnosability per site")
    delay: int = meta(required=False, minimum=0,
                      description="with sites (co-diagnosable) or --delay (diagnosable): every failure is diagnosed "
                                  "(by some site) within this many events, the smallest K of K-diagnosability")
    delay_witness: DelayWitness | None = meta(required=False, description="a failure that needs the whole delay")
    indicators: list[str] = meta(required=False, description="--indicator: a failure counts once one of these "
                                                            "events has followed the fault (I-diagnosability)")


@result
class ComponentVerdict(Result):
    """One component of a modular plant: its diagnoser's verdict on its verification plant."""

    name: str
    verdict: Literal["diagnosable", "not-diagnosable"]
    abstraction: list[str] = meta(description="the events its projection keeps for the other components")
    component_states: int = meta(minimum=0)
    abstraction_states: int = meta(minimum=0)
    verification_states: int = meta(minimum=0, description="states of the component with the others' abstractions")
    witness: Witness | None = meta(description="not diagnosable: a faulty and a normal lasso it cannot tell apart")


@result
class ModularVerdict(Result):
    """Modular diagnosability of a plant given as components (--component), each against its local specification."""

    version: Literal[1] = 1
    verdict: Literal["modular-diagnosable", "not-modular-diagnosable"]
    diagnosable: bool
    reason: str
    components: list[ComponentVerdict]
    verifier_states: int = meta(minimum=0)
    memory_bytes: int = meta(json=False)


@result
class GammaDeltaRow(Result):
    """One level of the sampled gamma-delta table."""

    gamma: float = unit()
    delta: float = unit()
    pairs: int = meta(minimum=0)


@result
class SiteGammaDelta(Result):
    """One site's gamma-delta table: the same sampled pairs, outputs of the site's events only."""

    events: list[str]
    table: list[GammaDeltaRow]
    degree: float | None = meta(minimum=0, maximum=1)


@result
class GammaDelta(SampledTable):
    """A fuzzy model's sampled gamma-delta diagnosability table (Definition 5.5)."""

    fault_places: list[str]
    table: list[GammaDeltaRow]
    degree: float | None = meta(minimum=0, maximum=1, description="fuzzy diagnosability degree 1 - delta(gamma = 1)")
    sites: dict[str, SiteGammaDelta] = meta(required=False, description="with sites: each site's table")
