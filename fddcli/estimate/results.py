"""The results of fault estimation: what :func:`~fddcli.estimate.identify.identify` and
:func:`~fddcli.estimate.invert.invert` return, ``to_dict()`` being ``fdd identify --json`` /
``fdd invert --json``.

Frozen result models (:mod:`fddcli.result`): the JSON fields, in order, are the document's keys;
the arrays the command line writes as CSV (estimates per segment or row) ride along as
``meta(json=False)`` fields. Standard library only at import (numpy inside the two properties),
so ``fddcli.api.results`` re-exports these without loading numpy.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from ..result import Result, meta, result

if TYPE_CHECKING:  # the non-JSON fields' types (their hints are never evaluated at run time)
    import numpy as np

    from ..data import Table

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


def ranked(plant, names, estimates, scale, first_time: float | None, method: str, intervals,
           **per_fault) -> list[EstimatedFault]:
    """The faults ``names`` ranked by degree, estimate (q,) / scale (q,) (:func:`fddcli.priority.rank_faults`),
    each with its interval (q, 2) in its unit and the optional keys ``per_fault`` (each a list like
    ``names``): the one builder of both estimators' faults."""
    from ..plants.faults import fault_column
    from ..priority import rank_faults

    degrees = estimates / scale
    idx = {n: j for j, n in enumerate(names)}
    return [EstimatedFault(name=a.name, column=fault_column(a.name), estimate=float(estimates[j]),
                           unit=plant.faults[a.name].unit, percent=a.percent, degree=a.degree, rank=a.rank,
                           interval=[float(v) for v in intervals[j]], **{k: v[j] for k, v in per_fault.items()})
            for a in rank_faults(list(names), degrees, degrees, [first_time] * len(names), method)
            for j in (idx[a.name],)]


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
class NoiseLevel(Result):
    """The noise level of each fitted signal over the fault-free baseline.

    ``sigma`` is the RMS of the fault-free simulation's residual over the baseline, floored at
    ``floor`` (r,), the solver's tolerance, below which a difference is integration error, not
    noise; ``ar`` the Yule–Walker AR coefficients of that residual (the noise model the whiteness
    test prewhitens with). :attr:`levels` and :attr:`coefficients` are the same as arrays.
    """

    baseline: list[float]
    samples: int = meta(minimum=0)
    sigma: dict[str, float] = meta(description="RMS of the fault-free residual, floored at the solver tolerance")
    ar_order: int = meta(minimum=1)
    ar: dict[str, list[float]] = meta(description="AR coefficients of the baseline residual")
    floor: np.ndarray = meta(json=False)

    @property
    def levels(self):
        """``sigma`` as an array (r,), in signal order."""
        import numpy as np

        return np.array(list(self.sigma.values()), dtype=float)

    @property
    def coefficients(self):
        """``ar`` as an array (r, ar_order), in signal order."""
        import numpy as np

        return np.array(list(self.ar.values()), dtype=float).reshape(len(self.ar), self.ar_order)


@result
class Adequacy(Result):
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
    ratio_of: str = meta(json=False)

    def explain(self) -> str:
        """The numbers behind an inadequate verdict, for the CLI's warning."""
        parts = []
        if self.cost_ratio is not None:
            parts.append(f"{self.ratio_of} = {self.cost_ratio:.3g} (limit {self.cost_ratio_limit:g})")
        if self.p_value is not None:
            parts.append(f"Ljung–Box Q = {self.ljung_box:.4g} over {self.lags} lags, p = {self.p_value:.3g} "
                         f"(whiteness rejected below {self.alpha:g})")
        return "; ".join(parts)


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
    """One start of the optimiser.

    Beyond the document: scipy's ``status`` and ``message``, and the window's ``initial`` state the
    start ended at (an array, when the initial state is estimated).
    """

    start: list[float]
    estimate: list[float]
    cost: float
    converged: bool
    evaluations: int = meta(minimum=0)
    status: int = meta(json=False)
    message: str = meta(json=False)
    initial: np.ndarray | None = meta(json=False)


@result
class Identification(Result):
    """System-identification fault estimation (eqs 2-17, 2-18) with priority and degree.

    Python attributes beyond the document: ``names`` (q,) the estimated faults in column order;
    ``values`` (q, K) the best start's estimates per segment; ``interval`` (q, K, 2) their 95 %
    intervals and ``spread`` (q, K, 2) the min/max over the converged starts (arrays); the
    optimiser's ``message`` (or why a healthy record has nothing to estimate); ``undetermined``, the
    faults the fitted signals do not depend on (their interval is their bounds).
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
    adequacy: Adequacy | None
    noise: NoiseLevel | None
    uncertainty: Uncertainty
    onset: Onset | None
    initial_state: dict[str, float] | None = meta(description="the window's estimated initial state")
    fault_found: bool = meta(description="false: the trigger never fired, there is no fault to estimate "
                                         "(a healthy record; 'faults' is empty)")
    collinear: list[Collinear] = meta(description="pairs of faults the data hardly tell apart")
    names: tuple[str, ...] = meta(json=False)
    values: np.ndarray = meta(json=False)
    interval: np.ndarray = meta(json=False)
    spread: np.ndarray = meta(json=False)
    message: str = meta(json=False)
    undetermined: tuple[str, ...] = meta(json=False)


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

    Python attributes beyond the document: ``names`` (q,) the candidate leaks in column order;
    ``values`` (rows, q) the leaks per row and ``interval`` (q, 2) their min/max over the rows;
    ``rows_converged`` (rows,) bool; Newton's ``message`` for a row that did not converge; the
    measurement ``table``.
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
    adequacy: Adequacy | None
    names: tuple[str, ...] = meta(json=False)
    values: np.ndarray = meta(json=False)
    interval: np.ndarray = meta(json=False)
    rows_converged: np.ndarray = meta(json=False)
    message: str = meta(json=False)
    table: Table = meta(json=False)
