"""The helicopter application (6.3): the shipped k-means diagnoser on the three scenarios of 6.3.3, Appendix A."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

SPECS = Path(__file__).resolve().parent.parent / "specs"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    # the documented pipeline: fdd simulate -> fdd residuals -> the diagnoser
    from fddcli.cli.app import main
    from fddcli.diagnose.build import build
    from fddcli.diagnose.run import run
    from fddcli.io import read_table
    from fddcli.spec.document import load_spec

    d = tmp_path_factory.mktemp("heli")
    diag = build(load_spec(SPECS / "helicopter_diagnoser.yaml", ("diagnoser",)))
    out = {}
    for s in ("abrupt_rotor", "incipient_rotor", "abrupt_rotor_stuck"):
        assert main(["--quiet", "simulate", str(SPECS / "helicopter.yaml"), "--scenario", s, "-o", str(d / f"{s}.csv")]) == 0
        assert main(["--quiet", "residuals", str(SPECS / "helicopter.yaml"), str(d / f"{s}.csv"),
                     "-o", str(d / f"r_{s}.csv")]) == 0
        res = run(diag, read_table(str(d / f"r_{s}.csv")), "fdes")
        out[s] = (dict(zip(res.place_names, res.places[-1])), dict(zip(res.place_names, res.places.max(axis=0))),
                  res)
    return out


@pytest.mark.parametrize("scenario", ["abrupt_rotor", "abrupt_rotor_stuck"])
def test_abrupt_50_percent_faults_of_parameters_3_and_4_are_isolated(runs, scenario):
    final, _, res = runs[scenario]
    assert final["param3"] == pytest.approx(0.5, abs=0.01) and final["param4"] == pytest.approx(0.5, abs=0.01)
    assert [f.name for f in res.faults[:2]] == ["param3", "param4"]


def test_incipient_20_percent_parameter_5_fault_stays_below_threshold(runs):
    # as the thesis found (Figure 6.12); fdd's place threshold is 0.25
    final, peak, _ = runs["incipient_rotor"]
    assert peak["param5"] < 0.25


def test_what_is_not_reproduced(runs):
    # documented in docs/diagnose.md: in the incipient scenario the diagnoser ends on act3 rather
    # than param3, and the stuck lateral actuator of scenario 3 is not isolated at the end
    final, _, _ = runs["incipient_rotor"]
    assert final["param3"] < 0.25 and final["act3"] > 0.25
    final3, _, _ = runs["abrupt_rotor_stuck"]
    assert final3["stuck1"] < 0.25


def test_shipped_rules_regenerate_deterministically_on_small_settings(tmp_path):
    from fddcli.cli.app import main

    args = ["--quiet", "extract", "kmeans", str(SPECS / "helicopter.yaml"), "-s", "single:0.5,param3=0.5+param4=0.5",
            "--faults", "param3,param4,param5", "--start", "0.02", "-k", "8", "-n", "20", "-r", "2", "--seed", "7",
            "--stride", "10"]
    assert main([*args, "-o", str(tmp_path / "a.yaml")]) == 0
    assert main([*args, "-o", str(tmp_path / "b.yaml")]) == 0
    assert (tmp_path / "a.yaml").read_bytes() == (tmp_path / "b.yaml").read_bytes()
    # the shipped spec records the settings it was extracted with
    head = (SPECS / "helicopter_diagnoser_rules.yaml").read_text().splitlines()[:10]
    assert any("centres 101, sequence 20, stride 10, restarts 3, seed 7" in line for line in head)


def test_appendix_a_rules_load_and_follow_the_printed_numbers():
    from fddcli.check import check_fuzzy
    from fddcli.spec.document import load_spec

    loaded = load_spec(SPECS / "helicopter_appendix_a.yaml")
    checked = check_fuzzy(loaded)
    assert list(checked) == ["act1_percent", "act3_percent", "act4_percent", "act3_stuck", "param2_percent",
                             "param3_percent", "param4_percent"]
    for name, cs in checked.items():
        ocr = loaded.model.systems[name].notes
        printed = re.findall(r"(\d+)\[([0-9 ]+),\s*(\d)\s*\(1\)\s*:\s*1", ocr)
        assert [int(n) for n, _, _ in printed] == [r.number for r in cs.rules]
        for (n, bits, label), rule in zip(printed, cs.rules):
            one = bits.replace(" ", "").index("1") + 1
            assert abs(one - int(n)) <= 2  # the OCR drops or adds at most two zeros before the 1
            assert [p.variable.index for p in rule.antecedent] == [int(n)]
            assert rule.consequent[0].term.index == int(label) and rule.notation == "appendix_a"
    assert "Illegible groups" in loaded.model.description
    for group in ("2 (actuator-2", "5 (actuator-1 stuck)", "6 (actuator-2 stuck)", "8 (actuator-4 stuck)",
                  "9 (parameter-1"):
        assert group in loaded.model.description.replace("\n", " ")


def test_twelve_place_diagnoser_trained_with_ramps_finds_scenario_2s_param3(tmp_path):
    # specs/helicopter12_diagnoser.yaml (docs/diagnose.md): the thesis' 12 places, trained on abrupt and
    # ramped faults; Scenario 2 (incipient) now ends on param3 0.5, which the 10-place one lost
    from fddcli.cli.app import main
    from fddcli.diagnose.build import build
    from fddcli.diagnose.run import run
    from fddcli.io import read_table
    from fddcli.spec.document import load_spec

    diag = build(load_spec(SPECS / "helicopter12_diagnoser.yaml", ("diagnoser",)))
    assert diag.place_names == ("param1", "param2", "param3", "param4", "act1", "act2", "act3", "act4",
                                "stuck1", "stuck2", "stuck3", "stuck4")
    assert main(["--quiet", "simulate", str(SPECS / "helicopter.yaml"), "--scenario", "incipient_rotor",
                 "-o", str(tmp_path / "s.csv")]) == 0
    assert main(["--quiet", "residuals", str(SPECS / "helicopter.yaml"), str(tmp_path / "s.csv"),
                 "-o", str(tmp_path / "r.csv")]) == 0
    res = run(diag, read_table(str(tmp_path / "r.csv")), "fdes")
    final = dict(zip(res.place_names, res.places[-1]))
    peak = dict(zip(res.place_names, res.places.max(axis=0)))
    assert final["param3"] == pytest.approx(0.5, abs=0.01)
    assert [p for p, v in final.items() if v >= 0.25] == ["param3"]  # param4 is lost at the end (peak 0.5)
    assert peak["param4"] == pytest.approx(0.5, abs=0.01)
