"""Fuzzy observability (eqs 4-29, 4-31) and sampled αβ-observability / γδ-diagnosability.

The FO degree of a state vector q is 1 - (q ∘ W(q) ∘ qᵀ) / (q ∘ qᵀ) with the
dissimilarity matrix W_ij = max(q_i, q_j) for i ≠ j and W_ii = 0 (eq 4-29).
:func:`fo_reference` builds W per row and composes; :func:`fuzzy_observability`
evaluates the same expression in closed form (derived in its docstring), which
is what makes a million rows take a tenth of a second.

Definitions 4.7 and 5.5 quantify over all state pairs and event trajectories;
:func:`alpha_beta` estimates them by seeded sampling (see docs/des.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..compile.stream import StreamOptions
from ..errors import DataError, Named, OptionError, UsageError, at_least_one
from .evolve import Composition, compose, one_of, tnorm
from .results import AlphaBeta, AlphaBetaRow, GammaDelta, GammaDeltaRow, SiteGammaDelta

#: what an all-zero row (FO undefined) gives: a DataError, or NaN
Empty = Literal["error", "nan"]
#: the α (or γ) levels of a sampled table
LEVELS = (0.5, 0.8, 0.9, 0.99, 1)


def levels(value, param: str) -> tuple[float, ...]:
    """Levels in [0, 1] from a sequence or 'L1,L2' text; OptionError naming ``param`` otherwise."""
    try:
        vals = tuple(float(t) for t in (value.split(",") if isinstance(value, str) else value) if str(t).strip())
    except (TypeError, ValueError):
        raise OptionError(f"expected comma-separated numbers, but found '{value}'", param) from None
    if not vals or any(not 0.0 <= v <= 1.0 for v in vals):
        raise OptionError(f"expected levels in [0, 1], but found '{value}'", param)
    return vals


@dataclass(frozen=True, kw_only=True)
class ObservabilityOptions(StreamOptions):
    """``fdd observability`` over a state table (see :func:`fddcli.api.observability`), checked where made."""

    places: tuple[str, ...] | None = None
    composition: Composition = "max-min"
    threshold: float = 0.5
    empty: Empty = "error"

    def __post_init__(self):
        one_of(self.empty, Empty, "empty")
        one_of(self.composition, Composition, "composition")
        if not 0.0 <= self.threshold <= 1.0:
            raise OptionError(f"expected a level in [0, 1], but found '{self.threshold}'", "threshold")
        super().__post_init__()
        object.__setattr__(self, "places", tuple(self.places) if self.places else None)


@dataclass(frozen=True, kw_only=True)
class AlphaBetaOptions:
    """How αβ-observability is sampled (see :func:`fddcli.api.alpha_beta`), checked where made."""

    composition: Composition | None = None
    horizon: int = 10
    alphas: tuple[float, ...] = LEVELS
    samples: int = 4000
    seed: int = 0
    at_initial: bool = False

    def __post_init__(self):
        if self.composition is not None:
            one_of(self.composition, Composition, "composition")
        object.__setattr__(self, "alphas", levels(self.alphas, "alphas"))
        at_least_one(self, "horizon", "samples")


def dissimilarity(q: np.ndarray) -> np.ndarray:
    """Dissimilarity matrix W(q) (eq 4-29): W_ij = max(q_i, q_j) for i ≠ j, W_ii = 0.

    Parameters
    ----------
    q : ndarray, shape (N, n)

    Returns
    -------
    ndarray, shape (N, n, n)
    """
    w = np.maximum(q[:, :, None], q[:, None, :])
    idx = np.arange(q.shape[1])
    w[:, idx, idx] = 0.0
    return w


def fo_reference(q: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """Fuzzy observability degree (eq 4-31), composed literally from W(q) of eq 4-29.

    Parameters
    ----------
    q : ndarray, shape (N, n)

    Returns
    -------
    ndarray, shape (N,)
        NaN where q ∘ qᵀ = 0 (an all-zero row).
    """
    qr = q[:, None, :]
    qc = q[:, :, None]
    num = compose(compose(qr, dissimilarity(q), composition), qc, composition)[:, 0, 0]
    den = compose(qr, qc, composition)[:, 0, 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, 1.0 - num / np.where(den > 0, den, 1.0), np.nan)


#: rows per block of :func:`_top_two` (a block's columns stay in the CPU cache)
_BLOCK = 32768


def _top_two(q: np.ndarray, top: np.ndarray, second: np.ndarray) -> None:
    """The largest and second-largest of each row of q (n, >= 2) into ``top`` and ``second``.

    One sweep over the places, a contiguous column at a time; picks, not arithmetic, so
    exactly the values a sort of the row would give (np.partition is 2.5x slower here).
    """
    cols = np.ascontiguousarray(q.T)
    np.maximum(cols[0], cols[1], out=top)
    np.minimum(cols[0], cols[1], out=second)
    low = np.empty_like(top)
    for c in cols[2:]:
        np.minimum(top, c, out=low)
        np.maximum(second, low, out=second)
        np.maximum(top, c, out=top)


def fuzzy_observability(q: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """Fuzzy observability degree FO(q, W(q)) (eq 4-31), vectorised over rows.

    With q₁ ≥ q₂ the two largest memberships of a row:

    * max-min: q ∘ qᵀ = q₁ and q ∘ W ∘ qᵀ = max_{i≠j} min(q_i, max(q_i, q_j), q_j)
      = max_{i≠j} min(q_i, q_j) = q₂, so FO = 1 - q₂ / q₁;
    * max-product: q ∘ qᵀ = q₁² and q ∘ W ∘ qᵀ = max_{i≠j} q_i q_j max(q_i, q_j)
      = q₁² q₂, so FO = 1 - q₂.

    Parameters
    ----------
    q : ndarray, shape (N, n)
        Place memberships in [0, 1].
    composition : {'max-min', 'max-product'}

    Returns
    -------
    ndarray, shape (N,)
        FO in [0, 1]; NaN for an all-zero row (FO is undefined there).
        Equal to :func:`fo_reference`.
    """
    q = np.asarray(q, dtype=np.float64)
    if q.shape[1] == 1:
        top, second = q[:, 0], np.zeros(len(q))
    else:
        top, second = np.empty(len(q)), np.empty(len(q))
        for lo in range(0, len(q), _BLOCK):
            _top_two(q[lo:lo + _BLOCK], top[lo:lo + _BLOCK], second[lo:lo + _BLOCK])
    with np.errstate(invalid="ignore", divide="ignore"):
        if composition == "max-min":
            fo = 1.0 - second / top
        else:
            fo = 1.0 - second
    return np.where(top > 0, fo, np.nan)


def event_outputs(traj: np.ndarray, mu: np.ndarray, structure: np.ndarray, observable: np.ndarray,
                  composition: str = "max-min") -> np.ndarray:
    """Output h̄(q, e) of an FDES: the degree to which each observable event fires.

    h̄_e(t) = T(μ_e(t), max_i T(q_i(t), r_{e,i})) with r_{e,i} = max_j F_e[i, j] the degree to
    which event e is enabled in place i: an event is observed only as far as the current state
    lets it occur (our reading of Definition 4.2's h̄; see docs/des.md).

    Parameters
    ----------
    traj : ndarray, shape (B, T + 1, n)
    mu : ndarray, shape (B, T, m)
    structure : ndarray, shape (m, n, n)
    observable : ndarray of bool, shape (m,)

    Returns
    -------
    ndarray, shape (B, T, m_observable)
    """
    enabled = structure.max(axis=2)[observable]                                   # (mo, n)
    reach = tnorm(traj[:, :-1, None, :], enabled[None, None], composition).max(axis=-1)  # (B, T, mo)
    return tnorm(mu[:, :, observable], reach, composition)


def sample_events(rng, batch: int, horizon: int, m: int, crisp: bool) -> np.ndarray:
    """Random event memberships, shape (batch, horizon, m): one-hot rows for a crisp model,
    otherwise Dirichlet(1) rows (memberships summing to one, as in Figure 4.6)."""
    if crisp:
        out = np.zeros((batch, horizon, m))
        k = rng.integers(0, m, size=(batch, horizon))
        np.put_along_axis(out, k[..., None], 1.0, axis=2)
        return out
    return rng.dirichlet(np.ones(m), size=(batch, horizon))


def sample_pairs(rng, batch: int, n: int, at: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """State pairs (q, y), each of shape (batch, n).

    q is uniform on [0, 1]^n (or the given state ``at``); half of the partners y are independent
    uniform states, the other half perturb a random subset of q's places by a log-uniform radius,
    so that pairs differing only in places the outputs cannot see are sampled too.
    """
    q = np.broadcast_to(at, (batch, n)).copy() if at is not None else rng.random((batch, n))
    y = rng.random((batch, n))
    near = rng.random(batch) < 0.5
    radius = 10.0 ** rng.uniform(-3, 0, size=(batch, 1))
    subset = rng.random((batch, n)) < 0.5
    pert = np.clip(q + subset * radius * rng.uniform(-1, 1, size=(batch, n)), 0.0, 1.0)
    y[near] = pert[near]
    return q, y


def alpha_beta(simulate, structure: np.ndarray, observable: np.ndarray, levels, sampling, *, crisp: bool = False,
               composition: str = "max-min", at: np.ndarray | None = None,
               places: np.ndarray | None = None) -> list[tuple[float, float, int]]:
    """Smallest β for each α in Definition 4.7 (or δ for each γ in Definition 5.5), by sampling:
    (α, β, admitted pairs) per level.

    For each sampled pair (q, y) and a shared event trajectory e over ``horizon`` steps:
    dh = max_t ||h̄(Φ(q,e,t)) - h̄(Φ(y,e,t))||∞ and dq = max_t ||Φ(q,e,t) - Φ(y,e,t)||∞ over the
    selected ``places`` (all places for αβ, the fault places for γδ).  β(α) is the largest dq among
    the pairs with dh ≤ 1 - α (0 when no pair qualifies): a larger α admits fewer pairs, so β can
    only fall as α rises.

    Parameters
    ----------
    simulate : callable (q0 (B, n), mu (B, T, m)) -> (B, T + 1, n)
    structure : ndarray, shape (m, n, n)
    observable : ndarray of bool, shape (m,)
    levels : sequence of float in [0, 1]
    sampling : AlphaBetaOptions or fddcli.api.des.DiagnosabilityOptions (``horizon``, ``samples``, ``seed``)
    places : ndarray of bool, shape (n,), optional
    """
    horizon, samples = sampling.horizon, sampling.samples
    rng = np.random.default_rng(sampling.seed)
    m, n, _ = structure.shape
    q, y = sample_pairs(rng, samples, n, at)
    mu = sample_events(rng, samples, horizon, m, crisp)
    tq = simulate(q, mu)
    ty = simulate(y, mu)
    if observable.any():
        hq = event_outputs(tq, mu, structure, observable, composition)
        hy = event_outputs(ty, mu, structure, observable, composition)
        dh = np.abs(hq - hy).max(axis=(1, 2))
    else:
        dh = np.zeros(samples)
    sel = np.ones(n, bool) if places is None else places
    dq = np.abs(tq - ty)[:, :, sel].max(axis=(1, 2))
    rows = []
    for a in levels:
        ok = dh <= (1.0 - a) + 1e-12
        rows.append((float(a), float(dq[ok].max()) if ok.any() else 0.0, int(ok.sum())))
    return rows


def alpha_beta_table(auto, options: AlphaBetaOptions) -> AlphaBeta:
    """αβ-observability (Definition 4.7) of a model, sampled as ``options`` say (``fdd observability --model``)."""
    from .run import simulate

    composition = options.composition or auto.composition
    rows = alpha_beta(lambda q, mu: simulate(auto, q, mu), auto.structure, auto.observable, options.alphas, options,
                      crisp=auto.kind == "des", composition=composition,
                      at=auto.initial if options.at_initial else None)
    return AlphaBeta(model=auto.name, composition=composition, horizon=options.horizon, samples=options.samples,
                     seed=options.seed, table=[AlphaBetaRow(alpha=a, beta=b, pairs=k) for a, b, k in rows])


def gamma_delta_table(auto, options, sites=None) -> GammaDelta:
    """A fuzzy model's γ → δ table (Definition 5.5), sampled as ``options`` (DiagnosabilityOptions) say;
    with sites, each site's table from the same samples, using the outputs of its events only.

    The pairs Definition 5.5 compares share one event sequence, so "every site confused" is "confused
    on the union of the sites' events": the decentralised table is the central one of that union, not a
    per-site choice of normal strings. The degree is 1 − δ at γ = 1 (None without that level).
    """
    from .run import simulate

    if not auto.fault_places.any():
        raise UsageError("the fuzzy model marks no fault place; mark places with 'fault: true'")

    def table(observable):
        rows = alpha_beta(lambda q, mu: simulate(auto, q, mu), auto.structure, observable, options.gammas, options,
                          composition=auto.composition, places=auto.fault_places)
        at_one = [b for a, b, _ in rows if a == 1.0]
        return [GammaDeltaRow(gamma=a, delta=b, pairs=k) for a, b, k in rows], (1.0 - at_one[0] if at_one else None)

    rows, degree = table(auto.observable)
    extra = {}
    if sites:
        from .codiagnosability import site_bits

        named = {str(n): tuple(e) for n, e in sites.items()}
        site_bits(auto, named)    # unknown or unobservable events are refused
        extra["sites"] = {name: SiteGammaDelta(events=list(events), table=r, degree=d)
                          for name, events in named.items()
                          for r, d in (table(np.array([e in events for e in auto.events])),)}
    return GammaDelta(model=auto.name, composition=auto.composition, horizon=options.horizon, samples=options.samples,
                      seed=options.seed,
                      fault_places=[p for p, f in zip(auto.places, auto.fault_places) if f],
                      table=rows, degree=degree, **extra)


class ObservabilityStream:
    """Fuzzy observability (eq 4-31) of consecutive chunks of one state table, and its summary.

    :meth:`push` a chunk (a :class:`fddcli.data.Table` whose columns other than ``time`` and
    ``step`` are places, or ``places``), get its FO per row; :meth:`summary` gives composition,
    rows, places, min/mean/max, the rows below ``threshold`` and the undefined rows (file rows,
    the first 1000 of each), as :class:`ObservabilityOptions` say. Eq 4-31 is row-wise, so any
    chunking gives the single-pass result: :func:`run_observability` pushes every chunk of a file,
    or a whole table once.
    """

    def __init__(self, options: ObservabilityOptions):
        self.names = list(options.places) if options.places else None
        self.composition, self.empty, self.threshold = options.composition, options.empty, options.threshold
        self.rows, self.defined, self.n_below = 0, 0, 0
        self.lo, self.hi, self.sums = np.inf, -np.inf, []
        self.below: list[int] = []
        self.undefined: list[int] = []

    def push(self, chunk) -> np.ndarray:
        """FO of each row of ``chunk``, shape (rows,); DataError for a membership outside [0, 1]
        and, unless ``empty='nan'``, for a row of zeros."""
        if self.names is None:
            self.names = [c for c in chunk.columns if c not in ("time", "step")]
        names = self.names
        q = chunk.select(names)
        bad = np.argwhere((q < 0) | (q > 1)) if q.size and (q.min() < 0 or q.max() > 1) else ()
        if len(bad):
            r, c = bad[0]
            raise DataError(f"membership '{q[r, c]:g}' of place '{names[c]}' is outside [0, 1]", chunk.file,
                            chunk.row_of(int(r)), chunk.columns.index(names[c]) + 1)
        fo = fuzzy_observability(q, self.composition)
        nan_rows = np.flatnonzero(np.isnan(fo))
        if len(nan_rows) and self.empty == "error":
            raise DataError(Named("every place has membership 0, so FO is undefined (eq 4-31 divides by q∘qᵀ = "
                                  "0); pass '{empty} nan' to write NaN", "empty"),
                            chunk.file, chunk.row_of(int(nan_rows[0])))
        ok = ~np.isnan(fo)
        if ok.any():
            self.lo, self.hi = min(self.lo, float(fo[ok].min())), max(self.hi, float(fo[ok].max()))
            self.sums.append(math.fsum(fo[ok].tolist()))
            self.defined += int(ok.sum())
        low = np.flatnonzero(ok & (fo < self.threshold))
        self.n_below += len(low)
        self.below += [chunk.row_of(int(r)) for r in low[:max(0, 1000 - len(self.below))]]
        self.undefined += [chunk.row_of(int(r)) for r in nan_rows[:max(0, 1000 - len(self.undefined))]]
        self.rows += len(fo)
        return fo

    def summary(self) -> dict:
        """The fields of :class:`fddcli.des.results.Observability` but its arrays."""
        defined = self.defined
        return {"composition": self.composition, "rows": self.rows, "places": self.names,
                "min": self.lo if defined else None, "mean": math.fsum(self.sums) / defined if defined else None,
                "max": self.hi if defined else None, "threshold": self.threshold, "below_threshold": self.n_below,
                "rows_below": self.below, "undefined_rows": self.undefined}


def run_observability(chunks, output, options: ObservabilityOptions):
    """Fuzzy observability (eq 4-31) of every row of consecutive tables ``chunks`` (one: the in-memory run),
    writing ``time`` (when the input has it) and ``fo`` to ``output`` (``-``: stdout; ``False``: nothing).
    Returns :meth:`ObservabilityStream.summary`, the last chunk's FO per row and the chunk."""
    stream = ObservabilityStream(options)
    fo = chunk = None
    with options.writer(output) as write:
        for chunk in chunks:
            fo = stream.push(chunk)
            if "time" in chunk.columns:
                write(["time", "fo"], np.column_stack([chunk.column("time"), fo]))
            else:
                write(["fo"], fo[:, None])
    return stream.summary(), fo, chunk
