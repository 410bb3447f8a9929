"""Rule extraction by a genetic algorithm (thesis 5.2.4.3.1, eqs 5-12, 5-13) and the fitness both methods share.

The antecedents are the super events of the k-means extraction (fdd's
choice: the chromosome of eq 5-12 then codes only the consequents ``R_c``,
one gene per rule and place, ``ceil(log2 L)`` bits selecting one of the
place's ``L`` labels).  The fitness of eq 5-13,

    Fitness = sum_i || f_i^created - f_i^calculated ||^2,

compares the fault vector injected in training (``created``) with the one
the decoded diagnoser computes from the training residuals.  The steps of
5.2.4.3.1: random 0/1 population; fitness; keep the best few (elitism);
roulette-wheel selection (weights ``1 / (1 + Fitness)``); one-point
crossover and bit-flip mutation; repeat; take the best chromosome.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import Named, UsageError


@dataclass(frozen=True, kw_only=True)
class GAOptions:
    """The genetic algorithm's settings (``fdd extract ga``, eqs 5-12, 5-13): ``population`` chromosomes
    for ``generations``, the ``elite`` best kept unchanged each generation, one-point ``crossover``
    probability per pair and bit-flip ``mutation`` probability per bit, the fitness over every
    ``fitness_stride``-th training sample. A bad value raises UsageError naming the parameter."""

    population: int = 30
    generations: int = 40
    elite: int = 2
    crossover: float = 0.8
    mutation: float = 0.01
    fitness_stride: int = 5

    def __post_init__(self):
        if self.elite >= self.population:
            raise UsageError(Named(f"{{elite}} must be smaller than {{population}} ({self.population}), but found "
                                   f"'{self.elite}'", "elite", "population"))


@dataclass(frozen=True, eq=False)
class FitnessData:
    """What eq 5-13 needs, precomputed once: rule firing strengths and the created fault vectors.

    Attributes
    ----------
    strength : (T, R) float64 — firing strength of each rule per training sample (samples where a rule fires)
    created : (T, P) float64 — the injected fault degrees of those samples
    grids : list of (Y,) float64 — each place's output universe
    terms : list of (L_p, Y) float64 — each place's label memberships on its universe
    """

    strength: np.ndarray
    created: np.ndarray
    grids: list
    terms: list


def fitness_data(ex, data, resolution: int = 101, stride: int = 1) -> FitnessData:
    """Firing strengths of the extracted rules on the training residuals (the diagnoser of 6.3.2.2).

    Every ``stride``-th training sample from the onset is used (the healthy
    run from its start); samples where no rule fires are left out, since
    the diagnoser holds its places there.
    """
    from ..compile.membership import evaluate
    from .cluster import sub_event_memberships, super_event_memberships
    from .extract import _terms

    rule_bits = [np.flatnonzero(ex.owner == ti) for ti in ex.rule_types]
    strengths, created = [], []
    for i, r in enumerate(data.residuals):
        sub = sub_event_memberships(r / ex.nominal, ex.centres, ex.sub_cut)
        sup = super_event_memberships(sub, ex.sequences, ex.super_cut, spacing=ex.spacing)
        w = np.stack([sup[:, b].max(axis=1) if b.size else np.zeros(sup.shape[0]) for b in rule_bits], axis=1)
        rows = np.arange(0 if i == 0 else data.onset, w.shape[0], stride)
        rows = rows[w[rows].max(axis=1) > 0]
        strengths.append(w[rows])
        created.append(np.tile(ex.sizes[i], (rows.size, 1)))
    grids, terms = [], []
    for lev in ex.levels:
        tr, (lo, hi) = _terms(lev)
        y = np.linspace(lo, hi, resolution)
        grids.append(y)
        terms.append(np.stack([evaluate("trimf", p, y) for _, p in tr]))
    return FitnessData(np.concatenate(strengths), np.concatenate(created), grids, terms)


def calculated(fd: FitnessData, consequents: np.ndarray) -> np.ndarray:
    """Fault degrees the rules compute: Mamdani min implication, max aggregation, centroid (T, P).

    Parameters
    ----------
    consequents : (R, P) int64, 1-based label per rule and place
    """
    T, P = fd.strength.shape[0], consequents.shape[1]
    out = np.empty((T, P))
    for p in range(P):
        mu = fd.terms[p]
        L = mu.shape[0]
        # strongest rule per label, then the clipped labels' max over the universe
        h = np.stack([np.where(consequents[:, p] == l + 1, fd.strength, 0.0).max(axis=1) for l in range(L)], axis=1)
        agg = np.minimum(h[:, :, None], mu[None, :, :]).max(axis=1)
        mass = agg.sum(axis=1)
        y = fd.grids[p]
        out[:, p] = np.where(mass > 0, (agg @ y) / np.where(mass > 0, mass, 1.0), 0.5 * (y[0] + y[-1]))
    return np.clip(out, 0.0, 1.0)


def fitness(fd: FitnessData, consequents: np.ndarray) -> float:
    """Eq 5-13: the sum over samples of the squared distance between created and calculated fault vectors."""
    return float(((fd.created - calculated(fd, consequents)) ** 2).sum())


@dataclass(frozen=True)
class GAResult:
    """The best chromosome decoded, its fitness and the best fitness of every generation."""

    consequents: np.ndarray
    fitness: float
    history: tuple[float, ...]


def _decode(pop: np.ndarray, R: int, widths: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """Chromosomes (M, bits) -> consequents (M, R, P): each gene's bits, big-endian, modulo the label count."""
    M = pop.shape[0]
    P = widths.size
    out = np.empty((M, R, P), np.int64)
    pos = 0
    for r in range(R):
        for p in range(P):
            w = widths[p]
            v = pop[:, pos:pos + w] @ (1 << np.arange(w - 1, -1, -1))
            out[:, r, p] = v % labels[p] + 1
            pos += w
    return out


def genetic(fd: FitnessData, n_rules: int, labels: list[int], options: GAOptions = GAOptions(), seed: int = 0,
            progress=None) -> GAResult:
    """Search the rule consequents with a genetic algorithm (5.2.4.3.1 steps 1-7).

    Parameters
    ----------
    fd : FitnessData
    n_rules : int
    labels : list of int — number of labels of each place
    options : GAOptions — the sizes and probabilities
    seed : numpy ``default_rng`` seed
    progress : ``progress(generation, generations, best fitness)`` after each generation

    Returns
    -------
    GAResult
    """
    o = options
    rng = np.random.default_rng(seed)
    lab = np.asarray(labels, np.int64)
    widths = np.maximum(1, np.ceil(np.log2(np.maximum(lab, 2))).astype(np.int64))
    bits = int(widths.sum()) * n_rules
    pop = rng.integers(0, 2, size=(o.population, bits), dtype=np.int64)  # step 1
    history = []
    best = (np.inf, None)
    for g in range(o.generations):
        cons = _decode(pop, n_rules, widths, lab)
        fit = np.asarray([fitness(fd, c) for c in cons])  # step 2
        order = np.argsort(fit, kind="stable")
        if fit[order[0]] < best[0]:
            best = (float(fit[order[0]]), cons[order[0]].copy())
        history.append(best[0])
        if progress:
            progress(g, o.generations, best[0])
        stock = pop[order[:o.elite]].copy()  # step 3
        weights = 1.0 / (1.0 + fit)
        parents = pop[rng.choice(o.population, size=o.population - o.elite, p=weights / weights.sum())]  # step 4
        for a in range(0, parents.shape[0] - 1, 2):  # step 5
            if rng.random() < o.crossover:
                cut = int(rng.integers(1, bits)) if bits > 1 else 0
                tail = parents[a, cut:].copy()
                parents[a, cut:] = parents[a + 1, cut:]
                parents[a + 1, cut:] = tail
        flips = rng.random(parents.shape) < o.mutation
        parents = np.where(flips, 1 - parents, parents)
        pop = np.concatenate([stock, parents])
    return GAResult(best[1], best[0], tuple(history))


def with_consequents(ex, consequents: np.ndarray, method: str, settings: dict):
    """A copy of an extraction with other rule consequents."""
    return replace(ex, consequents=np.asarray(consequents, np.int64), method=method,
                   settings={**ex.settings, **settings})


__all__ = ["FitnessData", "GAOptions", "GAResult", "calculated", "fitness", "fitness_data", "genetic", "with_consequents"]
