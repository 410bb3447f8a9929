"""Event generator (sections 5.2.4, 6.2.1, 6.2.2): residuals -> fuzzy events.

Each event source (an analytic residual or a heuristic observation column)
is normalised by its nominal value into [-1, 1] (section 6.2.1: "the
difference is normalized with respect to the nominal motor variables"),
fuzzified into its labels (e.g. ZR, SR, MR, BR), and the combined events are
the product alphabet of the labels: with two residuals of four labels each
there are 16 events, the first source varying fastest (Table 6.1: e = ZR/ZR,
f = SR/ZR, ..., u = BR/BR).  An event's membership is the t-norm (product or
min) of its label memberships.  Heuristic events (5.2.4.2) are sources whose
column already holds the operator's graded observation.
"""
from __future__ import annotations

import itertools

import numpy as np

#: Table 6.1's event names (no 'q'): 2 residuals x 4 labels, speed label fastest
TABLE_6_1_EVENTS = ("e", "f", "g", "h", "i", "j", "k", "l", "m", "n", "o", "p", "r", "s", "t", "u")


def normalise(values: np.ndarray, nominal: np.ndarray, magnitude: np.ndarray | None = None) -> np.ndarray:
    """Residuals divided by their nominal values and clipped to [-1, 1] (section 6.2.1).

    Parameters
    ----------
    values : (T, S) float64
        Raw residuals (or heuristic values), one column per source.
    nominal : (S,) float64
        Positive nominal value per source.
    magnitude : (S,) bool, optional
        Sources whose absolute value is used (then the result is in [0, 1]).

    Returns
    -------
    (T, S) float64
    """
    r = np.clip(np.asarray(values, np.float64) / np.asarray(nominal, np.float64), -1.0, 1.0)
    if magnitude is not None and np.any(magnitude):
        r = np.where(np.asarray(magnitude, bool), np.abs(r), r)
    return r


def fuzzify(values: np.ndarray, labels: list[list[tuple[str, list[float]]]]) -> list[np.ndarray]:
    """Label memberships of each source.

    Parameters
    ----------
    values : (T, S) float64
        Normalised source values.
    labels : list over sources of [(shape, params), ...]
        Each source's labelled fuzzy sets in order.

    Returns
    -------
    list of (T, L_s) float64
        Memberships of source s in each of its labels.
    """
    from ..compile.membership import evaluate

    return [np.stack([evaluate(shape, params, values[:, s]) for shape, params in labs], axis=1)
            for s, labs in enumerate(labels)]


def product_alphabet(memberships: list[np.ndarray], tnorm: str = "product") -> np.ndarray:
    """Combined event memberships over the product of the sources' labels (Table 6.1).

    ``mu_e(t) = T(mu_{1,l1}(t), ..., mu_{S,lS}(t))`` for the event
    ``e = (l1, ..., lS)``, the first source's label varying fastest.

    Parameters
    ----------
    memberships : list of (T, L_s) float64
        Per-source label memberships (from :func:`fuzzify`).
    tnorm : {"product", "min"}

    Returns
    -------
    (T, prod L_s) float64
    """
    out = memberships[0]
    for m in memberships[1:]:
        # new source varies slower: index = i_prev + L_prev * i_new
        a = out[:, None, :]
        b = m[:, :, None]
        out = (a * b if tnorm == "product" else np.minimum(a, b)).reshape(out.shape[0], -1)
    return out


def alphabet_names(label_names: list[list[str]]) -> list[str]:
    """Event names of the product alphabet: ``l1_l2_...`` (first source fastest)."""
    combos = itertools.product(*reversed(label_names))
    return ["_".join(reversed(c)) for c in combos]


__all__ = ["TABLE_6_1_EVENTS", "alphabet_names", "fuzzify", "normalise", "product_alphabet"]
