"""fdd as a library: every command's work as a function with a typed result.

Each function accepts paths (or a shipped spec's name) or already-loaded
objects, raises :class:`~fddcli.errors.FddError` subclasses like the command
line does, and returns a frozen model whose ``to_dict()`` is exactly what the
matching command prints with ``--json`` (:mod:`fddcli.api.results`). The
commands in :mod:`fddcli.cli` parse their options, call one of these and emit
the result. ``import fddcli`` re-exports them lazily (docs/api.md).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Callable, Sequence

from ..errors import DataError, OptionError, UsageError, did_you_mean
from ..io import Table
from ..resources import spec_path
from .results import (
    AdequacyDoc, AlphaBeta, AlphaBetaRow, Abstraction, Contribution, CostPoint, Detection, Diagnosis,
    EstimatedFault, Evaluation, Extraction, FirstAlarm, GammaDelta, GammaDeltaRow, Identification, Inversion,
    IsolatedFault, IssueDoc, Lasso, MonitorSummary, NoiseDoc, Observability, Onset, OutputRange, PlaceSummary,
    PlantReport, Root, RuleFileReport, RuleSetSummary, RulesCheck, SelfLoop, Start, TransitionEntry, Trigger,
    Uncertainty, VarianceRow, Verdict, Witness,
)

__all__ = [
    "load_rules", "check_rules", "evaluate", "load_plant", "describe_plant", "simulate", "residuals",
    "fit_monitor", "load_monitor", "monitor_summary", "monitor", "identify", "invert", "load_model", "evolve",
    "abstract", "observability", "alpha_beta", "diagnosability", "load_diagnoser", "diagnose", "extraction",
    "reproduce", "reproduction_document", "read_table", "write_residuals", "write_simulation",
]

COMPOSITIONS = ("max-min", "max-product")


def _loaded(obj) -> bool:
    """True for an already-loaded object, False for a path or a shipped spec's name."""
    return not isinstance(obj, (str, os.PathLike))


def _name(obj, default: str) -> str:
    """How a document names an input: the path as given, else ``default`` for a loaded object."""
    return os.fspath(obj) if isinstance(obj, (str, os.PathLike)) else default


def _table(data):
    """A :class:`fddcli.io.Table` from a path, '-', a Table, or (columns, array)."""
    from ..io import read_table

    if isinstance(data, Table):
        return data
    if isinstance(data, tuple) and len(data) == 2:
        import numpy as np

        cols, arr = data
        return Table(tuple(cols), np.asarray(arr, dtype=np.float64), "<array>")
    return read_table(str(data))


@dataclass(frozen=True, kw_only=True)
class ObserverResiduals(Table):
    """The residual table of the FDEDS observer (eq 5-11), with the model and the observer's data."""

    model: object
    observer: object  # fddcli.detect.fdeds_observer data: t, dt, mu, y, measured
    measured: list
    residuals: object  # (T, measured) r = y - ŷ


@dataclass(frozen=True, kw_only=True)
class Evolution(Table):
    """The state table of a model run over events, with the model and the steps where every place is 0."""

    model: object
    dead: object  # indices k (0-based, after q0) of all-zero states


def read_table(path: str):
    """Read a CSV with a header row ('-' for stdin) into a :class:`fddcli.io.Table`."""
    return _table(path)


# --- fuzzy rule bases ---------------------------------------------------------------------------------

def pick_system(checked: dict, kind: str | None, file: str):
    """The checked system ``kind`` names: default the only one, else ``fdes``; UsageError otherwise."""
    names = ", ".join(f"'{k}'" for k in checked)
    if kind is None:
        if len(checked) == 1:
            return next(iter(checked.values()))
        if "fdes" in checked:
            return checked["fdes"]
        raise UsageError(f"'{file}' holds several rule sets ({names}); choose one with --system")
    if kind not in checked:
        raise UsageError(f"no rule set '{kind}' in '{file}'{did_you_mean(kind, checked)}; expected one of {names}")
    return checked[kind]


#: loaded specs by (what, real path, mtime, size, option) while a fleet runs (None: no reuse)
_LOADED: dict[tuple, object] | None = None


def keep_loaded(on: bool) -> None:
    """Reuse loaded rule bases, diagnosers and monitors (``on``), or forget them and stop reusing.

    A fleet turns this on for the assets of one job, so each worker loads and
    compiles a spec once; single commands never reuse (a spec a diagnoser
    includes may change between two runs without its own file changing).
    """
    global _LOADED
    _LOADED = {} if on else None


def _memo(what: str, path: str, option, build):
    """``build()``, or while :func:`keep_loaded` is on, the object built before from the same file version."""
    if _LOADED is None:
        return build()
    try:
        st = os.stat(path)
    except OSError:
        return build()  # the loader reports the missing file in its own words
    key = (what, os.path.realpath(path), st.st_mtime_ns, st.st_size, option)
    if key not in _LOADED:
        _LOADED[key] = build()
    return _LOADED[key]


def load_rules(path, system: str | None = None):
    """Load, check and compile a rule base (YAML ``kind: fuzzy``, MATLAB .fis or fuzzylite .fll).

    Parameters
    ----------
    path : str or Path
        The rule file, or the name of a shipped spec (``"motor_winding"``).
    system : str, optional
        The rule set to compile when the file holds several (default: the only
        one, else ``fdes``).

    Returns
    -------
    fddcli.compile.program.CompiledSystem
        ``.input_names``, ``.output_names`` and ``.evaluate(X)``: inputs
        (n, len(input_names)) to outputs (n, len(output_names)).
    """
    from ..check import check_fuzzy, load_fuzzy
    from ..fl.program import compile_any

    if _loaded(path):
        return path
    path = spec_path(path)

    def build():
        loaded = load_fuzzy(path)
        return compile_any(pick_system(check_fuzzy(loaded), system, path), loaded.smap.span)

    return _memo("rules", path, system, build)


def _rule_file_report(path: str) -> RuleFileReport:
    from ..check import check_fuzzy, load_fuzzy
    from ..errors import SpecError

    issues, model, checked, error = [], None, {}, None
    try:
        loaded = load_fuzzy(spec_path(path))
        model = loaded.model
        checked = check_fuzzy(loaded)
    except SpecError as exc:
        issues, error = [IssueDoc.of(i) for i in exc.issues], exc
    systems, inputs, outputs, rules = [], [], [], 0
    if model is not None:
        for name, system in model.systems.items():
            ins = [v.name for v in system.inputs]
            outs = [v.name for v in system.outputs]
            n = len(checked[name].rules) + sum(len(b) for b in checked[name].blocks) if name in checked else 0
            systems.append(RuleSetSummary(name=name, inputs=ins, outputs=outs, rules=n))
            inputs += [v for v in ins if v not in inputs]
            outputs += [v for v in outs if v not in outputs]
            rules += n
    return RuleFileReport(path=path, valid=error is None, issues=issues, inputs=inputs, outputs=outputs,
                          rules=rules, systems=systems, error=error)


def check_rules(paths: Sequence[str]) -> RulesCheck:
    """Validate rule files (``fdd rules check``); each report's ``.error`` is its SpecError or None."""
    return RulesCheck(files=[_rule_file_report(str(p)) for p in paths])


def evaluate(rules, data, kind: str | None = None) -> Evaluation:
    """Evaluate a rule base over every row of a table (``fdd eval``).

    When no rule fires for an output it takes the midpoint of the output's
    range (MATLAB's evalfis); ``no_rule_fired`` counts those samples.  A
    fuzzylite-semantics engine leaves such outputs NaN (or its ``default``):
    ``no_rule_fired`` then counts samples with a NaN output, and the ranges
    are over the defined values.
    """
    name = _name(rules, "<rules>")
    program = load_rules(rules, kind)
    table = _table(data)
    X = table.select(program.input_names)
    Y, missing = program.evaluate_counted(X)
    from ..compile.stream import EvalSummary

    run = EvalSummary()  # the summary evaluate_stream keeps, so both give the same document
    run.add(Y, missing)
    return Evaluation(
        rules=name, kind=program.name, samples=int(X.shape[0]), inputs=list(program.input_names),
        outputs={n: OutputRange(**v) for n, v in run.outputs(program.output_names).items()},
        no_rule_fired=missing, X=X, Y=Y, output_names=tuple(program.output_names), n_rules=program.ir.n_rules,
        semantics="fuzzylite" if program.__class__.__name__ == "FlSystem" else "matlab")


def evaluate_stream(rules, data, output=None, write: bool = True, *, kind: str | None = None,
                    fmt: str | None = None, chunk_rows: int = 65536, follow: bool = False) -> Evaluation:
    """:func:`evaluate` chunk by chunk, writing inputs and outputs to ``output`` as it goes (``fdd eval``).

    Memory does not grow with the input; the result has no ``X``/``Y`` arrays.
    """
    from ..compile.stream import evaluate_stream as _stream

    name = _name(rules, "<rules>")
    program = load_rules(rules, kind)
    run = _stream(program, data, output, write, fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    return Evaluation(
        rules=name, kind=program.name, samples=run.samples, inputs=list(program.input_names),
        outputs={n: OutputRange(**v) for n, v in run.outputs(program.output_names).items()},
        no_rule_fired=run.missing, output_names=tuple(program.output_names), n_rules=program.ir.n_rules)


# --- plants -------------------------------------------------------------------------------------------

def load_plant(path_or_name):
    """Load, check and compile a plant spec: a path or a shipped spec's name (``"quadruple_tank"``)."""
    from ..plants import load_plant as _load

    if _loaded(path_or_name):
        return path_or_name
    return _load(spec_path(path_or_name))


def describe_plant(plant) -> PlantReport:
    """States, inputs, outputs, parameters, equilibrium, linearisation and ranks (``fdd plant check``)."""
    from ..plants.inspect import describe

    return PlantReport(**describe(load_plant(plant)))


SOLVERS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def simulate(plant, scenario: str | None = None, seed: int = 0, duration: float | None = None, *,
             dt: float | None = None, noise: bool = True, method: str | None = None, rtol: float | None = None,
             atol: float | None = None, max_step: float | None = None, progress: Callable | None = None):
    """Simulate a plant under a scenario (``fdd simulate``).

    Returns
    -------
    fddcli.simulate.Trajectory
        Labelled arrays with time on the last axis; ``.columns()`` and ``.to_csv()``.
    """
    from ..simulate import simulate as _simulate

    plant = load_plant(plant)
    scenario = _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step)
    kw = {} if progress is None else {"progress": progress}
    return _simulate(plant, scenario, duration=duration, dt=dt, seed=seed, noise=noise, method=method, rtol=rtol,
                     atol=atol, max_step=max_step, **kw)


def write_simulation(plant, scenario: str | None = None, output=None, *, seed: int = 0,
                     duration: float | None = None, dt: float | None = None, noise: bool = True,
                     method: str | None = None, rtol: float | None = None, atol: float | None = None,
                     max_step: float | None = None, fmt: str | None = None, chunk_rows: int = 65536,
                     progress: Callable | None = None):
    """:func:`simulate`, its rows written to ``output`` (a path, or ``None``/``-`` for stdout, in
    format ``fmt``) a block at a time (``fdd simulate``). A continuous plant is stepped and
    written in memory bounded by the block, the one pass's rows bit for bit
    (:mod:`fddcli.simulate_stream`); discrete and network plants and scenarios with input
    disturbances are simulated in one pass, then written.

    Returns
    -------
    fddcli.simulate_stream.SimulationRun
        The columns and the number of samples written.
    """
    import contextlib

    from ..simulate_stream import BLOCK_ROWS, run_simulation

    plant = load_plant(plant)
    scenario = _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step)
    with contextlib.ExitStack() as stack:
        return run_simulation(plant, scenario, _first_block_opens(stack, output, fmt), seed=seed, duration=duration,
                              dt=dt, noise=noise, method=method, rtol=rtol, atol=atol, max_step=max_step,
                              progress=progress, block_rows=min(chunk_rows, BLOCK_ROWS))


def _check_simulation(plant, scenario, method, duration, dt, rtol, atol, max_step) -> str:
    """The scenario's name (``nominal`` by default), the options checked (exit 2)."""
    scenario = "nominal" if scenario is None else scenario
    if method is not None and method not in SOLVERS:
        raise UsageError(f"unknown solver '{method}'; expected one of {', '.join(SOLVERS)}")
    for name, v in (("--duration", duration), ("--dt", dt), ("--rtol", rtol), ("--atol", atol),
                    ("--max-step", max_step)):
        if v is not None and not v > 0:
            raise UsageError(f"{name} must be positive, but found '{v}'")
    if scenario not in plant.scenarios:
        raise UsageError(f"unknown scenario '{scenario}'{did_you_mean(scenario, plant.scenarios)}; "
                         f"the spec has {', '.join(repr(s) for s in plant.scenarios)}")
    return scenario


RESIDUAL_METHODS = ("model", "luenberger", "parity", "fdeds")


def residuals(plant, data, method: str = "model", *, observer: str | None = None, gain: str = "kalman",
              poles: Sequence[complex] | None = None, order: int = 2, raw: bool = False,
              measured: Sequence[str] | None = None, states: bool = False):
    """Residuals r = y − ŷ of a modelled plant from measured data (``fdd residuals``, sections 2.2.1, 6.2.1).

    ``method`` is 'model' (open loop), 'luenberger' (eqs 5-5/5-7), 'parity'
    (eqs 2-2/2-3) or 'fdeds' (eq 5-11; ``plant`` is then an FDEDS model).

    Returns
    -------
    fddcli.io.Table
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
    table = _table(data)
    sig = signals_from_table(plant, table)
    if method == "parity":
        r = parity_residuals(plant, sig, order, table.file)
        names = [f"r.parity{i + 1}" for i in range(r.shape[0])]
    else:
        if method == "model":
            y_hat = open_loop(plant, sig)
        else:
            _, y_hat = run_observer(plant, sig, _luenberger_gain(plant, observer, gain, poles))
        r = sig.y - y_hat
        if not raw:
            r = normalise(r, plant)
        names = [f"r.{m}" for m in plant.measured]
    return Table(("time", *names), np.vstack([sig.t[None, :], r]).T, table.file)


def _check_residual_options(method: str, gain: str) -> None:
    from ..detect.observers import GAIN_METHODS

    if method not in RESIDUAL_METHODS:
        raise OptionError(f"expected 'model', 'luenberger', 'parity' or 'fdeds', but found '{method}'", "--method")
    if gain not in GAIN_METHODS:
        raise OptionError(f"expected 'kalman' or 'place', but found '{gain}'", "--gain")


def _check_poles(plant, method, observer, gain, poles) -> None:
    if method == "luenberger" and observer is None and gain == "place" and (
            poles is None or len(poles) != len(plant.states)):
        raise OptionError(f"--gain place needs --poles with {len(plant.states)} values, one per state", "--poles")


def _luenberger_gain(plant, observer, gain, poles):
    """The observer gain L (n, q): from an observer file (``fdd observer train``), else designed."""
    import numpy as np

    from ..detect.observers import design_gain

    if observer is not None:
        from ..spec.observer import load_observer

        return np.asarray(load_observer(observer, plant).gain, dtype=np.float64)
    return design_gain(plant, gain, poles)


def write_residuals(plant, data, output=None, *, method: str = "model", observer: str | None = None,
                    gain: str = "kalman", poles: Sequence[complex] | None = None, order: int = 2, raw: bool = False,
                    measured: Sequence[str] | None = None, states: bool = False, fmt: str | None = None,
                    chunk_rows: int = 65536):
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

    def one_pass(d):
        return _one_pass_residuals(loaded, d, output, method, observer, gain, poles, order, raw, fmt, chunk_rows)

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

        L = _luenberger_gain(loaded, observer, gain, poles)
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
            write = _first_block_opens(stack, output, fmt)
            for chunk in spool.chunks(chunk_rows):
                r = stream.push(chunk.select(list(loaded.inputs)).T, chunk.select(list(loaded.measured)).T)
                if np.isfinite(r).any():
                    np.fmax(peak, np.nanmax(np.abs(r), axis=1), out=peak)
                write(names, np.vstack([chunk.column("time")[None, :], r]).T)
    return ResidualRun(names, rows, tuple(float(v) for v in peak), loaded.name)


def _one_pass_residuals(loaded, data, output, method, observer, gain, poles, order, raw, fmt, chunk_rows):
    import numpy as np

    from ..data import write_table
    from ..detect.residuals import ResidualRun

    table = residuals(loaded, data, method, observer=observer, gain=gain, poles=poles, order=order, raw=raw)
    write_table(list(table.columns), table.data, output, fmt, chunk_rows=chunk_rows)
    r = table.data[:, 1:].T
    peak = tuple(float(v) for v in np.nanmax(np.abs(r), axis=1)) if r.size else ()
    return ResidualRun(tuple(table.columns), int(table.data.shape[0]), peak, loaded.name)


def _first_block_opens(stack, output, fmt):
    """``write(columns, block)``: the output table is opened with the first block, so a table
    failing in its first chunk writes nothing."""
    from ..data import open_table

    out = []

    def write(columns, block):
        if not out:
            out.append(stack.enter_context(open_table(output, list(columns), fmt)))
        out[0].write(block)
    return write


def _stream_residuals(loaded, method, how, chunks, file, output, raw, fmt, chunk_rows):
    import contextlib

    from ..detect.observers import stream_observer
    from ..detect.open_loop import stream_open_loop
    from ..detect.residuals import ResidualRun

    names = ("time", *(f"r.{m}" for m in loaded.measured))
    with contextlib.ExitStack() as stack:
        opened = _first_block_opens(stack, output, fmt)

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
            raise OptionError(str(exc), "--measured") from None
    if observer is None and gain == "place" and (poles is None or len(poles) != model.n_places):
        raise OptionError(f"--gain place needs --poles with {model.n_places} values, one per place", "--poles")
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
    chunks = iter_table_chunks(str(data), chunk_rows) if isinstance(data, (str, os.PathLike)) else [_table(data)]
    with contextlib.ExitStack() as stack:
        return stream_fdeds_observer(model, iter(chunks), _fdeds_gain(model, observer, gain, poles),
                                     _first_block_opens(stack, output, fmt), names, states)


def _fdeds_residuals(spec, data, observer, gain, poles, measured, states):
    """``method='fdeds'``: the event-based Luenberger observer of eq 5-11 over an FDEDS model."""
    import numpy as np

    from ..detect.fdeds_observer import fdeds_data, run_fdeds_observer

    model, names = _fdeds_options(spec, observer, gain, poles, measured)
    table = _table(data)
    obs = fdeds_data(model, table, names)
    meas = [model.places[i] for i in obs.measured]
    L = _fdeds_gain(model, observer, gain, poles)(meas, obs.measured, obs.mu[0])
    q_hat, y_hat = run_fdeds_observer(model, obs, L)
    r = obs.y - y_hat
    cols = ["time", *(f"r.{m}" for m in meas)]
    blocks = [obs.t[:, None], r]
    if states:
        cols += [f"q.{p}" for p in model.places]
        blocks.append(q_hat)
    return ObserverResiduals(tuple(cols), np.hstack(blocks), table.file, model=model, observer=obs, measured=meas,
                             residuals=r)


# --- PCA monitoring -------------------------------------------------------------------------------------

def fit_monitor(data, columns: Sequence[str] | None = None, lags: int = 1, components: int | None = None,
                variance: float | None = None, confidence: float = 0.99, spe_limit: str = "jackson-mudholkar"):
    """Fit a PCA monitor on normal operating data (``fdd pca fit``, section 2.4.3).

    Returns
    -------
    fddcli.detect.pca.PcaModel
        Its YAML text is :func:`fddcli.detect.pca.monitor_yaml`; ``spe_limit_method``
        says 'box' when the Jackson-Mudholkar limit was undefined.
    """
    from ..detect.pca import fit_monitor as _fit
    from ..spec.monitor import SPE_LIMIT_METHODS

    if components is not None and variance is not None:
        raise OptionError("give either --components or --variance, not both", "--variance")
    if variance is not None and not 0.0 < variance <= 1.0:
        raise OptionError(f"expected a fraction in (0, 1], but found '{variance}'", "--variance")
    if not 0.0 < confidence < 1.0:
        raise OptionError(f"expected a level in (0, 1), but found '{confidence}'", "--confidence")
    if spe_limit not in SPE_LIMIT_METHODS:
        raise OptionError(f"expected 'jackson-mudholkar' or 'box', but found '{spe_limit}'", "--spe-limit")
    table = _table(data)
    names = list(columns) if columns is not None else None
    if names is None:
        names = [c for c in table.columns if c != "time"]
        if not names:
            raise DataError("the file has no column to monitor besides 'time'", table.file, 1)
    y = table.select(names)
    known = tuple(c for c in table.columns if c not in names)
    return _fit(y, names, lags, components, None if components is not None else (variance or 0.8),
                confidence, spe_limit, table.file, known)


def load_monitor(path):
    """A PCA monitor written by ``fdd pca fit`` (or an already-loaded PcaModel)."""
    from ..detect.pca import model_from_spec
    from ..spec.monitor import load_monitor as _load

    if _loaded(path):
        return path
    path = spec_path(path)
    return _memo("monitor", path, None, lambda: model_from_spec(_load(path)))


def monitor_summary(monitor) -> MonitorSummary:
    """A monitor's settings and variance table like the thesis' Table 3.1 (``fdd pca show``)."""
    from ..detect.pca import variance_table

    name = _name(monitor, "<monitor>")
    model = load_monitor(monitor)
    rows = variance_table(model.eigenvalues)
    return MonitorSummary(
        monitor=name, columns=list(model.columns), lags=model.lags, samples=model.samples,
        components=model.components, rank=model.rank, confidence=model.confidence, t2_limit=model.t2_limit,
        spe_limit=model.spe_limit, spe_limit_method=model.spe_limit_method,
        table=[VarianceRow(pc=int(r[0]), eigenvalue=float(r[1]), variance=float(r[2]), cumulative=float(r[3]))
               for r in rows])


def _check_monitor_columns(header: tuple[str, ...], model, file: str) -> list[int]:
    missing = [c for c in model.columns if c not in header]
    if missing:
        raise DataError(f"missing column{'s' if len(missing) > 1 else ''} "
                        f"{', '.join(repr(c) for c in missing)} that the monitor needs", file, 1)
    known = set(model.columns) | set(model.known_columns) | {"time"}
    unknown = [c for c in header if c not in known]
    if unknown:
        raise DataError(f"unknown column{'s' if len(unknown) > 1 else ''} {', '.join(repr(c) for c in unknown)}: "
                        f"the monitor was fitted on {', '.join(repr(c) for c in model.columns)}"
                        + (f" (ignoring {', '.join(repr(c) for c in model.known_columns)})"
                           if model.known_columns else ""), file, 1)
    return [header.index(c) for c in model.columns]


def monitor(monitor, data, statistic: str = "either", persist: int = 1, *, chunk_rows: int = 65536,
            out=None, output=False, fmt: str | None = None, follow: bool = False) -> Detection:
    """Stream data through a PCA monitor (``fdd detect``, section 2.4.3.2).

    ``data`` is a path or '-' (read ``chunk_rows`` rows at a time), a Table or
    (columns, array). Per-sample Hotelling T², SPE, their limits and an alarm,
    written chunk by chunk to ``output`` (a path, ``None`` for stdout; ``False``:
    nothing) in ``fmt``, or to ``out`` (a text stream) as CSV.
    """
    from ..data import iter_table_chunks
    from ..detect.pca import contributions
    from ..detect.stream import STATISTICS, MonitorStream, stream_detect

    if statistic not in STATISTICS:
        raise OptionError(f"expected 't2', 'spe', 'either' or 'both', but found '{statistic}'", "--statistic")
    name = _name(monitor, "<monitor>")
    model = load_monitor(monitor)
    stream = MonitorStream(model, statistic, persist)
    chunks = ([_table(data)] if not isinstance(data, (str, os.PathLike))
              else iter_table_chunks(str(data), chunk_rows, follow=follow))
    run = stream_detect(stream, chunks, out if out is not None else output, fmt, follow,
                        lambda header, file: _check_monitor_columns(header, model, file))
    file = run.file if run.file is not None else _name(data, "<table>")
    evaluated = max(stream.samples - model.lags + 1, 0)
    rate = stream.alarms / evaluated if evaluated else 0.0
    first = None
    if stream.first_alarm is not None:
        fa = stream.first_alarm
        contrib = {k: [Contribution(**c) for c in v] for k, v in contributions(fa.row, model).items()}
        first = FirstAlarm(sample=fa.sample, time=run.first_time, t2=fa.t2, spe=fa.spe, contributions=contrib)
    return Detection(data=file, monitor=name, statistic=statistic, persist=persist, samples=stream.samples,
                     evaluated=evaluated, alarms=stream.alarms, alarm_rate=rate, t2_limit=model.t2_limit,
                     spe_limit=model.spe_limit, first_alarm=first)


# --- fault estimation ------------------------------------------------------------------------------------

def _estimated(res, idx, a, extra: bool) -> EstimatedFault:
    from ..faults import fault_column

    j = idx[a.name]
    if extra:
        return EstimatedFault(name=a.name, column=fault_column(a.name), estimate=a.estimate, unit=a.unit,
                              percent=a.percent, degree=a.degree,
                              rank=a.rank, interval=[float(v) for v in res.interval[j, -1]],
                              spread=[float(v) for v in res.spread[j, -1]],
                              segments=[float(v) for v in res.values[j]],
                              interval_method=res.uncertainty["method"])
    return EstimatedFault(name=a.name, column=fault_column(a.name), estimate=a.estimate, unit=a.unit,
                          percent=a.percent, degree=a.degree, rank=a.rank, interval=[float(v) for v in res.interval[j]])


def identification_result(plant: str, res) -> Identification:
    """The typed result of :func:`fddcli.estimate.identify.identify` for ``plant``."""
    idx = {n: j for j, n in enumerate(res.names)}
    return Identification(
        plant=plant, fit=res.fit, signals=list(res.signals), window=[res.window[0], res.window[1]],
        trigger=None if res.trigger is None else Trigger(**res.trigger),
        segments=[[float(a), float(b)] for a, b in res.seg_times], converged=res.converged, cost=float(res.cost),
        substeps=res.substeps,
        starts=[Start(start=[float(v) for v in s.x0], estimate=[float(v) for v in s.x], cost=s.cost,
                      converged=s.converged, evaluations=s.nfev) for s in res.starts],
        faults=[_estimated(res, idx, a, True) for a in res.faults],
        adequate=None if res.adequacy is None else res.adequacy.adequate,
        adequacy=None if res.adequacy is None else AdequacyDoc(**res.adequacy.to_dict()),
        noise=None if res.noise is None else NoiseDoc(**res.noise.to_dict(res.signals)),
        uncertainty=Uncertainty(**res.uncertainty), onset=None if res.onset is None else Onset(**res.onset),
        initial_state=None if res.initial_state is None else dict(zip(res.signals, res.initial_state)),
        result=res)


def identify(plant, data, faults: Sequence[str] = (), *, window: str | tuple | None = None,
             trigger: float | None = None, length: float | None = None, segments: int = 1, starts: int = 5,
             seed: int = 0, bounds: Sequence[str] = (), normalize: bool = False, max_nfev: int = 100,
             progress: Callable | None = None, baseline: str | tuple | None = None, persistence: int = 3,
             fit_onset: bool = False) -> Identification:
    """Estimate each fault's size by system identification (``fdd identify``, eqs 2-17, 2-18).

    ``window`` and ``baseline`` are 'T0:T1' or (t0, t1); ``bounds`` 'FAULT=LO:HI' overrides.
    Without a window the trigger opens it: ``trigger`` (default 5) noise levels of the
    fault-free baseline for ``persistence`` samples; ``fit_onset`` estimates the onset.
    An unconverged result is returned (``converged`` False), not raised; whether the
    model explains the data is ``adequate``.
    """
    from ..estimate.pipeline import identify_spec

    p, res = identify_spec(spec_path(plant), lambda: _table(data), faults, window=window, trigger=trigger, length=length,
                           segments=segments, starts=starts, seed=seed, bounds=bounds, normalize=normalize,
                           max_nfev=max_nfev, progress=progress, baseline=baseline, persistence=persistence,
                           fit_onset=fit_onset)
    return identification_result(p.name, res)


def invert(plant, data, faults: Sequence[str] = (), *, measure: Sequence[str] = (), method: str | None = None,
           starts: int = 5, seed: int = 0) -> Inversion:
    """Estimate a static network plant's leaks with its inverse model (``fdd invert``, eqs 2-19 to 2-21)."""
    from ..estimate.pipeline import invert_plant

    p, table, res = invert_plant(lambda: load_plant(plant), lambda: _table(data), faults, measure=measure,
                                 method=method, starts=starts, seed=seed)
    idx = {n: j for j, n in enumerate(res.names)}
    out = Inversion(
        plant=p.name, rows=int(res.values.shape[0]), unknowns=res.unknowns, equations=res.equations, rank=res.rank,
        solver=res.method, measured=list(res.measured), converged=res.converged, cost=float(res.cost),
        starts=res.starts, unique=res.unique, rank_leak_free=res.rank_leak_free, suggested_measurement=res.suggestion,
        roots=[Root(row=r.row + 1, leaks={n: float(v) for n, v in zip(res.names, r.values)}, cost=r.cost,
                    chosen=r.chosen) for r in res.roots],
        faults=[_estimated(res, idx, a, False) for a in res.faults],
        adequate=None if res.adequacy is None else res.adequacy.adequate,
        adequacy=None if res.adequacy is None else AdequacyDoc(**res.adequacy.to_dict()), result=res, table=table)
    return out


# --- discrete-event models ---------------------------------------------------------------------------

def load_model(path, faults: Sequence[str] | None = None, unobservable: Sequence[str] | None = None, *,
               kinds: tuple[str, ...] | None = None):
    """A DES/FDES/FDEDS automaton from a .yaml spec, libFAUDES .gen or UMDES .fsm file.

    ``faults``/``unobservable`` override the file's fault and unobservable events.
    """
    from ..des.model import load_model as _load

    if _loaded(path):
        auto = path
    elif kinds is not None:
        from ..des.model import lower
        from ..spec.document import load_spec

        auto = lower(load_spec(spec_path(path), expected=kinds))
    else:
        auto = _load(spec_path(path))
    if faults is not None or unobservable is not None:
        try:
            auto = auto.with_overrides(None if faults is None else list(faults),
                                       None if unobservable is None else list(unobservable))
        except ValueError as exc:
            raise OptionError(str(exc), "--faults/--unobservable") from None
    return auto


def evolve(model, events, integrator: str | None = None, dt: float | None = None):
    """Run a model over an event sequence (``fdd des run``): the state after each event.

    ``events`` is a CSV path (or '-'): an 'event' column of names, or one
    membership column per event (and optionally 'time').

    Returns
    -------
    fddcli.io.Table
        'step', ('time',) and one column per place; row 0 is q0.
    """
    import numpy as np

    from ..des.run import read_events, simulate as _run

    if integrator is not None and integrator not in ("euler", "solve_ivp"):
        raise OptionError(f"expected 'euler' or 'solve_ivp', but found '{integrator}'", "--integrator")
    if dt is not None and not dt > 0:
        raise OptionError(f"expected a step length > 0, but found '{dt:g}'", "--dt")
    auto = load_model(model)
    mu, time, _ = read_events(str(events), auto)
    traj = _run(auto, auto.initial[None], mu[None], integrator, dt)[0]
    cols = ["step"] + list(auto.places)
    data = np.column_stack([np.arange(len(traj)), traj])
    if time is not None:
        cols.insert(1, "time")
        # row k + 1 is the state after the event at time[k]; row 0, the state just before the first
        # event, takes that event's time (an empty cell would break 'fdd des run | fdd observability -')
        data = np.column_stack([data[:, :1], np.concatenate([time[:1], time]), data[:, 1:]])
    return Evolution(tuple(cols), data, str(events), model=auto, dead=np.flatnonzero(traj[1:].max(axis=1) == 0))


def evolve_stream(model, events, output=None, integrator: str | None = None, dt: float | None = None, *,
                  fmt: str | None = None, chunk_rows: int = 65536, follow: bool = False):
    """:func:`evolve` chunk by chunk, writing each chunk's rows to ``output`` (``None``: stdout).

    Returns
    -------
    (Automaton, int or None)
        The model, and the first step from which every place has membership 0, if any.
    """
    from ..des.run import run_stream

    if integrator is not None and integrator not in ("euler", "solve_ivp"):
        raise OptionError(f"expected 'euler' or 'solve_ivp', but found '{integrator}'", "--integrator")
    if dt is not None and not dt > 0:
        raise OptionError(f"expected a step length > 0, but found '{dt:g}'", "--dt")
    auto = load_model(model)
    dead = run_stream(auto, str(events), output, integrator, dt, fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    return auto, dead


def abstract(model, rebuild: bool = False, method: str = "simulated", write: bool = False) -> Abstraction:
    """The discrete abstraction of a des spec compared with the thesis' Table 4.3 (``fdd des abstract``).

    ``method``: 'simulated' integrates eq 4-22 (or reads the stored result);
    'qualitative' builds the sign abstraction (``fddcli.des.two_tank.qualitative``);
    ``write`` only says that the caller will store the result (refused for 'qualitative').
    """
    from dataclasses import replace

    from ..des.model import lower
    from ..des.two_tank import compare_with_thesis, qualitative
    from ..spec.document import load_spec

    if method not in ("simulated", "qualitative"):
        raise OptionError(f"expected 'simulated' or 'qualitative', but found '{method}'", "--method")
    if method == "qualitative" and (write or rebuild):
        raise UsageError(f"'--{'write' if write else 'rebuild'}' concerns the simulated abstraction; "
                         "drop it or use '--method simulated'")
    path = spec_path(model)
    loaded = load_spec(path, expected=("des", "fdes", "fdeds"))
    auto = lower(loaded, rebuild=rebuild)
    abst = auto.extra.get("abstraction")
    if abst is None:
        raise UsageError(f"'{path}' has no 'abstraction' section to build")
    if method == "qualitative":
        abst = qualitative(loaded.model.abstraction, abst.places, abst.events)
        auto = replace(auto, dense=abst.structure, sparse=None)
    rows = compare_with_thesis(abst)
    agree = sum(r["agree"] for r in rows)
    loops = [SelfLoop(place=p, events=[abst.events[e] for e in range(len(abst.events)) if abst.stays[e, k]])
             for k, p in enumerate(abst.places) if abst.stays[:, k].any()]
    out = Abstraction(model=auto.name, composition=auto.composition, source=abst.origin, key=abst.key,
                      transitions=[TransitionEntry(from_=r["from"], to=r["to"], fdd=r["fdd"], thesis=r["thesis"],
                                                   agree=r["agree"]) for r in rows],
                      agree=agree, differ=len(rows) - agree, self_loops=loops, loaded=(loaded, auto, abst))
    return out


def observability(q, composition: str = "max-min", *, places: Sequence[str] | None = None, threshold: float = 0.5,
                  empty: str = "error") -> Observability:
    """Fuzzy observability degree per row (eq 4-31) of place memberships and its summary.

    ``q`` is a table (path, '-', Table) whose columns other than 'time' and
    'step' are places, or an array (rows, places). ``empty='nan'`` lets an
    all-zero row give NaN instead of a DataError.
    """
    import numpy as np

    from ..des.observability import fuzzy_observability

    if empty not in ("error", "nan"):
        raise OptionError(f"expected 'error' or 'nan', but found '{empty}'", "--empty")
    if composition not in COMPOSITIONS:
        raise OptionError(f"expected 'max-min' or 'max-product', but found '{composition}'", "--composition")
    if isinstance(q, np.ndarray):
        q = ([f"q{i + 1}" for i in range(q.shape[1])], q)
    table = _table(q)
    names = list(places) if places else [c for c in table.columns if c not in ("time", "step")]
    m = table.select(names)
    bad = np.argwhere((m < 0) | (m > 1))
    if len(bad):
        r, c = bad[0]
        raise DataError(f"membership '{m[r, c]:g}' of place '{names[c]}' is outside [0, 1]", table.file, int(r) + 2)
    fo = fuzzy_observability(m, composition)
    nan_rows = np.flatnonzero(np.isnan(fo))
    if len(nan_rows) and empty == "error":
        raise DataError("every place has membership 0, so FO is undefined (eq 4-31 divides by q∘qᵀ = 0); "
                        "pass '--empty nan' to write NaN", table.file, int(nan_rows[0]) + 2)
    ok = ~np.isnan(fo)
    low = np.flatnonzero(ok & (fo < threshold))
    out = Observability(composition=composition, rows=int(len(fo)), places=names,
                        min=float(fo[ok].min()) if ok.any() else None,
                        mean=float(fo[ok].mean()) if ok.any() else None,
                        max=float(fo[ok].max()) if ok.any() else None,
                        threshold=threshold, below_threshold=int(len(low)),
                        rows_below=[int(r) + 2 for r in low[:1000]],
                        undefined_rows=[int(r) + 2 for r in nan_rows[:1000]], fo=fo, table=table)
    return out


def observability_stream(state, output=None, write: bool = True, composition: str = "max-min", *,
                         places: Sequence[str] | None = None, threshold: float = 0.5, empty: str = "error",
                         fmt: str | None = None, chunk_rows: int = 65536, follow: bool = False) -> Observability:
    """:func:`observability` of a table path or '-' chunk by chunk, writing ``time``/``fo`` to ``output``
    as it goes when ``write``; memory does not grow with the input (no ``fo``/``table`` arrays)."""
    from ..des.observability import observability_stream as _stream

    if empty not in ("error", "nan"):
        raise OptionError(f"expected 'error' or 'nan', but found '{empty}'", "--empty")
    if composition not in COMPOSITIONS:
        raise OptionError(f"expected 'max-min' or 'max-product', but found '{composition}'", "--composition")
    doc = _stream(str(state), list(places) if places else None, composition, empty, threshold, output, write,
                  fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    return Observability(**doc)


def alpha_beta(model, composition: str | None = None, horizon: int = 10,
               alphas: Sequence[float] = (0.5, 0.8, 0.9, 0.99, 1), samples: int = 4000, seed: int = 0,
               at_initial: bool = False) -> AlphaBeta:
    """Estimate αβ-observability (Definition 4.7) of a model by sampling (``fdd observability --model``)."""
    from ..des.observability import alpha_beta as _ab
    from ..des.run import simulate as _run

    auto = load_model(model)
    comp = composition or auto.composition
    res = _ab(lambda q, mu: _run(auto, q, mu), auto.structure, auto.observable, list(alphas), horizon, samples,
              seed, crisp=auto.kind == "des", composition=comp, at=auto.initial if at_initial else None)
    return AlphaBeta(model=auto.name, composition=comp, horizon=horizon, samples=samples, seed=seed,
                     table=[AlphaBetaRow(alpha=a, beta=b, pairs=k)
                            for a, b, k in zip(res.levels, res.bounds, res.admitted)])


def diagnosability(model, faults: Sequence[str] | None = None, unobservable: Sequence[str] | None = None, *,
                   horizon: int = 10, gammas: Sequence[float] = (0.5, 0.8, 0.9, 0.99, 1), samples: int = 4000,
                   seed: int = 0) -> Verdict | GammaDelta:
    """Diagnosability: the verifier verdict for a crisp model, the γ → δ table for a fuzzy one (Definition 5.5)."""
    auto = load_model(model, faults, unobservable)
    if auto.kind in ("fdes", "fdeds"):
        return _gamma_delta(auto, horizon, list(gammas), samples, seed)
    from ..des.diagnosability import diagnosability as verify

    if not auto.fault_classes():
        raise UsageError("the model marks no fault event; mark events with 'fault: true' or pass --faults")
    v = verify(auto)
    w = v.witness
    witness = None if w is None else Witness(fault=w["fault"], **{k: Lasso(**w[k])
                                                                   for k in ("faulty", "normal", "observation")})
    return Verdict(verdict=v.verdict, diagnosable=v.diagnosable, witness=witness, reason=v.reason,
                   faults=v.per_fault, verifier_states=v.verifier_states, memory_bytes=v.memory_bytes)


def _gamma_delta(auto, horizon, levels, samples, seed) -> GammaDelta:
    from ..des.observability import alpha_beta as _ab
    from ..des.run import simulate as _run

    if not auto.fault_places.any():
        raise UsageError("the fuzzy model marks no fault place; mark places with 'fault: true'")
    res = _ab(lambda q, mu: _run(auto, q, mu), auto.structure, auto.observable, levels, horizon, samples, seed,
              crisp=False, composition=auto.composition, places=auto.fault_places)
    degree = res.degree
    return GammaDelta(model=auto.name, composition=auto.composition, horizon=horizon, samples=samples, seed=seed,
                      fault_places=[p for p, f in zip(auto.places, auto.fault_places) if f],
                      table=[GammaDeltaRow(gamma=a, delta=b, pairs=k)
                             for a, b, k in zip(res.levels, res.bounds, res.admitted)],
                      degree=None if math.isnan(degree) else degree)


# --- diagnosers ---------------------------------------------------------------------------------------

def load_diagnoser(path, binds: Sequence[str] | None = None):
    """A built FDES/FDEDS diagnoser from a diagnoser spec or a rule spec (YAML, .fis, .fll) with 'fdes'/'fdeds' systems.

    ``binds`` are ``INPUT=COLUMN[:SCALE]`` overrides of the source bindings
    (``fdd diagnose --bind``).
    """
    from ..diagnose.build import build
    from ..spec.document import load_spec

    if _loaded(path):
        return path
    path = spec_path(path)
    bound = tuple(binds) if binds else None
    return _memo("diagnoser", path, bound, lambda: build(load_spec(path, ("diagnoser", "fuzzy")),
                                                         list(bound) if bound else None))


def diagnose_options(kind: str, form: str | None) -> None:
    """Check a diagnoser kind ('fdes', 'fdeds') and FDES form (None, 'rules', 'transitions'); UsageError if not."""
    if kind not in ("fdes", "fdeds"):
        raise UsageError(f"--kind must be 'fdes' or 'fdeds', but found '{kind}'")
    if form not in (None, "rules", "transitions"):
        raise UsageError(f"--form must be 'rules' or 'transitions', but found '{form}'")


def diagnose(diagnoser, data, kind: str = "fdes", form: str | None = None) -> Diagnosis:
    """Diagnose faults from residuals with an FDES or FDEDS diagnoser (``fdd diagnose``, chapters 5 and 6).

    ``form`` is 'rules' (recurrent rule base) or 'transitions' (event
    transition matrices); default: rules when the spec has them.
    """
    import numpy as np

    from ..diagnose.run import run

    diagnose_options(kind, form)
    diag = load_diagnoser(diagnoser)
    res = run(diag, _table(data), kind, form)
    opened = np.flatnonzero(res.gate)
    return Diagnosis(
        diagnoser=diag.name, kind=kind, form=res.form, samples=int(res.time.size),
        # without a detector the places run from the first sample: nothing was detected
        detected_at=float(res.time[opened[0]]) if opened.size and diag.detector is not None else None,
        faults=[IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                              rank=f.rank) for f in res.faults],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                             final=float(res.places[-1, i]), peak=float(res.places[:, i].max()))
                for i, n in enumerate(res.place_names)],
        run=res)


def diagnose_stream(diagnoser, data, output=None, kind: str = "fdes", form: str | None = None, *,
                    fmt: str | None = None, chunk_rows: int = 65536, follow: bool = False,
                    runner: Callable | None = None) -> Diagnosis:
    """:func:`diagnose` chunk by chunk over a path or '-', writing ``time``, the places and
    ``alarm.<place>`` to ``output`` as it goes (``False``: nothing; ``None``: stdout).

    Memory does not grow with the input; ``run`` is a :class:`fddcli.diagnose.stream.Summary`
    (faults, place names, thresholds, final and peak places; no arrays over time). ``runner``
    replaces :func:`fddcli.diagnose.stream.diagnose_stream` (same arguments, same result): the
    series run as chained tasks on workers (``fdd diagnose --task-rows``).
    """
    import numpy as np

    from ..diagnose.stream import diagnose_stream as _stream

    diagnose_options(kind, form)
    diag = load_diagnoser(diagnoser)
    res = (runner or _stream)(diag, str(data), output, kind, form, fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    return Diagnosis(
        diagnoser=diag.name, kind=kind, form=res.form, samples=res.samples, detected_at=res.detected_at if diag.detector is not None else None,
        faults=[IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                              rank=f.rank) for f in res.faults],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                             final=float(res.final[i]), peak=float(res.peak[i]))
                for i, n in enumerate(res.place_names)],
        run=res)


def extraction(ex, fitness: float, rules_file: str, diagnoser_file: str, **extra) -> Extraction:
    """The typed summary of a rule extraction (``fdd extract kmeans|ga``)."""
    return Extraction(
        method=ex.method, plant=ex.plant, types=len(ex.types), samples=ex.settings["samples"],
        centres=int(ex.centres.shape[0]), sequence=ex.sequence, super_events=int(ex.sequences.shape[0]),
        rules=len(ex.rule_types), places=list(ex.places), cost=ex.cost,
        cost_curve=[CostPoint(centres=k, cost=j) for k, j in ex.costs], fitness=fitness, rules_file=rules_file,
        diagnoser_file=diagnoser_file, **extra)


# --- the thesis experiments ---------------------------------------------------------------------------

def reproduction_document(sections: list):
    """The ``fdd reproduce --json`` document (:class:`~fddcli.api.results.Reproduction`) of :func:`reproduce`'s sections."""
    from ..report.reproduce import VERDICTS
    from .results import Reproduction, ReproductionExperiment, ReproductionItem

    exps = []
    for sec in sections:
        status, line = sec.verdict
        exps.append(ReproductionExperiment(
            name=sec.anchor, title=sec.title, status=status.replace(" ", "-"), line=line,
            items=[ReproductionItem(name=i.name, thesis=i.thesis, fdd=i.fdd, verdict=i.verdict) for i in sec.items]))
    counts = {v: sum(i.verdict == v for e in exps for i in e.items) for v in VERDICTS}
    return Reproduction(experiments=exps, items=counts)


def reproduce(names: Sequence[str] | None = None, quick: bool = False, tick: Callable[[str], None] | None = None):
    """Rerun the thesis experiments (``fdd reproduce``); one report section per experiment.

    Each section's ``verdict`` is (status, line) with status 'reproduced',
    'differs' or 'not run'.
    """
    from ..report.reproduce import EXPERIMENTS, run_all

    known = [e.name for e in EXPERIMENTS]
    for n in names or []:
        if n not in known:
            raise UsageError(f"unknown experiment '{n}'{did_you_mean(n, known)}; see 'fdd reproduce --list'")
    chosen = [e for e in EXPERIMENTS if not names or e.name in names]
    return run_all(chosen, quick, tick)
