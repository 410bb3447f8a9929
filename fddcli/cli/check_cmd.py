"""``fdd check``: validate any file fdd reads (every spec kind, .fis, .fll, .gen, .fsm), for people and CI."""
from __future__ import annotations

import sys
from typing import List, Optional

import typer

from ..errors import UsageError

#: ``--output-format`` values of ``fdd check`` and ``fdd rules check``
OUTPUT_FORMATS = ("text", "json", "github", "junit", "sarif")


#: ``-o`` of ``fdd check`` and ``fdd rules check``
REPORT_OUTPUT = typer.Option(None, "-o", "--output", help="Write the json, junit or sarif report here instead of "
                                                          "stdout (atomically).")


def output_format_option(default: str = "text"):
    return typer.Option(default, "--output-format",
                        help="How to report: text (issues on stderr, one line per file on stdout), json, github "
                             "(workflow-command annotations), junit (JUnit XML) or sarif (SARIF 2.1.0).")


def emit_issues(fmt: str, suite: str, files: list[tuple[str, list]], document: dict | None,
                output: str | None) -> None:
    """Report the issues of checked files in ``fmt`` (not text) on stdout or into ``output``.

    ``files`` holds ``(path, issues)`` per file; ``document`` is the JSON form.
    """
    from .. import __version__
    from ..data import atomic_output
    from ..report.ci import Annotation, github, junit, sarif
    from .output import json_text

    if fmt not in OUTPUT_FORMATS:
        raise UsageError(f"--output-format must be one of {', '.join(repr(f) for f in OUTPUT_FORMATS)}, "
                         f"but found '{fmt}'")
    anns = [(path, [Annotation.from_issue(i, path) for i in issues]) for path, issues in files]
    if fmt == "json":
        text = json_text(document)
    elif fmt == "github":
        text = github(a for _, group in anns for a in group)
    elif fmt == "junit":
        text = junit(suite, [("fdd.check", path, group) for path, group in anns])
    else:
        text = sarif([a for _, group in anns for a in group], __version__)
    with atomic_output(output) as out:
        out.write(text)


def register(app: typer.Typer) -> None:
    @app.command("check")
    def check(
        files: List[str] = typer.Argument(..., help="Files to validate: YAML specs of any kind (fuzzy, plant, des, "
                                                    "fdes, fdeds, diagnoser, monitor, observer), MATLAB .fis, "
                                                    "fuzzylite .fll, libFAUDES .gen, UMDES .fsm."),
        output_format: str = output_format_option(),
        output: Optional[str] = REPORT_OUTPUT,
    ) -> None:
        """Validate files by their content, as the command that reads each would.

        Exit 0 when every file is valid, 3 when a spec has an error, 4 when
        only a .gen/.fsm file (read as data) has one. Issues are reported as
        FILE:LINE:COL: error[CODE]: message on stderr, and one summary line
        per file on stdout; the other formats print only their report.
        """
        from ..api.check import check_files, check_status

        if output_format not in OUTPUT_FORMATS:
            raise UsageError(f"--output-format must be one of {', '.join(repr(f) for f in OUTPUT_FORMATS)}, "
                             f"but found '{output_format}'")
        if output and output_format == "text":
            raise UsageError("-o takes the report of --output-format json, junit or sarif; text goes to the terminal")
        checks = check_files(files)
        if output_format == "text":
            for c in checks:
                for issue in c.issues:
                    sys.stderr.write(issue.render() + "\n")
            for c in checks:
                errors = sum(i.severity == "error" for i in c.issues)
                warnings = len(c.issues) - errors
                what = c.kind or "unknown kind"
                if c.valid:
                    extra = f", {warnings} warning{'s' * (warnings != 1)}" if warnings else ""
                    sys.stdout.write(f"{c.path}: ok ({what}{extra}): {c.summary}\n")
                else:
                    sys.stdout.write(f"{c.path}: {errors} error{'s' * (errors != 1)} ({what})\n")
        else:
            emit_issues(output_format, "fdd check", [(c.path, list(c.issues)) for c in checks],
                        {"version": 1, "files": [c.to_dict() for c in checks]}, output)
        status = check_status(checks)
        if status:
            raise typer.Exit(int(status))
