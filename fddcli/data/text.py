"""Number text: Python's shortest round-trip ``repr`` of float64, vectorised with polars.

polars formats a float with the same shortest digits as Python's ``repr``
(both are shortest round-trip algorithms), and the same layout for every
exponent but two: it writes ``1.5e-5`` where Python writes ``1.5e-05`` (Python
pads a one-digit exponent), and it keeps ``0.000015`` positional where Python
switches to ``1.5e-05`` (Python's positional range starts at 1e-4). Both are
fixed here by two regular expressions over the text; ``tests/test_data_text.py``
checks the result against ``repr`` for every exponent, subnormals, ``-0.0``,
infinities and integer-valued floats.

Two styles exist because fdd's outputs have always used both:

``number``
    :func:`format_number`: an integer-valued float below 1e15 is written
    without ``.0`` (``3``, and ``0`` for ``-0.0``), everything else as ``repr``.
``repr``
    ``repr`` itself (``3.0``, ``-0.0``).

NaN is an empty cell in both.
"""
from __future__ import annotations

import math
import sys

STYLES = ("number", "repr")


def format_number(v: float) -> str:
    """Shortest round-tripping text of a float; integers without '.0'; NaN as empty."""
    if v != v:
        return ""
    if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


def format_repr(v: float) -> str:
    """``repr`` of a float; NaN as empty."""
    return "" if v != v else repr(float(v))


def repr_expr(x):
    """A polars expression: the ``repr`` text of Float64 expression ``x`` (NaN -> '')."""
    import polars as pl

    s = (x.cast(pl.Utf8)
         .str.replace(r"e-(\d)$", "e-0${1}")
         .str.replace(r"^(-?)0\.0000([1-9])$", "${1}${2}e-05")
         .str.replace(r"^(-?)0\.0000([1-9])(\d+)$", "${1}${2}.${3}e-05"))
    return pl.when(x.is_nan()).then(pl.lit("")).otherwise(s)


def number_expr(x):
    """A polars expression: :func:`format_number` of Float64 expression ``x``."""
    import polars as pl

    whole = (x.abs() < 1e15) & (x.floor() == x)
    return (pl.when(x.is_nan()).then(pl.lit(""))
            .when(whole).then(x.cast(pl.Int64).cast(pl.Utf8))
            .otherwise(repr_expr(x)))


#: up to this many cells of a column are rewritten by Python's ``repr`` rather than polars' regexes
_PYTHON_CELLS = 4096


def _fast_series(v, style: str):
    """(Series, fix) for column ``v``: the Series polars writes fast (Float64, or Int64 when every
    value is whole in ``number`` style) and the mask of the rows whose text it gets wrong
    (``None`` when there are none); see :func:`column_series` for the rules."""
    import numpy as np
    import polars as pl

    with np.errstate(invalid="ignore"):
        a = np.abs(v)
        fix = (a < 1e-4) & (v != 0)  # polars lays out 1e-5 <= |v| < 1e-4 and the exponent differently
        if style == "number":
            whole = (a < 1e15) & (np.floor(v) == v)
            if whole.all():
                return pl.Series(v.astype(np.int64)), None
            fix |= whole
    s = pl.Series(v, dtype=pl.Float64)
    if np.isnan(v).any():
        s = s.fill_nan(None)
    return s, (fix if fix.any() else None)


def column_series(v, style: str):
    """A polars Series whose CSV text is the ``style`` text of each value of ``v`` (float64).

    Float64 where polars' own float writer already gives the right text (the
    common case, and the fast one); Int64 where every value is a whole number
    (``number`` style); Utf8 with only the cells that need it rewritten by
    :func:`repr_expr`/:func:`number_expr` otherwise. NaN becomes null (an empty cell).
    """
    import numpy as np
    import polars as pl

    v = np.ascontiguousarray(v, dtype=np.float64)
    s, fix = _fast_series(v, style)
    if fix is None:
        return s
    idx = np.flatnonzero(fix)
    if idx.size <= _PYTHON_CELLS:  # a few cells: Python's own text (polars would compile its regexes)
        one = format_number if style == "number" else format_repr
        texts = pl.Series([one(x) for x in v[idx].tolist()], dtype=pl.Utf8)
    else:
        expr = number_expr if style == "number" else repr_expr
        texts = pl.DataFrame({"x": v[idx]}).select(expr(pl.col("x"))).to_series()
    return s.cast(pl.Utf8).scatter(idx, texts)  # NaN cells are null already, and never a fix


def _write_frame(columns, sep: str) -> bytes:
    import io

    import polars as pl

    buf = io.BytesIO()
    pl.DataFrame([c.alias(f"c{j}") for j, c in enumerate(columns)]).write_csv(
        buf, include_header=False, separator=sep, quote_style="never", line_terminator="\n", null_value="")
    return buf.getvalue()


def _line_bounds(text: bytes):
    """Start and end (past the newline) of every line of ``text``, as int64 arrays."""
    import numpy as np

    ends = np.flatnonzero(np.frombuffer(text, dtype=np.uint8) == 10) + 1
    starts = np.empty_like(ends)
    starts[:1] = 0
    starts[1:] = ends[:-1]
    return starts, ends


#: above this fraction of rows needing a rewritten cell, every row goes the slow (text column) way
_SPLICE_MAX = 0.25

#: cells a process writes with Python's own text (the definition of both styles, so the same bytes)
#: while polars is not loaded: a small output (up to about 130,000 cells, 0.07 s) does not pay polars'
#: import (about 0.15 s); past it, polars writes every later chunk
SMALL_CELLS = 1 << 17
_small_left = SMALL_CELLS


def _python_rows(data, styles, sep: str) -> bytes | None:
    """:func:`rows_text` by :func:`format_number`/:func:`format_repr` per cell, or ``None`` when polars is
    loaded or the process has written the :data:`SMALL_CELLS` cells so (polars then writes)."""
    global _small_left
    if "polars" in sys.modules or data.size > _small_left:
        return None
    _small_left -= data.size
    columns = [_python_column(data[:, j], st) for j, st in enumerate(styles)]
    return ("\n".join(map(sep.join, zip(*columns))) + "\n").encode()


def _python_column(v, style: str) -> list:
    """The text of every value of column ``v``: :func:`format_number` (``number``) or :func:`format_repr`,
    whole numbers and NaN found by numpy, ``repr`` and ``str`` run by ``map``."""
    import numpy as np

    nan = np.isnan(v)
    whole = None
    if style == "number":
        with np.errstate(invalid="ignore"):
            whole = (np.abs(v) < 1e15) & (np.floor(v) == v)  # false for NaN and the infinities
        if whole.all():
            return list(map(str, v.astype(np.int64).tolist()))
    texts = list(map(repr, v.tolist()))
    if (whole is None or not whole.any()) and not nan.any():
        return texts
    out = np.array(texts, dtype=object)
    if whole is not None and whole.any():
        out[whole] = list(map(str, v[whole].astype(np.int64).tolist()))
    out[nan] = ""
    return out.tolist()


def rows_text(data, styles, sep: str = ",") -> bytes:
    """The CSV rows (no header) of ``data``, each ending in a newline, as UTF-8 bytes.

    polars writes the float (or integer) columns in one call; the few rows with a cell whose
    polars text differs from ``repr`` (:func:`column_series`) are written again through text
    columns and spliced in, so the cost stays that of polars' writer when such cells are rare.

    Parameters
    ----------
    data : (rows, columns) float64
    styles : sequence of str
        One of :data:`STYLES` per column.
    """
    import numpy as np

    data = np.asarray(data, dtype=np.float64)
    n = data.shape[0]
    if n == 0:
        return b""
    if data.shape[1] == 0:
        return b"\n" * n
    if (text := _python_rows(data, styles, sep)) is not None:
        return text
    fast, fixes = [], None
    for j, st in enumerate(styles):
        s, fix = _fast_series(np.ascontiguousarray(data[:, j]), st)
        fast.append(s)
        if fix is not None:
            fixes = fix if fixes is None else fixes | fix
    if fixes is None:
        return _write_frame(fast, sep)
    rows = np.flatnonzero(fixes)
    if rows.size > _SPLICE_MAX * n:
        return _write_frame([column_series(data[:, j], st) for j, st in enumerate(styles)], sep)
    text = _write_frame(fast, sep)
    sub = data[rows]
    if sub.size <= _PYTHON_CELLS:  # a few cells: Python's own text (a polars call costs more)
        lines = [(line + "\n").encode() for line in map(sep.join, zip(*(_python_column(sub[:, j], st)
                                                                        for j, st in enumerate(styles))))]
    else:
        fixed = _write_frame([column_series(sub[:, j], st) for j, st in enumerate(styles)], sep)
        fstarts, fends = _line_bounds(fixed)
        fview = memoryview(fixed)
        lines = [fview[lo:hi] for lo, hi in zip(fstarts.tolist(), fends.tolist())]
    ends = np.flatnonzero(np.frombuffer(text, dtype=np.uint8) == 10) + 1  # past each line's newline
    starts = np.where(rows > 0, ends[rows - 1], 0)
    view = memoryview(text)
    parts = []
    prev = 0
    for lo, hi, line in zip(starts.tolist(), ends[rows].tolist(), lines):
        parts.append(view[prev:lo])
        parts.append(line)
        prev = hi
    parts.append(view[prev:])
    return b"".join(parts)
