"""Kernels of the discrete-event core: evolution (eq 4-1, Example 4.5), FO (eqs 4-29, 4-31), αβ sampling."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fddcli.des.evolve import collapse_layout, compose, evolve, evolve_reference, weighted_transitions
from fddcli.des.model import lower
from fddcli.des.observability import AlphaBetaOptions, alpha_beta, dissimilarity, fo_reference, fuzzy_observability
from fddcli.spec.document import load_spec

# memberships: 0 or at least 1e-6, so that products (q_i^3 in max-product) do not underflow
unit = st.one_of(st.just(0.0), st.floats(1e-6, 1.0))
COMPS = ["max-min", "max-product"]


def actuator():
    return lower(load_spec("specs/examples/actuator_fdes.yaml"))


def test_example_4_5_weighted_matrices_and_next_state():
    a = actuator()
    mu = np.array([0.3, 0.6, 0.1])
    f = weighted_transitions(a.structure, mu)
    assert f.tolist() == [[[0, 0.3], [0, 0]], [[0.6, 0], [0, 0]], [[0, 0], [0, 0.1]]]
    q = evolve(a.structure, a.initial, mu[None])
    assert q.tolist() == [[0.9, 0.1], [0.6, 0.3]]
    assert fuzzy_observability(q[1:])[0] == pytest.approx(0.5)


def test_example_4_1_crisp_alpha_from_g_goes_to_p():
    a = actuator()
    q = evolve(a.structure, np.array([1.0, 0.0]), np.array([[1.0, 0, 0]]))
    assert q[1].tolist() == [0.0, 1.0]
    assert fuzzy_observability(q[1:])[0] == 1.0  # Example 4.4: observable


def test_motor_diagnoser_example_section_6_2_4():
    m = lower(load_spec("specs/examples/motor_places.yaml"))
    assert m.places == ("zero_motor", "zero_bearing", "zero_winding", "motor", "bearing", "winding")
    mu = np.zeros((1, 16))
    mu[0, m.events.index("t")], mu[0, m.events.index("u")] = 0.3, 0.7
    q = evolve(m.structure, m.initial, mu)
    assert q[1].tolist() == [0, 0, 0, 0.7, 0.7, 0.7]


def test_fo_one_hot_uniform_and_max_product():
    q = np.array([[0, 1, 0], [0.4, 0.4, 0.4], [0.6, 0.3, 0]])
    assert fuzzy_observability(q).tolist() == [1.0, 0.0, 0.5]
    assert fuzzy_observability(q, "max-product") == pytest.approx([1.0, 0.6, 0.7])
    assert np.isnan(fuzzy_observability(np.zeros((1, 3))))[0]


def test_dissimilarity_matrix_of_example_4_5():
    assert dissimilarity(np.array([[0.6, 0.3]]))[0].tolist() == [[0, 0.6], [0.6, 0]]


@settings(max_examples=200, deadline=None)
@given(arrays(float, st.tuples(st.integers(1, 6), st.integers(1, 7)), elements=unit), st.sampled_from(COMPS))
def test_fo_in_unit_interval_and_equal_to_literal_composition(q, comp):
    fo = fuzzy_observability(q, comp)
    ref = fo_reference(q, comp)
    ok = q.max(axis=1) > 0
    assert np.array_equal(np.isnan(fo), ~ok)
    assert np.all((fo[ok] >= 0) & (fo[ok] <= 1))
    np.testing.assert_allclose(fo[ok], ref[ok], rtol=0, atol=1e-12)


mats = arrays(float, (3, 3), elements=unit)


@settings(max_examples=150, deadline=None)
@given(mats, mats, mats, st.sampled_from(COMPS))
def test_composition_is_associative(a, b, c, comp):
    np.testing.assert_allclose(compose(compose(a, b, comp), c, comp), compose(a, compose(b, c, comp), comp),
                               atol=1e-12)


@settings(max_examples=150, deadline=None)
@given(mats, mats, mats, st.sampled_from(COMPS))
def test_composition_is_monotone(a, d, b, comp):
    bigger = np.maximum(a, d)
    assert np.all(compose(bigger, b, comp) >= compose(a, b, comp) - 1e-15)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 5), st.integers(1, 4), st.integers(1, 6), st.integers(0, 10_000), st.sampled_from(COMPS))
def test_compiled_evolution_matches_reference_and_stays_in_unit_interval(n, m, t, seed, comp):
    rng = np.random.default_rng(seed)
    # some events without any transition, some memberships exactly 0 (both are skipped by the kernel)
    s = rng.random((m, n, n)) * (rng.random((m, n, n)) < 0.6) * (rng.random((m, 1, 1)) < 0.8)
    q0 = rng.random((2, n))
    mu = rng.random((2, t, m)) * (rng.random((2, t, m)) < 0.7)
    out = evolve(s, q0, mu, comp)
    # the collapsed form max_i T(q_i, max_e T(mu_e, F_e)) rounds exactly as the reference
    np.testing.assert_array_equal(out, evolve_reference(s, q0, mu, comp))
    assert np.all((out >= 0) & (out <= 1))


def test_collapse_layout_transposes_drops_empty_events_and_cuts_spans():
    s = np.zeros((3, 2, 2))
    s[0, 0, 1] = 0.3          # F_0[G, P]: flat index j * n + i = 2
    s[2] = [[0.6, 0], [0, 0.1]]
    flat, active, span = collapse_layout(s)
    assert flat.tolist() == [[0, 0, 0.3, 0], [0, 0, 0, 0], [0.6, 0, 0, 0.1]]
    assert active.tolist() == [0, 2] and span.tolist() == [[2, 3], [0, 4]]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.booleans())
def test_alpha_to_beta_is_monotone(seed, crisp):
    rng = np.random.default_rng(seed)
    s = (rng.random((3, 4, 4)) < 0.4).astype(float) * (1.0 if crisp else rng.random((3, 4, 4)))
    obs = np.array([True, True, False])
    levels = [0.0, 0.3, 0.5, 0.8, 0.9, 0.99, 1.0]
    _, bounds, admitted = zip(*alpha_beta(lambda q, mu: evolve(s, q, mu), s, obs, levels,
                                               AlphaBetaOptions(horizon=5, samples=300, seed=seed), crisp=crisp))
    assert all(b1 >= b2 for b1, b2 in zip(bounds, bounds[1:]))
    assert all(k1 >= k2 for k1, k2 in zip(admitted, admitted[1:]))
    assert admitted[0] == 300 and 0 <= bounds[0] <= 1


def test_alpha_beta_is_seeded_and_an_unobservable_model_has_beta_one():
    a = actuator()
    sim = lambda q, mu: evolve(a.structure, q, mu)  # noqa: E731
    sampling = AlphaBetaOptions(horizon=4, samples=500, seed=7)
    r1 = alpha_beta(sim, a.structure, a.observable, [0.5, 1.0], sampling)
    r2 = alpha_beta(sim, a.structure, a.observable, [0.5, 1.0], sampling)
    assert r1 == r2
    [(level, bound, admitted)] = alpha_beta(sim, a.structure, np.zeros(3, bool), [1.0], sampling)
    assert (level, admitted) == (1.0, 500) and bound > 0.9


def test_a_state_with_every_membership_zero_stays_zero():
    a = actuator()
    mu = np.array([[0.0, 0, 0], [0.3, 0.6, 0.1], [1, 1, 1]])
    q = evolve(a.structure, a.initial, mu)
    assert q.tolist() == [[0.9, 0.1], [0, 0], [0, 0], [0, 0]]
