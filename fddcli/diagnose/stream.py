"""A diagnoser run chunk by chunk (on-line diagnosis, section 6.2.1) with bounded memory.

The one implementation of a diagnoser run: :func:`run` is this stream fed one block, and
:func:`diagnose_stream` the stream fed a file's chunks. Every stage is carried across chunk
boundaries, so any chunk size gives exactly the single-pass result (``tests/test_data_stream.py`` compares 1, 7 and all rows per chunk):

* the sample step: the last time stamp (and the first step, which needs the second row: the
  first chunk is held back until a second row has arrived);
* super events: the last ``(N - 1) h`` sub-event memberships (a super event is a sequence of
  ``N`` sub-events ``h`` samples apart, 6.3.2.2);
* the detector: each residual's alarm state and run length (persistence, hysteresis) and
  the latch;
* the places: the last state, which the next sample starts from (eqs 4-8, 4-9);
* the summary: final and peak places, the first alarm per place, the first detection.
"""
from __future__ import annotations

import numpy as np

from ..errors import DataError
from ..priority import rank_faults
from .build import Diagnoser, RuleForm
from .gate import DiagnoseOptions
from .results import Diagnosis, IsolatedFault, PlaceSummary
from .cluster import sub_event_memberships, super_event_memberships
from .detector import residual_alarms
from .engine import run_rule_program, run_transition_matrices
from .events import fuzzify, product_alphabet


class DiagnoserStream:
    """Push residual tables chunk by chunk; each call returns the rows it completed.

    ``push(table)`` returns ``(t, places, alarms)`` for the rows decided so far (possibly none:
    the first row waits for the second, which gives its step), and ``gate`` holds their
    diagnoser gate (T,); ``close()`` returns the rest and :meth:`result` the diagnosis.
    """

    def __init__(self, diag: Diagnoser, kind: str = "fdes", form: str | None = None):
        self.diag, self.kind = diag, kind
        self.form_name, self.f = diag.form(kind, form)
        self.q = np.asarray(diag.q0, np.float64).copy()
        self.samples = 0
        self.file = ""
        self._pending: list = []  # (raw, time) of the first rows, until the first step is known
        self._h: float | None = None  # the constant step, once known
        self._last_time: float | None = None
        se = diag.super_events
        self._sub_tail = None if se is None else np.zeros((0, se.centres.shape[0]))
        d = diag.detector
        if d is not None:
            s = len(d.index)
            self._det = (np.zeros((1, s), np.bool_), np.zeros((1, s), np.int64))
        self._latched = False
        self.gate = np.zeros(0, bool)
        self._detected_at = None
        P = len(diag.place_names)
        self._peak = np.full(P, -np.inf)
        self._first = [None] * P

    # -- stages ---------------------------------------------------------------------------
    def _times(self, time: np.ndarray | None, n: int, row0: int) -> tuple[np.ndarray, np.ndarray]:
        diag = self.diag
        start = self.samples
        if time is None:
            h = diag.sample_time or 1.0
            return np.arange(start, start + n) * h, np.full(n, h)
        prev = np.concatenate([[self._last_time], time]) if self._last_time is not None else time
        d = np.diff(prev)
        bad = np.flatnonzero(d <= 0)
        if bad.size:
            k = int(bad[0]) + (0 if self._last_time is not None else 1)  # index in this chunk of the bad row
            raise DataError(f"column '{diag.time_column}' must increase, but row {row0 + k} is not after the "
                            "row before it", self.file, row0 + k)
        if diag.sample_time is not None:
            step = np.full(n, diag.sample_time)
        elif self._last_time is None:
            h = float(d[0]) if d.size else 1.0
            step = np.concatenate([[h], d])
        else:
            step = d
        self._last_time = float(time[-1])
        return time, step

    def _signals(self, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        diag = self.diag  # r: the sources as their bindings read them (scaled, magnitudes; binding.read_sources)
        # the product-alphabet event memberships (T, E) of the sources (Table 6.1)
        ev = list(diag.event_sources)
        blocks = [r, product_alphabet(fuzzify(r[:, ev], [diag.labels[i] for i in ev]), diag.tnorm)
                  if diag.event_names else np.zeros((r.shape[0], 0))]
        se = diag.super_events
        if se is not None:
            keep = se.span - 1  # the history a super event reaches back
            sub = sub_event_memberships(r[:, se.sources], se.centres, se.sub_cut)
            hist = np.concatenate([self._sub_tail, sub])
            k = self._sub_tail.shape[0]
            blocks.append(super_event_memberships(hist, se.sequences, se.cut, spacing=se.spacing)[k:])
            self._sub_tail = hist[max(0, hist.shape[0] - keep):] if keep > 0 else hist[:0]
        return np.concatenate(blocks, axis=1), r

    def _gate(self, r: np.ndarray) -> np.ndarray:
        d = self.diag.detector
        if d is None:
            return np.ones(r.shape[0], bool)
        a = residual_alarms(r[:, d.index], d.threshold, d.persistence, d.hysteresis, self._det)
        det = a.any(axis=-1) if d.combine == "any" else a.all(axis=-1)
        if d.latch:
            det = np.logical_or.accumulate(det) | self._latched
            self._latched = bool(det[-1]) if det.size else self._latched
        return det

    def _run(self, raw: np.ndarray, time: np.ndarray | None, row0: int):
        diag = self.diag
        t, dt = self._times(time, raw.shape[0], row0)
        data, r = self._signals(raw)
        g = self._gate(r)
        S, E = len(diag.source_names), len(diag.event_names)
        if diag.super_events is not None:
            g = g & (data[:, S + E:].sum(axis=1) > 0)
        if isinstance(self.f, RuleForm):
            q = run_rule_program(self.f.program, data, g, dt, self.q, self.f.dynamic, self.f.gain)
        else:
            q = run_transition_matrices(data[:, S:S + E], g, self.q, self.f.matrices, self.f.composition)
        thr = diag.thresholds
        has = ~np.isnan(thr)
        alarms = np.zeros(q.shape, bool)
        alarms[:, has] = q[:, has] >= thr[has]
        self.gate = g
        if self._detected_at is None and g.any():
            self._detected_at = float(t[int(np.argmax(g))])
        self._peak = np.maximum(self._peak, q.max(axis=0))
        for p in np.flatnonzero(alarms.any(axis=0)):
            if self._first[p] is None:
                self._first[p] = float(t[int(np.argmax(alarms[:, p]))])
        self.q = q[-1].copy()
        self.samples += raw.shape[0]
        return t, q, alarms

    # -- public -----------------------------------------------------------------------------
    def push(self, table):
        """Rows of ``table`` (a :class:`fddcli.data.Table` chunk) -> ``(t, places, alarms)`` completed."""
        from .binding import read_sources

        self.file = table.file
        owner = f"the {'rule base' if self.diag.origin == 'rules' else 'diagnoser'} '{self.diag.name}'"
        raw = read_sources(self.diag.source_names, self.diag.source_reads, table, owner, self.diag.missing_hint)
        tc = self.diag.time_column
        time = np.ascontiguousarray(table.column(tc)) if tc in table.columns else None
        needs_second = time is not None and self.diag.sample_time is None and self._last_time is None
        if needs_second:
            self._pending.append((raw, time, table.row_of(0)))
            if sum(p[0].shape[0] for p in self._pending) < 2:
                return None
            return self._flush_pending()
        return self._run(raw, time, table.row_of(0))

    def _flush_pending(self):
        raw = np.concatenate([p[0] for p in self._pending])
        time = np.concatenate([p[1] for p in self._pending]) if self._pending[0][1] is not None else None
        row0 = self._pending[0][2]
        self._pending = []
        return self._run(raw, time, row0)

    def close(self):
        """The held-back rows (a one-row input), and the end-of-data checks."""
        out = self._flush_pending() if self._pending else None
        se, n = self.diag.super_events, self.samples
        if se is not None and n < se.span:  # data shorter than a super event's span (6.3.2.2)
            what = f"the super events of '{self.diag.name}' are sequences of {se.sequences.shape[1]} sub-events"
            if se.spacing != 1:
                what += f" {se.spacing} samples apart ({se.span} rows)"
            raise DataError(f"{what}, but the data has only {n} row{'s' if n != 1 else ''}", self.file, n + 1)
        return out

    #: what :meth:`state` leaves out: the diagnoser and its form, which :meth:`resume` is given again,
    #: and the gate of the rows last returned
    _FIXED = ("diag", "kind", "form_name", "f", "gate")

    def state(self) -> dict:
        """Everything the rows after the last push depend on (places, detector, latch, super-event
        tail, step, the summary so far), picklable: a chunk of the series can run in another process
        and hand it on (``fdd diagnose --task-rows``)."""
        import copy

        return copy.deepcopy({k: v for k, v in vars(self).items() if k not in self._FIXED})

    @classmethod
    def resume(cls, diag: Diagnoser, kind: str, form: str | None, state: dict) -> "DiagnoserStream":
        """The stream of ``diag`` as :meth:`state` left it: pushing the next rows gives the single-pass result."""
        import copy

        stream = cls(diag, kind, form)
        vars(stream).update(copy.deepcopy(state))
        return stream

    def result(self, arrays: tuple | None = None) -> Diagnosis:
        """The diagnosis so far; ``arrays``: the run's ``(time, degrees, alarms, gate)`` (a one pass
        keeps them; None: streamed)."""
        return diagnosis(self.diag, self.kind, self.form_name, self.samples, self._detected_at, self.q, self._peak,
                         self._first, arrays)


def diagnosis(diag: Diagnoser, kind: str, form: str, samples: int, detected_at, q, peak, first,
              arrays: tuple | None = None) -> Diagnosis:
    """The diagnosis of a run from its final places ``q`` (P,), their ``peak`` and the ``first`` alarm
    time of each place (None: never): a place is an isolated fault when it crossed its threshold and
    its degree did not fall back below half of it by the end of the run (a place back at (nearly) 0,
    a passing match of the rules, is not, though its peak shows the crossing; one alternating about
    its threshold, the motor's bearing base 0.76 / 0.5 against 0.55, stays isolated), ranked by
    degree (section 6.4, :func:`fddcli.priority.rank_faults`)."""
    thr = np.asarray(diag.thresholds, dtype=np.float64)
    held = np.asarray(q, dtype=np.float64) >= 0.5 * np.where(np.isnan(thr), 0.0, thr)
    hit = [f is not None and bool(h) for f, h in zip(first, held)]
    ranked = rank_faults(list(diag.place_names), q, peak, first, kind, keep=hit)
    t, degrees, alarms, gate = arrays or (None,) * 4
    return Diagnosis(
        diagnoser=diag.name, kind=kind, form=form, samples=samples,
        # without a detector the places run from the first sample: nothing was detected
        detected_at=detected_at if diag.detector is not None else None,
        faults=[_isolated(diag, f) for f in ranked],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(thr[i]) else float(thr[i]), final=float(q[i]),
                             peak=float(peak[i])) for i, n in enumerate(diag.place_names)],
        place_names=diag.place_names, thresholds=diag.thresholds, time=t, degrees=degrees, alarms=alarms, gate=gate)


def summarise(diag: Diagnoser, kind: str, form: str, t: np.ndarray, q: np.ndarray, g: np.ndarray) -> Diagnosis:
    """The diagnosis of a one-pass run's places ``q`` (T, P) over ``t`` with gate ``g`` under
    ``diag``'s thresholds (a run re-judged at other thresholds, :mod:`fddcli.diagnose.tune`)."""
    thr = diag.thresholds
    has = ~np.isnan(thr)
    alarms = np.zeros(q.shape, bool)
    alarms[:, has] = q[:, has] >= thr[has]
    hit = alarms.any(axis=0)
    first = [float(t[np.argmax(alarms[:, p])]) if hit[p] else None for p in range(q.shape[1])]
    opened = np.flatnonzero(g)
    return diagnosis(diag, kind, form, int(t.size), float(t[opened[0]]) if opened.size else None, q[-1],
                     q.max(axis=0), first, (t, q, alarms, g))


def _isolated(diag: Diagnoser, f) -> IsolatedFault:
    """A ranked place as an isolated fault; a place of an ambiguity group also names its faults and
    the verdict "f1 or f2 (...)" (:func:`fddcli.diagnose.build.group_reading`)."""
    p = diag.place_names.index(f.name)
    group = {"group": list(diag.groups[p]), "reading": diag.readings[p]} if diag.groups and diag.groups[p] else {}
    return IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                         rank=f.rank, **group)


def run(diag: Diagnoser, table, kind: str = "fdes", form: str | None = None) -> Diagnosis:
    """Run diagnoser ``diag`` of ``kind`` over a residual :class:`~fddcli.data.Table` in memory: the
    stream fed the table as one block, keeping the arrays over time (section 6.2.1)."""
    stream = DiagnoserStream(diag, kind, form)
    done = stream.push(table)
    rest = stream.close()  # a one-row table waits for close (its step needs a second row)
    t, q, alarms = done if rest is None else rest
    return stream.result((t, q, alarms, stream.gate))


def output_columns(diag: Diagnoser) -> tuple[list[str], list[int]]:
    """The columns ``fdd diagnose`` writes (``time``, the places, ``alarm.<place>`` of each place with
    a threshold) and the indices of those places."""
    with_thr = [i for i, t in enumerate(diag.thresholds) if not np.isnan(t)]
    return ["time", *diag.place_names, *(f"alarm.{diag.place_names[i]}" for i in with_thr)], with_thr


def output_rows(done, with_thr: list[int]) -> np.ndarray:
    """The rows written for a pushed block ``(t, places, alarms)``."""
    t, q, alarms = done
    return np.column_stack([t, q, alarms[:, with_thr].astype(float)])


def diagnose_stream(diag: Diagnoser, data, output, options: DiagnoseOptions = DiagnoseOptions()) -> Diagnosis:
    """``fdd diagnose``: run ``diag`` over a residual table (a path or '-', read chunk by chunk,
    or a :class:`~fddcli.data.Table`) writing each chunk's ``time``, places and ``alarm.<place>``
    columns to ``output`` (a path or '-'; ``False``: write nothing) with bounded memory."""
    import contextlib

    from ..data import Table, iter_table_chunks, open_table

    o = options
    stream = DiagnoserStream(diag, o.kind, o.form)
    columns, with_thr = output_columns(diag)
    chunks = [data] if isinstance(data, Table) else iter_table_chunks(str(data), o.chunk_rows, follow=o.follow)
    with contextlib.ExitStack() as stack:
        out = []  # opened at the first completed rows, so a bad first chunk writes nothing

        def emit(part):
            if part is not None and output is not False:
                if not out:
                    out.append(stack.enter_context(open_table(output, columns, o.fmt, follow=o.follow)))
                out[0].write(output_rows(part, with_thr))

        for chunk in chunks:
            emit(stream.push(chunk))
        emit(stream.close())
    return stream.result()


__all__ = ["DiagnoserStream", "diagnose_stream", "diagnosis", "output_columns", "output_rows", "run", "summarise"]
