"""CLI contract of fdd identify and fdd invert: JSON documents, CSV outputs, error messages and exit codes."""
from __future__ import annotations

import json

import numpy as np
import pytest

from fddcli.cli.app import main
from fddcli.data import table_text
from fddcli.plants import load_plant
from fddcli.api.model import schema_errors
from fddcli.api.results import SCHEMAS
from fddcli.simulate.run import simulate

TANK = "specs/quadruple_tank.yaml"
PIPE = "specs/gas_pipeline.yaml"


@pytest.fixture(scope="module")
def tank_csv(tmp_path_factory):
    plant = load_plant(TANK)
    names, data = simulate(plant, "leak_tank1", np.arange(0.0, 411.0), seed=5).columns()
    path = tmp_path_factory.mktemp("est") / "tank.csv"
    path.write_text(table_text(names, data))
    return str(path)


@pytest.fixture(scope="module")
def pipe_csv(tmp_path_factory):
    plant = load_plant(PIPE)
    names, data = simulate(plant, "multiple_234").columns()
    path = tmp_path_factory.mktemp("est") / "pipe.csv"
    path.write_text(table_text(names, data))
    return str(path)


def test_identify_json_contract(tank_csv, capsys):
    code = main(["identify", TANK, tank_csv, "--window", "360:410", "--starts", "2", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads(out)
    assert schema_errors(doc, SCHEMAS["identify"]) == []
    assert doc["method"] == "identification" and doc["converged"] is True
    assert [f["rank"] for f in doc["faults"]] == [1, 2, 3, 4]
    top = doc["faults"][0]
    assert top["name"] == "a_leak1" and 27 <= top["percent"] <= 33 and top["unit"] == "cm2"
    assert top["interval"][0] <= top["estimate"] <= top["interval"][1]


def test_identify_segments_csv_and_table(tank_csv, tmp_path, capsys):
    out = tmp_path / "seg.csv"
    code = main(["identify", TANK, tank_csv, "--faults", "a_leak1,a_leak4", "--window", "360:410",
                 "--segments", "2", "--starts", "1", "-o", str(out)])
    cap = capsys.readouterr()
    assert code == 0 and cap.out == ""
    assert "a_leak1" in cap.err and "rank" in cap.err
    lines = out.read_text().splitlines()
    assert lines[0] == "t_start,t_end,a_leak1,a_leak4"
    assert len(lines) == 3 and lines[1].startswith("360,385,")


def test_identify_from_stdin_with_trigger(tank_csv, monkeypatch, capsys):
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(open(tank_csv, "rb").read())))
    code = main(["identify", TANK, "-", "--faults", "a_leak1", "--length", "40", "--starts", "1", "--json"])
    doc = json.loads(capsys.readouterr().out)
    # the default trigger: 5 noise levels of the baseline (the first 20 % of the record), 3 samples running
    trig = doc["trigger"]
    assert code == 0 and 350 < trig["time"] < 362 and trig["threshold"] == 5.0 and trig["persistence"] == 3
    assert trig["baseline"] == [0.0, 82.0] and trig["detected"] == trig["time"] + 2
    assert doc["window"] == [trig["time"], trig["time"] + 40]
    assert doc["uncertainty"]["method"] == "newey-west+input-noise"
    assert doc["faults"][0]["interval_method"] == "newey-west+input-noise"
    assert schema_errors(doc, SCHEMAS["identify"]) == []


def test_invert_json_contract(pipe_csv, capsys):
    code = main(["invert", PIPE, pipe_csv, "--measure", "P_*,Q_*,Ps_*,Qs_*,qin_p3", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0
    assert schema_errors(doc, SCHEMAS["invert"]) == []
    assert (doc["unknowns"], doc["equations"], doc["rank"]) == (23, 23, 23)
    assert [f["name"] for f in doc["faults"][:3]] == ["leak3", "leak4", "leak2"]
    assert doc["faults"][0]["estimate"] == pytest.approx(30.0, abs=0.01)


def test_invert_flags_several_roots(tmp_path, capsys):
    plant = load_plant(PIPE)
    path = tmp_path / "iv.csv"
    path.write_text(table_text(*simulate(plant, "multiple_23456").columns()))
    code = main(["invert", PIPE, str(path), "--faults", "leak2,leak3,leak4,leak5,leak6", "--measure",
                 "P_*,Q_*,Ps_*,Qs_*", "--starts", "5", "--seed", "0", "--json"])
    cap = capsys.readouterr()
    assert code == 0
    doc = json.loads(cap.out)
    assert schema_errors(doc, SCHEMAS["invert"]) == []
    assert doc["converged"] is True and doc["unique"] is False and doc["starts"] == 5
    assert doc["suggested_measurement"] == "qin_p3" and doc["rank_leak_free"] == 22
    assert [r["row"] for r in doc["roots"]] == [1, 1] and sum(r["chosen"] for r in doc["roots"]) == 1
    chosen = [r for r in doc["roots"] if r["chosen"]][0]["leaks"]
    assert chosen["leak6"] == pytest.approx(40.0, abs=1e-6)
    assert {f["name"]: f["estimate"] for f in doc["faults"]}["leak6"] == pytest.approx(40.0, abs=1e-6)
    assert cap.err.strip() == ("warning: the measurements fit 2 different leak vectors (row 1); fdd reports the one "
                               "with the smallest leaks (least-norm root) and lists the others under 'roots' in "
                               "--json; measure 'qin_p3' too to make the leaks unique")


def test_invert_warns_of_a_singular_leak_free_point(pipe_csv, capsys):
    code = main(["invert", PIPE, pipe_csv, "--faults", "leak2,leak3,leak4,leak5,leak6", "--measure",
                 "P_*,Q_*,Ps_*,Qs_*", "--starts", "2"])
    cap = capsys.readouterr()
    assert code == 0
    assert cap.err.strip().endswith("warning: at the leak-free point the Jacobian has rank 22 for 23 unknowns: "
                                    "small leaks are not determined and other roots may exist; measure 'qin_p3' "
                                    "too")


def test_invert_starts_must_be_positive(pipe_csv, capsys):
    code, err = _run(["invert", PIPE, pipe_csv, "--starts", "0"], capsys)
    assert code == 2
    assert err == "error: --starts must be at least 1, but found '0'"


def _run(argv, capsys):
    code = main(argv)
    return code, capsys.readouterr().err.strip()


def test_invert_refuses_six_leaks(pipe_csv, capsys):
    code, err = _run(["invert", PIPE, pipe_csv, "--measure", "P_*,Q_*,Ps_*,Qs_*"], capsys)
    assert code == 4
    assert err == (f"{pipe_csv}: error: the inverse model has 24 unknowns but only 23 independent equations "
                   "(23 equations, 6 candidate leaks), so the leaks are not determined; measure 'qin_p3' too, or "
                   "estimate at most 5 leaks with --faults")


def test_missing_column(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,v1,v2,h1\n0,3,3,12\n1,3,3,12\n2,3,3,12\n")
    code, err = _run(["identify", TANK, str(bad), "--window", "0:2"], capsys)
    assert code == 4
    assert err == (f"{bad}:1: error: the measurements need every state ('h2', 'h3', 'h4' missing) or every "
                   "measured output ('y1', 'y2' missing)")


def test_window_outside_the_data(tank_csv, capsys):
    code, err = _run(["identify", TANK, tank_csv, "--window", "300:900"], capsys)
    assert code == 4
    assert err == f"{tank_csv}: error: the window [300, 900] lies outside the data, which covers [0, 410]"


def test_bounds_lower_above_upper(tank_csv, capsys):
    code, err = _run(["identify", TANK, tank_csv, "--window", "360:400", "--bounds", "a_leak1=0.05:0.01"], capsys)
    assert code == 2
    assert err == "error: --bounds for 'a_leak1': lower bound '0.05' is greater than upper bound '0.01'"


def test_unknown_fault(tank_csv, capsys):
    code, err = _run(["identify", TANK, tank_csv, "--window", "360:400", "--faults", "a_leak9"], capsys)
    assert code == 2
    assert err == ("error: unknown fault 'a_leak9' (did you mean 'a_leak4'?); the spec declares 'a_leak1', "
                   "'a_leak2', 'a_leak3', 'a_leak4'")


def test_trigger_within_the_baseline_exits_4(tank_csv, capsys):
    # the example: a threshold of 0.05 noise levels fires on the noise at t = 0
    code, err = _run(["identify", TANK, tank_csv, "--trigger", "0.05"], capsys)
    assert code == 4
    assert err.startswith(f"{tank_csv}: error: the trigger fires within the fault-free baseline [0, 82], at t = 0 "
                          "(residual ")
    assert err.endswith("noise levels, threshold '0.05', 3 samples running): the baseline is not fault-free or "
                        "the threshold is within the noise; give --baseline over a fault-free part, a larger "
                        "--trigger, or --window")
    # a baseline that ends after the fault: the trigger fires inside it
    code, err = _run(["identify", TANK, tank_csv, "--baseline", "0:380"], capsys)
    assert code == 4 and "within the fault-free baseline [0, 380], at t = " in err


def test_length_goes_with_the_trigger(tank_csv, capsys):
    code, err = _run(["identify", TANK, tank_csv, "--window", "360:400", "--length", "10"], capsys)
    assert code == 2 and err == "error: --length goes with the trigger, not with --window"


def test_unconverged_optimiser_exits_5_with_flagged_estimates(tank_csv, capsys):
    code = main(["identify", TANK, tank_csv, "--window", "360:400", "--starts", "2", "--max-nfev", "1", "--json"])
    cap = capsys.readouterr()
    assert code == 5
    doc = json.loads(cap.out)
    assert doc["converged"] is False and all(not s["converged"] for s in doc["starts"])
    # the progress lines (window, then each start) come first
    assert cap.err.splitlines()[0] == "identify: estimating the faults of 'quadruple_tank' over the window [360, 400] from 2 starts"
    last = cap.err.strip().splitlines()[-1]
    assert last.startswith("error: the optimiser did not converge from any of 2 starts (the maximum "
                           "number of function evaluations is exceeded); best cost so far ")
    assert last.endswith("; the estimates printed are unconverged")


def test_invert_adequacy_flags_missing_leaks(pipe_csv, capsys):
    """Table 3.7 II (leaks 2, 3, 4) solved with the right candidates: the residual equations hold (adequate);
    with only leak5, leak6 as candidates (a redundant system) 36 % of the leak-free misfit is left."""
    code = main(["invert", PIPE, pipe_csv, "--measure", "P_*,Q_*,Ps_*,Qs_*,qin_p3", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["adequate"] is True and doc["adequacy"]["cost_ratio"] < 1e-20
    assert schema_errors(doc, SCHEMAS["invert"]) == []
    code = main(["invert", PIPE, pipe_csv, "--measure", "P_*,Q_*,Ps_*,Qs_*,qin_p3", "--faults", "leak5,leak6",
                 "--json"])
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert code == 0 and doc["converged"] is True and doc["adequate"] is False
    assert doc["adequacy"]["cost_ratio"] == pytest.approx(0.36, abs=0.01)
    assert cap.err == ("warning: the fault model does not explain the data: cost of the residual equations / "
                       "their cost without leaks = 0.36 (limit 1e-06); the measurements need leaks elsewhere or "
                       "other faults than the candidates\n")


def test_identify_warns_when_the_model_does_not_explain_the_data(tank_csv, capsys):
    """A constant leak over [300, 410] (the leak starts at 350): inadequate, with the numbers; --fit-onset
    over the same window explains it."""
    code = main(["identify", TANK, tank_csv, "--faults", "a_leak1", "--window", "300:410", "--starts", "1",
                 "--json"])
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert code == 0 and doc["converged"] is True and doc["adequate"] is False
    warning = [ln for ln in cap.err.splitlines() if not ln.startswith(("identify: estimating", "  start "))]
    assert warning[0].startswith("warning: the fault model does not explain the data: residual mean square / "
                                 "baseline noise variance = ")
    assert "Ljung–Box Q = " in cap.err
    code = main(["identify", TANK, tank_csv, "--faults", "a_leak1", "--window", "300:410", "--starts", "1",
                 "--fit-onset", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["adequate"] is True
    assert 345 <= doc["onset"]["time"] <= 355 and doc["onset"]["interval"][0] <= doc["onset"]["time"]
    assert 27 <= doc["faults"][0]["percent"] <= 33
