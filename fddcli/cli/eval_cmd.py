"""``fdd eval``: evaluate a compiled rule base over a CSV."""
from __future__ import annotations

from typing import List, Optional

from .fleet import fleet_mode, run_fleet, scheduler_option, workers_option

import typer


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_(
        ctx: typer.Context,
        data: List[str] = typer.Argument(..., help="Input CSV with a header row ('-' reads stdin); columns named after the input variables; several files, a folder or a glob run a fleet."),
        rules: str = typer.Option(..., "--rules", "-r", help="Rule spec: YAML (kind: fuzzy), MATLAB .fis or fuzzylite .fll."),
        kind: Optional[str] = typer.Option(None, "--kind", help="Rule set to evaluate when the spec holds several (default: fdes)."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
        workers: Optional[int] = workers_option(),
        scheduler: Optional[str] = scheduler_option(),
    ) -> None:
        """Evaluate a compiled fuzzy rule base over every row of a CSV.

        Writes the input-variable columns followed by one column per output
        variable. When no rule fires for an output, it takes the midpoint of
        the output's range (MATLAB's evalfis) and a warning counts those samples.
        """
        import numpy as np

        from ..api import evaluate
        from ..io import write_table
        from ..sidecar import write_sidecar
        from .console import warn
        from .output import emit_json, emit_table

        if fleet_mode(data):
            return run_fleet("eval", ctx, data, output, True, workers, scheduler)
        res = evaluate(rules, data[0], kind)
        n = res.samples
        if res.no_rule_fired:
            warn(f"no rule fired for an output in {res.no_rule_fired} of {n} samples "
                 f"({res.no_rule_fired / n:.1%}); such outputs take the midpoint of their range")
        if output or not as_json:
            write_table([*res.inputs, *res.output_names], np.hstack([res.X, res.Y]), output)
            write_sidecar(output, "evaluation", command="eval", spec=rules, system=res.kind)
        if as_json:
            emit_json(res)
        else:
            emit_table(f"{rules} [{res.kind}]: {n} samples, {res.n_rules} rules", ("output", "min", "mean", "max"),
                       [(name, f"{s.min:.4g}", f"{s.mean:.4g}", f"{s.max:.4g}") for name, s in res.outputs.items()])
