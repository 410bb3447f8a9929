"""The shipped motor monitors (specs/monitors/): what ``fdd detect`` gives with them, as docs/pca.md says."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fddcli.detect.pca import fit_monitor, model_from_spec
from fddcli.data import read_table
from fddcli.plants import load_plant
from fddcli.simulate.run import simulate
from fddcli.spec.monitor import load_monitor

REPO = Path(__file__).resolve().parents[1]
MOTOR = REPO / "specs" / "induction_motor.yaml"
MONITORS = {name: REPO / "specs" / "monitors" / f"motor_{name}.yaml" for name in ("static", "dynamic", "dynamic_outputs")}
COLUMNS = {"static": (["va", "vb", "vc", "ia", "ib", "ic", "speed"], 1),
           "dynamic": (["va", "vb", "vc", "ia", "ib", "ic", "speed"], 6),
           "dynamic_outputs": (["ia", "ib", "ic", "speed"], 6)}


def test_shipped_monitors_are_the_fit_of_the_nominal_run():
    traj = simulate(load_plant(MOTOR), "nominal", noise=False)
    y = {m: traj.y[i] for i, m in enumerate(traj.outputs)}
    for name, path in MONITORS.items():
        cols, lags = COLUMNS[name]
        fresh = fit_monitor(np.column_stack([y[c] for c in cols]), cols, lags, None, 0.8, 0.99,
                            "jackson-mudholkar", "nominal")
        shipped = model_from_spec(load_monitor(str(path)))
        assert shipped.components == fresh.components == 3
        for attr in ("t2_limit", "spe_limit"):
            assert getattr(shipped, attr) == pytest.approx(getattr(fresh, attr), rel=1e-9), (name, attr)
        np.testing.assert_allclose(shipped.eigenvalues[:5], fresh.eigenvalues[:5], rtol=1e-9)


@pytest.fixture(scope="module")
def bearing(tmp_path_factory):
    """Scenario I a (bearing friction 0 -> 1 at 1.8 s), the first 2.5 s."""
    from fddcli.cli.app import main

    path = tmp_path_factory.mktemp("motor") / "bearing.csv"
    assert main(["-q", "simulate", str(MOTOR), "-s", "bearing_abrupt", "--duration", "2.5", "-o", str(path)]) == 0
    return path


@pytest.mark.parametrize("name,alarms,first", [("static", 174, 0.0), ("dynamic", 169, 1 / 120)])
def test_detect_alarms_on_the_start_up_only(cli, bearing, tmp_path, name, alarms, first):
    # docs/pca.md: trained on the whole run, only the start-up transient (t < 0.3 s) exceeds the limits;
    # the bearing fault at 1.8 s is not detected (peak SPE after 1.5 s below 10 % of its limit)
    out = tmp_path / "stats.csv"
    res = cli("detect", "-m", MONITORS[name], bearing, "--json", "--exit-zero", "-o", out)
    assert res.code == 0
    doc = json.loads(res.out)
    assert doc["samples"] == 1501 and doc["alarms"] == alarms
    assert doc["first_alarm"]["time"] == pytest.approx(first)
    stats = read_table(str(out), allow_empty_cells=True)
    t, alarm = stats.column("time"), stats.column("alarm")
    assert t[alarm == 1].max() < 0.3
    late = t >= 1.5
    assert np.nanmax(stats.column("spe")[late] / stats.column("spe_limit")[late]) < 0.1
    assert np.nanmax(stats.column("t2")[late] / stats.column("t2_limit")[late]) < 0.14
    # without --exit-zero the alarms make it the CI gate's exit 1
    assert cli("-q", "detect", "-m", MONITORS[name], bearing, "-o", tmp_path / "again.csv").code == 1
