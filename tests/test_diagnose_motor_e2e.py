"""The induction-motor scenarios of section 6.2.5 end to end: fdd simulate | fdd residuals | fdd diagnose.

Residual files are built once per module (three 5-s simulations).  What fdd
reproduces with the thesis' tables and the calibrated nominal values of
specs/motor_diagnoser.yaml (docs/diagnose.md):

* FDES rule form: I isolates bearing, not winding; II winding, not bearing;
  III bearing, winding and motor (the winding bases read the speed residual
  with their own scale, the bearing bases the current residual);
* FDES transition form: II and III as above; I isolates nothing;
* FDEDS: Table 6.3 in full (gated by the healthy places, 6.2.3) plus the
  Appendix B FDEDS bases isolate I bearing, II winding, III both, under
  both readings of the zero-fault place labels.
"""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from fddcli.cli.app import main

SPECS = Path(__file__).resolve().parent.parent / "specs"
SCENARIOS = ("diag_bearing", "diag_winding", "diag_both")


@pytest.fixture(scope="module")
def residuals(tmp_path_factory):
    d = tmp_path_factory.mktemp("motor")
    out = {}
    for s in SCENARIOS:
        sim, res = d / f"{s}.csv", d / f"r_{s}.csv"
        assert main(["simulate", str(SPECS / "induction_motor.yaml"), "--scenario", s, "-o", str(sim)]) == 0
        assert main(["residuals", str(SPECS / "induction_motor.yaml"), str(sim), "-o", str(res)]) == 0
        out[s] = res
    return out


def _diagnose(capsys, path: Path, *args) -> dict:
    capsys.readouterr()
    code = main(["diagnose", "--rules", str(SPECS / "motor_diagnoser.yaml"), str(path), "--json", *args])
    out = json.loads(capsys.readouterr().out)
    assert code == (1 if out["faults"] else 0)
    out["isolated"] = {f["name"] for f in out["faults"]}
    out["peak"] = {p["name"]: p["peak"] for p in out["places"]}
    return out


def test_scenario_1_bearing_raises_bearing_not_winding(residuals, capsys):
    out = _diagnose(capsys, residuals["diag_bearing"], "--form", "rules")
    assert out["detected_at"] > 2.4  # the incipient fault starts at 2.4 s
    assert "bearing" in out["isolated"] and "winding" not in out["isolated"]
    assert out["peak"]["bearing"] > out["peak"]["winding"]
    assert out["faults"][0]["first_time"] > 2.4


def test_scenario_2_winding_raises_winding_not_bearing(residuals, capsys):
    out = _diagnose(capsys, residuals["diag_winding"], "--form", "transitions")
    assert 2.35 <= out["detected_at"] < 2.4
    assert "winding" in out["isolated"] and "bearing" not in out["isolated"]
    assert out["peak"]["winding"] > out["peak"]["bearing"]


def test_scenario_3_both_raises_bearing_winding_and_motor(residuals, capsys):
    out = _diagnose(capsys, residuals["diag_both"], "--form", "transitions")
    assert {"bearing", "winding", "motor"} <= out["isolated"]
    assert min(out["peak"]["bearing"], out["peak"]["winding"]) >= 0.55  # the place thresholds


def test_healthy_run_before_the_faults_stays_quiet(residuals, capsys, tmp_path):
    # the first 2.3 s of Scenario I are healthy: no detection, exit 0
    lines = residuals["diag_bearing"].read_text().splitlines()
    head = tmp_path / "healthy.csv"
    head.write_text("\n".join(line for line in lines if not line[:1].isdigit() or float(line.split(",")[0]) < 2.3) + "\n")
    out = _diagnose(capsys, head)
    assert out["detected_at"] is None and out["faults"] == []


def test_rule_form_scenario_1_numbers(residuals, capsys):
    # docs/diagnose.md: bearing 0.61 (steady), winding peak 0.47, motor 0.54 (below 0.55)
    out = _diagnose(capsys, residuals["diag_bearing"], "--form", "rules")
    assert out["isolated"] == {"bearing"}
    assert out["peak"]["bearing"] == pytest.approx(0.61, abs=0.01)
    assert out["peak"]["winding"] == pytest.approx(0.47, abs=0.01)
    assert out["peak"]["motor"] < 0.55


def test_rule_form_scenario_2_winding_raises_winding_not_bearing(residuals, capsys):
    # before the per-base scaling the winding place stayed at 0.46 (the speed residual was not 'zero'
    # for the winding base); now winding peaks at 0.79 and ends at 0.58, bearing peaks at the no-rule
    # midpoint 0.5 and ends at 0.34
    out = _diagnose(capsys, residuals["diag_winding"], "--form", "rules")
    assert 2.35 <= out["detected_at"] < 2.4
    assert "winding" in out["isolated"] and "bearing" not in out["isolated"]
    assert out["peak"]["winding"] > out["peak"]["bearing"]
    assert out["peak"]["winding"] == pytest.approx(0.79, abs=0.01)
    assert out["peak"]["bearing"] == pytest.approx(0.50, abs=0.01)
    final = {p["name"]: p["final"] for p in out["places"]}
    assert final["winding"] == pytest.approx(0.58, abs=0.01) and final["bearing"] == pytest.approx(0.34, abs=0.01)


def test_rule_form_scenario_3_both_raises_bearing_winding_and_motor(residuals, capsys):
    # before: only motor (bearing and winding at the no-rule midpoint 0.5); now bearing peaks at 0.92
    # (alternating 0.92 / 0.5, the printed bearing table's flip-flop), winding 0.70, motor 0.80
    out = _diagnose(capsys, residuals["diag_both"], "--form", "rules")
    assert {"bearing", "winding", "motor"} <= out["isolated"]
    assert out["peak"]["bearing"] == pytest.approx(0.92, abs=0.01)
    assert out["peak"]["winding"] == pytest.approx(0.70, abs=0.01)
    assert out["peak"]["motor"] == pytest.approx(0.80, abs=0.01)


# docs/diagnose.md, FDEDS: peaks (bearing, winding, motor) and isolated places, gain 0.45
FDEDS = {
    "printed": {"diag_bearing": ((0.67, 0.20, 0.53), {"bearing"}),
                "diag_winding": ((0.43, 0.88, 0.78), {"winding", "motor"}),
                "diag_both": ((1.0, 1.0, 0.94), {"bearing", "winding", "motor"})},
    "reversed": {"diag_bearing": ((0.78, 0.20, 0.53), {"bearing"}),
                 "diag_winding": ((0.44, 0.85, 0.78), {"winding", "motor"}),
                 "diag_both": ((1.0, 1.0, 0.94), {"bearing", "winding", "motor"})},
}


def _reversed_spec(tmp_path: Path) -> Path:
    """The motor diagnoser with the zero-fault place labels of the FDEDS bases read in reverse."""
    for f in ("motor_winding.yaml", "motor_bearing.yaml"):
        shutil.copy(SPECS / f, tmp_path / f)
    text = (SPECS / "motor_diagnoser.yaml").read_text()
    for system, place in (("motor_winding.yaml, system: fdeds", "zero_winding"),
                          ("motor_bearing.yaml, system: fdeds", "zero_bearing")):
        assert text.count(system + ", inputs") == 1
        text = text.replace(system + ", inputs", f"{system}, reverse_labels: [{place}], inputs")
    out = tmp_path / "motor_diagnoser.yaml"
    out.write_text(text)
    return out


@pytest.mark.parametrize("reading", ["printed", "reversed"])
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_fdeds_isolates_each_scenario(residuals, capsys, tmp_path, reading, scenario):
    spec = SPECS / "motor_diagnoser.yaml" if reading == "printed" else _reversed_spec(tmp_path)
    capsys.readouterr()
    code = main(["diagnose", "--rules", str(spec), str(residuals[scenario]), "--json", "--kind", "fdeds"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1
    peaks, isolated = FDEDS[reading][scenario]
    peak = {p["name"]: p["peak"] for p in out["places"]}
    assert (peak["bearing"], peak["winding"], peak["motor"]) == pytest.approx(peaks, abs=0.01)
    assert {f["name"] for f in out["faults"]} == isolated


@pytest.mark.skipif(shutil.which("fdd") is None, reason="the fdd entry point is not installed")
def test_shell_pipeline(residuals, tmp_path):
    # the documented command line, as a shell pipe (the one subprocess test of this module)
    motor = SPECS / "induction_motor.yaml"
    cmd = (f"fdd simulate {motor} --scenario diag_winding | fdd residuals {motor} - | "
           f"fdd diagnose --rules {SPECS / 'motor_diagnoser.yaml'} --form transitions --json -")
    run = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], capture_output=True, text=True, timeout=120)
    assert run.returncode == 1, run.stderr
    assert "winding" in [f["name"] for f in json.loads(run.stdout)["faults"]]


# --- the rule specs on their own: their 'sources' bind the inputs to what 'fdd residuals' writes ---

def _rules(capsys, spec: str, path: Path, *args) -> tuple[int, dict]:
    capsys.readouterr()
    code = main(["diagnose", "--rules", str(SPECS / spec), str(path), "--json", *args])
    out = json.loads(capsys.readouterr().out)
    return code, {"isolated": [f["name"] for f in out["faults"]],
                  "final": {p["name"]: p["final"] for p in out["places"]}}


def test_winding_rule_spec_on_residuals_isolates_winding_in_scenario_2_only(residuals, capsys):
    # motor_winding.yaml binds speed_residual = |r.speed| / 0.2 and current_residual = |rms(r.ia..r.ic)| / 0.17,
    # winding threshold 0.55: Scenario II ends at 0.58, Scenario I (bearing) at 0.47
    code, out = _rules(capsys, "motor_winding.yaml", residuals["diag_winding"])
    assert code == 1 and out["isolated"] == ["winding"]
    assert out["final"]["winding"] == pytest.approx(0.58, abs=0.01)
    code, out = _rules(capsys, "motor_winding.yaml", residuals["diag_bearing"])
    assert code == 0 and out["isolated"] == []
    assert out["final"]["winding"] == pytest.approx(0.47, abs=0.01)


def test_bearing_rule_spec_on_residuals_isolates_bearing_in_scenario_1_only(residuals, capsys):
    # the same numbers as motor_diagnoser.yaml's rule form (bearing 0.61 in I, 0.34 in II)
    code, out = _rules(capsys, "motor_bearing.yaml", residuals["diag_bearing"])
    assert code == 1 and out["isolated"] == ["bearing"]
    assert out["final"]["bearing"] == pytest.approx(0.61, abs=0.01)
    code, out = _rules(capsys, "motor_bearing.yaml", residuals["diag_winding"])
    assert code == 0 and out["final"]["bearing"] == pytest.approx(0.34, abs=0.01)


def test_bind_overrides_the_spec_binding(residuals, capsys):
    # the FDEDS speed scale (0.95 %) for the FDES winding base: the speed residual is no longer 'zero'
    # for it and the winding place ends at 0.46 (the degree motor_diagnoser.yaml had before its
    # per-base scaling), not 0.58
    code, out = _rules(capsys, "motor_winding.yaml", residuals["diag_winding"], "--bind", "speed_residual=r.speed:0.0095")
    assert out["final"]["winding"] == pytest.approx(0.46, abs=0.01)
    # the same binding as the spec's, spelled on the command line, changes nothing
    code, out = _rules(capsys, "motor_winding.yaml", residuals["diag_winding"],
                       "--bind", "speed_residual=r.speed:0.2", "--bind", "current_residual=r.ia,r.ib,r.ic:0.17")
    assert code == 1 and out["final"]["winding"] == pytest.approx(0.58, abs=0.01)


@pytest.mark.skipif(shutil.which("fdd") is None, reason="the fdd entry point is not installed")
def test_shell_pipeline_rule_spec_alone(tmp_path):
    # the mission's command line, verbatim (a shell pipe): the rule spec alone reports the winding fault
    cmd = ("fdd simulate specs/induction_motor.yaml --scenario diag_winding | fdd residuals specs/induction_motor.yaml - "
           "| fdd diagnose --rules specs/motor_winding.yaml -")
    run = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], capture_output=True, text=True, timeout=120,
                         cwd=SPECS.parent)
    assert run.returncode == 1, run.stderr
    assert run.stdout.splitlines()[0] == "time,winding,zero_winding,alarm.winding"
    rows = [line.split() for line in run.stderr.splitlines() if line.startswith("1 ")]
    assert rows == [["1", "winding", "0.583", "0.819", "2.35167"]]
