"""Discrete-event commands: ``fdd des run|abstract|dot|convert``, ``fdd observability``,
``fdd diagnosability`` and ``fdd diagnoser build`` (thesis chapters 4 and 5)."""
from __future__ import annotations

import sys
from typing import Optional

import typer

from .console import info, warn


def _split(text: Optional[str]) -> Optional[list[str]]:
    if text is None:
        return None
    return [t.strip() for t in text.split(",") if t.strip()]


def _floats(text: str, option: str) -> list[float]:
    try:
        vals = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise typer.BadParameter(f"expected comma-separated numbers, but found '{text}'", param_hint=option) from None
    bad = [v for v in vals if not 0.0 <= v <= 1.0]
    if bad or not vals:
        raise typer.BadParameter(f"expected levels in [0, 1], but found '{text}'", param_hint=option)
    return vals


def _model(path: str, faults: Optional[str] = None, unobservable: Optional[str] = None):
    from ..api import load_model
    from .output import options

    auto = load_model(path)
    _warn_stale(auto, path)
    with options():
        return load_model(auto, _split(faults), _split(unobservable))


def _warn_stale(auto, path: str) -> None:
    abst = auto.extra.get("abstraction")
    if abst is not None and abst.stale:
        warn(f"the abstraction stored in '{path}' was computed for other settings, so it was simulated "
             f"again; run 'fdd des abstract --write {path}' to store the new result")


def _composition(value: Optional[str]) -> Optional[str]:
    if value is not None and value not in ("max-min", "max-product"):
        raise typer.BadParameter(f"expected 'max-min' or 'max-product', but found '{value}'",
                                 param_hint="--composition")
    return value


def _write_text(text: str, output: Optional[str]) -> None:
    from ..io import atomic_output

    with atomic_output(output) as fh:
        fh.write(text)


def _json(doc) -> None:
    """Print one result model as JSON (its schema: 'fdd schema COMMAND')."""
    from .output import emit_json

    emit_json(doc)


def run(
    model: str = typer.Argument(..., metavar="MODEL.yaml", help="A des, fdes or fdeds spec (or a .gen/.fsm automaton)."),
    events: str = typer.Argument(..., metavar="EVENTS.csv|-",
                                 help="Event sequence: an 'event' column of names, or one membership column per event."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the state CSV here (atomically) instead of stdout."),
    integrator: Optional[str] = typer.Option(None, "--integrator", metavar="METHOD",
                                             help="FDEDS only: 'euler' (eq 4-17) or 'solve_ivp' (eq 4-20); default from the spec."),
    dt: Optional[float] = typer.Option(None, "--dt", metavar="SECONDS",
                                       help="FDEDS only: step length Δt (> 0); default from the spec."),
) -> None:
    """Run a model over an event sequence: one row per step ('step', one column per place; row 0 is q0).

    With a 'time' column in EVENTS the output has one too: row k + 1 carries the time of the
    event row that produced it, and row 0 (the initial state) the time of the first event.
    """
    from ..api import evolve
    from ..io import write_table
    from ..sidecar import write_sidecar
    from .output import options

    with options():
        table = evolve(model, events, integrator, dt)
    auto = table.model
    _warn_stale(auto, model)
    dead = table.dead
    if len(dead):
        warn(f"every place has membership 0 from step {dead[0] + 1} on (no transition of the model "
             "matches the events there)")
    info(f"composition: {auto.composition}" if auto.kind != "fdeds" else
         f"fdeds: rules '{auto.extra['rules'].system}' from '{auto.extra['rules'].file}'")
    write_table(list(table.columns), table.data, output)
    write_sidecar(output, "des-run", command="des run", spec=model, composition=auto.composition)


def abstract(
    model: str = typer.Argument(..., metavar="MODEL.yaml",
                                help="A des spec with an 'abstraction' section, e.g. specs/two_tank_des.yaml."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Print the comparison as one JSON document on stdout "
                                      "(schema: 'fdd schema des abstract')."),
    spec_out: Optional[str] = typer.Option(None, "--write-spec", metavar="OUT.yaml",
                                           help="Also write the abstraction as a des spec with an explicit edge list."),
    rebuild: bool = typer.Option(False, "--rebuild",
                                 help="Simulate the continuous model even when the spec stores a current result."),
    write: bool = typer.Option(False, "--write",
                               help="Simulate and store the result in MODEL.yaml itself (its 'abstraction.computed' "
                                    "block, rewritten atomically; nothing else in the file changes), so later "
                                    "loads skip the simulation."),
) -> None:
    """Build a discrete abstraction from the continuous model and compare it with Table 4.3.

    A spec may store the simulated result ('--write'); it is used while its key
    matches the abstraction settings, and simulated again (with a warning) once they change.
    """
    from ..api import abstract as build_abstraction
    from ..des.formats import to_yaml
    from ..des.two_tank import store_computed

    doc = build_abstraction(model, rebuild=rebuild or write)
    loaded, auto, abst = doc.loaded
    _warn_stale(auto, model)
    if write:
        _write_text(store_computed(loaded.text, loaded.smap, abst), model)
        info(f"stored the abstraction in '{model}' (key {abst.key})")
    if spec_out:
        _write_text(to_yaml(auto), spec_out)
    if as_json:
        _json(doc)
        return
    sys.stdout.write("from,to,fdd,thesis,agree\n")
    for r in doc.transitions:
        sys.stdout.write(f"{r.from_},{r.to},{' '.join(r.fdd)},{' '.join(r.thesis)},"
                         f"{'yes' if r.agree else 'no'}\n")
    info(f"{doc.agree} of {len(doc.transitions)} transition entries agree with Table 4.3 ({abst.origin} abstraction)")


def dot(
    model: str = typer.Argument(..., metavar="MODEL", help="A .yaml spec, libFAUDES .gen or UMDES .fsm file."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.dot", help="Write the DOT text here."),
    diagnoser: bool = typer.Option(False, "--diagnoser", help="Export the Sampath diagnoser of the model instead."),
    faults: Optional[str] = typer.Option(None, "--faults", metavar="E1,E2", help="Fault events (override the file)."),
    unobservable: Optional[str] = typer.Option(None, "--unobservable", metavar="E3,E4",
                                               help="Unobservable events (override the file)."),
) -> None:
    """Export an automaton (or its diagnoser) to Graphviz DOT."""
    from ..des.diagnoser import build_diagnoser
    from ..des.formats import diagnoser_dot, to_dot

    auto = _model(model, faults, unobservable)
    _write_text(diagnoser_dot(build_diagnoser(auto)) if diagnoser else to_dot(auto), output)


def convert(
    model: str = typer.Argument(..., metavar="MODEL", help="A .yaml spec, libFAUDES .gen or UMDES .fsm file."),
    output: str = typer.Option(..., "--output", "-o", metavar="OUT",
                               help="Target file; its suffix picks the format: .gen, .fsm, .yaml or .dot."),
    faults: Optional[str] = typer.Option(None, "--faults", metavar="E1,E2", help="Fault events (override the file)."),
    unobservable: Optional[str] = typer.Option(None, "--unobservable", metavar="E3,E4",
                                               help="Unobservable events (override the file)."),
) -> None:
    """Convert an automaton between fdd YAML, libFAUDES .gen, UMDES .fsm and DOT."""
    from ..des.formats import to_dot, to_fsm, to_gen, to_yaml

    writers = {".gen": to_gen, ".fsm": to_fsm, ".yaml": to_yaml, ".yml": to_yaml, ".dot": to_dot}
    suffix = "." + output.rsplit(".", 1)[-1].lower() if "." in output else ""
    if suffix not in writers:
        raise typer.BadParameter(f"expected an output ending in .gen, .fsm, .yaml or .dot, but found '{output}'",
                                 param_hint="--output")
    auto = _model(model, faults, unobservable)
    _write_text(writers[suffix](auto), output)


def observability(
    state: Optional[str] = typer.Argument(None, metavar="STATE.csv|-",
                                          help="Rows of place memberships in [0, 1]: every column except "
                                               "'time' and 'step' is a place (e.g. the output of 'fdd des run')."),
    places: Optional[str] = typer.Option(None, "--places", metavar="A,B,C",
                                         help="Use only these columns (comma-separated) as places."),
    composition: Optional[str] = typer.Option(None, "--composition", metavar="OP",
                                              help="The composition of eq 4-31: 'max-min' or 'max-product'; "
                                                   "default 'max-min' (with --model: the spec's)."),
    summary: bool = typer.Option(False, "--summary",
                                 help="Print 'key,value' lines (composition, rows, min, mean, max, below_threshold) "
                                      "instead of the FO CSV."),
    threshold: float = typer.Option(0.5, "--threshold", min=0.0, max=1.0, metavar="FO",
                                    help="Rows with FO below this are reported by --summary/--json."),
    empty: str = typer.Option("error", "--empty", metavar="MODE",
                              help="An all-zero row: 'error' (exit 4, the default) or 'nan'."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Print the summary (with --model: the α → β table) as one JSON document "
                                      "(schema: 'fdd schema observability')."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the FO CSV here (atomically) instead of stdout; with "
                                              "--summary/--json the CSV is written only when this is given."),
    model: Optional[str] = typer.Option(None, "--model", metavar="MODEL.yaml",
                                        help="Estimate αβ-observability (Definition 4.7) of this model by sampling."),
    horizon: int = typer.Option(10, "--horizon", min=1, metavar="T", help="With --model: steps per sampled trajectory."),
    alphas: str = typer.Option("0.5,0.8,0.9,0.99,1", "--alphas", metavar="A1,A2",
                               help="With --model: the α levels of the table."),
    samples: int = typer.Option(4000, "--samples", min=1, metavar="N", help="With --model: sampled state pairs."),
    seed: int = typer.Option(0, "--seed", help="With --model: random seed."),
    at_initial: bool = typer.Option(False, "--at-initial", help="With --model: observability at the spec's initial state only."),
) -> None:
    """Fuzzy observability degree per row (eq 4-31), or the α → β table of a model (Definition 4.7).

    The CSV has 'time' (when the input has it) and 'fo', one row per input row.
    A membership outside [0, 1], a missing --places column or a row whose places
    are all 0 (FO undefined; see --empty) exits 4 naming the row.
    """
    if empty not in ("error", "nan"):
        raise typer.BadParameter(f"expected 'error' or 'nan', but found '{empty}'", param_hint="--empty")
    comp = _composition(composition)
    if model is not None:
        if state is not None:
            raise typer.BadParameter("give either STATE.csv or --model, not both", param_hint="--model")
        _alpha_beta(model, comp, horizon, _floats(alphas, "--alphas"), samples, seed, at_initial, as_json)
        return
    if state is None:
        raise typer.BadParameter("expected STATE.csv (or '-'), or --model MODEL.yaml", param_hint="STATE.csv")
    import numpy as np

    from ..api import observability as fo_summary
    from ..io import write_table
    from ..sidecar import write_sidecar
    from .output import options

    comp = comp or "max-min"
    with options():
        doc = fo_summary(state, comp, places=_split(places), threshold=threshold, empty=empty)
    fo, table = doc.fo, doc.table
    if summary or as_json:
        if as_json:
            _json(doc)
        else:
            d = doc.to_dict()
            sys.stdout.write("".join(f"{k},{d[k]}\n" for k in ("composition", "rows", "min", "mean", "max",
                                                                "below_threshold")))
        if output is None:
            return
    cols, data = ["fo"], fo[:, None]
    if "time" in table.columns:
        cols, data = ["time", "fo"], np.column_stack([table.column("time"), fo])
    info(f"composition: {comp}")
    write_table(cols, data, output)
    write_sidecar(output, "observability", command="observability", composition=comp)


def _alpha_beta(model, comp, horizon, levels, samples, seed, at_initial, as_json):
    from ..api import alpha_beta

    auto = _model(model)
    doc = alpha_beta(auto, comp, horizon, levels, samples, seed, at_initial)
    if as_json:
        _json(doc)
        return
    sys.stdout.write("alpha,beta,pairs\n")
    for row in doc.table:
        sys.stdout.write(f"{row.alpha:g},{row.beta:.6g},{row.pairs}\n")
    info(f"composition: {doc.composition}; {samples} sampled pairs over {horizon} steps (seed {seed})")


def diagnosability(
    model: str = typer.Argument(..., metavar="MODEL", help="A .yaml spec, libFAUDES .gen or UMDES .fsm file."),
    faults: Optional[str] = typer.Option(None, "--faults", metavar="E1,E2", help="Fault events (override the file)."),
    unobservable: Optional[str] = typer.Option(None, "--unobservable", metavar="E3,E4",
                                               help="Unobservable events (override the file)."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Print one JSON document: for a crisp model 'verdict', 'diagnosable' "
                                      "(true, false, or null when an assumption is violated), 'witness' (faulty "
                                      "and normal traces and their observation, each a prefix and a repeated "
                                      "cycle; null unless not diagnosable), 'reason', 'faults' (verdict per "
                                      "fault class) and 'verifier_states'; for a fuzzy model the γ → δ table and "
                                      "'degree'. Schema: 'fdd schema diagnosability'."),
    horizon: int = typer.Option(10, "--horizon", min=1, metavar="T",
                                help="Fuzzy models: steps per sampled trajectory (Definition 5.5)."),
    gammas: str = typer.Option("0.5,0.8,0.9,0.99,1", "--gammas", metavar="G1,G2",
                               help="Fuzzy models: the γ levels of the γ → δ table."),
    samples: int = typer.Option(4000, "--samples", min=1, metavar="N", help="Fuzzy models: sampled state pairs."),
    seed: int = typer.Option(0, "--seed", help="Fuzzy models: random seed."),
) -> None:
    """Decide diagnosability: the verifier test for a crisp model, the γδ table for a fuzzy one.

    A crisp verdict is 'diagnosable', 'not-diagnosable' (with a faulty and a
    normal trace of equal observation) or 'assumption-violated' (not live, or a
    cycle of unobservable events), printed on stdout.

    Exit status: 0 for every verdict, 'not-diagnosable' and 'assumption-violated'
    included (the verdict is the answer, not a failure: read it from stdout or
    --json); 2 for a bad command line or a model without fault events; 3 for an
    invalid .yaml spec; 4 for an unreadable .gen/.fsm file.
    """
    from ..api import diagnosability as decide

    auto = _model(model, faults, unobservable)
    doc = decide(auto, horizon=horizon, gammas=_floats(gammas, "--gammas") if auto.kind in ("fdes", "fdeds") else (),
                 samples=samples, seed=seed)
    if as_json:
        _json(doc)
        return
    if auto.kind in ("fdes", "fdeds"):
        sys.stdout.write("gamma,delta,pairs\n")
        for row in doc.table:
            sys.stdout.write(f"{row.gamma:g},{row.delta:.6g},{row.pairs}\n")
        if doc.degree is not None:
            info(f"fuzzy diagnosability degree 1 - δ(γ=1) = {doc.degree:.4g}")
        return
    sys.stdout.write(f"{doc.verdict}\n")
    info(doc.reason)
    w = doc.witness
    if w:
        for k in ("faulty", "normal", "observation"):
            lasso = getattr(w, k)
            info(f"{k:12s} {' '.join(lasso.prefix)} ({' '.join(lasso.cycle)})*")


def diagnoser_build(
    model: str = typer.Argument(..., metavar="MODEL", help="A .yaml spec, libFAUDES .gen or UMDES .fsm file."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT", help="Write the diagnoser here."),
    fmt: str = typer.Option("json", "--format", metavar="FMT", help="'json' (default) or 'dot'."),
    faults: Optional[str] = typer.Option(None, "--faults", metavar="E1,E2", help="Fault events (override the file)."),
    unobservable: Optional[str] = typer.Option(None, "--unobservable", metavar="E3,E4",
                                               help="Unobservable events (override the file)."),
    max_states: int = typer.Option(100000, "--max-states", min=1, metavar="N",
                                   help="Give up beyond N diagnoser states (the construction is exponential)."),
) -> None:
    """Build the Sampath diagnoser (observer of state and fault-label pairs) for on-line use."""
    from ..des.diagnoser import build_diagnoser
    from ..des.formats import diagnoser_dot

    if fmt not in ("json", "dot"):
        raise typer.BadParameter(f"expected 'json' or 'dot', but found '{fmt}'", param_hint="--format")
    diag = build_diagnoser(_model(model, faults, unobservable), max_states)
    from .output import json_text

    text = diagnoser_dot(diag) if fmt == "dot" else json_text(diag.as_dict())
    _write_text(text, output)
    info(f"diagnoser: {len(diag.states)} states, {len(diag.transitions)} transitions")


def register(app: typer.Typer) -> None:
    des = typer.Typer(help="Discrete-event models (DES, FDES, FDEDS): run, abstract, export.",
                      no_args_is_help=True)
    des.command("run")(run)
    des.command("abstract")(abstract)
    des.command("dot")(dot)
    des.command("convert")(convert)
    app.add_typer(des, name="des")
    app.command("observability")(observability)
    app.command("diagnosability")(diagnosability)
    diag = typer.Typer(help="Discrete-event diagnosers.", no_args_is_help=True)
    diag.command("build")(diagnoser_build)
    app.add_typer(diag, name="diagnoser")
