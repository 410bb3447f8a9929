"""Writing tables: CSV/TSV (plain or gzip) text with Python's shortest round-trip floats,
Parquet and Arrow IPC through polars; chunk by chunk, to a temporary sibling renamed into
place at the end (nothing is half-written), or to stdout.
"""
from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from pathlib import Path
from typing import Sequence

from ..errors import DataError, UsageError
from .formats import format_of, is_text, separator
from .read import standard_buffer


def check_output_path(path: str) -> Path:
    """``path`` as a file to create, or a usage error (exit 2) naming what is wrong with it."""
    if path == "":
        raise UsageError("the output file name is empty; give a file name, or '-' for stdout")
    target = Path(path)
    if target.is_dir():
        raise UsageError("it is a directory; expected a file name for the output", path)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"cannot write the output: no such directory '{parent}'", path)
    return target


@contextlib.contextmanager
def _write_errors(path: str):
    """Turn a failed write (a full disk, ``/dev/full``, an I/O error) into a clean exit-4 error."""
    try:
        yield
    except BrokenPipeError:
        raise
    except OSError as exc:
        if exc.errno is None:
            raise
        raise DataError(f"cannot write the output: {exc.strerror}", path) from None


@contextlib.contextmanager
def atomic_output(path: str | None, mode: str = "w"):
    """Yield a file to write; ``None`` or ``-`` is stdout.

    A real file is written to a temporary sibling and renamed into place only
    when the block finishes without an exception, so nothing is half-written.
    A target that exists and is not a regular file (``/dev/null``, a FIFO) is
    written in place. A bad path (empty, a directory, in a missing folder) is
    a usage error (exit 2); a failed write (``/dev/full``) is exit 4.
    """
    if path in (None, "-"):
        buf = standard_buffer("stdout", "give -o FILE or let the output go somewhere")
        with _write_errors("<stdout>"):
            if "b" in mode:
                yield buf
                buf.flush()
            else:
                yield sys.stdout
                sys.stdout.flush()
        return
    target = check_output_path(path)
    text_opts = {} if "b" in mode else {"encoding": "utf-8", "newline": ""}
    if target.exists() and not target.is_file():
        # a device or FIFO (``-o /dev/null``): renaming over it would replace it
        with _write_errors(path):
            try:
                fh = open(target, mode, **text_opts)
            except OSError as exc:
                raise UsageError(f"cannot write the output: {exc.strerror}", path) from None
            with fh:
                yield fh
        return
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        raise UsageError(f"cannot write the output: {exc.strerror}", path) from None
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; an output gets the usual permissions
    try:
        with _write_errors(path):
            with os.fdopen(fd, mode, **text_opts) as fh:
                yield fh
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def _sigint_deferred(active: bool):
    """Hold a Ctrl-C back until the block ends (a live output then never ends mid-row)."""
    import signal
    import threading

    if not active or threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda *_: caught.append(True))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


class TableWriter:
    """Write a table chunk by chunk (use :func:`open_table`).

    CSV text is byte-identical to :func:`fddcli.data.text.format_number` (or ``repr``, per
    column ``styles``) of each value; Parquet and Arrow IPC hold the float64 values. Parquet
    and Arrow outputs are spilled to Arrow IPC parts beside the target every million rows and
    joined at the end, so memory stays bounded for them too.
    """

    SPILL_ROWS = 1 << 20

    def __init__(self, fh, columns: Sequence[str], fmt: str, styles: Sequence[str], follow: bool, where: str):
        self.columns, self.fmt, self.styles, self.follow, self.where = tuple(columns), fmt, tuple(styles), follow, where
        self.rows = 0
        self._fh = fh
        self._frames: list = []
        self._buffered = 0
        self._parts: list[str] = []
        self._spill_dir: str | None = None
        self._behind = None
        if is_text(fmt):
            self._sep = separator(fmt)
            self._fh.write((self._sep.join(self.columns) + "\n").encode())
            self._flush()
            if not follow:
                from .ahead import WriteBehind

                # chunk k is formatted and written while the command computes chunk k + 1
                self._behind = WriteBehind(self._write_text)

    def _flush(self):
        if self.follow:
            with _write_errors(self.where):
                self._fh.flush()

    def write(self, data) -> None:
        """Append rows: ``data`` of shape (rows, len(columns))."""
        import numpy as np

        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape[1] != len(self.columns):
            raise ValueError(f"expected rows of {len(self.columns)} values, got shape {data.shape}")
        self.rows += data.shape[0]
        if is_text(self.fmt):
            if self._behind is not None:
                self._behind.put(np.array(data, copy=True))  # the caller may reuse its buffer
            else:
                self._write_text(data)
            return
        import polars as pl

        self._frames.append(pl.DataFrame({c: data[:, j] for j, c in enumerate(self.columns)},
                                         schema={c: pl.Float64 for c in self.columns}))
        self._buffered += data.shape[0]
        if self._buffered >= self.SPILL_ROWS:
            self._spill()

    def _write_text(self, data) -> None:
        from .text import rows_text

        text = rows_text(data, self.styles, self._sep)
        with _sigint_deferred(self.follow), _write_errors(self.where):
            self._fh.write(text)
            self._flush()

    def _spill(self):
        import polars as pl

        if not self._frames:
            return
        if self._spill_dir is None:
            self._spill_dir = tempfile.mkdtemp(prefix=".fdd-parts.", dir=_spill_parent(self.where))
        part = os.path.join(self._spill_dir, f"{len(self._parts):06d}.arrow")
        pl.concat(self._frames).write_ipc(part)
        self._parts.append(part)
        self._frames, self._buffered = [], 0

    def finish(self) -> None:
        """Write what is buffered (Parquet/Arrow) into the output stream."""
        if is_text(self.fmt):
            if self._behind is not None:
                self._behind.close()
            return
        import polars as pl

        try:
            if self._parts:
                self._spill()
                lf = pl.scan_ipc(self._parts)
            else:
                lf = (pl.concat(self._frames) if self._frames else
                      pl.DataFrame(schema={c: pl.Float64 for c in self.columns})).lazy()
            with _write_errors(self.where):
                if self.fmt == "parquet":
                    lf.sink_parquet(self._fh)
                else:
                    lf.sink_ipc(self._fh)
        finally:
            self.cleanup()

    def settle(self) -> None:
        """Write the rows handed over before a failure: a run that fails part-way prints the same
        rows on stdout, however far the write-behind thread had got (a failure of this writing
        gives way to the run's own)."""
        if self._behind is not None:
            with contextlib.suppress(Exception):
                self._behind.close()

    def cleanup(self) -> None:
        if self._behind is not None:
            self._behind.abort()
        if self._spill_dir is not None:
            import shutil

            shutil.rmtree(self._spill_dir, ignore_errors=True)
            self._spill_dir = None


def _spill_parent(where: str) -> str:
    if where in ("<stdout>", "-"):
        return tempfile.gettempdir()
    parent = os.path.dirname(where) or "."
    return parent


@contextlib.contextmanager
def open_table(out: str | None, columns: Sequence[str], fmt: str | None = None,
               styles: Sequence[str] | str | None = None, follow: bool = False):
    """A :class:`TableWriter` onto ``out`` (``None`` or ``-``: stdout), committed when the block ends.

    Parameters
    ----------
    fmt : str, optional
        Output format (:data:`fddcli.data.formats.FORMATS`); default from ``out``'s extension.
    styles : str or sequence of str, optional
        Number text per column, ``number`` (the default) or ``repr``
        (:mod:`fddcli.data.text`).
    follow : bool
        Flush after every chunk (live output).
    """
    fmt = format_of(out, fmt)
    if styles is None or isinstance(styles, str):
        styles = [styles or "number"] * len(columns)
    where = "<stdout>" if out in (None, "-") else str(out)
    with atomic_output(out, "wb") as raw:
        fh = raw
        gz = None
        if fmt.endswith(".gz"):
            import gzip

            # mtime 0: the same rows give the same bytes
            gz = fh = gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="")
        writer = TableWriter(fh, columns, fmt, styles, follow, where)
        try:
            yield writer
            writer.finish()
        except Exception:
            if where == "<stdout>":
                writer.settle()
            raise
        finally:
            writer.cleanup()
        if gz is not None:
            with _write_errors(where):
                gz.close()


def write_table(columns: Sequence[str], data, out: str | None, fmt: str | None = None,
                styles: Sequence[str] | str | None = None, chunk_rows: int = 65536) -> None:
    """Write a whole table to ``out`` (stdout when ``None`` or ``-``), formatted a chunk at a time."""
    import numpy as np

    data = np.asarray(data, dtype=np.float64).reshape(-1, len(columns))
    with open_table(out, columns, fmt, styles) as w:
        for s in range(0, max(data.shape[0], 1), chunk_rows):
            w.write(data[s:s + chunk_rows])


def table_text(columns: Sequence[str], data, styles: Sequence[str] | str | None = None) -> str:
    """CSV text of a header and rows (deterministic bytes)."""
    from .text import rows_text

    if styles is None or isinstance(styles, str):
        styles = [styles or "number"] * len(columns)
    return ",".join(columns) + "\n" + rows_text(data, styles).decode()
