"""Data in and out (compatibility names): the implementation is the data layer, :mod:`fddcli.data`.

Data errors name the file, the 1-based line (the header is line 1) and, for a
bad cell, the column: ``FILE:ROW:COL: error: message``.
"""
from __future__ import annotations

from .data import (Table, atomic_output, format_number, iter_table_chunks, parse_header, read_table,
                   table_text, write_table)

__all__ = ["Table", "atomic_output", "format_number", "iter_table_chunks", "parse_header", "read_table",
           "table_text", "write_table"]
