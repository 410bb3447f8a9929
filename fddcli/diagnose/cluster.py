"""Sub-events and super events by k-means clustering (thesis 5.2.4.3.2, 6.3.2).

Kernels over numpy arrays (float64, samples on the first axis):

* :func:`kmeans` — Lloyd's algorithm from ``k`` random samples (steps 1-4 of
  5.2.4.3.2, eq 5-15), repeated from ``restarts`` seeded starting points,
  keeping the run with the lowest sum-of-squares cost ``J`` (eq 5-14);
* :func:`sub_event_memberships` — a sample's memberships in the sub-events
  (the cluster centres) from its Euclidean distances to them, "those which
  are too small set to zero, the remaining normalised among themselves"
  (6.3.2.2);
* :func:`super_event_memberships` — a super event is a sequence of the last
  ``N`` sub-events; its membership is the product of those sub-event
  memberships, small ones zeroed and the rest normalised (6.3.2.2).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class KMeansResult:
    """The best of several k-means runs.

    Attributes
    ----------
    centres : (k, n) float64
    labels : (m,) int64 — nearest centre of each sample
    cost : float — ``J`` of eq 5-14
    costs : (restarts,) float64 — ``J`` of every run, in run order
    """

    centres: np.ndarray
    labels: np.ndarray
    cost: float
    costs: np.ndarray


def squared_distances(x: np.ndarray, c: np.ndarray) -> np.ndarray:
    """``||x_j - c_i||^2`` for every sample and centre: x (m, n), c (k, n) -> (m, k), never negative."""
    # computed as (k, m) and returned transposed: numpy broadcasts a (1, m) row over k rows much
    # faster than a (m, 1) column over k columns; the same operations, so the same bits
    d = (x @ c.T).T * -2.0
    d += (x * x).sum(axis=1)[None, :]
    d += (c * c).sum(axis=1)[:, None]
    return np.maximum(d, 0.0, out=d).T


def _lloyd(x: np.ndarray, centres: np.ndarray, max_iter: int) -> tuple[np.ndarray, np.ndarray, float]:
    """One k-means run (5.2.4.3.2 steps 2-4) from the given centres."""
    k = centres.shape[0]
    labels = np.full(x.shape[0], -1)
    for _ in range(max_iter):
        new = np.argmin(squared_distances(x, centres), axis=1)
        if np.array_equal(new, labels):
            break
        labels = new
        counts = np.bincount(labels, minlength=k)
        sums = np.stack([np.bincount(labels, weights=x[:, d], minlength=k) for d in range(x.shape[1])], axis=1)
        # eq 5-15: the centre is the mean of its samples; an emptied cluster keeps its centre
        keep = counts > 0
        centres = centres.copy()
        centres[keep] = sums[keep] / counts[keep, None]
    cost = float(((x - centres[labels]) ** 2).sum())
    return centres, labels, cost


def kmeans(x: np.ndarray, k: int, restarts: int = 10, seed: int = 0, max_iter: int = 300) -> KMeansResult:
    """k-means with seeded restarts, keeping the lowest ``J`` (eq 5-14).

    Parameters
    ----------
    x : (m, n) float64
        Samples (here residual vectors).
    k : int
        Number of centres, ``1 <= k <= m``; ``k`` distinct samples start each run.
    restarts : int
        Number of runs from different random starting points.
    seed : int
        Seed of ``numpy.random.default_rng``; the same seed gives the same result.
    max_iter : int
        Iteration cap of each run.

    Returns
    -------
    KMeansResult
    """
    x = np.asarray(x, np.float64)
    m = x.shape[0]
    if not 1 <= k <= m:
        raise ValueError(f"k-means needs 1 <= k <= {m} (the number of samples), but found k = {k}")
    rng = np.random.default_rng(seed)
    runs = [_lloyd(x, x[rng.choice(m, size=k, replace=False)], max_iter) for _ in range(restarts)]
    centres, labels, cost = min(runs, key=lambda run: run[2])  # the first of equal costs, as before
    return KMeansResult(centres, labels.astype(np.int64), cost, np.asarray([run[2] for run in runs]))


def cost_curve(x: np.ndarray, ks, restarts: int = 10, seed: int = 0) -> np.ndarray:
    """Lowest ``J`` (eq 5-14) for each ``k`` in ``ks``, as the thesis examined it to choose 101 centres."""
    return np.asarray([kmeans(x, int(k), restarts, seed).cost for k in ks])


def elbow(ks, costs) -> int:
    """The ``k`` of the cost curve's knee: the point farthest from the chord joining its ends.

    Both axes are scaled to [0, 1] first, so the choice does not depend on units.
    """
    ks = np.asarray(ks, np.float64)
    j = np.asarray(costs, np.float64)
    if ks.size <= 2:
        return int(ks[-1])
    u = (ks - ks[0]) / (ks[-1] - ks[0])
    span = j[0] - j[-1]
    v = (j - j[-1]) / span if span > 0 else np.zeros_like(j)
    # distance from (u, v) to the line through (0, 1) and (1, 0)
    return int(ks[np.argmax(np.abs(u + v - 1.0))])


def sub_event_memberships(x: np.ndarray, centres: np.ndarray, cut: float = 0.05) -> np.ndarray:
    """Sub-event memberships from Euclidean distances to the centres (6.3.2.2).

    ``mu_c = (1 / d_c^2) / sum_j (1 / d_j^2)`` (the fuzzy c-means membership
    with exponent 2), then memberships below ``cut`` times the sample's
    largest are set to zero and the rest normalised to sum 1.  A sample on a
    centre belongs to it alone.

    Parameters
    ----------
    x : (T, n) float64
    centres : (K, n) float64
    cut : float
        Relative level below which a membership is "too small", in [0, 1).

    Returns
    -------
    (T, K) float64, rows summing to 1
    """
    from ..compile.rowwise import sqdist_rows, sum_rows

    # row-wise kernels: a sample's memberships never depend on the samples around it, so an
    # on-line run in chunks gives the single pass bit for bit (fddcli.compile.rowwise)
    d2 = sqdist_rows(x, centres)
    dmin = d2.min(axis=1, keepdims=True)
    scale = np.where(dmin > 0, dmin, 1.0)
    # inverse squared distance relative to the nearest centre (1 at the nearest), exact zeros handled
    with np.errstate(divide="ignore"):
        w = np.where(dmin > 0, scale / np.where(d2 > 0, d2, np.inf), (d2 == 0).astype(np.float64))
    w = np.where(w >= cut * w.max(axis=1, keepdims=True), w, 0.0)
    return w / sum_rows(w)[:, None]


def super_event_memberships(sub: np.ndarray, sequences: np.ndarray, cut: float = 0.01,
                            start: int = 0, spacing: int = 1) -> np.ndarray:
    """Super-event memberships: products over the last ``N`` sub-events (6.3.2.2).

    ``mu_s(t) = prod_{j=0}^{N-1} mu_{seq_s[N-1-j]}(t - j h)`` — the last element
    of a sequence is the newest sub-event, ``h`` the ``spacing`` (samples
    between two sub-events of a sequence, so a super event spans
    ``(N - 1) h + 1`` samples).  Per sample, products below ``cut`` times the
    largest are set to zero and the rest normalised to sum 1; a sample where
    no super event matches (or that has less than the span of history since
    ``start``) gets all zeros.

    Parameters
    ----------
    sub : (T, K) float64
        Sub-event memberships (:func:`sub_event_memberships`).
    sequences : (Z, N) int64
        Sub-event index sequences of the super events, oldest first.
    cut : float
        Relative level below which a super event is "too small".
    start : int
        First sample of the history (e.g. the detection time).
    spacing : int
        Samples between consecutive sub-events of a sequence (1: adjacent samples).

    Returns
    -------
    (T, Z) float64
    """
    sub = np.asarray(sub, np.float64)
    seq = np.asarray(sequences, np.int64)
    T = sub.shape[0]
    Z, N = seq.shape
    from ..compile.rowwise import sum_rows

    h = int(spacing)
    out = np.zeros((T, Z))
    first = start + (N - 1) * h
    if first >= T or Z == 0:
        return out
    # blocks of time bound the (block, Z) temporaries; within a block, one gather per sequence position
    block = max(1, (1 << 22) // max(Z, 1))
    for b0 in range(first, T, block):
        b1 = min(T, b0 + block)
        prod = np.ones((b1 - b0, Z))
        for j in range(N):
            prod *= sub[b0 - j * h:b1 - j * h][:, seq[:, N - 1 - j]]
        top = prod.max(axis=1, keepdims=True)
        prod = np.where((prod >= cut * top) & (top > 0), prod, 0.0)
        total = sum_rows(prod)[:, None]
        out[b0:b1] = np.divide(prod, total, out=np.zeros_like(prod), where=total > 0)
    return out


__all__ = ["KMeansResult", "cost_curve", "elbow", "kmeans", "squared_distances", "sub_event_memberships",
           "super_event_memberships"]
