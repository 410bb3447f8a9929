"""Shell-pipeline ergonomics: a real `simulate | residuals | diagnose` pipeline, and every --json against its schema."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fddcli.cli import manpage
from fddcli.api.model import schema_errors
from fddcli.api.results import SCHEMAS

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"


def _json_commands() -> set[str]:
    out = set()
    for node in manpage.command_tree():
        opts = {o for p in manpage.visible_params(node) for o in getattr(p, "opts", [])}
        if "--json" in opts:
            out.add(" ".join(node.path))
    return out


def test_simulate_residuals_diagnose_as_a_real_pipeline():
    if "residuals" not in {" ".join(n.path) for n in manpage.command_tree()}:
        pytest.skip("fdd residuals is not in this build")
    fdd = [sys.executable, "-m", "fddcli"]
    motor = str(SPECS / "induction_motor.yaml")
    env = {**os.environ, "NO_COLOR": "1"}
    sim = subprocess.Popen([*fdd, "-q", "simulate", motor, "-s", "diag_winding", "--duration", "2.6"],
                           stdout=subprocess.PIPE, env=env)
    res = subprocess.Popen([*fdd, "-q", "residuals", motor, "-"], stdin=sim.stdout, stdout=subprocess.PIPE, env=env)
    sim.stdout.close()
    diag = subprocess.run([*fdd, "-q", "diagnose", "--rules", str(SPECS / "motor_diagnoser.yaml"), "-", "--json"],
                          stdin=res.stdout, capture_output=True, env=env, timeout=300)
    res.stdout.close()
    assert (sim.wait(timeout=300), res.wait(timeout=300)) == (0, 0)
    assert diag.returncode == 1, diag.stderr  # a fault was found
    assert diag.stderr == b""
    doc = json.loads(diag.stdout)
    assert schema_errors(doc, SCHEMAS["diagnose"]) == []
    assert doc["samples"] == 1561  # 2.6 s at 600 Hz, both ends
    assert 2.35 <= doc["detected_at"] < 2.4
    assert "winding" in [f["name"] for f in doc["faults"]]
    assert "bearing" not in [f["name"] for f in doc["faults"]]


def _invocations(tmp: Path) -> dict[str, list]:
    """One real invocation per command with --json (files it needs made in ``tmp``)."""
    normal, leak, mon, states, res, pipe = (tmp / n for n in ("normal.csv", "leak.csv", "mon.yaml", "q.csv", "res.csv",
                                                             "pipe.csv"))
    plant = SPECS / "quadruple_tank.yaml"
    for args in (("simulate", plant, "--duration", "200", "-o", normal),
                 ("simulate", plant, "-s", "leak_tank1", "--duration", "400", "-o", leak),
                 ("pca", "fit", normal, "--columns", "v1,v2,y1,y2", "-o", mon),
                 ("simulate", SPECS / "gas_pipeline.yaml", "-s", "single_pipe5", "-o", pipe)):
        from fddcli.cli.app import main

        assert main(["-q", *map(str, args)]) == 0
    states.write_text("step,G,P\n0,0.9,0.1\n1,0.6,0.3\n")
    res.write_text((REPO / "data" / "motor_residuals.csv").read_text())
    crisp = tmp / "crisp.yaml"
    crisp.write_text("fdd: 1\nkind: des\nname: d\nplaces: [n, f]\n"
                     "events: [{name: a}, {name: flt, observable: false, fault: true}]\n"
                     "transitions:\n  - {from: n, to: n, event: a}\n  - {from: n, to: f, event: flt}\n"
                     "  - {from: f, to: f, event: a}\n")
    return {
        "rules check": ["rules", "check", SPECS / "motor_winding.yaml"],
        "detect": ["detect", "-m", mon, leak, "--exit-zero"],
        "pca show": ["pca", "show", mon],
        "diagnose": ["diagnose", "--rules", SPECS / "motor_winding.yaml", res, "--exit-zero"],
        "eval": ["eval", "--rules", SPECS / "motor_winding.yaml", "--system", "fdes", res],
        "des abstract": ["des", "abstract", SPECS / "two_tank_des.yaml"],
        "observability": ["observability", states],
        "diagnosability": ["diagnosability", crisp],
        "plant check": ["plant", "check", plant],
        "identify": ["identify", plant, leak, "--window", "350:400", "--starts", "1", "--faults", "a_leak1,a_leak2"],
        "invert": ["invert", SPECS / "gas_pipeline.yaml", pipe],
        "extract kmeans": ["extract", "kmeans", SPECS / "two_tank.yaml", "-s", "single:0.5", "-k", "2", "-r", "1",
                           "-n", "5", "-o", tmp / "km.yaml"],
        "extract ga": ["extract", "ga", SPECS / "two_tank.yaml", "-s", "single:0.5", "-k", "2", "-r", "1", "-n", "5",
                       "--generations", "2", "-o", tmp / "ga.yaml"],
        "reproduce": ["reproduce", "--quick", "-o", tmp / "repro", "--only", "examples-4"],
        "structure show": ["structure", "show", SPECS / "three_tank.yaml"],
        "structure isolability": ["structure", "isolability", SPECS / "three_tank.yaml"],
        "structure mso": ["structure", "mso", SPECS / "three_tank.yaml", "--select"],
        "structure sensors": ["structure", "sensors", plant, "--goal", "isolability"],
        "structure resgen": ["structure", "resgen", SPECS / "three_tank.yaml"],
        "residuals": ["residuals", plant, leak, "--method", "structural"],
        "rules tune": ["rules", "tune", "--init", "grid:2", REPO / "data" / "mackey_glass_train.csv", "--target", "y",
                       "--method", "lse", "--tune", "consequents", "-o", tmp / "mg.fis"],
        "diagnoser tune": ["diagnoser", "tune", SPECS / "two_tank.yaml", "-s", "single:0.5", "-k", "2", "-n", "5",
                           "--select", "1", "--held-out", "1", "-r", "1", "-o", tmp / "tuned.yaml"],
    }


def test_every_json_output_validates_against_its_schema(cli, tmp_path):
    commands = _json_commands()
    assert commands <= set(SCHEMAS), f"--json commands without a result model in fddcli/api/results.py: " \
                                     f"{sorted(commands - set(SCHEMAS))}"
    calls = _invocations(tmp_path)
    assert commands <= set(calls), f"add an invocation for {sorted(commands - set(calls))}"
    for name in sorted(commands):
        result = cli(*calls[name], "--json")
        assert result.code in (0, 1), (name, result.err)
        doc = json.loads(result.out)
        assert schema_errors(doc, SCHEMAS[name]) == [], name
    extra = cli("observability", "--model", SPECS / "examples" / "actuator_fdes.yaml", "--samples", "20", "--json")
    assert schema_errors(json.loads(extra.out), SCHEMAS["observability"]) == []
    structural = tmp_path / "structural.csv"  # diagnose by consistency: the other document of 'diagnose'
    assert cli(*calls["residuals"], "-o", structural).code == 0
    extra = cli("diagnose", structural, "--json")
    assert extra.code == 1 and schema_errors(json.loads(extra.out), SCHEMAS["diagnose"]) == []


def test_version_lists_dependencies(cli):
    result = cli("--version")
    lines = result.out.splitlines()
    assert result.code == 0 and lines[0] == "fdd 0.1.0"
    assert {line.split()[0] for line in lines[1:]} >= {"numpy", "scipy", "numba", "pydantic", "typer", "rich"}
