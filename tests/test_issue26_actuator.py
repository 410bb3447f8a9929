"""Issue 26, part 1: actuator faults reach every stage (commanded and applied inputs, residuals, identify).

Each shipped plant with an actuator (or stuck) fault — the helicopter, the two-tank, the three-tank —
open loop and closed loop: the fault's residual from ``fdd simulate | fdd residuals`` exceeds three
times the healthy run's largest, and ``fdd identify`` names it. On the main before this change
``fdd simulate`` recorded only the applied input, so the residuals of an actuator fault were noise,
and ``fdd identify`` refused ``kind: actuator``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

SPECS = Path(__file__).resolve().parent.parent / "specs"

#: closed-loop variants appended to the shipped specs' scenarios (the helicopter and the two-tank
#: ship none): a PI loop on the actuated input, healthy and with the fault
HELI_PI = """
  nominal_pi:
    description: the collective closes a PI loop on the heave velocity y_w, no fault
    inputs: &cyclic
      lat: {sine: {amplitude: 0.01, frequency: 1.1}}
      lon: {sine: {amplitude: 0.01, frequency: 0.7}}
      ped: {sine: {amplitude: 0.01, frequency: 1.3}}
    setpoints: {col: {sine: {amplitude: 0.02, frequency: 0.5}}}
    controllers: [{input: col, measurement: y_w, K: -0.2, Ti: 0.5}]
  col_loss_pi:
    description: 30 % loss of the collective actuator at 0.02 s under the heave PI loop
    inputs: *cyclic
    setpoints: {col: {sine: {amplitude: 0.02, frequency: 0.5}}}
    controllers: [{input: col, measurement: y_w, K: -0.2, Ti: 0.5}]
    faults:
      act3: {value: 0.3, start: 0.02}
"""
TANK_PI = """
  nominal_pi:
    description: a PI loop holds y1 with valve V1, no fault
    inputs:
      u2: {steps: [[0, 1], [8, 0], [16, 1], [24, 1], [32, 0]]}
    controllers: [{input: u1, measurement: y1, K: 0.5, Ti: 5, min: 0, max: 1}]
    noise: {outputs: 0.01}
  stuck_pi:
    description: V1 stuck from 12 s under the level loop
    inputs:
      u2: {steps: [[0, 1], [8, 0], [16, 1], [24, 1], [32, 0]]}
    controllers: [{input: u1, measurement: y1, K: 0.5, Ti: 5, min: 0, max: 1}]
    noise: {outputs: 0.01}
    faults:
      valve1_stuck: {value: 1, start: 12}
"""


@pytest.fixture(scope="module")
def specs(tmp_path_factory) -> dict[str, str]:
    d = tmp_path_factory.mktemp("specs")
    out = {"three_tank": str(SPECS / "three_tank.yaml")}
    for name, extra in (("helicopter", HELI_PI), ("two_tank", TANK_PI)):
        path = d / f"{name}.yaml"
        text = (SPECS / f"{name}.yaml").read_text()
        assert text.rstrip().splitlines()[-1].startswith("      ")  # scenarios is the spec's last section
        path.write_text(text.rstrip("\n") + "\n" + extra.lstrip("\n"))
        out[name] = str(path)
    return out


def _run(cli, tmp_path, spec, scenario, seed=1):
    """(simulation table, residual table) of ``fdd simulate | fdd residuals`` for a scenario."""
    from fddcli.data import read_table

    sim, res = tmp_path / f"{scenario}.csv", tmp_path / f"r_{scenario}.csv"
    assert cli("--quiet", "simulate", spec, "-s", scenario, "--seed", seed, "-o", sim).code == 0
    r = cli("residuals", spec, sim, "-o", res)
    assert r.code == 0, r.err
    return read_table(str(sim)), read_table(str(res)), r.err


CASES = [  # plant, healthy scenario, faulty scenario, actuated input, fault, loop
    ("helicopter", "nominal", "actuator_loss", "lon", "act2", "open"),
    ("helicopter", "nominal_pi", "col_loss_pi", "col", "act3", "closed"),
    ("two_tank", "crisp_events", "valve1_stuck", "u1", "valve1_stuck", "open"),
    ("two_tank", "nominal_pi", "stuck_pi", "u1", "valve1_stuck", "closed"),
    ("three_tank", "nominal", "pump1_loss", "Q1", "pump1", "open"),
    ("three_tank", "nominal_pi", "pump1_loss_pi", "Q1", "pump1", "closed"),
    ("three_tank", "nominal_pi", "pump1_incipient_pi", "Q1", "pump1", "closed"),
]


@pytest.mark.parametrize("plant,healthy,faulty,inp,fault,loop", CASES, ids=[f"{c[0]}-{c[2]}" for c in CASES])
def test_the_actuator_faults_residual_exceeds_three_times_the_healthy_maximum(cli, tmp_path, specs, plant, healthy,
                                                                               faulty, inp, fault, loop):
    _, rh, _ = _run(cli, tmp_path, specs[plant], healthy)
    sim, rf, err = _run(cli, tmp_path, specs[plant], faulty)
    # the command under the input's name, what the plant received beside it
    assert f"applied.{inp}" in sim.columns and inp in sim.columns
    assert f"note: residuals read the commanded input" in err and f"'applied.{inp}'" in err
    after = sim.column(f"fault.{fault}") > 0
    assert not np.allclose(sim.column(inp)[after], sim.column(f"applied.{inp}")[after])
    healthy_max = np.abs(rh.data[:, 1:]).max()
    fault_max = np.abs(rf.data[:, 1:]).max()
    assert fault_max > 3 * healthy_max, (fault_max, healthy_max)


def test_the_applied_input_is_the_command_through_the_fault_in_closed_loop(cli, tmp_path):
    # three-tank, 30 % pump loss under the PI loop: the command rises to make up for the loss, the
    # applied flow is 70 % of it (eq 1-2), and the level loop holds y1, so only the command shows the fault
    from fddcli.data import read_table

    spec = str(SPECS / "three_tank.yaml")
    assert cli("--quiet", "simulate", spec, "-s", "pump1_loss_pi", "-o", tmp_path / "a.csv").code == 0
    sim = read_table(str(tmp_path / "a.csv"))
    t, cmd, applied = sim.column("time"), sim.column("Q1"), sim.column("applied.Q1")
    np.testing.assert_allclose(applied[t >= 300], 0.7 * cmd[t >= 300], rtol=1e-12)
    np.testing.assert_array_equal(applied[t < 300], cmd[t < 300])
    assert cmd[-1] == pytest.approx(3.0e-5 / 0.7, rel=1e-3)  # the command that restores the nominal flow
    assert applied[-1] == pytest.approx(3.0e-5, rel=1e-3)


def test_simulations_without_actuator_faults_keep_their_columns(cli):
    # byte-identical outputs for plants without actuator or stuck faults: no applied.* column at all
    for spec, scenario in (("quadruple_tank.yaml", "leak_tank1"), ("induction_motor.yaml", "voltage_drop")):
        r = cli("simulate", SPECS / spec, "-s", scenario, "--duration", "0.01")
        assert r.code == 0
        assert "applied." not in r.out.splitlines()[0]


@pytest.mark.parametrize("scenario,loop", [("pump1_loss", "open"), ("pump1_loss_pi", "closed")])
def test_identify_names_the_pump_loss_of_the_three_tank(cli, tmp_path, scenario, loop):
    import json

    spec = str(SPECS / "three_tank.yaml")
    assert cli("--quiet", "simulate", spec, "-s", scenario, "--seed", "1", "-o", tmp_path / "a.csv").code == 0
    r = cli("identify", spec, tmp_path / "a.csv", "--starts", "2", "--json")
    assert r.code == 0, r.err
    doc = json.loads(r.out)
    top = doc["faults"][0]
    assert top["name"] == "pump1"
    assert top["estimate"] == pytest.approx(0.3, abs=0.03)
    assert top["interval"][0] <= 0.3 <= top["interval"][1]
    assert "note: identification reads the commanded input 'Q1', not the applied 'applied.Q1'" in r.err
    if loop == "closed":
        # under the level loop a pump loss and a tank-1 leak both take a constant flow out of tank 1
        pairs = [sorted(c["faults"]) for c in doc["collinear"]]
        assert ["a_leak1", "pump1"] in pairs
        assert "faults 'a_leak1' and 'pump1' are nearly collinear" in r.err


def test_identify_estimates_the_helicopters_actuator_loss(tmp_path):
    from fddcli import api

    sim = api.simulate(str(SPECS / "helicopter.yaml"), "actuator_loss")
    (tmp_path / "a.csv").write_text(sim.to_csv())
    doc = api.identify(str(SPECS / "helicopter.yaml"), str(tmp_path / "a.csv"), ["act2", "act3"], starts=1)
    assert doc.faults[0].name == "act2"
    assert doc.faults[0].estimate == pytest.approx(0.3, rel=1e-2)


def test_identify_accepts_every_estimable_kind_and_says_why_not_the_others(tmp_path):
    from fddcli import api
    from fddcli.errors import UsageError
    from fddcli.estimate.identify import left_out, select_faults
    from fddcli.estimate.sensitivity import ESTIMABLE

    assert set(ESTIMABLE) == {"actuator", "sensor", "additive", "component", "parameter"}
    heli = api.load_plant(str(SPECS / "helicopter.yaml"))
    names = select_faults(heli, None)  # the default: every estimable fault, the stuck ones left out
    assert "act2" in names and "param3" in names and not any(n.startswith("stuck") for n in names)
    assert left_out(heli)[0].startswith("fault 'stuck1' (stuck) is not estimated: a stuck actuator holds the input")
    tank = SPECS / "two_tank.yaml"
    sim = api.simulate(str(tank), "valve1_stuck")
    (tmp_path / "s.csv").write_text(sim.to_csv())
    with pytest.raises(UsageError, match="fault 'valve1_stuck' is of kind 'stuck', which identification cannot "
                                         "estimate: a stuck actuator holds the input it had when the fault began"):
        api.identify(str(tank), str(tmp_path / "s.csv"), ["valve1_stuck"])


def test_identify_estimates_a_sensor_gain_fault(tmp_path):
    # kind: sensor, y_f = y + f (ȳ − y) (eq 1-5), from the outputs (it changes no state)
    from fddcli import api

    spec = tmp_path / "tank.yaml"
    text = (SPECS / "three_tank.yaml").read_text()
    text = text.replace("  bias_y2: {kind: additive",
                        "  gain_y3: {kind: sensor, output: y3, bounds: [0, 0.5], description: y3 reads low}\n"
                        "  bias_y2: {kind: additive")
    text += ("  gain_y3:\n    description: y3 reads 10 % low from 300 s\n    faults:\n"
             "      gain_y3: {value: 0.1, start: 300}\n    noise: {outputs: 0.001}\n")
    spec.write_text(text)
    sim = api.simulate(str(spec), "gain_y3", seed=2)
    (tmp_path / "g.csv").write_text(sim.to_csv())
    doc = api.identify(str(spec), str(tmp_path / "g.csv"), ["gain_y3", "a_leak1"], starts=2)
    assert doc.fit == "outputs"
    top = doc.faults[0]
    assert top.name == "gain_y3"
    assert top.estimate == pytest.approx(0.1, rel=0.02)


def test_a_fault_the_data_do_not_depend_on_is_said_to_be_undetermined(cli, tmp_path):
    # an actuator on an input no equation reads (as the helicopter's tail incidence, a zero column of B):
    # its size is not determined by the data, which identify says, with the range searched as its interval
    import json

    text = (SPECS / "three_tank.yaml").read_text()
    text = text.replace("  Q2: {nominal: 2.0e-5,", "  Q3: {nominal: 1.0, description: a pump on no tank}\n"
                                                  "  Q2: {nominal: 2.0e-5,")
    text = text.replace("  bias_y2: {kind: additive", "  dead: {kind: actuator, input: Q3, bounds: [0, 1]}\n"
                                                       "  bias_y2: {kind: additive")
    spec = tmp_path / "tank.yaml"
    spec.write_text(text)
    assert cli("--quiet", "simulate", spec, "-s", "leak1", "--seed", "1", "-o", tmp_path / "a.csv").code == 0
    r = cli("identify", spec, tmp_path / "a.csv", "--faults", "a_leak1,dead", "--starts", "1", "--json")
    assert r.code == 0, r.err
    faults = {f["name"]: f for f in json.loads(r.out)["faults"]}
    assert faults["dead"]["interval"] == [0.0, 1.0]
    assert faults["a_leak1"]["estimate"] == pytest.approx(5e-6, rel=0.02)
    assert ("warning: fault 'dead' does not change the fitted signals (h1, h2, h3) over the window: the data do "
            "not determine it, and its interval is the range searched (its bounds)") in r.err.splitlines()
