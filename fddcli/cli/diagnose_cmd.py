"""``fdd diagnose``: run an FDES/FDEDS diagnoser over a residual CSV."""
from __future__ import annotations

import json
import sys
from typing import Optional

import typer

from ..errors import ExitCode, UsageError
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION


def register(app: typer.Typer) -> None:
    @app.command("diagnose")
    def diagnose(
        data: str = typer.Argument(..., help="Residual CSV with a header row ('-' reads stdin), e.g. the output of 'fdd residuals'."),
        rules: str = typer.Option(..., "--rules", "-r", help="Diagnoser spec (kind: diagnoser) or a rule spec (kind: fuzzy) whose 'fdes'/'fdeds' system is run as a diagnoser."),
        kind: str = typer.Option("fdes", "--kind", help="Diagnoser kind: 'fdes' (rules give the fault degree) or 'fdeds' (rules give its change, integrated over the sample time)."),
        form: Optional[str] = typer.Option(None, "--form", help="FDES form: 'rules' (recurrent rule base) or 'transitions' (event transition matrices); default: rules when the spec has them."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print the isolated faults and places as JSON on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
        exit_zero: bool = typer.Option(False, "--exit-zero", help="Exit 0 even when a fault place crosses its threshold."),
        fmt: Optional[str] = FORMAT_OPTION,
        chunk_rows: int = CHUNK_OPTION,
        follow: bool = FOLLOW_OPTION,
    ) -> None:
        """Diagnose faults from residuals with an FDES or FDEDS diagnoser (thesis chapters 5 and 6).

        Writes 'time', one column per place (its fault degree or membership)
        and one 'alarm.<place>' column (0 or 1) per place with a threshold.
        The isolated faults, ranked by degree, go to stderr (or to stdout
        with --json). Exits 1 when any fault place crosses its threshold.
        """
        import numpy as np

        from ..data import check_format
        from ..diagnose.build import build
        from ..diagnose.stream import diagnose_stream
        from ..sidecar import write_sidecar
        from ..spec.document import load_spec
        from .console import info

        if kind not in ("fdes", "fdeds"):
            raise UsageError(f"--kind must be 'fdes' or 'fdeds', but found '{kind}'")
        if form not in (None, "rules", "transitions"):
            raise UsageError(f"--form must be 'rules' or 'transitions', but found '{form}'")
        diag = build(load_spec(rules, ("diagnoser", "fuzzy")))
        write = bool(output) or not as_json
        res = diagnose_stream(diag, data, output if write else False, kind, form, fmt=check_format(fmt),
                              chunk_rows=chunk_rows, follow=follow)
        with_thr = [i for i, t in enumerate(res.thresholds) if not np.isnan(t)]
        if write:
            write_sidecar(output, "diagnosis", command="diagnose", spec=rules, diagnoser_kind=kind, form=res.form,
                          thresholds={res.place_names[i]: float(res.thresholds[i]) for i in with_thr})
        summary = {
            "version": 1, "diagnoser": diag.name, "kind": kind, "form": res.form, "samples": res.samples,
            "detected_at": res.detected_at,
            "faults": [{"name": f.name, "degree": f.degree, "percent": f.percent, "peak": f.peak,
                        "first_time": f.first_time, "rank": f.rank} for f in res.faults],
            "places": [{"name": n, "threshold": None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                        "final": float(res.final[i]), "peak": float(res.peak[i])}
                       for i, n in enumerate(res.place_names)],
        }
        if as_json:
            sys.stdout.write(json.dumps(summary, indent=2) + "\n")
        else:
            from rich.markup import escape
            from rich.table import Table

            title = (f"{diag.name} [{kind} {res.form}]: {res.samples} samples, "
                     + (f"detector fired at t = {res.detected_at:g}" if res.detected_at is not None
                        else "no detection"))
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
