"""The results of diagnosis and rule extraction: what a diagnoser run returns
(:meth:`fddcli.diagnose.stream.DiagnoserStream.result`) and a written extraction
(:func:`fddcli.diagnose.extract.written`), ``to_dict()`` being ``fdd diagnose --json`` and
``fdd extract kmeans|ga --json``.

Frozen result models (:mod:`fddcli.result`): the JSON fields, in order, are the document's keys;
the arrays over time a one-pass run keeps ride along as ``meta(json=False)`` fields (None when
streamed). Standard library only, so ``fddcli.api.results`` re-exports these without loading numpy.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from ..result import Result, meta, result, unit

if TYPE_CHECKING:  # the non-JSON fields' types (their hints are never evaluated at run time)
    import numpy as np


@result
class IsolatedFault(Result):
    """One isolated fault, ranked by degree (section 6.4)."""

    name: str
    degree: float = unit()
    percent: float
    peak: float
    first_time: float | None
    rank: int = meta(minimum=1)
    group: list[str] = meta(required=False, description="the plant faults the place stands for, when two or more: "
                                                         "an ambiguity group no residual tells apart")
    reading: str = meta(required=False, description="the verdict for a group, e.g. 'a_leak1 or pump1 (not isolable "
                                                    "with these sensors)'")


@result
class PlaceSummary(Result):
    """The final and peak degree of one place."""

    name: str
    threshold: float | None
    final: float
    peak: float


@result
class Diagnosis(Result):
    """The isolated faults (ranked) and the final and peak degree of every place.

    Beyond the document: ``place_names`` and ``thresholds`` (P,) (NaN: no threshold), and the
    arrays over time of a one-pass run, ``time`` (T,), ``degrees`` (T, P), ``alarms`` (T, P) and
    ``gate`` (T,) (None when streamed to an output).
    """

    version: Literal[1] = 1
    diagnoser: str
    kind: Literal["fdes", "fdeds"]
    form: Literal["rules", "transitions"]
    samples: int = meta(minimum=0)
    detected_at: float | None = meta(description="time the detector first opened")
    faults: list[IsolatedFault]
    places: list[PlaceSummary]
    place_names: tuple[str, ...] = meta(json=False)
    thresholds: "np.ndarray" = meta(json=False)
    time: "np.ndarray | None" = meta(json=False)
    degrees: "np.ndarray | None" = meta(json=False)
    alarms: "np.ndarray | None" = meta(json=False)
    gate: "np.ndarray | None" = meta(json=False)

    @property
    def fault_found(self) -> bool:
        return bool(self.faults)


@result
class CostPoint(Result):
    """k-means cost J at one centre count."""

    centres: int = meta(minimum=1)
    cost: float


@result
class TrainingIsolation(Result):
    """What the written diagnoser isolates on one faulty training run."""

    type: str
    injected: list[str]
    isolated: list[str]
    hit: bool = meta(description="an injected fault is among the isolated")


@result
class Extraction(Result):
    """Summary of a rule extraction: counts, the k-means cost curve, the fitness and the files written.

    Beyond the document: the extracted ``rule_base`` (:class:`~fddcli.diagnose.extract.ExtractedRules`),
    the training isolation warning and the ``ambiguous`` groups of trained faults.
    """

    version: Literal[1] = 1
    method: Literal["kmeans", "ga"]
    plant: str
    types: int = meta(minimum=1, description="fault types simulated (the healthy one included)")
    samples: int = meta(minimum=1, description="residual vectors clustered")
    centres: int = meta(minimum=1, description="sub-events (k-means centres)")
    sequence: int = meta(minimum=1, description="super-event length N")
    super_events: int = meta(minimum=0)
    rules: int = meta(minimum=0, description="one per fault type owning a super event")
    without_rule: list[str] = meta(description="faulty types that own no super event, so no rule names them")
    places: list[str]
    cost: float = meta(minimum=0, description="lowest J of eq 5-14")
    cost_curve: list[CostPoint] = meta(description="J per centre count when --centres auto swept it")
    fitness: float = meta(minimum=0, description="eq 5-13 on the training runs")
    rules_file: str
    diagnoser_file: str
    history: list[float] = meta(required=False, description="ga: best fitness per generation")
    kmeans_fitness: float = meta(required=False, description="ga: eq 5-13 of the known (k-means) consequents")
    training_isolation: list[TrainingIsolation] = meta(
        required=False, description="the written diagnoser run on each faulty training run")
    groups: list[list[str]] = meta(required=False, description="training faults the plant's structure cannot "
                                                               "isolate, each group answered by one place")
    rule_base: "ExtractedRules" = meta(json=False)  # noqa: F821 (fddcli.diagnose.extract.ExtractedRules)
    isolation_warning: str | None = meta(json=False)  # None when the written diagnoser isolates every training fault
    ambiguous: tuple[tuple[str, ...], ...] = meta(json=False)  # trained faults no residual tells apart (structure)

    def notes(self) -> list[str]:
        """A line per group of trained faults the plant's structure cannot isolate from each other,
        naming the one place the diagnoser answers with for the group."""
        return [f"note: the training faults {' and '.join(repr(f) for f in g)} cannot be told apart: no residual "
                "of the plant is sensitive to one and not to the other (fdd structure isolability), so the "
                f"diagnoser names them as one answer, the place '{'_or_'.join(g)}' ({' or '.join(g)})"
                for g in self.ambiguous]


__all__ = ["CostPoint", "Diagnosis", "Extraction", "IsolatedFault", "PlaceSummary", "TrainingIsolation"]
