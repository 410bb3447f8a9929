"""fdd in CI: `fdd check` of every file kind, github/junit/sarif reports, the diagnosis gate (issue 19)."""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import pytest
import yaml

from fddcli.errors import Issue, Span
from fddcli.report.ci import Annotation, github, junit, sarif

REPO = Path(__file__).resolve().parents[1]

BAD_SPEC = """fdd: 1
kind: fuzzy
systems:
  s:
    inputs:
      - {name: x, range: [0, 1], terms: [{name: lo, mf: trimf, params: [0, 0, 1]}]}
    outputs:
      - {name: y, range: [0, 1], terms: [{name: lo, mf: trimf, params: [0, 0, 1]}]}
    rules: ["if x is hgih then y is lo"]
"""

#: the required structure of a SARIF 2.1.0 log as far as fdd writes it (from the OASIS standard's
#: required properties: sarifLog.version/runs, run.tool.driver.name, result.message.text,
#: physicalLocation.artifactLocation, region.startLine >= 1, level among the four levels)
SARIF_REQUIRED = {
    "type": "object",
    "required": ["version", "runs"],
    "properties": {
        "version": {"const": "2.1.0"},
        "$schema": {"type": "string", "format": "uri"},
        "runs": {"type": "array", "minItems": 1, "items": {
            "type": "object", "required": ["tool"],
            "properties": {
                "tool": {"type": "object", "required": ["driver"], "properties": {"driver": {
                    "type": "object", "required": ["name"],
                    "properties": {"name": {"type": "string"}, "version": {"type": "string"},
                                   "rules": {"type": "array", "items": {
                                       "type": "object", "required": ["id"],
                                       "properties": {"id": {"type": "string"},
                                                      "shortDescription": {"$ref": "#/$defs/message"},
                                                      "help": {"$ref": "#/$defs/message"}}}}}}}},
                "results": {"type": "array", "items": {
                    "type": "object", "required": ["message"],
                    "properties": {
                        "ruleId": {"type": "string"}, "ruleIndex": {"type": "integer", "minimum": 0},
                        "level": {"enum": ["none", "note", "warning", "error"]},
                        "message": {"$ref": "#/$defs/message"},
                        "locations": {"type": "array", "items": {"type": "object", "properties": {
                            "physicalLocation": {"type": "object", "required": ["artifactLocation"], "properties": {
                                "artifactLocation": {"type": "object", "required": ["uri"],
                                                     "properties": {"uri": {"type": "string"}}},
                                "region": {"type": "object", "properties": {
                                    "startLine": {"type": "integer", "minimum": 1},
                                    "startColumn": {"type": "integer", "minimum": 1}}}}}}}}}}}}}},
    },
    "$defs": {"message": {"type": "object", "required": ["text"], "properties": {"text": {"type": "string"}}}},
}


@pytest.fixture
def bad(tmp_path) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_SPEC)
    return path


def _error_line(cli, path) -> str:
    return cli("rules", "check", path).err.splitlines()[0]


def test_check_accepts_every_shipped_spec_by_its_content(cli):
    specs = sorted(str(p.relative_to(REPO)) for p in (REPO / "specs").rglob("*.yaml"))
    result = cli("check", *[REPO / s for s in specs])
    assert result.code == 0, result.err
    lines = result.out.splitlines()
    assert len(lines) == len(specs)
    kinds = {line.split(": ok (")[1].split(")")[0] for line in lines}
    assert {"fuzzy", "plant", "des", "fdes", "fdeds", "diagnoser", "monitor"} <= kinds


def test_check_recognises_fis_fll_gen_and_fsm_by_content(cli, tmp_path):
    fis = tmp_path / "winding.fis"
    assert cli("rules", "convert", REPO / "specs/motor_winding.yaml", "--to", "fis", "--kind", "fdes",
               "-o", fis).code == 0
    fll = tmp_path / "winding.fll"
    assert cli("rules", "convert", REPO / "specs/motor_winding.yaml", "--to", "fll", "--kind", "fdes",
               "-o", fll).code == 0
    from fddcli.des.formats import to_fsm, to_gen
    from fddcli.des.model import load_model

    auto = load_model(str(REPO / "specs/two_tank_des.yaml"))
    gen, fsm = tmp_path / "plant.gen", tmp_path / "plant.fsm"
    gen.write_text(to_gen(auto))
    fsm.write_text(to_fsm(auto))
    # the same content without its extension is recognised from the first line
    (tmp_path / "winding_rules").write_text(fis.read_text())
    result = cli("check", fis, fll, gen, tmp_path / "winding_rules", fsm)
    assert result.code == 0, result.err
    kinds = [line.split(": ok (")[1].split(")")[0] for line in result.out.splitlines()]
    assert kinds == ["fis", "fll", "gen", "fis", "fsm"]
    assert result.out.splitlines()[2].endswith(": 9 states, 4 events")


def test_check_text_reports_issues_on_stderr_and_a_line_per_file(cli, bad):
    result = cli("check", bad, REPO / "specs/motor_winding.yaml")
    assert result.code == 3
    assert result.err.splitlines() == [_error_line(cli, bad)]
    assert result.err.startswith(f"{bad}:9:17: error[E402]: unknown term 'hgih' for variable 'x'")
    assert result.out.splitlines() == [
        f"{bad}: 1 error (fuzzy)",
        f"{REPO / 'specs/motor_winding.yaml'}: ok (fuzzy): fdes: 4 inputs, 2 outputs, 54 rules; "
        "fdeds: 4 inputs, 2 outputs, 54 rules"]


def test_a_broken_gen_file_exits_4_with_its_position(cli, tmp_path):
    gen = tmp_path / "broken.gen"
    gen.write_text("<Generator>\n\"g\"\n<Alphabet> a </Alphabet>\n<States> s </States>\n</Generator>\n")
    result = cli("check", gen, "--output-format", "github")
    assert result.code == 4
    line = result.out.strip()
    assert line.startswith(f"::error file={gen},line=") and ",title=E900::" in line


def test_github_lines_match_the_documented_format_exactly(cli, bad):
    result = cli("check", bad, "--output-format", "github")
    assert result.code == 3
    assert result.err == ""
    msg = _error_line(cli, bad).split("error[E402]: ", 1)[1]
    assert result.out == f"::error file={bad},line=9,col=17,title=E402::{msg}\n"
    assert cli("check", REPO / "specs/two_tank.yaml", "--output-format", "github").out == ""


def test_github_escapes_separators_and_newlines():
    ann = Annotation("warning", "E1,2", "50% done\nnext", "a:b,c.yaml", 3, 4)
    assert github([ann]) == "::warning file=a%3Ab%2Cc.yaml,line=3,col=4,title=E1%2C2::50%25 done%0Anext\n"
    assert github([Annotation("error", "fault x", "m", "f.csv")]) == "::error file=f.csv,title=fault x::m\n"


def test_junit_report_parses_with_the_right_counts(cli, bad, tmp_path):
    out = tmp_path / "report.xml"
    result = cli("check", bad, REPO / "specs/two_tank.yaml", REPO / "specs/motor_bearing.yaml",
                 "--output-format", "junit", "-o", out)
    assert result.code == 3 and result.out == ""
    root = ET.parse(out).getroot()
    suite = root.find("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("3", "1", "0")
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == [str(bad), str(REPO / "specs/two_tank.yaml"),
                                              str(REPO / "specs/motor_bearing.yaml")]
    failures = cases[0].findall("failure")
    assert [f.get("type") for f in failures] == ["E402"]
    assert failures[0].text == _error_line(cli, bad)
    assert all(not c.findall("failure") for c in cases[1:])


def test_junit_of_a_clean_file_has_no_failure(cli):
    root = ET.fromstring(cli("check", REPO / "specs/quadruple_tank.yaml", "--output-format", "junit").out)
    assert root.find("testsuite").get("failures") == "0"
    assert len(root.iter("testcase").__next__().findall("failure")) == 0


def test_sarif_log_has_the_required_structure(cli, bad):
    result = cli("check", bad, REPO / "specs/two_tank.yaml", "--output-format", "sarif")
    assert result.code == 3
    log = json.loads(result.out)
    jsonschema.validate(log, SARIF_REQUIRED)
    run = log["runs"][0]
    assert [r["id"] for r in run["tool"]["driver"]["rules"]] == ["E402"]
    assert "names and semantics of fuzzy systems" in run["tool"]["driver"]["rules"][0]["help"]["text"]
    (res,) = run["results"]
    assert res["ruleId"] == "E402" and res["level"] == "error" and res["ruleIndex"] == 0
    assert res["locations"][0]["physicalLocation"] == {"artifactLocation": {"uri": str(bad)},
                                                       "region": {"startLine": 9, "startColumn": 17}}
    clean = json.loads(cli("check", REPO / "specs/two_tank.yaml", "--output-format", "sarif").out)
    jsonschema.validate(clean, SARIF_REQUIRED)
    assert clean["runs"][0]["results"] == []


def test_warnings_are_warnings_in_every_format():
    issue = Issue("E204", "a warning", Span("w.yaml", 2, 3), severity="warning")
    ann = Annotation.from_issue(issue, "w.yaml")
    assert github([ann]).startswith("::warning file=w.yaml,line=2,col=3,title=E204::")
    root = ET.fromstring(junit("s", [("fdd.check", "w.yaml", [ann])]))
    assert root.find("testsuite").get("failures") == "0"
    assert "warning[E204]" in root.find("testsuite/testcase/system-out").text
    log = json.loads(sarif([ann], "0"))
    jsonschema.validate(log, SARIF_REQUIRED)
    assert log["runs"][0]["results"][0]["level"] == "warning"


def test_rules_check_takes_the_same_output_formats(cli, bad, tmp_path):
    gh = cli("rules", "check", bad, "--output-format", "github")
    assert gh.code == 3 and gh.out == cli("check", bad, "--output-format", "github").out
    out = tmp_path / "r.sarif"
    assert cli("rules", "check", REPO / "specs/motor_winding.yaml", "--output-format", "sarif", "-o", out).code == 0
    jsonschema.validate(json.loads(out.read_text()), SARIF_REQUIRED)
    # the default text output is unchanged: issues on stderr, the table after them
    assert cli("rules", "check", bad).err.startswith(_error_line(cli, bad))


def test_check_refuses_a_bad_output_format(cli, bad):
    result = cli("check", bad, "--output-format", "xml")
    assert result.code == 2
    assert "--output-format must be one of 'text', 'json', 'github', 'junit', 'sarif', but found 'xml'" in result.err


# --- the diagnosis gate -------------------------------------------------------------------------

def _diagnose(cli, *args):
    return cli("-q", "diagnose", "--rules", REPO / "specs/motor_winding.yaml", REPO / "data/motor_residuals.csv",
               *args)


def test_gate_default_fails_on_any_isolated_fault(cli):
    # data/motor_residuals.csv isolates 'winding' (degree 0.736 from t = 2.5)
    assert _diagnose(cli, "--json").code == 1
    assert _diagnose(cli, "--json", "--fail-on", "none").code == 0
    assert _diagnose(cli, "--json", "--fail-on", "zero_winding").code == 0
    assert _diagnose(cli, "--json", "--fail-on", "winding,zero_winding").code == 1
    assert _diagnose(cli, "--json", "--max-degree", "0.8").code == 0
    assert _diagnose(cli, "--json", "--max-degree", "0.7").code == 1


def test_gate_names_an_unknown_fault_with_a_suggestion(cli):
    result = _diagnose(cli, "--fail-on", "windng")
    assert result.code == 2
    assert result.err == ("error: --fail-on names no fault place 'windng' (did you mean 'winding'?); expected "
                          "'any', 'none' or one of 'winding', 'zero_winding'\n")
    assert _diagnose(cli, "--max-degree", "1.5").code == 2


def test_gate_github_annotations_one_per_fault(cli):
    result = _diagnose(cli, "--output-format", "github")
    assert result.code == 1
    data = REPO / "data/motor_residuals.csv"
    assert result.out == (f"::error file={data},title=fault winding::fault 'winding' isolated by diagnoser "
                          "'motor_winding' (fdes): degree 0.736, peak 0.746, first at t = 2.5, rank 1\n")
    let_through = _diagnose(cli, "--output-format", "github", "--fail-on", "none")
    assert let_through.code == 0 and let_through.out.startswith("::warning file=")


def test_gate_junit_one_case_per_fault_place(cli, tmp_path):
    csv = tmp_path / "places.csv"
    result = _diagnose(cli, "--output-format", "junit", "-o", csv)
    assert result.code == 1
    assert csv.read_text().startswith("time,winding,zero_winding")  # the CSV still goes to -o
    suite = ET.fromstring(result.out).find("testsuite")
    cases = {c.get("name"): c for c in suite.findall("testcase")}
    assert suite.get("failures") == "1" and set(cases) <= {"winding", "zero_winding"} and "winding" in cases
    (failure,) = cases["winding"].findall("failure")
    assert failure.get("type") == "fault winding" and "degree 0.736" in failure.get("message")


def test_pre_commit_hook_runs_fdd_check_on_spec_files():
    hooks = yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text())
    (hook,) = [h for h in hooks if h["id"] == "fdd-check"]
    assert hook["entry"] == "fdd check" and hook["language"] == "python"
    import re

    for name in ("specs/a.yaml", "x.fis", "y.fll", "z.gen", "m.fsm"):
        assert re.search(hook["files"], name), name
    assert not re.search(hook["files"], ".github/workflows/ci.yml")


def test_ci_doc_job_uses_only_options_fdd_has(cli):
    # every fdd command line in docs/ci.md names a real command and only options it takes
    import re

    text = (REPO / "docs/ci.md").read_text().replace("\\\n", " ")
    used = re.findall(r"\bfdd (?:-q )?(check|diagnose|rules check)\b([^\n]*)", text)
    assert {c for c, _ in used} == {"check", "diagnose", "rules check"}
    for command, rest in used:
        help_text = cli(*command.split(), "--help").out
        for option in re.findall(r"(?<![\w-])(--[a-z][a-z-]*|-o)\b", rest):
            assert option in help_text, (command, option)
    assert "pip wheel" in text and "pip install dist/fdd-*.whl" in text
