"""``fdd rules``: check, show and convert fuzzy rule bases (YAML, .fis, .fll)."""
from __future__ import annotations

import sys
from typing import List, Optional

import typer

from ..errors import UsageError
from .check_cmd import REPORT_OUTPUT, emit_issues, output_format_option
from .output import emit_json, emit_table, options


#: the rule-set selector, one name in every command that picks a system of a rule spec
SYSTEM_OPTION = typer.Option(None, "--system", metavar="NAME",
                             help="Rule set to use when the file holds several (default: the only one, else fdes).")
#: the old name of --system, hidden; it still works and warns
KIND_ALIAS = typer.Option(None, "--kind", hidden=True, help="Deprecated name of --system.")


def system_name(system: str | None, kind: str | None) -> str | None:
    """The rule set chosen by ``--system`` or, with a deprecation warning, by ``--kind``."""
    if kind is None:
        return system
    from .console import warn

    if system is not None and system != kind:
        raise UsageError(f"--kind is the old name of --system; give one, not '--system {system}' and '--kind {kind}'")
    warn("--kind is deprecated for choosing a rule set; use --system")
    return kind


def output_format(to: str | None, output: str | None, formats: tuple[str, ...],
                  aliases: dict[str, str] | None = None) -> str:
    """The format ``--to`` names, else the one the suffix of ``-o`` names (``rules convert``, ``des convert``)."""
    aliases = aliases or {}
    choices = ", ".join(formats)
    if to is not None:
        fmt = aliases.get(to, to)
        if fmt not in formats:
            raise typer.BadParameter(f"expected one of {choices}, but found '{to}'", param_hint="--to")
        return fmt
    suffix = output.rsplit(".", 1)[-1].lower() if output and "." in output.rsplit("/", 1)[-1] else ""
    fmt = aliases.get(suffix, suffix)
    if fmt not in formats:
        where = f"'{output}' has no suffix naming one" if output else "the output is stdout"
        raise UsageError(f"give the output format with --to ({choices}); {where}")
    return fmt


def check(
    files: List[str] = typer.Argument(..., help="Rule files to validate: YAML specs (kind: fuzzy), .fis or .fll."),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON report of every file on stdout."),
    output_format: str = output_format_option(),
    output: Optional[str] = REPORT_OUTPUT,
) -> None:
    """Validate rule files; exit 0 when every file is valid, 3 otherwise.

    Each issue is printed on stderr as FILE:LINE:COL: error[CODE]: message,
    followed by a summary table (unless --quiet); --output-format github,
    junit or sarif prints a CI report on stdout instead.
    """
    from ..api import check_rules

    doc = check_rules(files)
    found = [(r.path, r.error.issues if r.error is not None else []) for r in doc.files]
    if output_format != "text" or as_json and output:
        emit_issues("json" if output_format == "text" else output_format, "fdd rules check", found,
                    doc.to_dict(), output)
        if not doc.valid:
            raise typer.Exit(3)
        return
    for _, issues in found:
        for issue in issues:
            sys.stderr.write(issue.render() + "\n")
    emit_table("fdd rules check", ("file", "valid", "systems", "inputs", "outputs", "rules", "issues"),
               [(r.path, "yes" if r.valid else "no", str(len(r.systems)), str(len(r.inputs)), str(len(r.outputs)),
                 str(r.rules), str(len(r.issues))) for r in doc.files], escape=False)
    if as_json:
        emit_json(doc)
    if not doc.valid:
        raise typer.Exit(3)


def show(
    file: str = typer.Argument(..., help="Rule file: YAML spec (kind: fuzzy), .fis or .fll."),
    system: Optional[str] = SYSTEM_OPTION,
    kind: Optional[str] = KIND_ALIAS,
) -> None:
    """Print a rule set on stdout: a table on a terminal, one readable rule per line elsewhere.

    Off a terminal (a pipe, a file, a CI log) each line is one rule in
    fuzzylite's readable notation ('if A is x and B is y then C is z').
    """
    from rich.markup import escape
    from rich.table import Table

    from ..api import show_rules
    from .console import info, show as show_table

    listing = show_rules(file, system_name(system, kind))
    if listing.semantics == "fuzzylite":
        info(f"{file} [{listing.system}]: {len(listing.lines)} rules in {listing.blocks} block(s), "
             "fuzzylite semantics")
        sys.stdout.write("".join(line + "\n" for line in listing.lines))
        return
    if not sys.stdout.isatty():
        sys.stdout.write("".join(line + "\n" for line in listing.lines))
        return
    table = Table(title=escape(f"{file} [{listing.system}]: {len(listing.rows)} rules"))
    for col in ("#", "if", "then", "weight"):
        table.add_column(col)
    for row in listing.rows:
        table.add_row(*row)
    show_table(table, stderr=False)


def plot(
    file: str = typer.Argument(..., help="Rule file: YAML spec (kind: fuzzy), .fis or .fll."),
    to: str = typer.Option(..., "-o", help="Picture to write: FILE.svg or FILE.png (atomically)."),
    system: Optional[str] = typer.Option(None, "--system", help="Rule set to draw when the file holds "
                                                                "several (default: the only one, else fdes)."),
    surface: Optional[str] = typer.Option(None, "--surface", metavar="IN1,IN2",
                                          help="Draw an output over these two inputs (the others at --at)."),
    output: Optional[str] = typer.Option(None, "--output", metavar="OUT",
                                         help="The output variable of --surface (default: the first)."),
    at: Optional[str] = typer.Option(None, "--at", metavar="IN=V,...",
                                     help="Input values: without --surface, draw the rule view at this point "
                                          "(unnamed inputs at their range's midpoint)."),
) -> None:
    """Draw a rule base: membership functions, an output surface or the rule view.

    Without --surface or --at, every variable's membership functions,
    labelled with term names, ranges and units (plotmf). --surface draws
    an output over two inputs (gensurf); --at alone draws each rule's
    firing, implication, the aggregate and the defuzzified value (ruleview).
    """
    from ..api import plot_rules
    from ..data import atomic_output

    fmt = to.rsplit(".", 1)[-1].lower() if "." in to else ""
    if fmt not in ("svg", "png"):
        raise typer.BadParameter(f"expected a file name ending in .svg or .png, but found '{to}'", param_hint="-o")
    with options():
        data = plot_rules(file, fmt, system, surface, output, at)
    with atomic_output(to, "wb") as fh:
        fh.write(data)


def convert(
    file: str = typer.Argument(..., help="Rule file to read: .yaml/.yml spec, MATLAB .fis or fuzzylite .fll "
                                         "(by extension)."),
    to: Optional[str] = typer.Option(None, "--to", metavar="FORMAT",
                                     help="Output format: yaml, native, appendix_a, readable, fis or fll "
                                          "(default: from the suffix of -o: .yaml, .fis, .fll)."),
    output: Optional[str] = typer.Option(None, "-o", "--output", help="Write here instead of stdout "
                                                                      "(atomically; nothing is written on error)."),
    system: Optional[str] = typer.Option(None, "--system", metavar="NAME",
                                         help="Rule set to convert when the file holds several "
                                              "(default: the only one, else fdes; yaml: all)."),
    kind: Optional[str] = KIND_ALIAS,
) -> None:
    """Convert a rule base between YAML, MATLAB rule lists, readable rules, .fis and .fll.

    native and appendix_a print one MATLAB rule-list line per rule
    (numbered as in the thesis when the rules carry numbers); readable
    prints fuzzylite rule text; yaml, fis and fll print a whole file.
    """
    from ..api import convert_rules
    from ..api.rules import CONVERSIONS
    from ..data import atomic_output

    kind = system_name(system, kind)
    text = convert_rules(file, output_format(to, output, CONVERSIONS, {"yml": "yaml"}), kind)
    with atomic_output(output) as fh:
        fh.write(text)


def register(app: typer.Typer) -> None:
    rules_app = typer.Typer(help="Check, show and convert fuzzy rule bases (YAML specs, MATLAB .fis, fuzzylite .fll).",
                            no_args_is_help=True)
    app.add_typer(rules_app, name="rules")
    rules_app.command("check")(check)
    rules_app.command("show")(show)
    rules_app.command("plot")(plot)
    rules_app.command("convert")(convert)
