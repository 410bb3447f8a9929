"""Fault priority and degree: the result model shared by diagnosis and estimation.

A leaf module (stdlib only, no fddcli imports) so that ``fddcli.diagnose``
and ``fddcli.estimate`` both import it without an upward dependency and
``fddcli.report`` renders it.  Section 6.4 of the thesis: the diagnosers
"give priorities and degrees about faults" — the degree of a fault is its
place membership (FDES/FDEDS) or its estimated size (estimation); the
priority is the rank by degree.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Sequence


@dataclass(frozen=True)
class FaultAssessment:
    """One isolated (or assessed) fault.

    Attributes
    ----------
    name : str
        Fault (place) name.
    degree : float
        Final degree in [0, 1] (place membership or normalised fault size).
    percent : float
        ``degree`` as a percentage (the thesis reports "fault percentage").
    rank : int
        1-based priority; 1 is the most severe.
    first_time : float or None
        Time at which the fault first crossed its threshold (None: never).
    peak : float
        Largest degree over the run.
    method : str
        What produced it, e.g. ``"fdes"``, ``"fdeds"``, ``"inverse-model"``.
    """

    name: str
    degree: float
    percent: float
    rank: int
    first_time: float | None
    peak: float
    method: str

    def as_dict(self) -> dict:
        """A JSON-safe mapping (no NaN: non-finite numbers become None)."""
        return {k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in asdict(self).items()}


def rank_faults(names: Sequence[str], degrees: Sequence[float], peaks: Sequence[float],
                first_times: Sequence[float | None], method: str,
                keep: Sequence[bool] | None = None) -> list[FaultAssessment]:
    """Rank faults by priority: highest final degree first, then peak, then earliest time.

    Parameters
    ----------
    names, degrees, peaks, first_times : sequences of equal length
        Per-fault name, final degree, peak degree and first threshold-crossing time.
    method : str
        Recorded in each assessment.
    keep : sequence of bool, optional
        Only faults with ``keep[i]`` true are returned (e.g. those above threshold).

    Returns
    -------
    list of FaultAssessment
        Sorted by rank (1 first).
    """
    n = len(names)
    sel = [i for i in range(n) if keep is None or keep[i]]
    inf = float("inf")
    sel.sort(key=lambda i: (-float(degrees[i]), -float(peaks[i]),
                            inf if first_times[i] is None else float(first_times[i]), names[i]))
    return [FaultAssessment(name=names[i], degree=float(degrees[i]), percent=100.0 * float(degrees[i]),
                            rank=r + 1, first_time=None if first_times[i] is None else float(first_times[i]),
                            peak=float(peaks[i]), method=method)
            for r, i in enumerate(sel)]


__all__ = ["FaultAssessment", "rank_faults"]
