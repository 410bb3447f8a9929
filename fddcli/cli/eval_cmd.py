"""``fdd eval``: evaluate a compiled rule base over a CSV."""
from __future__ import annotations

import json
import sys
from typing import Optional

import typer

from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION
from .rules_cmd import pick_system


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_(
        data: str = typer.Argument(..., help="Input CSV with a header row ('-' reads stdin); columns named after the input variables."),
        rules: str = typer.Option(..., "--rules", "-r", help="Rule spec: YAML (kind: fuzzy), MATLAB .fis or fuzzylite .fll."),
        kind: Optional[str] = typer.Option(None, "--kind", help="Rule set to evaluate when the spec holds several (default: fdes)."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
        fmt: Optional[str] = FORMAT_OPTION,
        chunk_rows: int = CHUNK_OPTION,
        follow: bool = FOLLOW_OPTION,
    ) -> None:
        """Evaluate a compiled fuzzy rule base over every row of a CSV.

        Writes the input-variable columns followed by one column per output
        variable. When no rule fires for an output, it takes the midpoint of
        the output's range (MATLAB's evalfis) and a warning counts those samples.
        """
        from ..check import check_fuzzy, load_fuzzy
        from ..compile.program import compile_system
        from ..compile.stream import evaluate_stream
        from ..data import check_format
        from ..sidecar import write_sidecar
        from .console import info, warn

        checked = check_fuzzy(load_fuzzy(rules))
        chosen = pick_system(checked, kind, rules)
        program = compile_system(chosen)
        write = bool(output) or not as_json
        run = evaluate_stream(program, data, output, write, fmt=check_format(fmt), chunk_rows=chunk_rows,
                              follow=follow)
        missing, n = run.missing, run.samples
        if missing:
            warn(f"no rule fired for an output in {missing} of {n} samples "
                 f"({missing / n:.1%}); such outputs take the midpoint of their range")
        if write:
            write_sidecar(output, "evaluation", command="eval", spec=rules, system=chosen.name)
        summary = {
            "version": 1, "rules": rules, "kind": chosen.name, "samples": n,
            "inputs": list(program.input_names), "outputs": run.outputs(program.output_names),
            "no_rule_fired": missing,
        }
        if as_json:
            sys.stdout.write(json.dumps(summary, indent=2) + "\n")
        else:
            from rich.markup import escape
            from rich.table import Table

            t = Table(title=escape(f"{rules} [{chosen.name}]: {n} samples, {program.ir.n_rules} rules"))
            for col in ("output", "min", "mean", "max"):
                t.add_column(col)
            for name, s in summary["outputs"].items():
                t.add_row(name, f"{s['min']:.4g}", f"{s['mean']:.4g}", f"{s['max']:.4g}")
            info(t)
