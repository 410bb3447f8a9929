"""``fdd extract kmeans|ga``: extract a diagnoser's rule base from a plant's fault model (thesis 5.2.4.3, 6.3.2.1)."""
from __future__ import annotations

from typing import List, Optional

import typer


#: the command's parameters that are ExtractOptions fields of the same name
FIELDS = ("base", "start", "centres", "sweep", "sequence", "restarts", "seed", "threshold", "detect", "sub_cut", "cut",
          "stride", "ramp", "spacing", "strict", "noise_runs")


def _options(args: dict):
    """The extraction's option object from a command's parameters ``args``, checked; the
    commanded-input note once the plant is loaded."""
    from ..api.diagnosers import DEFAULT_SCENARIOS, ExtractOptions
    from .commanded import commanded_note
    from .dataopts import comma_list

    faults = args["faults"]
    options = ExtractOptions(scenarios=tuple(args["scenarios"] or [DEFAULT_SCENARIOS]),
                             faults=tuple(comma_list(faults)) if faults else None,
                             **{k: args[k] for k in FIELDS})
    commanded_note(args["spec"], "the training residuals")
    return options


def _extract(extract, spec, options, **extra):
    """``extract(spec, ...)`` (the API's k-means or GA extraction) with a line per training simulation on
    stderr and a progress bar per stage (the training runs, then the GA's generations)."""
    import contextlib

    from ..api.diagnosers import extraction_types
    from ..api.plants import load_plant
    from .console import info, tracked

    plant = load_plant(spec)
    n = len(extraction_types(plant, options))
    info(f"simulating {n} fault types of '{plant.name}' (fault model vs healthy model)")
    with contextlib.ExitStack() as stage:
        bar = [stage.enter_context(tracked(f"simulating {n} fault types"))]

        def each(done, total, detail):  # a line per training simulation (its name): a long one shows which it is
            if isinstance(detail, str):
                info(f"  {done + 1}/{total}: {detail}")
            elif len(bar) == 1:  # the first generation (its best fitness): the GA's bar replaces the training's
                stage.close()
                bar.append(stage.enter_context(tracked(f"genetic algorithm, {total} generations")))
            bar[-1](done, total, detail)

        return extract(plant, options=options, spec=spec, progress=each, **extra)


def _costs(ex, restarts: int) -> None:
    """The k-means cost curve of --centres auto, on stderr."""
    if ex.costs:
        from rich.table import Table

        from .console import info

        t = Table(title=f"k-means cost J (eq 5-14), lowest of {restarts} restarts")
        t.add_column("centres")
        t.add_column("J")
        for k, j in ex.costs:
            t.add_row(str(k) + (" *" if k == ex.settings["centres"] else ""), f"{j:.6g}")
        info(t)


def _report(outcome, restarts: int, as_json: bool) -> None:
    from .console import info, warn
    from .output import emit_json

    ex, doc = outcome.rule_base, outcome
    _costs(ex, restarts)
    if outcome.isolation_warning:
        warn(outcome.isolation_warning)
    for note in outcome.notes():
        info(note)
    if as_json:
        emit_json(doc)
    missing = ex.without_rule()
    if missing:
        warn(f"no rule for {', '.join(repr(ex.label(i)) for i in missing)}: every super event of "
             f"{'its' if len(missing) == 1 else 'their'} training runs occurs more often in another fault type's "
             "runs, so the rules never name it; try more --centres or a longer --sequence")
    info(f"{ex.method}: {doc.centres} sub-events, {doc.super_events} super events of {ex.sequence}, "
         f"{doc.rules} rules for {doc.types} fault types (the healthy one included)"
         + (f", none for {', '.join(repr(ex.label(i)) for i in missing)}" if missing else "")
         + f"; J = {ex.cost:.6g}, fitness (eq 5-13) = {doc.fitness:.6g}; wrote {doc.rules_file} and {doc.diagnoser_file}")


#: the extraction settings' defaults, which fdd diagnoser tune compares its choice with
KMEANS_DEFAULTS = {"centres": "auto", "sequence": 20, "spacing": 1, "cut": 0.01, "threshold": 0.5}


def register(app: typer.Typer) -> None:
    extract_app = typer.Typer(help="Extract FDES rule bases from a plant's fault model (k-means or genetic algorithm).",
                              no_args_is_help=True)
    app.add_typer(extract_app, name="extract")

    spec_arg = typer.Argument(..., metavar="PLANT.yaml", help="Plant spec (kind: plant) whose fault model is simulated.")
    scen_opt = typer.Option(None, "--scenarios", "-s", help="Fault types to train on, repeatable or comma-separated: a plant scenario name, 'fault=size+fault=size', 'single:|double:|triple:SIZE/SIZE' (every combination of the --faults) or 'spread:N'; a SIZE is in the fault's unit or 'P%' of its declared nominal (else of its bounds' width), and must lie within its bounds; an item ending in '~SECONDS' ramps its faults in over SECONDS (incipient). 'spread:N' trains each fault alone at N sizes spread over its bounds (a tenth to four fifths of the way from the bound nearest 0 to the farthest, in geometric progression). Default 'spread:3' (e.g. bounds [0, 0.9]: 0.09, 0.255, 0.72).")
    faults_opt = typer.Option(None, "--faults", help="Comma-separated faults the single/double/triple generators combine (default: all the plant's faults); 'name=SIZE' gives that fault one size in every generator (e.g. a stuck actuator: stuck or not), in its unit or as 'P%'.")
    base_opt = typer.Option("nominal", "--base", help="Scenario whose inputs every training run uses.")
    start_opt = typer.Option(0.0, "--start", help="Time at which the training faults start (abrupt).")
    centres_opt = typer.Option(KMEANS_DEFAULTS["centres"], "--centres", "-k", help="Number of k-means centres (sub-events), or 'auto' to sweep --sweep and take the knee of the cost curve.")
    sweep_opt = typer.Option(None, "--sweep", help="Centre counts tried by --centres auto, comma-separated (default 2,4,8,16,32,64,101,128).")
    seq_opt = typer.Option(KMEANS_DEFAULTS["sequence"], "--sequence", "-n", help="Super-event length N: the number of past sub-events in a super event (the thesis uses 20).")
    restarts_opt = typer.Option(10, "--restarts", "-r", min=1, help="k-means runs from different random starts; the lowest cost J (eq 5-14) is kept.")
    seed_opt = typer.Option(0, "--seed", help="Seed of every random choice (k-means starts, GA).")
    thr_opt = typer.Option(KMEANS_DEFAULTS["threshold"], "--threshold", help="Alarm threshold of each fault place in the written diagnoser, as a fraction in [0, 1] of the smallest size that fault was trained at (0.5: the place alarms at half that size).")
    detect_opt = typer.Option(0.05, "--detect", help="Detector threshold on each scaled residual in the written diagnoser.")
    sub_opt = typer.Option(0.05, "--sub-cut", help="Sub-event memberships below this fraction of a sample's largest are set to zero.")
    cut_opt = typer.Option(KMEANS_DEFAULTS["cut"], "--cut", help="Super-event memberships below this fraction of a sample's largest are set to zero.")
    out_opt = typer.Option(..., "-o", "--output", help="Write the extracted rule spec (kind: fuzzy, Appendix A notation) here.")
    diag_opt = typer.Option(None, "--diagnoser", help="Write the diagnoser spec (super-event generator + rules) here; default RULES_diagnoser.yaml beside -o.")
    ramp_opt = typer.Option(0.0, "--ramp", metavar="SECONDS", help="Also train every faulty type ramped in over SECONDS from --start (incipient faults), as a fault type of its own with the same consequents; 0: abrupt only.")
    stride_opt = typer.Option(1, "--stride", min=1, help="Take every STRIDE-th window of the training runs as a super event (1: all of them).")
    spacing_opt = typer.Option(KMEANS_DEFAULTS["spacing"], "--spacing", min=1, metavar="SAMPLES", help="Samples between consecutive sub-events of a super event (the sub-event period; 1: adjacent samples), so a super event spans (N - 1) x SAMPLES + 1 samples.")
    noise_opt = typer.Option(3, "--noise-runs", min=0, metavar="RUNS", help="Healthy runs of the --base scenario with its declared noise (seeds 10000 + RUNS x --seed + i): each detector threshold of the written diagnoser is at least twice the largest healthy residual of those runs on its column, so the healthy noise does not open it (0: no floor).")
    json_opt = typer.Option(False, "--json", help="Print a JSON summary (counts, cost curve, fitness) on stdout.")
    strict_opt = typer.Option(False, "--strict", help="Fail (exit 5, nothing kept) when the written diagnoser "
                                                      "misses any of its training faults (else a warning).")

    @extract_app.command("kmeans")
    def kmeans_cmd(spec: str = spec_arg, scenarios: Optional[List[str]] = scen_opt, faults: Optional[str] = faults_opt,
                   base: str = base_opt, start: float = start_opt, centres: str = centres_opt,
                   sweep: Optional[str] = sweep_opt, sequence: int = seq_opt, restarts: int = restarts_opt,
                   seed: int = seed_opt, threshold: float = thr_opt, detect: float = detect_opt,
                   sub_cut: float = sub_opt, cut: float = cut_opt, output: str = out_opt,
                   diagnoser: Optional[str] = diag_opt, as_json: bool = json_opt,
                   stride: int = stride_opt, strict: bool = strict_opt, ramp: float = ramp_opt,
                   spacing: int = spacing_opt, noise_runs: int = noise_opt) -> None:
        """Extract rules by k-means clustering of residuals (thesis 5.2.4.3.2, 6.3.2.1).

        Simulates the fault model and the healthy model over the fault types,
        clusters the residuals (sub-events), takes every run's windows of the
        last N sub-events as super events and writes one rule per fault type:
        IF its super events THEN the fault sizes it injected.
        """
        from ..api.diagnosers import extract_kmeans

        _report(_extract(extract_kmeans, spec, _options(locals()), output=output, diagnoser=diagnoser), restarts,
                as_json)

    @extract_app.command("ga")
    def ga_cmd(spec: str = spec_arg, scenarios: Optional[List[str]] = scen_opt, faults: Optional[str] = faults_opt,
               base: str = base_opt, start: float = start_opt, centres: str = centres_opt,
               sweep: Optional[str] = sweep_opt, sequence: int = seq_opt, restarts: int = restarts_opt,
               seed: int = seed_opt, threshold: float = thr_opt, detect: float = detect_opt,
               sub_cut: float = sub_opt, cut: float = cut_opt, output: str = out_opt,
               diagnoser: Optional[str] = diag_opt, as_json: bool = json_opt, stride: int = stride_opt,
               strict: bool = strict_opt, ramp: float = ramp_opt, spacing: int = spacing_opt,
               noise_runs: int = noise_opt,
               population: int = typer.Option(30, "--population", min=2, help="Chromosomes per generation."),
               generations: int = typer.Option(40, "--generations", min=1, help="Number of generations."),
               elite: int = typer.Option(2, "--elite", min=0, help="Best chromosomes kept unchanged each generation."),
               crossover: float = typer.Option(0.8, "--crossover", help="One-point crossover probability per pair."),
               mutation: float = typer.Option(0.01, "--mutation", help="Bit-flip probability per bit."),
               fitness_stride: int = typer.Option(5, "--fitness-stride", min=1, help="Use every STRIDE-th training sample in the fitness (eq 5-13).")) -> None:
        """Extract rules by a genetic algorithm over the rule consequents (thesis 5.2.4.3.1, eqs 5-12, 5-13).

        The antecedents are the k-means super events; the chromosome codes
        each rule's fault labels, the fitness is the squared error between the
        injected and the computed fault vectors over the training runs.
        """
        from ..api.diagnosers import GAOptions, extract_ga

        ga = GAOptions(population=population, generations=generations, elite=elite, crossover=crossover,
                       mutation=mutation, fitness_stride=fitness_stride)
        _report(_extract(extract_ga, spec, _options(locals()), output=output, diagnoser=diagnoser, ga=ga), restarts,
                as_json)
