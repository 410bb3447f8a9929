"""Issue 26 part 4: defaults that do not hide faults (observer gain, PCA monitors, rule extraction)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"


# --- PCA: constant columns, the default variance, tied contributions --------------------------------

def _levels(n=600, seed=3):
    """Three correlated level sensors and a pump flow held at 3e-5 m3/s with round-off on it."""
    rng = np.random.default_rng(seed)
    common = rng.standard_normal(n)
    y = np.column_stack([0.35 + 0.01 * (common + 0.5 * rng.standard_normal(n)),
                         0.28 + 0.01 * (common + 0.5 * rng.standard_normal(n)),
                         0.20 + 0.01 * (common + 0.5 * rng.standard_normal(n))])
    q = 3e-5 + 1e-21 * rng.standard_normal(n)  # std / mean ~ 3e-17: held, round-off only
    return np.column_stack([y, q, np.full(n, 2e-5)])


def test_constant_columns_are_left_out_not_a_phantom_component():
    from fddcli.detect.pca import fit_monitor

    y = _levels()
    m = fit_monitor(y, ["y1", "y2", "y3", "Q1", "Q2"], 1, 2, None, 0.99, "jackson-mudholkar", "t.csv", ("time",))
    assert m.columns == ("y1", "y2", "y3") and m.constant == ("Q1", "Q2")
    assert m.known_columns == ("time", "Q1", "Q2")
    assert m.eigenvalues.shape == (3,) and m.eigenvalues.sum() == pytest.approx(3.0)  # autoscaled: trace = 3
    # the same monitor as fitted on the three varying columns alone
    ref = fit_monitor(y[:, :3], ["y1", "y2", "y3"], 1, 2, None, 0.99, "jackson-mudholkar", "t.csv")
    np.testing.assert_allclose(m.eigenvalues, ref.eigenvalues, rtol=1e-12)
    assert m.spe_limit == pytest.approx(ref.spe_limit, rel=1e-12)


def test_a_monitor_of_only_constant_columns_is_refused():
    from fddcli.detect.pca import fit_monitor
    from fddcli.errors import DataError

    with pytest.raises(DataError, match=r"every column to monitor is constant in the training data \('Q1', 'Q2'\)"):
        fit_monitor(_levels()[:, 3:], ["Q1", "Q2"], 1, None, None, 0.99, "jackson-mudholkar", "t.csv")


def _csv(path, names, y):
    t = np.arange(y.shape[0], dtype=float)
    path.write_text(",".join(["time", *names]) + "\n"
                    + "\n".join(",".join(repr(float(v)) for v in (ti, *row)) for ti, row in zip(t, y)) + "\n")


def test_default_variance_leaves_a_residual_subspace_on_three_sensors(cli, tmp_path):
    """The three-tank's healthy run: three level sensors with independent noise around an equilibrium
    (each PC ~1/3 of the variance) beside the pump flows, held fixed, and a fault column."""
    f, m = tmp_path / "train.csv", tmp_path / "m.yaml"
    assert cli("-q", "simulate", SPECS / "three_tank.yaml", "--seed", "2", "-o", f).code == 0
    res = cli("pca", "fit", f, "--columns", "y1,y2,y3,Q1,Q2,fault.a_leak1", "-o", m)
    assert res.code == 0, res.err
    from fddcli.detect.pca import model_from_spec
    from fddcli.spec.monitor import load_monitor

    mon = model_from_spec(load_monitor(str(m)))
    assert mon.columns == ("y1", "y2", "y3")
    assert mon.eigenvalues[:2].sum() / mon.eigenvalues.sum() < 0.8  # 0.8 of the variance needs all 3 PCs ...
    assert mon.components == 2  # ... so the default keeps rank - 1 = 2 and SPE has a residual subspace
    (warning,) = [ln for ln in res.err.splitlines() if ln.startswith("warning:")]
    assert warning.startswith("warning: left out 3 constant columns ('Q1', 'Q2', 'fault.a_leak1'): ")
    # an explicit --variance 0.8 is still taken at its word
    assert cli("pca", "fit", f, "--columns", "y1,y2,y3", "--variance", "0.8", "-o", m).code == 4


def test_tied_spe_contributions_are_reported_as_a_tie(cli, tmp_path):
    from fddcli.detect.pca import contributions, fit_monitor, leaders

    y = _levels()[:, :3]
    m = fit_monitor(y, ["y1", "y2", "y3"], 1, 2, None, 0.99, "jackson-mudholkar", "t.csv")
    x = (np.array([0.40, 0.28, 0.20]) - m.mean) / m.scale
    c = contributions(x, m)
    w = m.loadings[:, 2]
    # one residual direction w: reconstructing any variable removes all of SPE, (w·x)², for each
    for row in c["spe"]:
        assert row.rbc == pytest.approx(float(w @ x) ** 2, rel=1e-9)
    assert leaders(c["spe"]) == ["y1", "y2", "y3"]
    assert len(leaders(c["t2"])) == 1
    train, data, mon = tmp_path / "train.csv", tmp_path / "data.csv", tmp_path / "m.yaml"
    _csv(train, ["y1", "y2", "y3"], y)
    bad = y.copy()
    bad[300:, 0] += 0.05
    _csv(data, ["y1", "y2", "y3"], bad)
    assert cli("-q", "pca", "fit", train, "--components", "2", "-o", mon).code == 0
    res = cli("detect", "-m", mon, data, "--exit-zero")
    assert res.code == 0
    (line,) = [ln for ln in res.err.splitlines() if "first alarm" in ln]
    assert ("largest reconstruction-based contribution: SPE a tie of 'y1', 'y2', 'y3' (no variable stands out), "
            "T² 'y") in line


# --- the observer's default gain --------------------------------------------------------------------

PLANTS = ["two_tank", "quadruple_tank", "three_tank", "helicopter", "induction_motor", "dc_motor", "cstr",
          "examples/example_5_1", "examples/example_5_2"]


def _model(plant):
    if plant.matrices is not None:
        return (np.asarray(plant.matrices["A"], float),
                np.asarray(plant.matrices["C"], float)[plant.measured_index])
    a, _, c, _ = plant.linearize()
    return a, c[plant.measured_index]


@pytest.mark.parametrize("name", PLANTS)
def test_default_gain_keeps_every_state_entering_fault_on_every_shipped_plant(name):
    """DC check on the (linearised) model: a constant fault entering any one state keeps at least
    1/√2 of its open-loop residual under the default gain, and the observer is stable."""
    from fddcli.detect.observers import RETAINED, design_gain, retained_fraction
    from fddcli.detect.residuals import nominal_scale
    from fddcli.plants import load_plant

    plant = load_plant(str(SPECS / f"{name}.yaml"))
    a, c = _model(plant)
    gain = design_gain(plant)
    lam = np.linalg.eigvals(a - gain @ c)
    assert np.all(lam.real <= 1e-9), lam  # stable (an unobservable heading stays at 0)
    kept = retained_fraction(a, c, gain, nominal_scale(plant), plant.dt is not None)
    assert kept >= RETAINED * (1 - 1e-6)
    if np.all(np.linalg.eigvals(a).real < 0):
        # computed independently: the closed-loop residual of a unit fault on each state, by solving
        # the steady state of e' = (A - LC) e + e_i, against the open loop's
        sy = nominal_scale(plant)
        for i in range(a.shape[0]):
            e_i = np.eye(a.shape[0])[:, i]
            closed = np.linalg.norm(c @ np.linalg.solve(gain @ c - a, e_i) / sy)
            opened = np.linalg.norm(c @ np.linalg.solve(-a, e_i) / sy)
            if opened > 1e-9:
                assert closed >= RETAINED * (1 - 1e-6) * opened


def test_the_old_default_absorbed_the_three_tank_leak():
    """Q = I, R = diag(nominal²) (the old default) on the three-tank: the observer's gain absorbs
    a constant fault entering the states almost entirely."""
    from fddcli.detect.observers import kalman_gain, retained_fraction
    from fddcli.detect.residuals import nominal_scale
    from fddcli.plants import load_plant

    plant = load_plant(str(SPECS / "three_tank.yaml"))
    a, c = _model(plant)
    sy = nominal_scale(plant)
    old = kalman_gain(a, c, np.eye(3), np.diag(sy ** 2), False)
    assert retained_fraction(a, c, old, sy, False) < 0.01


def test_default_gain_does_not_depend_on_the_units_of_the_spec(tmp_path):
    from fddcli.detect.observers import design_gain
    from fddcli.plants import load_plant

    text = """\
fdd: 1
kind: plant
name: lin
type: ode
parameters: {a: 0.05, b: 0.2, k: SCALE}
states:
  x1: {initial: 0.4*k, unit: U}
  x2: {initial: 0.1*k, unit: U}
inputs:
  u: {nominal: 0.1}
equations:
  x1: -a*x1 + b*k*u
  x2: a*x1 - 2*a*x2
outputs:
  y: {expr: x2, nominal: 0.1*k, unit: U}
duration: 100
dt: 1
scenarios:
  nominal: {}
"""
    gains = []
    for scale, unit in ((1.0, "m"), (1000.0, "mm")):
        p = tmp_path / f"lin_{unit}.yaml"
        body = text.replace("SCALE", repr(scale)).replace("U}", f"{unit}}}")
        body = body.replace("initial: 0.4*k", f"initial: {0.4 * scale!r}").replace(
            "initial: 0.1*k", f"initial: {0.1 * scale!r}").replace("nominal: 0.1*k", f"nominal: {0.1 * scale!r}")
        p.write_text(body)
        gains.append(design_gain(load_plant(str(p))))
    # y and the states share one unit: L (state unit per output unit) is the same number in m and mm
    np.testing.assert_allclose(gains[1], gains[0], rtol=1e-6)


def _observer_ratio(plant, scenario, gain, seed=1):
    """Largest |r| of the faulty run after its onset over the healthy run's largest |r| over the
    same samples, per residual, the larger one (normalised residuals, same noise seed)."""
    from fddcli.detect.observers import run_observer
    from fddcli.detect.residuals import Signals, normalise
    from fddcli.simulate.run import simulate

    def residual(sc):
        tr = simulate(plant, sc, seed=seed)
        _, y_hat = run_observer(plant, Signals(tr.t, tr.u, tr.y), gain)
        return tr, np.abs(normalise(tr.y - y_hat, plant))

    healthy_sc = "nominal_pi" if scenario.endswith("_pi") and "nominal_pi" in plant.scenarios else "nominal"
    _, healthy = residual(healthy_sc)
    tr, r = residual(scenario)
    on = tr.f.any(axis=0)
    return float(np.max(r[:, on].max(axis=1) / np.maximum(healthy[:, on].max(axis=1), 1e-300)))


@pytest.mark.parametrize("name", ["three_tank", "dc_motor", "two_tank"])
def test_default_luenberger_residuals_rise_above_the_healthy_maximum(name):
    """Every faulty scenario of the plant, open and closed loop: the default observer's residual
    exceeds 3x the healthy run's largest (three_tank: 7.1x to 44x; dc_motor: 8.6x to 37x)."""
    from fddcli.detect.observers import design_gain
    from fddcli.plants import load_plant

    plant = load_plant(str(SPECS / f"{name}.yaml"))
    gain = design_gain(plant)
    scenarios = [n for n, sc in plant.scenarios.items() if sc.faults]
    assert scenarios
    ratios = {n: _observer_ratio(plant, n, gain) for n in scenarios}
    assert min(ratios.values()) > 3.0, ratios


def test_q_and_r_options_reach_the_gain(cli, tmp_path):
    """A Q far below R leaves the observer open loop: its residuals are the model's."""
    spec = SPECS / "three_tank.yaml"
    leak = tmp_path / "l.csv"
    assert cli("-q", "simulate", spec, "--scenario", "leak1", "--seed", "1", "-o", leak).code == 0

    def rows(*extra):
        res = cli("residuals", spec, leak, *extra)
        assert res.code == 0, res.err
        return np.array([[float(v) for v in ln.split(",")] for ln in res.out.splitlines()[1:]])

    tiny = rows("--method", "luenberger", "--q", "1e-30,1e-30,1e-30", "--r", "1,1,1")
    model = rows()
    np.testing.assert_allclose(tiny, model, atol=2e-4)
    assert np.abs(model[:, 1:]).max() > 0.2  # the leak's residual, not absorbed
    bad = cli("residuals", spec, leak, "--method", "luenberger", "--q", "1,1")
    assert bad.code == 2
    assert "Invalid value for --q: --q needs 3 positive values, one per state, but found 1, 1" in bad.err
    bad = cli("residuals", spec, leak, "--r", "1,1,1")
    assert bad.code == 2
    assert ("Invalid value for --r: --r weighs the Kalman gain of --method luenberger --gain kalman "
            "(without --observer)") in bad.err


# --- observer training reports convergence honestly ------------------------------------------------

def test_a_flat_loss_stops_the_descent_but_is_no_convergence():
    from fddcli.cli.observer_cmd import training_summary
    from fddcli.detect.observers import descend

    # the gradient moves the gain by nothing: the loss is the same at the second epoch
    flat = descend(lambda g: (0.5, np.zeros_like(g)), np.zeros((2, 1)), 1.0, 50, 1e-4)
    assert len(flat.losses) == 2 and not flat.converged
    assert training_summary(flat.losses, flat.converged, 1e-4).startswith(
        "did not converge after 2 epochs: loss 0.5 -> 0.5: the loss fell by 0 %, not more than --tol 0.0001")
    # J = (L - 3)^2 from L = 0, step 0.25: halves the distance each epoch and settles at 3
    quad = descend(lambda g: (float(((g - 3) ** 2).sum()), 2 * (g - 3)), np.zeros((1, 1)), 0.25, 200, 1e-4)
    assert quad.converged and quad.gain[0, 0] == pytest.approx(3.0, abs=1e-2)
    assert training_summary(quad.losses, True, 1e-4).startswith(f"converged after {len(quad.losses)} epochs")
    short = descend(lambda g: (float(((g - 3) ** 2).sum()), 2 * (g - 3)), np.zeros((1, 1)), 0.25, 3, 1e-4)
    assert not short.converged
    assert training_summary(short.losses, False, 1e-4).endswith("still changes by more than --tol 0.0001 per "
                                                                "epoch; raise --epochs")


# --- extraction on the three-tank -------------------------------------------------------------------

@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """fdd extract kmeans on the three-tank, every fault at 20 % from 300 s (a shorter centre sweep
    and fewer restarts than the defaults keep the test fast). 'small' without the detector's noise
    floor (--noise-runs 0: the rules on their noise-free training runs), 'noisy' with it (the default)."""
    import io
    import json
    import sys

    from fddcli.cli.app import main

    d = tmp_path_factory.mktemp("extract")
    out = {}
    small = ["--scenarios", "single:20%", "--start", "300", "--sweep", "4,8,16", "--restarts", "3"]
    for name, extra in (("small", [*small, "--noise-runs", "0"]), ("noisy", small)):
        old_out, old_err = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = io.StringIO(), io.StringIO()
        try:
            code = main(["extract", "kmeans", str(SPECS / "three_tank.yaml"), *extra, "-o",
                         str(d / f"{name}.yaml"), "--json"])
            text, err = sys.stdout.getvalue(), sys.stderr.getvalue()
        finally:
            sys.stdout, sys.stderr = old_out, old_err
        out[name] = (code, json.loads(text), err, d / f"{name}_diagnoser.yaml")
    return out


def test_extracted_rules_isolate_every_training_fault_of_the_three_tank(extracted):
    code, doc, err, diag = extracted["small"]
    assert code == 0, err
    assert "warning:" not in err
    assert doc["without_rule"] == [] and doc["rules"] == doc["types"] == 5
    iso = {t["type"]: t["isolated"] for t in doc["training_isolation"]}
    # four faulty types, each isolated alone (on main the 20 % faults were never isolated: 0.2 < 0.25); the
    # leak and the pump loss, which no residual tells apart, as their group (tests/test_issue26_groups.py)
    assert iso == {"a_leak1=1e-05": ["a_leak1_or_pump1"], "clog12=0.2": ["clog12"], "pump1=0.2": ["a_leak1_or_pump1"],
                   "bias_y2=0.002": ["bias_y2"]}
    assert "(the healthy one included)" in err


def test_the_detector_stays_above_the_healthy_noise_and_says_what_it_then_misses(extracted):
    from fddcli.spec.document import load_spec

    quiet = load_spec(extracted["small"][3], ("diagnoser",)).model.detector.residuals
    noisy = load_spec(extracted["noisy"][3], ("diagnoser",)).model.detector.residuals
    # the level sensors' noise is 1 mm (0.00285 of y1's 0.351 m nominal); over three healthy runs of
    # 1001 samples its largest is about 3.3 sigma, and the threshold twice that: above 6 sigma on every column
    sources = {s.name: s.nominal for s in load_spec(extracted["noisy"][3], ("diagnoser",)).model.sources}
    for col, nominal_m in (("r_y1", 0.351), ("r_y2", 0.277), ("r_y3", 0.204)):
        sigma = 0.001 / nominal_m / sources[col]
        assert noisy[col].threshold > 6 * sigma, (col, noisy[col].threshold / sigma)
        assert noisy[col].threshold >= quiet[col].threshold
    # without the floor the detector opened on y2 at half the 2 mm bias: 1 mm, one sigma of the noise,
    # which a healthy run exceeds on a third of its samples
    assert quiet["r_y2"].threshold * sources["r_y2"] * 0.277 == pytest.approx(0.001, rel=1e-3)
    code, doc, err, _ = extracted["noisy"]
    assert code == 0
    iso = {t["type"]: t["isolated"] for t in doc["training_isolation"]}
    # the 2 mm bias is 2 sigma of the sensor noise: under the detector by design, and the warning names it
    assert iso == {"a_leak1=1e-05": ["a_leak1_or_pump1"], "clog12=0.2": ["clog12"], "pump1=0.2": ["a_leak1_or_pump1"],
                   "bias_y2=0.002": []}
    assert "misses 'bias_y2 20 % (0.002 m)' (isolated: none)" in err
    # the leak and the pump loss enter only tank 1's balance: the extraction says the diagnoser names their group
    assert ("note: the training faults 'a_leak1' and 'pump1' cannot be told apart: no residual of the plant is "
            "sensitive to one and not to the other (fdd structure isolability), so the diagnoser names them as one "
            "answer, the place 'a_leak1_or_pump1' (a_leak1 or pump1)") in err.splitlines()


def test_place_thresholds_follow_the_trained_size(extracted):
    from fddcli.spec.document import load_spec

    places = {p.name: p for p in load_spec(extracted["small"][3], ("diagnoser",)).model.places}
    # every fault trained at 20 % of its reference: the places alarm at half of that degree, 0.1
    # (with the old 0.25 against size/nominal a 20 % clog could never be isolated); pump1 has no
    # nominal: its size is a fraction of its bounds' width 1, the degree the value 0.2 itself
    assert {n: p.threshold for n, p in places.items()} == pytest.approx(
        {"a_leak1_or_pump1": 0.1, "clog12": 0.1, "bias_y2": 0.1})
    assert {n: p.faults for n, p in places.items()} == {"a_leak1_or_pump1": ["a_leak1", "pump1"], "clog12": ["clog12"],
                                                        "bias_y2": ["bias_y2"]}


def test_rules_carry_readable_names(extracted):
    text = Path(str(extracted["small"][3]).replace("_diagnoser", "")).read_text()
    assert "      # a_leak1 20 % (1e-05 m2)\n" in text and "      # clog12 20 %\n" in text
    assert "      # bias_y2 20 % (0.002 m)\n" in text and "      # pump1 0.2\n" in text


def test_a_report_grades_the_extracted_diagnoser(extracted, tmp_path):
    from fddcli.cli.app import main
    from fddcli.report.inputs import load
    from fddcli.report.verdict import assess

    spec, diag = str(SPECS / "three_tank.yaml"), str(extracted["small"][3])
    assert main(["-q", "simulate", spec, "--scenario", "clog12", "--seed", "1", "-o", str(tmp_path / "s.csv")]) == 0
    assert main(["-q", "residuals", spec, str(tmp_path / "s.csv"), "-o", str(tmp_path / "r.csv")]) == 0
    assert main(["-q", "diagnose", "--rules", diag, str(tmp_path / "r.csv"), "-o", str(tmp_path / "d.csv"),
                 "--exit-zero"]) == 0
    from fddcli.report.sections import build_report

    inputs = [load(str(tmp_path / n)) for n in ("s.csv", "r.csv", "d.csv")]
    rep = build_report(inputs, {})  # the place -> fault mapping from the diagnoser spec the sidecar names
    verdict = " ".join(str(b) for b in rep.sections[0].blocks)
    assert "declares no plant faults" not in verdict
    # a place that alarmed on the way and ended back at 0 is not an isolated fault (fdd diagnose's rule)
    assert "fault: clog12 " in verdict and "— matches the simulated fault" in verdict
    # the same through assess with the mapping the written spec declares
    by = {f.fault: f for f in assess(inputs, {"a_leak1_or_pump1": ["a_leak1", "pump1"], "clog12": ["clog12"],
                                              "bias_y2": ["bias_y2"]}).findings}
    assert by["clog12"].what == "isolated" and by["clog12"].truth == "matches"


def test_a_place_back_at_zero_is_not_an_isolated_fault():
    from types import SimpleNamespace

    from fddcli.diagnose.stream import summarise

    diag = SimpleNamespace(thresholds=np.array([0.25, 0.55, 0.25]), place_names=("leak", "bearing", "pump"),
                           name="d", detector=None, groups=())
    t = np.arange(6.0)
    q = np.array([[0, 0, 0], [0.4, 0.76, 0.1], [0.3, 0.5, 0.3], [0.1, 0.76, 0.5], [0.01, 0.76, 0.6],
                  [0.004, 0.5, 0.6]])
    res = summarise(diag, "fdes", "rules", t, q, np.ones(6, bool))
    # leak crossed at t = 1 and fell back to 0.004: not isolated, though its alarms show the crossing;
    # the bearing place alternating about its threshold stays isolated
    assert [f.name for f in res.faults] == ["pump", "bearing"]
    assert res.alarms[1, 0] and not res.alarms[-1, 0]
