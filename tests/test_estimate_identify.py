"""System-identification fault estimation (eqs 2-17, 2-18): derivatives, sensitivities, thesis cases."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fddcli.estimate.identify import IdentifyOptions, identify
from fddcli.estimate.sensitivity import build_model, integrate, segment_index
from fddcli.estimate.symbolic import diff
from fddcli.data import Table
from fddcli import expr as E
from fddcli.plants.build import build
from fddcli.simulate.run import simulate
from fddcli.spec.document import load_spec


def _plant(path):
    loaded = load_spec(path, ("plant",))
    return build(loaded.model, loaded.smap), loaded.model


def _table(traj) -> Table:
    names, data = traj.columns()
    return Table(tuple(names), data, "<sim>")


@pytest.fixture(scope="module")
def tank():
    return _plant("specs/quadruple_tank.yaml")


@pytest.fixture(scope="module")
def tank_runs(tank):
    plant, _ = tank
    t = np.arange(0.0, 431.0)
    return {s: _table(simulate(plant, s, t, seed=3)) for s in ("leak_tank1", "leak_tanks23", "leak_tank1_noiseless")}


@pytest.mark.parametrize("text", ["sqrt(2*g*h)*a/A", "x^3 - 2*x*y", "sin(x)*cos(y) + exp(x/y)",
                                  "log(x + y)^2", "tanh(x*y) - x**y", "abs(x - 3*y) + max(x, y, 0.1)",
                                  "clip(x, 0.2, 0.5) * where(x > y, x, y)"])
def test_symbolic_derivative_matches_central_differences(text):
    tree = E.parse(text)
    env = {"x": 0.7, "y": 0.45, "g": 981.0, "h": 12.0, "a": 0.07, "A": 28.0}
    for var in ("x", "y", "h"):
        d = diff(tree, var, {})
        h = 1e-6
        up, dn = dict(env), dict(env)
        up[var] += h
        dn[var] -= h
        fd = (E.evaluate(tree, up) - E.evaluate(tree, dn)) / (2 * h)
        assert math.isclose(E.evaluate(d, env), fd, rel_tol=1e-6, abs_tol=1e-8)


def test_chain_rule_through_definitions():
    tree = E.parse("k*v^2")
    known = {"v": "dv"}
    d = diff(tree, "x", known)
    assert E.evaluate(d, {"k": 3.0, "v": 2.0, "dv": 0.5}) == pytest.approx(3.0 * 2 * 2.0 * 0.5)


def test_sensitivities_equal_differences_of_the_discrete_solution(tank, tank_runs):
    plant, spec = tank
    model = build_model(plant, list(plant.faults), spec)
    tab = tank_runs["leak_tank1"]
    sel = (tab.column("time") >= 360) & (tab.column("time") <= 400)
    t = tab.column("time")[sel]
    U = tab.select(list(plant.inputs))[sel].T
    x0 = tab.select(list(plant.states))[sel][0]
    seg = segment_index(t.size, 2)
    vals = np.array([[0.02, 0.015], [0.01, 0.0], [0.005, 0.01], [0.0, 0.002]])
    X, S = integrate(model, t, U, x0, vals, seg, 2)
    h = 1e-7
    for col in range(8):
        v2 = vals.T.ravel().copy()
        v2[col] += h
        Xp, _ = integrate(model, t, U, x0, v2.reshape(2, 4).T, seg, 2, sensitivities=False)
        np.testing.assert_allclose((Xp - X) / h, S[:, :, col].T, atol=2e-4 * max(1.0, np.abs(S).max()))
    # symbolic and finite-difference blocks give the same trajectory and sensitivities
    Xd, Sd = integrate(build_model(plant, list(plant.faults), None), t, U, x0, vals, seg, 2)
    np.testing.assert_allclose(Xd, X, rtol=1e-12)
    np.testing.assert_allclose(Sd, S, rtol=1e-5, atol=1e-6 * np.abs(S).max())


def test_scenario_one_single_leak(tank, tank_runs):
    """Scenario I: a_leak1 = 30 % of a1 from 350 s, sigma 0.1 noise: recovered within 10 %, ranked first."""
    plant, spec = tank
    res = identify(plant, build_model(plant, list(plant.faults), spec), tank_runs["leak_tank1"],
                   IdentifyOptions(window=(360, 430), starts=2, seed=1))
    assert res.converged
    first = res.faults[0]
    assert first.name == "a_leak1" and first.rank == 1
    assert 27.0 <= first.percent <= 33.0
    assert all(f.percent < 3.0 for f in res.faults[1:])
    assert first.unit == "cm2" and first.estimate == pytest.approx(first.percent / 100 * 0.071)
    lo, hi = res.interval[0, 0]
    assert lo <= res.values[0, 0] <= hi


def test_scenario_two_double_leak(tank, tank_runs):
    """Scenario II: a_leak2 = 60 %, a_leak3 = 20 %: both within 10 %, ranked a2 > a3 > others."""
    plant, spec = tank
    res = identify(plant, build_model(plant, list(plant.faults), spec), tank_runs["leak_tanks23"],
                   IdentifyOptions(window=(360, 430), starts=2, seed=2))
    got = {f.name: f for f in res.faults}
    assert [f.name for f in res.faults[:2]] == ["a_leak2", "a_leak3"]
    assert 54.0 <= got["a_leak2"].percent <= 66.0
    assert 18.0 <= got["a_leak3"].percent <= 22.0
    assert got["a_leak1"].percent < 3.0 and got["a_leak4"].percent < 3.0


def test_trigger_opens_the_window_after_the_fault(tank, tank_runs):
    plant, spec = tank
    res = identify(plant, build_model(plant, ["a_leak1"], spec), tank_runs["leak_tank1"],
                   IdentifyOptions(length=40, starts=1))
    assert 350 < res.trigger.time < 362 and res.trigger.threshold == 5.0
    assert res.window == [res.trigger.time, res.trigger.time + 40]
    assert res.faults[0].percent == pytest.approx(30.0, abs=3.0)


def test_segments_of_a_constant_fault_agree(tank, tank_runs):
    plant, spec = tank
    res = identify(plant, build_model(plant, ["a_leak1", "a_leak2"], spec), tank_runs["leak_tank1_noiseless"],
                   IdentifyOptions(window=(360, 420), segments=3, starts=1))
    assert res.values.shape == (2, 3)
    np.testing.assert_allclose(res.values[0], 0.3 * 0.071, rtol=5e-3)
    np.testing.assert_allclose(res.values[1], 0.0, atol=1e-4)
    np.testing.assert_allclose(np.array(res.segments)[:, 0], [360, 380, 400])


def test_multistart_reports_every_start(tank, tank_runs):
    plant, spec = tank
    res = identify(plant, build_model(plant, ["a_leak1"], spec), tank_runs["leak_tank1_noiseless"],
                   IdentifyOptions(window=(360, 400), starts=3, seed=7))
    assert len(res.starts) == 3
    assert len({tuple(s.start) for s in res.starts}) == 3
    assert all(s.converged for s in res.starts)
    lo, hi = res.spread[0, 0]
    assert hi - lo < 1e-6
    again = identify(plant, build_model(plant, ["a_leak1"], spec), tank_runs["leak_tank1_noiseless"],
                     IdentifyOptions(window=(360, 400), starts=3, seed=7))
    assert [s.start for s in again.starts] == [s.start for s in res.starts]


def test_outputs_are_fitted_when_states_are_missing(tank, tank_runs):
    plant, spec = tank
    tab = tank_runs["leak_tank1_noiseless"]
    keep = [i for i, c in enumerate(tab.columns) if not c.startswith("h")]
    out = Table(tuple(tab.columns[i] for i in keep), tab.data[:, keep], "<sim>")
    model = build_model(plant, ["a_leak1", "a_leak3"], spec, plant.measured)
    # the initial state comes from a fault-free run up to t_in: open the window at the fault
    res = identify(plant, model, out, IdentifyOptions(window=(350, 420), starts=1))
    assert res.fit == "outputs" and res.signals == ["y1", "y2"]
    assert res.faults[0].name == "a_leak1"
    assert res.faults[0].percent == pytest.approx(30.0, abs=1.0)


MOTOR_FAULTS = ["xM", "Rs", "Tdamp", "xLS"]


@pytest.fixture(scope="module")
def motor():
    """The motor, its sensitivity model and its nominal state at 2.0 s (the scenarios start from it)."""
    plant, spec = _plant("specs/induction_motor.yaml")
    nominal = simulate(plant, "nominal", np.arange(0, 1201) / 600.0)
    return plant, build_model(plant, MOTOR_FAULTS, spec), nominal.x[:, -1]


def _motor_run(motor, scenario, t_end):
    plant, _, x2 = motor
    return _table(simulate(plant, scenario, np.arange(1200, int(round(t_end * 600)) + 1) / 600.0, x0=x2))


@pytest.mark.parametrize("scenario, created, first", [
    ("ident_bearing", {"xM": 0, "Rs": 0, "Tdamp": 10, "xLS": 0}, "Tdamp"),     # Table 3.3: bearing 10 %
    ("ident_winding", {"xM": 10, "Rs": 10, "Tdamp": 0, "xLS": 10}, None),      # Table 3.4: winding 10 %
    ("ident_both", {"xM": 5, "Rs": 5, "Tdamp": 50, "xLS": 5}, "Tdamp"),        # Table 3.5: both
])
def test_motor_tables_3_3_to_3_5(motor, scenario, created, first):
    """f_c = [xM, Rs, Tdamp, xLS] over [2.45, 2.47] s: every created fault within 10 %, the others < 0.05 %."""
    plant, model, _ = motor
    res = identify(plant, model, _motor_run(motor, scenario, 2.47),
                   IdentifyOptions(window=(2.45, 2.47), starts=1, seed=0))
    assert res.converged
    got = {f.name: f.estimate for f in res.faults}
    for name, value in created.items():
        if value:
            assert got[name] == pytest.approx(value, rel=0.1)
        else:
            assert got[name] < 0.05
    top = {f.name for f in res.faults[:sum(v > 0 for v in created.values())]}
    assert top == {n for n, v in created.items() if v}
    if first is not None:
        assert res.faults[0].name == first


def test_motor_trigger_opens_the_window_at_the_winding_fault(motor, tmp_path, capsys):
    """The winding fault at 2.4 s: the default trigger opens the window at the next sample (noise-free data:
    the noise level is the solver's tolerance, and the exact fit is adequate with nothing to test)."""
    from fddcli.cli.app import main
    from fddcli.data import table_text

    tab = _motor_run(motor, "ident_winding", 2.43)
    late = tab.column("time") >= 2.35  # a running motor: the fault-free run starts from the first row's state
    path = tmp_path / "motor.csv"
    path.write_text(table_text(tab.columns, tab.data[late]))
    code = main(["identify", "specs/induction_motor.yaml", str(path), "--faults", ",".join(MOTOR_FAULTS),
                 "--length", "0.02", "--starts", "1", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["converged"] and doc["adequate"] is True and doc["adequacy"]["exact"] is True
    assert doc["trigger"]["time"] == pytest.approx(2.4 + 1 / 600)
    assert doc["window"] == pytest.approx([2.4 + 1 / 600, 2.4 + 1 / 600 + 0.02], abs=1e-9)
    got = {f["name"]: f["estimate"] for f in doc["faults"]}
    for name in ("xM", "Rs", "xLS"):
        assert got[name] == pytest.approx(10.0, rel=0.1)
    assert got["Tdamp"] < 0.5


TRUTH = {"leak_tank1": {"a_leak1": 0.3 * 0.071}, "leak_tanks23": {"a_leak2": 0.6 * 0.057, "a_leak3": 0.2 * 0.071}}


@pytest.mark.parametrize("scenario", list(TRUTH))
def test_coverage_over_20_noise_seeds(tank, scenario):
    """20 noise seeds, the default trigger, a 450 s record sampled every 2 s: each true leak inside its
    95 % interval in >= 18 of 20 runs and the estimate within 10 % in >= 18 (issue 20). Measured: 20, 20
    and 20 of 20 covered, 20 of 20 within 10 %, intervals +-2.8 % wide; 19 of 20 fits adequate in each scenario."""
    plant, spec = tank
    model = build_model(plant, list(plant.faults), spec)
    t = np.arange(0.0, 451.0, 2.0)   # short and coarse: the suite's time
    covered = {n: 0 for n in TRUTH[scenario]}
    close = dict(covered)
    adequate = 0
    for seed in range(20):
        res = identify(plant, model, _table(simulate(plant, scenario, t, seed=seed)), IdentifyOptions(starts=1))
        assert res.uncertainty.method == "newey-west+input-noise" and 350 < res.window[0] < 365
        adequate += res.adequacy.adequate
        for name, true in TRUTH[scenario].items():
            j = res.names.index(name)
            lo, hi = res.interval[j, -1]
            covered[name] += bool(lo <= true <= hi)
            close[name] += bool(abs(res.values[j, -1] - true) <= 0.1 * true)
    assert all(v >= 18 for v in covered.values()), covered
    assert all(v >= 18 for v in close.values()), close
    assert adequate >= 18


def test_input_noise_interval_matches_the_spread_over_seeds(tank):
    """With noise on the measured inputs only (the residual then hides most of the error), the interval's
    sigma, propagated through the linearised model, is within [0.7, 1.5] x the estimates' spread over 12
    seeds (measured: 1.4e-4 against 1.4e-4)."""
    plant, spec = tank
    model = build_model(plant, ["a_leak1"], spec)
    t = np.arange(0.0, 501.0)
    names, data = simulate(plant, "leak_tank1", t, seed=0, noise=False).columns()
    iu = [list(names).index(u) for u in plant.inputs]
    est, sd = [], []
    for seed in range(12):
        d = data.copy()
        d[:, iu] += 0.1 * np.random.default_rng(seed).standard_normal((t.size, 2))
        res = identify(plant, model, Table(tuple(names), d, "<sim>"), IdentifyOptions(window=(360, 500), starts=1))
        assert res.uncertainty.input_noise["v1"] == pytest.approx(0.1, rel=0.3)
        est.append(res.values[0, -1])
        sd.append((res.interval[0, -1, 1] - res.interval[0, -1, 0]) / (2 * 1.96))
    spread = float(np.std(est, ddof=1))
    assert 0.7 * spread < np.mean(sd) < 1.5 * spread


def test_fit_onset_finds_the_abrupt_leak(tank):
    """--fit-onset over [250, 480] of Scenario I (leak from 350 s): onset within 5 s, its interval holds 350,
    the size within 5 %; a constant leak over the same window is flagged inadequate."""
    plant, spec = tank
    model = build_model(plant, ["a_leak1"], spec)
    tab = _table(simulate(plant, "leak_tank1", np.arange(0.0, 481.0), seed=2))
    res = identify(plant, model, tab, IdentifyOptions(window=(250, 480), fit_onset=True, starts=1))
    assert abs(res.onset.time - 350) <= 5 and res.onset.method == "profile-likelihood"
    lo, hi = res.onset.interval
    assert lo <= 350 <= hi and hi - lo < 30
    assert res.values[0, -1] == pytest.approx(0.0213, rel=0.05)
    assert res.adequacy.adequate
    flat = identify(plant, model, tab, IdentifyOptions(window=(250, 480), starts=1))
    assert not flat.adequacy.adequate and flat.adequacy.cost_ratio > 2
