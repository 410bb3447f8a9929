"""Discrete-event models: run, abstraction, observability and diagnosability (``fdd des``, ``fdd observability``, ``fdd diagnosability``)."""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping, Sequence

from ..errors import DataError, Named, OptionError, UsageError, at_least_one
from ..data import Table
from ..des.observability import LEVELS, AlphaBetaOptions, ObservabilityOptions, levels
from ..des.results import Abstraction, AlphaBeta, GammaDelta, Observability, Verdict
from ..des.run import EvolveOptions, EvolveRun
from ..resources import spec_path
from .common import is_loaded, options_of, table_chunks

#: the command-line option(s) a parameter's error points at, where they differ from the parameter's name
FLAGS = {"faults": "--faults/--unobservable"}


@dataclass(frozen=True, kw_only=True)
class Evolution(Table):
    """The state table of a model run over events, with the model and the steps where every place is 0."""

    model: object
    dead: object  # indices k (0-based, after q0) of all-zero states


def load_model(path, faults: Sequence[str] | None = None, unobservable: Sequence[str] | None = None, *,
               kinds: tuple[str, ...] | None = None):
    """A DES/FDES/FDEDS automaton from a .yaml spec, libFAUDES .gen or UMDES .fsm file.

    ``faults``/``unobservable`` override the file's fault and unobservable events.
    """
    from ..des.model import load_model as _load

    if is_loaded(path):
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
            raise OptionError(str(exc), "faults", FLAGS["faults"]) from None
    return auto


def evolve(model, events, output=None, *, options: EvolveOptions | None = None, **fields) -> Evolution | EvolveRun:
    """Run a model over an event sequence (``fdd des run``): the state after each event.

    ``events`` is a CSV path (or '-'): an 'event' column of names, or one membership column per event
    (and optionally 'time'). ``options``: an :class:`~fddcli.des.run.EvolveOptions`, or its fields as
    keywords. Without ``output``, the whole run as one block, an :class:`Evolution` ('step', ('time',)
    and one column per place; row 0 is q0); with ``output`` (a path, '-', ``False`` for nothing) the rows
    are written chunk by chunk, and it returns an :class:`~fddcli.des.run.EvolveRun` (the model and the first
    step from which every place is 0).
    """
    from ..des.run import iter_events, read_events, run_events

    opts = options_of(EvolveOptions, options, fields)
    auto, whole = load_model(model), output is None
    chunks = [read_events(str(events), auto)] if whole else iter_events(str(events), auto, opts.chunk_rows, opts.follow)
    cols, kept, dead = run_events(auto, chunks, False if whole else output, opts, keep=whole)
    return Evolution(tuple(cols), kept[0], str(events), model=auto, dead=kept[1]) if whole else EvolveRun(auto, dead)


def abstract(model, rebuild: bool = False, method: str = "simulated", write: bool = False) -> Abstraction:
    """The discrete abstraction of a des spec compared with the thesis' Table 4.3 (``fdd des abstract``).

    ``method``: 'simulated' integrates eq 4-22 (or reads the stored result);
    'qualitative' builds the sign abstraction (``fddcli.des.two_tank.qualitative``);
    ``write`` only says that the caller will store the result (refused for 'qualitative').
    """
    from ..des.model import lower
    from ..des.two_tank import qualitative, report, settings_key
    from ..spec.document import load_spec

    if method not in ("simulated", "qualitative"):
        raise OptionError(f"expected 'simulated' or 'qualitative', but found '{method}'", "method")
    if method == "qualitative" and (write or rebuild):
        name = "write" if write else "rebuild"
        raise UsageError(Named(f"'{{{name}}}' concerns the simulated abstraction; drop it or use '{{method}} "
                               "simulated'", name, "method"))
    path = spec_path(model)
    loaded = load_spec(path, expected=("des", "fdes", "fdeds"))
    auto = lower(loaded, rebuild=rebuild)
    abst = auto.abstraction
    if abst is None:
        raise UsageError(f"'{path}' has no 'abstraction' section to build")
    from ..des.abstraction import is_plant_model

    if method == "qualitative":
        spec = loaded.model.abstraction
        if is_plant_model(spec):
            raise UsageError(Named("'{method} qualitative' reads the two-tank's valve settings; the abstraction of a "
                                   "plant spec is simulated (drop {method})", "method"))
        cells = qualitative(spec, abst.places, abst.events)
        abst = report(spec, cells, "qualitative", settings_key(spec, abst.places, abst.events), False, auto.name,
                      auto.composition, loaded)
        auto = replace(auto, dense=cells.structure, sparse=None)
    return replace(abst, automaton=auto)


def abstraction_spec(doc: Abstraction) -> str:
    """The text of the spec ``doc`` was built from with its ``abstraction.computed`` block holding the
    simulated result (``fdd des abstract --write``): only that block changes, so later loads skip eq 4-22."""
    from ..des.two_tank import store_computed

    return store_computed(doc.spec.text, doc.spec.smap, doc)


#: the formats an automaton is written in (``fdd des convert --to``): libFAUDES .gen, UMDES .fsm,
#: fdd's YAML spec and Graphviz DOT
MODEL_FORMATS = ("gen", "fsm", "yaml", "dot")


def model_text(auto, fmt: str, file: str | None = None) -> str:
    """A loaded automaton as the text of one of :data:`MODEL_FORMATS` (``fdd des convert``, ``des dot``,
    ``des abstract --write-spec``); .gen and .fsm refuse fuzzy transition degrees and names they cannot
    hold (DataError naming ``file``, the model's path, when given; else the model's name)."""
    from ..des import formats

    writers = {"gen": formats.to_gen, "fsm": formats.to_fsm, "yaml": formats.to_yaml, "dot": formats.to_dot}
    try:
        return writers[fmt](auto)
    except DataError as exc:
        if file is None:
            raise
        raise DataError(exc.message, file) from None


def build_diagnoser(auto, max_states: int = 100_000):
    """The Sampath diagnoser of a crisp automaton (``fdd diagnoser build``): the observer of (place,
    fault label) pairs over the observable events; more than ``max_states`` states is refused."""
    from ..des.diagnoser import build_diagnoser as _build

    return _build(auto, max_states)


def diagnoser_dot(diag) -> str:
    """A diagnoser as Graphviz DOT (``fdd diagnoser build --format dot``, ``fdd des dot --diagnoser``)."""
    from ..des.formats import diagnoser_dot as _dot

    return _dot(diag)


def observability(q, output=None, *, options: ObservabilityOptions | None = None, **fields) -> Observability:
    """Fuzzy observability degree per row (eq 4-31) of place memberships and its summary
    (``fdd observability``).

    ``q`` is a table (path, '-', Table) whose columns other than 'time' and 'step' are places, or an array
    (rows, places). ``options``: an :class:`~fddcli.des.observability.ObservabilityOptions`, or its fields
    as keywords (``empty='nan'`` lets an all-zero row give NaN instead of a DataError). Without ``output``
    the table is one block and the result holds ``fo`` and ``table``; with ``output`` (a path, '-',
    ``False``) a path is read in chunks and ``time``/``fo`` written as they go (no arrays kept).
    """
    import numpy as np

    from ..des.observability import run_observability

    opts = options_of(ObservabilityOptions, options, fields)
    if isinstance(q, np.ndarray):
        q = ([f"q{i + 1}" for i in range(q.shape[1])], q)
    whole = output is None
    doc, fo, table = run_observability(table_chunks(q, whole, opts.chunk_rows, opts.follow),
                                       False if whole else output, opts)
    return Observability(**doc, fo=fo if whole else None, table=table if whole else None)


def alpha_beta(model, *, options: AlphaBetaOptions | None = None, **fields) -> AlphaBeta:
    """Estimate αβ-observability (Definition 4.7) of a model by sampling (``fdd observability --model``);
    ``options``: an :class:`~fddcli.des.observability.AlphaBetaOptions`, or its fields as keywords."""
    from ..des.observability import alpha_beta_table

    return alpha_beta_table(load_model(model), options_of(AlphaBetaOptions, options, fields))


@dataclass(frozen=True, kw_only=True)
class DiagnosabilityOptions:
    """``fdd diagnosability`` (see :func:`diagnosability`), checked where made."""

    faults: Sequence[str] | None = None
    unobservable: Sequence[str] | None = None
    horizon: int = 10
    gammas: tuple[float, ...] = LEVELS
    samples: int = 4000
    seed: int = 0
    sites: Mapping[str, Sequence[str]] | None = None
    spec: object = None
    indicators: Sequence[str] | None = None
    delay: bool = False

    def __post_init__(self):
        object.__setattr__(self, "gammas", levels(self.gammas, "gammas"))
        at_least_one(self, "horizon", "samples")


def diagnosability(model, *, options: DiagnosabilityOptions | None = None, **fields) -> Verdict | GammaDelta:
    """Diagnosability: the verifier verdict for a crisp model, the γ → δ table for a fuzzy one (Definition 5.5).

    ``options`` is a :class:`DiagnosabilityOptions`, or its fields are given as keywords.
    ``faults``/``unobservable`` override the model's events. The γ → δ table samples ``samples``
    state pairs seeded by ``seed`` over ``horizon`` events at the ``gammas`` levels ('G1,G2' or a
    sequence). ``sites`` (site name -> observed events; default: the model's ``sites:`` section) asks for
    co-diagnosability (Moreira, Jesus & Basilio 2011): the verdict, each site alone, the detection
    delay and witnesses. ``spec`` (a model path or automaton) makes a failure any string that leaves
    that specification, instead of a fault event. ``indicators`` asks for I-diagnosability
    (:mod:`fddcli.des.indicator`): a failure need be diagnosed only once one of these events has followed it.
    ``delay`` adds, without sites, the detection delay of a diagnosable plant (the smallest K for which it
    is K-diagnosable) and a failure that needs it; with sites the delay is always given.
    """
    opts = options_of(DiagnosabilityOptions, options, fields)
    auto = load_model(model, opts.faults, opts.unobservable)
    sites, spec, indicators = auto.sites if opts.sites is None else opts.sites, opts.spec, opts.indicators
    if auto.kind in ("fdes", "fdeds"):
        if indicators:
            raise UsageError("indicator events need a crisp (des) model; a fuzzy model gets the γ → δ table")
        from ..des.observability import gamma_delta_table

        return gamma_delta_table(auto, opts, sites)
    if indicators and spec is not None:
        raise UsageError("give either a specification or indicator events, not both")
    if (spec is not None or sites) and not indicators:
        return _codiagnosability(auto, sites, spec, delay=opts.delay)
    if not auto.fault_classes():
        raise UsageError(Named("the model marks no fault event; mark events with 'fault: true' or pass {faults}",
                               "faults"))
    if indicators:
        from ..des.diagnosability import assumption_violated, check_assumptions

        if (why := check_assumptions(auto)) is not None:
            return assumption_violated(why, indicators=list(indicators))
        return _codiagnosability(auto, sites, None, tuple(indicators))
    from ..des.diagnosability import diagnosability as verify

    v = verify(auto)
    if opts.delay and v.diagnosable:     # the one-site co-verifier, whose verdict here is the same, counts the delay
        d = _codiagnosability(auto, None, None, delay=True)
        v = replace(v, delay=d.delay, delay_witness=d.delay_witness)
    return v


def _codiagnosability(auto, sites, spec, indicators: tuple = (), delay: bool = False) -> Verdict:
    """Co-diagnosability for sites, or central diagnosability against a specification or with indicator
    events (one site seeing all)."""
    from ..des.codiagnosability import codiagnosability
    from ..des.language import spec_problem

    problems, spec_name = None, None
    if indicators:
        from ..des.indicator import indicator_problems

        problems = indicator_problems(auto, indicators)
    if spec is not None:
        from pathlib import Path

        k = load_model(spec)
        if not k.is_crisp():
            raise DataError("the specification must be a crisp automaton, but it has fuzzy degrees", k.name)
        spec_name = k.name if is_loaded(spec) else Path(str(spec)).stem
        problems = [spec_problem(auto, k, spec_name)]
    central = not sites
    if central:
        sites = {"observer": tuple(e for e, o in zip(auto.events, auto.observable) if o)}
    sites = {str(n): tuple(evs) for n, evs in sites.items()}
    v = codiagnosability(auto, sites, problems, delay=delay or not central, central=central)
    echo = {} if spec_name is None else {"spec": spec_name}
    if indicators:
        echo["indicators"] = list(indicators)
    return replace(v, **echo)
