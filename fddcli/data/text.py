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
    with np.errstate(invalid="ignore"):
        a = np.abs(v)
        fix = (a < 1e-4) & (v != 0)  # polars lays out 1e-5 <= |v| < 1e-4 and the exponent differently
        if style == "number":
            whole = (a < 1e15) & (np.floor(v) == v)
            if whole.all():
                return pl.Series(v.astype(np.int64))
            fix |= whole
    nan = np.isnan(v)
    s = pl.Series(v, dtype=pl.Float64)
    if not fix.any():
        return s.fill_nan(None) if nan.any() else s
    idx = np.flatnonzero(fix)
    expr = number_expr if style == "number" else repr_expr
    texts = pl.DataFrame({"x": v[idx]}).select(expr(pl.col("x"))).to_series()
    s = s.cast(pl.Utf8).scatter(idx, texts)
    if nan.any():
        s = s.scatter(np.flatnonzero(nan), None)
    return s


def rows_text(data, styles, sep: str = ",") -> bytes:
    """The CSV rows (no header) of ``data``, each ending in a newline, as UTF-8 bytes.

    Parameters
    ----------
    data : (rows, columns) float64
    styles : sequence of str
        One of :data:`STYLES` per column.
    """
    import io

    import numpy as np
    import polars as pl

    data = np.asarray(data, dtype=np.float64)
    if data.shape[0] == 0:
        return b""
    if data.shape[1] == 0:
        return b"\n" * data.shape[0]
    frame = pl.DataFrame([column_series(data[:, j], st).alias(f"c{j}") for j, st in enumerate(styles)])
    buf = io.BytesIO()
    frame.write_csv(buf, include_header=False, separator=sep, quote_style="never", line_terminator="\n",
                    null_value="")
    return buf.getvalue()
