"""What an input path is, checked before a byte is read, and which format a file holds (stdlib only).

A spec or data file fdd reads by name must be a regular file: a directory
cannot be read, and a device (``/dev/zero``), a FIFO or a socket may never end
or may block forever with no writer. A limit on the size (specs are small)
keeps a wrong file from eating memory. Standard input (``-``) is the way to
pipe data in; it is not checked here.
"""
from __future__ import annotations

import os
import stat
from pathlib import Path

#: file kinds recognised by extension or first line, besides the YAML spec kinds
FOREIGN = ("fis", "fll", "gen", "fsm")

#: the largest spec file fdd reads (the shipped specs are below 1 MB)
MAX_SPEC_BYTES = 16 * 2**20

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"))


def _size(n: int) -> str:
    return f"{n / 2**20:.1f} MB" if n >= 2**20 else f"{n} bytes"


def input_problem(path: str | os.PathLike, max_bytes: int | None = None) -> str | None:
    """Why ``path`` must not be read, or None when it is a regular file within ``max_bytes``.

    A missing or unreadable path is left to the caller's open (which knows how
    to name it); the answer is a phrase such as ``"it is a directory; expected
    a regular file"``.
    """
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    for test, what in _KINDS:
        if test(st.st_mode):
            return f"it is {what}; expected a regular file (use '-' to read standard input where it is accepted)"
    if max_bytes is not None and st.st_size > max_bytes:
        return f"it is too large ({_size(st.st_size)}); expected at most {_size(max_bytes)}"
    return None


def sniff(path: str, head: str) -> str | None:
    """The foreign format of a file from its extension, else from its first lines; None for YAML."""
    ext = Path(path).suffix.lower().lstrip(".")
    if ext in FOREIGN:
        return ext
    first = next((ln.strip() for ln in head.splitlines() if ln.strip() and not ln.lstrip().startswith(("%", "#"))),
                 "")
    if first.startswith("[System]"):
        return "fis"
    if first.startswith("Engine:"):
        return "fll"
    if first.startswith(("<Generator", "<?xml")):
        return "gen"
    return None
