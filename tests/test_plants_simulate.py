"""Simulation: analytic solutions, fault models and profiles exactly as declared, noise, seeds."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.plants.faults import Profile, intermittent_switches
from fddcli.plants import plant_from_text
from fddcli.simulate.run import simulate

TANK = """\
fdd: 1
kind: plant
name: tank
type: ode
parameters: {tau: 2.0}
states: {h: {initial: 1.0}}
inputs: {q: {nominal: 0.0}}
equations: {h: -h/tau + q}
outputs:
  y: h
faults:
  bias: {kind: additive, states: {h: 1.0}}
  ybias: {kind: additive, outputs: {y: 1.0}}
  gain: {kind: sensor, output: y, offset: 0}
  loss: {kind: actuator, input: q}
  stuck: {kind: stuck, input: q}
  slower: {kind: component}
solver: {rtol: 1.0e-10, atol: 1.0e-12}
scenarios:
  nominal: {duration: 4, dt: 0.5}
"""


def tank(extra: str = "", equations: str = "h: -h/tau + q"):
    return plant_from_text(TANK.replace("h: -h/tau + q", equations) + extra, "tank.yaml")


def test_linear_tank_decays_exponentially():
    tr = simulate(tank())
    np.testing.assert_allclose(tr.t, np.arange(9) * 0.5)
    np.testing.assert_allclose(tr.x[0], np.exp(-tr.t / 2.0), rtol=1e-8)
    np.testing.assert_allclose(tr.y[0], tr.x[0])


def test_additive_state_fault_eq_1_9():
    tr = simulate(tank(), {"bias": 1.0})  # constant from t = 0: h' = -h/2 + 1
    np.testing.assert_allclose(tr.x[0], 2.0 - np.exp(-tr.t / 2.0), rtol=1e-8)
    assert np.all(tr.f[0] == 1.0)


def test_abrupt_fault_starts_exactly_at_t0():
    extra = "  step:\n    faults: {bias: {value: 0.5, start: 1.0}}\n    duration: 3\n    dt: 0.25\n"
    tr = simulate(tank(extra), "step")
    t = tr.t
    after = t >= 1.0
    expect = np.where(after, 1.0 + (np.exp(-0.5) - 1.0) * np.exp(-(t - 1.0) / 2.0), np.exp(-t / 2.0))
    np.testing.assert_allclose(tr.x[0], expect, rtol=1e-8)
    np.testing.assert_array_equal(tr.f[0], np.where(after, 0.5, 0.0))


def test_incipient_ramp_and_output_faults():
    extra = ("  ramp:\n    faults:\n      ybias: {value: 2, profile: incipient, start: 1, end: 3}\n"
             "      gain: {percent: 50, start: 2}\n")
    p = tank(extra.replace("percent: 50", "value: 0.5"))
    tr = simulate(p, "ramp")
    ramp = np.clip((tr.t - 1) / 2, 0, 1) * 2
    np.testing.assert_allclose(tr.f[1], ramp)
    sigma = np.where(tr.t >= 2, 0.5, 1.0)  # sensor Σ = 1 − f, offset 0 (eq 1-5), on y + E f
    np.testing.assert_allclose(tr.y[0], sigma * (tr.x[0] + ramp), rtol=1e-12)


def test_actuator_loss_and_stuck_eq_1_2():
    extra = ("  act:\n    duration: 4\n    inputs: {q: {steps: [[0, 1.0], [2, 3.0]]}}\n    faults: {loss: {value: 0.25, start: 1}}\n"
             "  hold:\n    duration: 4\n    inputs: {q: {steps: [[0, 1.0], [2, 3.0]]}}\n    faults: {stuck: {value: 1, start: 1}}\n")
    p = tank(extra)
    tr = simulate(p, "act")
    cmd = np.where(tr.t >= 2, 3.0, 1.0)
    # the input's own column is the command, applied.<input> what the plant receives (u_f of eq 1-2)
    assert tr.applied == ("q",)
    np.testing.assert_allclose(tr.u[0], cmd)
    np.testing.assert_allclose(tr.u_applied[0], np.where(tr.t >= 1, 0.75 * cmd, cmd))
    tr = simulate(p, "hold")
    np.testing.assert_allclose(tr.u[0], cmd)
    np.testing.assert_allclose(tr.u_applied[0], 1.0)  # stuck at its value at t = 1 despite the step at t = 2
    np.testing.assert_allclose(tr.x[0, -1], 2.0 + (1.0 - 2.0) * np.exp(-2.0), rtol=1e-8)


def test_component_fault_enters_the_equations():
    p = tank(equations="h: -h/(tau + slower) + q")
    tr = simulate(p, {"slower": 2.0})
    np.testing.assert_allclose(tr.x[0], np.exp(-tr.t / 4.0), rtol=1e-8)


def test_state_limits_clamp():
    p = plant_from_text(TANK.replace("h: {initial: 1.0}", "h: {initial: 1.0, max: 1.5}")
                        .replace("q: {nominal: 0.0}", "q: {nominal: 5.0}"), "t.yaml")
    tr = simulate(p)
    assert tr.x.max() == pytest.approx(1.5)
    assert np.all(np.diff(tr.x[0]) >= -1e-12)


def test_replayed_inputs_and_x0():
    p = tank()
    t = np.linspace(0, 2, 5)
    tr = simulate(p, None, t, x0=np.array([0.0]), inputs=np.ones((1, 5)))
    np.testing.assert_allclose(tr.x[0], 2.0 * (1.0 - np.exp(-t / 2.0)), rtol=1e-8)


def test_noise_is_seeded_and_has_the_declared_sigma():
    extra = "  noisy: {duration: 2000, dt: 1, noise: {outputs: 0.1, inputs: {q: 0.2}}}\n"
    p = tank(extra)
    a = simulate(p, "noisy", seed=3)
    b = simulate(p, "noisy", seed=3)
    c = simulate(p, "noisy", seed=4)
    np.testing.assert_array_equal(a.y, b.y)
    assert not np.array_equal(a.y, c.y)
    clean = simulate(p, "noisy", noise=False)
    assert np.std(a.y - clean.y) == pytest.approx(0.1, rel=0.1)
    assert np.std(a.u - clean.u) == pytest.approx(0.2, rel=0.1)
    np.testing.assert_array_equal(a.x, clean.x)


def test_intermittent_profile_follows_declared_means():
    rng = np.random.default_rng(0)
    sw = intermittent_switches(0.0, 20000.0, 2.0, 6.0, rng)
    on = sw[1::2] - sw[0::2]
    off = sw[2::2] - sw[1:-1:2]
    assert on.mean() == pytest.approx(2.0, rel=0.1)
    assert off.mean() == pytest.approx(6.0, rel=0.1)
    prof = Profile("intermittent", 3.0, 0.0, 20000.0, sw)
    t = np.linspace(0, 20000, 200001)
    assert np.mean(prof.value(t) == 3.0) == pytest.approx(0.25, abs=0.02)


def test_intermittent_fault_in_a_run():
    extra = ("  blink:\n    duration: 50\n    dt: 0.5\n"
             "    faults: {bias: {value: 1, profile: intermittent, start: 5, end: 45, mean_on: 3, mean_off: 4}}\n")
    p = tank(extra)
    tr = simulate(p, "blink", seed=7)
    f = tr.f[0]
    assert set(np.unique(f)) == {0.0, 1.0}
    assert np.all(f[tr.t < 5] == 0) and np.all(f[tr.t >= 45] == 0)
    np.testing.assert_array_equal(f, simulate(p, "blink", seed=7).f[0])


@settings(max_examples=50, deadline=None)
@given(st.floats(0, 10), st.floats(0.01, 10), st.floats(-5, 5))
def test_profile_values(start, length, mag):
    t = np.linspace(0, 25, 501)
    ab = Profile("abrupt", mag, start).value(t)
    np.testing.assert_array_equal(ab, np.where(t >= start, mag, 0.0))
    ramp = Profile("incipient", mag, start, start + length).value(t)
    assert np.all(ramp[t <= start] == 0)
    np.testing.assert_allclose(ramp[t >= start + length], mag)
    inside = (t > start) & (t < start + length)
    np.testing.assert_allclose(ramp[inside], mag * (t[inside] - start) / length, atol=1e-300)


def test_discrete_state_space():
    text = """\
fdd: 1
kind: plant
name: d
type: state_space
states: {x: {initial: 1.0}}
inputs: {u: {}}
matrices: {A: [[0.5]], B: [[1.0]], dt: 0.1}
faults:
  drift: {kind: additive, states: {x: 1.0}}
scenarios:
  nominal: {duration: 1}
  kick: {duration: 1, faults: {drift: {value: 1, start: 0.5}}}
"""
    p = plant_from_text(text, "d.yaml")
    tr = simulate(p)
    np.testing.assert_allclose(tr.x[0], 0.5 ** np.arange(11))
    tr = simulate(p, "kick")
    assert tr.x[0, 6] == pytest.approx(0.5 ** 6 + 1.0)


def test_continuous_state_space_matches_expm():
    from scipy.linalg import expm

    text = """\
fdd: 1
kind: plant
name: c
type: state_space
states: {x1: {initial: 1.0}, x2: {initial: 0.0}}
inputs: {u: {}}
outputs: {y: {}}
matrices: {A: [[0, 1], [-2, -0.5]], B: [[0], [1]], C: [[1, 0]]}
faults:
  weak: {kind: parameter, entries: {A: [[1, 0]]}}
solver: {rtol: 1.0e-10, atol: 1.0e-12}
scenarios:
  nominal: {duration: 3, dt: 0.5}
"""
    p = plant_from_text(text, "c.yaml")
    A = np.array([[0, 1], [-2, -0.5]])
    tr = simulate(p)
    expect = np.array([expm(A * t) @ [1.0, 0.0] for t in tr.t]).T
    np.testing.assert_allclose(tr.x, expect, atol=1e-8)
    tr = simulate(p, {"weak": 0.5})  # A[1,0] scaled by (1 − 0.5) (eq 1-10)
    A2 = np.array([[0, 1], [-1, -0.5]])
    expect = np.array([expm(A2 * t) @ [1.0, 0.0] for t in tr.t]).T
    np.testing.assert_allclose(tr.x, expect, atol=1e-8)
    np.testing.assert_allclose(tr.y[0], tr.x[0])


def test_input_disturbance_reaches_the_plant_and_is_seeded():
    extra = "  dist: {duration: 200, dt: 0.5, disturbances: {q: 0.5}}\n"
    p = tank(extra)
    a = simulate(p, "dist", seed=5)
    b = simulate(p, "dist", seed=5)
    np.testing.assert_array_equal(a.x, b.x)
    assert np.std(a.u[0]) == pytest.approx(0.5, rel=0.15)  # recorded input is what the plant received
    assert np.std(a.x[0, 40:]) > 0.1  # the disturbance moves the state (no measurement noise here)


def test_bind_and_batch_agree_with_point_calls():
    p = tank(equations="h: -h/(tau + slower) + q*sqrt(abs(h))")
    rng = np.random.default_rng(0)
    X = rng.normal(size=(1, 7))
    U = rng.normal(size=(1, 7))
    pv = p.params.copy()
    pv[p.faults["slower"].param_index] = 0.5
    batch = p.rhs(0.0, X, U, pv)
    bound = p.rhs.bind(pv)
    for j in range(7):
        assert p.rhs(0.0, X[:, j], U[:, j], pv)[0] == pytest.approx(batch[0, j], rel=1e-14)
        assert bound(0.0, X[:, j], U[:, j])[0] == pytest.approx(batch[0, j], rel=1e-14)
    A, B, C, D = p.linearize(np.array([1.0]), np.array([0.0]), pv)
    assert A[0, 0] == pytest.approx(-1 / 2.5, rel=1e-6) and B[0, 0] == pytest.approx(1.0, rel=1e-6)


def test_state_space_parameter_faults_batch_over_p():
    text = """\
fdd: 1
kind: plant
name: c
type: state_space
states: {x1: {}, x2: {}}
inputs: {u: {}}
matrices: {A: [[0, 1], [-2, -0.5]], B: [[0], [1]], C: [[1, 0], [0, 2]]}
outputs: {y1: {}, y2: {}}
faults:
  weak: {kind: parameter, entries: {A: [[1, 0]], C: [[1, 1]]}}
scenarios:
  nominal: {}
"""
    p = plant_from_text(text, "c.yaml")
    X = np.array([[1.0, 2.0], [3.0, 4.0]])
    P = np.array([[0.0, 0.5]])
    dx = p.rhs(0.0, X, np.zeros((1, 2)), P)
    np.testing.assert_allclose(dx[:, 0], [3.0, -2 - 1.5])
    np.testing.assert_allclose(dx[:, 1], [4.0, -1 * 2 - 2.0])
    y = p.output(0.0, X, np.zeros((1, 2)), P)
    np.testing.assert_allclose(y, [[1.0, 2.0], [6.0, 4.0]])


def test_progress_is_reported_per_segment():
    extra = "  step:\n    faults: {bias: {value: 0.5, start: 1.0}}\n    duration: 3\n"
    seen = []
    simulate(tank(extra), "step", progress=lambda t, end: seen.append((t, end)))
    assert seen == [(1.0, 3.0), (3.0, 3.0)]


def test_a_pi_loop_reads_its_sensor_with_the_additive_bias(cli, tmp_path):
    # eq 1-9: y = Cx + Du + Ef is what the sensor reports, so a loop closed on a biased sensor moves the
    # true state by the bias and holds the reported one at its setpoint (the loop once read the true y)
    import numpy as np

    out = {}
    for scenario in ("nominal_pi", "temperature_bias_pi"):
        path = tmp_path / f"{scenario}.csv"
        r = cli("simulate", "specs/cstr.yaml", "--scenario", scenario, "--no-noise", "-o", path)
        assert r.code == 0, r.err
        names = path.read_text().splitlines()[0].split(",")
        out[scenario] = dict(zip(names, np.loadtxt(path, delimiter=",", skiprows=1)[-1]))
    healthy, biased = out["nominal_pi"], out["temperature_bias_pi"]
    assert biased["fault.T_bias"] == 2.0
    assert biased["y_T"] == pytest.approx(healthy["y_T"], abs=0.05)  # the loop holds the reported T
    assert biased["T"] == pytest.approx(healthy["T"] - 2.0, abs=0.05)  # the true T moves by the bias
