"""Row-wise products: each row summed left to right, whatever the number of rows around it."""
from __future__ import annotations

import numpy as np
import pytest

from fddcli.compile.rowwise import matmul_columns, sqdist_rows, sum_rows
from fddcli.detect.pca import Projection, raw_statistics


def _left_to_right(a, b):
    out = np.empty((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for c in range(b.shape[1]):
            acc = 0.0
            for j in range(a.shape[1]):
                acc += float(a[i, j]) * float(b[j, c])
            out[i, c] = acc
    return out


@pytest.mark.parametrize("n,m,k", [(300, 8, 8), (17, 24, 3), (5, 1, 1), (0, 3, 2)])
def test_matmul_columns_is_the_left_to_right_sum_bit_for_bit(n, m, k):
    rng = np.random.default_rng(n + m)
    a = rng.standard_normal((n, m)) * 10.0 ** rng.integers(-8, 8, (n, m))
    a[::5, 0] = -0.0
    b = rng.standard_normal((m, k))
    got = matmul_columns(np.ascontiguousarray(a.T), b)
    assert got.shape == (k, n)
    assert np.ascontiguousarray(got.T).tobytes() == _left_to_right(a, b).tobytes()


def _monitor_projection(rng, w=9, a=4):
    lam = np.sort(rng.random(w))[::-1] + 0.1
    weights = np.zeros((w, 3))
    weights[:a, 0], weights[a:, 1], weights[a:w - 1, 2] = 1.0 / lam[:a], 1.0, 1.0 / lam[a:w - 1]
    return Projection(rng.standard_normal((w, w)), rng.standard_normal(w), weights)


def test_the_monitor_statistics_are_each_rows_left_to_right_sums():
    rng = np.random.default_rng(3)
    proj = _monitor_projection(rng)
    x = rng.standard_normal((40, 9))
    s = (_left_to_right(x, proj.rotation) - proj.offset) ** 2
    want = np.empty((40, 3))  # eq 2-13: T² over the first a directions, SPE over the rest, in order
    for i in range(40):
        for c in range(3):
            acc = 0.0
            for j in np.flatnonzero(proj.weights[:, c]):
                acc += float(s[i, j]) * float(proj.weights[j, c])
            want[i, c] = acc
    assert raw_statistics(x, proj).tobytes() == want.tobytes()


def test_a_rows_statistics_do_not_depend_on_the_rows_around_it():
    rng = np.random.default_rng(1)
    proj = _monitor_projection(rng)
    x = rng.standard_normal((20_000, 9))
    whole = raw_statistics(x, proj)
    for cut in (7, 4095, 4097):  # the monitor's own blocks are 4096 rows
        parts = np.concatenate([raw_statistics(x[s:s + cut], proj) for s in range(0, x.shape[0], cut)])
        assert parts.tobytes() == whole.tobytes()
    ones = np.concatenate([raw_statistics(x[s:s + 1], proj) for s in range(300)])
    assert ones.tobytes() == whole[:300].tobytes()


def test_the_compiled_pair_sums_left_to_right():
    rng = np.random.default_rng(2)
    x, c = rng.standard_normal((50, 6)), rng.standard_normal((4, 6))
    want = np.array([[sum_py((xi - cr) ** 2) for cr in c] for xi in x])
    assert sqdist_rows(x, c).tobytes() == want.tobytes()
    assert sum_rows(x).tobytes() == np.array([sum_py(r) for r in x]).tobytes()


def sum_py(v):
    acc = 0.0
    for t in v.tolist():
        acc += t
    return acc
