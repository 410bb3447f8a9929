"""``fdd detect --monitor``: stream data through a PCA monitor (section 2.4.3.2)."""
from __future__ import annotations

import json
import sys
from typing import Optional

import typer

from .console import info
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION


def _check_columns(header: tuple[str, ...], model, file: str) -> list[int]:
    from ..errors import DataError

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


def detect(
    data: str = typer.Argument(..., metavar="DATA.csv|-", help="Data to monitor: CSV with a header row, or '-'."),
    monitor: str = typer.Option(..., "--monitor", "-m", metavar="MONITOR.yaml",
                                help="The monitor written by 'fdd pca fit'."),
    statistic: str = typer.Option("either", "--statistic", metavar="STAT",
                                  help="Alarm on 't2', 'spe', 'either' (default) or 'both' exceeding its limit."),
    persist: int = typer.Option(1, "--persist", min=1, metavar="K",
                                help="Alarm only after K consecutive exceedances."),
    exit_zero: bool = typer.Option(False, "--exit-zero", help="Exit 0 even when an alarm is raised."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the per-sample CSV here (default: stdout, unless --json)."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Print a JSON summary on stdout: alarm rate, first alarm, contributions."),
    chunk_rows: int = CHUNK_OPTION,
    fmt: Optional[str] = FORMAT_OPTION,
    follow: bool = FOLLOW_OPTION,
) -> None:
    """Per-sample Hotelling T², SPE, their limits and an alarm; exit 1 when an alarm is raised."""
    from ..data import check_format
    from ..detect.pca import contributions, model_from_spec
    from ..detect.stream import STATISTICS, MonitorStream, stream_detect
    from ..sidecar import write_sidecar
    from ..spec.monitor import load_monitor

    if statistic not in STATISTICS:
        raise typer.BadParameter(f"expected 't2', 'spe', 'either' or 'both', but found '{statistic}'",
                                 param_hint="--statistic")
    model = model_from_spec(load_monitor(monitor))
    stream = MonitorStream(model, statistic, persist)
    write_csv = output is not None or not as_json
    run = stream_detect(stream, data, output if write_csv else False, check_format(fmt), chunk_rows, follow,
                        lambda header, file: _check_columns(header, model, file))
    first_time, file = run.first_time, run.file
    if write_csv:
        write_sidecar(output, "detect", command="detect", monitor=monitor, statistic=statistic, persist=persist)
    evaluated = max(stream.samples - model.lags + 1, 0)
    rate = stream.alarms / evaluated if evaluated else 0.0
    first = None
    if stream.first_alarm is not None:
        fa = stream.first_alarm
        first = {"sample": fa.sample, "time": first_time, "t2": fa.t2, "spe": fa.spe,
                 "contributions": contributions(fa.row, model)}
    if as_json:
        doc = {"kind": "detect", "version": 1, "data": file, "monitor": monitor, "statistic": statistic,
               "persist": persist, "samples": stream.samples, "evaluated": evaluated, "alarms": stream.alarms,
               "alarm_rate": rate, "t2_limit": model.t2_limit, "spe_limit": model.spe_limit, "first_alarm": first}
        sys.stdout.write(json.dumps(doc) + "\n")
    if first is None:
        info(f"{stream.samples} samples, no alarm ({statistic})")
    else:
        when = f"time {first_time:g}" if first_time is not None else f"sample {first['sample']}"
        top = first["contributions"]
        info(f"{stream.samples} samples, {stream.alarms} alarms ({100 * rate:.2f} %); first alarm at {when}: "
             f"T² {first['t2']:.4g} (limit {model.t2_limit:.4g}), SPE {first['spe']:.4g} "
             f"(limit {model.spe_limit:.4g}); largest reconstruction-based contribution: "
             f"SPE '{top['spe'][0]['variable']}', T² '{top['t2'][0]['variable']}'")
        if not exit_zero:
            raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command("detect")(detect)
