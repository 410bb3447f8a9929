"""``fdd eval``: evaluate a compiled rule base over a CSV."""
from __future__ import annotations

import json
import sys
from typing import Optional

import typer

from .rules_cmd import pick_system


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_(
        data: str = typer.Argument(..., help="Input CSV with a header row ('-' reads stdin); columns named after the input variables."),
        rules: str = typer.Option(..., "--rules", "-r", help="Rule spec: YAML (kind: fuzzy), MATLAB .fis or fuzzylite .fll."),
        kind: Optional[str] = typer.Option(None, "--kind", help="Rule set to evaluate when the spec holds several (default: fdes)."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
    ) -> None:
        """Evaluate a compiled fuzzy rule base over every row of a CSV.

        Writes the input-variable columns followed by one column per output
        variable. When no rule fires for an output, it takes the midpoint of
        the output's range (MATLAB's evalfis) and a warning counts those samples.
        """
        import numpy as np

        from ..check import check_fuzzy, load_fuzzy
        from ..fl.program import compile_any
        from ..io import read_table, write_table
        from ..sidecar import write_sidecar
        from .console import info, warn

        loaded = load_fuzzy(rules)
        chosen = pick_system(check_fuzzy(loaded), kind, rules)
        program = compile_any(chosen, loaded.smap.span)
        table = read_table(data)
        X = table.select(program.input_names)
        Y, missing = program.evaluate_counted(X)
        if missing and chosen.system.semantics == "fuzzylite":
            warn(f"an output is undefined (nan) in {missing} of {X.shape[0]} samples "
                 f"({missing / X.shape[0]:.1%}), as in fuzzylite; set the output's 'default' to replace it")
        elif missing:
            warn(f"no rule fired for an output in {missing} of {X.shape[0]} samples "
                 f"({missing / X.shape[0]:.1%}); such outputs take the midpoint of their range")
        columns = list(program.input_names) + list(program.output_names)
        if output or not as_json:
            write_table(columns, np.hstack([X, Y]), output)
            write_sidecar(output, "evaluation", command="eval", spec=rules, system=chosen.name)
        summary = {
            "version": 1, "rules": rules, "kind": chosen.name, "samples": int(X.shape[0]),
            "inputs": list(program.input_names), "outputs": {
                name: _stats(Y[:, j]) for j, name in enumerate(program.output_names)},
            "no_rule_fired": missing,
        }
        if as_json:
            sys.stdout.write(json.dumps(summary, indent=2) + "\n")
        else:
            from rich.markup import escape
            from rich.table import Table

            t = Table(title=escape(f"{rules} [{chosen.name}]: {X.shape[0]} samples, {program.ir.n_rules} rules"))
            for col in ("output", "min", "mean", "max"):
                t.add_column(col)
            for name, s in summary["outputs"].items():
                t.add_row(name, *(f"{s[k]:.4g}" if s[k] is not None else "nan" for k in ("min", "mean", "max")))
            info(t)


def _stats(y) -> dict:
    """min/mean/max of one output column over its defined (non-NaN) values; None when there are none."""
    import numpy as np

    y = y[~np.isnan(y)]
    if not y.size:
        return {"min": None, "mean": None, "max": None}
    return {"min": float(y.min()), "mean": float(y.mean()), "max": float(y.max())}
