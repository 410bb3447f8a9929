"""The command line of fleet runs: the ``--workers`` and ``--scheduler`` options, and the fleet's report.

A command given several inputs, a folder or a glob builds its option object
(:mod:`fddcli.runtime.tasks`) and hands it to :func:`run_fleet`, which checks
``-o``, runs the assets (:func:`fddcli.runtime.fleet.run_assets`) and prints
the fleet's table (stderr) or ``--json`` summary (stdout), each asset's error
line, and exits 4, 1 or 0.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from ..errors import ExitCode, UsageError
from ..runtime.fleet import SCHEDULER_ENV, fleet_mode


def workers_option():
    return typer.Option(None, "--workers", min=1, metavar="N",
                        help="Fleet runs (several inputs, a folder or a glob): local worker processes "
                             "(default: the number of cores; 1 runs in this process).")


def scheduler_option():
    return typer.Option(None, "--scheduler", metavar="tcp://HOST:PORT",
                        help=f"Fleet runs: run the assets on this dask.distributed scheduler "
                             f"(default: ${SCHEDULER_ENV} when set, else local workers).")


def _out_dir(output: Optional[str]) -> str | None:
    """The folder of a fleet's ``-o``: an existing folder, or one ending in '/' (created); exit 2 otherwise."""
    if not output:
        return None
    out_dir = output.rstrip("/") or "/"
    if Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise UsageError("a fleet writes one file per asset: -o takes a folder (DIR/), but this is a file", output)
    if not output.endswith("/") and not Path(out_dir).is_dir():  # o.csv would become a folder
        raise UsageError("a fleet writes one file per asset: -o takes a folder (DIR/), but this is no folder; "
                         "end it in '/' to create it", output)
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return out_dir


def run_fleet(options, inputs: list[str], output: Optional[str], exit_zero: bool, workers: Optional[int],
              scheduler: Optional[str], as_json: bool = False) -> None:
    """Run the command of ``options`` over every asset of ``inputs`` and report the fleet; exit 4, 1 or 0."""
    from ..runtime.fleet import fleet_assets, fleet_summary, run_assets
    from .console import tracked
    from .output import emit_json, emit_table

    command = options.command
    assets = fleet_assets(inputs)
    out_dir = _out_dir(output)
    with tracked(f"{command}: assets") as tick:
        results = run_assets(options, assets, out_dir, workers=workers, scheduler=scheduler, tick=tick)
    summary = fleet_summary(command, results)
    if as_json:
        emit_json(summary)
    else:
        emit_table(f"fdd {command}: {len(results)} assets, {summary['totals']['faulty']} with a fault, "
                   f"{summary['totals']['errors']} bad",
                   ("asset", "status", "rows", "faults", "output or error"),
                   [(r.asset, r.status, "" if r.rows is None else str(r.rows),
                     ", ".join(f["name"] for f in r.faults), r.error or r.output or "") for r in results])
    for r in results:
        if r.status == "error":  # an error, so shown under --quiet too, like every error
            sys.stderr.write(f"asset '{r.asset}': {r.error}\n")
    if summary["totals"]["errors"]:
        raise typer.Exit(int(ExitCode.DATA))
    if summary["totals"]["faulty"] and not exit_zero:
        raise typer.Exit(int(ExitCode.FAULT))


__all__ = ["fleet_mode", "run_fleet", "scheduler_option", "workers_option"]
