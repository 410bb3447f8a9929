"""Residuals of a modelled plant (``fdd residuals``): open loop, Luenberger observer, parity space, FDEDS observer."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ..errors import Named, OptionError
from ..data import Table
from ..detect.residuals import ResidualOptions
from .common import as_table, open_first_block, options_of, table_chunks
from .des import load_model
from .plants import load_plant


@dataclass(frozen=True, kw_only=True)
class ObserverResiduals(Table):
    """The residual table of the FDEDS observer (eq 5-11), with the model and the observer's data."""

    model: object
    observer: object  # fddcli.detect.fdeds_observer data: t, dt, mu, y, measured
    measured: list
    residuals: object  # (T, measured) r = y - ŷ


def residuals(plant, data, output=None, *, options=None, fmt: str | None = None, chunk_rows: int = 65536,
              **fields):
    """Residuals r = y − ŷ of a modelled plant from measured data (``fdd residuals``, sections 2.2.1, 6.2.1).

    ``options`` is a :class:`~fddcli.detect.residuals.ResidualOptions`, or its fields are given
    as keywords: ``method`` 'model' (open loop), 'luenberger' (eqs 5-5/5-7), 'parity'
    (eqs 2-2/2-3), 'fdeds' (eq 5-11; ``plant`` is then an FDEDS model) or 'structural'
    (:func:`fddcli.api.structure.write_structural_residuals`); ``q``, ``r``: the diagonals of the
    Kalman design's Q (one per state) and R (one per measured output) in the plant's units
    (default: scaled from the plant, :func:`fddcli.detect.observers.default_gain`).

    :func:`_plan` decides how the input is read and the method's stream runs over it; a run no
    stream takes (a scenario with faults, disturbances or breakpoints, a discrete or network
    plant) is computed over the whole table. Without ``output`` the residual table is returned;
    with ``output`` (a path, or ``-`` for stdout, in format ``fmt``) the rows are written as they
    are computed and what was written is returned.

    Returns
    -------
    fddcli.data.Table or fddcli.detect.residuals.ResidualRun
        'time' and one column per residual ('r.<output>', or 'r.parity<i>'); an FDEDS model's
        :class:`ObserverResiduals`, the structural method's report. With ``output``, the columns
        written, the number of samples, the largest |r| of each residual, the plant's name (and
        the FDEDS observer's step).
    """
    import contextlib

    options = options_of(ResidualOptions, options, fields)
    if options.method == "structural":
        from .structure import write_structural_residuals

        return write_structural_residuals(plant, data, False if output is None else output, mso=list(options.mso),
                                          raw=options.raw, fmt=fmt, chunk_rows=chunk_rows)
    if options.method == "fdeds":
        return _fdeds_residuals(plant, data, output, options, fmt, chunk_rows)
    loaded = load_plant(plant)
    _check_poles(loaded, options)
    _check_weights(loaded, options)
    with contextlib.ExitStack() as stack:
        source = _plan(loaded, options, data, chunk_rows, stack)
        if source.how is None:
            return _whole(loaded, source.table(), output, options, fmt, chunk_rows)
        blocks: list = []
        write = (lambda columns, block: blocks.append(block)) if output is None else (
            open_first_block(stack, output, fmt))
        run = _stream(loaded, options, source, write, chunk_rows)
    if output is None:
        return Table(run.columns, np.vstack(blocks) if len(blocks) > 1 else blocks[0], source.file)
    return run


def _check_poles(plant, options) -> None:
    if options.method == "luenberger" and options.observer is None and options.gain == "place" and (
            options.poles is None or len(options.poles) != len(plant.states)):
        raise OptionError(Named(f"{{gain}} place needs {{poles}} with {len(plant.states)} values, one per state",
                                "gain", "poles"), "poles")


def _check_weights(plant, options) -> None:
    """``q`` and ``r``: positive numbers, one per state and one per measured output, for a designed
    Kalman gain only."""
    for values, name, count, what in ((options.q, "q", len(plant.states), "state"),
                                      (options.r, "r", len(plant.measured), "measured output")):
        if values is None:
            continue
        if options.method != "luenberger" or options.observer is not None or options.gain != "kalman":
            raise OptionError(Named(f"{{{name}}} weighs the Kalman gain of {{method}} luenberger {{gain}} kalman "
                                    "(without {observer})", name, "method", "gain", "observer"), name)
        if len(values) != count or not all(v > 0 for v in values):
            raise OptionError(Named(f"{{{name}}} needs {count} positive values, one per {what}, but found "
                                    f"{', '.join(f'{v:g}' for v in values)}", name), name)


def _luenberger_gain(plant, options):
    """The observer gain L (n, q): from an observer file (``fdd observer train``), else designed."""
    from ..detect.observers import design_gain

    if options.observer is not None:
        from ..spec.observer import load_observer

        return np.asarray(load_observer(options.observer, plant).gain, dtype=np.float64)
    return design_gain(plant, options.gain, options.poles, options.q, options.r)


@dataclass(frozen=True)
class _Source:
    """How a residual run reads its input (:func:`_plan`): the stream's settings ``how`` with
    ``chunks()`` of ``file``, or ``how`` None and the whole ``table()``."""

    how: tuple | None
    chunks: Callable
    file: str
    table: Callable


def _plan(loaded, options, data, chunk_rows: int, stack) -> _Source:
    """The planning step: how the method's stream gets its input and what it needs first. The
    open loop's and the observer's solver need the horizon's end: from a table in memory, a plain
    CSV or TSV file's tail (:func:`fddcli.detect.open_loop.plain_end`), else the last row of a
    spool (:mod:`fddcli.data.spool`, on ``stack``). Parity needs the median time step: a spool
    read twice. Missing columns (which the whole table's run names) take the whole table."""
    import os

    from ..data import iter_table_chunks
    from ..data.spool import Spool
    from ..detect.open_loop import plain_end, plain_text, spoolable

    if not isinstance(data, (str, os.PathLike)):
        table = as_table(data)
        t = table.column("time") if "time" in table.columns else np.empty(0)
        how = _ready(loaded, options, table.columns, float(t[-1])) if (
            options.method != "parity" and t.size >= 2 and spoolable(loaded)) else None
        return _Source(how, lambda: iter([table]), table.file, lambda: table)
    path = os.fspath(data)
    if options.method != "parity" and not spoolable(loaded):
        return _Source(None, None, path, lambda: as_table(path))
    # the observer's gain is designed (or read) before the data, whose errors come after its own
    gain = _luenberger_gain(loaded, options) if options.method == "luenberger" else None
    if options.method != "parity" and plain_text(path):
        end = plain_end(path)
        how = None if end is None else _ready(loaded, options, *end, gain)
        return _Source(how, lambda: iter_table_chunks(path, chunk_rows), path, lambda: as_table(path))
    spool = stack.enter_context(Spool(path, chunk_rows))
    how = None
    if options.method == "parity":
        how = _parity_ready(loaded, options, spool, chunk_rows)
    elif "time" in spool.columns:
        how = _ready(loaded, options, spool.columns, float(spool.last[spool.columns.index("time")]), gain)
    return _Source(how, lambda: spool.chunks(chunk_rows), spool.file, spool.table)


def _ready(loaded, options, columns, t_end: float, gain=None):
    """The open loop's ``(run, plant at its operating point, t_end)`` or the observer's
    ``(gain, t_end)`` over a table with these ``columns`` ending at ``t_end`` (``gain`` designed
    here unless given); None for the whole table's run (a scenario the open-loop stream does not
    take, missing columns)."""
    from ..detect.open_loop import plan
    from ..detect.residuals import signal_columns

    if options.method == "model":
        return plan(loaded, columns, t_end)
    if not set(signal_columns(loaded)) <= set(columns):  # the whole table's run names them
        return None
    return (_luenberger_gain(loaded, options) if gain is None else gain), t_end


def _parity_ready(loaded, options, spool, chunk_rows: int):
    """Parity's ``(dt, rows)`` from a first pass over the spool's times (the sampling step is their
    median, as over the whole table); None for missing columns or too many distinct steps."""
    from ..detect.residuals import check_parity_plant, signal_columns, time_steps, uniform_step

    if not set(signal_columns(loaded)) <= set(spool.columns):
        return None
    rows, counts = time_steps(spool.chunks(chunk_rows), spool.file)
    check_parity_plant(loaded, spool.file)
    if loaded.dt is None and counts is None:
        return None
    return (loaded.dt if loaded.dt is not None else uniform_step(counts, spool.file)), rows


def _stream(loaded, options, source: _Source, write, chunk_rows: int):
    """The method's stream over ``source``; ``write(block)`` gets the rows ``[time, r...]``."""
    from ..detect.residuals import ResidualRun

    if options.method == "parity":
        return _stream_parity(loaded, options, source, write, chunk_rows)
    names = ("time", *(f"r.{m}" for m in loaded.measured))
    chunks = iter(source.chunks())
    if options.method == "model":
        from ..detect.open_loop import stream_open_loop

        run, at_point, t_end = source.how
        samples, peak = stream_open_loop(at_point, run, t_end, chunks, source.file, options.raw,
                                         lambda block: write(names, block), chunk_rows)
    else:
        from ..detect.observers import stream_observer

        gain, t_end = source.how
        samples, peak = stream_observer(loaded, gain, t_end, chunks, source.file, options.raw,
                                        lambda block: write(names, block), chunk_rows)
    return ResidualRun(names, samples, peak, loaded.name)


def _stream_parity(loaded, options, source: _Source, write, chunk_rows: int):
    """Parity residuals (eq. 2-3) over the spool's second pass."""
    from ..detect.residuals import ParityStream, ResidualRun

    dt, rows = source.how
    stream = ParityStream(loaded, dt, options.order, rows, source.file)
    names = ("time", *(f"r.parity{i + 1}" for i in range(stream.relations)))
    peak = np.full(stream.relations, -np.inf)
    for chunk in source.chunks():
        r = stream.push(chunk.select(list(loaded.inputs)).T, chunk.select(list(loaded.measured)).T)
        if np.isfinite(r).any():
            np.fmax(peak, np.nanmax(np.abs(r), axis=1), out=peak)
        write(names, np.vstack([chunk.column("time")[None, :], r]).T)
    return ResidualRun(names, rows, tuple(float(v) for v in peak), loaded.name)


def _whole(loaded, data, output, options, fmt, chunk_rows):
    """The residuals of a run no stream takes, over the whole table: returned, or written to ``output``."""
    from ..data import write_table
    from ..detect.observers import run_observer
    from ..detect.residuals import ResidualRun, normalise, open_loop, parity_residuals, signals_from_table

    table = as_table(data)
    sig = signals_from_table(loaded, table)
    if options.method == "parity":
        r = parity_residuals(loaded, sig, options.order, table.file)
        names = [f"r.parity{i + 1}" for i in range(r.shape[0])]
    else:
        if options.method == "model":
            y_hat = open_loop(loaded, sig)
        else:
            _, y_hat = run_observer(loaded, sig, _luenberger_gain(loaded, options))
        r = sig.y - y_hat
        if not options.raw:
            r = normalise(r, loaded)
        names = [f"r.{m}" for m in loaded.measured]
    result = Table(("time", *names), np.vstack([sig.t[None, :], r]).T, table.file)
    if output is None:
        return result
    write_table(list(result.columns), result.data, output, fmt, chunk_rows=chunk_rows)
    peak = tuple(float(v) for v in np.nanmax(np.abs(r), axis=1)) if r.size else ()
    return ResidualRun(tuple(result.columns), int(result.data.shape[0]), peak, loaded.name)


def _fdeds_options(spec, options):
    """The FDEDS model and the ``measured`` places, checked before any data is read."""
    model = load_model(spec, kinds=("fdeds",))
    names = None
    if options.measured is not None:
        from ..detect.fdeds_observer import check_measured

        try:
            names = check_measured(model, list(options.measured))
        except ValueError as exc:
            raise OptionError(exc.args[0], "measured") from None
    if options.observer is None and options.gain == "place" and (
            options.poles is None or len(options.poles) != model.n_places):
        raise OptionError(Named(f"{{gain}} place needs {{poles}} with {model.n_places} values, one per place",
                                "gain", "poles"), "poles")
    return model, names


def _fdeds_gain(model, options):
    """``gain_of(measured names, measured indices, mu0)``: L from an observer file, else designed
    on the linearised rule base at the first row's events."""
    from ..detect.fdeds_observer import design_fdeds_gain

    def gain_of(meas, idx, mu0):
        if options.observer is not None:
            from ..spec.observer import load_observer

            target = ObserverTarget(name=model.name, states=model.places, measured=tuple(meas))
            return np.asarray(load_observer(options.observer, target).gain, dtype=np.float64)
        return design_fdeds_gain(model, idx, mu0, options.gain, options.poles)
    return gain_of


def _fdeds_residuals(spec, data, output, options, fmt, chunk_rows):
    """``method='fdeds'``: the event-based Luenberger observer of eq 5-11 over an FDEDS model
    (:func:`fddcli.detect.fdeds_observer.stream_fdeds_observer`), over the file chunk by chunk,
    or over the table in memory as one block, whose rows and observer data are returned."""
    import contextlib

    from ..detect.fdeds_observer import fdeds_data, stream_fdeds_observer

    model, names = _fdeds_options(spec, options)
    chunks = table_chunks(data, output is None, chunk_rows)
    blocks: list = []
    with contextlib.ExitStack() as stack:
        run = stream_fdeds_observer(model, iter(chunks), _fdeds_gain(model, options),
                                    (lambda columns, block: blocks.append(block)) if output is None else
                                    open_first_block(stack, output, fmt), names, options.states)
    if output is not None:
        return run
    table = chunks[0]
    obs = fdeds_data(model, table, names)
    meas = [model.places[i] for i in obs.measured]
    return ObserverResiduals(run.columns, blocks[0], table.file, model=model, observer=obs, measured=meas,
                             residuals=blocks[0][:, 1:1 + len(meas)])


@dataclass(frozen=True)
class ObserverTarget:
    """What an observer file names of the system it observes: a plant, or an FDEDS model's places."""

    name: str
    states: tuple
    measured: tuple


@dataclass(frozen=True)
class ObserverTraining:
    """A trained observer gain (``fdd observer train``): the target, the training's ``gain``,
    ``losses`` and ``converged``, and the observer file's text (``document``)."""

    target: object  # the built plant, or an ObserverTarget for an FDEDS model
    result: object  # fddcli.detect.observers training result: gain, losses, converged
    document: str


def train_observer(spec, data, *, epochs: int = 50, learning_rate: float = 1.0, tol: float = 1e-4,
                   init: str = "zero", measured: Sequence[str] | str | None = None,
                   progress: Callable | None = None) -> ObserverTraining:
    """Train the constant gain L of the observer of eq 5-7 (eq 5-11 for an FDEDS model) by steepest
    descent on the squared output error (eqs 5-8, 5-9); ``progress(epoch, loss)`` after each epoch."""
    from ..resources import spec_path
    from ..spec.document import load_spec
    from ..spec.observer import observer_yaml

    if init not in ("zero", "kalman"):
        raise OptionError(f"expected 'zero' or 'kalman', but found '{init}'", "init")
    if not learning_rate > 0:
        raise OptionError(f"expected a positive step, but found '{learning_rate}'", "learning_rate")
    loaded = load_spec(spec_path(spec), expected=("plant", "fdeds"))
    report = progress or (lambda k, loss: None)
    if loaded.kind == "fdeds":
        target, res = _train_fdeds(loaded, as_table(data), measured, init, learning_rate, epochs, tol, report)
    else:
        from ..detect.observers import design_gain, train_gain
        from ..detect.residuals import signals_from_table
        from ..plants.build import build

        if measured is not None:
            raise OptionError(Named("{measured} applies to an fdeds model only; a plant declares its measured "
                                    "outputs", "measured"), "measured")
        target = build(loaded.model, loaded.smap)
        sig = signals_from_table(target, as_table(data))
        gain0 = (design_gain(target, "kalman") if init == "kalman"
                 else np.zeros((len(target.states), len(target.measured))))
        res = train_gain(target, sig, gain0, learning_rate, epochs, tol, report=report)
    return ObserverTraining(target=target, result=res,
                            document=observer_yaml(target, res.gain, "trained", res.losses, learning_rate,
                                                   res.converged))


def _train_fdeds(loaded, table, measured, init, learning_rate, epochs, tol, report):
    """The FDEDS branch: the observer file's target (name, places, measured places) and the training."""
    from ..des.model import lower
    from ..detect.fdeds_observer import check_measured, design_fdeds_gain, fdeds_data, train_fdeds_gain

    model = lower(loaded)
    names = None
    if measured is not None:
        given = measured.split(",") if isinstance(measured, str) else list(measured)
        try:
            names = check_measured(model, [m.strip() for m in given if m.strip()])
        except ValueError as exc:
            raise OptionError(exc.args[0], "measured") from None
    obs = fdeds_data(model, table, names)
    gain0 = (design_fdeds_gain(model, obs.measured, obs.mu[0]) if init == "kalman"
             else np.zeros((model.n_places, obs.measured.size)))
    target = ObserverTarget(name=model.name, states=tuple(model.places),
                            measured=tuple(model.places[i] for i in obs.measured))
    return target, train_fdeds_gain(model, obs, gain0, learning_rate, epochs, tol, report)
