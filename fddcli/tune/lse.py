"""Sugeno consequents in one least-squares step (Jang 1993, eq. 13-14: the forward pass of the hybrid rule).

With the premises fixed, a Sugeno output is linear in its consequent
parameters: ``y(x) = sum_r wbar_r(x) (a_r . x + b_r)``, ``wbar_r`` the
normalised firing strength (layer 3).  Stacking one row per sample gives the
design matrix ``A``, with the columns ``wbar_r x_1, ..., wbar_r x_N, wbar_r``
of each linear term (``wbar_r`` alone for a constant term); rules that share a
consequent term add their columns.  :func:`solve` returns
``numpy.linalg.lstsq(A, y)``.  Samples no rule fires on are left out (the
output is its range midpoint there, whatever the consequents).
"""
from __future__ import annotations

import numpy as np

from .firing import Structure, firing, memberships, normalised


def design_matrix(system, structure: Structure, X: np.ndarray, w: np.ndarray, o: int):
    """The least-squares problem of output ``o``.

    Parameters
    ----------
    system : fddcli.spec.fuzzy.System
        A Sugeno system.
    structure : Structure
        Its rule structure.
    X : (n, N) float64
        Inputs.
    w : (n, R) float64
        Firing strengths (layer 2).
    o : int
        The output.

    Returns
    -------
    A : (m, P) float64
        One row per sample some rule setting ``o`` fires on.
    columns : list of (term, count)
        The output term each block of columns belongs to and its width.
    fired : (n,) bool
        The samples kept.
    """
    wbar, _, fired = normalised(structure, w, o)
    ones = np.concatenate([X, np.ones((X.shape[0], 1))], axis=1)
    blocks, columns = [], []
    for c, term in enumerate(system.outputs[o].terms):
        rules = [r for r, row in enumerate(structure.rules) if row.cons[o] == c]
        if not rules:
            continue
        s = wbar[:, rules].sum(axis=1)[:, None]
        blocks.append(s if term.mf == "constant" else s * ones)
        columns.append((c, blocks[-1].shape[1]))
    A = np.concatenate(blocks, axis=1) if blocks else np.zeros((X.shape[0], 0))
    return A[fired], columns, fired


def solve(system, structure: Structure, X: np.ndarray, Y: np.ndarray, w: np.ndarray | None = None
          ) -> dict[tuple[int, int], list[float]]:
    """Least-squares consequents of every output: ``{(output, term): params}`` (MATLAB's order, constant last).

    ``Y`` (n, O) holds the targets; ``w`` (n, R), the firing strengths when
    the caller has them.
    """
    if w is None:
        w = firing(structure, memberships(system, structure, X))
    out: dict[tuple[int, int], list[float]] = {}
    for o in range(structure.n_outputs):
        A, columns, fired = design_matrix(system, structure, X, w, o)
        if A.shape[1] == 0 or A.shape[0] == 0:
            continue
        theta = np.linalg.lstsq(A, Y[fired, o], rcond=None)[0]
        at = 0
        for c, k in columns:
            out[(o, c)] = [float(v) for v in theta[at:at + k]]
            at += k
    return out
