"""The data layer: every table fdd reads or writes goes through here.

Columnar engine: polars (see docs/data.md for the measurements behind the choice).
Formats by extension or ``--format`` (:mod:`.formats`): CSV, TSV, gzip CSV/TSV, Parquet
(the output's sidecar in its key-value metadata), Arrow IPC. Reading and writing are
chunked (:func:`iter_table_chunks`, :func:`open_table`), so a command that processes chunk by
chunk runs in memory independent of the input's length; :mod:`.stream` holds the loop.
"""
from __future__ import annotations

from .formats import FORMATS, check_format, format_of
from .read import Table, iter_table_chunks, iter_text_lines, parse_header, read_table
from .text import format_number
from .write import TableWriter, atomic_output, open_table, table_text, write_table

__all__ = ["FORMATS", "Table", "TableWriter", "atomic_output", "check_format", "format_number", "format_of",
           "iter_table_chunks", "iter_text_lines", "open_table", "parse_header", "read_table", "table_text",
           "write_table"]
