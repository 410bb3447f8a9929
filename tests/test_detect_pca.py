"""PCA monitor kernels against an independent plain-numpy SVD PCA and scipy.stats."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from fddcli.detect.pca import (
    components_for_variance,
    contributions,
    fit_monitor,
    lagged_matrix,
    model_from_spec,
    monitor_yaml,
    spe_limit_box,
    spe_limit_jackson_mudholkar,
    statistics,
    t2_limit,
    variance_table,
)
from fddcli.spec.document import load_text
from fddcli.spec.monitor import check_monitor


def correlated(n, m=6, k=3, noise=0.1, seed=0):
    rng = np.random.default_rng(seed)
    mix = rng.standard_normal((k, m))
    return rng.standard_normal((n, k)) @ mix + noise * rng.standard_normal((n, m)), mix


def fit(y, lags=1, a=2, conf=0.99, method="jackson-mudholkar"):
    cols = [f"x{i}" for i in range(y.shape[1])]
    return fit_monitor(y, cols, lags, a, None, conf, method, "train.csv")


def svd_reference(train, test, a):
    """Textbook PCA by SVD of the autoscaled data (no code shared with fddcli)."""
    mu, sd = train.mean(0), train.std(0, ddof=1)
    x = (train - mu) / sd
    _, s, vt = np.linalg.svd(x, full_matrices=False)
    lam = s ** 2 / (x.shape[0] - 1)
    p = vt[:a].T
    z = (test - mu) / sd
    t = z @ p
    t2 = np.sum(t ** 2 / lam[:a], axis=1)
    e = z - t @ p.T
    return lam, t2, np.sum(e ** 2, axis=1), p


def test_statistics_match_svd_pca():
    train, _ = correlated(500)
    test, _ = correlated(200, seed=1)
    model = fit(train, a=3)
    lam, t2_ref, spe_ref, p_ref = svd_reference(train, test, 3)
    np.testing.assert_allclose(model.eigenvalues, lam, rtol=1e-10, atol=1e-13)
    t2, spe, _ = statistics((test - model.mean) / model.scale, model)
    np.testing.assert_allclose(t2, t2_ref, rtol=1e-9)
    np.testing.assert_allclose(spe, spe_ref, rtol=1e-9)
    # same subspace (eigenvector signs are a convention)
    np.testing.assert_allclose(np.abs(model.loadings[:, :3].T @ p_ref), np.eye(3), atol=1e-9)


def test_scaled_residual_eq_2_15_is_mahalanobis_minus_t2():
    train, _ = correlated(400, noise=0.3)
    test, _ = correlated(50, noise=0.3, seed=3)
    model = fit(train, a=2)
    z = (test - model.mean) / model.scale
    t2, _, scaled = statistics(z, model)
    cov = np.cov((train - model.mean) / model.scale, rowvar=False)
    maha = np.einsum("ij,jk,ik->i", z, np.linalg.inv(cov), z)
    np.testing.assert_allclose(t2 + scaled, maha, rtol=1e-8)


def test_t2_limit_is_the_f_formula():
    a, n, c = 3, 3000, 0.99
    expected = a * (n - 1) * (n + 1) / (n * (n - a)) * stats.f.ppf(c, a, n - a)
    assert t2_limit(a, n, c) == pytest.approx(expected, rel=1e-12)
    # large n: the F limit tends to the chi-square quantile
    assert t2_limit(a, 10 ** 7, c) == pytest.approx(stats.chi2.ppf(c, a), rel=1e-4)


@pytest.mark.parametrize("k", [2, 5, 20])
def test_spe_limits_equal_eigenvalues_are_scaled_chi_square(k):
    # with k equal residual eigenvalues SPE is exactly lam * chi2(k)
    lam = np.full(k, 0.7)
    exact = 0.7 * stats.chi2.ppf(0.99, k)
    assert spe_limit_box(lam, 0.99) == pytest.approx(exact, rel=1e-12)
    assert spe_limit_jackson_mudholkar(lam, 0.99) == pytest.approx(exact, rel=3e-3)


def test_spe_limits_against_weighted_chi_square_monte_carlo():
    # SPE of Gaussian data is sum_j lam_j z_j^2 over the residual eigenvalues; with an uneven
    # spectrum Jackson-Mudholkar is conservative (about +5 % here) and Box liberal (about -4 %)
    lam = np.array([0.9, 0.5, 0.3, 0.1, 0.05])
    rng = np.random.default_rng(7)
    q = (rng.standard_normal((400_000, lam.size)) ** 2) @ lam
    mc = np.quantile(q, 0.99)
    jm, box = spe_limit_jackson_mudholkar(lam, 0.99), spe_limit_box(lam, 0.99)
    assert 1.03 < jm / mc < 1.07
    assert 0.94 < box / mc < 0.98
    assert np.mean(q > jm) == pytest.approx(0.0075, abs=0.001)


def test_box_matches_first_two_moments():
    lam = np.array([2.0, 1.0, 0.25])
    th1, th2 = lam.sum(), (lam ** 2).sum()
    g, h = th2 / th1, th1 ** 2 / th2
    dist = stats.chi2(h, scale=g)
    assert dist.mean() == pytest.approx(th1) and dist.var() == pytest.approx(2 * th2)
    assert spe_limit_box(lam, 0.99) == pytest.approx(dist.ppf(0.99), rel=1e-12)


def test_jackson_mudholkar_undefined_falls_back_to_box():
    lam = np.array([1.0] + [0.1] * 100)  # h0 = 1 - 2*11*1.1/(3*2^2) < 0
    assert np.isnan(spe_limit_jackson_mudholkar(lam, 0.99))


def test_false_alarm_rate_matches_confidence():
    train, mix = correlated(20_000, m=8, k=3, noise=0.3, seed=11)
    test, _ = correlated(20_000, m=8, k=3, noise=0.3, seed=12)
    rng = np.random.default_rng(12)
    test = rng.standard_normal((20_000, 3)) @ mix + 0.3 * rng.standard_normal((20_000, 8))
    model = fit(train, a=3, conf=0.99)
    t2, spe, _ = statistics((test - model.mean) / model.scale, model)
    assert np.mean(t2 > model.t2_limit) == pytest.approx(0.01, abs=0.003)
    assert np.mean(spe > model.spe_limit) == pytest.approx(0.01, abs=0.003)


def test_lagged_matrix_is_eq_2_11():
    y = np.arange(12.0).reshape(6, 2)
    x = lagged_matrix(y, 3)
    assert x.shape == (4, 6)
    np.testing.assert_array_equal(x[0], [0, 1, 2, 3, 4, 5])
    np.testing.assert_array_equal(x[-1], [6, 7, 8, 9, 10, 11])


def test_variance_selection_and_table():
    lam = np.array([2.5028, 2.4724, 1.0022, 0.51344, 0.50919, 0.0, 0.0])
    assert components_for_variance(lam, 0.8) == 3
    assert components_for_variance(lam, 0.7) == 2
    tab = variance_table(lam)
    np.testing.assert_allclose(tab[:3, 3], [35.754, 71.076, 85.393], atol=0.01)
    assert tab[-1, 3] == pytest.approx(100.0)


def test_contributions_sum_to_statistics_and_rbc_isolates_a_sensor_fault():
    train, _ = correlated(3000, m=6, k=2, noise=0.05, seed=5)
    model = fit(train, a=2)
    x = train[10].copy()
    x[4] += 8 * model.scale[4]  # a bias on sensor x4 breaks the correlation
    z = (x - model.mean) / model.scale
    t2, spe, _ = statistics(z[None, :], model)
    c = contributions(z, model)
    assert sum(d.contribution for d in c["spe"]) == pytest.approx(spe[0], rel=1e-9)
    assert sum(d.contribution for d in c["t2"]) == pytest.approx(t2[0], rel=1e-9)
    assert c["spe"][0].variable == "x4"
    # the RBC of the faulty variable is the SPE removed by reconstructing it along its direction
    p = model.loadings[:, :2]
    ct = np.eye(6) - p @ p.T
    xi = np.eye(6)[:, 4]
    f = (xi @ ct @ z) / (xi @ ct @ xi)
    zr = z - f * xi
    assert c["spe"][0].rbc == pytest.approx(spe[0] - zr @ ct @ zr, rel=1e-9)


def test_lagged_rbc_groups_the_lags_of_a_variable():
    train, _ = correlated(2000, m=3, k=1, noise=0.1, seed=8)
    model = fit(train, lags=2, a=2)
    z = np.zeros(model.width)
    z[[1, 4]] = 3.0  # x1 at k-1 and at k
    c = contributions(z, model)
    assert {d.variable for d in c["spe"]} == {"x0", "x1", "x2"}
    assert c["spe"][0].variable == "x1"
    _, spe, _ = statistics(z[None, :], model)
    # reconstructing both lags of the only disturbed variable removes all of SPE
    assert c["spe"][0].rbc == pytest.approx(spe[0], rel=1e-6)


def test_monitor_yaml_round_trips_exactly():
    train, _ = correlated(300, seed=2)
    model = fit(train, lags=2, a=3)
    loaded = load_text(monitor_yaml(model), "m.yaml", expected=("monitor",))
    assert check_monitor(loaded.model, loaded.smap) == []
    back = model_from_spec(loaded.model)
    for key in ("mean", "scale", "eigenvalues", "loadings"):
        np.testing.assert_array_equal(getattr(back, key), getattr(model, key))
    assert (back.t2_limit, back.spe_limit, back.components, back.rank) == (
        model.t2_limit, model.spe_limit, model.components, model.rank)
    assert back.variables[:3] == ["x0[k-1]", "x1[k-1]", "x2[k-1]"] and back.variables[-1] == "x5[k]"


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=0, max_value=10 ** 6), st.integers(min_value=1, max_value=4))
def test_statistics_are_nonnegative_and_invariant_to_units(seed, a):
    train, _ = correlated(120, m=5, k=2, noise=0.2, seed=seed)
    test, _ = correlated(20, m=5, k=2, noise=0.2, seed=seed + 1)
    model = fit(train, a=a)
    t2, spe, scaled = statistics((test - model.mean) / model.scale, model)
    assert (t2 >= 0).all() and (spe >= -1e-12).all() and (scaled >= 0).all()
    units = np.array([1e-3, 1.0, 7.0, 1e4, 0.5])
    m2 = fit(train * units + 3.0, a=a)
    t2b, speb, _ = statistics((test * units + 3.0 - m2.mean) / m2.scale, m2)
    np.testing.assert_allclose(t2b, t2, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(speb, spe, rtol=1e-6, atol=1e-9)
