"""The results of PCA monitoring: what :mod:`fddcli.detect.pca` and :mod:`fddcli.detect.stream` return,
``to_dict()`` being ``fdd pca show --json`` / ``fdd detect --json`` (frozen result models,
:mod:`fddcli.result`). Standard library only at import.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from ..result import Result, meta, result

if TYPE_CHECKING:  # the non-JSON fields' types (their hints are never evaluated at run time)
    import numpy as np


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
    row: np.ndarray = meta(json=False)  # the autoscaled data-matrix row the contributions are of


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
