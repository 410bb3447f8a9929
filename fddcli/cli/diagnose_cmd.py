"""``fdd diagnose``: run an FDES/FDEDS diagnoser over a residual CSV."""
from __future__ import annotations

from typing import List, Optional

import typer

from ..errors import ExitCode, UsageError
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION
from .fleet import fleet_mode, run_fleet, scheduler_option, workers_option
from .output import emit_json, emit_table


def diagnose(
    ctx: typer.Context,
    data: List[str] = typer.Argument(..., help="Residual CSV with a header row ('-' reads stdin), e.g. the output of 'fdd residuals'; several files, a folder or a glob run a fleet (one asset each)."),
    rules: Optional[str] = typer.Option(None, "--rules", "-r", help="Diagnoser spec (kind: diagnoser) or a rule spec (kind: fuzzy) whose 'fdes'/'fdeds' system is run as a diagnoser; without it, structural residuals are diagnosed by consistency with their fault signatures (--signatures, or the residual file's sidecar)."),
    signatures: Optional[str] = typer.Option(None, "--signatures", metavar="FSM.json", help="Without --rules: the fault signature matrix and thresholds of structural residuals, the sidecar or --json of 'fdd residuals --method structural' (default: DATA's own sidecar)."),
    threshold: Optional[float] = typer.Option(None, "--threshold", metavar="TAU", help="Signatures: alarm when |r| exceeds TAU, for every residual (default: each residual's own threshold from the signatures)."),
    persistence: int = typer.Option(1, "--persistence", min=1, metavar="N", help="Signatures: a residual alarms after N consecutive samples over its threshold."),
    match: str = typer.Option("consistent", "--match", help="Signatures: 'consistent' (a fault explains every alarmed residual) or 'exact' (the alarmed residuals are exactly its signature)."),
    kind: str = typer.Option("fdes", "--kind", help="Diagnoser kind: 'fdes' (rules give the fault degree) or 'fdeds' (rules give its change, integrated over the sample time)."),
    form: Optional[str] = typer.Option(None, "--form", help="FDES form: 'rules' (recurrent rule base) or 'transitions' (event transition matrices); default: rules when the spec has them."),
    bind: Optional[list[str]] = typer.Option(None, "--bind", metavar="INPUT=COLUMN[:SCALE]",
                                             help="Read rule input (or diagnoser source) INPUT from COLUMN "
                                                  "(several: 'c1,c2,c3', combined by RMS) divided by SCALE; "
                                                  "overrides the spec's 'sources'. Repeatable."),
    output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically); for a fleet a folder DIR/ that gets DIR/<asset>.csv."),
    as_json: bool = typer.Option(False, "--json", help="Print the isolated faults and places as JSON on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
    exit_zero: bool = typer.Option(False, "--exit-zero", help="Exit 0 even when a fault place crosses its threshold."),
    fail_on: str = typer.Option("any", "--fail-on", help="Which isolated faults make the run exit 1: 'any', 'none' or fault place names separated by commas (a CI replay gate)."),
    max_degree: Optional[float] = typer.Option(None, "--max-degree", help="Let an isolated fault through while its degree stays at or below this value in [0, 1]."),
    output_format: Optional[str] = typer.Option(None, "--output-format", help="Print the isolated faults for CI on stdout instead of the CSV: 'github' (workflow-command annotations) or 'junit' (a JUnit XML report, one test case per fault place)."),
    fmt: Optional[str] = FORMAT_OPTION,
    chunk_rows: int = CHUNK_OPTION,
    follow: bool = FOLLOW_OPTION,
    workers: Optional[int] = workers_option(),
    scheduler: Optional[str] = scheduler_option(),
    task_rows: Optional[int] = typer.Option(None, "--task-rows", min=1, metavar="R",
                                            help="Run one long series as a chain of tasks of about R rows, "
                                                 "each handing the diagnoser's state to the next (on "
                                                 "--scheduler, or a local worker with --workers 2 or more); "
                                                 "the result is the single-pass run's. Needs -o FILE "
                                                 "(CSV or TSV) or --json."),
) -> None:
    """Diagnose faults from residuals with an FDES or FDEDS diagnoser (thesis chapters 5 and 6).

    Writes 'time', one column per place (its fault degree or membership)
    and one 'alarm.<place>' column (0 or 1) per place with a threshold.
    The isolated faults, ranked by degree, go to stderr (or to stdout
    with --json). Exits 1 when any fault place crosses its threshold.

    Without --rules, structural residuals ('fdd residuals --method
    structural') are diagnosed by consistency with their fault signature
    matrix: writes 'time', 'alarm.<residual>' and 'consistent.<fault>'
    (0 or 1) and reports the faults that explain every alarmed residual
    (--match exact: whose signature is exactly the alarmed residuals).
    Exits 1 when any residual alarms.
    """
    from ..api.diagnosers import DiagnoseOptions
    from ..data import check_format
    from ..runtime.series import series_runner
    from .console import tracked
    from .consistency import missing_rules

    opts = DiagnoseOptions(kind=kind, form=form, bind=tuple(bind) if bind else None, fail_on=fail_on,
                           max_degree=max_degree, fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    if rules is None and len(data) == 1:
        from ..api.structure import signatures_for
        from .consistency import run_consistency

        sig = signatures_for(data[0], signatures)
        if sig is None:
            raise missing_rules()
        if bind or output_format or follow or task_rows or fail_on != "any" or max_degree is not None:
            raise UsageError("--bind, --output-format, --follow, --task-rows, --fail-on and --max-degree "
                             "apply to a diagnoser (--rules), not to structural residuals")
        return run_consistency(sig, data[0], output, as_json, exit_zero, opts, threshold, persistence, match)
    if rules is None:
        raise missing_rules()
    if signatures is not None or threshold is not None or persistence != 1 or match != "consistent":
        raise UsageError("--signatures, --threshold, --persistence and --match diagnose structural residuals, "
                         "without --rules")
    if output_format not in (None, "github", "junit"):
        raise UsageError(f"--output-format must be 'github' or 'junit', but found '{output_format}'")
    if fleet_mode(data):
        from ..runtime.tasks import DiagnoseTask

        check_format(fmt)
        return run_fleet(DiagnoseTask(rules, opts, exit_zero, task_rows), data, output, exit_zero, workers,
                         scheduler, as_json)
    runner = series_runner(rules, bind, task_rows, data, workers, scheduler, follow, tracked)
    _diagnose_one(rules, data[0], output, as_json, output_format, exit_zero, opts, runner)


def _diagnose_one(rules: str, data: str, output, as_json: bool, output_format, exit_zero: bool, opts, runner) -> None:
    """One series: diagnose it, write its CSV and sidecar, print the faults (table, --json or CI) and exit 1 on one."""
    from ..api import diagnose, load_diagnoser
    from ..api.diagnosers import failing
    from ..data import check_format
    from ..runtime.tasks import write_diagnosis_sidecar
    from .commanded import residuals_note

    residuals_note(data, "the diagnosed")
    diag = load_diagnoser(rules, opts.bind)
    gate = opts.gate(tuple(diag.place_names))
    write = bool(output) or not (as_json or output_format)
    check_format(opts.fmt)
    # stdout is '-'; a chain of tasks is given None, which asks for -o FILE or --json
    target = (output or (None if runner else "-")) if write else False
    d = diagnose(diag, data, target, options=opts, runner=runner)
    if write:
        write_diagnosis_sidecar(output, rules, d)
    failed = failing(d.faults, gate)
    if as_json:
        emit_json(d)
    elif output_format:
        import sys

        from ..report.ci import diagnosis_annotations, diagnosis_cases, github, junit

        anns = diagnosis_annotations(d, failed, diag.name, d.kind, data,
                                     lambda place: diag.reading(diag.place_names.index(place)))
        sys.stdout.write(github(anns.values()) if output_format == "github" else
                         junit(f"fdd diagnose {data}", diagnosis_cases(d, anns, diag.name)))
    else:
        _table(d, diag)
    if failed and not exit_zero:
        raise typer.Exit(int(ExitCode.FAULT))


def _table(d, diag) -> None:
    """The isolated faults, ranked, as a table on stderr."""
    title = (f"{d.diagnoser} [{d.kind} {d.form}]: {d.samples} samples, "
             + ("no detector" if diag.detector is None else
                f"detector fired at t = {d.detected_at:g}" if d.detected_at is not None else "no detection"))
    rows = [(str(f.rank), diag.reading(diag.place_names.index(f.name)), f"{f.degree:.3f}", f"{f.peak:.3f}",
             f"{f.first_time:g}") for f in d.faults]
    emit_table(title, ("rank", "fault", "degree", "peak", "first isolated"),
               rows or [("-", "no fault isolated", "", "", "")])


def register(app: typer.Typer) -> None:
    app.command("diagnose")(diagnose)
