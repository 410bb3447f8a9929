"""``fdd pca fit`` and ``fdd pca show``: PCA monitors (thesis section 2.4.3)."""
from __future__ import annotations

from typing import Optional

import typer

from .console import info, warn
from .output import emit_json, emit_table, options


def _parse_columns(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [c.strip() for c in text.split(",")]
    if not all(names):
        raise typer.BadParameter(f"expected comma-separated column names, but found '{text}'",
                                 param_hint="--columns")
    dup = sorted({c for c in names if names.count(c) > 1})
    if dup:
        raise typer.BadParameter(f"column '{dup[0]}' is given twice", param_hint="--columns")
    return names


def fit(
    train: str = typer.Argument(..., metavar="TRAIN.csv|-",
                                help="Normal-operation training data: CSV with a header row, or '-' for stdin."),
    columns: Optional[str] = typer.Option(None, "--columns", metavar="A,B,...",
                                          help="Columns to monitor (default: every column except 'time')."),
    lags: int = typer.Option(1, "--lags", min=1, metavar="L",
                             help="Lag l of the dynamic data matrix (eq. 2-11); 1 is static PCA."),
    components: Optional[int] = typer.Option(None, "--components", min=1, metavar="N",
                                             help="Number of principal components to retain."),
    variance: Optional[float] = typer.Option(None, "--variance", metavar="F",
                                             help="Retain the fewest components whose cumulative variance reaches "
                                                  "this fraction (default 0.8 when --components is not given)."),
    confidence: float = typer.Option(0.99, "--confidence", metavar="C",
                                     help="Confidence level of the T² and SPE control limits, in (0, 1)."),
    spe_limit: str = typer.Option("jackson-mudholkar", "--spe-limit", metavar="METHOD",
                                  help="SPE limit: 'jackson-mudholkar' or 'box' (Box's g·chi² approximation)."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="MONITOR.yaml",
                                         help="Write the monitor here (default: stdout)."),
) -> None:
    """Fit a PCA monitor on normal operating data (autoscaling, covariance eigendecomposition, limits)."""
    from ..api import fit_monitor
    from ..api.monitoring import monitor_text
    from ..data import atomic_output
    from ..data.sidecar import write_sidecar

    with options():
        model = fit_monitor(train, _parse_columns(columns), lags, components, variance, confidence, spe_limit)
    if model.constant:
        warn(f"left out {len(model.constant)} constant column{'s' * (len(model.constant) != 1)} "
             f"({', '.join(repr(c) for c in model.constant)}): a column that does not vary in the training "
             "data carries no variance to monitor and cannot be autoscaled")
    if model.spe_limit_method != spe_limit:
        warn("the Jackson-Mudholkar SPE limit is undefined for these residual eigenvalues (h0 <= 0); "
             "using Box's approximation")
    with atomic_output(output) as fh:
        fh.write(monitor_text(model))
    write_sidecar(output, "monitor", command="pca fit", lags=lags)
    info(f"fitted {model.components} of {model.width} principal components on {model.samples} rows "
         f"({100 * model.eigenvalues[:model.components].sum() / model.eigenvalues.sum():.2f} % of the variance); "
         f"T² limit {model.t2_limit:.6g}, SPE limit {model.spe_limit:.6g} at {confidence:g}")


def show(
    monitor: str = typer.Argument(..., metavar="MONITOR.yaml", help="A monitor written by 'fdd pca fit'."),
    as_json: bool = typer.Option(False, "--json", help="Print the table as one JSON document on stdout."),
) -> None:
    """Print a monitor's variance table (PC, eigenvalue, variance %, cumulative %) like the thesis' Table 3.1."""
    from ..api import monitor_summary

    doc = monitor_summary(monitor)
    if as_json:
        emit_json(doc, indent=None)
        return
    shape = "static" if doc.lags == 1 else f"lag {doc.lags}"
    emit_table(f"{monitor}: {len(doc.columns)} columns, {shape}, {doc.samples} rows",
               ("PC", "eigenvalue", "variance %", "cumulative %"),
               [(f"{r.pc}{' *' if r.pc <= doc.components else ''}", f"{r.eigenvalue:.5g}", f"{r.variance:.4g}",
                 f"{r.cumulative:.4f}") for r in doc.table], escape=False, justify="right")
    info(f"T² limit {doc.t2_limit:.6g}, SPE limit {doc.spe_limit:.6g} ({doc.spe_limit_method}) "
         f"at confidence {doc.confidence:g}; * retained")


def register(app: typer.Typer) -> None:
    pca = typer.Typer(name="pca", help="Fit and inspect PCA monitors (thesis section 2.4).", no_args_is_help=True,
                      rich_markup_mode=None)
    pca.command("fit")(fit)
    pca.command("show")(show)
    app.add_typer(pca, name="pca")
