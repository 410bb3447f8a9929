"""Event generator, detector and recurrent diagnoser kernels (thesis 5.2.3, 5.2.4, 6.2)."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).parent))

from fuzzy_factory import random_inputs, random_system  # noqa: E402

from fddcli.compile.lower import lower  # noqa: E402
from fddcli.compile.program import CompiledSystem  # noqa: E402
from fddcli.diagnose.detector import gate, residual_alarms  # noqa: E402
from fddcli.diagnose.engine import Binding, lower_rules, run_rule_program, run_transition_matrices  # noqa: E402
from fddcli.diagnose.events import TABLE_6_1_EVENTS, alphabet_names, normalise, product_alphabet  # noqa: E402
from fddcli.priority import rank_faults  # noqa: E402


def test_table_6_1_order_speed_label_fastest():
    labels = ["ZR", "SR", "MR", "BR"]
    names = alphabet_names([labels, labels])
    assert len(names) == 16 == len(TABLE_6_1_EVENTS)
    # Table 6.1: f = (speed SR, current ZR), i = (ZR, SR), u = (BR, BR)
    table = dict(zip(TABLE_6_1_EVENTS, names))
    assert table["e"] == "ZR_ZR" and table["f"] == "SR_ZR" and table["i"] == "ZR_SR"
    assert table["l"] == "BR_SR" and table["r"] == "ZR_BR" and table["u"] == "BR_BR"
    speed = np.eye(4)[[1]]  # crisp SR
    current = np.eye(4)[[0]]  # crisp ZR
    ev = product_alphabet([speed, current])
    assert ev.shape == (1, 16) and ev[0, TABLE_6_1_EVENTS.index("f")] == 1.0 and ev.sum() == 1.0


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=4, max_size=4), st.lists(st.floats(0, 1), min_size=3, max_size=3))
def test_product_alphabet_laws(a, b):
    a, b = np.array([a]), np.array([b])
    prod = product_alphabet([a, b], "product")
    mn = product_alphabet([a, b], "min")
    assert prod.shape == mn.shape == (1, 12)
    assert np.all(prod <= mn + 1e-15)  # product <= min for memberships in [0, 1]
    assert np.isclose(prod.sum(), a.sum() * b.sum())
    assert np.isclose(mn.max(), min(a.max(), b.max()))


def test_normalise_clips_and_magnitude():
    r = normalise(np.array([[0.5, -3.0], [-0.2, 1.0]]), np.array([1.0, 2.0]), np.array([False, True]))
    assert r.tolist() == [[0.5, 1.0], [-0.2, 0.5]]


def test_detector_persistence_and_hysteresis():
    r = np.array([0, 0.2, 0.05, 0.2, 0.2, 0.15, 0.08, 0.06, 0.06, 0.5])[:, None]
    a = residual_alarms(r, [0.1], [2], [0.03]).ravel()
    # raised after two consecutive exceedances (rows 3-4), held above 0.07, released after two below
    assert a.astype(int).tolist() == [0, 0, 0, 0, 1, 1, 1, 1, 0, 0]
    assert gate(a[:, None], latch=True).astype(int).tolist() == [0, 0, 0, 0, 1, 1, 1, 1, 1, 1]
    assert gate(a[:, None], latch=False).astype(int).tolist() == a.astype(int).tolist()


def test_transition_form_section_6_2_4_example():
    # places 1-6 of Table 6.4; events t, u move places 1-3 to 4-6
    F = np.zeros((2, 6, 6))
    F[:, :3, 3:] = 1.0
    q = run_transition_matrices(np.array([[0.3, 0.7]]), np.ones(1, bool), [0.6, 0.8, 0.9, 0, 0, 0], F)
    assert q.tolist() == [[0, 0, 0, 0.7, 0.7, 0.7]]


def test_transition_form_holds_while_gate_closed():
    F = np.ones((1, 2, 2))
    q = run_transition_matrices(np.full((3, 1), 0.4), np.array([False, True, False]), [1.0, 0.0], F)
    assert q.tolist() == [[1.0, 0.0], [0.4, 0.4], [0.4, 0.4]]


@pytest.mark.parametrize("seed", range(8))
def test_merged_rule_bases_equal_compiled_engine(seed):
    rng = np.random.default_rng(seed)
    s1, r1, g1 = random_system(rng)
    s2, r2, g2 = random_system(rng)
    for m in ("and_method", "or_method", "implication", "aggregation", "defuzzification", "resolution"):
        s2 = s2.model_copy(update={m: getattr(s1, m)})
    X1, X2 = random_inputs(rng, g1, 40), random_inputs(rng, g2, 40)
    Y1 = CompiledSystem("a", lower(s1, r1), (), ()).evaluate(X1)
    Y2 = CompiledSystem("b", lower(s2, r2), (), ()).evaluate(X2)
    n1, n2, o1, o2 = len(s1.inputs), len(s2.inputs), len(s1.outputs), len(s2.outputs)
    prog = lower_rules([Binding(s1, r1, tuple(range(n1)), tuple(range(o1))),
                        Binding(s2, r2, tuple(range(n1, n1 + n2)), tuple(range(o1, o1 + o2)))],
                       n1 + n2, o1 + o2)
    H = run_rule_program(prog, np.hstack([X1, X2]), np.ones(40, bool), np.ones(40), np.zeros(o1 + o2), False)
    # FDES places are memberships: outputs are clipped to [0, 1]
    np.testing.assert_allclose(H, np.clip(np.hstack([Y1, Y2]), 0, 1), atol=1e-12)


def _feedback_system():
    from fuzzy_factory import rule, system, variable

    tri = [("lo", "trimf", [-1, 0, 1]), ("hi", "trimf", [0, 1, 2])]
    s = system([variable("r", 0, 1, tri), variable("q", 0, 1, tri)], [variable("q_next", 0, 1, tri)])
    rules = (rule([(1, 1), (2, 1)], [(1, 1)]), rule([(1, 2)], [(1, 2)]), rule([(2, 2)], [(1, 2)], weight=0.8))
    return s, rules


def test_recurrent_fdes_and_fdeds_match_a_step_by_step_loop():
    s, rules = _feedback_system()
    compiled = CompiledSystem("fb", lower(s, rules), ("r", "q"), ("q_next",))
    rng = np.random.default_rng(3)
    r = rng.uniform(0, 1, 60)
    prog = lower_rules([Binding(s, rules, (0, 1), (0,))], 1, 1)
    dt = np.full(60, 0.01)
    fdes = run_rule_program(prog, r[:, None], np.ones(60, bool), dt, [0.1], False)[:, 0]
    fdeds = run_rule_program(prog, r[:, None], np.ones(60, bool), dt, [0.1], True, [3.0])[:, 0]
    q1 = q2 = 0.1
    for k in range(60):  # the independent path: one compiled evaluation per step
        q1 = float(np.clip(compiled.evaluate([[r[k], q1]])[0, 0], 0, 1))
        q2 = float(np.clip(q2 + 3.0 * compiled.evaluate([[r[k], q2]])[0, 0] * 0.01, 0, 1))
        assert fdes[k] == pytest.approx(q1, abs=1e-12)
        assert fdeds[k] == pytest.approx(q2, abs=1e-12)


def test_batched_run_equals_single_runs():
    s, rules = _feedback_system()
    prog = lower_rules([Binding(s, rules, (0, 1), (0,))], 1, 1)
    rng = np.random.default_rng(5)
    data = rng.uniform(0, 1, (4, 30, 1))
    g = rng.random((4, 30)) > 0.2
    batch = run_rule_program(prog, data, g, np.ones((4, 30)), [0.2], False)
    for b in range(4):
        np.testing.assert_array_equal(batch[b], run_rule_program(prog, data[b], g[b], np.ones(30), [0.2], False))


def test_rank_faults_by_degree_then_peak():
    out = rank_faults(["a", "b", "c"], [0.6, 0.9, 0.6], [0.7, 0.9, 0.8], [1.0, 2.0, None], "fdes",
                      keep=[True, True, True])
    assert [(f.name, f.rank) for f in out] == [("b", 1), ("c", 2), ("a", 3)]
    assert out[0].percent == 90.0 and out[1].as_dict()["first_time"] is None


def test_one_fdes_kernel_serves_des_run_and_the_transition_form():
    # q' = max_e q o T(mu_e, F_e) with the composition's t-norm (Example 4.5): the transition form and
    # 'fdd des run' give the same states; a fractional F under max-product weighs q * mu * F
    from fddcli.des.evolve import evolve

    F = np.zeros((2, 2, 2))
    F[0, 0, 1], F[1, 0, 0], F[1, 1, 1] = 0.5, 1.0, 0.3
    mu = np.array([[0.8, 0.0], [0.4, 0.9], [0.0, 0.6]])
    for comp in ("max-min", "max-product"):
        q = run_transition_matrices(mu, np.ones(3, bool), [1.0, 0.0], F, comp)
        np.testing.assert_array_equal(q, evolve(F, np.array([1.0, 0.0]), mu, comp)[1:])
    first = run_transition_matrices(mu[:1], np.ones(1, bool), [1.0, 0.0], F, "max-product")
    assert first.tolist() == [[0.0, 0.8 * 0.5]]  # 0.4, where q o min(mu, F) gave 0.5
    assert run_transition_matrices(mu[:1], np.ones(1, bool), [1.0, 0.0], F, "max-min").tolist() == [[0.0, 0.5]]


def test_example_4_5_on_the_transition_form():
    # f(alpha) = [[0, 1], [0, 0]], f(beta) = [[1, 0], [0, 0]], f(sigma) = [[0, 0], [0, 1]] weighted
    # 0.3, 0.6, 0.1; from q0 = [0.9, 0.1] the thesis gets [0.6, 0.3] (max-min, as it computes)
    F = np.zeros((3, 2, 2))
    F[0, 0, 1] = F[1, 0, 0] = F[2, 1, 1] = 1.0
    q = run_transition_matrices(np.array([[0.3, 0.6, 0.1]]), np.ones(1, bool), [0.9, 0.1], F)
    assert q.tolist() == [[0.6, 0.3]]
