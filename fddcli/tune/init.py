"""A first Sugeno rule base from data: grid partition (MATLAB ``genfis`` 'GridPartition') or fuzzy c-means.

``grid:N[,SHAPE]`` gives every input N membership functions of SHAPE spread
evenly over the data's range (``gbellmf``: centres ``linspace(lo, hi, N)``,
``a = (hi - lo) / (2N - 2)``, ``b = 2``, as ``genfis1``; ``gaussmf`` and
``trimf`` cross at 0.5 at the midpoints between centres) and one rule per
combination, N**inputs rules, each with its own linear consequent.
``clusters:K`` runs fuzzy c-means (scikit-fuzzy's ``cmeans``, m = 2) on the
inputs and targets scaled to [0, 1] and makes one rule per cluster: a
``gaussmf`` per input centred on the cluster with the cluster's fuzzy-weighted
spread (MATLAB ``genfis`` 'FCMClustering').  The consequents start at 0 and
are solved by least squares before any tuning (:mod:`fddcli.tune.lse`).
Inference is MATLAB ``genfis``'s: AND ``prod``, OR ``probor``, ``wtaver``.
"""
from __future__ import annotations

import itertools
import math
import re

import numpy as np

from ..errors import Named, UsageError

#: the most rules a grid partition may make
MAX_RULES = 1024
SHAPES = ("gbellmf", "gaussmf", "trimf")
_INIT = re.compile(r"(grid):([0-9]+)(?:,([a-z0-9]+))?$|(clusters):([0-9]+)$")


def parse_init(text: str) -> tuple[str, int, str]:
    """``grid:N[,SHAPE]`` or ``clusters:K`` as ``(kind, count, shape)``; UsageError otherwise."""
    m = _INIT.match(text.strip())
    if not m:
        raise UsageError(Named(f"{{init}}: expected 'grid:N[,SHAPE]' or 'clusters:K', but found '{text}'", "init"))
    if m.group(1):
        n, shape = int(m.group(2)), m.group(3) or "gbellmf"
        if shape not in SHAPES:
            raise UsageError(Named(f"{{init}}: the grid shape must be one of {', '.join(SHAPES)}, but found '{shape}'",
                                   "init"))
        if n < 2:
            raise UsageError(Named(f"{{init}}: a grid needs at least 2 membership functions per input, but found {n}",
                                   "init"))
        return "grid", n, shape
    k = int(m.group(5))
    if k < 2:
        raise UsageError(Named(f"{{init}}: clustering needs at least 2 clusters, but found {k}", "init"))
    return "clusters", k, "gaussmf"


def _range(col: np.ndarray) -> tuple[float, float]:
    lo, hi = float(col.min()), float(col.max())
    if not hi > lo:  # a constant column still needs a range lo < hi
        pad = max(abs(lo), 1.0) * 1e-6
        lo, hi = lo - pad, hi + pad
    return lo, hi


def _grid_terms(shape: str, n: int, lo: float, hi: float) -> list[dict]:
    centres = np.linspace(lo, hi, n)
    step = (hi - lo) / (n - 1)
    out = []
    for j, c in enumerate(centres):
        if shape == "gbellmf":
            p = [step / 2.0, 2.0, c]
        elif shape == "gaussmf":
            p = [step / 2.0 / math.sqrt(2.0 * math.log(2.0)), c]
        else:
            p = [c - step, c, c + step]
        out.append({"name": f"mf{j + 1}", "mf": shape, "params": [float(v) for v in p]})
    return out


def initial_system(spec: str, X: np.ndarray, y: np.ndarray, input_names, output_name: str, seed: int = 0) -> dict:
    """The plain tree of a ``kind: fuzzy`` spec holding the initial system ``tuned``.

    Parameters
    ----------
    spec : str
        ``grid:N[,SHAPE]`` or ``clusters:K``.
    X : (n, N) float64
        Inputs.
    y : (n,) float64
        The target of the one output.
    input_names : sequence of str
        Names of the input variables (the data columns).
    output_name : str
        Name of the output variable.
    seed : int
        Seed of the c-means start.

    Raises
    ------
    UsageError
        A grid of more than :data:`MAX_RULES` rules (with what to do instead).
    """
    kind, count, shape = parse_init(spec)
    N = X.shape[1]
    ranges = [_range(X[:, i]) for i in range(N)]
    out_range = _range(y)
    if kind == "grid":
        n_rules = count ** N
        if n_rules > MAX_RULES:
            raise UsageError(Named(f"{{init}} {spec}: a grid of {count} membership functions over {N} inputs makes "
                                   f"{n_rules} rules, more than the {MAX_RULES} fdd tunes; give fewer per input "
                                   f"(grid:{max(2, int(MAX_RULES ** (1.0 / N)))}), fewer {{inputs}}, or {{init}} "
                                   "clusters:K (K rules)", "init", "inputs"))
        inputs = [{"name": nm, "range": list(r), "terms": _grid_terms(shape, count, *r)}
                  for nm, r in zip(input_names, ranges)]
        combos = list(itertools.product(range(1, count + 1), repeat=N))
    else:
        inputs, combos = _clusters(X, y, count, seed, input_names, ranges, out_range)
    terms = [{"name": f"rule{k + 1}", "mf": "linear", "params": [0.0] * (N + 1)} for k in range(len(combos))]
    rules = [" ".join(str(j) for j in combo) + f", {k + 1} (1) : 1" for k, combo in enumerate(combos)]
    output = {"name": output_name, "range": list(out_range), "terms": terms}
    system = {"type": "sugeno", "and": "prod", "or": "probor", "implication": "prod", "aggregation": "sum",
              "defuzzification": "wtaver", "notation": "native", "inputs": inputs, "outputs": [output], "rules": rules}
    return {"fdd": 1, "kind": "fuzzy", "name": "tuned", "systems": {"tuned": system}}


def _clusters(X, y, k, seed, names, ranges, out_range):
    from skfuzzy.cluster import cmeans

    data = np.concatenate([X, y[:, None]], axis=1)
    lo = np.array([r[0] for r in ranges] + [out_range[0]])
    span = np.array([r[1] - r[0] for r in ranges] + [out_range[1] - out_range[0]])
    z = (data - lo) / span
    centres, u, *_ = cmeans(z.T, k, 2.0, error=1e-6, maxiter=1000, seed=seed)
    um = u ** 2.0
    inputs = []
    for i, (nm, (a, b)) in enumerate(zip(names, ranges)):
        terms = []
        for c in range(k):
            centre = centres[c, i]
            spread = math.sqrt(float((um[c] * (z[:, i] - centre) ** 2).sum() / um[c].sum()))
            sigma = max(spread, 1e-3) * (b - a)
            terms.append({"name": f"c{c + 1}", "mf": "gaussmf", "params": [sigma, float(a + centre * (b - a))]})
        inputs.append({"name": nm, "range": [a, b], "terms": terms})
    return inputs, [tuple([c + 1] * X.shape[1]) for c in range(k)]
