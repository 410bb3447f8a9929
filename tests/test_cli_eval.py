"""``fdd eval``: the interface contract, stream separation and every data error (exit 4)."""
from __future__ import annotations

import json

import numpy as np
import pytest

WINDING = "specs/motor_winding.yaml"
HEADER = "speed_residual,current_residual,zero_winding,winding"


@pytest.fixture
def winding(repo):
    return str(repo / WINDING)


def test_eval_writes_inputs_then_outputs_and_matches_the_compiled_program(cli, repo, winding):
    from fddcli.compile.check import check_fuzzy, load_fuzzy
    from fddcli.compile.program import compile_system

    res = cli("eval", "--rules", winding, str(repo / "data/motor_residuals.csv"))
    assert res.code == 0
    lines = res.out.splitlines()
    assert lines[0] == HEADER + ",winding_next,zero_winding_next"
    got = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    program = compile_system(check_fuzzy(load_fuzzy(winding))["fdes"])
    np.testing.assert_allclose(got[:, 4:], program.evaluate(got[:, :4]), rtol=0, atol=1e-15)
    # healthy rows: a low winding-fault degree; the last (big current residual) rows: high
    assert got[0, 4] < 0.3 and got[-1, 4] > 0.7
    assert "winding_next" in res.err and "winding_next" not in res.out.splitlines()[1]


def test_eval_reads_stdin_picks_system_and_prints_json(cli, winding):
    res = cli("eval", "--rules", winding, "--system", "fdeds", "--json", "-",
              stdin=f"{HEADER},extra\n0,0,1,0,7\n0,0.9,1,0,7\n")
    assert res.code == 0
    doc = json.loads(res.out)
    assert doc["kind"] == "fdeds" and doc["samples"] == 2
    assert list(doc["outputs"]) == ["winding_change", "zero_winding_change"]


def test_eval_output_file_is_written_atomically(cli, tmp_path, winding):
    out = tmp_path / "out.csv"
    res = cli("eval", "--rules", winding, "-o", out, "-", stdin=f"{HEADER}\n0,0,1,0\n")
    assert res.code == 0 and res.out == ""
    assert out.read_text().startswith(HEADER + ",winding_next")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv", "out.csv.fdd.json"]
    side = json.loads((tmp_path / "out.csv.fdd.json").read_text())
    assert side["kind"] == "evaluation" and side["system"] == "fdes" and len(side["spec_sha256"]) == 64
    assert oct(out.stat().st_mode & 0o777) != oct(0o600)  # not mkstemp's private mode


def test_no_rule_fired_warns_with_the_count(cli, winding):
    # winding FDES has no rule for a big speed residual: MATLAB's midpoint, and a warning
    res = cli("eval", "--rules", winding, "-", stdin=f"{HEADER}\n1,0,1,0\n0,0,1,0\n")
    assert res.code == 0
    assert "warning: no rule fired for an output in 1 of 2 samples (50.0%); such outputs take the midpoint " \
           "of their range" in res.err
    assert res.out.splitlines()[1].endswith(",0.5,0.5")


@pytest.mark.parametrize("stdin,message", [
    (f"speed_residual,current_residual\n0,0\n",
     "<stdin>:1: error: missing columns 'zero_winding', 'winding'; the file has 'speed_residual', 'current_residual'"),
    (f"{HEADER}\n0,0,1,0\n0,abc,1,0\n", "<stdin>:3:2: error: non-numeric value 'abc' in column 'current_residual'"),
    (f"{HEADER}\n0,nan,1,0\n", "<stdin>:2:2: error: non-finite value 'nan' in column 'current_residual'"),
    (f"{HEADER}\n0,0,1,inf\n", "<stdin>:2:4: error: non-finite value 'inf' in column 'winding'"),
    (f"{HEADER}\n0,0,1\n", "<stdin>:2: error: expected 4 cells as in the header, but found 3"),
    ("", "<stdin>:1: error: the file is empty; expected a header row and data rows"),
    (f"{HEADER}\n", "<stdin>:1: error: the file has a header but no data rows"),
    (b"speed_residual\xff\n0\n", "<stdin>:1: error: the file is not valid UTF-8 text"),
])
def test_bad_data_is_one_line_exit_4_and_nothing_written(cli, tmp_path, winding, stdin, message):
    out = tmp_path / "out.csv"
    res = cli("eval", "--rules", winding, "-o", out, "-", stdin=stdin)
    assert res.code == 4
    assert res.err == message + "\n"
    assert res.out == "" and not out.exists() and list(tmp_path.iterdir()) == []


def test_bad_spec_is_exit_3_with_position(cli, tmp_path):
    spec = tmp_path / "r.yaml"
    spec.write_text("fdd: 1\nkind: fuzzy\nsystems: {}\n")
    res = cli("eval", "--rules", spec, "-", stdin=f"{HEADER}\n0,0,1,0\n")
    assert res.code == 3
    assert res.err == f"{spec}:3:10: error[E203]: 'systems': dictionary should have at least 1 item after " \
                      "validation, not 0, but found a mapping\n"


def test_unknown_system_is_a_usage_error(cli, winding):
    res = cli("eval", "--rules", winding, "--system", "fdez", "-", stdin=f"{HEADER}\n0,0,1,0\n")
    assert res.code == 2
    assert res.err.startswith(f"error: no rule set 'fdez' in '{winding}' (did you mean 'fdes'?)")


def test_kind_is_a_hidden_deprecated_alias_of_system(cli, winding):
    new = cli("eval", "--rules", winding, "--system", "fdeds", "-", stdin=f"{HEADER}\n0,0.9,1,0\n")
    old = cli("-q", "eval", "--rules", winding, "--kind", "fdeds", "-", stdin=f"{HEADER}\n0,0.9,1,0\n")
    assert old.code == 0 and old.out == new.out
    assert old.err == "warning: --kind is deprecated for choosing a rule set; use --system\n"
    res = cli("eval", "--help")
    assert "--system" in res.out and "--kind" not in res.out
    both = cli("eval", "--rules", winding, "--system", "fdes", "--kind", "fdeds", "-", stdin=f"{HEADER}\n0,0,1,0\n")
    assert both.code == 2


def test_missing_data_file_is_a_data_error(cli, winding, tmp_path):
    res = cli("eval", "--rules", winding, tmp_path / "nope.csv")
    assert res.code == 4 and res.err == f"{tmp_path / 'nope.csv'}: error: no such file\n"


def test_output_to_a_device_is_written_in_place_not_replaced(cli, winding):
    import os
    import stat

    res = cli("eval", "--rules", winding, "-o", os.devnull, "-", stdin=f"{HEADER}\n0,0,1,0\n")
    assert res.code == 0
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_eval_warns_in_fuzzylite_words_when_a_fuzzylite_output_is_undefined(cli, tmp_path):
    # fdd eval streams (output given); the streamed result once lost the engine's semantics, so this warning never fired
    fll = tmp_path / "one.fll"
    fll.write_text("Engine: one\nInputVariable: x\n  enabled: true\n  range: 0.000 1.000\n"
                   "  term: low Ramp 0.500 0.000\n  term: high Ramp 0.500 1.000\n"
                   "OutputVariable: y\n  enabled: true\n  range: 0.000 1.000\n  aggregation: Maximum\n"
                   "  defuzzifier: Centroid 100\n  default: nan\n  term: small Triangle 0.000 0.250 0.500\n"
                   "RuleBlock: rb\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
                   "  implication: Minimum\n  activation: General\n  rule: if x is low then y is small\n")
    data = tmp_path / "x.csv"
    data.write_text("x\n0.1\n0.9\n0.2\n1.0\n")
    r = cli("eval", "--rules", fll, data)
    assert r.code == 0, r.err
    assert "an output is undefined (nan) in 2 of 4 samples (50.0%), as in fuzzylite" in r.err
    import fddcli.api as fdd

    assert fdd.evaluate(str(fll), str(data), False).semantics == "fuzzylite"
    assert fdd.evaluate(str(fll), str(data)).semantics == "fuzzylite"
