"""CSV data in and out: ``-`` for stdin/stdout, atomic file outputs.

Data errors name the file and the 1-based line (the header is line 1), as
``FILE:ROW: error: message``.
"""
from __future__ import annotations

import contextlib
import io
import itertools
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Sequence

from .errors import DataError
from .files import input_problem


@dataclass(frozen=True)
class Table:
    """A numeric table: column names and a float64 array of shape (rows, columns)."""

    columns: tuple[str, ...]
    data: "object"  # numpy.ndarray, shape (rows, len(columns))
    file: str

    def column(self, name: str):
        return self.data[:, self.columns.index(name)]

    def select(self, names: Sequence[str]):
        """Array of shape (rows, len(names)); exit-4 error naming missing columns."""
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise DataError(
                f"missing column{'s' if len(missing) > 1 else ''} {', '.join(repr(m) for m in missing)}; "
                f"the file has {', '.join(repr(c) for c in self.columns)}", self.file, 1)
        idx = [self.columns.index(n) for n in names]
        return self.data[:, idx]


def _open_text(path: str):
    if path == "-":
        return "<stdin>", sys.stdin.buffer.read()
    if (why := input_problem(path)) is not None:
        raise DataError(f"cannot read the file: {why}", path)
    try:
        return path, Path(path).read_bytes()
    except FileNotFoundError:
        raise DataError("no such file", path) from None
    except OSError as exc:
        raise DataError(f"cannot read the file: {exc.strerror}", path) from None


def _decode(raw: bytes, name: str) -> str:
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        row = raw[: exc.start].count(b"\n") + 1
        raise DataError("the file is not valid UTF-8 text", name, row) from None


def parse_header(line: str, name: str) -> tuple[str, ...]:
    cols = tuple(c.strip() for c in line.rstrip("\r\n").split(","))
    if not any(cols):
        raise DataError("the header row is empty; expected column names", name, 1)
    for i, c in enumerate(cols):
        if not c:
            raise DataError(f"column {i + 1} of the header has no name", name, 1)
    dup = sorted({c for c in cols if cols.count(c) > 1})
    if dup:
        raise DataError(f"duplicate column name '{dup[0]}' in the header", name, 1)
    return cols


def _parse_fast(lines: list[str], n: int, allow_nonfinite: bool):
    """The rows parsed by numpy's C reader, or None when the exact parser must decide.

    ``np.loadtxt`` accepts a subset of what ``float()`` accepts (it rejects
    ``1_0`` and non-ASCII digits), skips only entirely empty lines and fails on
    ragged rows, empty cells and whitespace-only lines; in every such case, and
    for a non-finite value that is not allowed, the caller falls back to the
    row-by-row parser, which accepts the same input and raises the exact
    message with its row.
    """
    import warnings

    import numpy as np

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            out = np.loadtxt(lines, delimiter=",", dtype=np.float64, comments=None, ndmin=2)
    except ValueError:
        return None
    empty = lines.count("") + lines.count("\n") + lines.count("\r\n") + lines.count("\r")
    if out.shape[0] + empty != len(lines) or (out.shape[0] and out.shape[1] != n):
        return None
    if not allow_nonfinite and not np.isfinite(out).all():
        return None
    return out


def _parse_rows(lines: list[str], cols: tuple[str, ...], name: str, first_row: int,
                allow_nonfinite: bool, allow_empty_cells: bool):
    import numpy as np

    n = len(cols)
    fast = _parse_fast(lines, n, allow_nonfinite) if lines else None
    if fast is not None:
        return fast.reshape(-1, n)
    out = np.empty((len(lines), n), dtype=np.float64)
    k = 0
    for i, line in enumerate(lines):
        row = first_row + i
        if not line.strip():
            continue
        cells = line.rstrip("\r\n").split(",")
        if len(cells) != n:
            raise DataError(f"expected {n} cells as in the header, but found {len(cells)}", name, row)
        for j, cell in enumerate(cells):
            s = cell.strip()
            if not s and allow_empty_cells:
                out[k, j] = math.nan
                continue
            try:
                v = float(s)
            except ValueError:
                raise DataError(f"non-numeric value '{s}' in column '{cols[j]}'", name, row) from None
            if not allow_nonfinite and not math.isfinite(v):
                raise DataError(f"non-finite value '{s}' in column '{cols[j]}'", name, row)
            out[k, j] = v
        k += 1
    return out[:k]


def read_table(path: str, allow_nonfinite: bool = False, allow_empty_cells: bool = False) -> Table:
    """Read a CSV with a header row into a :class:`Table` (``-`` reads stdin)."""
    name, raw = _open_text(path)
    text = _decode(raw, name)
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise DataError("the file is empty; expected a header row and data rows", name, 1)
    cols = parse_header(lines[0], name)
    data = _parse_rows(lines[1:], cols, name, 2, allow_nonfinite, allow_empty_cells)
    if data.shape[0] == 0:
        raise DataError("the file has a header but no data rows", name, 1)
    return Table(cols, data, name)


def iter_table_chunks(path: str, chunk_rows: int = 65536, allow_empty_cells: bool = False) -> Iterator[Table]:
    """Stream a CSV in chunks of at most ``chunk_rows`` rows (bounded memory)."""
    if path == "-":
        name, stream = "<stdin>", io.TextIOWrapper(sys.stdin.buffer, encoding="utf-8-sig")
    else:
        name = path
        if (why := input_problem(path)) is not None:
            raise DataError(f"cannot read the file: {why}", path)
        try:
            stream = open(path, encoding="utf-8-sig", newline="")
        except FileNotFoundError:
            raise DataError("no such file", path) from None
    with contextlib.closing(stream):
        try:
            header = stream.readline()
            if not header.strip():
                raise DataError("the file is empty; expected a header row and data rows", name, 1)
            cols = parse_header(header, name)
            row = 2
            any_rows = False
            while True:
                lines = list(itertools.islice(stream, chunk_rows))
                if not lines:
                    break
                data = _parse_rows(lines, cols, name, row, False, allow_empty_cells)
                row += len(lines)
                if data.shape[0]:
                    any_rows = True
                    yield Table(cols, data, name)
            if not any_rows:
                raise DataError("the file has a header but no data rows", name, 1)
        except UnicodeDecodeError:
            raise DataError("the file is not valid UTF-8 text", name) from None


def format_number(v: float) -> str:
    """Shortest round-tripping text of a float; integers without '.0'; NaN as empty."""
    if v != v:
        return ""
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


def table_text(columns: Sequence[str], data) -> str:
    """CSV text of a header and rows (deterministic bytes)."""
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    for row in data.tolist():
        buf.write(",".join(format_number(v) for v in row) + "\n")
    return buf.getvalue()


@contextlib.contextmanager
def atomic_output(path: str | None, mode: str = "w"):
    """Yield a file to write; ``None`` or ``-`` is stdout.

    A real file is written to a temporary sibling and renamed into place only
    when the block finishes without an exception, so nothing is half-written.
    A target that exists and is not a regular file (``/dev/null``, a FIFO) is
    written in place.
    """
    if path in (None, "-"):
        if "b" in mode:
            yield sys.stdout.buffer
            sys.stdout.buffer.flush()
        else:
            yield sys.stdout
            sys.stdout.flush()
        return
    target = Path(path)
    text_opts = {} if "b" in mode else {"encoding": "utf-8", "newline": ""}
    if target.exists() and not target.is_file():
        # a device or FIFO (``-o /dev/null``): renaming over it would replace it
        with open(target, mode, **text_opts) as fh:
            yield fh
        return
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent if str(target.parent) else ".")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; an output gets the usual permissions
    try:
        with os.fdopen(fd, mode, **text_opts) as fh:
            yield fh
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_table(columns: Sequence[str], data, out: str | None) -> None:
    """Write a table as CSV to ``out`` (stdout when ``None`` or ``-``)."""
    text = table_text(columns, data)
    with atomic_output(out) as fh:
        fh.write(text)
