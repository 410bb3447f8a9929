"""The data layer's readers: polars' fast path agrees with the exact row-by-row parser (numbers
bit-identical, errors word for word), quoted fields, TSV/gzip/Parquet/Arrow give the CSV's numbers."""
from __future__ import annotations

import gzip

import numpy as np
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.data import iter_table_chunks, read_table, write_table
from fddcli.data.read import parse_fast, parse_rows
from fddcli.errors import DataError

CELLS = ["0", "1.5", "-2e-3", " 7 ", "+1", ".5", "1.", "1E+05", "1e500", "nan", "-inf", "Infinity", "",
         " ", "1_0", "\u0661", "abc", "1e", "0x10", "3.141592653589793", "-0", "12345678901234567890",
         '"2.00"', '" 3"', "NaN", "INF", "-nan", "."]


def _exact(lines, n, allow_nonfinite, allow_empty):
    cols = tuple(f"c{j}" for j in range(n))
    return parse_rows(lines, cols, "f.csv", 2, allow_nonfinite, allow_empty)[0]


def _layer(lines, n, allow_nonfinite, allow_empty):
    """What the data layer does with one block: polars first, the exact parser when it declines."""
    block = "".join(lines).encode()
    fast = parse_fast(block, n, allow_nonfinite) if block else None
    if fast is not None:
        return fast
    text = block.decode().split("\n")
    if text and text[-1] == "":
        text.pop()
    return _exact(text, n, allow_nonfinite, allow_empty)


def _outcome(fn, *args):
    try:
        return "ok", fn(*args)
    except DataError as exc:
        return "error", exc.render()


rows = st.lists(st.lists(st.sampled_from(CELLS), min_size=1, max_size=4), min_size=0, max_size=6)


@settings(max_examples=300, deadline=None)
@given(rows=rows, n=st.integers(1, 4), ending=st.sampled_from(["\n", "\r\n"]),
       blank=st.sampled_from([None, "\n", "   \n"]), allow_nonfinite=st.booleans(), allow_empty=st.booleans())
def test_fast_path_equals_the_row_by_row_parser(rows, n, ending, blank, allow_nonfinite, allow_empty):
    lines = [",".join(r) + ending for r in rows]
    if blank is not None and lines:
        lines.insert(len(lines) // 2, blank)
    split = [ln.rstrip("\n") for ln in lines]
    layer = _outcome(_layer, lines, n, allow_nonfinite, allow_empty)
    exact = _outcome(_exact, split, n, allow_nonfinite, allow_empty)
    assert layer[0] == exact[0]
    if layer[0] == "ok":
        assert layer[1].shape == exact[1].shape
        np.testing.assert_array_equal(layer[1], exact[1])   # bit-identical, NaN where NaN
    else:
        assert layer[1] == exact[1]


def test_fast_path_is_taken_and_round_trips_floats():
    rng = np.random.default_rng(5)
    y = rng.standard_normal((2000, 3)) * 10.0 ** rng.integers(-300, 300, (2000, 3))
    y[0] = [5e-324, -0.0, 1.7976931348623157e308]
    block = "".join(",".join(repr(float(v)) for v in r) + "\n" for r in y).encode()
    got = parse_fast(block, 3, False)
    assert got is not None
    np.testing.assert_array_equal(got, y)
    assert np.signbit(got[0, 1])


@pytest.mark.parametrize("block,n", [(b"1,2\n3\n", 2), (b"1,,2\n", 3), (b"1_0,2\n", 2), (b"nan,1\n", 2),
                                     (b"1,2\n  \n", 2), (b"1,2\n\n3,4\n", 2)])
def test_fast_path_declines_what_only_the_exact_parser_may_judge(block, n):
    assert parse_fast(block, n, False) is None


def test_quoted_fields_are_numbers(tmp_path):
    f = tmp_path / "q.csv"
    f.write_text('"time","a"\n"0","2.00"\n1,"-3e-2"\n')
    t = read_table(str(f))
    assert t.columns == ("time", "a")
    np.testing.assert_array_equal(t.data, [[0, 2.0], [1, -0.03]])


@pytest.mark.parametrize("text,where", [
    ("a,b\n1,2\n3,x\n", "f.csv:3:2: error: non-numeric value 'x' in column 'b'"),
    ("a,b,c\n1,2,3\n4,5,inf\n", "f.csv:3:3: error: non-finite value 'inf' in column 'c'"),
    ('a,b\n1,"x y"\n', "f.csv:2:2: error: non-numeric value 'x y' in column 'b'"),
    ("a,b\n1,2\n\n\n5,zz\n", "f.csv:5:2: error: non-numeric value 'zz' in column 'b'"),
    ("a,a\n1,2\n", "f.csv:1:2: error: duplicate column name 'a' in the header"),
])
def test_a_bad_cell_names_file_row_and_column(tmp_path, monkeypatch, text, where):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.csv").write_text(text)
    with pytest.raises(DataError) as exc:
        read_table("f.csv")
    assert exc.value.render() == where


def test_rows_are_counted_across_blocks(tmp_path, monkeypatch):
    import fddcli.data.read as rd

    monkeypatch.setattr(rd, "BLOCK_BYTES", 16)
    monkeypatch.chdir(tmp_path)
    lines = ["a,b"] + [f"{i},{i * 0.5}" for i in range(200)]
    lines[150] = "7,oops"
    (tmp_path / "f.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(DataError) as exc:
        list(iter_table_chunks("f.csv", 7))
    assert exc.value.render() == "f.csv:151:2: error: non-numeric value 'oops' in column 'b'"


def test_missing_file_names_it_first_with_a_suggestion(tmp_path):
    (tmp_path / "plant.csv").write_text("a\n1\n")
    with pytest.raises(DataError) as exc:
        read_table(str(tmp_path / "plnat.csv"))
    assert exc.value.render() == (f"{tmp_path / 'plnat.csv'}: error: no such file "
                                  f"(did you mean '{tmp_path / 'plant.csv'}'?)")
    assert exc.value.exit_code == 4


@pytest.mark.parametrize("ext", [".tsv", ".csv.gz", ".parquet", ".arrow"])
def test_every_format_reads_back_the_same_numbers(tmp_path, ext):
    rng = np.random.default_rng(1)
    data = rng.standard_normal((300, 3))
    data[:, 0] = np.arange(300) * 0.1
    write_table(["time", "x", "y"], data, str(tmp_path / "a.csv"))
    write_table(["time", "x", "y"], data, str(tmp_path / f"a{ext}"))
    a, b = read_table(str(tmp_path / "a.csv")), read_table(str(tmp_path / f"a{ext}"))
    assert a.columns == b.columns
    np.testing.assert_array_equal(a.data, b.data)
    np.testing.assert_array_equal(b.data, data)


def test_gzip_output_is_the_csv_bytes_compressed(tmp_path):
    data = np.array([[0.0, 1e-05], [0.5, -0.0]])
    write_table(["t", "v"], data, str(tmp_path / "a.csv"))
    write_table(["t", "v"], data, str(tmp_path / "a.csv.gz"))
    assert gzip.decompress((tmp_path / "a.csv.gz").read_bytes()) == (tmp_path / "a.csv").read_bytes() \
        == b"t,v\n0,1e-05\n0.5,0\n"


def test_parquet_columns_must_be_numeric(tmp_path):
    pl.DataFrame({"a": [1.0, 2.0], "name": ["x", "y"]}).write_parquet(tmp_path / "s.parquet")
    with pytest.raises(DataError) as exc:
        read_table(str(tmp_path / "s.parquet"))
    assert exc.value.render() == f"{tmp_path / 's.parquet'}:1:2: error: column 'name' holds String, not numbers"


def test_stdin_format_is_sniffed(monkeypatch, tmp_path):
    import io
    import sys

    data = np.array([[1.0, 2.5], [3.0, 4.0]])
    write_table(["a", "b"], data, str(tmp_path / "a.parquet"))
    for raw in ((tmp_path / "a.parquet").read_bytes(), gzip.compress(b"a,b\n1,2.5\n3,4\n"), b"a\tb\n1\t2.5\n3\t4\n"):
        monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(raw)))
        t = read_table("-")
        assert t.columns == ("a", "b")
        np.testing.assert_array_equal(t.data, data)
