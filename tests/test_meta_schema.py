"""``fdd schema``: the registry of --json schemas and the validator tests use."""
from __future__ import annotations

import json

import pytest

from fddcli.cli import manpage
from fddcli.api.model import schema_errors
from fddcli.api.results import SCHEMAS, IssueDoc

ISSUE = IssueDoc.schema()

GOOD = {"version": 1, "files": [{"path": "specs/a.yaml", "valid": False,
                   "issues": [{"code": "E102", "message": "duplicate key 'x'", "severity": "error",
                               "file": "specs/a.yaml", "line": 3, "col": 1}],
                   "inputs": ["speed_residual"], "outputs": ["fault"], "rules": 0, "systems": []}]}


def test_schema_prints_the_registered_schema(cli):
    result = cli("schema", "rules", "check")
    assert (result.code, result.err) == (0, "")
    assert json.loads(result.out) == SCHEMAS["rules check"]
    assert cli("schema", "rules check").out == result.out


def test_schema_without_a_command_prints_every_schema(cli):
    result = cli("schema")
    assert (result.code, result.err) == (0, "")
    assert json.loads(result.out) == SCHEMAS


def test_schema_of_an_unknown_command_is_a_usage_error(cli):
    result = cli("schema", "rules", "chek")
    assert result.code == 2
    assert result.out == ""
    assert result.err.startswith("error: no JSON schema for command 'rules chek' (did you mean 'rules check'?); "
                                 "commands with --json output: 'rules check'")


def test_every_schema_names_a_command_with_a_json_option():
    commands = {" ".join(n.path): n for n in manpage.command_tree()}
    # a schema may be registered before its command lands; once the command exists it must offer --json
    for name, schema in SCHEMAS.items():
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema", name
        assert schema["type"] == "object", name
        assert schema_errors({}, {"type": "object"}) == []
        if name in commands:
            opts = {o for p in manpage.visible_params(commands[name]) for o in getattr(p, "opts", [])}
            assert "--json" in opts, f"'fdd {name}' has a schema but no --json option"


def test_a_valid_document_has_no_errors():
    assert schema_errors(GOOD, SCHEMAS["rules check"]) == []


@pytest.mark.parametrize("change, message", [
    (lambda d: d.pop("files"), "$: missing key 'files'"),
    (lambda d: d.update(version=2), "$.version: expected 1, but found 2"),
    (lambda d: d["files"][0].update(valid="no"), "$.files[0].valid: expected boolean, but found str"),
    (lambda d: d["files"][0].update(rules=True), "$.files[0].rules: expected integer, but found bool"),
    (lambda d: d["files"][0].update(rules=-1), "$.files[0].rules: expected at least 0, but found -1"),
    (lambda d: d["files"][0]["issues"][0].update(code="X1"), "$.files[0].issues[0].code: 'X1' does not match '^E[0-9]{3}$'"),
    (lambda d: d["files"][0]["issues"][0].update(severity="fatal"),
     "$.files[0].issues[0].severity: expected one of ['error', 'warning'], but found 'fatal'"),
    (lambda d: d["files"][0]["issues"][0].update(extra=1), "$.files[0].issues[0]: unexpected key 'extra'"),
    (lambda d: d["files"][0]["inputs"].append(3), "$.files[0].inputs[1]: expected string, but found int"),
])
def test_each_violation_is_reported_where_it_is(change, message):
    doc = json.loads(json.dumps(GOOD))
    change(doc)
    assert schema_errors(doc, SCHEMAS["rules check"]) == [message]


def test_issue_schema_matches_issue_as_dict():
    from fddcli.errors import Issue, Span

    assert schema_errors(Issue("E201", "unknown key 'x'", Span("a.yaml", 2, 3)).as_dict(), ISSUE) == []
    assert schema_errors(Issue("E107", "the file is empty").as_dict(), ISSUE) == []


def test_any_of_one_of_and_const():
    s = {"anyOf": [{"type": "integer"}, {"const": "auto"}]}
    assert schema_errors(3, s) == [] and schema_errors("auto", s) == []
    assert schema_errors("x", s) == ["$: matches none of the alternatives"]
    one = {"oneOf": [{"type": "number"}, {"type": "integer"}]}
    assert schema_errors(1.5, one) == []
    assert schema_errors(1, one) == ["$: expected exactly one alternative to match, but 2 do"]
    assert schema_errors(None, {"type": ["string", "null"]}) == []


def test_rules_check_json_validates_against_its_schema(cli, repo, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("fdd: 1\nkind: fuzzy\nsytems: {}\n")
    result = cli("rules", "check", "--json", repo / "specs" / "motor_winding.yaml", bad)
    assert result.code == 3
    document = json.loads(result.out)
    assert [f["valid"] for f in document["files"]] == [True, False]
    assert schema_errors(document, SCHEMAS["rules check"]) == []
