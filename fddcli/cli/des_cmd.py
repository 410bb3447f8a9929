"""Discrete-event commands: ``fdd des run|abstract|dot|convert``, ``fdd observability``,
``fdd diagnosability`` and ``fdd diagnoser build`` (thesis chapters 4 and 5)."""
from __future__ import annotations

import sys
from dataclasses import replace
from typing import Optional

import typer

from .console import info, warn
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION, comma_list
from .output import emit_json, json_text, options

MODEL = typer.Argument(..., metavar="MODEL", help="A .yaml spec, libFAUDES .gen or UMDES .fsm file.")
FAULTS = typer.Option(None, "--faults", metavar="E1,E2", help="Fault events (override the file).")
UNOBSERVABLE = typer.Option(None, "--unobservable", metavar="E3,E4", help="Unobservable events (override the file).")


def _model(path: str, faults: Optional[str] = None, unobservable: Optional[str] = None):
    from ..api import load_model

    auto = load_model(path)
    _warn_stale(auto, path)
    with options():
        return load_model(auto, comma_list(faults), comma_list(unobservable))


def _warn_stale(auto, path: str) -> None:
    abst = auto.abstraction
    if abst is not None and abst.stale:
        warn(f"the abstraction stored in '{path}' was computed for other settings, so it was simulated "
             f"again; run 'fdd des abstract --write {path}' to store the new result")


def _write_text(text: str, output: Optional[str]) -> None:
    from ..data import atomic_output

    with atomic_output(output) as fh:
        fh.write(text)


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
    fmt: Optional[str] = FORMAT_OPTION,
    chunk_rows: int = CHUNK_OPTION,
    follow: bool = FOLLOW_OPTION,
) -> None:
    """Run a model over an event sequence: one row per step ('step', one column per place; row 0 is q0).

    With a 'time' column in EVENTS the output has one too: row k + 1 carries the time of the
    event row that produced it, and row 0 (the initial state) the time of the first event.
    """
    from ..api import evolve
    from ..data.sidecar import write_sidecar

    with options():
        done = evolve(model, events, "-" if output is None else output, integrator=integrator, dt=dt, fmt=fmt,
                      chunk_rows=chunk_rows, follow=follow)
    auto = done.model
    _warn_stale(auto, model)
    if done.dead is not None:
        warn(f"every place has membership 0 from step {done.dead} on (no transition of the model "
             "matches the events there)")
    info(f"composition: {auto.composition}" if auto.kind != "fdeds" else
         f"fdeds: rules '{auto.rules.system}' from '{auto.rules.file}'")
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
    method: str = typer.Option("simulated", "--method", metavar="METHOD",
                               help="'simulated': integrate eq 4-22 from a grid in every cell (the physical "
                                    "check, the default); 'qualitative': the sign abstraction (each level rises, "
                                    "falls or stays under each event; neighbouring and diagonal moves)."),
) -> None:
    """Build a discrete abstraction from the continuous model and compare it with Table 4.3.

    A spec may store the simulated result ('--write'); it is used while its key
    matches the abstraction settings, and simulated again (with a warning) once they change.
    '--method qualitative' builds the sign abstraction instead (nothing is simulated or stored).
    """
    from ..api import abstract as build_abstraction
    from ..api.des import abstraction_spec, model_text

    doc = build_abstraction(model, rebuild=rebuild or write, method=method, write=write)
    if method == "simulated":
        _warn_stale(doc.automaton, model)
    if write:
        _write_text(abstraction_spec(doc), model)
        info(f"stored the abstraction in '{model}' (key {doc.key})")
    if spec_out:
        _write_text(model_text(doc.automaton, "yaml"), spec_out)
    if as_json:
        emit_json(doc)
        return
    sys.stdout.write("from,to,fdd,thesis,agree\n")
    for r in doc.transitions:
        sys.stdout.write(f"{r.from_},{r.to},{' '.join(r.fdd)},{' '.join(r.thesis)},"
                         f"{'yes' if r.agree else 'no'}\n")
    plant = doc.spec.model.abstraction.model
    if plant != "two_tank":
        info(f"{len(doc.transitions)} transition entries between {len(doc.places)} cells of plant spec "
             f"'{plant}' ({doc.source} abstraction; Table 4.3 is the two-tank's, so nothing to compare with)")
        return
    info(f"{doc.agree} of {len(doc.transitions)} transition entries agree with Table 4.3 ({doc.source} abstraction)")


def dot(
    model: str = MODEL,
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.dot", help="Write the DOT text here."),
    diagnoser: bool = typer.Option(False, "--diagnoser", help="Export the Sampath diagnoser of the model instead."),
    faults: Optional[str] = FAULTS,
    unobservable: Optional[str] = UNOBSERVABLE,
) -> None:
    """Export an automaton (or its diagnoser) to Graphviz DOT."""
    from ..api.des import build_diagnoser, diagnoser_dot, model_text

    auto = _model(model, faults, unobservable)
    _write_text(diagnoser_dot(build_diagnoser(auto)) if diagnoser else model_text(auto, "dot"), output)


def convert(
    model: str = MODEL,
    output: str = typer.Option(..., "--output", "-o", metavar="OUT",
                               help="Target file ('-' for stdout, then give --to)."),
    to: Optional[str] = typer.Option(None, "--to", metavar="FORMAT",
                                     help="Output format: gen, fsm, yaml or dot (default: from the suffix of -o), "
                                          "as in 'fdd rules convert --to'."),
    faults: Optional[str] = FAULTS,
    unobservable: Optional[str] = UNOBSERVABLE,
) -> None:
    """Convert an automaton between fdd YAML, libFAUDES .gen, UMDES .fsm and DOT."""
    from ..api.des import MODEL_FORMATS, model_text
    from .rules_cmd import output_format

    fmt = output_format(to, None if output == "-" else output, MODEL_FORMATS, {"yml": "yaml"})
    auto = _model(model, faults, unobservable)
    _write_text(model_text(auto, fmt, model), None if output == "-" else output)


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
    fmt: Optional[str] = FORMAT_OPTION,
    chunk_rows: int = CHUNK_OPTION,
    follow: bool = FOLLOW_OPTION,
) -> None:
    """Fuzzy observability degree per row (eq 4-31), or the α → β table of a model (Definition 4.7).

    The CSV has 'time' (when the input has it) and 'fo', one row per input row.
    A membership outside [0, 1], a missing --places column or a row whose places
    are all 0 (FO undefined; see --empty) exits 4 naming the row.
    """
    from ..api.des import AlphaBetaOptions, ObservabilityOptions

    with options():  # --empty and --composition first, whichever table is asked for
        opts = ObservabilityOptions(places=comma_list(places), composition=composition or "max-min",
                                    threshold=threshold, empty=empty, chunk_rows=chunk_rows, follow=follow)
        if model is not None:
            if state is not None:
                raise typer.BadParameter("give either STATE.csv or --model, not both", param_hint="--model")
            from ..api import alpha_beta

            ab = AlphaBetaOptions(composition=composition, horizon=horizon, alphas=alphas, samples=samples, seed=seed,
                                  at_initial=at_initial)
            doc = alpha_beta(_model(model), options=ab)
            if as_json:
                return emit_json(doc)
            sys.stdout.write("alpha,beta,pairs\n" + "".join(f"{r.alpha:g},{r.beta:.6g},{r.pairs}\n" for r in doc.table))
            info(f"composition: {doc.composition}; {samples} sampled pairs over {horizon} steps (seed {seed})")
            return
        if state is None:
            raise typer.BadParameter("expected STATE.csv (or '-'), or --model MODEL.yaml", param_hint="STATE.csv")
        opts = replace(opts, fmt=fmt)
        from ..api import observability as fo
        from ..data.sidecar import write_sidecar

        write = output is not None or not (summary or as_json)
        doc = fo(state, ("-" if output is None else output) if write else False, options=opts)
    if as_json:
        emit_json(doc)
    elif summary:
        d = doc.to_dict()
        sys.stdout.write("".join(f"{k},{d[k]}\n" for k in ("composition", "rows", "min", "mean", "max",
                                                            "below_threshold")))
    if write:
        info(f"composition: {opts.composition}")
        write_sidecar(output, "observability", command="observability", composition=opts.composition)


def _sites(values: Optional[list[str]]) -> Optional[dict[str, list[str]]]:
    """``--site NAME=E1,E2`` options as {name: events} (None when none is given)."""
    if not values:
        return None
    out: dict[str, list[str]] = {}
    for v in values:
        name, eq, events = v.partition("=")
        if not eq or not name.strip():
            raise typer.BadParameter(f"expected NAME=E1,E2, but found '{v}'", param_hint="--site")
        if name.strip() in out:
            raise typer.BadParameter(f"site '{name.strip()}' is given twice", param_hint="--site")
        out[name.strip()] = comma_list(events) or []
    return out


def diagnosability(
    model: Optional[str] = typer.Argument(None, metavar="MODEL",
                                          help="A .yaml spec, libFAUDES .gen or UMDES .fsm file (omit it with "
                                               "--component)."),
    faults: Optional[str] = FAULTS,
    unobservable: Optional[str] = UNOBSERVABLE,
    as_json: bool = typer.Option(False, "--json",
                                 help="Print one JSON document: for a crisp model 'verdict', 'diagnosable' "
                                      "(true, false, or null when an assumption is violated), 'witness' (faulty "
                                      "and normal traces and their observation, each a prefix and a repeated "
                                      "cycle; null unless not diagnosable), 'reason', 'faults' (verdict per "
                                      "fault class) and 'verifier_states' ('indicators' with --indicator); with "
                                      "--component 'components' (per component its verdict, abstraction alphabet, "
                                      "state counts and witness); for a fuzzy model the γ → δ table and "
                                      "'degree'. Schema: 'fdd schema diagnosability'."),
    horizon: int = typer.Option(10, "--horizon", min=1, metavar="T",
                                help="Fuzzy models: steps per sampled trajectory (Definition 5.5)."),
    gammas: str = typer.Option("0.5,0.8,0.9,0.99,1", "--gammas", metavar="G1,G2",
                               help="Fuzzy models: the γ levels of the γ → δ table."),
    samples: int = typer.Option(4000, "--samples", min=1, metavar="N", help="Fuzzy models: sampled state pairs."),
    seed: int = typer.Option(0, "--seed", help="Fuzzy models: random seed."),
    site: Optional[list[str]] = typer.Option(None, "--site", metavar="NAME=E1,E2",
                                             help="An observation site and the observable events it sees "
                                                  "(repeat for each site; default: the model's 'sites:' "
                                                  "section): test co-diagnosability, each site alone and the "
                                                  "detection delay (a fuzzy model: each site's γδ table)."),
    spec: Optional[str] = typer.Option(None, "--spec", metavar="K.gen|K.yaml",
                                       help="A specification automaton: a failure is a string that leaves it "
                                            "(language diagnosability) instead of a fault event."),
    indicator: Optional[str] = typer.Option(None, "--indicator", metavar="E1,E2",
                                            help="Indicator events: a fault need be diagnosed only once one of "
                                                 "these has followed it, and then within a bounded number of "
                                                 "events (I-diagnosability, libFAUDES' IsIndicatorEventDiagnosable "
                                                 "with a report string)."),
    delay: bool = typer.Option(False, "--delay",
                               help="Without sites: for a diagnosable plant also give the detection delay (the "
                                    "smallest K for which it is K-diagnosable: the diagnoser is certain at most K "
                                    "events after every failure) and a failure that needs all K ('delay', "
                                    "'delay_witness' in --json). With sites the delay is always given."),
    component: Optional[list[str]] = typer.Option(None, "--component", metavar="G.gen|G.yaml",
                                                  help="A component of a modular plant (repeat, at least two; "
                                                       "no MODEL): test modular diagnosability without their "
                                                       "product, each component against its local specification."),
    spec_component: Optional[list[str]] = typer.Option(None, "--spec-component", metavar="K.gen|K.yaml",
                                                       help="The local specification of each --component, in "
                                                            "order (default: each component's fault-free "
                                                            "behaviour, its fault events the failures)."),
) -> None:
    """Decide diagnosability: the verifier test for a crisp model, the γδ table for a fuzzy one.

    A crisp verdict is 'diagnosable', 'not-diagnosable' (with a faulty and a
    normal trace of equal observation) or 'assumption-violated' (not live, or a
    cycle of unobservable events), printed on stdout.

    With sites (--site or the model's 'sites:' section) the verdict is
    'co-diagnosable' or 'not-co-diagnosable' (Moreira, Jesus & Basilio 2011):
    after every failure, does some site eventually know? A faulty lasso and,
    per site, a fault-free lasso with the same projection onto its events
    witness 'not-co-diagnosable'; a co-diagnosable plant gets its detection
    delay (every failure is known to some site within that many events) and a
    failure that needs it. As in libFAUDES, a failure after which the plant
    deadlocks with every site unsure is not co-diagnosable.

    Exit status: 0 for every verdict, 'not-diagnosable' and 'assumption-violated'
    included (the verdict is the answer, not a failure: read it from stdout or
    --json); 2 for a bad command line or a model without fault events; 3 for an
    invalid .yaml spec; 4 for an unreadable .gen/.fsm file or a verifier beyond
    its bound (the message gives the bound).

    With --delay (no sites) a diagnosable plant also gets its detection delay:
    the smallest K for which it is K-diagnosable, and a failure followed by
    K - 1 events after which the diagnoser is not yet certain.

    With --indicator the failures that count are faults followed by an
    indicator event (I-diagnosability). With --component (two or more, no
    MODEL) the verdict is 'modular-diagnosable' or 'not-modular-diagnosable':
    does each component's diagnoser, seeing only its own observable events,
    detect every violation of its local specification (--spec-component)?
    The other components enter each check as their projection onto a
    loop-preserving observer alphabet of their shared events, not as their
    product.
    """
    if component:
        _check_modular(model, site, spec, indicator)
        return _modular(component, spec_component, faults, unobservable, as_json)
    _check_single(model, spec_component)
    from ..api import diagnosability as decide
    from ..api.des import DiagnosabilityOptions

    auto = _model(model, faults, unobservable)
    fuzzy = auto.kind in ("fdes", "fdeds")
    with options():  # --gammas (a crisp verdict samples nothing), then --site
        opts = DiagnosabilityOptions(horizon=horizon, samples=samples, seed=seed, delay=delay,
                                     **({"gammas": gammas} if fuzzy else {}))
        doc = decide(auto, options=replace(opts, sites=_sites(site), spec=spec, indicators=comma_list(indicator)))
    emit_json(doc) if as_json else _print_gamma_delta(doc) if fuzzy else _print_verdict(doc)


def _check_modular(model, site, spec, indicator) -> None:
    """--component replaces the one model and what only one model has."""
    if model is not None or site or spec is not None or indicator is not None:
        raise typer.BadParameter("--component replaces MODEL, --site, --spec and --indicator",
                                 param_hint="--component")

def _check_single(model, spec_component) -> None:
    """One model, no --spec-component: what ``fdd diagnosability`` without --component needs."""
    if spec_component:
        raise typer.BadParameter("--spec-component needs --component", param_hint="--spec-component")
    if model is None:
        raise typer.BadParameter("expected MODEL (or --component twice or more)", param_hint="MODEL")


def _print_gamma_delta(doc) -> None:
    """A fuzzy model's γ → δ table on stdout (Definition 5.5), its degree and each site's table on stderr."""
    sys.stdout.write("gamma,delta,pairs\n")
    for row in doc.table:
        sys.stdout.write(f"{row.gamma:g},{row.delta:.6g},{row.pairs}\n")
    if doc.degree is not None:
        info(f"fuzzy diagnosability degree 1 - δ(γ=1) = {doc.degree:.4g}")
    for name, site in (doc.to_dict().get("sites") or {}).items():
        deltas = ", ".join(f"δ({r['gamma']:g}) = {r['delta']:.4g}" for r in site["table"])
        info(f"site {name} ({', '.join(site['events'])}): {deltas}")


def _print_verdict(doc) -> None:
    """A crisp verdict on stdout; its reason, the verifier's size, the sites, the delay and the witnesses on stderr."""
    sys.stdout.write(f"{doc.verdict}\n")
    info(doc.reason)
    if doc.diagnosable is not None:
        info(f"verifier: {doc.verifier_states:,} states reached, {doc.memory_bytes / 2**20:.1f} MiB")
    w = doc.witness
    sites = doc.to_dict().get("sites")
    for name, s in (sites or {}).items():
        info(f"site {name} ({', '.join(s['events'])}): alone {s['alone']}")
    if doc.to_dict().get("delay") is not None:
        who = "some site is" if sites else "the diagnoser is"
        info(f"detection delay: {who} certain at most {doc.delay} events after every failure")
        d = doc.delay_witness
        if d is not None:
            info(f"{'faulty':12s} {' '.join(d.faulty)}  ({d.after_fault} event{'' if d.after_fault == 1 else 's'} "
                 f"after the failure, {'no site' if sites else 'not yet'} certain)")
            for name, t in d.sites.items():
                info(f"{'  ' + name:12s} {' '.join(t.normal)}  (sees {' '.join(t.observation) or 'nothing'})")
    if w and sites:
        info(f"{'faulty':12s} {_lasso(w.faulty)}")
        for name, t in w.sites.items():
            info(f"{'  ' + name:12s} {_lasso(t.normal)}  sees {_lasso(t.observation)}")
    elif w:
        for k in ("faulty", "normal", "observation"):
            info(f"{k:12s} {_lasso(getattr(w, k))}")


def _modular(components, specs, faults, unobservable, as_json) -> None:
    from ..api import modular_diagnosability

    with options():
        doc = modular_diagnosability(components, specs or None, comma_list(faults), comma_list(unobservable))
    if as_json:
        emit_json(doc)
        return
    sys.stdout.write(f"{doc.verdict}\n")
    info(doc.reason)
    for c in doc.components:
        info(f"component {c.name}: {c.verdict}; abstraction {{{', '.join(c.abstraction)}}} "
             f"({c.component_states} -> {c.abstraction_states} states), verified on {c.verification_states} states")
        if c.witness is not None:
            for k in ("faulty", "normal", "observation"):
                info(f"  {k:12s} {_lasso(getattr(c.witness, k))}")


def _lasso(lasso) -> str:
    """A witness lasso as text: its prefix, then its cycle in ``( )*`` (no gap for an empty prefix)."""
    return " ".join([*lasso.prefix, f"({' '.join(lasso.cycle)})*"])


def diagnoser_build(
    model: str = MODEL,
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT", help="Write the diagnoser here."),
    fmt: str = typer.Option("json", "--format", metavar="FMT", help="'json' (default) or 'dot'."),
    faults: Optional[str] = FAULTS,
    unobservable: Optional[str] = UNOBSERVABLE,
    max_states: int = typer.Option(100000, "--max-states", min=1, metavar="N",
                                   help="Give up beyond N diagnoser states (the construction is exponential)."),
    site: Optional[str] = typer.Option(None, "--site", metavar="NAME[=E1,E2]",
                                       help="Build the diagnoser of this site: one declared in the model's 'sites:' "
                                            "section, or NAME=E1,E2 for the events it observes (JSON only)."),
    spec: Optional[str] = typer.Option(None, "--spec", metavar="K.gen|K.yaml",
                                       help="With --site: a failure is a string leaving this specification."),
) -> None:
    """Build the Sampath diagnoser (observer of state and fault-label pairs) for on-line use.

    With --site, the diagnoser of that site alone (one per fault class, or one for --spec): an observer
    of (place, failed) pairs over the site's events, as libFAUDES' DecentralizedDiagnoser builds it.
    """
    from ..api.des import build_diagnoser, diagnoser_dot

    if fmt not in ("json", "dot"):
        raise typer.BadParameter(f"expected 'json' or 'dot', but found '{fmt}'", param_hint="--format")

    auto = _model(model, faults, unobservable)
    if site is not None:
        if fmt != "json":
            raise typer.BadParameter("a site's diagnoser is written as JSON only", param_hint="--format")
        from ..api import site_diagnosers

        name, events = _one_site(site, auto)
        with options():
            diags = site_diagnosers(auto, name, events, spec, max_states)
        _write_text(json_text({"model": auto.name, "site": name, "events": list(events),
                               "diagnosers": [d.as_dict(auto) for d in diags]}), output)
        info(f"site {name}: " + "; ".join(f"failure '{d.failure}': {len(d.states)} states, "
                                          f"{len(d.transitions)} transitions" for d in diags))
        return
    if spec is not None:
        raise typer.BadParameter("--spec needs --site", param_hint="--spec")
    diag = build_diagnoser(auto, max_states)
    text = diagnoser_dot(diag) if fmt == "dot" else json_text(diag.as_dict())
    _write_text(text, output)
    info(f"diagnoser: {len(diag.states)} states, {len(diag.transitions)} transitions")


def _one_site(text: str, auto) -> tuple[str, tuple[str, ...]]:
    """``NAME`` (declared in the model) or ``NAME=E1,E2`` as (name, events)."""
    declared = auto.sites or {}
    if "=" in text:
        name, events = next(iter(_sites([text]).items()))
        return name, tuple(events)
    if text not in declared:
        from ..errors import did_you_mean

        known = ", ".join(repr(n) for n in declared) or "none"
        raise typer.BadParameter(f"unknown site '{text}'{did_you_mean(text, list(declared))}; the model declares "
                                 f"{known} (or give NAME=E1,E2)", param_hint="--site")
    return text, tuple(declared[text])


def des_diagnose(
    model: str = typer.Argument(..., metavar="MODEL", help="A crisp .yaml spec, libFAUDES .gen or UMDES .fsm file."),
    events: str = typer.Argument(..., metavar="EVENTS.csv|-",
                                 help="The plant's events in order: an 'event' column of names (each site "
                                      "sees the ones it observes)."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the status CSV here (atomically) instead of stdout."),
    site: Optional[list[str]] = typer.Option(None, "--site", metavar="NAME=E1,E2",
                                             help="An observation site and its events (repeat; default: the "
                                                  "model's 'sites:' section)."),
    spec: Optional[str] = typer.Option(None, "--spec", metavar="K.gen|K.yaml",
                                       help="A failure is a string leaving this specification."),
    faults: Optional[str] = FAULTS,
    exit_zero: bool = typer.Option(False, "--exit-zero", help="Exit 0 even when a site becomes certain of a failure."),
) -> None:
    """Decentralised diagnosis online: each site's diagnoser follows its events; the alarm is the first certain site.

    The CSV has 'step', 'event' and one column per site ('normal', 'uncertain' or 'faulty': that
    site is certain of a failure). Exit status 1 when some site became certain (--exit-zero: 0).
    """
    from ..api import fuse_sites

    auto = _model(model, faults)
    with options():
        fusion = fuse_sites(auto, events, _sites(site), spec)
    from ..data import atomic_output

    with atomic_output(output) as fh:
        fh.write(",".join(("step", "event") + fusion.sites) + "\n")
        for step, ev, status in fusion.rows:
            fh.write(",".join([str(step), ev] + [status[s] for s in fusion.sites]) + "\n")
    if fusion.decided is None:
        info(f"{len(fusion.rows)} events, no site certain of a failure")
        return
    step, who, failure = fusion.decided
    info(f"site {who} is certain of failure '{failure}' at step {step} (event '{fusion.rows[step - 1][1]}')")
    if not exit_zero:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    des = typer.Typer(help="Discrete-event models (DES, FDES, FDEDS): run, abstract, export.",
                      no_args_is_help=True)
    des.command("run")(run)
    des.command("abstract")(abstract)
    des.command("dot")(dot)
    des.command("convert")(convert)
    des.command("diagnose")(des_diagnose)
    app.add_typer(des, name="des")
    app.command("observability")(observability)
    app.command("diagnosability")(diagnosability)
    diag = typer.Typer(help="Discrete-event diagnosers.", no_args_is_help=True)
    diag.command("build")(diagnoser_build)
    app.add_typer(diag, name="diagnoser")
