"""How commands emit results: one JSON writer, one table writer, one option-error bridge.

Every ``--json`` document goes through :func:`emit_json`: NaN and infinities
become ``null`` and ``allow_nan=False`` guarantees valid JSON. Tables a
person reads go to stderr through :func:`emit_table`.
"""
from __future__ import annotations

import contextlib
import json
import sys
from typing import Iterable, Sequence


def json_text(doc, indent: int | None = 2) -> str:
    """The JSON text of a document or result model (``to_dict()``), NaN as null, with a final newline."""
    from ..api.model import finite

    if hasattr(doc, "to_dict"):
        doc = doc.to_dict()
    return json.dumps(finite(doc), indent=indent, allow_nan=False) + "\n"


def emit_json(doc, indent: int | None = 2) -> None:
    """Print one JSON document (a dict or a result model) on stdout."""
    sys.stdout.write(json_text(doc, indent))


def emit_table(title: str, columns: Sequence[str], rows: Iterable[Sequence[str]], *, escape: bool = True,
               justify: str | None = None) -> None:
    """A rich table on stderr (silenced by ``--quiet``)."""
    from rich.markup import escape as _escape
    from rich.table import Table

    from .console import info

    t = Table(title=_escape(title) if escape else title)
    for col in columns:
        if justify is None:
            t.add_column(col)
        else:
            t.add_column(col, justify=justify)
    for row in rows:
        t.add_row(*row)
    info(t)


@contextlib.contextmanager
def options():
    """Turn the library's :class:`~fddcli.errors.OptionError` into the command line's own error (exit 2)."""
    import typer

    from ..errors import OptionError, command_line_text

    try:
        yield
    except OptionError as exc:
        raise typer.BadParameter(command_line_text(exc.args[0]), param_hint=exc.option) from None
