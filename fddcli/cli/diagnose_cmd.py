"""``fdd diagnose``: run an FDES/FDEDS diagnoser over a residual CSV."""
from __future__ import annotations

import json
import sys
from typing import Optional

import typer

from ..errors import ExitCode, UsageError


def register(app: typer.Typer) -> None:
    @app.command("diagnose")
    def diagnose(
        data: str = typer.Argument(..., help="Residual CSV with a header row ('-' reads stdin), e.g. the output of 'fdd residuals'."),
        rules: str = typer.Option(..., "--rules", "-r", help="Diagnoser spec (kind: diagnoser) or a rule spec (kind: fuzzy) whose 'fdes'/'fdeds' system is run as a diagnoser."),
        kind: str = typer.Option("fdes", "--kind", help="Diagnoser kind: 'fdes' (rules give the fault degree) or 'fdeds' (rules give its change, integrated over the sample time)."),
        form: Optional[str] = typer.Option(None, "--form", help="FDES form: 'rules' (recurrent rule base) or 'transitions' (event transition matrices); default: rules when the spec has them."),
        bind: Optional[list[str]] = typer.Option(None, "--bind", metavar="INPUT=COLUMN[:SCALE]",
                                                 help="Read rule input (or diagnoser source) INPUT from COLUMN "
                                                      "(several: 'c1,c2,c3', combined by RMS) divided by SCALE; "
                                                      "overrides the spec's 'sources'. Repeatable."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print the isolated faults and places as JSON on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
        exit_zero: bool = typer.Option(False, "--exit-zero", help="Exit 0 even when a fault place crosses its threshold."),
    ) -> None:
        """Diagnose faults from residuals with an FDES or FDEDS diagnoser (thesis chapters 5 and 6).

        Writes 'time', one column per place (its fault degree or membership)
        and one 'alarm.<place>' column (0 or 1) per place with a threshold.
        The isolated faults, ranked by degree, go to stderr (or to stdout
        with --json). Exits 1 when any fault place crosses its threshold.
        """
        import numpy as np

        from ..diagnose.build import build
        from ..diagnose.run import run
        from ..io import read_table, write_table
        from ..sidecar import write_sidecar
        from ..spec.document import load_spec
        from .console import info

        if kind not in ("fdes", "fdeds"):
            raise UsageError(f"--kind must be 'fdes' or 'fdeds', but found '{kind}'")
        if form not in (None, "rules", "transitions"):
            raise UsageError(f"--form must be 'rules' or 'transitions', but found '{form}'")
        diag = build(load_spec(rules, ("diagnoser", "fuzzy")), bind)
        table = read_table(data)
        res = run(diag, table, kind, form)
        with_thr = [i for i, t in enumerate(res.thresholds) if not np.isnan(t)]
        columns = ["time", *res.place_names, *(f"alarm.{res.place_names[i]}" for i in with_thr)]
        if output or not as_json:
            write_table(columns, np.column_stack([res.time, res.places, res.alarms[:, with_thr].astype(float)]),
                        output)
            write_sidecar(output, "diagnosis", command="diagnose", spec=rules, diagnoser_kind=kind, form=res.form,
                          thresholds={res.place_names[i]: float(res.thresholds[i]) for i in with_thr})
        opened = np.flatnonzero(res.gate)
        summary = {
            "version": 1, "diagnoser": diag.name, "kind": kind, "form": res.form, "samples": int(res.time.size),
            # without a detector the places run from the first sample: nothing was detected
            "detected_at": float(res.time[opened[0]]) if opened.size and diag.detector is not None else None,
            "faults": [{"name": f.name, "degree": f.degree, "percent": f.percent, "peak": f.peak,
                        "first_time": f.first_time, "rank": f.rank} for f in res.faults],
            "places": [{"name": n, "threshold": None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                        "final": float(res.places[-1, i]), "peak": float(res.places[:, i].max())}
                       for i, n in enumerate(res.place_names)],
        }
        if as_json:
            sys.stdout.write(json.dumps(summary, indent=2) + "\n")
        else:
            from rich.markup import escape
            from rich.table import Table

            title = (f"{diag.name} [{kind} {res.form}]: {res.time.size} samples, "
                     + ("no detector" if diag.detector is None else
                        f"detector fired at t = {summary['detected_at']:g}" if opened.size else "no detection"))
            t = Table(title=escape(title))
            for col in ("rank", "fault", "degree", "peak", "first isolated"):
                t.add_column(col)
            for f in res.faults:
                t.add_row(str(f.rank), f.name, f"{f.degree:.3f}", f"{f.peak:.3f}", f"{f.first_time:g}")
            if not res.faults:
                t.add_row("-", "no fault isolated", "", "", "")
            info(t)
        if res.fault_found and not exit_zero:
            raise typer.Exit(int(ExitCode.FAULT))
