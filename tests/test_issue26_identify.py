"""Issue 26, part 4 (identify): the adequacy check's false rejections, the default window's interval
coverage, a healthy run, nearly collinear candidates.

On the main before this change the baseline's AR(1) coefficient, whatever its size, prewhitened the
fit residual: a white baseline of 200 samples gives |a| ≈ 0.1 by chance, and the whitened white
residual then failed the Ljung–Box test about 10 times as often as its 1 % level; an outputs fit
started the window from the fault-free run's state, so the three-tank's intervals missed the truth;
a healthy record was exit 4 ("no window to estimate over").
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

SPECS = Path(__file__).resolve().parent.parent / "specs"
TANK = str(SPECS / "three_tank.yaml")


def test_white_residuals_are_rejected_at_the_stated_level():
    # the true fault model with white noise: the fit residual is white, and so is the baseline
    from fddcli.estimate.uncertainty import WHITENESS_ALPHA, adequacy, baseline_noise

    runs, rejected = 200, 0  # cheap: the check alone, on synthetic residuals
    for seed in range(runs):
        rng = np.random.default_rng(seed)
        R = 1e-3 * rng.standard_normal((3, 900))
        sel = np.zeros(900, dtype=bool)
        sel[:200] = True
        noise = baseline_noise(R, sel, np.full(3, 1e-12), (0.0, 199.0), ("a", "b", "c"))
        rejected += not adequacy(1e-3 * rng.standard_normal((3, 700)), noise, 4).adequate
    # at most the binomial 95 % bound of a 1 % test over 200 runs (4); the main rejected 34
    assert WHITENESS_ALPHA == 0.01
    assert rejected <= 4


def test_a_coloured_baseline_still_prewhitens():
    from fddcli.estimate.uncertainty import baseline_noise

    rng = np.random.default_rng(3)
    e = rng.standard_normal(400)
    x = np.empty(400)
    x[0] = e[0]
    for i in range(1, 400):
        x[i] = 0.8 * x[i - 1] + e[i]
    noise = baseline_noise(np.vstack([x, e]), np.ones(400, dtype=bool), np.zeros(2), (0.0, 399.0), ("x", "e"))
    assert noise.ar["x"][0] == pytest.approx(0.8, abs=0.08)
    assert noise.ar["e"][0] == 0.0  # white: within 3 standard errors (0.15) of 0


def _outputs_only(plant, tr):
    from fddcli.data import Table

    names, data = tr.columns()
    keep = [i for i, n in enumerate(names) if n not in plant.states]
    return Table(tuple(names[i] for i in keep), data[:, keep], "run.csv")


def test_the_default_windows_intervals_cover_the_truth_and_the_check_accepts_the_true_model():
    # 20 seeds of the three-tank's 10 % leak (5e-6 m2), the sensors only (as measured data has them),
    # the exact fault model, the default trigger window
    from fddcli import api
    from fddcli.estimate.identify import IdentifyOptions
    from fddcli.estimate.pipeline import identify_spec
    from fddcli.simulate.run import simulate

    plant = api.load_plant(TANK)
    covered, rejected, errors = 0, 0, []
    for seed in range(1, 21):
        table = _outputs_only(plant, simulate(plant, "leak1", seed=seed))
        _, res = identify_spec(TANK, table, IdentifyOptions(faults=("a_leak1",), starts=1))
        lo, hi = res.interval[0, -1]
        covered += lo <= 5e-6 <= hi
        rejected += not res.adequacy.adequate
        errors.append(res.values[0, -1] / 5e-6 - 1.0)
    assert covered >= 18
    assert rejected <= 1
    assert np.max(np.abs(errors)) < 0.05


def test_a_healthy_record_has_no_fault_to_estimate(cli, tmp_path):
    import json

    assert cli("--quiet", "simulate", TANK, "-s", "nominal", "--seed", "1", "-o", tmp_path / "h.csv").code == 0
    r = cli("identify", TANK, tmp_path / "h.csv", "--json")
    assert r.code == 0, r.err
    doc = json.loads(r.out)
    assert doc["fault_found"] is False and doc["faults"] == [] and doc["collinear"] == []
    r = cli("identify", TANK, tmp_path / "h.csv")
    assert r.code == 0
    last = r.err.strip().splitlines()[-1]
    assert last.startswith("three_tank: no fault to estimate: the residual never exceeds the trigger threshold "
                           "'5' (noise levels) for 3 samples running (largest: ")


def test_collinear_pairs_are_named_from_the_estimates_covariance():
    from fddcli.estimate.identify import collinear_pairs

    cov = np.array([[1.0, -0.99, 0.1], [-0.99, 1.0, 0.0], [0.1, 0.0, 0.0]])
    assert collinear_pairs(cov, ("a_leak1", "pump1", "clog12")) == (("a_leak1", "pump1", pytest.approx(-0.99)),)
    assert collinear_pairs(np.diag([1.0, 2.0]), ("a", "b")) == ()


def test_the_open_loop_leak_and_pump_loss_are_named_as_a_pair(tmp_path):
    # open loop the leak's flow follows sqrt(h1) while the pump loss is a fixed share of the command, but
    # h1 moves little: their estimates still correlate at -0.999, which identify says, while the fit
    # puts the size on the leak
    from fddcli import api
    from fddcli.estimate.identify import IdentifyOptions
    from fddcli.estimate.pipeline import identify_spec
    from fddcli.simulate.run import simulate

    plant = api.load_plant(TANK)
    _, res = identify_spec(TANK, _outputs_only(plant, simulate(plant, "leak1", seed=4)), IdentifyOptions(starts=2))
    assert res.faults[0].name == "a_leak1"
    assert res.faults[0].estimate == pytest.approx(5e-6, rel=0.03)
    pair = [(*c.faults, c.correlation) for c in res.collinear if set(c.faults) == {"a_leak1", "pump1"}]
    assert pair and pair[0][2] < -0.99
