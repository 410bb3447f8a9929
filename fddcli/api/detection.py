"""Residuals of a modelled plant (``fdd residuals``): open loop, Luenberger observer, parity space, FDEDS observer."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Callable, Sequence

from ..errors import Named, OptionError
from ..data import Table
from .common import as_table, open_first_block
from .des import load_model
from .plants import load_plant


@dataclass(frozen=True, kw_only=True)
class ObserverResiduals(Table):
    """The residual table of the FDEDS observer (eq 5-11), with the model and the observer's data."""

    model: object
    observer: object  # fddcli.detect.fdeds_observer data: t, dt, mu, y, measured
    measured: list
    residuals: object  # (T, measured) r = y - ŷ


RESIDUAL_METHODS = ("model", "luenberger", "parity", "fdeds")


def residuals(plant, data, method: str = "model", *, observer: str | None = None, gain: str = "kalman",
              poles: Sequence[complex] | None = None, order: int = 2, raw: bool = False,
              measured: Sequence[str] | None = None, states: bool = False,
              q: Sequence[float] | None = None, r: Sequence[float] | None = None):
    """Residuals r = y − ŷ of a modelled plant from measured data (``fdd residuals``, sections 2.2.1, 6.2.1).

    ``method`` is 'model' (open loop), 'luenberger' (eqs 5-5/5-7), 'parity'
    (eqs 2-2/2-3) or 'fdeds' (eq 5-11; ``plant`` is then an FDEDS model).
    ``q``, ``r``: the diagonals of the Kalman design's Q (one per state) and R (one per measured
    output) in the plant's units (default: scaled from the plant,
    :func:`fddcli.detect.observers.default_gain`).

    Returns
    -------
    fddcli.data.Table
        'time' and one column per residual ('r.<output>', or 'r.parity<i>').
    """
    import numpy as np

    from ..detect.observers import run_observer
    from ..detect.residuals import normalise, open_loop, parity_residuals, signals_from_table

    _check_residual_options(method, gain)
    if method == "fdeds":
        return _fdeds_residuals(plant, data, observer, gain, poles, measured, states)
    plant = load_plant(plant)
    _check_poles(plant, method, observer, gain, poles)
    _check_weights(plant, method, observer, gain, q, r)
    table = as_table(data)
    sig = signals_from_table(plant, table)
    if method == "parity":
        r = parity_residuals(plant, sig, order, table.file)
        names = [f"r.parity{i + 1}" for i in range(r.shape[0])]
    else:
        if method == "model":
            y_hat = open_loop(plant, sig)
        else:
            _, y_hat = run_observer(plant, sig, _luenberger_gain(plant, observer, gain, poles, q, r))
        r = sig.y - y_hat
        if not raw:
            r = normalise(r, plant)
        names = [f"r.{m}" for m in plant.measured]
    return Table(("time", *names), np.vstack([sig.t[None, :], r]).T, table.file)


def _check_residual_options(method: str, gain: str) -> None:
    from ..detect.observers import GAIN_METHODS

    if method not in RESIDUAL_METHODS:
        raise OptionError(f"expected 'model', 'luenberger', 'parity' or 'fdeds', but found '{method}'", "method")
    if gain not in GAIN_METHODS:
        raise OptionError(f"expected 'kalman' or 'place', but found '{gain}'", "gain")


def _check_poles(plant, method, observer, gain, poles) -> None:
    if method == "luenberger" and observer is None and gain == "place" and (
            poles is None or len(poles) != len(plant.states)):
        raise OptionError(Named(f"{{gain}} place needs {{poles}} with {len(plant.states)} values, one per state",
                                "gain", "poles"), "poles")


def _check_weights(plant, method, observer, gain, q, r) -> None:
    """``q`` and ``r``: positive numbers, one per state and one per measured output, for a designed
    Kalman gain only."""
    for values, name, count, what in ((q, "q", len(plant.states), "state"),
                                      (r, "r", len(plant.measured), "measured output")):
        if values is None:
            continue
        if method != "luenberger" or observer is not None or gain != "kalman":
            raise OptionError(Named(f"{{{name}}} weighs the Kalman gain of {{method}} luenberger {{gain}} kalman "
                                    "(without {observer})", name, "method", "gain", "observer"), name)
        if len(values) != count or not all(v > 0 for v in values):
            raise OptionError(Named(f"{{{name}}} needs {count} positive values, one per {what}, but found "
                                    f"{', '.join(f'{v:g}' for v in values)}", name), name)


def _luenberger_gain(plant, observer, gain, poles, q=None, r=None):
    """The observer gain L (n, q): from an observer file (``fdd observer train``), else designed."""
    import numpy as np

    from ..detect.observers import design_gain

    if observer is not None:
        from ..spec.observer import load_observer

        return np.asarray(load_observer(observer, plant).gain, dtype=np.float64)
    return design_gain(plant, gain, poles, q, r)


def write_residuals(plant, data, output=None, *, method: str = "model", observer: str | None = None,
                    gain: str = "kalman", poles: Sequence[complex] | None = None, order: int = 2, raw: bool = False,
                    measured: Sequence[str] | None = None, states: bool = False, fmt: str | None = None,
                    chunk_rows: int = 65536, q: Sequence[float] | None = None, r: Sequence[float] | None = None):
    """Residuals (``fdd residuals``) of ``data`` written to ``output`` (a path, or ``None``/``-``
    for stdout, in format ``fmt``) as they are computed; the options are :func:`residuals`' own.

    Streamed in bounded memory, the one pass's numbers bit for bit:

    * ``model`` and ``luenberger`` of a continuous plant (:mod:`fddcli.detect.open_loop`,
      :func:`fddcli.detect.observers.stream_observer`): a CSV or TSV file directly, standard
      input and compressed or binary tables after spooling them to disk
      (:mod:`fddcli.data.spool`), since the solver needs the horizon's end first;
    * ``fdeds`` (:func:`fddcli.detect.fdeds_observer.stream_fdeds_observer`), from any input;
    * ``parity``, from a spool read twice: its times first (the sampling step is their median).

    Computed in one pass (:func:`residuals`) and then written: the open loop of a scenario with
    faults, disturbances or breakpoints, and the open loop or observer of a discrete or network
    plant.

    Returns
    -------
    fddcli.detect.residuals.ResidualRun
        The columns written, the number of samples, the largest |r| of each residual, the
        plant's name (and the FDEDS observer's step).
    """
    from ..data import iter_table_chunks
    from ..data.spool import Spool
    from ..detect.open_loop import plain_end, plain_text, plan, spoolable

    _check_residual_options(method, gain)
    if method == "fdeds":
        return _write_fdeds_residuals(plant, data, output, observer, gain, poles, measured, states, fmt, chunk_rows)
    loaded = load_plant(plant)
    _check_poles(loaded, method, observer, gain, poles)
    _check_weights(loaded, method, observer, gain, q, r)

    def one_pass(d):
        return _one_pass_residuals(loaded, d, output, method, observer, gain, poles, order, raw, fmt, chunk_rows,
                                   q, r)

    if not isinstance(data, (str, os.PathLike)):
        return one_pass(data)
    if method == "parity":
        return _write_parity(loaded, os.fspath(data), output, order, one_pass, fmt, chunk_rows)
    if not spoolable(loaded):
        return one_pass(data)
    if method == "model":
        def ready(columns, t_end):
            return plan(loaded, columns, t_end)
    else:
        from ..detect.residuals import signal_columns

        L = _luenberger_gain(loaded, observer, gain, poles, q, r)
        need = set(signal_columns(loaded))

        def ready(columns, t_end):  # missing columns: the one pass names them
            return (L, t_end) if need <= set(columns) else None

    def stream(how, chunks, file):
        return _stream_residuals(loaded, method, how, chunks, file, output, raw, fmt, chunk_rows)

    path = os.fspath(data)
    if plain_text(path):  # its end is read from its tail
        end = plain_end(path)
        how = None if end is None else ready(*end)
        return one_pass(path) if how is None else stream(how, iter_table_chunks(path, chunk_rows), path)
    with Spool(path, chunk_rows) as spool:  # its last row gives the horizon's end
        how = ready(spool.columns, float(spool.last[spool.columns.index("time")])) if (
            "time" in spool.columns) else None
        return one_pass(spool.table()) if how is None else stream(how, spool.chunks(chunk_rows), spool.file)


def _write_parity(loaded, path, output, order, one_pass, fmt, chunk_rows):
    """Parity residuals (eq. 2-3) streamed from a spool: a first pass over its times gives the
    sampling step (their median, as in the one pass), the second computes and writes."""
    import contextlib

    import numpy as np

    from ..data.spool import Spool
    from ..detect.residuals import (ParityStream, ResidualRun, check_parity_plant, signal_columns, time_steps,
                                    uniform_step)

    with Spool(path, chunk_rows) as spool:
        if not set(signal_columns(loaded)) <= set(spool.columns):
            return one_pass(spool.table())  # it names what is missing
        rows, counts = time_steps(spool.chunks(chunk_rows), spool.file)
        check_parity_plant(loaded, spool.file)
        if loaded.dt is None and counts is None:
            return one_pass(spool.table())  # too many distinct steps to take their median in bounded memory
        dt = loaded.dt if loaded.dt is not None else uniform_step(counts, spool.file)
        stream = ParityStream(loaded, dt, order, rows, spool.file)
        names = ("time", *(f"r.parity{i + 1}" for i in range(stream.relations)))
        peak = np.full(stream.relations, -np.inf)
        with contextlib.ExitStack() as stack:
            write = open_first_block(stack, output, fmt)
            for chunk in spool.chunks(chunk_rows):
                r = stream.push(chunk.select(list(loaded.inputs)).T, chunk.select(list(loaded.measured)).T)
                if np.isfinite(r).any():
                    np.fmax(peak, np.nanmax(np.abs(r), axis=1), out=peak)
                write(names, np.vstack([chunk.column("time")[None, :], r]).T)
    return ResidualRun(names, rows, tuple(float(v) for v in peak), loaded.name)


def _one_pass_residuals(loaded, data, output, method, observer, gain, poles, order, raw, fmt, chunk_rows,
                        q=None, r=None):
    import numpy as np

    from ..data import write_table
    from ..detect.residuals import ResidualRun

    table = residuals(loaded, data, method, observer=observer, gain=gain, poles=poles, order=order, raw=raw,
                      q=q, r=r)
    write_table(list(table.columns), table.data, output, fmt, chunk_rows=chunk_rows)
    r = table.data[:, 1:].T
    peak = tuple(float(v) for v in np.nanmax(np.abs(r), axis=1)) if r.size else ()
    return ResidualRun(tuple(table.columns), int(table.data.shape[0]), peak, loaded.name)


def _stream_residuals(loaded, method, how, chunks, file, output, raw, fmt, chunk_rows):
    import contextlib

    from ..detect.observers import stream_observer
    from ..detect.open_loop import stream_open_loop
    from ..detect.residuals import ResidualRun

    names = ("time", *(f"r.{m}" for m in loaded.measured))
    with contextlib.ExitStack() as stack:
        opened = open_first_block(stack, output, fmt)

        def write(block):
            opened(names, block)

        if method == "model":
            run, at_point, t_end = how
            samples, peak = stream_open_loop(at_point, run, t_end, iter(chunks), file, raw, write, chunk_rows)
        else:
            gain, t_end = how
            samples, peak = stream_observer(loaded, gain, t_end, iter(chunks), file, raw, write, chunk_rows)
    return ResidualRun(names, samples, peak, loaded.name)


def _fdeds_options(spec, observer, gain, poles, measured):
    """The FDEDS model and the ``--measured`` places, checked before any data is read."""
    model = load_model(spec, kinds=("fdeds",))
    names = None
    if measured is not None:
        from ..detect.fdeds_observer import check_measured

        try:
            names = check_measured(model, list(measured))
        except ValueError as exc:
            raise OptionError(exc.args[0], "measured") from None
    if observer is None and gain == "place" and (poles is None or len(poles) != model.n_places):
        raise OptionError(Named(f"{{gain}} place needs {{poles}} with {model.n_places} values, one per place",
                                "gain", "poles"), "poles")
    return model, names


def _fdeds_gain(model, observer, gain, poles):
    """``gain_of(measured names, measured indices, mu0)``: L from an observer file, else designed
    on the linearised rule base at the first row's events."""
    import numpy as np

    from ..detect.fdeds_observer import design_fdeds_gain

    def gain_of(meas, idx, mu0):
        if observer is not None:
            from types import SimpleNamespace

            from ..spec.observer import load_observer

            target = SimpleNamespace(name=model.name, states=model.places, measured=tuple(meas))
            return np.asarray(load_observer(observer, target).gain, dtype=np.float64)
        return design_fdeds_gain(model, idx, mu0, gain, poles)
    return gain_of


def _write_fdeds_residuals(spec, data, output, observer, gain, poles, measured, states, fmt, chunk_rows):
    import contextlib

    from ..data import iter_table_chunks
    from ..detect.fdeds_observer import stream_fdeds_observer

    model, names = _fdeds_options(spec, observer, gain, poles, measured)
    chunks = iter_table_chunks(str(data), chunk_rows) if isinstance(data, (str, os.PathLike)) else [as_table(data)]
    with contextlib.ExitStack() as stack:
        return stream_fdeds_observer(model, iter(chunks), _fdeds_gain(model, observer, gain, poles),
                                     open_first_block(stack, output, fmt), names, states)


def _fdeds_residuals(spec, data, observer, gain, poles, measured, states):
    """``method='fdeds'``: the event-based Luenberger observer of eq 5-11 over an FDEDS model, the
    stream (:func:`fddcli.detect.fdeds_observer.stream_fdeds_observer`) fed the table as one block."""
    from ..detect.fdeds_observer import fdeds_data, stream_fdeds_observer

    model, names = _fdeds_options(spec, observer, gain, poles, measured)
    table = as_table(data)
    blocks = []
    run = stream_fdeds_observer(model, iter([table]), _fdeds_gain(model, observer, gain, poles),
                                lambda columns, block: blocks.append(block), names, states)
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
    import numpy as np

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
    import numpy as np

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
