"""Schema of ``kind: diagnoser`` specs: an FDES/FDEDS diagnoser of chapters 5 and 6.

A diagnoser declares its event sources (analytic residuals with nominal
values, heuristic observation columns), their labels and the product-alphabet
events (Table 6.1), the detector (threshold, persistence and hysteresis per
residual, section 6.2.1), its places with initial degrees and per-place alarm
thresholds (Table 6.4), and one section per diagnoser kind:

Super events (6.3.2.2) are sequences of sub-events (cluster centres over
the residuals) whose memberships feed extracted rule bases.

* ``fdes``: rule bases run recurrently (Table 6.2, Appendix B FDES sets),
  event tables ``IF event THEN degree`` and/or event transition matrices
  (section 6.2.4);
* ``fdeds``: rule bases and event tables whose outputs are place changes
  (Table 6.3, Appendix B FDEDS sets), integrated with the sample time.

Names are checked against each other later (``fddcli.diagnose.build``, codes
E8xx); this module only fixes the shape.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import SpecModel
from .fuzzy import InputSource, Place, Term


class Source(InputSource):
    """An event source: a residual column (or heuristic observation) and its labels.

    ``columns`` with ``combine`` builds one source from several columns, e.g.
    the stator-current residual as the RMS of the three phase residuals
    (the binding fields are those of :class:`~fddcli.spec.fuzzy.InputSource`,
    shared with a rule spec's ``sources``).
    """

    heuristic: bool = False
    labels: list[Term] = []


class Events(SpecModel):
    """The product alphabet over the labelled sources (Table 6.1)."""

    tnorm: Literal["product", "min"] = "product"
    sources: list[str] | None = None
    names: list[str] | None = None


class ResidualDetector(SpecModel):
    """Detection settings of one residual (section 6.2.1)."""

    threshold: float
    persistence: int = Field(1, ge=1)
    hysteresis: float = Field(0.0, ge=0.0)


class Detector(SpecModel):
    """The detector that starts the diagnoser."""

    combine: Literal["any", "all"] = "any"
    latch: bool = True
    residuals: dict[str, ResidualDetector] = Field(min_length=1)


class RuleBase(SpecModel):
    """A rule base from a ``kind: fuzzy`` spec, wired to sources, events and places.

    ``inputs`` maps an input variable to a source, event or place name and
    ``outputs`` an output variable to a place; unmapped variables connect to
    the name they carry.  ``reverse_labels`` names variables whose rule-table
    label indices are read in the reverse order (label k of n as label
    n + 1 - k): the second reading of Appendix B's zero-fault place columns,
    whose printed labels make tables 3 and 4 pair only equal place labels
    while the FDES outputs are complementary (docs/motor_rules.md).
    """

    file: str
    system: str
    inputs: dict[str, str] = {}
    outputs: dict[str, str] = {}
    reverse_labels: list[str] = []


class EventTable(SpecModel):
    """``IF event THEN place is term`` rules (Tables 6.2, 6.3), one output place.

    ``when`` lists places the rules hold in: ``IF event AND (q_a OR q_b ...)
    THEN place is term`` (section 6.2.3: Tables 6.2 and 6.3 are the rules
    "if the diagnosers are in state 1 or 2 or 3"); empty, the rules hold in
    every state.
    """

    place: str
    when: list[str] = []
    range: tuple[float, float] = (0.0, 1.0)
    terms: list[Term] = Field(min_length=1)
    rules: dict[str, str] = Field(min_length=1)
    resolution: int = Field(101, ge=2, le=1_000_001)


class Transitions(SpecModel):
    """Event transition matrices ``F_e[i][j]`` over the places (section 6.2.4)."""

    composition: Literal["max-min", "max-product"] = "max-min"
    events: dict[str, list[list[float]]] = Field(min_length=1)


class SuperEvents(SpecModel):
    """The super-event generator of section 6.3.2.2 (written by ``fdd extract``).

    ``centres`` are the sub-events (k-means centres over the normalised
    ``sources``, one coordinate per source); each entry of ``events`` is a
    super event: the 1-based sub-events of its sequence, oldest first, all of
    length ``sequence``, whose consecutive sub-events lie ``spacing`` samples
    apart (the sub-event period; 1: adjacent samples).  ``sub_cut`` and
    ``cut`` are the relative levels below which sub-event and super-event
    memberships are set to zero.
    """

    sources: list[str] | None = None
    sequence: int = Field(ge=1)
    spacing: int = Field(1, ge=1)
    sub_cut: float = Field(0.05, ge=0.0, lt=1.0)
    cut: float = Field(0.01, ge=0.0, lt=1.0)
    centres: list[list[float]] = Field(min_length=1)
    events: dict[str, list[int]] = Field(min_length=1)


class FdesSection(SpecModel):
    """The FDES diagnoser: rule form (rule bases, event tables) and/or transition form."""

    rules: list[RuleBase] = []
    tables: list[EventTable] = []
    transitions: Transitions | None = None


class FdedsSection(SpecModel):
    """The FDEDS diagnoser: rules give place changes, ``q += gain * dq * dt``."""

    rules: list[RuleBase] = []
    tables: list[EventTable] = []
    gain: float | dict[str, float] = 1.0


class DiagnoserSpec(SpecModel):
    """A ``kind: diagnoser`` spec."""

    fdd: Literal[1]
    kind: Literal["diagnoser"]
    name: str | None = None
    description: str | None = None
    source: str | None = None
    time: str = "time"
    sample_time: float | None = Field(None, gt=0.0)
    sources: list[Source] = Field(min_length=1)
    events: Events | None = None
    detector: Detector | None = None
    super_events: SuperEvents | None = None
    places: list[Place] = Field(min_length=1)
    fdes: FdesSection | None = None
    fdeds: FdedsSection | None = None
    notes: str | None = None


__all__ = ["DiagnoserSpec", "Detector", "EventTable", "Events", "FdedsSection", "FdesSection", "Place",
           "ResidualDetector", "RuleBase", "Source", "SuperEvents", "Transitions"]
