"""Table file formats: chosen by the file name's extension, by ``--format`` where stdin or
stdout hide it, or (for input on stdin) by sniffing the first bytes.

=========  ==========================  ===========================================
format     extensions                  notes
=========  ==========================  ===========================================
csv        ``.csv`` (and anything)     comma-separated, header row, RFC 4180 quotes
tsv        ``.tsv``, ``.tab``          tab-separated, header row
csv.gz     ``.csv.gz``, ``.gz``        gzip-compressed CSV (``.tsv.gz``: gzip TSV)
parquet    ``.parquet``, ``.pq``       the output's sidecar in its key-value metadata
arrow      ``.arrow``, ``.ipc``,       Arrow IPC file (Feather v2)
           ``.feather``
=========  ==========================  ===========================================
"""
from __future__ import annotations

from ..errors import Named, UsageError

#: every format name ``--format`` accepts
FORMATS = ("csv", "tsv", "csv.gz", "tsv.gz", "parquet", "arrow")

_SUFFIXES = (
    (".csv.gz", "csv.gz"), (".tsv.gz", "tsv.gz"), (".tab.gz", "tsv.gz"), (".gz", "csv.gz"),
    (".tsv", "tsv"), (".tab", "tsv"), (".parquet", "parquet"), (".pq", "parquet"),
    (".arrow", "arrow"), (".ipc", "arrow"), (".feather", "arrow"), (".csv", "csv"),
)


#: the parameter of the library's functions that ``--format`` sets
FLAGS = {"fmt": "--format"}


def check_format(fmt: str | None) -> str | None:
    """``fmt`` if it names a format (``None`` passes), else a usage error (exit 2)."""
    if fmt is None or fmt in FORMATS:
        return fmt
    raise UsageError(Named(f"{{fmt}} must be one of {', '.join(repr(f) for f in FORMATS)}, but found '{fmt}'", "fmt",
                           flags=FLAGS))


def format_of(path: str | None, fmt: str | None = None) -> str:
    """The format of ``path``: ``fmt`` when given, else by extension, else CSV.

    ``None`` and ``-`` (stdin/stdout) are CSV unless ``fmt`` says otherwise.
    """
    if check_format(fmt) is not None:
        return fmt
    if path in (None, "-"):
        return "csv"
    low = str(path).lower()
    for suffix, name in _SUFFIXES:
        if low.endswith(suffix):
            return name
    return "csv"


def sniff(head: bytes) -> str | None:
    """The binary format that ``head`` (a stream's first bytes) starts with, or ``None`` for text."""
    if head.startswith(b"PAR1"):
        return "parquet"
    if head.startswith(b"ARROW1") or head.startswith(b"\xff\xff\xff\xff"):
        return "arrow"
    if head.startswith(b"\x1f\x8b"):
        return "csv.gz"
    return None


def separator(fmt: str) -> str:
    """The cell separator of a text format."""
    return "\t" if fmt.startswith("tsv") else ","


def is_text(fmt: str) -> bool:
    return fmt in ("csv", "tsv", "csv.gz", "tsv.gz")
