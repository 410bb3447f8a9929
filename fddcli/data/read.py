"""Reading tables: CSV/TSV (plain or gzip) parsed by polars block by block, Parquet and Arrow IPC
by polars' scanners; always in chunks of bounded size, so a file of any length streams.

Text is read as blocks of whole lines (about 2 MiB, plus the rest of the last line; with
``follow``, whatever lines have arrived), joined into groups of about 8 MiB for the parser; a
thread parses the next group while the caller works on this one (:mod:`.ahead`). Each group
goes to polars' CSV parser, whose float parsing is correctly rounded and
accepts a subset of what Python's ``float()`` accepts (no ``1_0``, no padding spaces, no
non-ASCII digits). When polars refuses a block, or the block has a blank line, an empty cell,
a ragged row or a non-finite value that is not allowed, the exact row-by-row parser below reads
it instead: it accepts everything ``float()`` accepts and raises the precise
``FILE:ROW:COL: error: … column 'name'`` message. Both give bit-identical numbers
(``tests/test_data_read.py`` compares them on generated input).
"""
from __future__ import annotations

import csv
import io
import itertools
import math
import sys
from dataclasses import dataclass
from typing import Iterator, Sequence

from ..errors import DataError, UsageError, no_such_file
from ..files import input_problem
from .formats import format_of, is_text, separator, sniff

#: bytes of text read at a time (whole lines; a block is one chunk's worth of rows or more)
BLOCK_BYTES = 1 << 21
#: bytes of text polars parses at once, blocks joined (not when following): it parses 8 MiB in 0.6x
#: the time per byte of 2 MiB (its threads get enough lines each), so 1 M rows of 11 columns (200 MB)
#: are read in 0.47 s instead of 0.78 s. A group it refuses is parsed block by block, as before.
PARSE_BYTES = 1 << 23

#: bytes a process reads with the exact parser while polars is not loaded (:func:`_small`): the same
#: numbers, and a command over a small file (up to about 50,000 cells, 0.05 s) does not pay polars'
#: import (about 0.15 s); a larger block, or more text in all, loads polars for every later block
SMALL_BYTES = 1 << 20
_small_left = SMALL_BYTES

#: the longest line read past the end of a block (a header or a row of any sane table is far
#: shorter): a longer one is refused at its row once this much of it is read, so a line of
#: millions of cells or a file of NUL bytes without a newline costs bounded memory and time
MAX_LINE_BYTES = 1 << 20


@dataclass(frozen=True)
class Table:
    """A numeric table: column names and a float64 array of shape (rows, columns).

    ``first_row`` is the file row of ``data[0]`` (the header is row 1); ``rows`` holds every
    row's file row when blank lines were skipped (else ``None``: row ``i`` is ``first_row + i``).
    """

    columns: tuple[str, ...]
    data: "object"  # numpy.ndarray, shape (rows, len(columns))
    file: str
    first_row: int = 2
    rows: "object" = None

    def column(self, name: str):
        return self.data[:, self.columns.index(name)]

    def row_of(self, i: int) -> int:
        """The file row (1-based, header = 1) of data row ``i``."""
        return int(self.rows[i]) if self.rows is not None else self.first_row + int(i)

    def select(self, names: Sequence[str]):
        """Array of shape (rows, len(names)); exit-4 error naming missing columns."""
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise DataError(
                f"missing column{'s' if len(missing) > 1 else ''} {', '.join(repr(m) for m in missing)}; "
                f"the file has {', '.join(repr(c) for c in self.columns)}", self.file, 1)
        idx = [self.columns.index(n) for n in names]
        return self.data[:, idx]


def split_cells(line: str, sep: str = ",") -> list[str]:
    """The cells of one line; RFC 4180 quotes (``"2.00"``, ``"a,b"``) when the line has any."""
    line = line.rstrip("\r\n")
    if '"' in line:
        return next(csv.reader([line], delimiter=sep))
    return line.split(sep)


def checked_cells(line: str, n: int, name: str, row: int, sep: str = ",") -> list[str]:
    """The cells of one line (:func:`split_cells`), which must be ``n``: else the ragged-row error.

    A line without quotes is counted before it is split, so a row of millions of cells is
    refused without making a string of each.
    """
    if '"' in line:
        cells = split_cells(line, sep)
        found = len(cells)
    else:
        found = line.count(sep) + 1
        cells = split_cells(line, sep) if found == n else []
    if found != n:
        raise DataError(f"expected {n} cells as in the header, but found {found}", name, row)
    return cells


def parse_header(line: str, name: str, sep: str = ",") -> tuple[str, ...]:
    cols = tuple(c.strip() for c in split_cells(line, sep))
    if not any(cols):
        raise DataError("the header row is empty; expected column names", name, 1)
    for i, c in enumerate(cols):
        if not c:
            raise DataError(f"column {i + 1} of the header has no name", name, 1, i + 1)
    dup = sorted({c for c in cols if cols.count(c) > 1})
    if dup:
        second = cols.index(dup[0], cols.index(dup[0]) + 1)
        raise DataError(f"duplicate column name '{dup[0]}' in the header", name, 1, second + 1)
    return cols


def parse_rows(lines: list[str], cols: tuple[str, ...], name: str, first_row: int,
               allow_nonfinite: bool, allow_empty_cells: bool, sep: str = ","):
    """The exact row-by-row parser: (data (k, n) float64, file row of each of the k rows).

    Whitespace-only lines are skipped; every other line must have one cell per column,
    each a number ``float()`` accepts (finite unless ``allow_nonfinite``; empty only with
    ``allow_empty_cells``, read as NaN).
    """
    import numpy as np

    n = len(cols)
    out = np.empty((len(lines), n), dtype=np.float64)
    rows = np.empty(len(lines), dtype=np.int64)
    k = 0
    for i, line in enumerate(lines):
        row = first_row + i
        if not line.strip():
            continue
        for j, cell in enumerate(checked_cells(line, n, name, row, sep)):
            s = cell.strip()
            if not s and allow_empty_cells:
                out[k, j] = math.nan
                continue
            try:
                v = float(s)
            except ValueError:
                raise DataError(f"non-numeric value '{s}' in column '{cols[j]}'", name, row, j + 1) from None
            if not allow_nonfinite and not math.isfinite(v):
                raise DataError(f"non-finite value '{s}' in column '{cols[j]}'", name, row, j + 1)
            out[k, j] = v
        rows[k] = row
        k += 1
    return out[:k], rows[:k]


def parse_plain(lines: list[str], n: int, allow_nonfinite: bool, sep: str = ","):
    """:func:`parse_rows`' numbers (k, n) for lines that need none of its care, or ``None``.

    Each line must hold ``n - 1`` separators (so no blank line to skip and no ragged row, for
    ``n >= 2``) and no quote, every cell a number ``float()`` reads and finite unless
    ``allow_nonfinite``. Then every cell goes through ``float()`` in one ``map`` (``float`` strips
    the spaces ``parse_rows`` strips first): the same values, several times faster than the loop
    cell by cell. Otherwise ``parse_rows`` reads the lines and raises its precise error.
    """
    import numpy as np

    if n < 2 or not lines or set(map(str.count, lines, itertools.repeat(sep))) != {n - 1}:
        return None
    cells = sep.join(lines)
    if '"' in cells:
        return None
    try:
        data = np.array(list(map(float, cells.split(sep))), dtype=np.float64).reshape(len(lines), n)
    except ValueError:  # a cell float() refuses (an empty one, a word): parse_rows says which
        return None
    if not allow_nonfinite and not np.isfinite(data).all():
        return None
    return data


def parse_fast(block: bytes, n: int, allow_nonfinite: bool, sep: str = ","):
    """The rows of ``block`` (whole lines) parsed by polars, or ``None`` when the exact parser must decide."""
    import numpy as np
    import polars as pl

    if b'"' not in block:
        u8 = np.frombuffer(block, dtype=np.uint8)  # numpy counts bytes several times faster than bytes.count
        lines = int(np.count_nonzero(u8 == 10)) + (0 if block.endswith(b"\n") else 1)
        if int(np.count_nonzero(u8 == ord(sep))) != (n - 1) * lines:
            return None  # a blank line or a ragged row (polars takes seconds on a row of millions of cells)
    names = [f"c{j}" for j in range(n)]
    try:
        frame = pl.read_csv(block, has_header=False, new_columns=names, schema={c: pl.Float64 for c in names},
                            separator=sep, quote_char='"', infer_schema=False, raise_if_empty=False,
                            truncate_ragged_lines=False)
    except (pl.exceptions.PolarsError, ValueError, TypeError):
        return None
    if frame.width != n or any(frame.null_count().row(0)):
        return None
    # polars reads a blank line as a row of nulls (refused above), so without quotes (a quoted
    # field may hold a newline) and with two columns or more, its rows are the block's lines
    if (n == 1 or b'"' in block) and frame.height != block.count(b"\n") + (0 if block.endswith(b"\n") else 1):
        return None
    out = frame.to_numpy(order="c")
    if out.dtype != np.float64:
        return None
    if not allow_nonfinite and not np.isfinite(out).all():
        return None
    return out


def _small(block: bytes) -> bool:
    """Whether the exact parser reads ``block`` rather than polars, which is not loaded (see :data:`SMALL_BYTES`)."""
    global _small_left
    if "polars" in sys.modules or len(block) > _small_left:
        return False
    _small_left -= len(block)
    return True


def _decode(block: bytes, name: str, first_row: int) -> str:
    try:
        return block.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DataError("the file is not valid UTF-8 text", name, first_row + block[: exc.start].count(b"\n")) from None


def standard_buffer(name: str, advice: str):
    """The binary stream of ``sys.stdin`` or ``sys.stdout`` (``name``), or a usage error (exit 2) when
    it is closed (``<&-``, ``>&-``): "standard input is closed; ADVICE"."""
    stream = getattr(sys, name)
    try:
        if stream is None or stream.closed:
            raise ValueError
        return stream.buffer
    except (ValueError, AttributeError):
        what = "input" if name == "stdin" else "output"
        raise UsageError(f"standard {what} is closed; {advice}") from None


class _Prepend:
    """A binary stream with ``head`` (bytes already read from ``rest``) put back in front."""

    def __init__(self, head: bytes, rest):
        self._head, self._rest = head, rest

    def read1(self, n: int = -1) -> bytes:
        if self._head:
            out, self._head = self._head, b""
            return out
        return getattr(self._rest, "read1", self._rest.read)(n)

    def read(self, n: int = -1) -> bytes:
        if n is None or n < 0:
            out, self._head = self._head, b""
            return out + self._rest.read()
        out, self._head = self._head[:n], self._head[n:]
        return out + (self._rest.read(n - len(out)) if len(out) < n else b"")

    def close(self) -> None:
        self._rest.close()


def open_source(path: str, fmt: str | None = None):
    """(display name, binary stream, format) of an input path (``-`` is stdin)."""
    if path == "-":
        stream = standard_buffer("stdin", "give a file name or pipe the data into '-'")
        name = "<stdin>"
        found = fmt
        if found is None:
            if hasattr(stream, "peek"):
                head = stream.peek(8)[:8]
            else:
                head = stream.read(8)
                stream = _Prepend(head, stream)
            found = sniff(head) or "csv"  # text: a tab-separated header makes it TSV (see _sep_of)
    else:
        name = str(path)
        found = format_of(path, fmt)
        if (why := input_problem(path)) is not None:
            raise DataError(f"cannot read the file: {why}", name)
        try:
            stream = open(path, "rb")
        except FileNotFoundError:
            raise no_such_file(path) from None
        except OSError as exc:
            raise DataError(f"cannot read the file: {exc.strerror}", name) from None
        if fmt is None:
            try:
                magic = sniff(stream.peek(8)[:8])
            except OSError as exc:
                raise DataError(f"cannot read the file: {exc.strerror}", name) from None
            if magic is not None and not (magic == "csv.gz" and found.endswith(".gz")):
                found = magic
    if found.endswith(".gz"):
        import gzip

        stream = gzip.GzipFile(fileobj=stream, mode="rb")
    return name, stream, found


class Overlong:
    """What :func:`line_blocks` yields for a line longer than ``MAX_LINE_BYTES``: its first bytes
    (``head``). Nothing follows it; the reader refuses the line at its row."""

    def __init__(self, head: bytes):
        self.head = head

    def error(self, name: str, row: int, n: int | None = None, sep: str = ",") -> DataError:
        """The error for this line at file row ``row`` (the header when ``n`` is None)."""
        limit = f"longer than {MAX_LINE_BYTES} bytes"
        if n is None:
            return DataError(f"the header row is {limit}; expected a line of column names", name, row)
        seen = self.head.count(sep.encode()) + 1
        if b'"' not in self.head and seen > n:
            return DataError(f"the row is {limit}; expected {n} cells as in the header, but found more than "
                             f"{seen - 1}", name, row)
        return DataError(f"the row is {limit}; expected {n} cells as in the header", name, row)


def line_blocks(stream, follow: bool = False, block: int = BLOCK_BYTES) -> Iterator[bytes | Overlong]:
    """Blocks of whole lines from a binary stream; the last may lack its newline.

    Without ``follow`` a block is at least ``block`` bytes (except the last); with it, a block
    is whatever complete lines have arrived, so each row is handed on as soon as it is read.
    A line that runs more than ``MAX_LINE_BYTES`` past a block (or, following, is that long)
    ends the blocks: the lines before it come as a block, then :class:`Overlong`.
    """
    if not follow and hasattr(stream, "readline"):
        # a block and the rest of its last line: one read, no re-joining of a cut line
        while True:
            data = stream.read(block)
            if not data:
                return
            if not data.endswith(b"\n"):
                rest = stream.readline(MAX_LINE_BYTES)
                if len(rest) == MAX_LINE_BYTES and not rest.endswith(b"\n"):
                    cut = data.rfind(b"\n") + 1
                    if cut:
                        yield data[:cut]
                    yield Overlong(data[cut:] + rest)
                    return
                data += rest
            yield data
    read = _live_reader(stream) if follow else stream.read
    pending = b""
    while True:
        data = read(block)
        if not data:
            if pending:
                yield pending
            return
        cut = data.rfind(b"\n")
        if cut < 0:
            pending += data
            if len(pending) > MAX_LINE_BYTES:
                yield Overlong(pending)
                return
            continue
        yield pending + data[:cut + 1] if pending else data[:cut + 1]
        pending = data[cut + 1:]


#: how long a live read waits for data before it looks at the signals that arrived (seconds)
LIVE_WAIT = 0.2


def _live_reader(stream):
    """``read(n)`` for a live input (``--follow``): at most ``n`` bytes as soon as any arrive.

    Waiting for a pipe's next line inside ``read()`` would hold the main thread in that system
    call: a Ctrl-C taken by one of the threads polars, numba or BLAS started sets Python's flag
    but never wakes it, and fdd would wait for the producer. So, once the stream's buffer is
    empty, the wait is ``select()`` in ``LIVE_WAIT`` slices, after each of which Python runs the
    signal handlers that are due (a Ctrl-C ends the run with exit 130 at once).
    """
    read = getattr(stream, "read1", stream.read)
    if not isinstance(stream, io.BufferedReader) or sys.platform == "win32":
        return read
    import select

    fd = stream.fileno()
    drained = False  # the buffer may hold the bytes the format was sniffed from

    def live(n: int) -> bytes:
        nonlocal drained
        if drained:
            while not select.select([fd], [], [], LIVE_WAIT)[0]:
                pass
        data = read(n)
        drained = len(data) < n  # read1 returned all it held: the next bytes come from the pipe
        return data
    return live


def _text_header(blocks: Iterator[bytes], name: str) -> tuple[str, bytes]:
    """The header line (decoded, BOM removed) and the rest of the block it came in."""
    buf = b""
    for b in blocks:
        if isinstance(b, Overlong):  # blocks end at a newline, so this is the first line
            raise b.error(name, 1)
        buf += b
        if b"\n" in buf:
            break
    cut = buf.find(b"\n")
    head, rest = (buf, b"") if cut < 0 else (buf[:cut + 1], buf[cut + 1:])
    if len(head) > MAX_LINE_BYTES:
        raise Overlong(head).error(name, 1)
    if b"\x00" in head:
        raise DataError("the header row holds a NUL byte; expected CSV or TSV text (is it a binary file?)", name, 1,
                        head.index(b"\x00") + 1)
    if head.startswith(b"\xef\xbb\xbf"):
        head = head[3:]
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        raise DataError("the file is not valid UTF-8 text", name, 1) from None
    if not text.strip():
        raise DataError("the file is empty; expected a header row and data rows", name, 1)
    return text, rest


def iter_text_lines(path: str, fmt: str | None = None, follow: bool = False):
    """(name, columns, separator, blocks): a text table's header and its later lines as
    ``(first_row, decoded lines)`` blocks, for readers of non-numeric cells (event names)."""
    name, stream, found = open_source(path, fmt)
    if not is_text(found):
        raise DataError(f"expected a CSV or TSV text file here, but found {found}", name)
    blocks = line_blocks(stream, follow)
    header, rest = _text_header(blocks, name)
    sep = _sep_of(header, found, fmt)
    cols = parse_header(header, name, sep)

    def gen():
        row = 2
        for b in itertools.chain([rest] if rest else [], blocks):
            if isinstance(b, Overlong):
                raise b.error(name, row, len(cols), sep)
            text = _decode(b, name, row)
            lines = text.splitlines()
            yield row, lines
            row += len(lines)
    return name, cols, sep, gen()


def _sep_of(header: str, found: str, fmt: str | None) -> str:
    if fmt is None and found == "csv" and "\t" in header and "," not in header:
        return "\t"
    return separator(found)


def _text_chunks(name, stream, found, fmt, chunk_rows, allow_nonfinite, allow_empty_cells, follow, first_row=2):
    blocks = line_blocks(stream, follow)
    header, rest = _text_header(blocks, name)
    sep = _sep_of(header, found, fmt)
    cols = parse_header(header, name, sep)
    n = len(cols)
    row = first_row

    def parsed(block: bytes, row: int):
        """(data, file rows or None, lines) of one block of whole lines."""
        fast = None if _small(block) else parse_fast(block, n, allow_nonfinite, sep)
        if fast is not None:
            return fast, None, fast.shape[0]
        lines = _decode(block, name, row).split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        data, rows = parse_plain(lines, n, allow_nonfinite, sep), None
        if data is None:
            data, rows = parse_rows(lines, cols, name, row, allow_nonfinite, allow_empty_cells, sep)
            if rows.size and rows[-1] - rows[0] == rows.size - 1:
                rows = None if rows[0] == row else rows
        return data, rows, len(lines)

    def parts():
        """(first file row, data, file rows or None) of each block, or of blocks joined for polars."""
        nonlocal row
        for group in _joined(itertools.chain([rest] if rest else [], blocks), 1 if follow else PARSE_BYTES):
            if isinstance(group, Overlong):
                raise group.error(name, row, n, sep)
            joined = b"".join(group) if len(group) > 1 else None
            fast = None if joined is None or _small(joined) else parse_fast(joined, n, allow_nonfinite, sep)
            if fast is not None:
                yield row, fast, None
                row += fast.shape[0]
                continue
            for block in group:  # each block on its own: the rows before a bad one are handed on first
                data, rows, nlines = parsed(block, row)
                yield row, data, rows
                row += nlines

    any_rows = False
    for first, data, rows in parts():
        if not data.shape[0]:
            continue
        any_rows = True
        for s in range(0, data.shape[0], chunk_rows):
            part = data[s:s + chunk_rows]
            if rows is None:
                yield Table(cols, part, name, first + s, None)
            else:
                r = rows[s:s + chunk_rows]
                yield Table(cols, part, name, int(r[0]), r)
    if not any_rows:
        raise DataError("the file has a header but no data rows", name, 1)


def _joined(blocks, size: int):
    """Lists of consecutive blocks of at least ``size`` bytes in all (the last may be less); an
    :class:`Overlong` comes alone, after the blocks before it."""
    group, have = [], 0
    for b in blocks:
        if isinstance(b, Overlong):
            if group:
                yield group
            yield b
            return
        group.append(b)
        have += len(b)
        if have >= size:
            yield group
            group, have = [], 0
    if group:
        yield group


def _binary_chunks(name, stream, found, chunk_rows, allow_nonfinite, allow_empty_cells):
    import numpy as np
    import polars as pl

    from .text import format_repr

    if stream is sys.stdin.buffer or not hasattr(stream, "name"):
        stream = io.BytesIO(stream.read())  # polars scans a file or bytes, not a pipe
    try:
        lf = pl.scan_parquet(stream) if found == "parquet" else pl.scan_ipc(stream)
        schema = lf.collect_schema()
    except (pl.exceptions.PolarsError, OSError) as exc:
        raise DataError(f"cannot read the {found} file: {exc}".splitlines()[0], name) from None
    cols = tuple(schema.names())
    if not cols:
        raise DataError("the file has no columns; expected named numeric columns", name, 1)
    for j, (c, dtype) in enumerate(schema.items()):
        if not (dtype.is_numeric() or dtype == pl.Boolean):
            raise DataError(f"column '{c}' holds {dtype}, not numbers", name, 1, j + 1)
    row = 2
    any_rows = False
    try:
        batches = lf.select(pl.all().cast(pl.Float64)).collect_batches(chunk_size=chunk_rows)
        for frame in batches:
            nulls = frame.null_count().row(0)
            data = frame.to_numpy(order="c").astype(np.float64, copy=False)
            if any(nulls):
                if not allow_empty_cells:
                    j = next(k for k, v in enumerate(nulls) if v)
                    i = int(frame.get_column(frame.columns[j]).is_null().arg_max())
                    raise DataError(f"empty value in column '{cols[j]}'", name, row + i, j + 1)
            elif not allow_nonfinite:
                bad = ~np.isfinite(data)
                if bad.any():
                    i, j = map(int, np.argwhere(bad)[0])
                    raise DataError(f"non-finite value '{format_repr(data[i, j]) or 'nan'}' in column "
                                    f"'{cols[j]}'", name, row + i, j + 1)
            if data.shape[0]:
                any_rows = True
                for s in range(0, data.shape[0], chunk_rows):
                    yield Table(cols, data[s:s + chunk_rows], name, row + s)
            row += data.shape[0]
    except pl.exceptions.PolarsError as exc:
        raise DataError(f"cannot read the {found} file: {exc}".splitlines()[0], name) from None
    if not any_rows:
        raise DataError("the file has columns but no data rows", name, 1)


def iter_table_chunks(path: str, chunk_rows: int = 65536, allow_empty_cells: bool = False, *,
                      allow_nonfinite: bool = False, follow: bool = False, fmt: str | None = None
                      ) -> Iterator[Table]:
    """Stream a table in chunks of at most ``chunk_rows`` rows (bounded memory).

    ``path`` is a file (format by extension, see :mod:`fddcli.data.formats`) or ``-`` for
    stdin (format sniffed, or ``fmt``). With ``follow`` each chunk is handed on as soon as its
    lines arrive (a live producer on stdin).
    """
    if chunk_rows < 1:
        raise ValueError("chunk_rows must be >= 1")
    chunks = _chunks(path, chunk_rows, allow_empty_cells, allow_nonfinite, follow, fmt)
    if follow:
        yield from chunks
    else:
        from .ahead import read_ahead

        yield from read_ahead(chunks)  # the next block is parsed while the caller computes this one


def _chunks(path, chunk_rows, allow_empty_cells, allow_nonfinite, follow, fmt):
    name, stream, found = open_source(path, fmt)
    try:
        if is_text(found):
            yield from _text_chunks(name, stream, found, fmt, chunk_rows, allow_nonfinite, allow_empty_cells,
                                    follow)
        else:
            yield from _binary_chunks(name, stream, found, chunk_rows, allow_nonfinite, allow_empty_cells)
    except OSError as exc:
        raise DataError(f"cannot read the file: {exc.strerror or exc}", name) from None
    finally:
        if path != "-":
            stream.close()


class _Span:
    """The bytes ``[start, end)`` of a file, read as a stream (a text table's slice of whole lines)."""

    def __init__(self, fh, start: int, end: int):
        fh.seek(start)
        self._fh, self._left = fh, end - start

    def read(self, n: int = -1) -> bytes:
        n = self._left if n is None or n < 0 else min(n, self._left)
        out = self._fh.read(n) if n else b""
        self._left -= len(out)
        return out


def iter_text_span(path: str, start: int, end: int, first_row: int, chunk_rows: int = 65536,
                   allow_empty_cells: bool = False, *, allow_nonfinite: bool = False, fmt: str | None = None
                   ) -> Iterator[Table]:
    """The rows of the bytes ``[start, end)`` of a plain CSV/TSV file, which start at file row
    ``first_row`` (whole lines; the header is the file's first line), as :func:`iter_table_chunks`
    gives them: same numbers, same errors with the file's own row numbers. A span of blank lines
    gives nothing. One long series is split so into tasks (``fdd diagnose --task-rows``)."""
    name, fh, found = open_source(path, fmt)
    try:
        if not is_text(found) or found.endswith(".gz"):
            raise UsageError(f"only plain CSV or TSV files are read by byte span, but '{name}' is {found}")
        header = fh.readline(MAX_LINE_BYTES + 1)  # a longer one is refused by _text_header
        parse_header(_text_header(iter([header]), name)[0], name, _sep_of(header.decode("utf-8", "replace"),
                                                                          found, fmt))
        yielded = False
        try:
            for t in _text_chunks(name, _Prepend(header, _Span(fh, start, end)), found, fmt, chunk_rows,
                                  allow_nonfinite, allow_empty_cells, False, first_row):
                yielded = True
                yield t
        except DataError as exc:
            if yielded or exc.row != 1:  # the header is good: row 1 says this span has no data rows
                raise
    except OSError as exc:
        raise DataError(f"cannot read the file: {exc.strerror or exc}", name) from None
    finally:
        fh.close()


def read_table(path: str, allow_nonfinite: bool = False, allow_empty_cells: bool = False,
               fmt: str | None = None) -> Table:
    """Read a whole table into one :class:`Table` (``-`` reads stdin)."""
    import numpy as np

    parts = list(iter_table_chunks(path, 1 << 30, allow_empty_cells, allow_nonfinite=allow_nonfinite, fmt=fmt))
    if len(parts) == 1:
        return parts[0]
    data = np.concatenate([p.data for p in parts])
    first = parts[0]
    contiguous = all(p.rows is None for p in parts) and all(
        parts[k + 1].first_row == parts[k].first_row + parts[k].data.shape[0] for k in range(len(parts) - 1))
    rows = None if contiguous else np.concatenate(
        [p.rows if p.rows is not None else np.arange(p.data.shape[0]) + p.first_row for p in parts])
    return Table(first.columns, data, first.file, first.first_row, rows)
