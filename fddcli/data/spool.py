"""A table read once and kept on disk, to be read again chunk by chunk.

Some runs must know a table's end before they can start: the open-loop residuals' solver
clips its steps at the horizon's end, the time of the last row
(:mod:`fddcli.detect.open_loop`). A plain file gives its last row from its tail; standard
input, a gzip-compressed file or a Parquet or Arrow table does not. Those are spooled: parsed
once by the data layer (:func:`fddcli.data.iter_table_chunks`, so its errors are the usual
ones, naming ``<stdin>`` or the file and the row), each chunk's float64 rows appended to a
temporary file, and then read back a chunk at a time. Memory holds one chunk; the disk holds
8 bytes a cell (1 M rows of 5 columns: 40 MB) in the system's temporary folder (``TMPDIR``),
removed when the spool is closed.
"""
from __future__ import annotations

import os
import tempfile
from typing import Iterator

import numpy as np

from .read import Table, iter_table_chunks


class Spool:
    """The rows of a table on disk: its ``columns``, the ``file`` it came from (for messages),
    its number of ``rows`` and its ``last`` row. Read back chunks are numbered by position: row
    ``i`` of the table is file row ``i + 2`` (a table with blank lines reports its errors while it
    is spooled, with its own rows)."""

    def __init__(self, path: str, chunk_rows: int = 65536):
        self.columns: tuple[str, ...] = ()
        self.file, self.rows, self.last = str(path), 0, None
        fd, self._path = tempfile.mkstemp(prefix=".fdd-spool.", suffix=".f64")
        try:
            with os.fdopen(fd, "wb") as fh:
                for chunk in iter_table_chunks(path, chunk_rows):
                    self.columns, self.file = chunk.columns, chunk.file
                    data = np.ascontiguousarray(chunk.data, dtype=np.float64)
                    fh.write(memoryview(data).cast("B"))
                    self.rows += data.shape[0]
                    self.last = data[-1].copy()
        except BaseException:
            self.close()
            raise

    def chunks(self, chunk_rows: int = 65536) -> Iterator[Table]:
        """The table again, ``chunk_rows`` rows at a time, bit for bit as it was read."""
        width = len(self.columns)
        with open(self._path, "rb") as fh:
            for start in range(0, self.rows, chunk_rows):
                n = min(chunk_rows, self.rows - start)
                data = np.fromfile(fh, dtype=np.float64, count=n * width).reshape(n, width)
                yield Table(self.columns, data, self.file, 2 + start)

    def table(self) -> Table:
        """The whole table in memory (for a run that takes it in one pass)."""
        data = np.fromfile(self._path, dtype=np.float64).reshape(self.rows, len(self.columns))
        return Table(self.columns, data, self.file)

    def close(self) -> None:
        try:
            os.unlink(self._path)
        except FileNotFoundError:
            pass

    def __enter__(self) -> "Spool":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
