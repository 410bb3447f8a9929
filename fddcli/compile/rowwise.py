"""Row-wise dense products whose result for a row never depends on the other rows.

BLAS (``a @ b``), ``np.einsum`` and even ``a.sum(axis=1)`` choose kernels, blockings and
summation orders by the shape of the whole array, so one row's result can change in the last
bit with the number of rows computed alongside it. A stream cut into chunks must give the
single-pass result bit for bit (``tests/test_data_stream.py``), so the on-line paths — the PCA
monitor's statistics (eq 2-13) and the sub-event distances (6.3.2.2) — use these loops, which
add the terms of each row left to right starting from 0.0.

:func:`matmul_columns` (the monitor's) is numpy: one elementwise operation per term (elementwise
operations round each element alone, whatever the shape), a loop over the few columns, never
over the rows; bit for bit the compiled loop's result, and ``fdd detect`` then starts without
numba (about 0.6 CPU-s and 100 MB less). The two others are compiled: their caller (the
diagnosers' event generator) runs numba kernels anyway, and there they are faster.
"""
from __future__ import annotations

import functools

import numpy as np


def matmul_columns(at: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(at.T @ b).T`` for at (m, n) holding n rows' terms by column and b (m, k): (k, n), each
    row's sum taken left to right starting from 0.0 (term j of all n rows at once)."""
    acc = np.zeros((b.shape[1], at.shape[1]))
    tmp = np.empty_like(acc)
    for j in range(at.shape[0]):
        np.multiply(b[j][:, None], at[j][None, :], out=tmp)
        acc += tmp
    return acc


@functools.cache
def _kernels() -> dict:
    import numba

    @numba.njit(cache=True, nogil=True)
    def sqdist_rows(x, c):
        n, m = x.shape
        k = c.shape[0]
        out = np.empty((n, k))
        for i in range(n):
            for r in range(k):
                acc = 0.0
                for j in range(m):
                    d = x[i, j] - c[r, j]
                    acc += d * d
                out[i, r] = acc
        return out

    @numba.njit(cache=True, nogil=True)
    def sum_rows(a):
        n, m = a.shape
        out = np.empty(n)
        for i in range(n):
            acc = 0.0
            for j in range(m):
                acc += a[i, j]
            out[i] = acc
        return out

    return {"sqdist_rows": sqdist_rows, "sum_rows": sum_rows}


def sqdist_rows(x: np.ndarray, c: np.ndarray) -> np.ndarray:
    """``||x_i - c_r||^2`` for x (n, m) and c (k, m) -> (n, k), summed left to right."""
    return _kernels()["sqdist_rows"](np.ascontiguousarray(x, np.float64), np.ascontiguousarray(c, np.float64))


def sum_rows(a: np.ndarray) -> np.ndarray:
    """The sum of each row of a (n, m), left to right."""
    return _kernels()["sum_rows"](np.ascontiguousarray(a, np.float64))


__all__ = ["matmul_columns", "sqdist_rows", "sum_rows"]
