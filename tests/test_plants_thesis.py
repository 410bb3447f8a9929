"""The shipped plants against published numbers and independent hand-written equations."""
from __future__ import annotations

import numpy as np
import pytest

from fddcli.plants import load_plant
from fddcli.plants.inspect import controllability_rank, observability_rank
from fddcli.simulate.run import simulate


@pytest.fixture(scope="module")
def quad(request):
    from pathlib import Path

    return load_plant(Path(__file__).resolve().parents[1] / "specs" / "quadruple_tank.yaml")


def _spec(name):
    from pathlib import Path

    return load_plant(Path(__file__).resolve().parents[1] / "specs" / f"{name}.yaml")


def test_quadruple_tank_equilibrium_and_gain(quad):
    # Johansson 2000, P-: h0 = (12.4, 12.7, 1.8, 1.4) cm (rounded), steady-state gain of y = kc h
    np.testing.assert_allclose(quad.x0, [12.4, 12.7, 1.8, 1.4], atol=0.2)
    A, B, C, D = quad.linearize()
    G0 = -C @ np.linalg.solve(A, B)
    np.testing.assert_allclose(G0, [[2.6, 1.5], [1.4, 2.8]], atol=0.06)
    assert controllability_rank(A, B) == 4


def test_quadruple_tank_leak_is_rejected_by_the_pi_loops(quad):
    tr = simulate(quad, "leak_tank1_noiseless")
    after = tr.t >= 350
    np.testing.assert_allclose(tr.f[0], np.where(after, 0.3 * 0.071, 0.0))
    assert np.all(tr.f[1:] == 0)
    # integral action brings h1 and h2 back to their setpoints; v1 compensates the leak
    np.testing.assert_allclose(tr.x[:2, -1], quad.x0[:2], atol=0.02)
    np.testing.assert_allclose(tr.x[:2, 349], quad.x0[:2], atol=1e-6)
    assert tr.u[0, -1] > 4.0 and tr.u[0, 349] == pytest.approx(3.0, abs=1e-4)
    assert np.all((tr.u >= 0) & (tr.u <= 10))


def test_quadruple_tank_scenario_two_and_noise(quad):
    tr = simulate(quad, "leak_tanks23", seed=1)
    assert tr.f[1, -1] == pytest.approx(0.6 * 0.057)
    assert tr.f[2, -1] == pytest.approx(0.2 * 0.071)
    clean = simulate(quad, "leak_tanks23", noise=False)
    assert np.std(tr.x - clean.x) == pytest.approx(0.1, rel=0.1)


def test_quadruple_tank_saturation_and_anti_windup():
    from fddcli.plants import plant_from_text
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "specs" / "quadruple_tank.yaml").read_text()
    # a leak three times the outlet: beyond the declared bounds (which a scenario must respect), so widened
    text = text.replace("nominal: 0.071, bounds: [0, 0.071], description: leak hole in tank 1",
                        "nominal: 0.071, bounds: [0, 0.2], description: leak hole in tank 1")
    text += ("  huge_leak:\n    duration: 1500\n    faults:\n"
             "      a_leak1: {value: 0.2, profile: intermittent, start: 100, end: 400, mean_on: 1000, mean_off: 1000}\n")
    p = plant_from_text(text, "q.yaml")
    tr = simulate(p, "huge_leak", seed=0)
    on = tr.f[0] > 0
    assert on[150] and not on[500]
    assert tr.u[0, 300] == 10.0  # saturated while the leak is open
    # with back-calculation the loop recovers without a long wind-up overshoot of h1
    assert tr.x[0, 700:].max() < p.x0[0] + 3.0
    np.testing.assert_allclose(tr.x[0, -1], p.x0[0], atol=0.05)


def test_two_tank_equilibrium_eq_4_22():
    p = _spec("two_tank")
    u = np.array([0.5, 1.0])
    xe = p.equilibrium(u, np.array([3.0, 3.0]))
    h = (0.5 * 5.0 / 0.3) ** 2 / (2 * 9.8)
    np.testing.assert_allclose(xe, [h, h], rtol=1e-9)
    tr = simulate(p)  # both valves open: the free equilibrium (14.2 m) is above the 9 m tank
    assert tr.x[0].max() == pytest.approx(9.0)
    assert np.all(tr.x <= 9.0) and np.all(tr.x >= 0.0)


def test_two_tank_event_sequences():
    p = _spec("two_tank")
    crisp = simulate(p, "crisp_events")
    fuzzy = simulate(p, "fuzzy_events")
    assert set(np.unique(crisp.u)) <= {0.0, 1.0}
    assert np.any((fuzzy.u > 0) & (fuzzy.u < 1))
    assert crisp.x[0, 0] == fuzzy.x[0, 0] == 4.5


@pytest.fixture(scope="module")
def motor():
    return _spec("induction_motor")


def _hand_motor_rhs(x, V, f, TL, xM=0.0, Rs=0.0, Tdamp=0.0, xLS=0.0):
    """Eqs 3-7...3-11 written out independently of the spec."""
    w, pa, pb, ia, ib, th = x
    rs, rr, Lls, Llr, Lm, J, npp = 0.435, 0.816, 0.002, 0.002, 0.06931, 0.089, 2
    M = Lm * (1 - xM / 100)
    Ls = (Lls + Lm) * (1 - xLS / 100)
    Lr = Llr + Lm
    rsf = rs * (1 - Rs / 100)
    sg = 1 - M ** 2 / (Ls * Lr)
    Te = npp * M / Lr * (pa * ib - pb * ia)
    damp = Tdamp / 100 * 11.9 * w / 179.0708  # 1710 r/min
    k = (M ** 2 * rr + Lr ** 2 * rsf) / (sg * Ls * Lr ** 2)
    return np.array([
        (Te - TL - damp) / J,
        -rr / Lr * pa - npp * w * pb + rr / Lr * M * ia,
        -rr / Lr * pb + npp * w * pa + rr / Lr * M * ib,
        M * rr / (sg * Ls * Lr ** 2) * pa + npp * M / (sg * Ls * Lr) * w * pb - k * ia + V * np.cos(th) / (sg * Ls),
        M * rr / (sg * Ls * Lr ** 2) * pb - npp * M / (sg * Ls * Lr) * w * pa - k * ib + V * np.sin(th) / (sg * Ls),
        2 * np.pi * f])


@pytest.mark.parametrize("faults", [{}, {"Tdamp": 10.0}, {"xM": 10.0, "Rs": 10.0, "xLS": 10.0},
                                    {"xM": 5.0, "Rs": 5.0, "xLS": 5.0, "Tdamp": 50.0}])
def test_motor_equations_match_a_hand_written_model(motor, faults):
    rng = np.random.default_rng(1)
    p = motor.params.copy()
    for k, v in faults.items():
        p[motor.faults[k].param_index] = v
    for _ in range(5):
        x = rng.normal(size=6) * [50, 0.5, 0.5, 10, 10, 3]
        got = motor.rhs(0.0, x, np.array([200.0, 60.0, 5.0]), p)
        np.testing.assert_allclose(got, _hand_motor_rhs(x, 200.0, 60.0, 5.0, **faults), rtol=1e-10)


def test_motor_bearing_scale(motor):
    # Tdamp = 10 (thesis friction coefficient 1) is 10 % of rated torque at rated speed
    x = np.array([179.0708, 0, 0, 0, 0, 0])
    p = motor.params.copy()
    base = motor.rhs(0.0, x, motor.u0, p)[0]
    p[motor.faults["Tdamp"].param_index] = 10.0
    assert (base - motor.rhs(0.0, x, motor.u0, p)[0]) * 0.089 == pytest.approx(1.19)


def test_motor_rated_slip_and_no_load_speed(motor):
    from fddcli.spec.plant import Scenario

    sync = 2 * np.pi * 60 / 2
    loaded = simulate(motor, Scenario(duration=1.2))
    speed = loaded.y[motor.measured.index("speed")]
    slip = 1 - speed[-1] / sync
    assert 0.03 < slip < 0.07  # Krause's machine: 1710 r/min = 5 % at 220 V; 5.1 % here at 200 V
    assert loaded.y[motor.measured.index("torque"), -1] == pytest.approx(11.9, rel=1e-3)
    free = simulate(motor, Scenario(duration=1.2, inputs={"TL": 0.0}))
    assert free.y[motor.measured.index("speed"), -1] == pytest.approx(sync, rel=1e-3)
    # the three phase voltages: balanced, 200 V line rms
    v = loaded.y[:3]
    np.testing.assert_allclose(v.sum(axis=0), 0.0, atol=1e-9)
    assert np.sqrt(np.mean((v[0] - v[1]) ** 2)) == pytest.approx(200.0, rel=1e-3)


def test_motor_scenarios_declare_the_thesis_faults(motor):
    sc = motor.scenarios
    for name in ("diag_bearing", "diag_winding", "diag_both", "bearing_incipient"):
        assert name in sc
    ev = sc["diag_bearing"].faults["Tdamp"]
    assert (ev.profile, ev.value, ev.start, ev.end) == ("incipient", 10.0, 2.4, 3.0)
    assert {k: (v.value, v.start) for k, v in sc["diag_both"].faults.items()} == {
        "xM": (5.0, 2.35), "Rs": (5.0, 2.35), "xLS": (5.0, 2.35), "Tdamp": (50.0, 2.35)}


def test_helicopter_model_from_the_lynx_matrices():
    p = _spec("helicopter")
    A, B, C = p.matrices["A"], p.matrices["B"], p.matrices["C"]
    # book entries at their reordered places: roll damping L_p, Z due to collective, heading row
    assert A[3, 3] == pytest.approx(-11.5704956054688)
    assert B[2, 2] == pytest.approx(-4.82063293457031)
    np.testing.assert_allclose(A[8], [0, 0, 0, 0, -0.05348, 1, 0, 0, 0])
    assert not B[:, 4].any()
    ev = np.sort_complex(np.linalg.eigvals(A))
    assert np.isclose(ev.real.max(), 0.2343, atol=1e-3)  # the unstable oscillatory mode of the Lynx
    assert controllability_rank(A, B[:, :4]) == 9
    assert observability_rank(A, C) < 9  # heading psi is not seen by u v w p q r


def test_helicopter_tail_incidence_fault_is_undetectable():
    from fddcli.spec.plant import Scenario

    p = _spec("helicopter")
    base = simulate(p, "nominal")
    sc = p.scenarios["nominal"]
    faulty = simulate(p, Scenario(duration=1, inputs=sc.inputs,
                                  faults={"tail_incidence": {"value": 1.0, "start": 0.02}}))
    np.testing.assert_allclose(faulty.y, base.y, rtol=0, atol=1e-8)
    rotor = simulate(p, "abrupt_rotor")
    assert np.abs(rotor.y - base.y).max() > 1e-3


def test_gas_pipeline_network_equations():
    p = _spec("gas_pipeline")
    net = p.network
    assert (len(net.nodes), len(net.pipes)) == (11, 12)  # Figure 3.39: 23 equations
    tr = simulate(p, "single_pipe5")
    P = np.concatenate([tr.y[:5, 0], tr.x[:, 0]])
    q = tr.y[5:17, 0]
    d = np.zeros(11)
    d[1:5] = tr.u[1:, 0]
    d[0] = -tr.y[17, 0]
    d[5:] = q[0::2] - q[1::2]  # leak = inflow − outflow of each hypothetical node
    r = net.residual(P, q, d)
    assert np.abs(r).max() < 1e-3
    leak5 = d[5 + 4]
    assert leak5 == pytest.approx(0.10 * abs(p.network_spec.nominal_flow[4]), rel=1e-6)
    assert np.abs(d[5:9]).max() < 1e-3 and abs(d[10]) < 1e-3
    # analytic Jacobian against central differences
    z = np.concatenate([P, q, d])
    J = net.jacobian(P, q, d)
    num = np.empty_like(J)
    for j in range(z.size):
        h = 1e-6 * max(1.0, abs(z[j]))
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        num[:, j] = (net.residual(zp[:11], zp[11:23], zp[23:]) - net.residual(zm[:11], zm[11:23], zm[23:])) / (2 * h)
    np.testing.assert_allclose(J, num, rtol=1e-5, atol=1e-2)


def test_gas_pipeline_weymouth_constant_and_leaks_move_pressures():
    from fddcli.plants.network import weymouth_constant

    a = weymouth_constant(3.22, 520, 14.73, 8, 0.6, 520, 0.015, 0.9)
    assert a == pytest.approx(3.22 * 520 / 14.73 * np.sqrt(8 ** 5 / (0.6 * 520 * 0.015 * 0.9)))
    p = _spec("gas_pipeline")
    nominal = simulate(p, "nominal").y[:5, 0]
    for sc in ("single_pipe5", "single_pipe3", "single_pipe6", "multiple_56", "multiple_234",
               "multiple_3456", "multiple_23456"):
        drop = nominal - simulate(p, sc).y[:5, 0]
        assert drop[0] == 0 and drop[1:].max() > 1.0  # psi: a leak is measurable


def test_quadruple_tank_pplus_operating_point(quad):
    # Johansson 2000, P+: h0 = (12.6, 13.0, 4.8, 4.9) cm at v0 = 3.15 V
    tr = simulate(quad, "pplus_open_loop", noise=False)
    np.testing.assert_allclose(tr.x[:, 0], [12.6, 13.0, 4.8, 4.9], atol=0.2)
    np.testing.assert_allclose(tr.x[:, 99], tr.x[:, 0], atol=1e-6)
    assert tr.u[0, 150] == pytest.approx(3.465) and tr.u[1, 150] == pytest.approx(3.15)
    # the P- plant object is unchanged by the scenario's overrides
    assert quad.params[quad.param_names.index("gamma1")] == 0.70
