"""Run a built diagnoser over a residual table: events, detector, places, alarms, summary.

The overall procedure of section 6.2.1: obtain residuals, label them as
fuzzy events, apply the events to the FDES or FDEDS diagnoser, obtain the
failure degrees and compare them with per-place thresholds ("they are not
necessarily the same").  Exceeding places are the isolated faults, ranked by
degree (the priority of section 6.4) with :func:`fddcli.priority.rank_faults`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..priority import FaultAssessment, rank_faults
from .build import Diagnoser
from .stream import DiagnoserStream


@dataclass(frozen=True, eq=False)
class Result:
    """The outcome of one diagnoser run (arrays over time on the first axis)."""

    kind: str
    form: str
    time: np.ndarray  # (T,)
    places: np.ndarray  # (T, P)
    alarms: np.ndarray  # (T, P) bool (False where a place has no threshold)
    gate: np.ndarray  # (T,) bool
    faults: list[FaultAssessment]
    place_names: tuple[str, ...]
    thresholds: np.ndarray

    @property
    def fault_found(self) -> bool:
        return bool(self.faults)


def run(diag: Diagnoser, table, kind: str = "fdes", form: str | None = None) -> Result:
    """Run diagnoser ``diag`` of ``kind`` over a residual :class:`~fddcli.data.Table`: the stream
    (:class:`fddcli.diagnose.stream.DiagnoserStream`) fed the table as one block.

    Returns
    -------
    Result
    """
    stream = DiagnoserStream(diag, kind, form)
    done = stream.push(table)
    rest = stream.close()  # a one-row table waits for close (its step needs a second row)
    t, q, _ = done if rest is None else rest
    return summarise(diag, kind, stream.form_name, t, q, stream.gate)


def summarise(diag: Diagnoser, kind: str, form: str, t: np.ndarray, q: np.ndarray, g: np.ndarray) -> Result:
    """Per-place alarms and the ranked faults of a run.

    A place is an isolated fault when it crossed its threshold and its degree did not fall back
    below half of it by the end of the run: a place back at (nearly) 0 — a passing match of the
    rules, which then say there is no such fault — is not, though its alarms and its peak still
    show the crossing. A place whose degree alternates about its threshold (the motor's bearing
    base, 0.76 / 0.5 against 0.55) stays isolated.
    """
    thr = diag.thresholds
    has = ~np.isnan(thr)
    alarms = np.zeros(q.shape, bool)
    alarms[:, has] = q[:, has] >= thr[has]
    hit = alarms.any(axis=0)
    first = [float(t[np.argmax(alarms[:, p])]) if hit[p] else None for p in range(q.shape[1])]
    held = q[-1] >= 0.5 * np.where(has, thr, 0.0) if q.shape[0] else hit
    faults = rank_faults(list(diag.place_names), q[-1], q.max(axis=0), first, kind, keep=list(hit & held))
    return Result(kind, form, t, q, alarms, g, faults, diag.place_names, thr)


__all__ = ["Result", "run", "summarise"]
