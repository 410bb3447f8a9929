"""Residual generation for modelled plants: r = y − ŷ (section 2.2.1).

The estimate ŷ comes from an open-loop simulation with the measured inputs,
from a Luenberger observer (eqs 5-5, 5-7; :mod:`fddcli.detect.observers`), or
the residual is a parity relation (eqs 2-2, 2-3). Residuals are normalised by
the outputs' declared nominal values and clipped into [−1, 1], as the event
generator of section 6.2.1 expects.

Signals follow the plant layer's convention: time on the last axis, ``u``
(m, T) over ``plant.inputs`` and ``y`` (q, T) over ``plant.measured``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..errors import DataError, Named, OptionError

#: ``method`` choices of ``fdd residuals``
METHODS = ("model", "luenberger", "parity", "fdeds", "structural")
#: ``gain`` choices for a designed (untrained) observer
GAINS = ("kalman", "place")


@dataclass(frozen=True, kw_only=True)
class ResidualOptions:
    """How ``fdd residuals`` generates residuals: ``method`` 'model' (open loop), 'luenberger' (eqs
    5-5/5-7), 'parity' (eqs 2-2/2-3), 'fdeds' (eq 5-11) or 'structural' (the MSO sets ``mso``); the
    observer's gain from an ``observer`` file, else by ``gain`` ('kalman' with the diagonals ``q``
    of Q and ``r`` of R, or 'place' at ``poles``); parity's window ``order``; ``raw`` y − ŷ; the
    FDEDS observer's ``measured`` places and ``states``. A bad value raises OptionError."""

    method: Literal["model", "luenberger", "parity", "fdeds", "structural"] = "model"
    observer: str | None = None
    gain: Literal["kalman", "place"] = "kalman"
    poles: tuple[complex, ...] | None = None
    order: int = 2
    raw: bool = False
    measured: tuple[str, ...] | None = None
    states: bool = False
    q: tuple[float, ...] | None = None
    r: tuple[float, ...] | None = None
    mso: tuple[str, ...] = ()

    def __post_init__(self):
        if self.method not in METHODS:
            raise OptionError(f"expected 'model', 'luenberger', 'parity', 'fdeds' or 'structural', but found "
                              f"'{self.method}'", "method")
        if self.gain not in GAINS:
            raise OptionError(f"expected 'kalman' or 'place', but found '{self.gain}'", "gain")
        for name in ("poles", "measured", "q", "r"):  # normalised values on a frozen dataclass
            value = getattr(self, name)
            object.__setattr__(self, name, None if value is None else tuple(value))
        object.__setattr__(self, "mso", tuple(self.mso or ()))


@dataclass(frozen=True)
class ResidualRun:
    """What a residual run wrote, streamed or in one pass: its columns, samples, the largest |r| of
    each residual column (``r.…``), the plant's (or FDEDS model's) name and, for the FDEDS
    observer, its integration step."""

    columns: tuple[str, ...]
    samples: int
    peak: tuple[float, ...]
    name: str
    dt: float | None = None


@dataclass(frozen=True)
class Signals:
    """Measured inputs and outputs of a plant: ``t`` (T,), ``u`` (m, T), ``y`` (q, T)."""

    t: np.ndarray
    u: np.ndarray
    y: np.ndarray


def signal_columns(plant) -> tuple[str, ...]:
    """The columns a plant's residuals read: ``time``, its inputs and its measured outputs."""
    return ("time", *plant.inputs, *plant.measured)


def increasing_steps(t: np.ndarray, before: float | None, start: int, file: str) -> np.ndarray:
    """The time steps into rows ``start``… of a table (times ``t``), the first from the row before
    them (time ``before``; None at the table's first row); exit 4 at the first step that does not
    increase, naming its row."""
    steps = np.diff(t) if before is None else np.diff(np.concatenate([[before], t]))
    if steps.size and not np.all(steps > 0):
        first = start if before is None else start - 1  # the index of the row each step starts from
        raise DataError("'time' must increase from row to row", file, first + int(np.argmax(steps <= 0)) + 3)
    return steps


def signals_from_table(plant, table) -> Signals:
    """The plant's ``time``, inputs and measured outputs from a CSV table (exit 4 naming missing columns)."""
    missing = [c for c in signal_columns(plant) if c not in table.columns]
    if missing:
        raise DataError(f"missing column{'s' if len(missing) > 1 else ''} {', '.join(repr(c) for c in missing)} "
                        f"that plant '{plant.name}' needs (time, its inputs and its measured outputs)",
                        table.file, 1)
    t = table.column("time")
    if t.size < 2:
        raise DataError("expected at least 2 rows of data", table.file, 2)
    increasing_steps(t, None, 0, table.file)
    return Signals(t, table.select(list(plant.inputs)).T.copy(), table.select(list(plant.measured)).T.copy())


def nominal_scale(plant) -> np.ndarray:
    """Nominal value of each measured output (1 where none is declared), shape (q,)."""
    return np.array([abs(plant.output_nominal.get(m) or 1.0) for m in plant.measured], dtype=np.float64)


def normalise(r: np.ndarray, plant) -> np.ndarray:
    """Residuals divided by the outputs' nominal values and clipped into [−1, 1] (section 6.2.1); (q, T)."""
    return np.clip(r / nominal_scale(plant)[:, None], -1.0, 1.0)


def open_loop(plant, sig: Signals) -> np.ndarray:
    """ŷ of the model simulated with the measured inputs (controllers bypassed); (q, T)."""
    from ..simulate.run import simulate

    return simulate(plant, None, sig.t, inputs=sig.u, noise=False).y


def extended_observability(a: np.ndarray, c: np.ndarray, s: int) -> np.ndarray:
    """Γ = [C; CA; …; CA^(s-1)] of eq. 2-2, shape (s q, n)."""
    blocks, ca = [], c
    for _ in range(s):
        blocks.append(ca)
        ca = ca @ a
    return np.vstack(blocks)


def input_toeplitz(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, s: int) -> np.ndarray:
    """H of eq. 2-2: block lower-triangular Toeplitz of D, CB, CAB, …; shape (s q, s m)."""
    q, m = d.shape
    markov = [d]
    ak = np.eye(a.shape[0])
    for _ in range(s - 1):
        markov.append(c @ ak @ b)
        ak = ak @ a
    return np.block([[markov[i - j] if j <= i else np.zeros((q, m)) for j in range(s)] for i in range(s)]).astype(float)


def parity_matrices(a, b, c, d, s: int) -> tuple[np.ndarray, np.ndarray]:
    """W (s q, k) with Wᵀ Γ = 0 and H of eqs 2-2, 2-3 for window order ``s``.

    ``W`` is an orthonormal basis of the left null space of Γ (``scipy.linalg.null_space(Γᵀ)``);
    it is empty (k = 0) when ``s`` is too small for any parity relation.
    """
    from scipy.linalg import null_space

    gamma = extended_observability(a, c, s)
    return null_space(gamma.T), input_toeplitz(a, b, c, d, s)


def discrete_matrices(plant, dt: float):
    """(A, B, C, D) of a state-space plant over its measured outputs, discretised (zero-order hold) if continuous."""
    mats = plant.matrices
    a, b = np.asarray(mats["A"], float), np.asarray(mats["B"], float)
    idx = plant.measured_index
    c, d = np.asarray(mats["C"], float)[idx], np.asarray(mats["D"], float)[idx]
    if plant.dt is None:
        from scipy.signal import cont2discrete

        a, b, c, d, _ = cont2discrete((a, b, c, d), dt, method="zoh")
    return a, b, c, d


def parity_residuals(plant, sig: Signals, order: int, file: str = "") -> np.ndarray:
    """Parity-space residuals r_k = Wᵀ(Y_k − H U_k) (eq. 2-3) over a sliding window of ``order`` samples.

    ``Y_k`` stacks ``y(k-s+1) … y(k)`` (oldest first, eq. 2-2) and ``U_k``
    likewise; for a continuous plant the model is discretised at the data's
    sampling interval, which must then be uniform.

    Returns
    -------
    ndarray, shape (k, T)
        NaN for the first ``order - 1`` samples.
    """
    check_parity_plant(plant, file)
    steps = np.diff(sig.t)
    dt = plant.dt if plant.dt is not None else float(np.median(steps))
    if plant.dt is None and not np.allclose(steps, dt, rtol=1e-6, atol=0):
        raise DataError("the parity space method needs uniformly sampled data; 'time' steps vary", file)
    stream = ParityStream(plant, dt, order, sig.t.size, file)
    return stream.push(sig.u, sig.y)


def check_parity_plant(plant, file: str) -> None:
    """Exit 2 unless the plant is a state-space model (the parity relations need its matrices):
    the method chosen does not fit the plant, which is the command line's fault, not the data's."""
    if plant.matrices is None:
        raise OptionError(Named(f"the parity space method needs a state_space plant, but '{plant.name}' is "
                                f"'{plant.type}'; use {{method}} model or luenberger", "method"), "method")


class ParityStream:
    """The parity residuals of eq. 2-3 over samples pushed in blocks; the last ``order - 1``
    samples are carried into the next block, and each row's products are summed left to right
    (:func:`fddcli.compile.rowwise.matmul_columns`, not BLAS), so any cut of the samples gives
    the same residuals bit for bit.

    Raises the one pass's errors for a table of ``samples`` samples: too few for the order, or
    no parity relation at this order.
    """

    def __init__(self, plant, dt: float, order: int, samples: int, file: str = ""):
        if order > samples:
            raise DataError(f"parity order '{order}' needs at least {order} rows, but the data has {samples}", file)
        a, b, c, d = discrete_matrices(plant, dt)
        self.w, h = parity_matrices(a, b, c, d, order)
        if self.w.shape[1] == 0:
            raise DataError(Named(f"parity order '{order}' gives no parity relation for plant '{plant.name}' "
                                  "(Γ has full row rank); increase {order}", "order"), file)
        self.ht = np.ascontiguousarray(h.T)
        self.order = order
        self._u = np.empty((b.shape[1], 0))
        self._y = np.empty((c.shape[0], 0))

    @property
    def relations(self) -> int:
        return self.w.shape[1]

    def push(self, u: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Residuals (k, T) of the next samples ``u`` (m, T), ``y`` (q, T); NaN where the window
        is not yet full (the first ``order - 1`` samples of the table)."""
        from ..compile.rowwise import matmul_columns
        from .pca import lagged_matrix

        s = self.order
        ub, yb = np.concatenate([self._u, u], axis=1), np.concatenate([self._y, y], axis=1)
        n = u.shape[1]
        out = np.full((self.relations, n), np.nan)
        full = ub.shape[1] - s + 1
        if full > 0:
            yk = lagged_matrix(yb.T, s)                  # (full, s q)
            uk = lagged_matrix(ub.T, s)                  # (full, s m)
            e = yk.T - matmul_columns(np.ascontiguousarray(uk.T), self.ht)  # (s q, full): Y_k − H U_k
            out[:, n - full:] = matmul_columns(np.ascontiguousarray(e), self.w)
        if s > 1:
            self._u, self._y = ub[:, -(s - 1):].copy(), yb[:, -(s - 1):].copy()
        return out


def uniform_step(counts: dict, file: str) -> float:
    """The median time step of a table from ``{step: count}`` (:func:`numpy.median`'s value),
    checked as the one pass checks it: every step within 1e-6 of it, relatively."""
    keys = np.array(sorted(counts))
    cum = np.cumsum([counts[k] for k in keys])
    total = int(cum[-1])

    def nth(i: int) -> float:
        return float(keys[int(np.searchsorted(cum, i, side="right"))])

    dt = nth(total // 2) if total % 2 else float(np.mean(np.array([nth(total // 2 - 1), nth(total // 2)])))
    if not np.allclose(keys, dt, rtol=1e-6, atol=0):
        raise DataError("the parity space method needs uniformly sampled data; 'time' steps vary", file)
    return dt


#: distinct time steps counted for :func:`uniform_step` before a stream gives up (and the one pass runs)
MAX_STEP_VALUES = 1 << 16


def time_steps(chunks, file: str) -> tuple[int, dict | None]:
    """The rows of a table given in chunks and ``{step: count}`` of its time steps (None when
    they take more than :data:`MAX_STEP_VALUES` values); 'time' checked to increase, with the
    one pass's message and row (:func:`signals_from_table`)."""
    rows, counts, last = 0, {}, None
    for chunk in chunks:
        t = chunk.column("time")
        steps = increasing_steps(t, last, rows, file)
        if counts is not None and steps.size:
            values, n = np.unique(steps, return_counts=True)
            for v, k in zip(values.tolist(), n.tolist()):
                counts[v] = counts.get(v, 0) + k
            if len(counts) > MAX_STEP_VALUES:
                counts = None
        rows += t.size
        last = float(t[-1])
    if rows < 2:
        raise DataError("expected at least 2 rows of data", file, 2)
    return rows, counts
