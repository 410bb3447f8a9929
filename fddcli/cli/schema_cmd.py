"""``fdd schema [COMMAND]``: the JSON Schema of a command's ``--json`` output."""
from __future__ import annotations

import json
from typing import Optional

import typer

from ..errors import UsageError, did_you_mean


def render(words: list[str]) -> str:
    """The schema of the command named by ``words`` (all schemas when empty) as JSON text.

    The schemas are generated from the result models in :mod:`fddcli.api.results`.
    """
    from ..api.results import models, schema, schemas

    if not words:
        return json.dumps(schemas(), indent=2) + "\n"
    name = " ".join(words)
    known_models = models()
    if name not in known_models:
        known = "', '".join(known_models)
        raise UsageError(f"no JSON schema for command '{name}'{did_you_mean(name, known_models)}; "
                         f"commands with --json output: '{known}'")
    return json.dumps(schema(name), indent=2) + "\n"


def register(app: typer.Typer) -> None:
    @app.command("schema")
    def schema(
        command: Optional[list[str]] = typer.Argument(
            None, metavar="COMMAND", show_default=False,
            help="The command as typed after fdd, e.g. 'rules check' (quoted or as separate words)."),
    ) -> None:
        """Print the JSON Schema of a command's --json output.

        The schema (JSON Schema draft 2020-12) describes the one JSON document the
        command prints on standard output with --json. Without COMMAND, prints one
        object mapping every command that has --json output to its schema.
        """
        import sys

        words = [w for part in (command or []) for w in part.split()]
        sys.stdout.write(render(words))
