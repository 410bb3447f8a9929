"""``fdd rules check|show|convert``: exit codes, stdout/stderr separation, no output on error."""
from __future__ import annotations

import json

from test_rules_files import TIPPER_FIS

from fddcli.compile.check import check_fuzzy, load_fuzzy

TWO = """\
fdd: 1
kind: fuzzy
systems:
  first:
    inputs:
      - name: a
        range: [0, 1]
        terms: [{name: lo, mf: trimf, params: [0, 0, 1]}, {name: hi, mf: trimf, params: [0, 1, 1]}]
    outputs:
      - name: b
        range: [0, 1]
        terms: [{name: lo, mf: trimf, params: [0, 0, 1]}, {name: hi, mf: trimf, params: [0, 1, 1]}]
    rules:
      - "1, 2 (1) : 1"
      - if a is very hi then b is lo
  second:
    inputs:
      - name: a
        range: [0, 1]
        terms: [{name: lo, mf: trimf, params: [0, 0, 1]}]
    outputs:
      - name: c
        range: [0, 1]
        terms: [{name: lo, mf: trimf, params: [0, 0, 1]}]
    rules:
      - "1, 1 (1) : 1"
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_check_valid_files(cli, tmp_path):
    fis = write(tmp_path, "tipper.fis", TIPPER_FIS)
    res = cli("rules", "check", fis, write(tmp_path, "two.yaml", TWO))
    assert res.code == 0 and res.out == ""
    # off a terminal the table is plain text: a title, a header, one line per file
    lines = res.err.splitlines()
    assert lines[0] == "fdd rules check" and lines[1].split() == ["file", "valid", "systems", "inputs", "outputs",
                                                                   "rules", "issues"]
    assert [ln.split()[1:] for ln in lines[2:]] == [["yes", "1", "2", "1", "3", "0"], ["yes", "2", "1", "2", "3", "0"]]


def test_check_json_reports_every_file_and_exits_3(cli, tmp_path):
    good = write(tmp_path, "two.yaml", TWO)
    bad = write(tmp_path, "bad.yaml", TWO.replace('"1, 1 (1) : 1"', '"2, 1 (1) : 1"'))
    res = cli("rules", "check", "--json", good, bad, tmp_path / "missing.yaml")
    assert res.code == 3
    doc = json.loads(res.out)
    files = doc["files"]
    assert [f["valid"] for f in files] == [True, False, False]
    assert files[0]["inputs"] == ["a"] and files[0]["outputs"] == ["b", "c"] and files[0]["rules"] == 3
    assert files[0]["systems"][0] == {"name": "first", "inputs": ["a"], "outputs": ["b"], "rules": 2}
    assert files[1]["issues"] == [{
        "code": "E403", "message": "variable 'a': expected an index from 1 to 1 (lo), but found 2",
        "severity": "error", "file": str(bad), "line": 26, "col": 10}]
    assert files[2]["issues"][0]["code"] == "E100"
    assert f"{bad}:26:10: error[E403]: variable 'a': expected an index from 1 to 1 (lo), but found 2\n" in res.err
    assert f"error[E100]: no such file '{tmp_path / 'missing.yaml'}'" in res.err


def test_check_quiet_prints_only_errors(cli, tmp_path):
    bad = write(tmp_path, "bad.yaml", TWO.replace("- if a is very hi", "- if a is very hgih"))
    res = cli("--quiet", "rules", "check", bad)
    assert res.code == 3 and res.out == ""
    assert res.err == f"{bad}:15:12: error[E402]: unknown term 'hgih' for variable 'a' (did you mean 'hi'?)\n"


def test_show_prints_readable_rules_on_stdout(cli, tmp_path):
    res = cli("rules", "show", write(tmp_path, "tipper.fis", TIPPER_FIS))
    assert res.code == 0
    assert res.out == ("if service is poor or food is rancid then tip is cheap\n"
                       "if service is good then tip is average\n"
                       "if service is excellent or food is delicious then tip is generous\n")
    assert res.err == ""  # the rules are the output: nothing on stderr


def test_show_draws_a_table_on_stdout_on_a_terminal(cli, tmp_path, monkeypatch):
    import sys

    monkeypatch.setattr(sys.stdout, "isatty", lambda: True, raising=False)
    monkeypatch.setenv("COLUMNS", "80")
    res = cli("rules", "show", write(tmp_path, "tipper.fis", TIPPER_FIS))
    assert res.code == 0 and res.err == ""
    import re

    lines = re.sub(r"\x1b\[[0-9;]*m", "", res.out).splitlines()
    assert "tip is generous" in res.out and any("weight" in line for line in lines[:4])
    assert max(len(line) for line in lines) <= 80


def test_show_needs_kind_when_there_are_several_systems(cli, tmp_path):
    spec = write(tmp_path, "two.yaml", TWO)
    res = cli("rules", "show", spec)
    assert res.code == 2 and res.out == ""
    assert res.err == f"error: '{spec}' holds several rule sets ('first', 'second'); choose one with --system\n"
    res = cli("rules", "show", spec, "--system", "secnd")
    assert res.code == 2
    assert res.err == (f"error: no rule set 'secnd' in '{spec}' (did you mean 'second'?); expected one of "
                       "'first', 'second'\n")
    assert cli("rules", "show", spec, "--system", "second").out == "if a is lo then c is lo\n"


def test_convert_fis_to_yaml_and_back(cli, tmp_path):
    fis = write(tmp_path, "tipper.fis", TIPPER_FIS)
    out = tmp_path / "tipper.yaml"
    res = cli("rules", "convert", fis, "--to", "yaml", "-o", out)
    assert res.code == 0 and res.out == ""
    assert '      - "1 1, 1 (1) : 2"' in out.read_text()
    assert check_fuzzy(load_fuzzy(str(out)))["tipper"].rules == check_fuzzy(load_fuzzy(str(fis)))["tipper"].rules
    res = cli("rules", "convert", out, "--to", "fis")
    assert res.code == 0 and res.out == TIPPER_FIS


def test_convert_to_rule_lines_and_fll(cli, tmp_path):
    fis = write(tmp_path, "tipper.fis", TIPPER_FIS)
    assert cli("rules", "convert", fis, "--to", "native").out == "1 1, 1 (1) : 2\n2 0, 2 (1) : 1\n3 2, 3 (1) : 2\n"
    assert cli("rules", "convert", fis, "--to", "readable").out.startswith("if service is poor or food")
    fll = cli("rules", "convert", fis, "--to", "fll").out
    assert fll.startswith("Engine: tipper\n") and "  rule: if service is good then tip is average\n" in fll
    fll_file = write(tmp_path, "tipper.fll", fll)
    assert cli("rules", "convert", fll_file, "--to", "readable").out.splitlines()[0] == (
        "if service is poor or food is rancid then tip is cheap")
    res = cli("rules", "convert", fll_file, "--to", "native")
    assert res.code == 3 and "has fuzzylite semantics, which 'native' cannot hold" in res.err


def test_convert_error_writes_no_output_file(cli, tmp_path):
    spec = write(tmp_path, "two.yaml", TWO)
    out = tmp_path / "out.fis"
    res = cli("rules", "convert", spec, "--system", "first", "--to", "fis", "-o", out)
    assert res.code == 3 and res.out == ""
    assert res.err == (f"{spec}:15:12: error[E312]: this rule uses the hedge 'very', which native notation "
                       "cannot express (it has only NOT, as a negative index); use readable notation\n")
    assert not out.exists() and list(tmp_path.iterdir()) == [spec]
    bad = write(tmp_path, "bad.yaml", TWO.replace('"1, 2 (1) : 1"', '"1 2, 2 (1) : 1"'))
    res = cli("rules", "convert", bad, "--to", "yaml", "-o", out)
    assert res.code == 3 and not out.exists()
    assert res.err == (f"{bad}:14:10: error[E303]: expected 1 input index (one per input variable), "
                       "but found 2\n")


def test_convert_rejects_an_unknown_format(cli, tmp_path):
    res = cli("rules", "convert", write(tmp_path, "two.yaml", TWO), "--to", "xml")
    assert res.code == 2 and res.out == ""
    assert "expected one of yaml, native, appendix_a, readable, fis, fll, but found 'xml'" in res.err


def test_man_page_example_is_a_valid_spec(repo):
    from fddcli.spec.document import load_text

    page = (repo / "man" / "man7" / "fdd-rules.7").read_text()
    block = page[page.index(".nf\nsystems:") + 4:]
    block = block[:block.index(".fi\n")].replace("\\-", "-")
    checked = check_fuzzy(load_text("fdd: 1\nkind: fuzzy\n" + block, "fdd-rules.7"))["fdes"]
    assert [r.number for r in checked.rules] == [None, 2, 3, None]
    assert checked.rules[2].weight == 0.5 and checked.rules[3].notation == "readable"


TWO_BLOCK_FLL = """\
Engine: two_blocks
InputVariable: a
  enabled: true
  range: 0.000 1.000
  term: lo Triangle 0.000 0.000 1.000
  term: hi Triangle 0.000 1.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: lo Triangle 0.000 0.000 1.000
  term: hi Triangle 0.000 1.000 1.000
RuleBlock: first
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is lo then y is lo
RuleBlock: second
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is very hi then y is hi
"""


def test_show_prints_a_fuzzylite_engine_block_after_block(cli, tmp_path):
    """A .fll keeps fuzzylite's semantics: its rules as written, every rule block, on stdout."""
    res = cli("rules", "show", write(tmp_path, "two.fll", TWO_BLOCK_FLL))
    assert res.code == 0
    assert res.out == "if a is lo then y is lo\nif a is very hi then y is hi\n"
    assert "2 rules in 2 block(s), fuzzylite semantics" in res.err
