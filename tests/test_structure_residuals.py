"""Structural residuals (``fdd residuals --method structural``) and isolation by consistency (``fdd diagnose``).

The property of issue 27: on a shipped plant, a scenario's fault alarms exactly the residuals whose
fault signature holds it, and a healthy run alarms none, with the default selection (one set per
signature, the smallest that runs at the operating point) and the default thresholds (calibrated on
the plant's own healthy nominal runs, with and without its declared noise, seed 0; the runs here
use seed 1).
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.api.structure import residual_bank, write_structural_residuals
from fddcli.data import Table
from fddcli.plants import load_plant
from fddcli.simulate.run import simulate

_PLANTS: dict = {}


def _plant(name):
    if name not in _PLANTS:
        path = f"specs/{name}.yaml"
        _PLANTS[name] = (path, load_plant(path))
    return _PLANTS[name]


def _table(name, scenario, rows=None, noise=True, seed=1, inputs=None, t_eval=None):
    path, plant = _plant(name)
    tr = simulate(plant, scenario, t_eval, seed=seed, noise=noise, inputs=inputs)
    cols, data = tr.columns()
    return path, plant, tr, Table(tuple(cols), data[:rows] if rows else data, f"{name}-{scenario}")


def _alarmed(name, scenario, rows=None):
    path, plant, tr, table = _table(name, scenario, rows)
    rep = write_structural_residuals(path, table, False)
    active = {f for k, f in enumerate(tr.faults) if np.any(tr.f[k][: rows or None])}
    alarmed = {r.name for r in rep.residuals if r.peak > r.threshold}
    expected = {r.name for r in rep.residuals if active & set(r.faults)}
    return alarmed, expected, rep


CASES = [
    ("three_tank", "nominal"), ("three_tank", "leak1"), ("three_tank", "clog12"), ("three_tank", "bias_y2"),
    ("three_tank", "pump1_loss_pi"),
    ("dc_motor", "nominal"), ("dc_motor", "voltage_loss"), ("dc_motor", "current_bias"),
    ("dc_motor", "current_bias_pi"), ("dc_motor", "friction"),
    ("cstr", "nominal"), ("cstr", "coolant_loss"), ("cstr", "temperature_bias"), ("cstr", "catalyst_decay"),
    ("cstr", "temperature_bias_pi"),  # the PI's kick at the bias onset: a step, held (zero-order hold)
    ("two_tank", "nominal"), ("two_tank", "crisp_events"), ("two_tank", "valve1_stuck"),
    ("quadruple_tank", "nominal"),  # noise on the inputs only: the calibrated threshold propagates it
    ("quadruple_tank", "leak_tank1_noiseless"),
    ("examples/example_5_1", "nominal"), ("examples/example_5_2", "nominal"),
]


@pytest.mark.parametrize("plant, scenario", CASES)
def test_a_fault_alarms_exactly_its_signature_and_a_healthy_run_none(plant, scenario):
    alarmed, expected, rep = _alarmed(plant, scenario, 500 if plant == "quadruple_tank" else None)  # leak at 350 s
    assert alarmed == expected, [(r.name, r.faults, round(r.peak / r.threshold, 2)) for r in rep.residuals]
    if expected:  # the faults' residuals well above their thresholds (>= 2.0 x), the others well below (<= 0.65 x)
        assert min(r.peak / r.threshold for r in rep.residuals if r.name in expected) > 1.5
    assert all(r.peak / r.threshold < 0.7 for r in rep.residuals if r.name not in expected)


def test_the_default_selection_keeps_the_sets_isolability():
    bank, s = residual_bank("specs/three_tank.yaml")
    # one set per signature, the smallest: MSO10 (5 equations) for {a_leak1, clog12, pump1}, not MSO5 (8)
    assert bank.names == ("r.MSO10", "r.MSO16", "r.MSO18")
    assert [p.faults for p in bank.plans] == [("a_leak1", "clog12", "pump1"), ("clog12",), ("bias_y2",)]
    assert [p.residual for p in bank.plans] == ["out:y1", "out:y3", "out:y3"]
    # calibrated on the healthy nominal runs: each residual compares a level sensor with a level the generator
    # integrates slowly from the others, so its noise is nearly its own sensor's, 6 sigma of 1 mm over the nominal
    np.testing.assert_allclose(bank.threshold, [0.006 / 0.351, 0.006 / 0.204, 0.006 / 0.204], rtol=0.05)
    # dc_motor: the smallest selections {MSO1, MSO5, MSO6} and {MSO3, MSO7, MSO8} give the same isolability; the
    # second's worst calibrated threshold is the smaller (0.0126 against 0.0132), and each of its residuals sees
    # one fault: friction, the current sensor's bias, the voltage loss
    bank, _ = residual_bank("specs/dc_motor.yaml")
    assert bank.names == ("r.MSO3", "r.MSO7", "r.MSO8")
    assert [p.faults for p in bank.plans] == [("b_fric",), ("i_bias",), ("V_loss",)]
    assert max(bank.threshold) < max(residual_bank("specs/dc_motor.yaml", ["MSO1", "MSO5", "MSO6"])[0].threshold)


def test_the_calibrated_threshold_propagates_input_noise():
    """quadruple_tank declares noise on its inputs (0.1 V) and none on its sensors: the residuals integrate the
    levels from the noisy pump voltages, so the threshold is that noise through the tanks, far above the floor
    100 rtol; a run with 0.1 V input noise (another seed) stays under it, and one with 0.6 V (the peaks
    grow with the noise: 0.25 and 1.5 times the thresholds) does not."""
    from fddcli.spec.plant import NoiseDecl, Scenario

    bank, _ = residual_bank("specs/quadruple_tank.yaml")
    assert np.all(bank.threshold > 100 * 100 * 1e-6)
    path, plant = _plant("quadruple_tank")
    peaks = []
    for sigma in (0.1, 0.6):
        tr = simulate(plant, Scenario(noise=NoiseDecl(inputs=sigma)), seed=5, t_eval=np.arange(250.0))
        cols, data = tr.columns()
        rep = write_structural_residuals(path, Table(tuple(cols), data, "q"), False)
        peaks.append([r.peak / r.threshold for r in rep.residuals])
    assert max(peaks[0]) < 0.8 and min(peaks[1]) > 1.0, peaks


def test_a_residual_equals_a_hand_written_scipy_generator():
    """three_tank MSO18: h3 integrated from the measured y2 and Q2, r = (y3 - h3)/nominal(y3); the reference reads
    y2 as the plant produced it (its level and the bias stepping at 300 s), the generator from the samples
    (a cubic where smooth, held over the bias's step)."""
    from scipy.integrate import solve_ivp

    path, plant, tr, table = _table("three_tank", "bias_y2", noise=False)
    rep = write_structural_residuals(path, table, False)
    assert rep.residuals[2].name == "r.MSO18"
    from fddcli.structure.residuals import stream_bank

    bank, _ = residual_bank(path, ["MSO18"])
    out = []
    stream_bank(bank, float(tr.t[-1]), iter([table]), "x", False, out.append)
    r = np.vstack(out)[:, 1]
    t, (Q1, Q2), (y1, y2, y3) = tr.t, tr.u, tr.y
    A, Sn, az, g = 0.0154, 5.0e-5, 0.5, 9.81

    bias = tr.f[list(tr.faults).index("bias_y2")]

    def f(tt, h3):  # the measured y2 as the plant made it: the level h2 plus the bias, a step at its onset
        h2 = np.interp(tt, t, tr.x[1]) + bias[max(int(np.searchsorted(t, tt, side="right")) - 1, 0)]
        q2 = np.interp(tt, t, Q2)
        q23 = az * Sn * np.sign(h2 - h3) * np.sqrt(2 * g * np.abs(h2 - h3))
        return (q2 + q23 - az * Sn * np.sqrt(2 * g * h3)) / A

    ref = solve_ivp(f, (t[0], t[-1]), [plant.x0[2]], t_eval=t, rtol=1e-10, atol=1e-13, max_step=1.0)
    expected = np.clip((y3 - ref.y[0]) / 0.204, -1, 1)
    np.testing.assert_allclose(r, expected, rtol=0, atol=5e-5)  # the generator runs at the spec's rtol 1e-6
    assert np.abs(expected).max() > 0.05  # the bias shows: the comparison is not of zeros


@settings(max_examples=6, deadline=None)
@given(level=st.floats(0.6, 1.4), at=st.integers(25, 150), plant=st.sampled_from(["dc_motor", "cstr"]))
def test_noise_free_healthy_residuals_are_zero(level, at, plant):
    """Zero up to the sampling: a generator integrates its MSO's states driven by the measured signals, read
    between samples as a cubic where they are smooth and as a zero-order hold at a step (the input here
    steps at sample ``at``, as scenario steps do). What is left is the solver's step across the step: its
    dense output at the step's sample interpolates a right-hand side that jumps inside the step (a grid of
    9 levels x 6 onsets: worst 8.1e-3 of nominal, CSTR, a 40 % coolant step into its 2.5-sample valve lag,
    one sample long; DC motor 2.0e-4), so the bound is 1 % of nominal, below the faults' (tests above: 2.1x
    to 32x the thresholds)."""
    from fddcli.spec.plant import Scenario, Signal

    path, p = _plant(plant)
    t = np.arange(0.0, 5.0 + 1e-9, 0.02)
    steps = {u: Signal(steps=[(0.0, float(v)), (float(t[at]), float(v) * level)]) for u, v in zip(p.inputs, p.u0)}
    _, _, tr, table = _table(plant, Scenario(inputs=steps), noise=False, t_eval=t)
    rep = write_structural_residuals(path, table, False)
    assert max(r.peak for r in rep.residuals) < 1e-2


def test_streaming_in_chunks_gives_the_one_pass_bits(cli, tmp_path):
    _, _, tr, table = _table("dc_motor", "voltage_loss")
    data = tmp_path / "run.csv"
    data.write_text(tr.to_csv())
    one = write_structural_residuals("specs/dc_motor.yaml", table, tmp_path / "one.csv")
    res = cli("residuals", "specs/dc_motor.yaml", data, "--method", "structural", "--chunk-rows", "7",
              "-o", tmp_path / "seven.csv")
    assert res.code == 0, res.err
    assert (tmp_path / "seven.csv").read_bytes() == (tmp_path / "one.csv").read_bytes()
    assert one.samples == tr.t.size


def test_residuals_then_diagnose_isolate_by_consistency(cli, tmp_path):
    for scenario, faults, code in (("clog12", ["clog12"], 1), ("bias_y2", ["bias_y2"], 1), ("nominal", [], 0)):
        _, _, tr, _ = _table("three_tank", scenario)
        data = tmp_path / f"{scenario}.csv"
        data.write_text(tr.to_csv())
        out = tmp_path / f"r_{scenario}.csv"
        res = cli("residuals", "specs/three_tank.yaml", data, "--method", "structural", "-o", out)
        assert res.code == 0, res.err
        side = json.loads((tmp_path / f"r_{scenario}.csv.fdd.json").read_text())
        assert side["method"] == "structural" and side["faults"] == ["a_leak1", "clog12", "pump1", "bias_y2"]
        assert side["fsm"] == [[True, True, True, False], [False, True, False, False], [False, False, False, True]]
        res = cli("diagnose", out, "--json")
        assert res.code == code, res.err
        doc = json.loads(res.out)
        assert doc["faults"] == faults
        if scenario == "clog12":  # MSO10 alarms first (a_leak1, clog12 and pump1 consistent), then MSO16 leaves clog12
            assert doc["alarmed"] == ["r.MSO10", "r.MSO16"]
            assert doc["residuals"][0]["first_alarm"] < doc["residuals"][1]["first_alarm"]
            assert doc["consistent_since"][0] == pytest.approx(doc["residuals"][0]["first_alarm"])
        if scenario == "bias_y2":
            assert doc["alarmed"] == ["r.MSO18"]
            assert doc["consistent_since"][0] == pytest.approx(doc["residuals"][2]["first_alarm"])
    raw = tmp_path / "raw.csv"  # --raw residuals: the thresholds follow them into the outputs' units
    assert cli("residuals", "specs/three_tank.yaml", tmp_path / "clog12.csv", "--method", "structural", "--raw",
               "-o", raw).code == 0
    doc = json.loads(cli("diagnose", raw, "--json").out)
    assert doc["faults"] == ["clog12"]
    assert doc["residuals"][0]["threshold"] == pytest.approx(0.006, rel=0.05)  # 6 sigma of the 1 mm level noise, in m
    # the same signatures given explicitly, a threshold above every residual: nothing alarms
    res = cli("diagnose", tmp_path / "r_clog12.csv", "--signatures", tmp_path / "r_nominal.csv.fdd.json",
              "--threshold", "0.9", "--json")
    assert (res.code, json.loads(res.out)["alarmed"]) == (0, [])


def test_residuals_json_is_the_signature_document(cli, tmp_path):
    _, _, tr, _ = _table("cstr", "coolant_loss")
    data = tmp_path / "run.csv"
    data.write_text(tr.to_csv())
    res = cli("residuals", "specs/cstr.yaml", data, "--method", "structural", "--json", "--mso", "MSO10")
    assert res.code == 0, res.err
    doc = json.loads(res.out)
    assert [(r["name"], r["equation"], r["faults"]) for r in doc["residuals"]] == [("r.MSO10", "out:y_qc",
                                                                                     ["qc_loss"])]
    assert doc["fsm"] == [[True, False, False]]
    path = tmp_path / "fsm.json"
    path.write_text(res.out)
    res = cli("residuals", "specs/cstr.yaml", data, "--method", "structural", "--mso", "MSO10", "-o",
              tmp_path / "r.csv")
    res = cli("diagnose", tmp_path / "r.csv", "--signatures", path, "--match", "exact", "--json")
    assert (res.code, json.loads(res.out)["faults"]) == (1, ["qc_loss"])


def test_bad_requests_are_one_line_and_exit_2(cli, tmp_path):
    _, _, tr, _ = _table("three_tank", "nominal", rows=50)
    data = tmp_path / "run.csv"
    data.write_text(tr.to_csv())
    res = cli("residuals", "specs/three_tank.yaml", data, "--method", "structural", "--mso", "MSO1")
    assert res.code == 2
    assert "MSO set 'MSO1' of plant 'three_tank' has no residual generator under integral causality" in res.err
    res = cli("residuals", "specs/three_tank.yaml", data, "--method", "structural", "--mso", "MSO99")
    assert res.code == 2 and "no MSO set 'MSO99'" in res.err
    res = cli("residuals", "specs/three_tank.yaml", data, "--mso", "MSO5")
    assert res.code == 2 and "applies to --method structural only" in res.err
    res = cli("residuals", "specs/three_tank.yaml", data, data, "--method", "structural", "-o", tmp_path / "out/")
    assert res.code == 2 and "structural residuals run one data file at a time" in res.err
    res = cli("diagnose", data, "--rules", "specs/motor_diagnoser.yaml", "--match", "exact")
    assert res.code == 2 and "diagnose structural residuals, without --rules" in res.err
    res = cli("diagnose", data)  # no --rules and no structural sidecar
    assert res.code == 2 and "missing option '--rules'" in res.err
    missing = tmp_path / "cut.csv"
    missing.write_text("time,Q1\n0,1\n1,1\n")
    res = cli("residuals", "specs/three_tank.yaml", missing, "--method", "structural")
    assert res.code == 4 and "missing columns 'Q2', 'y1', 'y2', 'y3'" in res.err


def test_consistency_rules_on_a_hand_made_signature_matrix():
    from fddcli.diagnose.consistency import ConsistencyStream, Signatures, consistent

    S = np.array([[1, 1, 0], [0, 1, 1], [0, 0, 1]], dtype=bool)  # residuals x faults
    assert consistent([True, False, False], S).tolist() == [True, True, False]
    assert consistent([True, False, False], S, "exact").tolist() == [True, False, False]
    assert consistent([True, True, False], S).tolist() == [False, True, False]
    assert consistent([False, True, True], S).tolist() == [False, False, True]
    assert consistent([True, False, True], S).tolist() == [False, False, False]  # no single fault explains it
    assert consistent([False, False, False], S).tolist() == [False, False, False]
    sig = Signatures(("a", "b", "c"), ("f1", "f2", "f3"), S, np.full(3, 0.5))
    rng = np.random.default_rng(3)
    r = rng.uniform(-1, 1, (40, 3)) * np.array([0.4, 0.7, 0.6])
    t = np.arange(40.0)
    whole = ConsistencyStream(sig, sig.thresholds, 2).push(t, r)
    parts = ConsistencyStream(sig, sig.thresholds, 2)
    pieces = [parts.push(t[i:i + 7], r[i:i + 7]) for i in range(0, 40, 7)]
    for k in range(2):
        np.testing.assert_array_equal(whole[k], np.vstack([p[k] for p in pieces]))


LOOP = """fdd: 1
kind: plant
name: loop
type: ode
description: two states seen only through three nonlinear sensors, each reading both
states:
  x1: {initial: 1.0}
  x2: {initial: 2.0}
inputs:
  u: {nominal: 1.0}
equations:
  x1: u - x1
  x2: 2*u - x2
outputs:
  y1: {expr: x1 + x2, nominal: 3}
  y2: {expr: x1*x2 + x1, nominal: 3}
  y3: {expr: x1 - x2^3, nominal: 7}
faults:
  b3: {kind: additive, outputs: {y3: 1}}
duration: 5
dt: 0.05
scenarios:
  nominal: {}
  bias:
    faults:
      b3: {value: 0.5, start: 2}
"""


def test_an_algebraic_loop_is_solved_by_newton_as_scipy_solves_it(tmp_path):
    """MSO10 = {y1, y2, y3}: x1 and x2 solved together from y2 and y3 (a Hall block of two), r = y1 - x1 - x2."""
    from scipy.optimize import fsolve

    from fddcli.api.structure import resgen
    from fddcli.structure.residuals import stream_bank

    spec = tmp_path / "loop.yaml"
    spec.write_text(LOOP)
    gen = resgen(str(spec), ["MSO10"]).generators[0]
    assert [(s.how, s.unknowns, s.equations) for s in gen.steps] == [("solve", ["x1", "x2"], ["out:y2", "out:y3"])]
    plant = load_plant(str(spec))
    t = np.arange(0.0, 5.0 + 1e-9, 0.05)
    u = 1.0 + 0.5 * np.sin(t)[None, :]
    for scenario in ("nominal", "bias"):
        tr = simulate(plant, scenario, t, inputs=u, noise=False)
        cols, data = tr.columns()
        bank, _ = residual_bank(str(spec), ["MSO10"])
        blocks = []
        stream_bank(bank, t[-1], iter([Table(tuple(cols), data[i:i + 7], "x") for i in range(0, t.size, 7)]), "x",
                    False, blocks.append, 7)
        r = np.vstack(blocks)[:, 1]
        y1, y2, y3 = tr.y
        ref = []
        for k in range(t.size):
            x1, x2 = fsolve(lambda x: [x[0] * x[1] + x[0] - y2[k], x[0] - x[1] ** 3 - y3[k]], [1.0, 2.0],
                            xtol=1e-13)
            ref.append((y1[k] - x1 - x2) / 3.0)
        np.testing.assert_allclose(r, ref, rtol=0, atol=1e-9)
        if scenario == "nominal":
            assert np.abs(r).max() < 1e-12
        else:
            assert np.abs(r[t >= 2]).min() > 1e-3 and np.abs(r[t < 2]).max() < 1e-12  # the bias shows from 2 s


SS = """fdd: 1
kind: plant
name: ss2
type: state_space
states:
  x1: {initial: 0}
  x2: {initial: 0}
inputs:
  u: {nominal: 1}
outputs:
  y1: {nominal: 2}
  y2: {nominal: 1}
matrices:
  A: [[-1.0, 0.5], [0.0, -2.0]]
  B: [[0.0], [1.0]]
  C: [[1.0, 0.0], [0.0, 1.0]]
  D: [[0.0], [0.0]]
faults:
  b1: {kind: additive, outputs: {y1: 1}}
  act: {kind: actuator, input: u}
duration: 10
dt: 0.05
scenarios:
  nominal: {}
"""


@pytest.mark.parametrize("fault, alarmed", [(None, set()), ("b1", {"r.MSO2"}), ("act", {"r.MSO3"})])
def test_a_state_space_plant_reads_its_matrices(tmp_path, fault, alarmed):
    spec = tmp_path / "ss2.yaml"
    spec.write_text(SS)
    plant = load_plant(str(spec))
    from fddcli.spec.plant import Scenario, Signal, Sine

    t = np.arange(0.0, 10.0 + 1e-9, 0.05)
    u = Signal(sine=Sine(amplitude=1.0, frequency=1 / (2 * np.pi), offset=1.0))  # 1 + sin(t): smooth, read as a cubic
    tr = simulate(plant, Scenario(inputs={"u": u}, faults={fault: {"value": 0.3}} if fault else {}), t, noise=False)
    cols, data = tr.columns()
    rep = write_structural_residuals(str(spec), Table(tuple(cols), data, "ss2"), False)
    assert [(r.name, r.faults) for r in rep.residuals] == [("r.MSO2", ["b1"]), ("r.MSO3", ["act"])]
    assert {r.name for r in rep.residuals if r.peak > r.threshold} == alarmed


def test_the_helicopter_runs_a_small_selection_of_its_19188_sets():
    """The default selection tests each signature's sets for a generator by one matching (not by computing
    19,188 generators, about 2 min): 4 residuals, every one sensitive to param3, so the rotor faults alarm all
    four; a healthy run of other stick frequencies alarms none."""
    from fddcli.spec.plant import Scenario, Signal, Sine

    path, plant = _plant("helicopter")
    bank, _ = residual_bank(path)
    assert bank.names == ("r.MSO18621", "r.MSO19082", "r.MSO19177", "r.MSO19187")
    assert all("param3" in p.faults for p in bank.plans)
    freqs = (0.9, 0.6, 0.4, 1.2, 0.8)
    sticks = {u: Signal(sine=Sine(amplitude=0.01, frequency=f)) for u, f in zip(plant.inputs, freqs)}
    for scenario, alarmed in ((Scenario(inputs=sticks), set()), ("abrupt_rotor_stuck", set(bank.names))):
        _, _, tr, table = _table("helicopter", scenario, rows=200)  # 0.4 s: the rotor faults start at 0.02 s
        rep = write_structural_residuals(path, table, False)
        assert {r.name for r in rep.residuals if r.peak > r.threshold} == alarmed, \
            [(r.name, r.peak / r.threshold) for r in rep.residuals]


_MOTOR: list = []


def _motor_bank():
    """The induction motor's default bank, built once for the tests that run it."""
    if not _MOTOR:
        _MOTOR.append(residual_bank(_plant("induction_motor")[0]))
    return _MOTOR[0]


def test_a_healthy_step_of_the_motor_supply_alarms_nothing():
    """The supply steps 200 -> 160 V and 60 -> 50 Hz at a sample (row 304, the supply angle at 0.8 pi) of a
    healthy start-up. MSO3135 reads the phase voltages, which jump with V there: the cubic through the two
    rows after the step read 10x its threshold into the intervals before it (the voltage_drop scenario);
    their values as the voltages would have gone on (Bank.continued) alarm nothing (0.55 of it)."""
    from fddcli.spec.plant import Scenario
    from fddcli.structure.residuals import stream_bank

    bank, _ = _motor_bank()
    _, plant = _plant("induction_motor")
    at = 304 * plant.dt_sample
    supply = Scenario(inputs={"V": {"steps": [[0, 200], [at, 160]]}, "f": {"steps": [[0, 60], [at, 50]]}})
    _, _, tr, table = _table("induction_motor", supply, t_eval=np.arange(345) * plant.dt_sample)
    out = []
    stream_bank(bank, float(tr.t[-1]), iter([table]), "x", False, out.append)
    peak = np.abs(np.vstack(out)[:, 1:]).max(axis=0) / bank.threshold
    assert peak.max() < 1.0 and peak[1] > 0.1  # MSO3135 sees the start-up, not the step


def test_the_induction_motor_takes_steady_generators_and_alarms_exactly_its_faults():
    """The motor starts from standstill. The default selection takes, per signature, a generator that
    computes its unknowns at the operating point and whose solve steps have a constant Jacobian
    (MSO3290's residual is the torque sensor, not a current solved from Te = np M/Lr (psi_ra isb -
    psi_rb isa), whose Jacobian is the flux, zero at standstill), and among the selections of equal
    isolability the one of least worst calibrated threshold: not the earlier choice MSO1231, which
    integrates the speed from the torque of fluxes integrated with that speed (the current-fed motor, open
    loop) and drifts off a healthy start (its threshold 0.39 against 0.048 at most; calibrated in the
    selection, so asking for it again costs nothing). The shipped winding_then_bearing's faults (winding
    -3 %, friction coefficient 3) with their onsets moved to 0.9 s and 1.2 s, run to 1.3 s (780 samples, a
    third of the shipped scenario's cost): nothing alarms before 0.9 s, exactly the winding's residuals
    until 1.2 s (8.5x and 1.8x), then the bearing's too (210x)."""
    from fddcli.structure.generators import generator
    from fddcli.structure.residuals import stream_bank, varying_unknowns

    path, plant = _plant("induction_motor")
    bank, s = _motor_bank()
    assert bank.names == ("r.MSO2401", "r.MSO3135", "r.MSO3290") and bank.starts()
    assert [p.faults for p in bank.plans] == [("Tdamp",), ("xM", "Rs", "xLS"), ("xM",)]
    assert [p.residual for p in bank.plans] == ["out:speed", "out:ia", "out:torque"]
    trees = bank._shared["trees"]
    mso3290 = [s.equations.index(e) for e in ("out:ia", "out:ib", "out:speed", "out:torque", "def:M", "def:Te",
                                              "dyn:psi_ra", "dyn:psi_rb", "diff:psi_ra", "diff:psi_rb")]
    first, steps = generator(s, mso3290)  # without a rank: the first residual equation, out:ia
    assert s.equations[first] == "out:ia" and varying_unknowns(trees, set(s.unknowns) | set(s.known), steps) == 2
    drift, _ = residual_bank(path, ["MSO1231"])
    assert drift.threshold[0] > 5 * max(bank.threshold)
    from fddcli.spec.plant import Scenario

    winding = {"value": 3, "start": 0.9}
    faults = {"xM": winding, "Rs": winding, "xLS": winding, "Tdamp": {"value": 30, "start": 1.2}}
    _, _, tr, table = _table("induction_motor", Scenario(faults=faults), t_eval=np.arange(781) * plant.dt_sample)
    out = []
    stream_bank(bank, float(tr.t[-1]), iter([table]), "x", False, out.append)
    R = np.vstack(out)
    alarm = np.abs(R[:, 1:]) > bank.threshold
    t = R[:, 0]
    assert not alarm[t < 0.9].any()
    assert alarm[t < 1.2].any(axis=0).tolist() == [False, True, True]
    assert alarm.any(axis=0).all()


def test_between_samples_only_a_signal_that_can_step_is_held():
    """dc_motor: the voltage command V and the current sensor y_i (which carries the bias fault) can step, the
    speed and the lagged voltage are outputs of the states alone. A jump between two flat stretches is held in
    a signal that can step and read by the cubic in one that cannot (a current rising from rest in one sample);
    a sampled sine is read by the cubic at its extremum too (0.35 % off at ten samples a period), where the
    chord is off by 4.9 %."""
    from types import SimpleNamespace

    from fddcli.structure.residuals import Interval

    bank, _ = residual_bank("specs/dc_motor.yaml", ["MSO3"], calibrate=False)
    assert dict(zip(bank.known, bank.stepping.tolist())) == {"V": True, "y_w": False, "y_i": True, "y_V": False}
    t = np.arange(6.0)
    jump = np.array([0.0, 0.0, 0.0, 1.0, 1.0, 1.0])
    window = SimpleNamespace(t=t, u=np.vstack([jump, jump]), y=np.zeros((0, 6)))
    held, cubic = Interval(window, 2, np.array([True, False]), np.array([True, True]))(2.5)
    assert held == 0.0 and cubic == pytest.approx(0.5)  # the cubic through 0, 0, 1, 1 at the middle
    assert Interval(window, 1, np.array([True, True]), np.array([True, True]))(1.5)[0] == pytest.approx(0.0)  # next to a step: linear
    h = 2 * np.pi / 10  # ten samples a period, the sine's peak at row 2 + 1/2
    ts = np.arange(6.0) * h
    sine = np.cos(ts - 2.5 * h)[None, :]
    window = SimpleNamespace(t=ts, u=sine, y=np.zeros((0, 6)))
    at = 2.5 * h
    assert abs(Interval(window, 2, np.array([True]), np.array([True]))(at)[0] - 1.0) < 4e-3 < 0.1 * (1 - np.cos(h / 2))
