"""Max-min / max-product composition and the evolution of DES and FDES (eq 4-1, Examples 4.1-4.5).

With event memberships ``mu`` the weighted transition matrix of event e is
f̄(e) = T(mu_e, F_e) (T the t-norm of the composition: min or product), and the
next state is q_{k+1} = max_e (q_k ∘ f̄(e)) (Example 4.5).  A crisp event
sequence is the special case of one-hot memberships, where this is eq 4-1.

Because a t-norm T (min or product) is monotone and distributes over max,
max_e max_i T(q_i, T(mu_e, F_e[i, j])) = max_i T(q_i, G[i, j]) with
G = max_e T(mu_e, F_e): the compiled evolution collapses the events into one
n x n matrix per step and then takes a single composition.  Both sides round
identically (min/max select an operand; the products are q_i * (mu_e * F)
in either form), so the kernel equals :func:`evolve_reference` exactly.
"""
from __future__ import annotations

from typing import Literal, get_args

import numpy as np

#: how places and transitions compose (eqs 4-4, 4-5)
Composition = Literal["max-min", "max-product"]
COMPOSITION_CODES = {c: k for k, c in enumerate(get_args(Composition))}


def one_of(value, choices, param: str) -> None:
    """OptionError naming ``param`` unless ``value`` is one of the Literal ``choices``."""
    if value not in get_args(choices):
        from ..errors import OptionError

        raise OptionError(f"expected {' or '.join(map(repr, get_args(choices)))}, but found '{value}'", param)


def tnorm(a: np.ndarray, b: np.ndarray, composition: str) -> np.ndarray:
    """The t-norm of a composition: min for 'max-min', product for 'max-product' (eqs 4-4, 4-5)."""
    return np.minimum(a, b) if composition == "max-min" else a * b


def compose(a: np.ndarray, b: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """Max-min or max-product composition ``a ∘ b`` (eq 4-1).

    Parameters
    ----------
    a : ndarray, shape (..., n, k)
    b : ndarray, shape (..., k, p)

    Returns
    -------
    ndarray, shape (..., n, p)
        ``out[..., i, j] = max_l T(a[..., i, l], b[..., l, j])``.
    """
    return tnorm(a[..., :, :, None], b[..., None, :, :], composition).max(axis=-2)


def weighted_transitions(structure: np.ndarray, mu: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """Transition matrices weighted by the event memberships, f̄(e, t) (Example 4.5).

    Parameters
    ----------
    structure : ndarray, shape (m, n, n)
    mu : ndarray, shape (m,)

    Returns
    -------
    ndarray, shape (m, n, n)
    """
    return tnorm(np.asarray(mu, float)[:, None, None], structure, composition)


def step(q: np.ndarray, structure: np.ndarray, mu: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """One FDES step q' = max_e (q ∘ f̄(e)) for a batch (Example 4.5).

    Parameters
    ----------
    q : ndarray, shape (B, n)
    structure : ndarray, shape (m, n, n)
    mu : ndarray, shape (B, m)

    Returns
    -------
    ndarray, shape (B, n)
    """
    fbar = tnorm(mu[:, :, None, None], structure[None], composition)          # (B, m, n, n)
    return tnorm(q[:, None, :, None], fbar, composition).max(axis=(1, 2))


def evolve_reference(structure: np.ndarray, q0: np.ndarray, mu: np.ndarray,
                     composition: str = "max-min") -> np.ndarray:
    """Evolution by repeated :func:`step` (numpy, vectorised over the batch; the test oracle).

    Parameters
    ----------
    structure : ndarray, shape (m, n, n)
    q0 : ndarray, shape (B, n)
    mu : ndarray, shape (B, T, m)

    Returns
    -------
    ndarray, shape (B, T + 1, n)
        Row 0 is q0.
    """
    b, t, _ = mu.shape
    out = np.empty((b, t + 1, q0.shape[1]))
    out[:, 0] = q0
    for k in range(t):
        out[:, k + 1] = step(out[:, k], structure, mu[:, k], composition)
    return out


_KERNEL = None


def collapse_layout(structure: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-event layout of the transition structure for the compiled evolution.

    The matrices are transposed and flattened, ``flat[e, j * n + i] = F_e[i, j]``, so
    that both loops of a step run zero-based over contiguous memory; events whose matrix
    is zero are dropped, and each kept event is cut to the span of its non-zero entries.

    Parameters
    ----------
    structure : ndarray, shape (m, n, n)

    Returns
    -------
    flat : ndarray, shape (m, n * n)
    active : ndarray of int64, shape (a,)
        Events with at least one transition.
    span : ndarray of int64, shape (a, 2)
        ``[lo, hi)`` of the non-zero entries of ``flat[active[k]]``.
    """
    m, n, _ = structure.shape
    flat = np.ascontiguousarray(np.swapaxes(structure, 1, 2).reshape(m, n * n), dtype=np.float64)
    nz = flat > 0
    active = np.flatnonzero(nz.any(axis=1)).astype(np.int64)
    lo = nz[active].argmax(axis=1)
    hi = n * n - nz[active][:, ::-1].argmax(axis=1)
    return flat, active, np.column_stack([lo, hi]).astype(np.int64)


def _kernel():
    """The compiled recurrent update (numba, cached on disk)."""
    global _KERNEL
    if _KERNEL is None:
        import numba

        # 'nnan' and 'nsz' let LLVM turn the min/max loops into packed instructions; every
        # operand is a membership in [0, 1] (no NaN, no negative zero).  No 'reassoc' and no
        # 'contract', so each product is rounded as in evolve_reference.
        @numba.njit(cache=True, fastmath={"nnan", "nsz"})
        def run(flat, active, span, n, q0, mu, product, out):
            nn = n * n
            g = np.empty(nn)
            na = active.shape[0]
            tlen = mu.shape[1]
            for b in range(mu.shape[0]):
                for i in range(n):
                    out[b, 0, i] = q0[b, i]
                for k in range(tlen):
                    # G = max_e T(mu_e, F_e), one n x n matrix (flat, transposed); an event of
                    # membership 0 contributes nothing to the max and is skipped
                    busy, last = 0, 0
                    for a in range(na):
                        if mu[b, k, active[a]] > 0.0:
                            busy += 1
                            last = a
                    if busy == 1:
                        # one event (a crisp step): G = T(mu_e, F_e) in one pass
                        e = active[last]
                        we = mu[b, k, e]
                        row = flat[e]
                        if product:
                            for t in range(nn):
                                g[t] = we * row[t]
                        else:
                            for t in range(nn):
                                g[t] = min(we, row[t])
                    else:
                        for t in range(nn):
                            g[t] = 0.0
                        for a in range(na if busy else 0):
                            e = active[a]
                            we = mu[b, k, e]
                            if we <= 0.0:
                                continue
                            # zero-based loops over views (packed min/max; no index wraparound)
                            row = flat[e, span[a, 0]:span[a, 1]]
                            gs = g[span[a, 0]:span[a, 1]]
                            if product:
                                for t in range(row.shape[0]):
                                    gs[t] = max(gs[t], we * row[t])
                            else:
                                for t in range(row.shape[0]):
                                    gs[t] = max(gs[t], min(we, row[t]))
                    # q_{k+1}[j] = max_i T(q_k[i], G[i, j]); n is small, so index arithmetic
                    # beats building a view per target place
                    alive = 0.0
                    for j in range(n):
                        base = j * n
                        acc = 0.0
                        if product:
                            for i in range(n):
                                acc = max(acc, out[b, k, i] * g[base + i])
                        else:
                            for i in range(n):
                                acc = max(acc, min(out[b, k, i], g[base + i]))
                        out[b, k + 1, j] = acc
                        alive = max(alive, acc)
                    if alive <= 0.0:
                        # T(0, x) = 0: a state with every membership 0 stays there
                        for r in range(k + 2, tlen + 1):
                            for j in range(n):
                                out[b, r, j] = 0.0
                        break
            return out

        _KERNEL = run
    return _KERNEL


def evolve(structure: np.ndarray, q0: np.ndarray, mu: np.ndarray, composition: str = "max-min") -> np.ndarray:
    """FDES evolution q_{k+1} = max_e (q_k ∘ f̄(e, k)) over time (Example 4.5, eq 4-1).

    Parameters
    ----------
    structure : ndarray, shape (m, n, n)
    q0 : ndarray, shape (n,) or (B, n)
    mu : ndarray, shape (T, m) or (B, T, m)
        Event memberships per step (one-hot rows for a crisp sequence).
    composition : {'max-min', 'max-product'}

    Returns
    -------
    ndarray, shape (T + 1, n) or (B, T + 1, n)
        Row 0 is q0.  Compiled with numba (events collapsed into one matrix per step, see
        the module docstring); equal to :func:`evolve_reference`.  Memberships must lie in
        [0, 1] (the kernel assumes no NaN).
    """
    single = np.ndim(mu) == 2
    q = np.ascontiguousarray(np.atleast_2d(q0), dtype=np.float64)
    u = np.ascontiguousarray(mu[None] if single else mu, dtype=np.float64)
    flat, active, span = collapse_layout(np.asarray(structure, dtype=np.float64))
    out = np.empty((u.shape[0], u.shape[1] + 1, q.shape[1]))
    _kernel()(flat, active, span, q.shape[1], q, u, COMPOSITION_CODES[composition] == 1, out)
    return out[0] if single else out
