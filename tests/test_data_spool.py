"""The spool (fddcli.data.spool): a table read once, kept on disk, read again bit for bit."""
from __future__ import annotations

import tempfile

import numpy as np
import pytest

from fddcli.data import read_table, write_table
from fddcli.data.spool import Spool
from fddcli.errors import DataError


def test_the_chunks_read_back_are_the_table_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    rng = np.random.default_rng(3)
    data = np.column_stack([np.arange(1000) * 0.1, rng.standard_normal(1000) * 10.0 ** rng.integers(-300, 300, 1000),
                            rng.standard_normal(1000)])
    data[5, 2] = 5e-324  # subnormal
    src = tmp_path / "in.csv.gz"
    write_table(["time", "a", "b"], data, str(src))
    want = read_table(str(src))
    with Spool(str(src), 64) as spool:
        assert spool.columns == ("time", "a", "b") and spool.rows == 1000 and spool.file == str(src)
        assert spool.last.tobytes() == want.data[-1].tobytes()
        assert spool.table().data.tobytes() == want.data.tobytes()
        for n in (1, 7, 1000, 5000):
            parts = list(spool.chunks(n))
            assert [p.first_row for p in parts[:2]] == [2, 2 + n][:len(parts[:2])]
            assert np.concatenate([p.data for p in parts]).tobytes() == want.data.tobytes()
        assert len(list(tmp_path.glob(".fdd-spool.*"))) == 1
    assert list(tmp_path.glob(".fdd-spool.*")) == []  # removed when closed


def test_a_bad_table_raises_while_spooling_and_leaves_no_spool(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    src = tmp_path / "in.csv"
    src.write_text("time,x\n" + "".join(f"{k},{k}\n" for k in range(100)) + "100,oops\n")
    with pytest.raises(DataError) as err:
        Spool(str(src), 16)
    assert err.value.render() == f"{src}:102:2: error: non-numeric value 'oops' in column 'x'"
    assert list(tmp_path.glob(".fdd-spool.*")) == []
