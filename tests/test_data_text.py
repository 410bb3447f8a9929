"""The CSV writer's number text equals Python's ``repr`` (and ``format_number``) for every float."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.data.text import format_number, format_repr, rows_text

SPECIAL = [0.0, -0.0, np.inf, -np.inf, np.nan, 1e15, 1e15 - 1, -1e15, 1e16, 1e-5, -1e-5, 5e-324, -5e-324,
           1e-4, 9.999999999999999e-05, 1e-05 * 0.9999999999999999, 2.0 ** 53, 2.0 ** 53 + 2, 123456789012345.6,
           1.7976931348623157e308, 2.2250738585072014e-308, 0.1, 0.30000000000000004, 100.0, 1e21, 1e22, 3e-7]


def _texts(values, style):
    return rows_text(np.asarray(values, dtype=np.float64)[:, None], [style]).decode().split("\n")[:-1]


def _values():
    rng = np.random.default_rng(0)
    n = 40_000
    with np.errstate(all="ignore"):
        scaled = rng.random(n) * 10.0 ** rng.integers(-330, 310, n).astype(float)
        bits = np.frombuffer(rng.bytes(8 * n), dtype=np.float64)
    ints = rng.integers(-10 ** 16, 10 ** 16, n).astype(float)
    return np.concatenate([SPECIAL, scaled, -scaled, bits, ints, rng.standard_normal(n)])


def test_repr_style_equals_python_repr_for_every_exponent():
    v = _values()
    assert _texts(v, "repr") == [format_repr(x) for x in v.tolist()]


def test_number_style_equals_format_number():
    v = _values()
    want = ["" if x != x else (repr(x) if not np.isfinite(x) else format_number(x)) for x in v.tolist()]
    assert _texts(v, "number") == want


def test_whole_numbers_and_negative_zero():
    assert _texts([-0.0, 3.0, 1e15, 2.5, np.nan], "number") == ["0", "3", "1000000000000000.0", "2.5", ""]
    assert _texts([-0.0, 3.0, 1e-05, 1.5e-07], "repr") == ["-0.0", "3.0", "1e-05", "1.5e-07"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=50),
       st.sampled_from(["number", "repr"]))
def test_any_floats(values, style):
    fmt = format_repr if style == "repr" else (lambda x: format_number(x) if np.isfinite(x) or x != x else repr(x))
    assert _texts(values, style) == [fmt(x) for x in values]


def _cells(data, styles):
    one = {"repr": format_repr, "number": lambda x: format_number(x) if np.isfinite(x) or x != x else repr(x)}
    return "".join(",".join(one[st](float(x)) for x, st in zip(row, styles)) + "\n" for row in data).encode()


def test_sparse_rewritten_cells_are_spliced_into_polars_text():
    # a few cells polars lays out differently (1e-5 <= |v| < 1e-4, one-digit exponents, whole numbers in
    # 'number' style) among many it writes right: those rows are written again and spliced in
    rng = np.random.default_rng(3)
    data = rng.standard_normal((5000, 4))
    picks = rng.choice(data.size, 60, replace=False)
    special = np.array([1.5e-05, -2e-05, 3.25e-07, 7.0, -0.0, 0.0, np.nan, 1e-4, 12.0, -9.87654e-06])
    data.flat[picks] = special[np.arange(picks.size) % special.size]
    data[0, 0], data[-1, 3] = 1e-05, 4.0  # the first and the last row
    for styles in (["repr"] * 4, ["number"] * 4, ["repr", "number", "number", "repr"]):
        assert rows_text(data, styles) == _cells(data, styles)
    assert rows_text(data, ["repr"] * 4, "\t") == _cells(data, ["repr"] * 4).replace(b",", b"\t")


def test_dense_rewritten_cells_take_the_text_columns_way():
    rng = np.random.default_rng(4)
    data = np.round(rng.standard_normal((2000, 3)) * 4) / rng.choice([1.0, 2.0, 1e5], (2000, 3))
    for styles in (["repr"] * 3, ["number"] * 3, ["number", "repr", "number"]):
        assert rows_text(data, styles) == _cells(data, styles)


def test_many_spliced_rows_are_written_by_polars_too():
    # more rewritten rows than Python formats alone (_PYTHON_CELLS cells), fewer than the text columns way
    import polars  # noqa: F401  (loaded: rows_text writes through it, as for a large output)

    from fddcli.data.text import _PYTHON_CELLS, _SPLICE_MAX

    rng = np.random.default_rng(5)
    data = rng.standard_normal((20_000, 4))
    rows = rng.choice(data.shape[0], 2_500, replace=False)
    data[rows, rng.integers(0, 4, rows.size)] = rng.choice([1.5e-05, 3.0, -2.5e-07, np.nan], rows.size)
    assert _PYTHON_CELLS < rows.size * 4 and rows.size < _SPLICE_MAX * data.shape[0]
    for styles in (["repr"] * 4, ["number"] * 4):
        assert rows_text(data, styles) == _cells(data, styles)
