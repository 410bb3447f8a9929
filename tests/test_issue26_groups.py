"""Issue 26, parts 4 and 6: the extracted diagnoser answers with an ambiguity group, and isolates biases of either sign.

On the three-tank (specs/three_tank.yaml) the tank-1 leak and the pump-1 loss enter only tank 1's
balance: ``fdd structure isolability`` proves that no residual of its level sensors tells them apart.
Before this change ``fdd extract kmeans`` gave each its own place and the diagnoser named one for the
other or both: 10 of the 20 shipped faulty runs (seeds 1, 2) and 26 of the 40 resized ones were
isolated exactly. Now the group's trained faults share one place, ``a_leak1_or_pump1``, whose verdict
reads "a_leak1 or pump1 (not isolable with these sensors)". A run is diagnosed correctly when the one
place it ends up blaming stands for the true fault alone, or for a group that holds it and that the
structural analysis proves not isolable (docs/workflows/extract-rules.md). Biases were trained on the
positive side of their bounds only and a negative one was detected but never isolated (0 of 8 per
plant); a fault whose bounds straddle 0 is now trained at both signs, its place's degree the size's
magnitude.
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
READING = "a_leak1 or pump1 (not isolable with these sensors)"


@pytest.fixture(scope="module")
def tank(tmp_path_factory):
    """``fdd extract kmeans`` of the three-tank with the default training (spread:3, both signs of the
    bias) and a shorter centre sweep and 3 restarts (the same verdicts as every default: 20/20, 38/40)."""
    import contextlib
    import io

    from fddcli.cli.app import main

    folder = tmp_path_factory.mktemp("groups")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["-q", "extract", "kmeans", TANK, "--sweep", "4,8,16,32", "--restarts", "3",
                     "-o", str(folder / "rules.yaml"), "--json"]) == 0
    (folder / "extract.json").write_text(out.getvalue())
    return folder / "rules_diagnoser.yaml"


@pytest.fixture(scope="module")
def plant():
    return fdd.load_plant(TANK)


def _residuals(plant, scenario: str, seed: int) -> Table:
    names, data = fdd.simulate(plant, scenario, seed=seed).columns()
    return fdd.residuals(plant, Table(tuple(names), np.asarray(data, float), f"{scenario}.csv"))


def _resized(plant, scenario: str, value: float) -> str:
    """A copy of ``scenario`` with its one fault at ``value`` (in the fault's unit), added to ``plant``."""
    sc = plant.scenarios[scenario]
    (fault, event), = sc.faults.items()
    key = f"{scenario}@{value:g}"
    plant.scenarios[key] = sc.model_copy(update={"faults": {fault: event.model_copy(update={"value": value,
                                                                                             "percent": None})}})
    return key


def _groups() -> list[set[str]]:
    from fddcli.api.structure import isolability

    return [set(g) for g in isolability(TANK).ambiguity_groups if len(g) > 1]


def correct(faults, injected: str, groups: list[set[str]]) -> bool:
    """The grading rule: one isolated place, standing for the true fault alone or for a structural
    ambiguity group that holds it."""
    if len(faults) != 1:
        return False
    stands = set(faults[0].to_dict().get("group", [faults[0].name]))
    return stands == {injected} or (injected in stands and stands in groups)


def test_places_of_an_ambiguity_group_merge_into_one():
    from fddcli.diagnose.extract import grouped_places

    assert grouped_places(["a", "b", "c", "d"], [["d", "b"], ["a"], ["c", "x"]]) == (
        ["a", "b_or_d", "c"], [(), ("b", "d"), ()])
    # a group with one trained member is no group
    assert grouped_places(["a", "b"], [["a", "z"]]) == (["a", "b"], [(), ()])


def test_only_a_place_named_after_its_faults_is_a_group():
    # the induction motor's places stand for fault classes ('winding': xM, Rs or xLS): no group, their names
    motor = fdd.load_diagnoser(str(SPECS / "motor_diagnoser.yaml"))
    assert motor.groups == () and motor.reading(motor.place_names.index("winding")) == "winding"
    from fddcli.diagnose.build import group_reading

    assert group_reading("a_or_b", ["a", "b"], "why") == "a or b (why)" and group_reading("ab", ["a", "b"]) == ""


def test_the_diagnoser_spec_names_the_group_and_says_why(tank):
    from fddcli.spec.document import load_spec

    assert _groups() == [{"a_leak1", "pump1"}]
    places = {p.name: p for p in load_spec(str(tank), ("diagnoser",)).model.places}
    assert {n: p.faults for n, p in places.items()} == {
        "a_leak1_or_pump1": ["a_leak1", "pump1"], "clog12": ["clog12"], "bias_y2": ["bias_y2"]}
    assert places["a_leak1_or_pump1"].description == "not isolable with these sensors"
    doc = json.loads(tank.with_name("extract.json").read_text())  # fdd extract --json says so too
    assert doc["groups"] == [["a_leak1", "pump1"]] and doc["places"] == ["a_leak1_or_pump1", "clog12", "bias_y2"]
    iso = {t["type"]: t for t in doc["training_isolation"]}
    assert iso["pump1=0.8"]["isolated"] == ["a_leak1_or_pump1"] and iso["pump1=0.8"]["hit"]
    assert places["clog12"].description is None
    # the bias is trained at both signs: its labels are the sizes' magnitudes (0.5, 1.41, 4 cm of 1 cm)
    rules = tank.with_name("rules.yaml").read_text()
    assert "# bias_y2 -400 % (-0.04 m)" in rules and "fm" not in rules


def test_every_shipped_faulty_run_of_the_three_tank_is_diagnosed_with_the_group_named(tank, plant):
    diag, groups = fdd.load_diagnoser(str(tank)), _groups()
    verdicts = {}
    for scenario, sc in plant.scenarios.items():
        if not sc.faults:
            continue
        (fault,) = sc.faults
        for seed in (1, 2):
            faults = fdd.diagnose(diag, _residuals(plant, scenario, seed)).faults
            verdicts[(scenario, seed)] = correct(faults, fault, groups)
            doc = faults[0].to_dict() if faults else {}
            if fault in ("a_leak1", "pump1"):  # the group, by its readable verdict
                assert doc.get("reading") == READING and doc.get("group") == ["a_leak1", "pump1"], (scenario, doc)
            else:  # an isolable fault keeps its meaning: the fault itself, no group
                assert doc.get("name") == fault and "group" not in doc, (scenario, doc)
    assert len(verdicts) == 20 and all(verdicts.values()), [k for k, ok in verdicts.items() if not ok]


def test_resized_and_negative_faults_of_the_three_tank(tank, plant):
    # every faulty scenario at 10, 30, 60 and 90 % of its fault's far bound, seed 1: 38 of 40 (the two
    # misses: the 5 mm bias, open and closed loop, under the detector's noise floor by design)
    diag, groups = fdd.load_diagnoser(str(tank)), _groups()
    added, resized, negative = [], {}, {}
    try:
        for scenario in [s for s, sc in plant.scenarios.items() if sc.faults]:
            (fault,) = plant.scenarios[scenario].faults
            lo, hi = plant.faults[fault].bounds
            far = hi if abs(hi) >= abs(lo) else lo
            for frac in (0.1, 0.3, 0.6, 0.9):
                added.append(_resized(plant, scenario, frac * far))
                resized[added[-1]] = correct(fdd.diagnose(diag, _residuals(plant, added[-1], 1)).faults, fault, groups)
            if lo < 0 < hi:  # the bias below zero (trained at -0.5, -1.4 and -4 cm), 30 to 90 % of its bound
                for frac in (0.3, 0.6, 0.9):
                    added.append(_resized(plant, scenario, frac * lo))
                    faults = fdd.diagnose(diag, _residuals(plant, added[-1], 1)).faults
                    negative[added[-1]] = [f.name for f in faults] == [fault]
    finally:
        for key in added:
            plant.scenarios.pop(key, None)
    assert len(resized) == 40 and sum(resized.values()) >= 36, [k for k, ok in resized.items() if not ok]
    assert len(negative) == 6 and all(negative.values()), negative


def test_diagnose_and_report_say_the_group(cli, tank, tmp_path):
    assert cli("-q", "simulate", TANK, "-s", "pump1_loss_pi", "--seed", "1", "-o", tmp_path / "run.csv").code == 0
    assert cli("-q", "residuals", TANK, tmp_path / "run.csv", "-o", tmp_path / "res.csv").code == 0
    r = cli("diagnose", "--rules", tank, tmp_path / "res.csv", "-o", tmp_path / "d.csv")
    assert r.code == 1, r.err
    rows = [ln for ln in r.err.splitlines() if ln.startswith("1 ")]
    assert len(rows) == 1 and rows[0].startswith(f"1     {READING}  0.")
    r = cli("diagnose", "--rules", tank, tmp_path / "res.csv", "--json", "--exit-zero")
    (fault,) = json.loads(r.out)["faults"]
    assert (fault["name"], fault["group"], fault["reading"]) == ("a_leak1_or_pump1", ["a_leak1", "pump1"], READING)
    # CI formats key on the place's name and say the group's reading
    ci = cli("diagnose", "--rules", tank, tmp_path / "res.csv", "--output-format", "github", "--exit-zero")
    (line,) = ci.out.splitlines()
    assert line.startswith("::error") and "title=fault a_leak1_or_pump1" in line and f"fault '{READING}' isolated" in line
    from fddcli.report.inputs import load
    from fddcli.report.sections import build_report
    from fddcli.report.verdict import assess

    inputs = [load(str(tmp_path / n)) for n in ("run.csv", "res.csv", "d.csv")]
    verdict = " ".join(str(b) for b in build_report(inputs, {}).sections[0].blocks)
    assert verdict.startswith(f"fault: {READING} degree ") and "— matches the simulated fault" in verdict
    assert "simulated 'pump1' from 300 s, one of the group a_leak1 or pump1" in verdict
    # graded the same from the --json summary, which carries the group itself
    (tmp_path / "d.json").write_text(r.out)
    (finding,) = assess([inputs[0], load(str(tmp_path / "d.json"))]).findings
    assert (finding.fault, finding.what, finding.truth) == (READING, "isolated", "matches")
    # the group is no answer for a fault outside it: the same diagnosis against a simulated clog is false
    head, rest = (tmp_path / "run.csv").read_text().split("\n", 1)
    swapped = head.replace("fault.pump1", "@").replace("fault.clog12", "fault.pump1").replace("@", "fault.clog12")
    (tmp_path / "clog.csv").write_text(swapped + "\n" + rest)
    (finding,) = assess([load(str(tmp_path / "clog.csv")), load(str(tmp_path / "d.json"))]).findings
    assert (finding.fault, finding.truth) == (READING, "false")
