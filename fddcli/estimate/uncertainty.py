"""How far to trust an identification: noise level, intervals, fit adequacy (eq 2-18's residual).

The residual of eq 2-18 at the optimum is not white noise: the measured
inputs replayed into the model carry their own noise, which the plant's
dynamics filter into a slowly varying error in the simulated states, so
neighbouring samples are correlated and the textbook interval
x ± 1.96 σ from s² (JᵀJ)⁻¹ is too narrow (it assumes every sample is an
independent observation; and the part due to the inputs' noise is partly
absorbed by the fit, invisible in the residual). This module gives

* :func:`baseline_noise` — the noise level of each fitted signal from the
  residual of the fault-free simulation over a fault-free part of the record
  (the detector's normalisation, used by the trigger and by the adequacy test);
* :func:`hac_covariance` — the covariance of the least-squares estimate with
  the residual's autocorrelation taken into account: the sandwich
  (JᵀJ)⁻¹ Ω (JᵀJ)⁻¹ with Ω the Newey–West (Bartlett-kernel) long-run
  covariance of the per-sample scores Jᵢᵀ rᵢ, bandwidth by Andrews' AR(1)
  plug-in rule;
* :func:`ljung_box` and :func:`adequacy` — whether the fitted fault model
  explains the data: the residual, whitened (by the Kalman innovations of
  the noise the model predicts, :func:`fddcli.estimate.identify.innovations`,
  or else the baseline's AR(1) model), passes the Ljung–Box portmanteau test,
  and its mean square is not much above the baseline noise level.

The part of the error that the residual cannot show — the measured inputs'
noise propagated through the model — is added by
:func:`fddcli.estimate.sensitivity.input_noise_gain`. Pure numpy (scipy for
the χ² tail and Toeplitz solve), shapes in each docstring.
"""
from __future__ import annotations

import numpy as np

from .results import Adequacy, NoiseLevel

#: significance level of the whiteness test below which a fit is inadequate
WHITENESS_ALPHA = 0.01
#: largest mean square of the fit residual, in units of the baseline noise variance, of an adequate fit
COST_RATIO_LIMIT = 2.0
#: what an identification's cost ratio is
RATIO_OF = "residual mean square / baseline noise variance"
#: a residual whose RMS is below this many solver tolerances is an exact fit (noise-free data)
EXACT_FACTOR = 100.0
#: a baseline AR(1) coefficient is used to prewhiten only beyond this many standard errors of 0
#: (3: a white baseline passes for coloured 0.27 % of the time)
AR_SIGNIFICANCE = 3.0


def ar_model(e: np.ndarray, order: int) -> np.ndarray:
    """Yule–Walker AR(order) coefficients of each row of e (r, T); (r, order), zeros for a constant row."""
    from scipy.linalg import solve_toeplitz

    r, T = e.shape
    d = e - e.mean(axis=1, keepdims=True)
    out = np.zeros((r, order))
    for i in range(r):
        c = np.array([np.dot(d[i, k:], d[i, :T - k]) / T for k in range(order + 1)])
        if c[0] <= 0:
            continue
        try:
            out[i] = solve_toeplitz(c[:order], c[1:order + 1])
        except np.linalg.LinAlgError:
            continue
    return out


def whiten(E: np.ndarray, ar: np.ndarray) -> np.ndarray:
    """AR prediction errors eₜ − Σₖ aₖ eₜ₋ₖ of each row of E (r, T) with ar (r, p); (r, T − p)."""
    p = ar.shape[1]
    W = E[:, p:].copy()
    for k in range(1, p + 1):
        W -= ar[:, k - 1:k] * E[:, p - k:E.shape[1] - k]
    return W


def baseline_noise(R: np.ndarray, sel: np.ndarray, floor: np.ndarray, span: tuple[float, float],
                   signals) -> NoiseLevel:
    """Noise level from the fault-free residual R (r, T) of ``signals`` over the baseline samples ``sel`` (T,) bool.

    The AR model is of order 1: higher orders fitted to a short, nearly white
    baseline mostly fit its sampling noise, and whitening with them then
    colours the fit residual. For the same reason a coefficient within
    :data:`AR_SIGNIFICANCE` standard errors (1/√N for white noise of N
    samples) of 0 is taken as 0: a white baseline of 200 samples gives
    |a| ≈ 0.1 by chance, and whitening a white fit residual with that doubles
    its Ljung–Box statistic (a false rejection of the true fault model)."""
    Rb = R[:, sel]
    sigma = np.maximum(np.sqrt(np.mean(Rb ** 2, axis=1)), floor)
    ar = ar_model(Rb, 1)
    ar[np.abs(ar) <= AR_SIGNIFICANCE / np.sqrt(max(int(sel.sum()), 1))] = 0.0
    return NoiseLevel(baseline=[float(span[0]), float(span[1])], samples=int(sel.sum()),
                      sigma={s: float(v) for s, v in zip(signals, sigma)}, ar_order=int(ar.shape[1]),
                      ar={s: [float(c) for c in v] for s, v in zip(signals, ar)}, floor=floor)


def andrews_bandwidth(g: np.ndarray) -> int:
    """Bartlett-kernel bandwidth from Andrews' (1991) AR(1) plug-in rule for scores g (T, p).

    α = Σ 4ρ²σ⁴/((1−ρ)⁶(1+ρ)²) / Σ σ⁴/(1−ρ)⁴ over the score columns, L = 1.1447 (α T)^(1/3),
    at most T/2.
    """
    T = g.shape[0]
    if T < 4:
        return 0
    a, b = g[1:], g[:-1]
    den = np.sum(b * b, axis=0)
    ok = den > 0
    if not np.any(ok):
        return 0
    rho = np.clip(np.sum(a * b, axis=0)[ok] / den[ok], -0.97, 0.97)
    s2 = np.sum((a[:, ok] - rho * b[:, ok]) ** 2, axis=0) / (T - 1)
    num = np.sum(4 * rho ** 2 * s2 ** 2 / ((1 - rho) ** 6 * (1 + rho) ** 2))
    dd = np.sum(s2 ** 2 / (1 - rho) ** 4)
    alpha = num / dd if dd > 0 else 0.0
    return int(min(T // 2, np.ceil(1.1447 * (alpha * T) ** (1.0 / 3.0))))


def hac_covariance(r: np.ndarray, J: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Covariance of a least-squares estimate with autocorrelated residuals (Newey–West sandwich).

    Parameters
    ----------
    r : (T, s) weighted residuals at the optimum (sample-major, s signals).
    J : (T, s, p) their Jacobian.

    Returns
    -------
    cov : (p, p) (JᵀJ)⁻¹ Ω (JᵀJ)⁻¹ · T s/(T s − p),
        Ω = Σ_|l|≤L (1 − |l|/(L+1)) Σᵢ gᵢ gᵢ₋ₗᵀ
        with the scores gᵢ = Jᵢᵀ rᵢ (p,).
    iid : (p, p) the textbook s² (JᵀJ)⁻¹ (independent samples), for comparison.
    L : the bandwidth (lags) used.
    """
    T, s, p = J.shape
    Jf = J.reshape(T * s, p)
    A = np.linalg.pinv(Jf.T @ Jf)
    dof = max(T * s - p, 1)
    iid = float(np.sum(r * r)) / dof * A
    g = np.einsum("tsp,ts->tp", J, r)
    L = andrews_bandwidth(g)
    om = g.T @ g
    for lag in range(1, L + 1):
        c = g[lag:].T @ g[:-lag]
        om += (1.0 - lag / (L + 1.0)) * (c + c.T)
    cov = (A @ om @ A) * (T * s / dof)
    return cov, iid, L


def ljung_box(e: np.ndarray, lags: int) -> tuple[float, int]:
    """Ljung–Box Q = T(T+2) Σₖ ρₖ²/(T−k), k = 1…lags, summed over the rows of e (r, T); (Q, dof)."""
    r, T = e.shape
    d = e - e.mean(axis=1, keepdims=True)
    den = np.sum(d * d, axis=1)
    Q = 0.0
    rows = 0
    for i in range(r):
        if den[i] <= 0:
            continue
        rows += 1
        for k in range(1, lags + 1):
            rho = float(np.sum(d[i, k:] * d[i, :-k]) / den[i])
            Q += T * (T + 2.0) * rho * rho / (T - k)
    return Q, rows * lags


def adequacy(E: np.ndarray, noise: NoiseLevel | None, n_params: int, whitened: np.ndarray | None = None) -> Adequacy:
    """Does the fault model explain the data? E (r, T) is the unweighted fit residual (model − data).

    Adequate when (a) the residual, prewhitened with the baseline's AR(p)
    model (:func:`whiten`, which leaves white noise if the residual is just the
    baseline's noise), passes the Ljung–Box test at level
    :data:`WHITENESS_ALPHA` over min(10, T/5) lags (``whitened`` (r, T'), when
    given, replaces the AR prewhitening: the residual whitened with the noise
    covariance the model predicts), and (b) its mean square is
    at most :data:`COST_RATIO_LIMIT` × the baseline noise variance. A residual
    below the solver's tolerance everywhere is an exact fit (noise-free data):
    adequate, with nothing to test (RMS ≤ :data:`EXACT_FACTOR` × the floor: the
    fit integrates with RK4, the data came from another solver).
    """
    from scipy.stats import chi2

    r, T = E.shape
    if noise is not None and np.all(np.sqrt(np.mean(E ** 2, axis=1)) <= EXACT_FACTOR * noise.floor):
        return Adequacy(adequate=True, cost_ratio=float(np.mean((E / noise.levels[:, None]) ** 2)),
                        cost_ratio_limit=COST_RATIO_LIMIT, ljung_box=None, lags=0, p_value=None, alpha=WHITENESS_ALPHA,
                        exact=True, ratio_of=RATIO_OF)
    ratio = None
    if noise is not None:
        ratio = float(np.sum(E ** 2 / noise.levels[:, None] ** 2) / max(r * T - n_params, 1))
        W = whiten(E, noise.coefficients)
    else:
        W = E
    if whitened is not None:
        W = whitened
    lags = int(max(1, min(10, W.shape[1] // 5)))
    Q, dof = ljung_box(W, lags)
    p = float(chi2.sf(Q, max(dof, 1)))
    ok = p >= WHITENESS_ALPHA and (ratio is None or ratio <= COST_RATIO_LIMIT)
    return Adequacy(adequate=bool(ok), cost_ratio=ratio, cost_ratio_limit=COST_RATIO_LIMIT, ljung_box=float(Q),
                    lags=lags, p_value=p, alpha=WHITENESS_ALPHA, exact=False, ratio_of=RATIO_OF)

