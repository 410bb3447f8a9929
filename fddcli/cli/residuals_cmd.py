"""``fdd residuals``: residuals r = y − ŷ of a modelled plant from measured data (sections 2.2.1, 6.2.1)."""
from __future__ import annotations

from typing import List, Optional

import typer

from .console import info
from .dataopts import CHUNK_OPTION, FORMAT_OPTION, comma_list
from .fleet import fleet_mode, run_fleet, scheduler_option, workers_option
from .output import emit_json, options


def _numbers(text: str | None, number, example: str, option: str):
    """The comma-separated numbers of ``option`` (None when not given)."""
    if text is None:
        return None
    try:
        return [number(v) for v in text.split(",")]
    except ValueError:
        raise typer.BadParameter(f"expected comma-separated numbers such as '{example}', but found '{text}'",
                                 param_hint=option) from None


def residuals(
    ctx: typer.Context,
    spec: str = typer.Argument(..., metavar="SPEC.yaml",
                               help="Plant spec (kind: plant); with --method fdeds an FDEDS model (kind: fdeds)."),
    data: List[str] = typer.Argument(..., metavar="DATA.csv|-...",
                               help="Measured data: 'time', the plant's inputs and measured outputs, or for "
                                    "--method fdeds the observable events and measured places ('-' for stdin); "
                                    "several files, a folder or a glob run a fleet (one asset each)."),
    method: str = typer.Option("model", "--method", metavar="METHOD",
                               help="'model' (open-loop simulation with the measured inputs), 'luenberger' "
                                    "(observer, eqs 5-5/5-7), 'parity' (parity space, eqs 2-2/2-3) or 'fdeds' "
                                    "(event-based observer of an FDEDS model, eq 5-11) or 'structural' (one "
                                    "residual per MSO set, its sequential generator integrated; see "
                                    "'fdd structure resgen')."),
    observer: Optional[str] = typer.Option(None, "--observer", metavar="OBSERVER.yaml",
                                           help="Observer gain file (kind: observer), e.g. from 'fdd observer "
                                                "train' (luenberger, fdeds)."),
    gain: str = typer.Option("kalman", "--gain", metavar="DESIGN",
                             help="Gain design without --observer: 'kalman' (steady-state Kalman gain on the "
                                  "(linearised) model) or 'place' (pole placement, with --poles)."),
    q: Optional[str] = typer.Option(None, "--q", metavar="Q1,Q2,...",
                                    help="--gain kalman: the diagonal of the process-noise covariance Q, one value "
                                         "per state in its unit squared per second (default: scaled from the "
                                         "plant's magnitudes and slowest rate so that no state-entering fault is "
                                         "absorbed; see docs/pca.md)."),
    r: Optional[str] = typer.Option(None, "--r", metavar="R1,R2,...",
                                    help="--gain kalman: the diagonal of the measurement-noise covariance R, one "
                                         "value per measured output in its unit squared (default: nominal²)."),
    measured: Optional[str] = typer.Option(None, "--measured", metavar="PLACE,...",
                                           help="fdeds: the measured places (default: every place with a column "
                                                "in the data)."),
    states: bool = typer.Option(False, "--states",
                                help="fdeds: also write the observer's place estimates as 'q.<place>' columns."),
    poles: Optional[str] = typer.Option(None, "--poles", metavar="P1,P2,...",
                                        help="Observer poles for --gain place, one per state (e.g. '-5,-6,-1+2j,-1-2j')."),
    order: int = typer.Option(2, "--order", min=1, metavar="S", help="Window order s of the parity relations."),
    raw: bool = typer.Option(False, "--raw", help="Write y − ŷ in output units (no normalisation into [−1, 1])."),
    mso: Optional[List[str]] = typer.Option(None, "--mso", metavar="NAME",
                                            help="structural: an MSO set by name (MSO1, ... as 'fdd structure mso' "
                                                 "numbers them; T1, ... of a static plant as 'fdd structure resgen' "
                                                 "prints them); repeatable (default: the first minimal selection "
                                                 "keeping the sets' isolability)."),
    as_json: bool = typer.Option(False, "--json",
                                 help="structural: print the residuals, their fault signature matrix and "
                                      "thresholds as JSON on stdout instead of the CSV (with -o, the CSV still "
                                      "goes to the file)."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the residual CSV here (default: stdout); for a fleet a folder "
                                              "DIR/ that gets DIR/<asset>.csv."),
    fmt: Optional[str] = FORMAT_OPTION,
    chunk_rows: int = CHUNK_OPTION,
    workers: Optional[int] = workers_option(),
    scheduler: Optional[str] = scheduler_option(),
) -> None:
    """Write 'time' and one residual column 'r.<output>' per measured output, normalised by its nominal value.

    With --method structural, one column 'r.<MSO>' per MSO set instead,
    and the sidecar of -o FILE holds the sets' fault signature matrix and
    alarm thresholds, from which 'fdd diagnose FILE' isolates by
    consistency.
    """
    from ..api.detection import ResidualOptions, residuals as residuals_of
    from ..data import check_format

    with options():
        ResidualOptions(method=method)  # the method is checked first
    _check_method(method, mso, as_json, data)
    fmt = check_format(fmt)
    pole_list = _numbers(poles, lambda p: complex(p.strip().replace(" ", "")), "-2,-3,-1+2j,-1-2j", "--poles")
    names = comma_list(measured)
    if method == "structural":  # one data file (_check_method)
        return _structural(spec, data[0], output, mso or [], raw, fmt, chunk_rows, as_json)
    if fleet_mode(data) and not output:
        from ..errors import UsageError

        raise UsageError("a fleet's residuals go to one file per asset: give -o DIR/")
    settings = dict(method=method, observer=observer, gain=gain, poles=pole_list, order=order, raw=raw,
                    measured=names, states=states, q=_numbers(q, float, "1e-6,1e-6,1e-6", "--q"),
                    r=_numbers(r, float, "1e-6,1e-6,1e-6", "--r"))
    if fleet_mode(data):  # each asset makes the option object: a bad value is each asset's error line
        from ..runtime.tasks import ResidualsOptions

        return run_fleet(ResidualsOptions(spec, tuple(settings.items()), fmt, chunk_rows), data, output, True,
                         workers, scheduler)
    with options():
        run = residuals_of(spec, data[0], "-" if output is None else output, fmt=fmt, chunk_rows=chunk_rows, **settings)
    _report(run, spec, output, method, raw)


def _check_method(method, mso, as_json, data) -> None:
    """--mso and --json go with --method structural only, which runs one data file."""
    if method != "structural" and (mso or as_json):
        raise typer.BadParameter("applies to --method structural only", param_hint="--mso" if mso else "--json")
    if method == "structural" and fleet_mode(data):
        raise typer.BadParameter("structural residuals run one data file at a time (its sidecar holds their fault "
                                 "signatures); run the command once per asset", param_hint="--method")


def _report(run, spec, output, method, raw) -> None:
    """The sidecar of -o FILE and a line on stderr: which residuals over how many samples, their peaks."""
    from ..data.sidecar import write_sidecar

    residual = [c for c in run.columns if c.startswith("r.")]
    peaks = ", ".join(f"{n} {v:.3g}" for n, v in zip(residual, run.peak))
    if method == "fdeds":
        write_sidecar(output, "residuals", command="residuals", spec=spec, method="fdeds")
        info(f"fdeds observer of '{run.name}' over {run.samples} samples (dt {run.dt:g}), measured "
             f"{', '.join(c[2:] for c in residual)}; largest |r|: {peaks}")
        return
    write_sidecar(output, "residuals", command="residuals", spec=spec, method=method, normalised=not raw)
    from .commanded import commanded_note

    commanded_note(spec, "residuals")
    info(f"{method} residuals of {len(run.columns) - 1} signals over {run.samples} samples; largest |r|: {peaks}")


def _structural(spec, data, output, mso, raw, fmt, chunk_rows, as_json) -> None:
    """--method structural: write the residuals, then the sidecar with their signatures (or --json)."""
    from ..api import residuals as residuals_of
    from ..data.sidecar import write_sidecar

    rep = residuals_of(spec, data, output or (None if as_json else "-"), method="structural", mso=mso, raw=raw,
                       fmt=fmt, chunk_rows=chunk_rows)
    doc = rep.to_dict()
    write_sidecar(output, "residuals", command="residuals", spec=spec, method="structural", normalised=not raw,
                  faults=doc["faults"], residuals=doc["residuals"], fsm=doc["fsm"])
    if as_json:
        emit_json(rep)
    peaks = ", ".join(f"{r.name} {r.peak:.3g}" for r in rep.residuals if r.peak is not None)
    info(f"structural residuals of {len(rep.residuals)} MSO sets over {rep.samples} samples; largest |r|: {peaks}")


def register(app: typer.Typer) -> None:
    app.command("residuals")(residuals)
