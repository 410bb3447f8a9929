"""The library API (fddcli.api): the same JSON as the commands, docs/api.md's examples, shipped specs by name."""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fddcli.api as fdd
from fddcli.api.model import schema_errors
from fddcli.api.results import MODELS, SCHEMAS
from fddcli.cli.output import json_text

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"


def test_the_examples_of_docs_api_md_run(monkeypatch):
    monkeypatch.chdir(REPO)
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "docs" / "api.md").read_text(), re.S)
    assert len(blocks) >= 5
    namespace: dict = {}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/api.md, python block {i + 1}", "exec"), namespace)


def _crisp(tmp: Path) -> Path:
    crisp = tmp / "crisp.yaml"
    crisp.write_text("fdd: 1\nkind: des\nname: d\nplaces: [n, f]\n"
                     "events: [{name: a}, {name: flt, observable: false, fault: true}]\n"
                     "transitions:\n  - {from: n, to: n, event: a}\n  - {from: n, to: f, event: flt}\n"
                     "  - {from: f, to: f, event: a}\n")
    return crisp


def _cases(tmp: Path):
    """(name, argv of the command, the API call giving the same document)."""
    res = str(REPO / "data" / "motor_residuals.csv")
    winding = str(SPECS / "motor_winding.yaml")
    states = tmp / "q.csv"
    states.write_text("step,G,P\n0,0.9,0.1\n1,0.6,0.3\n2,0,0\n")
    pipe = tmp / "pipe.csv"
    pipe.write_text(fdd.simulate(str(SPECS / "gas_pipeline.yaml"), "single_pipe5").to_csv())
    normal = tmp / "normal.csv"
    normal.write_text(fdd.simulate(str(SPECS / "quadruple_tank.yaml"), duration=100).to_csv())
    mon = tmp / "mon.yaml"
    from fddcli.detect.pca import monitor_yaml

    mon.write_text(monitor_yaml(fdd.fit_monitor(str(normal), columns=["v1", "v2", "y1", "y2"])))
    crisp = str(_crisp(tmp))
    actuator = str(SPECS / "examples" / "actuator_fdes.yaml")
    places = str(SPECS / "examples" / "motor_places.yaml")
    return [
        ("rules check", ["rules", "check", winding], lambda: fdd.check_rules([winding])),
        ("eval", ["eval", "--rules", winding, "--system", "fdes", res], lambda: fdd.evaluate(winding, res, system="fdes")),
        ("diagnose", ["diagnose", "--rules", winding, res, "--exit-zero"], lambda: fdd.diagnose(winding, res)),
        ("observability", ["observability", str(states), "--empty", "nan"],
         lambda: fdd.observability(str(states), empty="nan")),
        ("observability --model", ["observability", "--model", actuator, "--samples", "20"],
         lambda: fdd.alpha_beta(actuator, samples=20)),
        ("diagnosability", ["diagnosability", crisp], lambda: fdd.diagnosability(crisp)),
        ("diagnosability fuzzy", ["diagnosability", places, "--samples", "20"],
         lambda: fdd.diagnosability(places, samples=20)),
        ("des abstract", ["des", "abstract", str(SPECS / "two_tank_des.yaml")],
         lambda: fdd.abstract(str(SPECS / "two_tank_des.yaml"))),
        ("plant check", ["plant", "check", str(SPECS / "two_tank.yaml")],
         lambda: fdd.describe_plant(str(SPECS / "two_tank.yaml"))),
        ("plant check network", ["plant", "check", str(SPECS / "gas_pipeline.yaml")],
         lambda: fdd.describe_plant(str(SPECS / "gas_pipeline.yaml"))),
        ("invert", ["invert", str(SPECS / "gas_pipeline.yaml"), str(pipe)],
         lambda: fdd.invert(str(SPECS / "gas_pipeline.yaml"), str(pipe))),
        ("pca show", ["pca", "show", str(mon)], lambda: fdd.monitor_summary(str(mon))),
        ("detect", ["detect", "-m", str(mon), str(normal), "--exit-zero"], lambda: fdd.monitor(str(mon), str(normal))),
    ]


def test_every_api_result_is_the_json_its_command_prints(cli, tmp_path):
    for name, argv, call in _cases(tmp_path):
        result = cli(*argv, "--json")
        assert result.code in (0, 1), (name, result.err)
        doc = call()
        assert result.out == json_text(doc, None if name in ("detect", "pca show") else 2), name
        command = " ".join(argv[:2]) if " ".join(argv[:2]) in MODELS else argv[0]
        assert schema_errors(json.loads(result.out), SCHEMAS[command]) == [], name


def test_json_has_null_for_nan_and_never_nan(cli, tmp_path):
    states = tmp_path / "q.csv"
    states.write_text("G,P\n0,0\n")
    doc = fdd.observability(str(states), empty="nan")
    assert math.isnan(doc.fo[0]) and doc.min is None
    text = json_text({"x": float("nan"), "y": [float("inf"), 1.5], "z": {"w": -float("inf")}})
    assert json.loads(text) == {"x": None, "y": [None, 1.5], "z": {"w": None}}


def test_a_result_is_frozen_and_its_schema_lists_its_document_keys(tmp_path):
    d = fdd.diagnose(str(SPECS / "motor_winding.yaml"), str(REPO / "data" / "motor_residuals.csv"))
    with pytest.raises(AttributeError):
        d.samples = 3
    schema = SCHEMAS["diagnose"]["oneOf"][0]  # a diagnoser's document (the other: diagnosis by consistency)
    assert list(d.to_dict()) == schema["required"] == list(schema["properties"])
    assert schema["properties"]["kind"] == {"enum": ["fdes", "fdeds"]}
    assert schema["properties"]["detected_at"]["type"] == ["number", "null"]
    assert [f.name for f in d.faults] == ["winding"] and d.degrees.shape == (50, 2)


def test_a_network_plant_report_leaves_out_the_ode_keys():
    net = fdd.describe_plant(str(SPECS / "gas_pipeline.yaml")).to_dict()
    model = net["fault_model"]
    assert "equilibrium" not in net and len(net["pipes"]) == 6  # section 3.6: 5 nodes, 6 pipes
    assert model["equations"] == model["nodes"] + model["pipes"]
    ode = fdd.describe_plant(str(SPECS / "two_tank.yaml")).to_dict()
    assert "pipes" not in ode and ode["order"] == 2
    assert schema_errors(net, SCHEMAS["plant check"]) == schema_errors(ode, SCHEMAS["plant check"]) == []


def test_load_rules_evaluates_like_the_reference_interpreter():
    from fddcli.compile.check import check_fuzzy, load_fuzzy
    from fddcli.compile.reference import infer

    rules = fdd.load_rules("motor_winding", "fdes")
    X = np.array([[0.0, 0.0, 1.0, 0.0], [-0.5, 0.5, 1.0, 0.0], [0.3, -0.2, 0.4, 0.6]])
    checked = check_fuzzy(load_fuzzy(str(SPECS / "motor_winding.yaml")))["fdes"]
    expected = [infer(checked.system, checked.rules, row)[0] for row in X]
    assert np.allclose(rules.evaluate(X), expected)


def test_a_shipped_spec_is_named_by_its_name_and_a_path_wins(cli, tmp_path, monkeypatch):
    from fddcli.resources import shipped_specs, spec_path

    assert {"quadruple_tank", "motor_winding", "examples/actuator_fdes"} <= set(shipped_specs())
    assert spec_path("quadruple_tank") == str(SPECS / "quadruple_tank.yaml")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "quadruple_tank").write_text("fdd: 1\nkind: plant\n")
    assert spec_path("quadruple_tank") == "quadruple_tank"  # a file of that name wins
    assert spec_path("no_such_spec") == "no_such_spec"  # and the loader reports it as before
    by_name = cli("simulate", "two_tank", "--list")
    assert by_name.code == 0 and by_name.out == cli("simulate", SPECS / "two_tank.yaml", "--list").out


def test_import_fddcli_loads_neither_the_api_nor_numpy_and_reexports_lazily():
    code = ("import sys, fddcli; assert 'fddcli.api' not in sys.modules and 'numpy' not in sys.modules; "
            "print(fddcli.load_rules.__module__, 'simulate' in fddcli.API)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert (run.returncode, run.stdout) == (0, "fddcli.api.rules False\n"), run.stderr
