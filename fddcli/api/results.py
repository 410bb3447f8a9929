"""The typed results of fdd's library functions; ``to_dict()`` is what the command prints with ``--json``.

Each model is frozen; its JSON fields, in order, are the document's keys
(:mod:`fddcli.result`), and :data:`SCHEMAS` maps a command, as typed after
``fdd``, to the JSON Schema generated from its model(s). Arrays over time and
loaded objects ride along as non-JSON fields (``meta(json=False)``). A result an algorithm returns
is defined beside it (``fddcli.estimate.results``, ``fddcli.des.results``, ``fddcli.diagnose.results``,
``fddcli.structure.results``)
and re-exported here.
"""
from __future__ import annotations

from typing import Any, Literal

from ..des.results import (  # noqa: F401  (re-exported)
    Abstraction, AlphaBeta, AlphaBetaRow, CoWitness, ComponentVerdict, DelayWitness, GammaDelta, GammaDeltaRow,
    Lasso, ModularVerdict, Observability, SampledTable, SelfLoop, SiteGammaDelta, SiteLasso, SiteTrace,
    SiteVerdict, TransitionEntry, Verdict, Witness,
)
from ..diagnose.results import (  # noqa: F401  (re-exported)
    CostPoint, Diagnosis, Extraction, IsolatedFault, PlaceSummary, TrainingIsolation,
)
from ..detect.results import Contribution, Detection, FirstAlarm, MonitorSummary, VarianceRow  # noqa: F401
from ..estimate.results import (  # noqa: F401  (re-exported: each result is defined beside its algorithm)
    Adequacy, Collinear, EstimatedFault, Identification, Inversion, NoiseLevel, Onset, Root, Start, Trigger,
    Uncertainty,
)
from ..result import Result, json_schema, meta, result, unit
from ..structure import results as _st

# --- fdd rules check -----------------------------------------------------------------------------------

@result
class IssueDoc(Result):
    """A spec issue as ``Issue.as_dict`` writes it."""

    code: str = meta(pattern="^E[0-9]{3}$")
    message: str
    severity: Literal["error", "warning"]
    file: str = meta(required=False)
    line: int = meta(required=False, minimum=1)
    col: int = meta(required=False, minimum=1)

    @classmethod
    def of(cls, issue) -> "IssueDoc":
        return cls(**issue.as_dict())


@result
class RuleSetSummary(Result):
    """One rule set of a fuzzy spec."""

    name: str
    inputs: list[str]
    outputs: list[str]
    rules: int = meta(minimum=0)


@result
class RuleFileReport(Result):
    """One checked rule file."""

    path: str = meta(description="the file as given on the command line")
    valid: bool
    issues: list[IssueDoc]
    inputs: list[str] = meta(description="input-variable names")
    outputs: list[str] = meta(description="output-variable names")
    rules: int = meta(minimum=0, description="number of rules in all its rule sets")
    systems: list[RuleSetSummary] = meta(description="the rule sets of the file")
    error: Any = meta(json=False)  # the SpecError of an invalid file (None when valid)


@result
class RulesCheck(Result):
    """One entry per spec file checked, in command-line order."""

    version: Literal[1] = 1
    files: list[RuleFileReport]

    @property
    def valid(self) -> bool:
        return all(f.valid for f in self.files)


# --- fdd eval ------------------------------------------------------------------------------------------

@result
class OutputRange(Result):
    """Range of one output variable."""

    min: float
    mean: float
    max: float


@result
class Evaluation(Result):
    """Range of every output variable over the evaluated rows.

    Python attributes beyond the document: ``X`` (n, inputs) and ``Y`` (n, outputs).
    """

    version: Literal[1] = 1
    rules: str
    kind: str
    samples: int = meta(minimum=0)
    inputs: list[str]
    outputs: dict[str, OutputRange]
    no_rule_fired: int = meta(minimum=0)
    X: Any = meta(json=False)  # None when streamed
    Y: Any = meta(json=False)
    output_names: tuple = meta(json=False)
    n_rules: int = meta(json=False)
    semantics: Literal["matlab", "fuzzylite"] = meta(json=False)


# --- fdd reproduce --------------------------------------------------------------------------------------

@result
class ReproductionItem(Result):
    """One compared number or statement of a thesis experiment."""

    name: str
    thesis: float | str = meta(description="the thesis' value")
    fdd: float | str | None = meta(description="fdd's value; null when not run")
    verdict: Literal["reproduced", "within-tolerance", "differs", "not-run"]


@result
class ReproductionExperiment(Result):
    """One experiment: its verdict line and compared items."""

    name: str
    title: str
    status: Literal["reproduced", "differs", "not-run"]
    line: str = meta(description="the one-line verdict of docs/reproduction.md")
    items: list[ReproductionItem]


@result
class Reproduction(Result):
    """Every thesis experiment rerun, with its compared items and a verdict for each."""

    version: Literal[1] = 1
    experiments: list[ReproductionExperiment]
    items: dict[str, int] = meta(description="how many items have each verdict")


# --- fdd plant check ----------------------------------------------------------------------------------

@result
class PlantReport(Result):
    """A plant's states, inputs, outputs, parameters, faults, scenarios, equilibrium and ranks.

    The network keys (nodes, fault_model, pipes) appear for network plants only,
    the equilibrium, linearisation and ranks for ODE plants only.
    """

    name: str
    type: str
    description: str
    source: str
    parameters: list[dict]
    faults: list[dict]
    scenarios: list[str]
    nodes: list[str] = meta(required=False)
    fault_model: dict[str, int] = meta(required=False)
    pipes: list[dict] = meta(required=False)
    states: list[dict]
    inputs: list[dict]
    outputs: list[dict]
    equilibrium: dict[str, float] | None = meta(required=False)
    linearization: dict = meta(required=False)
    eigenvalues: list[dict[str, float]] = meta(required=False)
    controllability_rank: int | None = meta(required=False)
    observability_rank: int | None = meta(required=False)
    order: int = meta(required=False)


#: command (as typed after fdd) -> the models of its --json document (several: exactly one matches)
MODELS: dict[str, tuple[type, ...]] = {
    "rules check": (RulesCheck,),
    "detect": (Detection,),
    "pca show": (MonitorSummary,),
    "diagnose": (Diagnosis, _st.ConsistencyDiagnosis),
    "residuals": (_st.StructuralResiduals,),
    "eval": (Evaluation,),
    "des abstract": (Abstraction,),
    "observability": (Observability, AlphaBeta),
    "diagnosability": (Verdict, GammaDelta, ModularVerdict),
    "plant check": (PlantReport,),
    "structure show": (_st.StructureReport,),
    "structure isolability": (_st.IsolabilityReport,),
    "structure mso": (_st.SetsReport,),
    "structure sensors": (_st.SensorReport,),
    "structure resgen": (_st.ResgenReport,),
    "reproduce": (Reproduction,),
    "identify": (Identification,),
    "invert": (Inversion,),
    "extract kmeans": (Extraction,),
    "extract ga": (Extraction,),
}

_ONE_OF = {
    "diagnose": "A diagnoser's isolated faults and places, or without --rules the faults consistent with the "
                "alarmed structural residuals (their fault signature matrix).",
    "observability": "Either the FO summary of a state CSV (eq 4-31) or, with --model, the sampled alpha-beta "
                     "table (Definition 4.7).",
    "diagnosability": "A crisp model's verifier verdict (with a witness), a fuzzy model's sampled gamma-delta "
                      "table (Definition 5.5), or with --component the modular verdict per component. The exit "
                      "code is 0 for every verdict.",
}


#: area modules whose result models live beside their algorithm and join :data:`MODELS` when imported
REGISTERING = ("fddcli.api.tune",)


def models() -> dict[str, tuple[type, ...]]:
    """:data:`MODELS` with every registering area imported (the API loads its areas lazily)."""
    import importlib

    for name in REGISTERING:
        importlib.import_module(name)
    return MODELS


def schema(command: str) -> dict:
    """The JSON Schema of ``fdd COMMAND --json``, generated from its result model(s)."""
    return json_schema(*models()[command], title=f"fdd {command} --json", description=_ONE_OF.get(command))


def schemas() -> dict[str, dict]:
    """Every command with --json output -> its generated JSON Schema."""
    return {name: schema(name) for name in models()}


def __getattr__(name: str):
    # SCHEMAS is generated on first use (fdd --help never builds it)
    if name == "SCHEMAS":
        return schemas()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
