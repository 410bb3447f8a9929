"""``fdd report``, ``fdd plot`` and ``fdd reproduce``: pages and figures people read."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import UsageError
from .console import info

FORMATS = ("png", "svg")


def _load_all(inputs: list[str]):
    from ..report.inputs import load

    if sum(1 for i in inputs if i == "-") > 1:
        raise UsageError("standard input ('-') can be given only once")
    return [load(i) for i in inputs]


def _write_bytes(path: Path, data: bytes) -> None:
    from ..data import atomic_output

    with atomic_output(str(path), "wb") as fh:
        fh.write(data)


def write_page(report, output: str | None, fmt: str = "png") -> list[Path]:
    """Write ``report`` as HTML (``.html``/``.htm`` or stdout) or Markdown (``.md``, images beside it).

    Everything is rendered in memory first, so an error leaves no page behind;
    the page is renamed into place last, after its images.
    """
    from ..data import atomic_output
    from ..report.document import to_html, to_markdown

    suffix = Path(output).suffix.lower() if output not in (None, "-") else ".html"
    if suffix in (".html", ".htm"):
        text = to_html(report, fmt)
        with atomic_output(output) as fh:
            fh.write(text)
        return [] if output in (None, "-") else [Path(output)]
    if suffix != ".md":
        raise UsageError(f"expected an output ending in '.html' or '.md', but found '{output}'")
    target = Path(output)
    image_dir = f"{target.stem}_files"
    text, images = to_markdown(report, image_dir, fmt)
    written = []
    if images:
        (target.parent / image_dir).mkdir(parents=True, exist_ok=True)
    for rel, data in images.items():
        _write_bytes(target.parent / rel, data)
        written.append(target.parent / rel)
    with atomic_output(output) as fh:
        fh.write(text)
    return [target, *written]


def report(
    inputs: list[str] = typer.Argument(..., metavar="INPUT...",
                                       help="Outputs of fdd (CSV or --json documents, PCA monitors), any other "
                                            "CSV, rule bases (.fis, .fll, YAML kind: fuzzy, or a diagnoser "
                                            "spec: the rule bases it runs) and plant specs (kind: plant: the "
                                            "incidence in Dulmage-Mendelsohn order and the isolability matrix as "
                                            "pictures); '-' reads one from stdin. The kind "
                                            "comes from the sidecar FILE.fdd.json, or else from the columns or "
                                            "the spec's kind."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="REPORT.html|REPORT.md",
                                         help="Write the report here: '.html' is one self-contained page, "
                                              "'.md' writes its images into REPORT_files/ beside it "
                                              "(default: HTML on stdout)."),
    fmt: str = typer.Option("png", "--format", metavar="FMT",
                            help="Figure format inside the report: 'png' (base64 images) or 'svg' (inline)."),
    threshold: Optional[float] = typer.Option(None, "--threshold", metavar="X",
                                              help="Residual threshold drawn on residual plots (|r| > X is shaded "
                                                   "as an alarm)."),
    title: str = typer.Option("fdd report", "--title", help="Title of the page."),
) -> None:
    """Turn fdd outputs into one report: plots where people look, tables where they read.

    The first section is the verdict: the faults found, when and how sure,
    against the simulated truth when a simulation is given, and every
    warning. A rule base gets one section per system: its inference
    settings, every variable's terms with units, ranges and parameters, the
    membership functions, the rule table (long tables folded) and the output
    surfaces over pairs of inputs, the others at mid-range (computed as
    'fdd eval' does); beside a diagnosis that ran it, the verdict links to it.
    """
    from ..report.sections import build_report

    if fmt not in FORMATS:
        raise typer.BadParameter(f"expected 'png' or 'svg', but found '{fmt}'", param_hint="--format")
    if threshold is not None and not threshold > 0:
        raise typer.BadParameter(f"expected a positive threshold, but found '{threshold}'", param_hint="--threshold")
    from .commanded import residuals_note

    for path in inputs:
        residuals_note(path, "the reported")
    rep = build_report(_load_all(inputs), {"threshold": threshold}, title)
    written = write_page(rep, output, fmt)
    if written:
        n = len(rep.sections)
        where = (f"{len(written) - 1} images in {written[0].stem}_files/" if written[0].suffix == ".md"
                 else "figures embedded")
        info(f"wrote {written[0]} ({n} section{'s' if n != 1 else ''}, {where})")


def plot(
    inputs: list[str] = typer.Argument(..., metavar="INPUT...", help="Outputs of fdd, as for 'fdd report'."),
    output: str = typer.Option(".", "--output", "-o", metavar="DIR", help="Directory the figures are written to."),
    fmt: str = typer.Option("png", "--format", metavar="FMT", help="'png' or 'svg'."),
    threshold: Optional[float] = typer.Option(None, "--threshold", metavar="X",
                                              help="Residual threshold drawn on residual plots."),
) -> None:
    """Write the figures of 'fdd report' alone, one file each, and print their paths on stdout."""
    import sys

    from ..report.document import encode_figures
    from ..report.sections import build_report

    if fmt not in FORMATS:
        raise typer.BadParameter(f"expected 'png' or 'svg', but found '{fmt}'", param_hint="--format")
    rep = build_report(_load_all(inputs), {"threshold": threshold})
    figs = encode_figures(rep, fmt)
    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    for name, data in figs.values():
        _write_bytes(out / name, data)
        sys.stdout.write(f"{out / name}\n")


def reproduce(
    output: str = typer.Option("reproduction", "--output", "-o", metavar="DIR",
                               help="Directory for index.html and one folder per experiment."),
    only: Optional[list[str]] = typer.Option(None, "--only", metavar="NAME",
                                             help="Run only this experiment (repeatable); see --list."),
    markdown: Optional[str] = typer.Option(None, "--markdown", metavar="FILE.md",
                                           help="Also write the comparison as Markdown without figures "
                                                "(docs/reproduction.md is made this way)."),
    quick: bool = typer.Option(False, "--quick",
                               help="Shorter simulations and fewer restarts (seconds instead of minutes); "
                                    "the numbers then differ from the full run."),
    list_: bool = typer.Option(False, "--list", help="List the experiment names, one per line, and exit."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Also print every experiment with its compared items (name, thesis value, "
                                      "fdd value, verdict: reproduced, within-tolerance, differs, not-run) as one "
                                      "JSON document on stdout (schema: 'fdd schema reproduce')."),
) -> None:
    """Rerun the thesis experiments from the shipped specs and compare fdd's numbers with the thesis'.

    Writes DIR/index.html (every experiment: the thesis' caption or table
    beside fdd's plot or numbers, and a verdict: reproduced, differs or not
    run) and DIR/NAME/ with each experiment's figures and index.md.
    """
    import sys

    from .. import api
    from ..report.reproduce import EXPERIMENTS

    if list_:
        sys.stdout.write("".join(f"{e.name}\n" for e in EXPERIMENTS))
        return
    from .console import progress, shows_progress

    if shows_progress():  # off a terminal rich is not loaded for a bar that would not show
        bar = progress()
        with bar:
            task = bar.add_task("reproducing", total=len(only) if only else len(EXPERIMENTS))
            results = api.reproduce(only, quick, lambda name: bar.update(task, advance=1, description=name))
    else:
        results = api.reproduce(only, quick)
    _write_reproduction(results, Path(output), markdown)
    if as_json:
        from .output import emit_json

        emit_json(api.reproduction_document(results))
    counts = {s: sum(r.verdict[0] == s for r in results) for s in ("reproduced", "differs", "not run")}
    info(f"wrote {Path(output) / 'index.html'}: {counts['reproduced']} reproduced, {counts['differs']} differ, "
         f"{counts['not run']} not run")


def _write_reproduction(sections, out: Path, markdown: str | None) -> None:
    from ..data import atomic_output
    from ..report.document import Report, to_markdown
    from ..report.reproduce import INTRO, TITLE

    out.mkdir(parents=True, exist_ok=True)
    for s in sections:
        folder = out / s.anchor
        folder.mkdir(exist_ok=True)
        text, images = to_markdown(Report(s.title, [], [s]), ".")
        for rel, data in images.items():
            _write_bytes(folder / rel, data)
        with atomic_output(str(folder / "index.md")) as fh:
            fh.write(text)
    page = Report(TITLE, INTRO, sections)
    write_page(page, str(out / "index.html"))
    if markdown:
        text, _ = to_markdown(page, None)
        with atomic_output(markdown) as fh:
            fh.write(text)


def register(app: typer.Typer) -> None:
    app.command("report")(report)
    app.command("plot")(plot)
    app.command("reproduce")(reproduce)
