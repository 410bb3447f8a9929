"""Issue 26, parts 4 and 6: extraction defaults that hold across fault sizes and above the noise.

On the main before this change ``fdd extract kmeans`` trained every fault at one size (half its
reference) and lowered the detector to half the smallest trained residual: the dc motor's detector
opened on every healthy run (its current threshold below the sensor noise), the three-tank's 30 %
clog (trained at 50 %) was never isolated, and ``diagnose``/``report`` did not say that the
residuals they read came from the commanded inputs. ``extract`` also kept its logic in cli/.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import fddcli.api as fdd
from fddcli.data import Table

SPECS = Path(__file__).resolve().parent.parent / "specs"
TANK = str(SPECS / "three_tank.yaml")


def test_spread_sizes_run_from_a_tenth_to_four_fifths_of_the_far_bound():
    from fddcli.diagnose.extract import parse_scenarios

    motor = fdd.load_plant(str(SPECS / "dc_motor.yaml"))
    types = parse_scenarios(motor, ["spread:3"])
    sizes = {}
    for ft in types[1:]:
        (f, v), = ft.faults
        sizes.setdefault(f, []).append(v)
    # geometric: 0.1, 0.1 * sqrt(8), 0.8 of the span from 0 to the far bound (V_loss [0, 0.9],
    # i_bias [-5, 5]: each side, the positive one first, b_fric [0, 0.5])
    np.testing.assert_allclose(sizes["V_loss"], [0.09, 0.09 * 8 ** 0.5, 0.72], rtol=1e-12)
    np.testing.assert_allclose(sizes["i_bias"], [0.5, 0.5 * 8 ** 0.5, 4.0, -0.5, -0.5 * 8 ** 0.5, -4.0], rtol=1e-12)
    np.testing.assert_allclose(sizes["b_fric"], [0.05, 0.05 * 8 ** 0.5, 0.4], rtol=1e-12)
    assert types[0].name == "healthy" and len(types) == 13
    # a fixed size (--faults name=SIZE) keeps its one size; bounds away from zero spread from the near bound
    tank = fdd.load_plant(TANK)
    fixed = [dict(ft.faults) for ft in parse_scenarios(tank, ["spread:2"], ["pump1=0.3", "clog12"])[1:]]
    assert fixed == [{"pump1": 0.3}, {"clog12": pytest.approx(0.09)}, {"clog12": pytest.approx(0.72)}]
    from dataclasses import replace

    from fddcli.diagnose.extract import spread_sizes

    np.testing.assert_allclose(spread_sizes(replace(tank.faults["clog12"], bounds=(0.2, 1.0)), 2), [0.28, 0.84])


def test_spread_needs_a_count(cli, tmp_path):
    r = cli("extract", "kmeans", TANK, "--scenarios", "spread:x", "-o", tmp_path / "r.yaml")
    assert r.code == 2
    assert r.err.strip().splitlines()[-1] == "error: expected a number of sizes such as 'spread:3' in --scenarios, but found 'spread:x'"


def test_the_detector_floor_is_twice_the_largest_healthy_residual():
    from fddcli.diagnose.extract import NOISE_MARGIN, detector_thresholds

    finals = [np.array([0.0, 0.2, 0.004]), np.array([0.5, 0.001, 0.0])]
    # without noise: detect, lowered to half the smallest final residual of each column
    assert detector_thresholds(finals, 0.05) == pytest.approx((0.05, 0.0005, 0.002))
    noise = np.array([0.001, 0.003, 0.0005])
    got = detector_thresholds(finals, 0.05, noise)
    assert got == pytest.approx((0.05, NOISE_MARGIN * 0.003, 0.002))
    assert all(t >= NOISE_MARGIN * n for t, n in zip(got, noise))


@pytest.fixture(scope="module")
def tank(tmp_path_factory):
    """``fdd extract kmeans`` on the three-tank with the default training (spread:3) and noise floor;
    a shorter centre sweep and 3 restarts keep it fast (the full defaults: docs/workflows/extract-rules.md)."""
    from fddcli.cli.app import main

    folder = tmp_path_factory.mktemp("tank")
    assert main(["-q", "extract", "kmeans", TANK, "--sweep", "4,8,16,32", "--restarts", "3",
                 "-o", str(folder / "rules.yaml")]) == 0
    return str(folder / "rules_diagnoser.yaml")


def _residuals(plant, scenario: str, seed: int) -> Table:
    names, data = fdd.simulate(plant, scenario, seed=seed).columns()
    return fdd.residuals(plant, Table(tuple(names), np.asarray(data, float), f"{scenario}.csv"))


def _isolated(diag, table):
    d = fdd.diagnose(diag, table)
    return d.detected_at, {p.name for p in d.places if p.threshold is not None and p.final >= p.threshold}


def test_three_tank_defaults_isolate_the_clog_and_the_bias_at_untrained_sizes_and_no_healthy_run(tank):
    plant = fdd.load_plant(TANK)
    for scenario in ("nominal", "nominal_pi"):
        for seed in (1, 2, 3, 4, 5):
            assert _isolated(tank, _residuals(plant, scenario, seed)) == (None, set()), (scenario, seed)
    # a 30 % clog and a 2 cm bias, open and closed loop (trained at 9/25/72 % and 0.5/1.4/4 cm)
    for scenario in ("clog12", "clog12_pi", "bias_y2", "bias_y2_pi"):
        detected, isolated = _isolated(tank, _residuals(plant, scenario, 1))
        assert detected is not None and detected >= 300 and isolated == set(plant.scenarios[scenario].faults), scenario
    # the leak and the pump loss enter the same balance of tank 1 (fdd structure isolability: "a_leak1 and
    # pump1 cannot be told apart"): the diagnoser names their group, one place (tests/test_issue26_groups.py)
    for scenario in ("leak1", "pump1_loss", "pump1_loss_pi"):
        detected, isolated = _isolated(tank, _residuals(plant, scenario, 1))
        assert detected is not None and isolated == {"a_leak1_or_pump1"}, (scenario, isolated)


def test_the_extraction_api_gives_what_the_command_prints(cli, tmp_path):
    from fddcli.api.diagnosers import ExtractOptions, extract_kmeans, extraction_training

    argv = ["--centres", "4", "--restarts", "1", "--sequence", "5"]
    spec = str(SPECS / "dc_motor.yaml")
    r = cli("extract", "kmeans", spec, *argv, "-o", tmp_path / "a.yaml", "--json")
    assert r.code == 0, r.err
    out = extract_kmeans(spec, str(tmp_path / "b.yaml"), centres="4", restarts=1, sequence=5)
    doc = json.loads(r.out)
    mine = out.to_dict()
    for key in ("rules_file", "diagnoser_file"):
        doc.pop(key), mine.pop(key)
    assert mine == doc
    assert out.ambiguous == () and out.notes() == []  # the motor's three faults are isolable structurally
    # the same files, bar the rule file's name in the diagnoser
    assert (tmp_path / "a.yaml").read_text() == (tmp_path / "b.yaml").read_text()
    assert ((tmp_path / "a_diagnoser.yaml").read_text().replace("a.yaml", "b.yaml")
            == (tmp_path / "b_diagnoser.yaml").read_text())
    # the detector of the written diagnoser is above twice the healthy noise of the base scenario
    from fddcli.spec.document import load_spec

    model = load_spec(str(tmp_path / "b_diagnoser.yaml"), ("diagnoser",)).model
    noise = out_noise = extraction_training(spec, ExtractOptions(centres="4", restarts=1, sequence=5,
                                                                 scenarios=("i_bias=1",))).noise
    assert noise is not None and out_noise.shape == (3,)
    for src, n in zip(model.sources, noise):
        assert model.detector.residuals[src.name].threshold >= 2 * n / src.nominal * (1 - 1e-9)


def test_diagnose_and_report_say_the_residuals_came_from_the_commanded_input(cli, tmp_path):
    spec = str(SPECS / "dc_motor.yaml")
    assert cli("-q", "extract", "kmeans", spec, "--centres", "4", "--restarts", "1", "--sequence", "5",
               "-o", tmp_path / "rules.yaml").code == 0
    assert cli("-q", "simulate", spec, "-s", "voltage_loss_pi", "--seed", "1", "-o", tmp_path / "run.csv").code == 0
    assert cli("-q", "residuals", spec, tmp_path / "run.csv", "-o", tmp_path / "res.csv").code == 0
    r = cli("diagnose", "--rules", tmp_path / "rules_diagnoser.yaml", tmp_path / "res.csv", "-o", tmp_path / "d.csv",
            "--exit-zero")
    assert r.code == 0, r.err
    assert r.err.splitlines()[0] == (f"note: the diagnosed residuals came from the commanded input 'V' (fdd residuals "
                                     f"of '{spec}'), not the applied 'applied.V'")
    r = cli("report", tmp_path / "run.csv", tmp_path / "res.csv", tmp_path / "d.csv", "-o", tmp_path / "rep.html")
    assert r.code == 0, r.err
    assert r.err.splitlines()[0] == (f"note: the reported residuals came from the commanded input 'V' (fdd residuals "
                                     f"of '{spec}'), not the applied 'applied.V'")
    # from stdin (no sidecar) nothing is said
    r = cli("diagnose", "--rules", tmp_path / "rules_diagnoser.yaml", "-", "--exit-zero",
            stdin=(tmp_path / "res.csv").read_text())
    assert "note:" not in r.err


def test_a_negative_trained_size_gives_a_valid_rule_spec(cli, tmp_path):
    # the label of a -100 % size was named 'f-100', which the rule spec refuses (error E204); then 'fm100',
    # a degree below 0 that no place threshold could reach: the degree is now the size's magnitude
    r = cli("-q", "extract", "kmeans", str(SPECS / "dc_motor.yaml"), "-s", "i_bias=-1,i_bias=1", "--centres", "4",
            "--restarts", "1", "--sequence", "5", "-o", tmp_path / "neg.yaml")
    assert r.code == 0, r.err
    text = (tmp_path / "neg.yaml").read_text()
    assert "fm100" not in text and "{name: f100, mf: trimf, params: [0, 1, 2]}" in text
    assert "# i_bias 100 % (1 A)" in text
    assert cli("rules", "check", tmp_path / "neg.yaml").code == 0
