"""The results of the structural analysis: ``fdd structure``, structural residuals and diagnosis by consistency.

What :mod:`fddcli.api.structure` returns, ``to_dict()`` being the ``--json`` document of ``fdd structure
show|isolability|mso|sensors|resgen``, ``fdd residuals --method structural`` and ``fdd diagnose`` by
consistency (frozen result models, :mod:`fddcli.result`). Isolability convention: ``isolable[i][j]`` is
true when fault i is isolable from fault j (:mod:`.isolability`). Standard library only.
"""
from __future__ import annotations

from typing import Literal

from ..result import Result, meta, result

Causality = Literal["mixed", "int", "der"]


@result
class EquationDoc(Result):
    """One equation of the structural model and the variables in it."""

    name: str = meta(description="stable name: dyn:<state>, out:<output>, diff:<state>, def:<definition>, "
                                 "act:<input>, fault:<fault>, supply:/pipe:/node:<name> (networks), sensor:<unknown>")
    unknowns: list[str]
    known: list[str]
    faults: list[str]
    derivative: str | None = meta(description="in a differential constraint, the unknown computed by "
                                              "differentiating (its derivative edge); else null")
    integral: str | None = meta(description="in a differential constraint, the unknown computed by "
                                            "integrating (its integral edge); else null")


@result
class BlockDoc(Result):
    """A part of the Dulmage-Mendelsohn decomposition: its equations and unknowns."""

    equations: list[str]
    unknowns: list[str]


@result
class DMDoc(Result):
    """The Dulmage-Mendelsohn decomposition: under-, just- (Hall blocks) and over-determined parts."""

    under: BlockDoc
    blocks: list[BlockDoc] = meta(description="Hall blocks of the just-determined part in computation order")
    over: BlockDoc
    redundancy: int = meta(minimum=0, description="structural redundancy of the over-determined part")


@result
class StructureReport(Result):
    """A plant's structural model and its Dulmage-Mendelsohn decomposition (``fdd structure show``)."""

    plant: str
    equations: list[EquationDoc]
    unknowns: list[str]
    known: list[str]
    faults: list[str]
    dm: DMDoc


@result
class RequirementDoc(Result):
    """One required detectability or isolability and whether the plant keeps it."""

    requirement: str = meta(description="'f detectable' or 'fi isolable from fj'")
    met: bool


@result
class IsolabilityReport(Result):
    """Detectability, single-fault isolability and ambiguity groups under one causality."""

    plant: str
    causality: Causality
    faults: list[str]
    detectable: list[str]
    undetectable: list[str]
    isolable: list[list[bool]] = meta(description="[i][j] true iff fault i is isolable from fault j "
                                                  "(faults in the order of 'faults'; the diagonal is false)")
    ambiguity_groups: list[list[str]] = meta(description="detectable faults no residual can tell apart "
                                                         "(neither is isolable from the other), one list per group")
    requirements: list[RequirementDoc] = meta(required=False)


@result
class SetDoc(Result):
    """One MSO set or MTES: a residual's equations and the faults it is sensitive to."""

    name: str
    equations: list[str]
    faults: list[str]
    redundancy: int = meta(minimum=1)


@result
class SetsReport(Result):
    """MSO sets or MTES, their fault signature matrix, the isolability they give and a test selection."""

    plant: str
    kind: Literal["mso", "mtes"]
    bound: int = meta(minimum=1, description="the search stops with exit 3 past this many sets")
    faults: list[str]
    sets: list[SetDoc]
    fsm: list[list[bool]] = meta(description="fault signature matrix: [k][f] true iff fault f enters set k")
    isolable: list[list[bool]] = meta(description="isolability with one residual per set: [i][j] true iff some "
                                                  "set has fault i and not fault j")
    selected: list[list[str]] = meta(required=False,
                                     description="all minimal selections of sets that keep that isolability "
                                                 "and detectability, smallest first")


@result
class SensorReport(Result):
    """All minimal sets of new sensors for detectability or isolability (``fdd structure sensors``)."""

    plant: str
    goal: Literal["detectability", "isolability"]
    candidates: list[str]
    faulty: bool = meta(description="whether the new sensors can fail (each gets its own fault)")
    sets: list[list[str]] = meta(description="every minimal sensor set, smallest first; an unknown named twice "
                                             "is measured twice; empty when no new sensor helps or none is needed")
    detectable: list[str] = meta(description="faults detectable with the first set (with none when there is no set)")


@result
class StepDoc(Result):
    """One step of a sequential residual generator: a Hall block solved for its unknowns."""

    how: Literal["integrate", "differentiate", "solve"] = meta(
        description="integrate: a state from its derivative; differentiate: a derivative from its state; "
                    "solve: the block's equations for its unknowns")
    unknowns: list[str]
    equations: list[str]


@result
class GeneratorDoc(Result):
    """A sequential residual generator for one MSO set."""

    mso: str
    faults: list[str]
    residual: str | None = meta(description="the equation evaluated as the residual; null when no computation "
                                            "order exists under the causality")
    steps: list[StepDoc]


@result
class ResgenReport(Result):
    """Sequential residual generators for MSO sets (``fdd structure resgen``)."""

    plant: str
    causality: Causality
    generators: list[GeneratorDoc]


@result
class StructuralResidualDoc(Result):
    """One structural residual: the MSO set it comes from, its residual equation and its fault signature."""

    name: str = meta(description="the residual's column, r.<MSO name> ('fdd structure mso' numbering)")
    mso: str
    equation: str = meta(description="the equation evaluated as the residual")
    faults: list[str] = meta(description="the faults the residual is structurally sensitive to (its FSM row)")
    scale: float = meta(description="the residual is divided by this (its output's nominal; 1 without one)")
    threshold: float = meta(description="default alarm level of |r| normalised (of r/scale), calibrated on the "
                                        "plant's healthy nominal scenario: twice the noise-free run's peak plus "
                                        "6 x the RMS its declared noise adds, at least 100 x the solver's rtol")
    peak: float | None = meta(description="largest |r| written (normalised unless --raw); null without samples")


@result
class StructuralResiduals(Result):
    """Residuals of MSO-set generators (``fdd residuals --method structural``) and their fault signature matrix."""

    version: Literal[1] = 1
    plant: str
    method: Literal["structural"] = "structural"
    causality: Literal["int"] = meta(default="int", description="integral causality: states are integrated")
    samples: int = meta(minimum=0)
    normalised: bool
    faults: list[str]
    residuals: list[StructuralResidualDoc]
    fsm: list[list[bool]] = meta(description="fault signature matrix: [k][f] true iff residual k is sensitive "
                                             "to fault f")


@result
class ConsistencyResidualDoc(Result):
    """One structured residual in a diagnosis by consistency: its threshold and when it first alarmed."""

    name: str
    threshold: float
    faults: list[str] = meta(description="its fault signature (the faults it is sensitive to)")
    first_alarm: float | None = meta(description="time of its first alarm; null when it never alarmed")


@result
class ConsistencyDiagnosis(Result):
    """Fault isolation by consistency with structured residuals (``fdd diagnose`` with fault signatures)."""

    version: Literal[1] = 1
    method: Literal["consistency"] = "consistency"
    rule: Literal["consistent", "exact"] = meta(
        description="consistent: a fault explains every alarmed residual (its signature holds each one); exact: "
                    "the alarmed residuals are exactly its signature")
    samples: int = meta(minimum=0)
    residuals: list[ConsistencyResidualDoc]
    alarmed: list[str] = meta(description="the residuals that alarmed during the run, in the signatures' order")
    faults: list[str] = meta(description="the faults consistent with the alarmed residuals at the end of the run; "
                                         "empty when none alarmed")
    consistent_since: list[float] = meta(description="for each of 'faults', the time from which it has been "
                                                     "consistent without interruption")

    @property
    def fault_found(self) -> bool:
        return bool(self.alarmed)
