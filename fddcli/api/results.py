"""The typed results of fdd's library functions; ``to_dict()`` is what the command prints with ``--json``.

Each model is frozen; its JSON fields, in order, are the document's keys
(:mod:`fddcli.api.model`), and :data:`SCHEMAS` maps a command, as typed after
``fdd``, to the JSON Schema generated from its model(s). Arrays over time and
loaded objects ride along as non-JSON fields (``meta(json=False)``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from . import structure as _st  # the structural-analysis results live beside their functions
from .model import Result, json_schema, meta

#: the frozen, keyword-only dataclass every result model is
result = dataclass(frozen=True, kw_only=True, eq=False)

Composition = Literal["max-min", "max-product"]


def unit(**kw):
    """A field holding a degree or level in [0, 1]."""
    return meta(minimum=0, maximum=1, **kw)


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
    error: Any = meta(json=False, default=None)  # the SpecError of an invalid file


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
    X: Any = meta(json=False, default=None)
    Y: Any = meta(json=False, default=None)
    output_names: tuple = meta(json=False, default=())
    n_rules: int = meta(json=False, default=0)
    semantics: str = meta(json=False, default="matlab")


# --- fdd pca show / fdd detect ---------------------------------------------------------------------------

@result
class VarianceRow(Result):
    """One principal component's line of the variance table."""

    pc: int = meta(minimum=1)
    eigenvalue: float
    variance: float
    cumulative: float


@result
class MonitorSummary(Result):
    """A PCA monitor's settings and variance table (as the thesis' Table 3.1)."""

    kind: Literal["pca-show"] = "pca-show"
    version: Literal[1] = 1
    monitor: str
    columns: list[str]
    lags: int = meta(minimum=1)
    samples: int = meta(minimum=1)
    components: int = meta(minimum=1)
    rank: int = meta(minimum=1)
    confidence: float = meta(minimum=0, maximum=1)
    t2_limit: float
    spe_limit: float
    spe_limit_method: Literal["jackson-mudholkar", "box"]
    table: list[VarianceRow]


@result
class Contribution(Result):
    """One variable's contribution to a statistic at the first alarm."""

    variable: str
    contribution: float
    rbc: float = meta(description="reconstruction-based contribution")


@result
class FirstAlarm(Result):
    """The first alarm and the variables that contribute most to it."""

    sample: int = meta(minimum=0)
    time: float | None
    t2: float
    spe: float
    contributions: dict[str, list[Contribution]] = meta(description="per statistic ('t2', 'spe'), by decreasing rbc")


@result
class Detection(Result):
    """Summary of a PCA monitoring run: alarm rate, limits and the first alarm with contributions."""

    kind: Literal["detect"] = "detect"
    version: Literal[1] = 1
    data: str
    monitor: str
    statistic: Literal["t2", "spe", "either", "both"]
    persist: int = meta(minimum=1)
    samples: int = meta(minimum=0)
    evaluated: int = meta(minimum=0)
    alarms: int = meta(minimum=0)
    alarm_rate: float = meta(minimum=0, maximum=1)
    t2_limit: float
    spe_limit: float
    first_alarm: FirstAlarm | None
    ignored: list[str] = meta(required=False, description="data columns the monitor does not know, not monitored")

    @property
    def alarm(self) -> bool:
        return self.first_alarm is not None


# --- fdd diagnose ---------------------------------------------------------------------------------------

@result
class IsolatedFault(Result):
    """One isolated fault, ranked by degree (section 6.4)."""

    name: str
    degree: float = unit()
    percent: float
    peak: float
    first_time: float | None
    rank: int = meta(minimum=1)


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

    ``run`` (not in the document) holds the arrays over time: ``time``,
    ``places``, ``alarms``, ``gate``.
    """

    version: Literal[1] = 1
    diagnoser: str
    kind: Literal["fdes", "fdeds"]
    form: Literal["rules", "transitions"]
    samples: int = meta(minimum=0)
    detected_at: float | None = meta(description="time the detector first opened")
    faults: list[IsolatedFault]
    places: list[PlaceSummary]
    run: Any = meta(json=False, default=None)

    @property
    def fault_found(self) -> bool:
        return bool(self.faults)


# --- fdd des abstract / observability / diagnosability --------------------------------------------------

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
    """The abstraction's transitions compared entry by entry with the thesis' Table 4.3."""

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
    loaded: Any = meta(json=False, default=None)  # (loaded spec, automaton, abstraction)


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
    fo: Any = meta(json=False, default=None)
    table: Any = meta(json=False, default=None)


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
    memory_bytes: int = meta(json=False, default=0)  # the largest search's bitsets and stack (stderr only)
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
    memory_bytes: int = meta(json=False, default=0)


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


# --- fdd identify / fdd invert ------------------------------------------------------------------------

@result
class EstimatedFault(Result):
    """One estimated fault, sorted by rank."""

    name: str = meta(description="fault name declared in the spec")
    column: str = meta(description="the fault's column in 'fdd simulate' output: fault.<name>")
    estimate: float = meta(description="estimated value in the fault's unit")
    unit: str
    percent: float = meta(description="estimate in % of the fault's nominal scale")
    degree: float = meta(description="estimate / nominal scale")
    rank: int = meta(minimum=1, description="priority, 1 = largest")
    interval: list[float] = meta(description="[lo, hi] in the fault's unit: 95 % by 'interval_method' (identify), "
                                             "min/max over the rows (invert)")
    spread: list[float] = meta(required=False, description="[lo, hi] over the converged starts (identify)")
    segments: list[float] = meta(required=False, description="estimate per piecewise-constant segment (identify)")
    interval_method: str = meta(required=False, description="how the interval was computed (identify): "
                                                            "newey-west or newey-west+input-noise")


@result
class Collinear(Result):
    """Two candidate faults whose estimates are nearly collinear (their sizes trade off in the fit)."""

    faults: list[str] = meta(description="the pair")
    correlation: float = meta(minimum=-1, maximum=1, description="correlation of their estimates")


@result
class Trigger(Result):
    """Where the noise-normalised trigger opened the estimation window."""

    threshold: float = meta(description="in noise levels of the fault-free baseline")
    time: float = meta(description="first sample of the run above the threshold: the window's start")
    detected: float = meta(description="the run's last sample")
    persistence: int = meta(minimum=1, description="samples running above the threshold")
    residual: float = meta(description="max over signals |residual| / noise level at 'time'")
    baseline: list[float] = meta(description="[t0, t1] of the fault-free baseline")


@result
class NoiseDoc(Result):
    """The noise level of each fitted signal over the fault-free baseline."""

    baseline: list[float]
    samples: int = meta(minimum=0)
    sigma: dict[str, float] = meta(description="RMS of the fault-free residual, floored at the solver tolerance")
    ar_order: int = meta(minimum=1)
    ar: dict[str, list[float]] = meta(description="AR coefficients of the baseline residual")


@result
class AdequacyDoc(Result):
    """Whether the fault model explains the data (fddcli.estimate.uncertainty.adequacy)."""

    adequate: bool
    cost_ratio: float | None = meta(description="identify: residual mean square / baseline noise variance; "
                                                "invert: cost at the roots / cost without leaks")
    cost_ratio_limit: float
    ljung_box: float | None = meta(description="Ljung-Box Q of the whitened residual (null: not tested)")
    lags: int = meta(minimum=0)
    p_value: float | None
    alpha: float
    exact: bool = meta(description="the residual is at the solver's tolerance (noise-free data)")


@result
class Uncertainty(Result):
    """How the intervals were computed."""

    method: str = meta(description="newey-west, or newey-west+input-noise (the inputs' noise propagated)")
    level: float
    lags: int = meta(minimum=0, description="Newey-West bandwidth")
    input_noise: dict[str, float] = meta(description="white-noise level of each measured input")
    inflation: dict[str, float] = meta(description="Newey-West / textbook standard deviation per fault")


@result
class Onset(Result):
    """The onset of an abrupt fault estimated with its size (--fit-onset)."""

    time: float
    interval: list[float] = meta(description="95 % profile-likelihood interval")
    method: Literal["profile-likelihood"]
    evaluated: int = meta(minimum=1, description="onsets fitted")
    at_window_start: bool


@result
class Start(Result):
    """One start of the optimiser."""

    start: list[float]
    estimate: list[float]
    cost: float
    converged: bool
    evaluations: int = meta(minimum=0)


@result
class Identification(Result):
    """System-identification fault estimation (eqs 2-17, 2-18) with priority and degree.

    ``result`` (not in the document) is :class:`fddcli.estimate.identify.Identification`.
    """

    version: Literal[1] = 1
    method: Literal["identification"] = "identification"
    plant: str
    fit: Literal["states", "outputs"]
    signals: list[str]
    window: list[float]
    trigger: Trigger | None
    segments: list[list[float]]
    converged: bool
    cost: float = meta(minimum=0)
    substeps: int = meta(minimum=1)
    starts: list[Start]
    faults: list[EstimatedFault]
    adequate: bool | None = meta(description="the fault model explains the data (null: not judged)")
    adequacy: AdequacyDoc | None
    noise: NoiseDoc | None
    uncertainty: Uncertainty
    onset: Onset | None
    initial_state: dict[str, float] | None = meta(description="the window's estimated initial state")
    fault_found: bool = meta(description="false: the trigger never fired, there is no fault to estimate "
                                         "(a healthy record; 'faults' is empty)")
    collinear: list[Collinear] = meta(description="pairs of faults the data hardly tell apart")
    result: Any = meta(json=False, default=None)


@result
class Root(Result):
    """One distinct root of a row that has several."""

    row: int = meta(minimum=1, description="data row, 1 = the first after the header")
    leaks: dict[str, float]
    cost: float = meta(minimum=0)
    chosen: bool = meta(description="the least-norm root, reported in faults")


@result
class Inversion(Result):
    """Inverse-model leak estimation of a network plant (eqs 2-19 ... 2-21, section 3.6).

    ``result`` (not in the document) is :class:`fddcli.estimate.invert.Inversion`.
    """

    version: Literal[1] = 1
    method: Literal["inverse-model"] = "inverse-model"
    plant: str
    rows: int = meta(minimum=1)
    unknowns: int = meta(minimum=0)
    equations: int = meta(minimum=0)
    rank: int = meta(minimum=0)
    solver: Literal["hybr", "lm"]
    measured: list[str]
    converged: bool
    cost: float = meta(minimum=0)
    starts: int = meta(minimum=1, description="Newton starting points per row")
    unique: bool = meta(description="false when converged starts reached different leaks (several roots)")
    rank_leak_free: int = meta(minimum=0, description="Jacobian rank at the leak-free start; below 'unknowns': "
                                                      "small leaks are not determined")
    suggested_measurement: str | None = meta(description="a column that would make the leaks unique (or null)")
    roots: list[Root] = meta(description="the distinct roots of every row that has several")
    faults: list[EstimatedFault]
    adequate: bool | None = meta(description="the candidate leaks explain the measurements")
    adequacy: AdequacyDoc | None
    result: Any = meta(json=False, default=None)
    table: Any = meta(json=False, default=None)  # the measurements


# --- fdd extract kmeans|ga ------------------------------------------------------------------------------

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
    """Summary of a rule extraction: counts, the k-means cost curve, the fitness and the files written."""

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
