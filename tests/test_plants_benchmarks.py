"""Two FDI benchmark plants that are not the thesis' (issue 26, part 6), run end to end with fdd's defaults.

``specs/dc_motor.yaml`` — the DC motor of Control Tutorials for MATLAB and Simulink ("DC Motor Speed:
System Modeling": J = 0.01, b = 0.1, K = 0.01, R = 1, L = 0.5) with a PI speed loop; faults: voltage
actuator loss, current-sensor bias, friction rise. ``specs/cstr.yaml`` — the coolant-flow CSTR of
Morningred et al. (1990) / Henson & Seborg (1997) with a PI temperature loop through the coolant flow;
faults: coolant valve loss, temperature-sensor bias, catalyst decay.

Oracles: the published operating points, hand-written equations solved by scipy (not fdd's
expression compiler), and the injected fault sizes. docs/workflows/dc-motor.md and cstr.md show
the same pipeline at the command line; bench/bench_extract_new_plants.py times ``fdd extract``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fddcli.api as fdd
from fddcli.data import Table

REPO = Path(__file__).resolve().parents[1]
SPECS = {name: REPO / "specs" / f"{name}.yaml" for name in ("dc_motor", "cstr")}

#: per plant: the healthy open- and closed-loop scenarios, and each abrupt fault scenario with its
#: fault, its size and the residuals it moves (the detection margin is asserted on those)
CASES = {
    "dc_motor": {
        "healthy": ("nominal", "nominal_pi"),
        "faulty": {
            "voltage_loss": ("V_loss", 0.2, ("r.y_w", "r.y_i", "r.y_V")),
            "current_bias": ("i_bias", 0.5, ("r.y_i",)),
            "friction": ("b_fric", 0.03, ("r.y_w",)),
            "voltage_loss_pi": ("V_loss", 0.2, ("r.y_w", "r.y_i", "r.y_V")),
            "current_bias_pi": ("i_bias", 0.5, ("r.y_i",)),
            "friction_pi": ("b_fric", 0.03, ("r.y_w",)),
        },
        "incipient": {"friction_incipient": "b_fric", "voltage_loss_incipient_pi": "V_loss"},
        "onset": 2.0,
    },
    "cstr": {
        "healthy": ("nominal", "nominal_pi"),
        "faulty": {
            "coolant_loss": ("qc_loss", 0.1, ("r.y_CA", "r.y_T", "r.y_qc")),
            "temperature_bias": ("T_bias", 2.0, ("r.y_T",)),
            "catalyst_decay": ("k_decay", 0.1, ("r.y_CA", "r.y_T")),
            "coolant_loss_pi": ("qc_loss", 0.05, ("r.y_CA", "r.y_T", "r.y_qc")),
            "temperature_bias_pi": ("T_bias", 2.0, ("r.y_T",)),
            "catalyst_decay_pi": ("k_decay", 0.1, ("r.y_CA", "r.y_T")),
        },
        "incipient": {"catalyst_decay_incipient": "k_decay", "coolant_loss_incipient_pi": "qc_loss"},
        "onset": 1.5,
    },
}
HEALTHY_SEEDS = (1, 2, 3, 4, 5)


@pytest.fixture(scope="module")
def plants():
    return {name: fdd.load_plant(path) for name, path in SPECS.items()}


def run_table(plant, scenario: str, seed: int = 1) -> Table:
    """What ``fdd simulate SPEC -s SCENARIO --seed SEED`` writes, as a table."""
    names, data = fdd.simulate(plant, scenario, seed=seed).columns()
    return Table(tuple(names), np.asarray(data, float), f"{scenario}.csv")


_RESIDUALS: dict = {}


def residual_table(plant, scenario: str, seed: int = 1) -> Table:
    """``fdd residuals SPEC run.csv`` of that run (the open-loop model driven by the recorded inputs)."""
    key = (plant.name, scenario, seed)
    if key not in _RESIDUALS:
        _RESIDUALS[key] = fdd.residuals(plant, run_table(plant, scenario, seed))
    return _RESIDUALS[key]


# --- the specs ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", SPECS)
def test_the_specs_pass_check_and_plant_check(cli, name):
    res = cli("check", SPECS[name])
    assert res.code == 0, res.err
    assert res.out.strip() == f"{SPECS[name]}: ok (plant): plant '{name}': 3 states, 1 inputs, 3 outputs, 10 scenarios"
    res = cli("plant", "check", SPECS[name], "--json")
    assert res.code == 0, res.err
    import json

    doc = json.loads(res.out)
    kinds = {f["name"]: f["kind"] for f in doc["faults"]}
    want = {"dc_motor": {"V_loss": "actuator", "i_bias": "additive", "b_fric": "component"},
            "cstr": {"qc_loss": "actuator", "T_bias": "additive", "k_decay": "component"}}[name]
    assert kinds == want


def test_dc_motor_is_the_published_model(plants):
    # CTMS "DC Motor Speed: System Modeling": x = [w, i], A = [[-b/J, K/J], [-K/L, -R/L]], B = [0, 1/L]
    J, b, K, R, L = 0.01, 0.1, 0.01, 1.0, 0.5
    plant = plants["dc_motor"]
    assert plant.states == ("w", "i", "va")
    A, B, C, D = plant.linearize()
    # the motor from the terminal voltage va: the tutorial's matrices; va lags the command by Tc = 20 ms
    np.testing.assert_allclose(A[:2, :2], [[-b / J, K / J], [-K / L, -R / L]], rtol=1e-6)
    np.testing.assert_allclose(A[:2, 2], [0.0, 1 / L], rtol=1e-6)
    np.testing.assert_allclose(A[2], [0.0, 0.0, -50.0], rtol=1e-6)
    np.testing.assert_allclose(B[:, 0], [0.0, 0.0, 50.0], rtol=1e-6)
    # the tutorial's open-loop poles "at s = -2 and s = -10" (exactly -2.0025 and -9.9975), and the converter's
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(A).real), [-50.0, -9.9975, -2.0025], atol=1e-4)
    # steady state at 10 V: w = V K/(b R + K^2) (the tutorial's 0.0999 rad/s per volt), i = V b/(b R + K^2)
    np.testing.assert_allclose(plant.x0, [10 * K / (b * R + K * K), 10 * b / (b * R + K * K), 10.0], rtol=1e-9)
    assert plant.x0[0] / 10 == pytest.approx(0.0999, abs=1e-4)


def _henson_seborg(x, qc, decay=0.0):
    """The CSTR of Morningred et al. / Henson & Seborg, written out by hand (units mol/L, K, L/min, min)."""
    CA, T = x
    k = 7.2e10 * (1 - decay) * np.exp(-1e4 / T)
    cooling = qc * (1 - np.exp(-7e5 / (qc * 1e3))) * (350 - T) / 100
    return np.array([(1 - CA) - k * CA, (350 - T) + 200 * k * CA + cooling])


def test_cstr_is_the_published_model(plants):
    from scipy.optimize import fsolve

    plant = plants["cstr"]
    assert plant.states == ("CA", "T", "qf")
    oracle = fsolve(_henson_seborg, [0.1, 440.0], args=(103.41,), xtol=1e-12)
    # Henson & Seborg's operating point: CA = 0.1 mol/L, T = 438.54 K at qc = 103.41 L/min
    np.testing.assert_allclose(oracle, [0.1, 438.54], rtol=2e-4)
    np.testing.assert_allclose(plant.x0, [*oracle, 103.41], rtol=1e-7)
    A, *_ = plant.linearize()
    h = 1e-6
    J = np.column_stack([(_henson_seborg(oracle + h * e, 103.41) - _henson_seborg(oracle - h * e, 103.41)) / (2 * h)
                         for e in np.eye(2)])
    # the reactor at a fixed coolant flow is the published model; the flow lags its command by 0.05 min
    np.testing.assert_allclose(A[:2, :2], J, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(A[2], [0.0, 0.0, -20.0], rtol=1e-6)
    eig = np.linalg.eigvals(J)
    assert np.all(eig.real < 0)  # a stable focus, -1.336 +/- 3.030j 1/min
    np.testing.assert_allclose(sorted(eig, key=np.imag), [-1.3361 - 3.0302j, -1.3361 + 3.0302j], atol=1e-3)
    # catalyst decay moves the equilibrium like the hand-written model: 10 % decay at the same qc
    x = plant.equilibrium(p=_with(plant, k_decay=0.1))
    np.testing.assert_allclose(x[:2], fsolve(_henson_seborg, oracle, args=(103.41, 0.1), xtol=1e-12), rtol=1e-7)


def _with(plant, **faults):
    p = plant.params.copy()
    for name, value in faults.items():
        p[plant.faults[name].param_index] = value
    return p


@pytest.mark.parametrize("name", SPECS)
def test_every_fault_kind_scenario_kind_and_bound_is_declared(plants, name):
    plant, case = plants[name], CASES[name]
    assert sorted(f.kind for f in plant.faults.values()) == ["actuator", "additive", "component"]
    assert all(f.bounds is not None and f.bounds[0] < f.bounds[1] for f in plant.faults.values())
    sc = plant.scenarios
    open_loop = [s for s in sc if sc[s].controllers is None]
    closed = [s for s in sc if sc[s].controllers]
    assert set(open_loop) | set(closed) == set(sc)
    assert case["healthy"][0] in open_loop and case["healthy"][1] in closed
    assert not sc[case["healthy"][0]].faults and not sc[case["healthy"][1]].faults
    for s, (fault, size, _) in case["faulty"].items():
        assert set(sc[s].faults) == {fault} and sc[s].faults[fault].profile == "abrupt"
        assert (s in closed) == s.endswith("_pi")
        lo, hi = plant.faults[fault].bounds
        assert lo <= size <= hi
    # every fault abrupt open and closed loop; an incipient one open and closed loop
    for loop in (open_loop, closed):
        assert {next(iter(sc[s].faults)) for s in loop if s in case["faulty"]} == set(plant.faults)
        assert any(sc[s].faults and next(iter(sc[s].faults.values())).profile == "incipient" for s in loop)


@pytest.mark.parametrize("name", SPECS)
def test_every_scenario_simulates_fast_and_within_the_declared_ranges(plants, name):
    import time

    plant = plants[name]
    for s in plant.scenarios:
        t0 = time.process_time()
        tr = fdd.simulate(plant, s, seed=1)
        assert time.process_time() - t0 < 2.0, s  # about 0.02 s each on one core
        assert tr.t.size == 251 and np.isfinite(tr.y).all() and np.isfinite(tr.x).all()
        lo = np.array([plant_input.min for plant_input in _inputs(plant)])
        hi = np.array([plant_input.max for plant_input in _inputs(plant)])
        assert np.all(tr.u >= lo[:, None] - 1e-9) and np.all(tr.u <= hi[:, None] + 1e-9), s


def _inputs(plant):
    from fddcli.spec.document import load_spec

    spec = load_spec(str(SPECS[plant.name]), ("plant",)).model
    return [spec.inputs[n] for n in plant.inputs]


# --- actuator faults in closed loop: the command and what the plant got ---------------------------------

@pytest.mark.parametrize("name,scenario,inp,setpoint", [("dc_motor", "voltage_loss_pi", "V", "y_w"),
                                                        ("cstr", "coolant_loss_pi", "qc", "y_T")])
def test_a_closed_loop_actuator_fault_records_the_command_and_the_applied_input(plants, name, scenario, inp,
                                                                                setpoint):
    plant = plants[name]
    fault, size, _ = CASES[name]["faulty"][scenario]
    names, data = fdd.simulate(plant, scenario, noise=False).columns()
    col = {n: data[:, j] for j, n in enumerate(names)}
    t = col["time"]
    after = t >= CASES[name]["onset"]
    # eq 1-2 with offset 0: applied = (1 - f) commanded
    np.testing.assert_allclose(col[f"applied.{inp}"], np.where(after, 1 - size, 1.0) * col[inp], rtol=1e-12)
    # the PI loop holds its measurement and raises the command by 1/(1 - f) (integral action)
    u0 = plant.u0[plant.inputs.index(inp)]
    assert col[inp][-1] == pytest.approx(u0 / (1 - size), rel=2e-3)
    assert col[setpoint][-1] == pytest.approx(col[setpoint][0], rel=1e-4)


# --- detection --------------------------------------------------------------------------------------------

def _peaks(table: Table, start: float = -np.inf) -> dict[str, float]:
    rows = table.data[:, 0] >= start
    return {c: float(np.abs(table.data[rows, j]).max()) for j, c in enumerate(table.columns) if c.startswith("r.")}


@pytest.mark.parametrize("name", SPECS)
def test_every_fault_residual_clears_three_times_the_healthy_maximum(plants, name):
    # part 1's criterion: |r| of each fault > 3x the largest |r| of 5 healthy seeds, open and closed loop
    plant, case = plants[name], CASES[name]
    healthy = {}
    for scenario in case["healthy"]:
        peaks = [_peaks(residual_table(plant, scenario, s)) for s in HEALTHY_SEEDS]
        healthy[scenario] = {c: max(p[c] for p in peaks) for c in peaks[0]}
    for scenario, (fault, size, moved) in case["faulty"].items():
        base = healthy[case["healthy"][scenario.endswith("_pi")]]
        peak = _peaks(residual_table(plant, scenario), case["onset"])
        for c in moved:
            assert peak[c] > 3 * base[c], (scenario, c, peak[c] / base[c])


@pytest.fixture(scope="module")
def monitors(plants):
    """A PCA monitor (``fdd pca fit`` defaults) on each healthy loop's seed-0 residuals."""
    return {(name, scenario): fdd.fit_monitor(residual_table(plants[name], scenario, 0))
            for name in SPECS for scenario in CASES[name]["healthy"]}


@pytest.mark.parametrize("name", SPECS)
def test_pca_on_the_residuals_detects_every_fault_and_no_healthy_seed(plants, monitors, name):
    # 'fdd detect --persist 3' (README): three exceedances of the 99 % limits in a row
    plant, case = plants[name], CASES[name]
    for k, scenario in enumerate(case["healthy"]):
        mon = monitors[(name, scenario)]
        for s in HEALTHY_SEEDS:
            d = fdd.monitor(mon, residual_table(plant, scenario, s), persist=3)
            assert d.alarms == 0, (scenario, s, d.first_alarm)
        runs = [sc for sc in (*case["faulty"], *case["incipient"]) if sc.endswith("_pi") == bool(k)]
        for sc in runs:
            d = fdd.monitor(mon, residual_table(plant, sc), persist=3)
            assert d.first_alarm is not None, sc
            # no alarm before the fault, the first one within a tenth of the run after it
            assert case["onset"] <= d.first_alarm.time <= case["onset"] + 0.1 * plant.duration, sc


# --- identification ---------------------------------------------------------------------------------------

def _identified(plant, scenario: str, seed: int = 1, **options):
    """``fdd identify SPEC run.csv`` (every fault of the spec, the trigger's window) as a dict by fault."""
    res = fdd.identify(SPECS[plant.name], run_table(plant, scenario, seed), **options)
    assert res.converged
    return res, {f.name: f for f in res.faults}


#: the sensor and component faults with every default (the closed-loop actuator faults: the 20-seed test)
IDENTIFY = [("dc_motor", "current_bias"), ("dc_motor", "friction_pi"), ("cstr", "temperature_bias"),
            ("cstr", "catalyst_decay_pi")]


@pytest.mark.parametrize("name,scenario", IDENTIFY)
def test_identify_sizes_the_injected_fault_within_two_percent(plants, name, scenario):
    plant = plants[name]
    fault, size, _ = CASES[name]["faulty"][scenario]
    res, est = _identified(plant, scenario)
    assert res.faults[0].name == fault  # ranked first
    assert est[fault].estimate == pytest.approx(size, rel=0.02)
    # (how often the interval covers the truth is a property of many runs: the 20-seed test below)
    # the window opens at the fault, not in the healthy part
    assert CASES[name]["onset"] <= res.window[0] <= CASES[name]["onset"] + 0.1


@pytest.mark.parametrize("name,scenario", [("dc_motor", "voltage_loss_pi"), ("cstr", "coolant_loss_pi")])
def test_identify_intervals_cover_the_closed_loop_actuator_fault_in_18_of_20_seeds(plants, name, scenario):
    # the fast path: every fault estimated from one optimiser start (the cost has one minimum here: the
    # five default starts end at the same estimate) over the first second (minute) of the trigger's
    # window, seeds 1..20 of the scenario's noise; with every default: 20 of 20 covered, error < 0.2 %
    plant = plants[name]
    fault, size, _ = CASES[name]["faulty"][scenario]
    covered, errors = 0, []
    for seed in range(1, 21):
        res, est = _identified(plant, scenario, seed, starts=1, length=1.0)
        assert res.faults[0].name == fault
        lo, hi = est[fault].interval
        covered += lo <= size <= hi
        errors.append(abs(est[fault].estimate / size - 1))
    assert covered >= 18, covered
    assert max(errors) < 0.02, max(errors)


# --- rule extraction and diagnosis ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """``fdd extract kmeans SPEC -o rules.yaml`` with every default: the diagnoser it writes, per plant."""
    from fddcli.cli.app import main

    out = {}
    for name, spec in SPECS.items():
        folder = tmp_path_factory.mktemp(name)
        assert main(["-q", "extract", "kmeans", str(spec), "-o", str(folder / "rules.yaml")]) == 0
        out[name] = str(folder / "rules_diagnoser.yaml")
    return out


@pytest.mark.parametrize("name", SPECS)
def test_the_extracted_detector_stays_closed_on_healthy_runs_and_opens_after_each_fault(plants, extracted, name):
    plant, case = plants[name], CASES[name]
    for scenario in case["healthy"]:
        for s in HEALTHY_SEEDS:
            assert fdd.diagnose(extracted[name], residual_table(plant, scenario, s)).detected_at is None
    for scenario in (*case["faulty"], *case["incipient"]):
        detected = fdd.diagnose(extracted[name], residual_table(plant, scenario)).detected_at
        assert detected is not None and detected >= case["onset"], scenario


def _isolated(diagnoser: str, table: Table) -> set[str]:
    """The places whose final degree reaches their threshold (what the run ends up blaming)."""
    d = fdd.diagnose(diagnoser, table)
    return {p.name for p in d.places if p.threshold is not None and p.final >= p.threshold}


@pytest.mark.parametrize("name", SPECS)
def test_the_extracted_diagnoser_isolates_nine_in_ten_faulty_runs_and_no_healthy_one(plants, extracted, name):
    plant, case = plants[name], CASES[name]
    for scenario in case["healthy"]:
        for s in HEALTHY_SEEDS:
            assert _isolated(extracted[name], residual_table(plant, scenario, s)) == set(), (scenario, s)
    verdicts = {}
    for scenario in (*case["faulty"], *case["incipient"]):
        injected = set(plant.scenarios[scenario].faults)
        for s in (1, 2):
            verdicts[(scenario, s)] = _isolated(extracted[name], residual_table(plant, scenario, s)) == injected
    assert sum(verdicts.values()) >= 0.9 * len(verdicts), [k for k, ok in verdicts.items() if not ok]
    actuator = next(f for f, decl in plant.faults.items() if decl.kind == "actuator")
    closed_actuator = [k for k in verdicts if k[0].endswith("_pi") and actuator in plant.scenarios[k[0]].faults]
    assert closed_actuator and all(verdicts[k] for k in closed_actuator)


@pytest.mark.parametrize("name", SPECS)
def test_the_extracted_diagnoser_isolates_faults_at_sizes_it_was_not_trained_at(plants, extracted, name):
    # every abrupt scenario at 10, 30, 60 and 90 % of its fault's far bound (training, spread:3: 10, 28 and
    # 80 %), seed 1: at least 9 in 10 of the 24 runs per plant isolated alone (measured: dc_motor 24, cstr 23;
    # the cstr's 9 K temperature bias under its loop is also named a coolant loss: the loop drives T 9 K
    # down, near the reaction's extinction, a cliff the main before this change fell off at seed 2; the
    # one-size default of the main before: trained at half the nominal, the motor isolated 12 of its 16
    # shipped runs when the nominal was a total failure); and a bias below zero (bounds on both sides of
    # 0: trained at both signs since issue 26) at the same fractions of its negative bound: all isolated
    plant = plants[name]
    verdicts, negative, added = {}, {}, []
    try:  # the resized scenarios join the (shared, loaded) plant for this test only
        for scenario in CASES[name]["faulty"]:
            sc = plant.scenarios[scenario]
            (fault, event), = sc.faults.items()
            lo, hi = plant.faults[fault].bounds
            far = hi if abs(hi) >= abs(lo) else lo
            sizes = [(verdicts, frac * far) for frac in (0.1, 0.3, 0.6, 0.9)]
            sizes += [(negative, frac * lo) for frac in (0.1, 0.3, 0.6, 0.9) if lo < 0 < hi]
            for out, value in sizes:
                key = f"{scenario}@{value:g}"
                added.append(key)
                plant.scenarios[key] = sc.model_copy(update={"faults": {fault: event.model_copy(
                    update={"value": value, "percent": None})}})
                table = fdd.residuals(plant, run_table(plant, key, 1))
                out[key] = _isolated(extracted[name], table) == {fault}
    finally:
        for key in added:
            plant.scenarios.pop(key, None)
    assert len(verdicts) == 24 and sum(verdicts.values()) >= 0.9 * len(verdicts), \
        [k for k, ok in verdicts.items() if not ok]
    assert len(negative) == 8 and all(negative.values()), [k for k, ok in negative.items() if not ok]
