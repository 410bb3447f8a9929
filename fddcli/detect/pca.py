"""PCA process monitoring: the off-line fit and the on-line statistics (section 2.4.3).

Kernels are pure numpy functions over float64 arrays.  Rows are samples; the
data matrix of a monitor with ``lags`` l is the dynamic matrix of eq. 2-11,
``[y(k-l+1), ..., y(k)]`` per row (l = 1 is the static matrix).

Notation: ``w`` data-matrix columns, ``a`` retained components, ``P`` (w, a)
retained loadings (``W1``/``V_r`` of eqs 2-8 … 2-10), ``lam`` their
eigenvalues; the residual subspace ``W2`` holds the other eigenvectors.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError
from .results import Contribution, MonitorSummary, VarianceRow

#: an eigenvalue at or below this fraction of the largest is numerically zero
#: (e.g. the balanced three-phase voltages of Table 3.1, where va + vb + vc = 0)
RANK_TOLERANCE = 1e-10

#: rows per block of :func:`raw_statistics` (a block and its scores fit in the CPU cache)
_BLOCK = 4096

#: a column whose standard deviation is at or below this fraction of its mean's magnitude is
#: constant: a held pump flow varies by round-off only (1e-20 of 3e-5), which autoscaling would
#: blow up into a principal component of its own
CONSTANT_TOLERANCE = 1e-10

#: the cumulative variance the retained components reach when neither is given (Table 3.1)
DEFAULT_VARIANCE = 0.8

#: contributions within this relative distance of the largest tie with it: with one residual
#: direction every variable's SPE contribution is the same (w·x)², computed through pinv of w_i²
#: with a relative round-off of up to ~1e-7 where w_i is small (the quadruple tank's inputs)
TIE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class PcaModel:
    """A fitted PCA monitor as arrays (the YAML file is :class:`~fddcli.spec.monitor.MonitorSpec`).

    ``loadings`` has shape (w, w): column j is the eigenvector of eigenvalue
    ``eigenvalues[j]``, largest first.
    """

    columns: tuple[str, ...]
    lags: int
    samples: int
    components: int
    rank: int
    confidence: float
    spe_limit_method: str
    mean: np.ndarray
    scale: np.ndarray
    eigenvalues: np.ndarray
    loadings: np.ndarray
    t2_limit: float
    spe_limit: float
    known_columns: tuple[str, ...] = ()
    #: columns asked for but left out because they are constant in the training data (they are
    #: among ``known_columns``, so data holding them is still accepted)
    constant: tuple[str, ...] = ()

    @property
    def width(self) -> int:
        return len(self.columns) * self.lags

    @property
    def variables(self) -> list[str]:
        """Names of the data-matrix columns: ``x`` (static) or ``x[k-2]``, ``x[k-1]``, ``x[k]``."""
        if self.lags == 1:
            return list(self.columns)
        return [f"{c}[k-{j}]" if j else f"{c}[k]" for j in range(self.lags - 1, -1, -1) for c in self.columns]


def lagged_matrix(y: np.ndarray, lags: int) -> np.ndarray:
    """Dynamic data matrix of eq. 2-11.

    Parameters
    ----------
    y : ndarray, shape (N, m)
        Samples in time order.
    lags : int
        The lag l (1 gives ``y`` itself).

    Returns
    -------
    ndarray, shape (N - l + 1, m * l)
        Row i is ``[y[i], y[i+1], ..., y[i+l-1]]`` (oldest first).
    """
    if lags == 1:
        return y
    n, m = y.shape
    win = np.lib.stride_tricks.sliding_window_view(y, lags, axis=0)  # (N-l+1, m, l)
    return np.ascontiguousarray(win.transpose(0, 2, 1)).reshape(n - lags + 1, m * lags)


def eig_covariance(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigen-decomposition of the covariance of autoscaled data (eq. 2-12).

    Parameters
    ----------
    x : ndarray, shape (n, w)
        Autoscaled data matrix (zero mean, unit variance columns).

    Returns
    -------
    eigenvalues : ndarray, shape (w,)
        Decreasing, negative round-off clipped to 0.
    vectors : ndarray, shape (w, w)
        Column j is the eigenvector of ``eigenvalues[j]``, signed so that its
        largest-magnitude entry is positive (a deterministic choice).
    """
    cov = (x.T @ x) / (x.shape[0] - 1)
    lam, vec = np.linalg.eigh(cov)
    order = np.argsort(lam)[::-1]
    lam, vec = np.clip(lam[order], 0.0, None), vec[:, order]
    pivot = np.argmax(np.abs(vec), axis=0)
    signs = np.sign(vec[pivot, np.arange(vec.shape[1])])
    signs[signs == 0] = 1.0
    return lam, vec * signs


def components_for_variance(eigenvalues: np.ndarray, fraction: float) -> int:
    """Fewest leading components whose cumulative variance reaches ``fraction`` (Table 3.1's 80 % rule)."""
    cum = np.cumsum(eigenvalues) / np.sum(eigenvalues)
    return int(np.searchsorted(cum, fraction - 1e-12) + 1)


def t2_limit(a: int, n: int, confidence: float) -> float:
    """Hotelling T² control limit from the F distribution.

    ``T²_lim = a (n-1)(n+1) / (n (n-a)) · F_c(a, n-a)`` for ``a`` retained
    components and ``n`` training rows.
    """
    from scipy.stats import f

    return float(a * (n - 1) * (n + 1) / (n * (n - a)) * f.ppf(confidence, a, n - a))


def _thetas(residual_eigenvalues: np.ndarray) -> tuple[float, float, float]:
    lam = np.asarray(residual_eigenvalues, dtype=np.float64)
    return float(lam.sum()), float((lam ** 2).sum()), float((lam ** 3).sum())


def spe_limit_jackson_mudholkar(residual_eigenvalues: np.ndarray, confidence: float) -> float:
    """SPE (Q) control limit of Jackson and Mudholkar (1979).

    With ``θ_i = Σ_{j>a} λ_j^i`` and ``h0 = 1 - 2 θ1 θ3 / (3 θ2²)``::

        Q_lim = θ1 [c_α sqrt(2 θ2 h0²) / θ1 + 1 + θ2 h0 (h0 - 1) / θ1²]^(1/h0)

    where ``c_α`` is the standard normal quantile at ``confidence``.
    Returns NaN when ``h0 <= 0`` (a few dominant residual eigenvalues among
    many small ones) or the bracket is not positive: the approximation then
    gives limits below the mean of SPE and is not used.
    """
    from scipy.stats import norm

    t1, t2, t3 = _thetas(residual_eigenvalues)
    h0 = 1.0 - 2.0 * t1 * t3 / (3.0 * t2 ** 2)
    c = norm.ppf(confidence)
    bracket = c * np.sqrt(2.0 * t2 * h0 ** 2) / t1 + 1.0 + t2 * h0 * (h0 - 1.0) / t1 ** 2
    if not (h0 > 0 and bracket > 0):
        return float("nan")
    return float(t1 * bracket ** (1.0 / h0))


def spe_limit_box(residual_eigenvalues: np.ndarray, confidence: float) -> float:
    """SPE control limit by Box's (1954) approximation ``g χ²_h``, ``g = θ2/θ1``, ``h = θ1²/θ2``."""
    from scipy.stats import chi2

    t1, t2, _ = _thetas(residual_eigenvalues)
    return float(t2 / t1 * chi2.ppf(confidence, t1 ** 2 / t2))


def autoscale(x: np.ndarray, mean: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """``(x - mean) / scale`` row-wise; shapes (n, w), (w,), (w,)."""
    return (x - mean) / scale


@dataclass(frozen=True)
class Projection:
    """A monitor folded into one rotation of the raw data matrix.

    ``scores = x @ rotation - offset`` are the coordinates of the autoscaled
    row in the full eigenbasis (scaling folded in), and
    ``scores² @ weights`` gives T², SPE and the scaled residual at once.
    """

    rotation: np.ndarray  # (w, w): loadings / scale[:, None]
    offset: np.ndarray  # (w,): (mean / scale) @ loadings
    weights: np.ndarray  # (w, 3): columns T², SPE, scaled residual


def projection(model: PcaModel) -> Projection:
    """The :class:`Projection` of a monitor.

    In the eigenbasis ``s = Wᵀ x`` of an autoscaled row ``x``:
    ``T² = Σ_{j<a} s_j²/λ_j``; ``SPE = ‖(I - P Pᵀ) x‖² = Σ_{j>=a} s_j²``
    (eq. 2-13, ``W2`` orthonormal); the scaled residual of eq. 2-15
    ``‖Σ2^{-1/2} W2ᵀ x‖² = Σ_{a<=j<rank} s_j²/λ_j`` leaves out the
    numerically null directions (their eigenvalue is round-off).
    """
    a, r, w = model.components, model.rank, model.width
    lam = model.eigenvalues
    weights = np.zeros((w, 3))
    weights[:a, 0] = 1.0 / lam[:a]
    weights[a:, 1] = 1.0
    weights[a:r, 2] = 1.0 / lam[a:r]
    rotation = model.loadings / model.scale[:, None]
    return Projection(np.ascontiguousarray(rotation), (model.mean / model.scale) @ model.loadings, weights)


def raw_statistics(x: np.ndarray, proj: Projection) -> np.ndarray:
    """T², SPE (eq. 2-13) and the scaled residual (eq. 2-15) of raw data-matrix rows.

    Parameters
    ----------
    x : ndarray, shape (n, w)
        Rows of the (lagged) data matrix, not autoscaled.
    proj : Projection

    Returns
    -------
    ndarray, shape (n, 3)
        Columns T², SPE, scaled residual.
    """
    from ..compile.rowwise import matmul_columns

    out = np.empty((x.shape[0], 3))
    # each statistic sums its own directions only (eq 2-13: T² over j < a, SPE over j >= a), so the
    # zero weights of the others are never multiplied in
    terms = [(c, np.flatnonzero(proj.weights[:, c])) for c in range(proj.weights.shape[1])]
    # row-wise kernels, not BLAS: a row's result does not depend on how many rows come with it
    # (BLAS picks kernels by shape), so a stream cut into chunks gives the single pass bit for bit
    for lo in range(0, x.shape[0], _BLOCK):  # blocks that stay in cache, not a loop over samples
        s = matmul_columns(np.ascontiguousarray(x[lo:lo + _BLOCK].T), proj.rotation)  # (w, rows)
        s -= proj.offset[:, None]
        np.square(s, out=s)
        acc, tmp = np.empty(s.shape[1]), np.empty(s.shape[1])
        for c, js in terms:
            acc[:] = 0.0
            for j in js:
                np.multiply(s[j], proj.weights[j, c], out=tmp)
                acc += tmp
            out[lo:lo + _BLOCK, c] = acc
    return out


def statistics(xs: np.ndarray, model: PcaModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hotelling T², SPE (eq. 2-13) and the scaled residual (eq. 2-15) of autoscaled rows.

    The direct form of :func:`raw_statistics`: scores ``t = P x``,
    ``T² = Σ_{j<a} t_j²/λ_j``, ``SPE = ‖x - P t‖²`` and
    ``R̄ = ‖Σ2^{-1/2} W2ᵀ x‖²`` over the residual directions of non-zero
    eigenvalue.

    Parameters
    ----------
    xs : ndarray, shape (n, w)
        Autoscaled rows of the data matrix.
    model : PcaModel

    Returns
    -------
    t2, spe, spe_scaled : ndarray, shape (n,)
    """
    a, r = model.components, model.rank
    scores = xs @ model.loadings[:, :r]
    retained = scores[:, :a]
    t2 = np.einsum("ij,ij->i", retained, retained / model.eigenvalues[:a])
    resid = xs - retained @ model.loadings[:, :a].T
    spe = np.einsum("ij,ij->i", resid, resid)
    rest = scores[:, a:]
    spe_scaled = np.einsum("ij,ij->i", rest, rest / model.eigenvalues[a:r])
    return t2, spe, spe_scaled


def contributions(x: np.ndarray, model: PcaModel) -> dict[str, list[Contribution]]:
    """Variable contributions to SPE and T² of one autoscaled data-matrix row.

    Per monitored column (its lags summed):

    * ``contribution``: SPE, the squared residual ``((I - P Pᵀ) x)_i²``;
      T², Qin's complete decomposition ``((P Λ^{-1/2} Pᵀ) x)_i²``; both sum
      over the columns to the statistic itself.
    * ``rbc``: the reconstruction-based contribution of Alcala and Qin (2009),
      ``xᵀ M Ξ (Ξᵀ M Ξ)⁺ Ξᵀ M x`` with ``M = I - P Pᵀ`` (SPE) or
      ``M = P Λ⁻¹ Pᵀ`` (T²) and ``Ξ`` the unit directions of the column's lags:
      the decrease of the statistic when that variable is reconstructed.

    Parameters
    ----------
    x : ndarray, shape (w,)
    model : PcaModel

    Returns
    -------
    dict
        ``{"spe": [...], "t2": [...]}``, each a list of
        :class:`~fddcli.detect.results.Contribution` sorted by decreasing ``rbc``.
    """
    a = model.components
    p = model.loadings[:, :a]
    lam = model.eigenvalues[:a]
    m_spe = np.eye(model.width) - p @ p.T
    m_t2 = (p / lam) @ p.T
    half_t2 = (p / np.sqrt(lam)) @ p.T
    m = len(model.columns)
    groups = [np.arange(j, model.width, m) for j in range(m)]
    out: dict[str, list[Contribution]] = {}
    for name, mat, half in (("spe", m_spe, m_spe), ("t2", m_t2, half_t2)):
        c = (half @ x) ** 2
        mx = mat @ x
        rows = []
        for col, g in zip(model.columns, groups):
            rbc = float(mx[g] @ np.linalg.pinv(mat[np.ix_(g, g)]) @ mx[g])
            rows.append(Contribution(variable=col, contribution=float(c[g].sum()), rbc=rbc))
        out[name] = sorted(rows, key=lambda d: -d.rbc)
    return out


def constant_columns(y: np.ndarray) -> np.ndarray:
    """Which columns of ``y`` (N, m) are constant: standard deviation (ddof = 1) 0, or at most
    :data:`CONSTANT_TOLERANCE` of the column mean's magnitude (round-off around a held value)."""
    if y.shape[0] < 2:
        return np.ones(y.shape[1], dtype=bool)
    std = y.std(axis=0, ddof=1)
    return ~(std > CONSTANT_TOLERANCE * np.abs(y.mean(axis=0)))


def fit_monitor(y: np.ndarray, columns: list[str], lags: int, components: int | None, variance: float | None,
                confidence: float, spe_limit_method: str, file: str, known_columns: tuple[str, ...] = ()) -> PcaModel:
    """The off-line procedure of section 2.4.3.1 on training rows ``y`` (N, m).

    Leaves out the constant columns (:func:`constant_columns`; the result's ``constant`` names
    them), autoscales the (lagged, eq. 2-11) data matrix with its mean and standard
    deviation (ddof = 1), decomposes its covariance (eq. 2-12), keeps
    ``components`` PCs or the fewest reaching ``variance`` of the total — with neither given,
    the fewest reaching :data:`DEFAULT_VARIANCE`, but at most rank − 1 so that SPE has a residual
    subspace (three sensors of one level rarely leave 20 % of the variance to a third PC) — and
    computes the T² and SPE limits (Box's approximation replaces an undefined
    Jackson-Mudholkar limit; ``spe_limit_method`` of the result says which
    was used).  Bad training data raise
    :class:`~fddcli.errors.DataError` naming ``file``.
    """
    n_rows, m = y.shape
    if lags > n_rows:
        raise DataError(f"lag '{lags}' needs at least {lags} rows, but the training data has {n_rows}", file)
    flat = constant_columns(y)
    constant = tuple(c for c, f in zip(columns, flat) if f)
    if flat.all():
        raise DataError(f"every column to monitor is constant in the training data "
                        f"({', '.join(repr(c) for c in constant)}); a monitor needs columns that vary", file)
    if constant:
        y = y[:, ~flat]
        known_columns = tuple(known_columns) + constant
        columns = [c for c, f in zip(columns, flat) if not f]
        m = len(columns)
    x = lagged_matrix(y, lags)
    n, w = x.shape
    if n <= w:
        what = f"{w} columns" if lags == 1 else f"{w} columns ({m} columns x {lags} lags)"
        raise DataError(f"expected more training rows than the {what} of the data matrix, but found {n} rows", file)
    mean = x.mean(axis=0)
    scale = x.std(axis=0, ddof=1)
    lam, vec = eig_covariance((x - mean) / scale)
    rank = int(np.count_nonzero(lam > RANK_TOLERANCE * lam[0])) if lam[0] > 0 else 0  # numerical rank
    if components is None and variance is None:
        a = max(1, min(components_for_variance(lam, DEFAULT_VARIANCE), rank - 1))
    else:
        a = components if components is not None else components_for_variance(lam, variance)
    if a >= rank:
        how = (f"--components '{a}'" if components is not None else
               f"--variance '{variance if variance is not None else DEFAULT_VARIANCE}' selects {a} components and")
        raise DataError(f"{how} leaves no residual subspace for SPE: the data matrix has rank {rank}; "
                        f"expected at most {rank - 1} components", file)
    residual = lam[a:]
    jm = spe_limit_method == "jackson-mudholkar"
    spe_lim = spe_limit_jackson_mudholkar(residual, confidence) if jm else float("nan")
    if not np.isfinite(spe_lim):  # Box's approximation asked for, or Jackson-Mudholkar undefined
        spe_limit_method, spe_lim = "box", spe_limit_box(residual, confidence)
    return PcaModel(tuple(columns), lags, n, a, rank, confidence, spe_limit_method, mean, scale, lam, vec,
                    t2_limit(a, n, confidence), spe_lim, tuple(known_columns), constant)


def leaders(rows) -> list[str]:
    """The variables sharing the largest reconstruction-based contribution of ``rows`` (sorted by
    decreasing ``rbc``, as :func:`contributions` gives them): one name, or every name tied with it
    to within :data:`TIE_TOLERANCE`, in alphabetical order (round-off orders them otherwise). Three
    variables and two PCs always tie for SPE: reconstructing any one of them removes the single
    residual direction's whole share, so no variable stands out."""
    if not rows:
        return []
    top = rows[0].rbc
    return sorted(r.variable for r in rows if abs(top - r.rbc) <= TIE_TOLERANCE * abs(top))


def variance_table(eigenvalues: np.ndarray) -> np.ndarray:
    """Rows ``(pc, eigenvalue, variance %, cumulative %)`` like Table 3.1; shape (w, 4)."""
    lam = np.asarray(eigenvalues, dtype=np.float64)
    pct = 100.0 * lam / lam.sum()
    return np.column_stack([np.arange(1, lam.size + 1), lam, pct, np.cumsum(pct)])


def summary(model: PcaModel, name: str) -> MonitorSummary:
    """A monitor's settings and variance table like the thesis' Table 3.1 (``fdd pca show``); ``name``
    is the monitor file's."""
    return MonitorSummary(
        monitor=name, columns=list(model.columns), lags=model.lags, samples=model.samples,
        components=model.components, rank=model.rank, confidence=model.confidence, t2_limit=model.t2_limit,
        spe_limit=model.spe_limit, spe_limit_method=model.spe_limit_method,
        table=[VarianceRow(pc=int(r[0]), eigenvalue=float(r[1]), variance=float(r[2]), cumulative=float(r[3]))
               for r in variance_table(model.eigenvalues)])


def model_from_spec(spec) -> PcaModel:
    """Arrays of a checked :class:`~fddcli.spec.monitor.MonitorSpec`."""
    return PcaModel(
        tuple(spec.columns), spec.lags, spec.samples, spec.components, spec.rank, spec.confidence,
        spec.spe_limit_method, np.asarray(spec.mean, dtype=np.float64), np.asarray(spec.scale, dtype=np.float64),
        np.asarray(spec.eigenvalues, dtype=np.float64), np.asarray(spec.loadings, dtype=np.float64).T,
        spec.t2_limit, spec.spe_limit, tuple(spec.known_columns))


def monitor_yaml(model: PcaModel) -> str:
    """The monitor file text (``kind: monitor``); numbers round-trip exactly."""
    from ..spec.emit import document, exact, flow, header, quoted

    lines = header("monitor", version=True) + [
        f"columns: {flow(model.columns, quoted)}",
        f"known_columns: {flow(model.known_columns, quoted)}",
        f"lags: {model.lags}",
        f"samples: {model.samples}",
        f"components: {model.components}",
        f"rank: {model.rank}",
        f"confidence: {exact(model.confidence)}",
        f"spe_limit_method: {model.spe_limit_method}",
        f"t2_limit: {exact(model.t2_limit)}",
        f"spe_limit: {exact(model.spe_limit)}",
        "# data-matrix columns: " + ", ".join(model.variables),
        f"mean: {flow(model.mean, exact)}",
        f"scale: {flow(model.scale, exact)}",
        f"eigenvalues: {flow(model.eigenvalues, exact)}",
        "# one eigenvector per principal component, largest eigenvalue first",
        "loadings:",
    ]
    lines += [f"  - {flow(model.loadings[:, j], exact)}" for j in range(model.width)]
    return document(lines)
