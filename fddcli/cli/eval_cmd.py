"""``fdd eval``: evaluate a compiled rule base over a CSV."""
from __future__ import annotations

from typing import List, Optional

from .fleet import fleet_mode, run_fleet, scheduler_option, workers_option

import typer

from .rules_cmd import KIND_ALIAS, SYSTEM_OPTION, system_name
from .dataopts import CHUNK_OPTION, FOLLOW_OPTION, FORMAT_OPTION


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_(
        ctx: typer.Context,
        data: List[str] = typer.Argument(..., help="Input CSV with a header row ('-' reads stdin); columns named after the input variables; several files, a folder or a glob run a fleet."),
        rules: str = typer.Option(..., "--rules", "-r", help="Rule spec: YAML (kind: fuzzy), MATLAB .fis or fuzzylite .fll."),
        system: Optional[str] = SYSTEM_OPTION,
        kind: Optional[str] = KIND_ALIAS,
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the CSV here instead of stdout (atomically)."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary on stdout instead of the CSV (with -o, the CSV still goes to the file)."),
        fmt: Optional[str] = FORMAT_OPTION,
        chunk_rows: int = CHUNK_OPTION,
        follow: bool = FOLLOW_OPTION,
        workers: Optional[int] = workers_option(),
        scheduler: Optional[str] = scheduler_option(),
    ) -> None:
        """Evaluate a compiled fuzzy rule base over every row of a CSV.

        Writes the input-variable columns followed by one column per output
        variable. When no rule fires for an output, it takes the midpoint of
        the output's range (MATLAB's evalfis) and a warning counts those samples.
        """
        from ..api import evaluate
        from ..api.rules import EvaluateOptions
        from ..data.sidecar import write_sidecar
        from .console import warn
        from .output import emit_json, emit_table

        opts = EvaluateOptions(system=system_name(system, kind), fmt=fmt, chunk_rows=chunk_rows, follow=follow)
        if fleet_mode(data):
            from ..runtime.tasks import EvalOptions

            return run_fleet(EvalOptions(rules, opts), data, output, True, workers, scheduler, as_json)
        write = bool(output) or not as_json
        res = evaluate(rules, data[0], ("-" if output is None else output) if write else False, options=opts)
        n = res.samples
        if res.no_rule_fired and res.semantics == "fuzzylite":
            warn(f"an output is undefined (nan) in {res.no_rule_fired} of {n} samples "
                 f"({res.no_rule_fired / n:.1%}), as in fuzzylite; set the output's 'default' to replace it")
        elif res.no_rule_fired:
            warn(f"no rule fired for an output in {res.no_rule_fired} of {n} samples "
                 f"({res.no_rule_fired / n:.1%}); such outputs take the midpoint of their range")
        if write:
            write_sidecar(output, "evaluation", command="eval", spec=rules, system=res.kind)
        if as_json:
            emit_json(res)
        else:
            emit_table(f"{rules} [{res.kind}]: {n} samples, {res.n_rules} rules", ("output", "min", "mean", "max"),
                       [(name, f"{s.min:.4g}", f"{s.mean:.4g}", f"{s.max:.4g}") for name, s in res.outputs.items()])
