"""Stderr console shared by commands: rich tables, warnings, progress.

Results go to stdout; everything a person reads goes here. ``--quiet``
silences tables and progress (warnings and errors still print), ``--color``
and ``NO_COLOR`` decide colour.
"""
from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass


@dataclass
class Settings:
    quiet: bool = False
    color: str = "auto"
    debug: bool = False


SETTINGS = Settings()


def console():
    """A rich console on stderr honouring ``--color`` and ``NO_COLOR``."""
    from rich.console import Console

    if SETTINGS.color == "always":
        return Console(stderr=True, force_terminal=True, no_color=False, highlight=False, soft_wrap=True)
    if SETTINGS.color == "never" or os.environ.get("NO_COLOR"):
        return Console(stderr=True, no_color=True, highlight=False, force_terminal=False, soft_wrap=True)
    return Console(stderr=True, highlight=False, soft_wrap=True)


def plain_table(table) -> str:
    """A rich table as plain text: its title, then space-aligned columns, no box, no truncation.

    What a table becomes off a terminal (CI logs, files, pipes): lines that
    ``grep`` and ``cut`` read, as wide as their content needs.
    """
    from rich.console import Console
    from rich.text import Text

    con = Console(width=10_000, no_color=True, highlight=False)

    def text(cell) -> str:
        if isinstance(cell, Text):
            return cell.plain
        return con.render_str(cell).plain if isinstance(cell, str) else str(cell)

    columns = [list(c.cells) for c in table.columns]
    cells = [[text(c.header) for c in table.columns]]
    cells += [[text(col[r]) if r < len(col) else "" for col in columns] for r in range(table.row_count)]
    widths = [max(len(row[k]) for row in cells) for k in range(len(columns))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in cells]
    if table.title:
        lines.insert(0, text(table.title))
    return "".join(line + "\n" for line in lines)


def _is_table(renderable) -> bool:
    from rich.table import Table

    return isinstance(renderable, Table)


def show(renderable, stderr: bool = True) -> None:
    """Print a table or message (on stderr, or stdout when it is the command's output).

    On a terminal a table is drawn by rich, fitted to the terminal's width
    (80 columns when it is unknown); elsewhere (CI logs, pipes, files) it is
    plain text, unless ``--color always``.
    """
    from rich.console import Console

    out = console() if stderr else Console(highlight=False, soft_wrap=True,
                                           no_color=SETTINGS.color == "never" or bool(os.environ.get("NO_COLOR")),
                                           force_terminal=True if SETTINGS.color == "always" else None)
    if _is_table(renderable) and not out.is_terminal:
        (sys.stderr if stderr else sys.stdout).write(plain_table(renderable))
        return
    # a table (and its title) wraps to the width; a message line is kept whole
    out.print(renderable, soft_wrap=not _is_table(renderable))


def info(renderable) -> None:
    """Print a table or message on stderr unless ``--quiet`` (see :func:`show`)."""
    if not SETTINGS.quiet:
        show(renderable)


def warn(message: str) -> None:
    """One warning line on stderr (printed even with ``--quiet``)."""
    sys.stderr.write(f"warning: {message}\n")


def shows_progress() -> bool:
    """Whether a progress bar would show: not ``--quiet``, and stderr a terminal."""
    return not SETTINGS.quiet and sys.stderr.isatty()


def progress():
    """A transient rich progress bar on stderr, disabled by ``--quiet`` or off a terminal."""
    from rich.progress import Progress

    return Progress(console=console(), disable=not shows_progress(), transient=True)


@contextlib.contextmanager
def tracked(description: str):
    """A progress bar driven by a library callback ``progress(done, total, *detail)``.

    Yields the callback to pass to the library function (``--quiet`` or a
    non-terminal stderr disables the bar, not the callback; rich is then not loaded at all).
    """
    if not shows_progress():
        yield lambda done, total, *detail: None
        return
    bar = progress()
    with bar:
        task = bar.add_task(description, total=None)

        def update(done, total, *detail):
            bar.update(task, completed=done, total=total)

        yield update
