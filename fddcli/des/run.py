"""Running a model over an event file: reading event sequences and dispatching DES/FDES/FDEDS."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..compile.stream import StreamOptions
from ..errors import DataError, OptionError, did_you_mean
from .evolve import one_of
from .model import Automaton

#: columns of an event file that are not events
PASSIVE = ("time", "step")
#: how an FDEDS integrates its rule base: eq 4-17 or eq 4-20
Integrator = Literal["euler", "solve_ivp"]


@dataclass(frozen=True, kw_only=True)
class EvolveOptions(StreamOptions):
    """``fdd des run`` (see :func:`fddcli.api.evolve`), checked where made."""

    integrator: Integrator | None = None
    dt: float | None = None

    def __post_init__(self):
        super().__post_init__()
        if self.integrator is not None:
            one_of(self.integrator, Integrator, "integrator")
        if self.dt is not None and not self.dt > 0:
            raise OptionError(f"expected a step length > 0, but found '{self.dt:g}'", "dt")


@dataclass(frozen=True)
class EvolveRun:
    """A streamed ``fdd des run``: the ``model`` run and ``dead``, the first step from which every place has
    membership 0 (no transition of the model matches the events there; None when there is none)."""

    model: Automaton
    dead: int | None


def iter_events(path: str, auto: Automaton, chunk_rows: int = 65536, follow: bool = False):
    """Event memberships of a CSV (``-`` for stdin) in chunks: yields ``(mu, time, name)``.

    The file either has an ``event`` column of event names (a crisp sequence, one event per
    step) or one column per event holding its membership in [0, 1]; a ``time`` column is
    passed through, events without a column have membership 0.

    Yields
    ------
    mu : ndarray, shape (T_k, m)
    time : ndarray, shape (T_k,) or None
    name : str
        The file name used in messages.
    """
    from ..data import iter_text_lines
    from ..data.read import checked_cells

    name, cols, sep, blocks = iter_text_lines(path, follow=follow)
    m = auto.n_events
    ti = cols.index("time") if "time" in cols else None
    if "event" in cols:
        ci = cols.index("event")
        idx = None
    else:
        for j, c in enumerate(cols):
            if c not in auto.events and c not in PASSIVE:
                raise DataError(f"unknown event column '{c}'{did_you_mean(c, auto.events)}; the model declares "
                                f"{', '.join(repr(e) for e in auto.events)}", name, 1, j + 1)
        idx = [(j, auto.events.index(c)) for j, c in enumerate(cols) if c in auto.events]
        if not idx:
            raise DataError("no event column; expected an 'event' column of names or one column per event", name, 1)
    any_rows = False
    for first, lines in blocks:
        body = [(first + k, ln) for k, ln in enumerate(lines) if ln.strip()]
        for s in range(0, len(body), chunk_rows):
            part = body[s:s + chunk_rows]
            mu = np.zeros((len(part), m))
            time = np.zeros(len(part)) if ti is not None else None
            for r, (row, ln) in enumerate(part):
                cells = [c.strip() for c in checked_cells(ln, len(cols), name, row, sep)]
                if idx is None:
                    ev = cells[ci]
                    if ev not in auto.events:
                        raise DataError(f"unknown event '{ev}'{did_you_mean(ev, auto.events)}; the model declares "
                                        f"{', '.join(repr(e) for e in auto.events)}", name, row, ci + 1)
                    mu[r, auto.events.index(ev)] = 1.0
                else:
                    for j, e in idx:
                        v = _number(cells[j], cols[j], name, row, j + 1)
                        if not 0.0 <= v <= 1.0:
                            raise DataError(f"membership '{cells[j]}' of event '{cols[j]}' is outside [0, 1]",
                                            name, row, j + 1)
                        mu[r, e] = v
                if ti is not None:
                    time[r] = _number(cells[ti], "time", name, row, ti + 1)
            any_rows = True
            yield mu, time, name
    if not any_rows:
        raise DataError("the file has a header but no data rows", name, 1)


def read_events(path: str, auto: Automaton) -> tuple[np.ndarray, np.ndarray | None, str]:
    """:func:`iter_events` as one block: mu (T, m), time (T,) or None, the file name used in messages."""
    parts = list(iter_events(path, auto, 1 << 30))
    mu = np.concatenate([p[0] for p in parts])
    time = None if parts[0][1] is None else np.concatenate([p[1] for p in parts])
    return mu, time, parts[0][2]


def _number(s: str, col: str, name: str, row: int, j: int | None = None) -> float:
    try:
        v = float(s)
    except ValueError:
        raise DataError(f"non-numeric value '{s}' in column '{col}'", name, row, j) from None
    if not math.isfinite(v):
        raise DataError(f"non-finite value '{s}' in column '{col}'", name, row, j)
    return v


def simulate(auto: Automaton, q0: np.ndarray, mu: np.ndarray, integrator: str | None = None,
             dt: float | None = None, first: int = 0) -> np.ndarray:
    """Trajectories of a model: q0 (B, n), mu (B, T, m) -> (B, T + 1, n).

    DES and FDES evolve by max-min/max-product composition (eq 4-1, Example 4.5);
    an FDEDS integrates its rule base (eq 4-17 or 4-20). ``first`` is the number of the
    steps before ``mu``'s first (a stream's chunk), for messages.
    """
    if auto.kind == "fdeds":
        from .fdeds import integrate

        return integrate(auto.rules, q0, mu, dt or auto.dt,
                         integrator or auto.integrator, first)
    from .evolve import evolve

    return evolve(auto.structure, q0, mu, auto.composition)


def evolve_chunks(auto: Automaton, chunks, integrator: str | None = None, dt: float | None = None):
    """The trajectory of ``auto`` over event chunks ``(mu, time, name)`` (:func:`iter_events`'), chunk by
    chunk (``fdd des run``).

    The state is carried from chunk to chunk (each step depends only on the state before it,
    eqs 4-1/4-17/4-20), so any chunk size gives the single-pass trajectory: :func:`run_events`
    writes every chunk of a file, or keeps the whole file read as one chunk (:func:`read_events`).

    Yields
    ------
    columns : list of str
        ``step``, (``time``,) one column per place.
    rows : ndarray, shape (T_k, len(columns))
        The first chunk's row 0 is q0 (at the first event's time), row k + 1 the state after event row k.
    zero : ndarray of int
        The indices k (0-based, after q0, over the whole run) of the chunk's all-zero states.
    """
    q = np.asarray(auto.initial, dtype=np.float64)
    step = 0
    for mu, time, _ in chunks:
        traj = simulate(auto, q[None], mu[None], integrator, dt, step)[0]
        cols = ["step"] + (["time"] if time is not None else []) + list(auto.places)
        if step == 0:
            # row 0, the state just before the first event, takes that event's time (an empty cell
            # would break 'fdd des run | fdd observability -')
            rows, times = traj, (np.concatenate([time[:1], time]) if time is not None else None)
        else:
            rows, times = traj[1:], time
        first = 0 if step == 0 else step + 1
        steps = np.arange(first, first + rows.shape[0], dtype=np.float64)
        blocks = [steps[:, None]] + ([times[:, None]] if times is not None else []) + [rows]
        yield cols, np.hstack(blocks), step + np.flatnonzero(traj[1:].max(axis=1) == 0)
        q = traj[-1]
        step += mu.shape[0]


def run_events(auto: Automaton, chunks, output, options: EvolveOptions, keep: bool = False):
    """``fdd des run``: :func:`evolve_chunks` written to ``output`` (``-``: stdout; ``False``: nothing) chunk by
    chunk. Returns the columns, with ``keep`` every row and all-zero step (else None), and the first step
    from which every place has membership 0 (no transition matched), if any."""
    cols, dead, kept = [], None, []
    with options.writer(output) as write:
        for cols, block, zero in evolve_chunks(auto, chunks, options.integrator, options.dt):
            write(cols, block)
            if dead is None and len(zero):
                dead = int(zero[0]) + 1
            if keep:
                kept.append((block, zero))
    return cols, (np.vstack([b for b, _ in kept]), np.concatenate([z for _, z in kept])) if keep else None, dead
