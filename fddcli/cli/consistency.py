"""``fdd diagnose`` over structural residuals: isolation by consistency with their fault signature matrix."""
from __future__ import annotations

import typer

from ..errors import ExitCode, UsageError


def run_consistency(sig, data: str, output, as_json: bool, exit_zero: bool, opts, threshold, persistence: int,
                    rule: str) -> None:
    """Diagnose by consistency, print the result (a table on stderr, or --json) and exit 1 on an alarm;
    ``opts`` (:class:`~fddcli.diagnose.gate.DiagnoseOptions`) gives the data options."""
    from ..api.structure import diagnose_consistency
    from ..data import check_format
    from .output import emit_json, emit_table

    write = output if (output or not as_json) else False
    d = diagnose_consistency(sig, data, write, threshold=threshold, persistence=persistence, rule=rule,
                             fmt=check_format(opts.fmt), chunk_rows=opts.chunk_rows)
    if as_json:
        emit_json(d)
    else:
        rows = [(r.name, f"{r.threshold:.4g}", ", ".join(r.faults) or "none",
                 "-" if r.first_alarm is None else f"{r.first_alarm:g}") for r in d.residuals]
        emit_table(f"structured residuals ({d.samples} samples, rule '{d.rule}')",
                   ("residual", "threshold", "signature", "first alarm"), rows)
        found = [(f, f"{t:g}") for f, t in zip(d.faults, d.consistent_since)]
        emit_table("alarmed: " + (", ".join(d.alarmed) or "none") + "; the faults consistent with them",
                   ("fault", "consistent since"),
                   found or [("-", "no alarm" if not d.alarmed else "no single fault explains them")])
    if d.fault_found and not exit_zero:
        raise typer.Exit(int(ExitCode.FAULT))


def missing_rules() -> UsageError:
    return UsageError("missing option '--rules' (a diagnoser), or fault signatures: '--signatures FILE' or a "
                      "residual file from 'fdd residuals --method structural -o FILE' with its sidecar")
