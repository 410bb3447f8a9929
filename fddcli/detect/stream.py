"""On-line fault monitoring in chunks (section 2.4.3.2) with bounded memory.

A :class:`MonitorStream` takes raw rows chunk by chunk and returns, per row,
T², SPE, the scaled residual and the alarm.  A lagged monitor carries the last
``lags - 1`` rows of a chunk into the next, and the persistence counter
carries too, so the result never depends on where the chunks are cut.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .pca import PcaModel, autoscale, contributions, lagged_matrix, projection, raw_statistics
from .results import Detection, FirstAlarm

#: ``--statistic`` choices: which exceedance raises the alarm
STATISTICS = ("t2", "spe", "either", "both")


@dataclass
class ChunkResult:
    """Per-row outputs of one chunk; the statistics are NaN where a lagged row is not yet complete."""

    t2: np.ndarray
    spe: np.ndarray
    spe_scaled: np.ndarray
    alarm: np.ndarray  # int8, 0 or 1


def exceedance_runs(exceed: np.ndarray, carry: int) -> np.ndarray:
    """Length of the run of consecutive ``True`` ending at each sample.

    Parameters
    ----------
    exceed : ndarray of bool, shape (n,)
    carry : int
        Run length at the end of the previous chunk.

    Returns
    -------
    ndarray of int64, shape (n,)
    """
    n = exceed.size
    idx = np.arange(n)
    last_false = np.maximum.accumulate(np.where(exceed, -1, idx))
    runs = idx - last_false
    head = last_false < 0  # no break yet in this chunk: the previous run continues
    runs[head] += carry
    return runs


class MonitorStream:
    """Streaming evaluation of a fitted monitor.

    Parameters
    ----------
    model : PcaModel
    statistic : {"t2", "spe", "either", "both"}
        Which limit exceedance counts.
    persist : int
        Raise the alarm only after this many consecutive exceedances (>= 1).
    """

    def __init__(self, model: PcaModel, statistic: str = "either", persist: int = 1):
        self.model, self.statistic, self.persist = model, statistic, persist
        self._proj = projection(model)
        self._tail = np.empty((0, len(model.columns)))
        self._run = 0
        self.samples = 0
        self.alarms = 0
        self.first_alarm: FirstAlarm | None = None

    def push(self, y: np.ndarray, time: np.ndarray | None = None) -> ChunkResult:
        """Evaluate the raw rows ``y`` (shape (n, m), the monitor's columns in order) at ``time`` (n,),
        when the input has it: the first alarm is recorded with its time and the contributions to it."""
        model, lags = self.model, self.model.lags
        n = y.shape[0]
        buf = np.concatenate([self._tail, y]) if lags > 1 else y
        complete = buf.shape[0] - lags + 1
        t2, spe, scaled = (np.full(n, np.nan) for _ in range(3))
        alarm = np.zeros(n, dtype=np.int8)
        if complete > 0:
            x = lagged_matrix(buf, lags)
            lo = n - complete
            stats = raw_statistics(x, self._proj)
            t2[lo:], spe[lo:], scaled[lo:] = stats[:, 0], stats[:, 1], stats[:, 2]
            over_t2, over_spe = stats[:, 0] > model.t2_limit, stats[:, 1] > model.spe_limit
            exceed = {"t2": over_t2, "spe": over_spe, "either": over_t2 | over_spe,
                      "both": over_t2 & over_spe}[self.statistic]
            runs = exceedance_runs(exceed, self._run)
            self._run = int(runs[-1])
            alarm[lo:] = runs >= self.persist
            hits = np.flatnonzero(alarm)
            if hits.size and self.first_alarm is None:
                i = int(hits[0])
                row = autoscale(x[i - lo], model.mean, model.scale)
                self.first_alarm = FirstAlarm(sample=self.samples + i, time=None if time is None else float(time[i]),
                                              t2=float(t2[i]), spe=float(spe[i]),
                                              contributions=contributions(row, model), row=row)
            self.alarms += int(hits.size)
        if lags > 1:
            self._tail = buf[-(lags - 1):].copy()
        self.samples += n
        return ChunkResult(t2, spe, scaled, alarm)


#: the per-sample columns of ``fdd detect`` (after ``time`` when the input has one)
OUTPUT_COLUMNS = ("t2", "t2_limit", "spe", "spe_limit", "alarm", "spe_scaled")


class _TextSink:
    """A text stream taking the rows as CSV (``fddcli.api.monitor(out=...)``)."""

    def __init__(self, fh, columns, styles):
        self.fh, self.styles = fh, styles
        fh.write(",".join(columns) + "\n")

    def write(self, data) -> None:
        from ..data.text import rows_text

        self.fh.write(rows_text(data, self.styles).decode())


def stream_detect(stream: MonitorStream, chunks, output, fmt: str | None = None, follow: bool = False,
                  check_columns=None) -> str | None:
    """Push tables through ``stream`` chunk by chunk, writing the per-sample statistics.

    Parameters
    ----------
    stream : MonitorStream
    chunks : iterable of fddcli.data.Table
        The input, e.g. :func:`fddcli.data.iter_table_chunks`.
    output : str, None, False or a text stream
        Output table (``None``: stdout; ``False``: write nothing; a stream: CSV text into it).
    check_columns : callable(header, file) -> list[int]
        The indices of the monitored columns (raises for missing or unknown ones).

    Returns
    -------
    str or None
        The input's name (None without a chunk).
    """
    import contextlib

    from ..data import open_table

    model = stream.model
    t2_limit, spe_limit = float(model.t2_limit), float(model.spe_limit)
    file = None
    with contextlib.ExitStack() as stack:
        out = None
        idx = time_col = None
        for chunk in chunks:
            file = chunk.file
            if idx is None:
                idx = check_columns(chunk.columns, chunk.file)
                time_col = chunk.columns.index("time") if "time" in chunk.columns else None
                if output is not False:
                    cols = (("time",) if time_col is not None else ()) + OUTPUT_COLUMNS
                    styles = ["number" if c == "alarm" else "repr" for c in cols]
                    out = (_TextSink(output, cols, styles) if hasattr(output, "write") else
                           stack.enter_context(open_table(output, cols, fmt, styles, follow)))
            res = stream.push(chunk.data[:, idx], None if time_col is None else chunk.data[:, time_col])
            if out is not None:
                n = res.alarm.size
                blocks = [res.t2, np.full(n, t2_limit), res.spe, np.full(n, spe_limit),
                          res.alarm.astype(np.float64), res.spe_scaled]
                if time_col is not None:
                    blocks.insert(0, chunk.data[:, time_col])
                out.write(np.column_stack(blocks))
    return file


def detection(stream: MonitorStream, file: str, monitor: str, ignored: list[str]) -> Detection:
    """The summary of a monitoring run (``fdd detect``): alarm rate over the evaluated samples (the
    first ``lags - 1`` have no complete lagged row), limits and the first alarm; ``ignored`` are the
    data columns the monitor does not know (left out of the document when there are none)."""
    model = stream.model
    evaluated = max(stream.samples - model.lags + 1, 0)
    return Detection(data=file, monitor=monitor, statistic=stream.statistic, persist=stream.persist,
                     samples=stream.samples, evaluated=evaluated, alarms=stream.alarms,
                     alarm_rate=stream.alarms / evaluated if evaluated else 0.0, t2_limit=model.t2_limit,
                     spe_limit=model.spe_limit, first_alarm=stream.first_alarm,
                     **({"ignored": ignored} if ignored else {}))
