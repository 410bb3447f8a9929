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

from ..errors import DataError
from ..priority import FaultAssessment, rank_faults
from .build import Diagnoser, RuleForm
from .cluster import sub_event_memberships, super_event_memberships
from .detector import gate, residual_alarms
from .engine import run_rule_program, run_transition_matrices
from .events import fuzzify, product_alphabet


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


def source_values(diag: Diagnoser, table) -> np.ndarray:
    """Normalised source values (T, S) from a table; exit 4 naming every missing column."""
    from .binding import read_sources

    owner = f"the {'rule base' if diag.origin == 'rules' else 'diagnoser'} '{diag.name}'"
    return read_sources(diag.source_names, diag.source_reads, table, owner, diag.missing_hint)


def event_memberships(diag: Diagnoser, r: np.ndarray) -> np.ndarray:
    """Product-alphabet event memberships (T, E) of the normalised sources (T, S) (Table 6.1)."""
    if not diag.event_names:
        return np.zeros((r.shape[0], 0))
    mus = fuzzify(r[:, list(diag.event_sources)], [diag.labels[i] for i in diag.event_sources])
    return product_alphabet(mus, diag.tnorm)


def too_short(diag: Diagnoser, rows: int, file: str) -> DataError:
    """The error for data of ``rows`` rows, shorter than a super event's span (6.3.2.2)."""
    se = diag.super_events
    n = se.sequences.shape[1]
    what = f"the super events of '{diag.name}' are sequences of {n} sub-events"
    if se.spacing != 1:
        what += f" {se.spacing} samples apart ({se.span} rows)"
    return DataError(f"{what}, but the data has only {rows} row{'s' if rows != 1 else ''}", file, rows + 1)


def signals(diag: Diagnoser, r: np.ndarray, file: str = "") -> np.ndarray:
    """Data signals (T, S + E + Z) from the normalised sources (T, S)."""
    blocks = [r, event_memberships(diag, r)]
    se = diag.super_events
    if se is not None:
        if r.shape[0] < se.span:
            raise too_short(diag, r.shape[0], file)
        sub = sub_event_memberships(r[:, se.sources], se.centres, se.sub_cut)
        blocks.append(super_event_memberships(sub, se.sequences, se.cut, spacing=se.spacing))
    return np.concatenate(blocks, axis=1)


def sample_times(diag: Diagnoser, time: np.ndarray | None, n: int, file: str) -> tuple[np.ndarray, np.ndarray]:
    """Time stamps (T,) and the step before each sample (T,)."""
    if time is None:
        h = diag.sample_time or 1.0
        t = np.arange(n) * h
        return t, np.full(n, h)
    d = np.diff(time)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        raise DataError(f"column '{diag.time_column}' must increase, but row {bad[0] + 3} is not after the "
                        "row before it", file, int(bad[0]) + 3)
    h = diag.sample_time or (float(d[0]) if d.size else 1.0)
    return time, np.concatenate([[h], d]) if diag.sample_time is None else np.full(n, h)


def run(diag: Diagnoser, table, kind: str = "fdes", form: str | None = None) -> Result:
    """Run diagnoser ``diag`` of ``kind`` over a residual :class:`~fddcli.data.Table`.

    Returns
    -------
    Result
    """
    form_name, f = diag.form(kind, form)
    r = source_values(diag, table)
    time = table.column(diag.time_column) if diag.time_column in table.columns else None
    t, dt = sample_times(diag, time, r.shape[0], table.file)
    data = signals(diag, r, table.file)
    if diag.detector is not None:
        d = diag.detector
        g = gate(residual_alarms(r[:, d["index"]], d["threshold"], d["persistence"], d["hysteresis"]),
                 d["combine"], d["latch"])
    else:
        g = np.ones(r.shape[0], bool)
    S, E = len(diag.source_names), len(diag.event_names)
    if diag.super_events is not None:
        # no super event matched: no event occurred, the places hold (6.3.2.2)
        g = g & (data[:, S + E:].sum(axis=1) > 0)
    if isinstance(f, RuleForm):
        q = run_rule_program(f.program, data, g, dt, diag.q0, f.dynamic, f.gain)
    else:
        q = run_transition_matrices(data[:, S:S + E], g, diag.q0, f.matrices, f.composition)
    return summarise(diag, kind, form_name, t, q, g)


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


__all__ = ["Result", "run", "signals", "source_values", "summarise"]
