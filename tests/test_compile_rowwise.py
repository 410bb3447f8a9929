"""Row-wise products: each row summed left to right, whatever the number of rows around it."""
from __future__ import annotations

import numpy as np
import pytest

from fddcli.compile.rowwise import matmul_rows, sqdist_rows, sum_rows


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
def test_matmul_rows_is_the_left_to_right_sum_bit_for_bit(n, m, k):
    rng = np.random.default_rng(n + m)
    a = rng.standard_normal((n, m)) * 10.0 ** rng.integers(-8, 8, (n, m))
    a[::5, 0] = -0.0
    b = rng.standard_normal((m, k))
    assert matmul_rows(a, b).tobytes() == _left_to_right(a, b).tobytes()


def test_a_rows_result_does_not_depend_on_the_rows_around_it():
    rng = np.random.default_rng(1)
    a, b = rng.standard_normal((20_000, 9)), rng.standard_normal((9, 4))
    whole = matmul_rows(a, b)
    for cut in (7, 8191, 8193):  # the kernel's own blocks are 8192 rows
        parts = np.concatenate([matmul_rows(a[s:s + cut], b) for s in range(0, a.shape[0], cut)])
        assert parts.tobytes() == whole.tobytes()
    ones = np.concatenate([matmul_rows(a[s:s + 1], b) for s in range(300)])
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
