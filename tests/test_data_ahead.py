"""The read-ahead and write-behind threads keep order, errors and bounded memory."""
from __future__ import annotations

import threading

import numpy as np
import pytest

from fddcli.data import open_table, read_table
from fddcli.data.ahead import WriteBehind, read_ahead
from fddcli.errors import DataError


def test_read_ahead_keeps_order_and_raises_where_the_sequential_run_would():
    def gen():
        yield from range(5)
        raise DataError("bad row", "f.csv", 8)

    got = []
    with pytest.raises(DataError, match="bad row"):
        for item in read_ahead(gen()):
            got.append(item)
    assert got == [0, 1, 2, 3, 4]


def test_read_ahead_stops_its_producer_when_the_caller_stops():
    closed = threading.Event()
    made = []

    def gen():
        try:
            for i in range(1000):
                made.append(i)
                yield i
        finally:
            closed.set()

    it = read_ahead(gen(), depth=1)
    assert [next(it), next(it)] == [0, 1]
    it.close()
    assert closed.wait(2.0)
    assert len(made) <= 5  # at most a few items ahead, not the whole input


def test_write_behind_writes_in_order_and_raises_a_failure_at_the_next_call():
    out = []
    w = WriteBehind(out.append)
    for i in range(50):
        w.put(i)
    w.close()
    assert out == list(range(50))

    def fail(item):
        if item == 3:
            raise OSError("disk full")
        out.append(item)

    out.clear()
    w = WriteBehind(fail)
    with pytest.raises(OSError, match="disk full"):
        for i in range(100):
            w.put(i)
        w.close()
    w.abort()
    assert out == [0, 1, 2]


def test_a_failed_run_leaves_no_output_and_a_good_one_round_trips(tmp_path):
    rng = np.random.default_rng(0)
    data = rng.standard_normal((10_000, 3))
    with pytest.raises(RuntimeError):
        with open_table(str(tmp_path / "bad.csv"), ["a", "b", "c"]) as w:
            w.write(data[:5000])
            raise RuntimeError("the command failed after a chunk")
    assert list(tmp_path.iterdir()) == []
    with open_table(str(tmp_path / "good.csv"), ["a", "b", "c"], styles="repr") as w:
        for s in range(0, 10_000, 999):
            w.write(data[s:s + 999])
    assert read_table(str(tmp_path / "good.csv")).data.tobytes() == data.tobytes()


def test_the_writer_copies_a_chunk_the_caller_then_reuses(tmp_path):
    buf = np.zeros((100, 2))
    with open_table(str(tmp_path / "o.csv"), ["a", "b"]) as w:
        for k in range(20):
            buf[:] = k
            w.write(buf)
    back = read_table(str(tmp_path / "o.csv")).data
    assert (back[:, 0] == np.repeat(np.arange(20), 100)).all()
