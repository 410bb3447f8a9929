"""The helicopter application (6.3): the 12-place k-means diagnoser on the three scenarios of 6.3.3, Appendix A."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

SPECS = Path(__file__).resolve().parent.parent / "specs"
PLACES = ("param1", "param2", "param3", "param4", "act1", "act2", "act3", "act4",
          "stuck1", "stuck2", "stuck3", "stuck4")


def _measured(d: Path, scenario: str) -> Path:
    """The scenario's residuals: fdd simulate writes the commanded inputs under the inputs' names (the
    applied ones as applied.<input>), so fdd residuals on its CSV drives the model with the commands."""
    from fddcli.cli.app import main

    if not (d / f"{scenario}.csv").exists():
        assert main(["--quiet", "simulate", str(SPECS / "helicopter.yaml"), "--scenario", scenario,
                     "-o", str(d / f"{scenario}.csv")]) == 0
    assert main(["--quiet", "residuals", str(SPECS / "helicopter.yaml"), str(d / f"{scenario}.csv"),
                 "-o", str(d / f"r_{scenario}.csv")]) == 0
    return d / f"r_{scenario}.csv"


@pytest.fixture(scope="module")
def diag():
    from fddcli.diagnose.build import build
    from fddcli.spec.document import load_spec

    return build(load_spec(SPECS / "helicopter12_diagnoser.yaml", ("diagnoser",)))


@pytest.fixture(scope="module")
def runs(tmp_path_factory, diag):
    from fddcli.diagnose.stream import run
    from fddcli.data import read_table

    d = tmp_path_factory.mktemp("heli")
    out = {}
    for s in ("abrupt_rotor", "incipient_rotor", "abrupt_rotor_stuck"):
        path = _measured(d, s)
        res = run(diag, read_table(str(path)), "fdes")
        out[s] = (dict(zip(res.place_names, res.degrees[-1])), dict(zip(res.place_names, res.degrees.max(axis=0))),
                  res, path)
    return out


def _isolated(final: dict) -> list[str]:
    return sorted(p for p, v in final.items() if v >= 0.25)


def test_twelve_places_four_parameters_four_actuators_four_stuck(diag):
    # Appendix A: parameters 1-4, four actuators each with a percentage and a stuck fault
    assert diag.place_names == PLACES
    assert diag.super_events.spacing == 20 and diag.super_events.sequences.shape[1] == 20
    assert diag.super_events.centres.shape[0] == 101


@pytest.mark.parametrize("scenario, expected", [
    ("abrupt_rotor", {"param3": 0.5, "param4": 0.5}),
    ("incipient_rotor", {"param3": 0.5, "param4": 0.5}),
    ("abrupt_rotor_stuck", {"param3": 0.5, "param4": 0.5, "stuck1": 1.0}),
])
def test_each_scenario_ends_on_exactly_the_thesis_faults(runs, scenario, expected):
    # 6.3.3 Scenarios 1-3 (Figures 6.11-6.13): the faults created, at the sizes created, at the end of the run
    final, _, res, _ = runs[scenario]
    assert _isolated(final) == sorted(expected)
    for p, v in expected.items():
        assert final[p] == pytest.approx(v, abs=0.01)
    assert sorted(f.name for f in res.faults if f.degree >= 0.25) == sorted(expected)


def test_what_crosses_the_threshold_on_the_way(runs):
    # documented in docs/diagnose.md: before the last super events, places of faults that look alike
    # (the fuselage and wing parameters, whose residuals are 1.5-4 % of the scale) cross 0.25 for a while
    transient = {s: sorted(p for p in PLACES if runs[s][1][p] >= 0.25 and runs[s][0][p] < 0.25) for s in runs}
    assert transient == {"abrupt_rotor": ["param1", "param2"], "incipient_rotor": ["act4", "param2"],
                         "abrupt_rotor_stuck": []}
    # the places stay 0 until 0.76 s, the first sample with a whole super event (19 x 20 samples) behind it
    share = {}
    for s, (_, _, res, _) in runs.items():
        assert not res.degrees[res.time < 0.759].any()
        on = res.degrees[res.time >= 0.759] >= 0.25
        share[s] = {p: round(float(on[:, i].mean()), 2) for i, p in enumerate(res.place_names) if on[:, i].any()}
    assert share == {"abrupt_rotor": {"param1": 0.36, "param2": 0.17, "param3": 1.0, "param4": 1.0},
                     "incipient_rotor": {"param2": 0.17, "param3": 1.0, "param4": 0.8, "act4": 0.12},
                     "abrupt_rotor_stuck": {"param3": 1.0, "param4": 0.79, "stuck1": 1.0}}


def test_incipient_20_percent_parameter_5_fault_is_not_isolated(runs):
    # as the thesis found (Figure 6.12); param5, the horizontal tail, is no place of the 12
    assert "param5" not in runs["incipient_rotor"][2].place_names


def test_residuals_of_the_simulated_run_show_actuator_faults(tmp_path):
    # fdd simulate records the command under the input's name and the input after the fault as
    # applied.<input>; fdd residuals reads the command, so a 30 % loss of the longitudinal cyclic shows
    # (it used to record only the applied input, and these residuals were below 1e-4)
    from fddcli.cli.app import main
    from fddcli.data import read_table

    spec = str(SPECS / "helicopter.yaml")
    assert main(["--quiet", "simulate", spec, "--scenario", "actuator_loss", "-o", str(tmp_path / "a.csv")]) == 0
    sim = read_table(str(tmp_path / "a.csv"))
    assert "applied.lon" in sim.columns and "lon" in sim.columns
    lon, applied = sim.column("lon"), sim.column("applied.lon")
    after = sim.column("time") >= 0.02
    np.testing.assert_allclose(applied[after], 0.7 * lon[after], rtol=1e-12, atol=1e-15)
    assert main(["--quiet", "residuals", spec, str(tmp_path / "a.csv"), "-o", str(tmp_path / "r.csv")]) == 0
    assert np.abs(read_table(str(tmp_path / "r.csv")).data[:, 1:]).max() > 0.1


def test_a_half_stuck_actuator_is_a_percentage_loss(diag):
    # fdd's earlier reading of the "50 % stuck fault", u + 0.5 (u(t0) - u), is within 0.0007 rad of a
    # 50 % loss of act1 and is diagnosed as one
    from fddcli.diagnose.extract import FaultType, training_set
    from fddcli.diagnose.stream import run
    from fddcli.data import Table
    from fddcli.plants import load_plant

    plant = load_plant(SPECS / "helicopter.yaml")
    half = FaultType("half", (("param3", 0.5), ("param4", 0.5), ("stuck1", 0.5)))
    data = training_set(plant, [FaultType("healthy", ()), half], "nominal", 0.02)
    r = data.residuals[1]
    res = run(diag, Table(("time", *(f"r.{m}" for m in plant.measured)),
                          np.column_stack([np.arange(r.shape[0]) * data.dt, r]), "half"), "fdes")
    final = dict(zip(res.place_names, res.degrees[-1]))
    assert "act1" in _isolated(final) and "stuck1" not in _isolated(final)


def test_chunked_run_with_spaced_sub_events_equals_the_single_pass(runs, diag):
    # a super event reaches (20 - 1) x 20 samples back: the stream keeps that much history
    import fddcli.api as fdd

    final, peak, res, path = runs["abrupt_rotor_stuck"]
    for rows in (7, 64):
        s = fdd.diagnose(diag, str(path), False, chunk_rows=rows)
        assert s.to_dict() == res.to_dict() and s.degrees is None
        assert [p.final for p in s.places] == res.degrees[-1].tolist()


def test_spaced_super_events_are_the_products_over_every_spacing_th_sample():
    # eq of 6.3.2.2 with sub-events h samples apart: the same as spacing 1 on the decimated sub-events
    from fddcli.diagnose.cluster import super_event_memberships

    rng = np.random.default_rng(3)
    sub = rng.random((60, 4))
    sub /= sub.sum(axis=1, keepdims=True)
    seq = rng.integers(0, 4, (9, 3))
    h = 5
    full = super_event_memberships(sub, seq, 0.0, spacing=h)
    assert np.all(full[:(3 - 1) * h] == 0)
    for t in range((3 - 1) * h, 60):
        idx = np.arange(t - (3 - 1) * h, t + 1, h)
        assert np.allclose(full[t], super_event_memberships(sub[idx], seq, 0.0)[-1])


def test_training_types_with_fixed_sizes_and_ramps():
    # the 117 types of docs/diagnose.md: stuck faults are stuck or not (size 1), actuators only medium
    from fddcli.diagnose.extract import parse_scenarios
    from fddcli.plants import load_plant

    plant = load_plant(SPECS / "helicopter.yaml")
    faults = ["param1", "param2", "param3", "param4", "act1=0.5", "act2=0.5", "act3=0.5", "act4=0.5",
              "stuck1=1", "stuck2=1", "stuck3=1", "stuck4=1"]
    types = parse_scenarios(plant, ["single:0.2/0.5", "double:0.5", "param3=0.5+param4=0.5~0.5"], faults)
    assert len(types) == 1 + 16 + 66 + 1
    assert {ft.size("stuck2") for ft in types} == {0.0, 1.0} and {ft.size("act1") for ft in types} == {0.0, 0.5}
    assert types[-1].name == "param3=0.5+param4=0.5~ramp" and types[-1].ramp == 0.5
    assert [ft.ramp for ft in types[:-1]] == [0.0] * 83
    from fddcli.errors import UsageError

    with pytest.raises(UsageError, match="ramp time in seconds after '~'"):
        parse_scenarios(plant, ["param3=0.5~soon"], faults)


def test_shipped_rules_regenerate_deterministically_on_small_settings(tmp_path):
    from fddcli.cli.app import main

    args = ["--quiet", "extract", "kmeans", str(SPECS / "helicopter.yaml"), "-s", "single:0.5,param3=0.5+param4=0.5",
            "--faults", "param3,param4,param5", "--start", "0.02", "-k", "8", "-n", "5", "-r", "2", "--seed", "7",
            "--stride", "10", "--spacing", "20"]
    assert main([*args, "-o", str(tmp_path / "a.yaml")]) == 0
    assert main([*args, "-o", str(tmp_path / "b.yaml")]) == 0
    assert (tmp_path / "a.yaml").read_bytes() == (tmp_path / "b.yaml").read_bytes()
    assert "  spacing: 20\n" in (tmp_path / "a_diagnoser.yaml").read_text()
    # the shipped spec records the settings it was extracted with
    head = (SPECS / "helicopter12_rules.yaml").read_text().splitlines()[:30]
    assert any("centres 101, sequence 20, spacing 20, stride 5, restarts 3, seed 7" in line for line in head)


def test_appendix_a_rules_load_and_follow_the_printed_numbers():
    from fddcli.compile.check import check_fuzzy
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


def test_appendix_a_as_a_cross_check_diagnoser():
    # fed one super event at a time (the thesis prints no generator for its super events): no legible
    # super event concludes a medium param3 fault, so Appendix A cannot give Scenario 1's param3 + param4
    from fddcli.report.reproduce import appendix_a_conclusions

    got = dict(appendix_a_conclusions())
    assert sorted(got) == [8, 11, 12, 13, 14, 15, 16, 17, 18, 19, 25, 26, 27, 28, 29]
    assert all(c.get("param3_percent", 0) < 0.3 for c in got.values())
    assert [k for k, c in got.items() if c.get("param4_percent", 0) > 0.49] == [26, 27, 28]
    assert got[19] == pytest.approx({"act1_percent": 0.5, "act3_percent": 0.5, "act4_percent": 0.5,
                                     "param2_percent": 0.25, "param3_percent": 0.25, "param4_percent": 0.25},
                                    abs=0.01)
