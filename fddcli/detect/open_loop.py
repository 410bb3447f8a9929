"""Open-loop residuals (section 2.2.1) of a table of any length, chunk by chunk, in bounded memory.

The one-pass run (:func:`fddcli.detect.residuals.open_loop`) integrates the model over the
whole horizon with one ``solve_ivp`` call, driven by the measured inputs linearly interpolated.
Here the same solver is created as ``solve_ivp`` creates it and stepped by hand, the very loop
of ``solve_ivp`` with ``t_eval``: after each step, the states at the samples it passed come from
the step's dense output. Input rows are read when a right-hand-side call reaches their time and
dropped once the solver is past them. So the numbers are the one-pass run's bit for bit
(``tests/test_detect_open_loop.py`` and ``tests/test_data_stream.py`` compare chunk sizes 1, 7
and all rows), and memory holds a few chunks whatever the length.

The solver's last step is clipped at the horizon's end, and its first step is capped by the
horizon's length, so the end must be known before the first step: it is the time of the file's
last row, read from the file's tail. Standard input, compressed and binary tables are first
spooled to disk (:mod:`fddcli.data.spool`), which gives their last row. Plants that are not
continuous ODE or state-space models, and scenarios with faults, disturbances or breakpoints,
take the one-pass path (:func:`plan` says which).
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from ..errors import DataError
from .residuals import increasing_steps


def last_time(path: str, column: int, sep: str = ",") -> float | None:
    """The value of column ``column`` in the last row of a CSV or TSV file, from its tail; None
    when it cannot be read plainly (no such file, a quoted or short row, a bad number)."""
    try:
        with open(path, "rb") as fh:
            size = fh.seek(0, os.SEEK_END)
            fh.seek(max(0, size - 65536))
            tail = fh.read()
    except OSError:
        return None
    lines = [ln for ln in tail.split(b"\n") if ln.strip()]
    if len(lines) < 2 or b'"' in lines[-1]:
        return None
    cells = lines[-1].rstrip(b"\r").split(sep.encode())
    try:
        value = float(cells[column])
    except (IndexError, ValueError):
        return None
    return value if np.isfinite(value) else None


class Window:
    """The input rows between the solver's time and the rows read so far (``t``, the plant's
    inputs ``u`` and measured outputs ``y``, time on the last axis)."""

    def __init__(self, chunks, plant, file: str):
        self._chunks = chunks
        self._inputs, self._measured = list(plant.inputs), list(plant.measured)
        self.file = file
        self.t = np.empty(0)
        self.u = np.empty((len(self._inputs), 0))
        self.y = np.empty((len(self._measured), 0))
        self.start = 0  # global index of t[0]
        self.done = False

    def pull(self) -> bool:
        """Read one more chunk; False at the end of the table."""
        if self.done:
            return False
        chunk = next(self._chunks, None)
        if chunk is None:
            self.done = True
            return False
        t = chunk.column("time")
        increasing_steps(t, float(self.t[-1]) if self.t.size else None, self.start + self.t.size, self.file)
        self.t = np.concatenate([self.t, t])
        self.u = np.concatenate([self.u, chunk.select(self._inputs).T], axis=1)
        self.y = np.concatenate([self.y, chunk.select(self._measured).T], axis=1)
        return True

    def begin(self) -> float:
        """Read the first two rows; the first time (the one pass's message for fewer rows)."""
        while self.t.size < 2 and self.pull():
            pass
        if self.t.size < 2:
            raise DataError("expected at least 2 rows of data", self.file, 2)
        return float(self.t[0])

    def cover(self, t: float) -> None:
        """Read rows until the window reaches time t (or the table ends)."""
        while (not self.t.size or self.t[-1] < t) and self.pull():
            pass

    def drop_before(self, t: float) -> None:
        """Forget the rows no interpolation at a time >= t needs (all but the last row at or before t)."""
        k = max(0, int(np.searchsorted(self.t, t, side="right")) - 1)
        if k:
            self.t, self.u, self.y = self.t[k:], self.u[:, k:], self.y[:, k:]
            self.start += k

    def check_end(self, t_end: float, emitted: int) -> None:
        """After the run: the table ended at ``t_end``, as its tail said, and every row was emitted."""
        while self.pull():  # rows past the end read from the tail: the file grew while it was read
            pass
        if self.t[-1] != t_end or emitted != self.start + self.t.size:
            raise DataError(f"the file changed while it was read: its last time was {t_end!r} when the run "
                            f"began, {float(self.t[-1])!r} at its end; run again on a file that is complete",
                            self.file)


#: samples whose states wait for the output stage: each step keeps a few small arrays (~600 bytes
#: a sample), so a full 65,536-row chunk of them would hold ~40 MB
_PENDING_ROWS = 4096


class SampleBuffer:
    """The samples the solver has passed, with their states, handed on in blocks.

    ``emit(t, Z, u, y)`` gets the sample times (T,), the states there (n, T) and the rows'
    inputs (m, T) and measured outputs (q, T), at most ``rows`` samples at a time.
    """

    def __init__(self, window: Window, rows: int, emit):
        self.window, self.rows, self.emit = window, min(rows, _PENDING_ROWS), emit
        self.emitted, self.reached = 0, float(window.t[0])
        self._pending: list = []
        self._count = 0

    def passed(self, t: float, states) -> None:
        """Keep the samples in (last, t] with their states (``states(times)``, the step's dense output)."""
        w = self.window
        lo = self.emitted - w.start
        hi = int(np.searchsorted(w.t, t, side="right"))
        if hi <= lo:
            return
        ts = w.t[lo:hi].copy()
        self._pending.append((ts, states(ts), w.u[:, lo:hi].copy(), w.y[:, lo:hi].copy()))
        self.emitted += hi - lo
        self._count += hi - lo
        self.reached = float(ts[-1])
        if self._count >= self.rows:
            self.flush()

    def flush(self) -> None:
        if not self._pending:
            return
        parts = [np.concatenate([p[k] for p in self._pending], axis=-1) for k in range(4)]
        self._pending.clear()
        self._count = 0
        self.emit(*parts)


def step_through(solver, window: Window, buffer: SampleBuffer, failed) -> None:
    """``solve_ivp``'s loop with ``t_eval`` (:func:`fddcli.simulate.run.step_solver`) over a
    window: after each step, read the rows it reaches, hand the samples it passed to ``buffer``
    and forget the rows behind it; ``failed(message)`` is the error of a failed step."""
    from ..simulate.run import step_solver

    def passed(solver) -> None:
        window.cover(solver.t)
        buffer.passed(solver.t, lambda ts: solver.dense_output()(ts))
        window.drop_before(solver.t)

    step_solver(solver, passed, failed)


@dataclass(frozen=True)
class _Input:
    """Input ``i`` of the window, linearly interpolated (:class:`fddcli.simulate.run.Samples` on a window)."""

    window: Window
    i: int
    piecewise_constant = False

    def at(self, t: np.ndarray) -> np.ndarray:
        w = self.window
        lo, hi = (t[0], t[0]) if t.size == 1 else (t.min(), t.max())  # the solver asks one time a call
        if hi > w.t[-1] and not w.done:
            w.cover(hi)
        if w.t[0] > lo:
            raise RuntimeError("the solver asked for an input row already dropped")
        return np.interp(t, w.t, w.u[self.i])

    def breakpoints(self) -> tuple:
        return ()


def plan(plant, columns, t_end: float):
    """``(run, plant at its operating point, t_end)`` when the open-loop residuals of a table with
    these ``columns``, ending at time ``t_end``, can be streamed; else None (the one pass runs:
    a plant that is not a continuous ODE or state-space model, a scenario with faults,
    disturbances or breakpoints, or columns missing, which the one pass names)."""
    from ..simulate.run import breakpoints, operating_point, resolve
    from .residuals import signal_columns

    if not spoolable(plant) or not set(signal_columns(plant)) <= set(columns):
        return None
    probe = np.array([t_end - 1.0, t_end]) if t_end > 0 else np.array([t_end, t_end + 1.0])
    run, _, sc = resolve(plant, None, probe, inputs=np.zeros((len(plant.inputs), 2)))
    if run.profiles or run.disturbance is not None or len(breakpoints(run, probe[0], probe[1])) > 2:
        return None
    return run, operating_point(plant, sc), t_end


def spoolable(plant) -> bool:
    """Whether the plant's residuals can stream at all, by the open loop or the observer (a
    continuous, non-network model)."""
    return plant.type != "network" and plant.dt is None


def plain_text(path: str) -> bool:
    """Whether ``path`` names a plain CSV or TSV file (not stdin, not compressed, not binary),
    whose last row can be read from its tail."""
    from ..data.formats import format_of, is_text

    return path != "-" and os.path.isfile(path) and is_text(format_of(path)) and not path.lower().endswith(".gz")


def plain_end(path: str) -> tuple[tuple[str, ...], float] | None:
    """The columns and the last time of a plain CSV or TSV file (:func:`plain_text`), from its
    header and its tail (:func:`last_time`); None when either cannot be read plainly (the one
    pass then reads the file, and names what is wrong)."""
    from ..data.formats import format_of, separator
    from ..data.read import parse_header

    sep = separator(format_of(path))
    try:
        with open(path, encoding="utf-8") as fh:
            cols = parse_header(fh.readline(), path, sep)
    except (OSError, UnicodeDecodeError, DataError):
        return None
    if "time" not in cols:
        return None
    t_end = last_time(path, cols.index("time"), sep)
    return None if t_end is None else (cols, t_end)


def stream_open_loop(plant, run, t_end: float, chunks, file: str, raw: bool, write, block_rows: int = 65536):
    """Residuals y − ŷ of the open-loop model over ``chunks``; ``write(block)`` gets blocks of rows
    ``[time, r...]`` (normalised unless ``raw``, as :func:`fddcli.detect.residuals.normalise`).

    Returns ``(samples, peak |r| per residual)``.
    """
    from dataclasses import replace

    from ..plants.faults import FaultInjection, fault_matrix
    from ..simulate.run import (NotFinite, PIBlock, Samples, check_solution, not_finite, sampled_outputs, segment_rhs,
                                solver_class, solver_failed, solver_options)
    from .residuals import normalise

    window = Window(chunks, plant, file)
    t0 = window.begin()
    inj = FaultInjection.of(plant.faults)
    block = PIBlock((), ())
    nf = len(plant.faults)
    method, opts = solver_options(plant)
    fn = segment_rhs(plant, replace(run, inputs=tuple(_Input(window, i) for i in range(len(plant.inputs)))),
                      block, inj, {}, None, np.zeros(nf), np.zeros(nf))
    peak = np.full(len(plant.measured), -np.inf)

    def emit(ts, Z, u, y) -> None:
        check_solution(ts, Z)
        # the one pass's output stage over this block of samples, its inputs the rows themselves
        here = replace(run, t_eval=ts, inputs=tuple(Samples(ts, u[i]) for i in range(u.shape[0])))
        F = fault_matrix(here.profiles, inj.n, ts)
        r = y - sampled_outputs(plant, here, Z, ts, block, F, {}, inj)[2][plant.measured_index]
        if not raw:
            r = normalise(r, plant)
        np.fmax(peak, np.abs(r).max(axis=1), out=peak)
        write(np.vstack([ts[None, :], r]).T)

    buffer = SampleBuffer(window, block_rows, emit)
    if t_end - t0 <= 1e-9 * max(1.0, abs(t_end)):
        window.cover(t_end)  # the one pass holds the state over so short a horizon
        z = np.asarray(plant.x0, dtype=float)
        buffer.passed(t_end, lambda ts: np.repeat(z[:, None], ts.size, axis=1))
    else:
        try:
            solver = solver_class(method)(fn, t0, np.asarray(plant.x0, dtype=float), float(t_end),
                                          vectorized=False, **opts)
            step_through(solver, window, buffer, lambda message: solver_failed(method, buffer.reached, message))
        except NotFinite as exc:
            raise not_finite(plant, "equation", exc.values, exc.t) from None
    buffer.flush()
    window.check_end(t_end, buffer.emitted)
    return buffer.emitted, tuple(float(p) for p in peak)
