"""``fdd rules``: check, show and convert fuzzy rule bases (YAML, .fis, .fll)."""
from __future__ import annotations

import sys
from typing import List, Optional

import typer

from ..api import pick_system
from ..resources import spec_path
from .check_cmd import emit_issues, output_format_option

FORMATS = ("yaml", "native", "appendix_a", "readable", "fis", "fll")


def register(app: typer.Typer) -> None:
    rules_app = typer.Typer(help="Check, show and convert fuzzy rule bases (YAML specs, MATLAB .fis, fuzzylite .fll).",
                            no_args_is_help=True)
    app.add_typer(rules_app, name="rules")

    @rules_app.command("check")
    def check(
        files: List[str] = typer.Argument(..., help="Rule files to validate: YAML specs (kind: fuzzy), .fis or .fll."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON report of every file on stdout."),
        output_format: str = output_format_option(),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write the json, junit or sarif report "
                                                                          "here instead of stdout (atomically)."),
    ) -> None:
        """Validate rule files; exit 0 when every file is valid, 3 otherwise.

        Each issue is printed on stderr as FILE:LINE:COL: error[CODE]: message,
        followed by a summary table (unless --quiet); --output-format github,
        junit or sarif prints a CI report on stdout instead.
        """
        from ..api import check_rules
        from .output import emit_json, emit_table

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

    @rules_app.command("show")
    def show(
        file: str = typer.Argument(..., help="Rule file: YAML spec (kind: fuzzy), .fis or .fll."),
        kind: Optional[str] = typer.Option(None, "--kind", help="Rule set to show when the file holds several "
                                                                "(default: the only one, else fdes)."),
    ) -> None:
        """Print a rule set as readable rules on stdout and as a table on stderr."""
        from rich.table import Table

        from ..check import check_fuzzy, load_fuzzy
        from ..rules.format import format_number, format_readable
        from .console import info

        chosen = pick_system(check_fuzzy(load_fuzzy(spec_path(file))), kind, file)
        table = Table(title=f"{file} [{chosen.name}]: {len(chosen.rules)} rules")
        for col in ("#", "if", "then", "weight"):
            table.add_column(col)
        lines = []
        for k, rule in enumerate(chosen.rules, start=1):
            text = format_readable(rule)
            lines.append(text)
            cond, _, rest = text[3:].partition(" then ")
            then = rest.split(" with ")[0]
            table.add_row(str(rule.number or k), cond, then, format_number(rule.weight))
        info(table)
        sys.stdout.write("".join(line + "\n" for line in lines))

    @rules_app.command("convert")
    def convert(
        file: str = typer.Argument(..., help="Rule file to read: .yaml/.yml spec, MATLAB .fis or fuzzylite .fll "
                                             "(by extension)."),
        to: str = typer.Option(..., "--to", help="Output format: yaml, native, appendix_a, readable, fis or fll."),
        output: Optional[str] = typer.Option(None, "-o", "--output", help="Write here instead of stdout "
                                                                          "(atomically; nothing is written on error)."),
        kind: Optional[str] = typer.Option(None, "--kind", help="Rule set to convert when the file holds several "
                                                                "(default: the only one, else fdes; yaml: all)."),
    ) -> None:
        """Convert a rule base between YAML, MATLAB rule lists, readable rules, .fis and .fll.

        native and appendix_a print one MATLAB rule-list line per rule
        (numbered as in the thesis when the rules carry numbers); readable
        prints fuzzylite rule text; yaml, fis and fll print a whole file.
        """
        from ..check import check_fuzzy, load_fuzzy
        from ..io import atomic_output
        from ..rules.fis import write_fis
        from ..rules.fll import write_fll
        from ..rules.format import format_rules
        from ..spec.dump import dump_fuzzy

        if to not in FORMATS:
            raise typer.BadParameter(f"expected one of {', '.join(FORMATS)}, but found '{to}'", param_hint="--to")
        loaded = load_fuzzy(spec_path(file))
        checked = check_fuzzy(loaded)
        if to == "yaml":
            if kind is not None:
                pick_system(checked, kind, file)
            text = dump_fuzzy(loaded.model, [kind] if kind else None)
        else:
            chosen = pick_system(checked, kind, file)
            system = chosen.system
            if to == "fis":
                text = write_fis(chosen.name, system, chosen.rules)
            elif to == "fll":
                text = write_fll(chosen.name, system, chosen.rules)
            else:
                numbered = any(r.number is not None for r in chosen.rules)
                lines = format_rules(chosen.rules, to, len(system.inputs), len(system.outputs), numbered)
                text = "".join(line + "\n" for line in lines)
        with atomic_output(output) as fh:
            fh.write(text)
