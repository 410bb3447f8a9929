"""``fdd extract kmeans|ga``: extract a diagnoser's rule base from a plant's fault model (thesis 5.2.4.3, 6.3.2.1)."""
from __future__ import annotations

import os
from typing import List, Optional

import typer

from ..errors import UsageError

#: the training faults without --scenarios: each fault alone at half of its reference size
DEFAULT_SCENARIOS = "single:50%"


def _common(spec, scenarios, faults, base, start, centres, sequence, restarts, seed, threshold, detect, sub_cut,
            cut, sweep, stride, ramp=0.0, spacing=1):
    from ..api import load_plant
    from ..diagnose.extract import extract_kmeans, parse_scenarios, training_set, with_ramps
    from .console import info, tracked

    if centres != "auto" and not (centres.isdigit() and int(centres) >= 1):
        raise UsageError(f"--centres must be a positive whole number or 'auto', but found '{centres}'")
    if sequence < 1:
        raise UsageError(f"--sequence must be at least 1, but found '{sequence}'")
    if not 0.0 <= threshold <= 1.0:
        raise UsageError(f"--threshold must be in [0, 1], but found '{threshold:g}'")
    try:
        ks = [int(k) for k in sweep.split(",")] if sweep else None
    except ValueError:
        raise UsageError(f"--sweep expects whole numbers separated by commas, but found '{sweep}'") from None
    plant = load_plant(spec)
    from .commanded import commanded_note

    commanded_note(plant, "the training residuals")
    fault_list = [f.strip() for f in faults.split(",") if f.strip()] if faults else None
    if ramp < 0:
        raise UsageError(f"--ramp must be 0 (abrupt only) or a positive number of seconds, but found '{ramp:g}'")
    types = with_ramps(parse_scenarios(plant, scenarios or [DEFAULT_SCENARIOS], fault_list), ramp)
    info(f"simulating {len(types)} fault types of '{plant.name}' (fault model vs healthy model)")
    with tracked(f"simulating {len(types)} fault types") as advance:
        def each(i, n, name):  # a line per training simulation: a long one shows which it is
            info(f"  {i + 1}/{n}: {name}")
            advance(i, n, name)

        data = training_set(plant, types, base, start, progress=each)
    ex = extract_kmeans(plant, data, centres if centres == "auto" else int(centres), sequence, restarts, seed,
                        sub_cut=sub_cut, super_cut=cut, threshold=threshold, detect=detect, sweep=ks,
                        plant_name=plant.name, stride=stride, spacing=spacing)
    if ex.costs:
        from rich.table import Table

        t = Table(title=f"k-means cost J (eq 5-14), lowest of {restarts} restarts")
        t.add_column("centres")
        t.add_column("J")
        for k, j in ex.costs:
            t.add_row(str(k) + (" *" if k == ex.settings["centres"] else ""), f"{j:.6g}")
        info(t)
    return plant, data, ex


def _write(ex, output: str, diagnoser: Optional[str]) -> str:
    from ..diagnose.extract import diagnoser_text, rules_text
    from ..data import atomic_output

    with atomic_output(output) as fh:
        fh.write(rules_text(ex))
    diag = diagnoser or os.path.join(os.path.dirname(output), os.path.splitext(os.path.basename(output))[0]
                                     + "_diagnoser.yaml")
    rel = os.path.relpath(output, os.path.dirname(os.path.abspath(diag)) or ".")
    with atomic_output(diag) as fh:
        fh.write(diagnoser_text(ex, rel))
    return diag


def _isolation(ex, data, diag: str, strict: bool) -> list:
    """Run the written diagnoser on its training runs; warn (or, with --strict, fail) for every
    training fault it does not isolate."""
    from ..diagnose.extract import training_isolation
    from ..errors import NumericalError
    from .console import warn

    found = training_isolation(ex, data, diag)
    label = {t.name: ex.label(i) for i, t in enumerate(ex.types)}
    missed = [f for f in found if not f.hit]
    if missed:
        what = "; ".join(f"'{label[f.type]}' (isolated: " + (", ".join(repr(p) for p in f.isolated) or "none") + ")"
                         for f in missed)
        msg = (f"the extracted rules isolate {len(found) - len(missed)} of their {len(found)} training fault"
               f"{'s' if len(found) > 1 else ''}: '{diag}' run on its own training residuals misses {what}; "
               "try another --base scenario (one whose inputs make the fault show in the residuals), more "
               "--centres or a lower --threshold")
        if strict:
            raise NumericalError(msg)
        warn(msg)
    from ..api.results import TrainingIsolation

    return [TrainingIsolation(type=f.type, injected=list(f.injected), isolated=list(f.isolated), hit=f.hit)
            for f in found]


def _checked(ex, data, output: str, diag: str, strict: bool) -> list:
    """:func:`_isolation`, removing the written files when --strict fails."""
    try:
        return _isolation(ex, data, diag, strict)
    except Exception:
        if strict:
            for path in (output, diag):
                if os.path.exists(path):
                    os.remove(path)
        raise


def _report(ex, fitness: float, output: str, diag: str, as_json: bool, extra: dict | None = None) -> None:
    from .console import info

    from ..api import extraction
    from .output import emit_json

    doc = extraction(ex, fitness, output, diag, **(extra or {}))
    if as_json:
        emit_json(doc)
    missing = ex.without_rule()
    if missing:
        from .console import warn

        warn(f"no rule for {', '.join(repr(ex.label(i)) for i in missing)}: every super event of "
             f"{'its' if len(missing) == 1 else 'their'} training runs occurs more often in another fault type's "
             "runs, so the rules never name it; try more --centres or a longer --sequence")
    info(f"{ex.method}: {doc.centres} sub-events, {doc.super_events} super events of {ex.sequence}, "
         f"{doc.rules} rules for {doc.types} fault types (the healthy one included)"
         + (f", none for {', '.join(repr(ex.label(i)) for i in missing)}" if missing else "")
         + f"; J = {ex.cost:.6g}, fitness (eq 5-13) = {fitness:.6g}; wrote {output} and {diag}")


#: the extraction settings' defaults, which fdd diagnoser tune compares its choice with
KMEANS_DEFAULTS = {"centres": "auto", "sequence": 20, "spacing": 1, "cut": 0.01, "threshold": 0.5}


def register(app: typer.Typer) -> None:
    extract_app = typer.Typer(help="Extract FDES rule bases from a plant's fault model (k-means or genetic algorithm).",
                              no_args_is_help=True)
    app.add_typer(extract_app, name="extract")

    spec_arg = typer.Argument(..., metavar="PLANT.yaml", help="Plant spec (kind: plant) whose fault model is simulated.")
    scen_opt = typer.Option(None, "--scenarios", "-s", help="Fault types to train on, repeatable or comma-separated: a plant scenario name, 'fault=size+fault=size', or 'single:|double:|triple:SIZE/SIZE' (every combination of the --faults); a SIZE is in the fault's unit or 'P%' of its declared nominal (else of its bounds' width), and must lie within its bounds; an item ending in '~SECONDS' ramps its faults in over SECONDS (incipient). Default 'single:50%' (each fault alone at half its reference: its nominal, else its bounds' width).")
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
                   spacing: int = spacing_opt) -> None:
        """Extract rules by k-means clustering of residuals (thesis 5.2.4.3.2, 6.3.2.1).

        Simulates the fault model and the healthy model over the fault types,
        clusters the residuals (sub-events), takes every run's windows of the
        last N sub-events as super events and writes one rule per fault type:
        IF its super events THEN the fault sizes it injected.
        """
        from ..diagnose.ga import fitness, fitness_data

        plant, data, ex = _common(spec, scenarios, faults, base, start, centres, sequence, restarts, seed, threshold,
                                  detect, sub_cut, cut, sweep, stride, ramp, spacing)
        diag = _write(ex, output, diagnoser)
        isolation = _checked(ex, data, output, diag, strict)
        _report(ex, fitness(fitness_data(ex, data), ex.consequents), output, diag, as_json,
                {"training_isolation": isolation})

    @extract_app.command("ga")
    def ga_cmd(spec: str = spec_arg, scenarios: Optional[List[str]] = scen_opt, faults: Optional[str] = faults_opt,
               base: str = base_opt, start: float = start_opt, centres: str = centres_opt,
               sweep: Optional[str] = sweep_opt, sequence: int = seq_opt, restarts: int = restarts_opt,
               seed: int = seed_opt, threshold: float = thr_opt, detect: float = detect_opt,
               sub_cut: float = sub_opt, cut: float = cut_opt, output: str = out_opt,
               diagnoser: Optional[str] = diag_opt, as_json: bool = json_opt, stride: int = stride_opt,
               strict: bool = strict_opt, ramp: float = ramp_opt, spacing: int = spacing_opt,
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
        from ..diagnose.ga import fitness, fitness_data, genetic, with_consequents

        from .console import tracked

        if elite >= population:
            raise UsageError(f"--elite must be smaller than --population ({population}), but found '{elite}'")
        plant, data, ex = _common(spec, scenarios, faults, base, start, centres, sequence, restarts, seed, threshold,
                                  detect, sub_cut, cut, sweep, stride, ramp, spacing)
        fd = fitness_data(ex, data, stride=fitness_stride)
        with tracked(f"genetic algorithm, {generations} generations") as advance:
            res = genetic(fd, len(ex.rule_types), [len(lv) for lv in ex.levels], population, generations, elite,
                          crossover, mutation, seed, progress=advance)
        ga = with_consequents(ex, res.consequents, "ga", {"population": population, "generations": generations})
        diag = _write(ga, output, diagnoser)
        isolation = _checked(ga, data, output, diag, strict)
        known = fitness(fd, ex.consequents)
        _report(ga, res.fitness, output, diag, as_json,
                {"history": list(res.history), "kmeans_fitness": known, "training_isolation": isolation})
