"""``fdd detect --monitor``: stream data through a PCA monitor (section 2.4.3.2)."""
from __future__ import annotations

from typing import List, Optional

import typer

from .console import info, warn
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION
from .fleet import fleet_mode, run_fleet, scheduler_option, workers_option


def detect(
    ctx: typer.Context,
    data: List[str] = typer.Argument(..., metavar="DATA.csv|-...", help="Data to monitor: CSV with a header row, or '-'; several files, a folder or a glob run a fleet (one asset each)."),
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
    workers: Optional[int] = workers_option(),
    scheduler: Optional[str] = scheduler_option(),
    chunk_rows: int = CHUNK_OPTION,
    fmt: Optional[str] = FORMAT_OPTION,
    follow: bool = FOLLOW_OPTION,
) -> None:
    """Per-sample Hotelling T², SPE, their limits and an alarm; exit 1 when an alarm is raised."""
    from ..api import monitor as run_monitor
    from ..data import check_format
    from ..data.sidecar import write_sidecar
    from .output import emit_json, options

    fields = {"statistic": statistic, "persist": persist, "fmt": check_format(fmt), "chunk_rows": chunk_rows,
              "follow": follow}
    if fleet_mode(data):
        from ..runtime.tasks import DetectOptions

        return run_fleet(DetectOptions(monitor, tuple(fields.items()), exit_zero), data, output, exit_zero, workers,
                         scheduler, as_json)
    write_csv = output is not None or not as_json
    with options():
        res = run_monitor(monitor, data[0], ("-" if output is None else output) if write_csv else False, **fields)
    ignored = res.ignored if isinstance(res.ignored, list) else []
    if ignored:
        warn(f"ignored {len(ignored)} column{'s' * (len(ignored) != 1)} the monitor was not fitted on: "
             f"{', '.join(repr(c) for c in ignored)}")
    if write_csv:
        write_sidecar(output, "detect", command="detect", monitor=monitor, statistic=statistic, persist=persist)
    if as_json:
        emit_json(res, indent=None)
    first = res.first_alarm
    if first is None:
        info(f"{res.samples} samples, no alarm ({statistic})")
    else:
        when = f"time {first.time:g}" if first.time is not None else f"sample {first.sample}"
        top = first.contributions
        info(f"{res.samples} samples, {res.alarms} alarms ({100 * res.alarm_rate:.2f} %); first alarm at {when}: "
             f"T² {first.t2:.4g} (limit {res.t2_limit:.4g}), SPE {first.spe:.4g} "
             f"(limit {res.spe_limit:.4g}); largest reconstruction-based contribution: "
             f"SPE {_largest(top['spe'])}, T² {_largest(top['t2'])}")
        if not exit_zero:
            raise typer.Exit(1)


def _largest(rows) -> str:
    """The variable with the largest contribution, or the variables tied for it."""
    from ..api.monitoring import contribution_leaders

    names = contribution_leaders(rows)
    if len(names) == 1:
        return f"'{names[0]}'"
    return f"a tie of {', '.join(repr(n) for n in names)} (no variable stands out)"


def register(app: typer.Typer) -> None:
    app.command("detect")(detect)
