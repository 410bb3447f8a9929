"""Inverse-model fault estimation for static network plants (eqs 2-19 … 2-21, section 3.6).

The fault model (Figure 3.39) puts a hypothetical node in the middle of every
pipe; a leak is that node's consumption. Its equations are the Weymouth flow
law of every half pipe (eq 3-12) and the balance of every node (eq 3-13):
for the thesis' 5 nodes and 6 pipes, 12 + 11 = 23 equations in the node
pressures P, the half-pipe flows q and the consumptions d. The measurements
(data columns) fix some of them: ``P_<node>``/``Ps_<node>`` a real node's
pressure, ``Q_<node>`` a consumer's demand, ``Qs_<node>`` a supply's flow,
``qin_<pipe>``/``qout_<pipe>`` the flow leaving/arriving at a real node
along a pipe. What is left — the hypothetical nodes' pressures, the flows not
measured and the candidate leaks — is solved for by Newton's method
(``scipy.optimize.root``, ``hybr`` for a square system, ``lm`` when the
measurements are redundant) with the analytic Jacobian, leaks ≥ 0
(f_c = g₂(y, u), eq 2-21).

Before solving, the structure is checked: the unknowns must not outnumber the
independent equations (the rank of the Jacobian at the starting point). With
six candidate leaks and only the node pressures, demands and supply flow
measured there are 24 unknowns and 23 equations, the thesis' remark; fdd then
names a measurement that would make the system solvable instead of
returning an arbitrary point of a solution curve.
"""
from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass
from typing import Literal, Sequence

import numpy as np

from ..errors import DataError, Named, NumericalError, UsageError
from ..plants.core import Plant
from .results import Adequacy, Inversion, Root, ranked
from .uncertainty import WHITENESS_ALPHA


@dataclass(frozen=True)
class Structure:
    """Which of P (N), q (K), d (N) the measurements fix, and the unknowns left."""

    known_P: dict[int, str]   # node -> column
    known_q: dict[int, str]   # half pipe -> column
    known_d: dict[int, tuple[str, float]]  # node -> (column, sign)
    leak_nodes: np.ndarray    # mid node of each candidate leak
    unknown_P: np.ndarray
    unknown_q: np.ndarray
    unknown_d: np.ndarray     # nodes whose consumption is unknown but not a leak (supplies without Qs)
    n_unknowns: int
    n_equations: int


def structure(plant: Plant, columns: Sequence[str], leaks: Sequence[str]) -> Structure:
    """Which variables the measured ``columns`` fix, with ``leaks`` the candidate faults."""
    info = plant.network_spec
    net = plant.network
    base = info.base
    N, K = len(net.nodes), len(net.pipes)
    cols = set(columns)
    known_P, known_q, known_d = {}, {}, {}
    for i, node in enumerate(base.nodes):
        for c in (f"P_{node}", f"Ps_{node}"):
            if c in cols:
                known_P[i] = c
                break
        if f"Q_{node}" in cols and i in info.consumers:
            known_d[i] = (f"Q_{node}", 1.0)
        if f"Qs_{node}" in cols and i in info.supplies:
            known_d[i] = (f"Qs_{node}", -1.0)
    for k, pipe in enumerate(base.pipes):
        for j, c in enumerate((f"qin_{pipe}", f"qout_{pipe}")):  # the flow leaving, arriving at a real node
            if c in cols:
                known_q[2 * k + j] = c
    leak_nodes = np.array([info.mid[plant.faults[f].pipe_index] for f in leaks], dtype=int)
    unknown_P = np.array([i for i in range(N) if i not in known_P], dtype=int)
    unknown_q = np.array([k for k in range(K) if k not in known_q], dtype=int)
    unknown_d = np.array([i for i in range(len(base.nodes)) if i not in known_d], dtype=int)
    n_unk = unknown_P.size + unknown_q.size + unknown_d.size + leak_nodes.size
    return Structure(known_P, known_q, known_d, leak_nodes, unknown_P, unknown_q, unknown_d, n_unk, K + N)


class _System:
    """The scaled residual and Jacobian of the fault model in the unknowns of a :class:`Structure`.

    The unknowns z are [P (unknown nodes) / p_scale, q (unknown half pipes) /
    q_scale, d (unknown real consumptions) / q_scale, leaks in %]; the
    equations are divided by q_scale. Everything that does not depend on z
    (the incidence matrix, the constant blocks of the Jacobian) is built once
    here, so a residual or Jacobian evaluation is a handful of array operations.
    """

    def __init__(self, plant: Plant, st: Structure):
        info = plant.network_spec
        net = plant.network
        self.st = st
        self.N, self.K = len(net.nodes), len(net.pipes)
        self.src, self.dst, self.a, self.length = net.src, net.dst, net.a, net.length
        self.inc = net.incidence
        self.p_scale = float(max(np.max(info.supply_pressure), 1.0))
        self.q_scale = float(max(np.max(np.abs(info.nominal_flow)), 1.0))
        mid = list(info.mid)
        self.leak_scale = np.array([abs(info.nominal_flow[mid.index(m)]) / 100.0 for m in st.leak_nodes])
        nP, nq, nd = st.unknown_P.size, st.unknown_q.size, st.unknown_d.size
        self.slices = (slice(0, nP), slice(nP, nP + nq), slice(nP + nq, nP + nq + nd),
                       slice(nP + nq + nd, st.n_unknowns))
        sP, sq, sd, sl = self.slices
        K, n = self.K, st.n_unknowns
        J0 = np.zeros((K + self.N, n))
        cq = np.arange(n)[sq]
        J0[st.unknown_q, cq] = self.q_scale                   # flow law rows: ∂(q_k − w_k)/∂q_k = 1
        J0[K:, cq] = self.inc[:, st.unknown_q] * self.q_scale  # balances: Σ q_in − Σ q_out
        J0[K + st.unknown_d, np.arange(n)[sd]] = -self.q_scale
        J0[K + st.leak_nodes, np.arange(n)[sl]] = -self.leak_scale
        self.J0 = J0 / self.q_scale
        self.rows = np.arange(K)

    def unpack(self, z, P, q, d):
        """The full (P, q, d) of the fault model at the unknowns z and the measured values P, q, d."""
        sP, sq, sd, sl = self.slices
        P, q, d = P.copy(), q.copy(), d.copy()
        P[self.st.unknown_P] = z[sP] * self.p_scale
        q[self.st.unknown_q] = z[sq] * self.q_scale
        d[self.st.unknown_d] = z[sd] * self.q_scale
        d[self.st.leak_nodes] = z[sl] * self.leak_scale
        return P, q, d

    def pack(self, P, q, d, leaks):
        """The unknowns z of a full point (P, q, d) with ``leaks`` in %."""
        return np.concatenate([P[self.st.unknown_P] / self.p_scale, q[self.st.unknown_q] / self.q_scale,
                               d[self.st.unknown_d] / self.q_scale, leaks])

    def residual(self, z, P, q, d):
        """Flow laws (eq 3-12) then node balances (eq 3-13), divided by q_scale; (K + N,)."""
        P, q, d = self.unpack(z, P, q, d)
        dp2 = P[self.src] ** 2 - P[self.dst] ** 2
        w = self.a * np.sign(dp2) * np.sqrt(np.abs(dp2) / self.length)
        return np.concatenate([q - w, self.inc @ q - d]) / self.q_scale

    def jacobian(self, z, P, q, d):
        """∂residual/∂z (analytic): only the pressure columns of the flow-law rows depend on z."""
        Pz = P.copy()
        Pz[self.st.unknown_P] = z[self.slices[0]] * self.p_scale
        return self.jacobian_at(Pz)

    def jacobian_at(self, P):
        """∂residual/∂z at the full node pressures P (N,); the Jacobian depends on nothing else."""
        dp2 = P[self.src] ** 2 - P[self.dst] ** 2
        g = self.a / (self.length * np.sqrt(np.maximum(np.abs(dp2), 1e-12) / self.length))
        dw = np.zeros((self.K, self.N))
        dw[self.rows, self.src] = g * P[self.src]
        dw[self.rows, self.dst] = -g * P[self.dst]
        J = self.J0.copy()
        J[:self.K, self.slices[0]] = dw[:, self.st.unknown_P] * (-self.p_scale / self.q_scale)
        return J


def _rank(J: np.ndarray) -> int:
    s = np.linalg.svd(J, compute_uv=False)
    return int(np.sum(s > s[0] * max(J.shape) * 1e-10)) if s.size else 0


def _structural_rank(sys_: _System, P_free: np.ndarray, leaking) -> tuple[int, int]:
    """Rank of the analytic Jacobian (one SVD) at the leak-free start, and the structural rank.

    The structural (generic) rank is the largest rank the Jacobian takes; the
    leak-free point alone can under-state it. There both halves of every pipe
    carry the same flow, so to first order a leak draws half its flow at each
    end of its pipe, and candidate pipes forming an even cycle (n2-n3-n5-n4 in
    the shipped network) cancel: small leaks along that cycle cannot be told
    apart, and the equations may have several roots. When the rank is short
    there, it is taken again at ``leaking()``, the node pressures of a start
    with unequal leaks. Returns (rank at the leak-free start, the larger rank).
    """
    free = _rank(sys_.jacobian_at(P_free))
    if free == sys_.st.n_unknowns:
        return free, free
    return free, max(free, _rank(sys_.jacobian_at(leaking())))


def _row_values(table, st: Structure, row: int, N: int, K: int):
    P, q, d = np.zeros(N), np.zeros(K), np.zeros(N)
    for i, c in st.known_P.items():
        P[i] = table.data[row, table.columns.index(c)]
    for k, c in st.known_q.items():
        q[k] = table.data[row, table.columns.index(c)]
    for i, (c, sign) in st.known_d.items():
        d[i] = sign * table.data[row, table.columns.index(c)]
    return P, q, d


def _mid_nodes(plant: Plant, P_real: np.ndarray, leak_flow: np.ndarray):
    """Pressures and half-pipe flows of the hypothetical nodes at given real-node pressures and leaks.

    With both ends of pipe k at known pressures (squares x ≥ y) and a
    consumption d at its middle, the two half pipes (constant c = a/√(L/2)
    each) satisfy c·√(x − s) − c·√(s − y) = d for s = P_m² when the flow
    passes through, or c·√(x − s) + c·√(y − s) = d when the leak draws from
    both ends; both have closed forms (u = √(x − s)): u = (e + √(2D − e²))/2,
    respectively u = (e + D/e)/2, with D = x − y and e = d/c. Used for the
    Newton starting points, so a start is consistent with every flow law.

    Parameters
    ----------
    P_real : (N₀,) pressures of the real nodes.
    leak_flow : (K₀,) consumption at each pipe's middle (≥ 0).

    Returns
    -------
    Pm : (K₀,) mid-node pressures; q : (2 K₀,) flows of the half pipes.
    """
    info = plant.network_spec
    base = info.base
    x, y = P_real[base.src] ** 2, P_real[base.dst] ** 2
    hi, lo = np.maximum(x, y), np.minimum(x, y)
    D = hi - lo
    c = base.a / np.sqrt(base.length / 2.0)
    e = np.maximum(leak_flow, 0.0) / c
    through = e * e <= D
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(through, 0.5 * (e + np.sqrt(np.maximum(2.0 * D - e * e, 0.0))), 0.5 * (e + D / e))
    s = np.clip(hi - u * u, 1e-6 * hi, None)
    P = np.concatenate([P_real, np.sqrt(s)])
    return P[len(base.nodes):], plant.network.flows(P)


def _start_point(plant: Plant, sys_: _System, P, d, leaks: np.ndarray, names):
    """A starting point (P, q, d) of the full fault model with the candidate ``leaks`` (%).

    With every real node's pressure measured the hypothetical nodes follow in
    closed form (:func:`_mid_nodes`); otherwise the forward fault model is
    solved at the measured supply pressures and demands.
    """
    info = plant.network_spec
    st = sys_.st
    N0 = len(info.base.nodes)
    flow = np.zeros(len(info.base.pipes))
    for name, pct in zip(names, leaks):
        k = plant.faults[name].pipe_index
        flow[k] += pct / 100.0 * abs(info.nominal_flow[k])
    if all(i in st.known_P for i in range(N0)):
        Pm, qf = _mid_nodes(plant, P[:N0], flow)
        Pf = np.concatenate([P[:N0], Pm])
    else:
        from ..plants.network_build import solve_leaks

        ps = np.array([P[i] for i in info.supplies])
        dem = np.array([d[i] if i in st.known_d else info.demand[i] for i in info.consumers])
        pct = np.zeros(len(plant.faults))
        for name, v in zip(names, leaks):
            pct[list(plant.faults).index(name)] = v
        try:
            Pf, qf, _ = solve_leaks(plant, ps, dem, pct)
        except NumericalError:  # more leak than the supply delivers: start from the leak-free flows
            Pf, qf, _ = solve_leaks(plant, ps, dem, np.zeros(len(plant.faults)))
    return Pf, qf, sys_.inc @ qf


#: converged leak vectors closer than this (in degrees, leak / nominal) are the same root
ROOT_TOL = 1e-3


@dataclass(frozen=True, kw_only=True)
class InvertOptions:
    """How :func:`invert` estimates: ``fdd invert``'s options, checked once, where they are made.

    ``faults``: the candidate leaks (default: every leak of the spec); ``measure``: column names or
    shell patterns of the columns to use (default: every column the inverse model understands);
    ``method``: 'hybr' or 'lm' (default: hybr when square, lm when redundant); ``starts`` Newton
    starting points per row, the random ones seeded by ``seed``. A bad value raises UsageError
    naming the parameter (:class:`~fddcli.errors.Named`: a command prints its flag).
    """

    faults: tuple[str, ...] = ()
    measure: tuple[str, ...] = ()
    method: Literal["hybr", "lm"] | None = None
    starts: int = 5
    seed: int = 0

    def __post_init__(self):
        if self.method not in (None, "hybr", "lm"):
            raise UsageError(Named(f"{{method}} must be 'hybr' or 'lm', but found '{self.method}'", "method"))
        if self.starts < 1:
            raise UsageError(Named(f"{{starts}} must be at least 1, but found '{self.starts}'", "starts"))
        object.__setattr__(self, "faults", tuple(self.faults or ()))
        object.__setattr__(self, "measure", tuple(self.measure or ()))


def invert(plant: Plant, table, options: InvertOptions = InvertOptions()) -> Inversion:
    """Estimate the leaks of a network plant from measurement rows (eq 2-21).

    Every row is solved by Newton's method from ``options.starts`` points: the
    leak-free point at the measured pressures, then leak vectors drawn
    uniformly inside the faults' bounds (``options.seed``). Converged solutions whose
    leaks differ by more than :data:`ROOT_TOL` (degree) are distinct roots:
    the equations then do not determine the leaks, the result is flagged
    ``unique = False`` and the minimum-norm root (the smallest leaks that
    explain the measurements) is reported.

    Parameters
    ----------
    plant : a ``type: network`` plant.
    table : measurements, one static operating point per row.
    options : :class:`InvertOptions`: the candidate leaks (default: every leak of the spec), the
        columns to measure, the Newton variant, the starts and their seed.

    Raises
    ------
    DataError
        The measurements leave more unknowns than independent equations, or a
        row is not finite.
    """
    if plant.type != "network":
        raise UsageError(f"'fdd invert' needs a static network plant, but '{plant.name}' is of type '{plant.type}'; "
                         "use 'fdd identify' for dynamic plants")
    names = options.faults or tuple(plant.faults)
    cols = _measured_columns(plant, table, options.measure)
    st = structure(plant, cols, names)
    need_p = [f"Ps_{plant.network_spec.base.nodes[i]}" for i in plant.network_spec.supplies
              if i not in st.known_P]
    if need_p:
        raise DataError(f"missing column {', '.join(repr(c) for c in need_p)}: the inverse model needs the supply "
                        "pressure", table.file, 1)
    sys_ = _System(plant, st)
    square = st.n_unknowns == st.n_equations
    how = options.method or ("hybr" if square else "lm")
    q, starts = len(names), options.starts
    b = np.array([plant.faults[n].bounds or (0.0, 100.0) for n in names], dtype=float).reshape(q, 2)
    b_lo, b_hi = np.maximum(b[:, 0], 0.0), np.where(np.isfinite(b[:, 1]), b[:, 1], 100.0)
    rng = np.random.default_rng(options.seed)
    # a leaking point with unequal leaks (equal percentages would keep the leak-free symmetry)
    generic = b_lo + np.linspace(0.05, 0.25, q) * (b_hi - b_lo)
    trial = np.vstack([np.zeros((1, q)), b_lo + rng.uniform(size=(starts - 1, q)) * (b_hi - b_lo)])
    scale = np.array([abs(plant.faults[n].nominal or 100.0) for n in names])
    rows = table.data.shape[0]
    measured = [_row_values(table, st, row, sys_.N, sys_.K) for row in range(rows)]
    for row, (P, qm, d) in enumerate(measured):
        if not (np.all(np.isfinite(P)) and np.all(np.isfinite(qm)) and np.all(np.isfinite(d))):
            raise DataError("a measurement is not finite", table.file, row + 2)
    # the structural check on the first row: node pressures of its leak-free and (when needed) leaking start
    pressures = [_start_point(plant, sys_, measured[0][0], measured[0][2], trial[0], names)[0]]

    def two() -> list[np.ndarray]:
        """The points of the structural checks; the leaking one is computed when first needed."""
        if len(pressures) == 1:
            pressures.append(_start_point(plant, sys_, measured[0][0], measured[0][2], generic, names)[0])
        return pressures

    rank_free, rank = _structural_rank(sys_, pressures[0], lambda: two()[1])
    if rank < st.n_unknowns:
        raise DataError(_unsolvable(plant, st, rank, cols, names, two()), table.file)
    values, ok_rows = np.zeros((rows, q)), np.zeros(rows, dtype=bool)
    worst, unexplained_ref, message, roots, suggestion = 0.0, 0.0, "", [], None
    for row, (P, qm, d) in enumerate(measured):
        found, leak_free = _solve_row(plant, sys_, how, (P, qm, d), trial, names)
        unexplained_ref = max(unexplained_ref, leak_free)
        distinct = _distinct_roots(found, square, sys_.slices[3], scale)
        if distinct:
            pick = min(range(len(distinct)), key=lambda i: float(np.sum((distinct[i][0] / scale) ** 2)))
            values[row] = distinct[pick][0]
            worst = max(worst, distinct[pick][1])
            ok_rows[row] = True
            if len(distinct) > 1:
                roots += [Root(row=row + 1, leaks={n: float(v) for n, v in zip(names, u)}, cost=c, chosen=i == pick)
                          for i, (u, c, _) in enumerate(distinct)]
                if suggestion is None:
                    at = [sys_.unpack(z, P, qm, d) for _, _, z in distinct]
                    suggestion = _separating(plant, cols, names, two(), at)
        else:
            z, c, _, msg = min(found, key=lambda f: f[1])
            values[row] = np.maximum(z[sys_.slices[3]], 0.0)
            worst = max(worst, c)
            message = f"row {row + 2}: {msg}"
    interval = np.stack([values.min(axis=0), values.max(axis=0)], axis=-1)
    if suggestion is None and rank_free < st.n_unknowns:
        suggestion = next((c for c in _candidates(plant, cols) if _full_rank_with(plant, cols, names, c, two())),
                          None)
    adq = _adequacy(worst, unexplained_ref, st.n_equations)
    return Inversion(plant=plant.name, rows=rows, unknowns=st.n_unknowns, equations=st.n_equations, rank=int(rank),
                     solver=how, measured=list(cols), converged=bool(ok_rows.all()), cost=worst, starts=starts,
                     unique=not roots, rank_leak_free=int(rank_free), suggested_measurement=suggestion, roots=roots,
                     faults=ranked(plant, names, values.mean(axis=0), scale, None, "inverse-model", interval),
                     adequate=adq.adequate, adequacy=adq,
                     names=names, values=values, interval=interval, rows_converged=ok_rows, message=message,
                     table=table)


def _measured_columns(plant: Plant, table, measure: Sequence[str]) -> list[str]:
    """The data columns the inverse model uses: those it understands, narrowed to the names or shell
    patterns of ``measure`` when given; DataError for a pattern that matches no column."""
    cols = [c for c in table.columns if c in plant.inputs + plant.outputs]
    if not measure:
        return cols
    pats = [re.compile(fnmatch.translate(pat)) for pat in measure]
    for pat, p in zip(measure, pats):
        if not any(p.match(c) for c in cols):
            raise DataError(Named(f"{{measure}} '{pat}' matches no column of the data; it has "
                                  f"{', '.join(repr(c) for c in table.columns)}", "measure"), table.file, 1)
    return [c for c in cols if any(p.match(c) for p in pats)]


def _solve_row(plant: Plant, sys_: _System, how: str, row, trial: np.ndarray, names):
    """Newton's method on one row ``(P, q, d)`` from every start of ``trial``: ([(z, cost, success,
    message)], the cost of the leak-free start: the misfit a leak-free network leaves). A root with a
    negative leak is solved again with leaks ≥ 0 (f_c = g₂(y, u) ≥ 0, eq 2-21) by bounded least squares."""
    from scipy.optimize import least_squares, root

    P, qm, d = row
    st, sl = sys_.st, sys_.slices[3]
    options = {"xtol": 1e-12} if how == "hybr" else {"xtol": 1e-12, "ftol": 1e-14}
    lb = np.full(st.n_unknowns, -np.inf)
    lb[sl] = 0.0
    found, leak_free = [], 0.0
    for j in range(trial.shape[0]):
        Pf, qf, df = _start_point(plant, sys_, P, d, trial[j], names)
        d0 = d.copy()
        d0[st.unknown_d] = df[st.unknown_d]
        guess = sys_.pack(Pf, qf, d0, trial[j])
        if j == 0:  # the leak-free start
            r0 = sys_.residual(guess, P, qm, d)
            leak_free = 0.5 * float(r0 @ r0)
        sol = root(sys_.residual, guess, args=(P, qm, d), jac=sys_.jacobian, method=how, options=options)
        z, success, msg = sol.x, bool(sol.success), sol.message
        if np.any(z[sl] < -1e-6) or not np.all(np.isfinite(z)):
            x0 = np.where(np.isfinite(z), z, guess)
            x0[sl] = np.maximum(x0[sl], 0.0)
            ls = least_squares(sys_.residual, x0, jac=sys_.jacobian, bounds=(lb, np.inf), args=(P, qm, d),
                               method="trf", xtol=1e-12, ftol=1e-14, gtol=1e-12)
            z, success, msg = ls.x, ls.status > 0, ls.message
        r = sys_.residual(z, P, qm, d)
        found.append((z, 0.5 * float(r @ r), success and bool(np.all(np.isfinite(z))), msg))
    return found, leak_free


def _distinct_roots(found, square: bool, sl: slice, scale: np.ndarray) -> list[tuple[np.ndarray, float, np.ndarray]]:
    """The row's distinct roots (leaks, cost, z): converged starts whose cost is zero (square) or the
    least-squares minimum (redundant), whose leaks differ by more than :data:`ROOT_TOL` (degree)."""
    best_cost = min(c for _, c, _, _ in found)
    tol = 1e-12 if square else best_cost + max(1e-12, 1e-6 * best_cost)
    distinct: list[tuple[np.ndarray, float, np.ndarray]] = []
    for z, c, s, _ in found:
        if not (s and c <= tol):
            continue
        leak = np.maximum(z[sl], 0.0)
        if not any(np.max(np.abs(leak - u) / scale) <= ROOT_TOL for u, _, _ in distinct):
            distinct.append((leak, c, z))
    return distinct


#: the share of the leak-free misfit (cost) an adequate leak estimate may leave unexplained
UNEXPLAINED_LIMIT = 1e-6


def _adequacy(cost: float, leak_free: float, equations: int):
    """Do the candidate leaks explain the measurements? The residual equations' cost at the reported
    roots (the largest over the rows) against the cost at the leak-free start: adequate when at most
    :data:`UNEXPLAINED_LIMIT` of it is left (or the cost is at round-off, 1e-12 per equation). No
    whiteness test: the rows are operating points, not a time series."""
    ratio = cost / leak_free if leak_free > 0 else 0.0
    ok = cost <= 1e-12 * equations or ratio <= UNEXPLAINED_LIMIT
    return Adequacy(adequate=bool(ok), cost_ratio=float(ratio), cost_ratio_limit=UNEXPLAINED_LIMIT, ljung_box=None,
                    lags=0, p_value=None, alpha=WHITENESS_ALPHA, exact=cost <= 1e-12 * equations,
                    ratio_of="cost of the residual equations / their cost without leaks")


def _candidates(plant: Plant, cols) -> list[str]:
    """Measurements a user could add, in a fixed order: pipe flows (qin, qout), then node pressures."""
    base = plant.network_spec.base
    out = [f"{kind}_{p}" for p in base.pipes for kind in ("qin", "qout")] + [f"P_{n}" for n in base.nodes]
    return [c for c in out if c not in cols]


def _full_rank_with(plant: Plant, cols, names, c: str, pressures) -> bool:
    """Whether measuring ``c`` too gives a Jacobian of full column rank at every one of ``pressures``."""
    st2 = structure(plant, list(cols) + [c], names)
    if st2.n_unknowns > st2.n_equations:
        return False
    sys2 = _System(plant, st2)
    return all(_rank(sys2.jacobian_at(P)) == st2.n_unknowns for P in pressures)


def _measured_value(plant: Plant, c: str, point) -> float:
    """The value column ``c`` takes at a full solution (P, q, d) of the fault model."""
    base = plant.network_spec.base
    P, q, _ = point
    kind, _, name = c.partition("_")
    if kind == "P":
        return float(P[base.nodes.index(name)])
    return float(q[2 * base.pipes.index(name) + (kind == "qout")])


def _separating(plant: Plant, cols, names, pressures, roots) -> str | None:
    """A measurement that would make the roots found unique.

    The first candidate (:func:`_candidates`) with which the Jacobian has
    full rank at the leak-free and the leaking start (the structural check)
    and whose value differs between the ``roots`` (full solutions (P, q, d))
    by more than 1e-4 of its scale; else the candidate whose values differ
    most; None when every candidate is measured already.
    """
    info = plant.network_spec
    p_scale = float(max(np.max(info.supply_pressure), 1.0))
    q_scale = float(max(np.max(np.abs(info.nominal_flow)), 1.0))
    best, best_spread = None, -1.0
    for c in _candidates(plant, cols):
        vals = np.array([_measured_value(plant, c, r) for r in roots])
        spread = float(vals.max() - vals.min()) / (p_scale if c.startswith("P_") else q_scale)
        if spread > 1e-4 and _full_rank_with(plant, cols, names, c, pressures):
            return c
        if spread > best_spread:
            best, best_spread = c, spread
    return best


def _unsolvable(plant: Plant, st: Structure, rank: int, cols, names, pressures) -> str:
    """The message for an under-determined inverse model, naming a measurement that fixes it.

    A candidate measurement fixes the model when the Jacobian has full column
    rank with it at both the leak-free and the leaking start (``pressures``):
    full rank only away from the leak-free point would leave small leaks
    undetermined.
    """
    fix = next((c for c in _candidates(plant, cols) if _full_rank_with(plant, cols, names, c, pressures)), None)
    head = (f"the inverse model has {st.n_unknowns} unknowns but only {rank} independent equations "
            f"({st.n_equations} equations, {len(names)} candidate leaks), so the leaks are not determined")
    if fix is not None:
        return head + f"; measure '{fix}' too, or estimate at most {len(names) - (st.n_unknowns - rank)} " \
                      "leaks with --faults"
    return head + f"; estimate at most {len(names) - (st.n_unknowns - rank)} leaks with --faults"
