"""Spec loader: PyYAML traps closed, every error positioned, schema errors collected (E1xx/E2xx)."""
from __future__ import annotations

import pytest

from fddcli.errors import SpecError
from fddcli.spec.document import load_spec, load_text
from fddcli.spec.loader import load_yaml

SYSTEM = """fdd: 1
kind: fuzzy
systems:
  s:
    inputs:
      - name: x
        range: [0, 1]
        terms:
          - {name: lo, mf: trimf, params: [0, 0, 1]}
    outputs:
      - name: y
        range: [0, 1]
        terms:
          - {name: lo, mf: trimf, params: [0, 0, 1]}
    rules: ["1, 1 (1) : 1"]
"""


def messages(text: str, name: str = "s.yaml") -> list[str]:
    with pytest.raises(SpecError) as exc:
        load_text(text, name)
    return [i.render() for i in exc.value.issues]


def test_scalars_follow_fdd_rules_not_yaml_1_1():
    tree, _ = load_yaml("a: 1e-3\nb: on\nc: off\nd: yes\ne: 2026-12-13\nf: true\ng: 1_000\nh: -2.5E+2\ni: 0\n", "t")
    assert tree == {"a": 0.001, "b": "on", "c": "off", "d": "yes", "e": "2026-12-13", "f": True,
                    "g": 1000, "h": -250.0, "i": 0}
    assert isinstance(tree["a"], float)


def test_duplicate_key_is_an_error_with_both_positions():
    assert messages("fdd: 1\nkind: fuzzy\nkind: des\n") == [
        "s.yaml:3:1: error[E102]: duplicate key 'kind' (first defined at line 2); each key may appear once"]


def test_octal_looking_number_is_rejected():
    assert messages("fdd: 1\nx: 017\n") == [
        "s.yaml:2:4: error[E104]: ambiguous number '017': leading zeros are not allowed "
        "(YAML 1.1 reads it as octal); write '17' or quote it"]


def test_malformed_yaml_reports_its_position():
    assert messages("fdd: 1\nkind: [fuzzy\n") == [
        "s.yaml:3:1: error[E100]: invalid YAML: expected ',' or ']', but got '<stream end>'"]


def test_empty_file_and_missing_header():
    assert messages("") == ["s.yaml:1:1: error[E107]: the file is empty; expected a mapping starting with 'fdd: 1'"]
    assert messages("kind: fuzzy\n") == ["s.yaml:1:1: error[E110]: missing format version: add 'fdd: 1' as the first key"]
    assert messages("fdd: 2\nkind: fuzzy\n") == [
        "s.yaml:1:6: error[E111]: unsupported format version '2'; this fdd reads 'fdd: 1'"]


def test_unknown_kind_has_did_you_mean():
    assert messages("fdd: 1\nkind: fuzy\n")[0].startswith(
        "s.yaml:2:7: error[E112]: spec kind 'fuzy' is not accepted here (did you mean 'fuzzy'?)")


def test_schema_errors_are_all_collected_with_positions():
    text = SYSTEM.replace("range: [0, 1]\n        terms:\n          - {name: lo, mf: trimf, params: [0, 0, 1]}\n    outputs",
                          "range: [0, 1]\n        trems: []\n    outputs", 1)
    text = text.replace("params: [0, 0, 1]}\n    rules", "params: [1, 0, 0]}\n    rules")
    text = text.replace("kind: fuzzy", "kind: fuzzy\nsource: [1, 2]")
    assert messages(text) == [
        "s.yaml:3:9: error[E203]: 'source': input should be a valid string, but found a list",
        "s.yaml:7:9: error[E202]: missing required key 'terms' in 'systems.s.inputs.0'",
        "s.yaml:9:9: error[E201]: unknown key 'trems' (did you mean 'terms'?)",
        "s.yaml:14:13: error[E204]: term 'lo': trimf needs a <= b <= c, but found '[1, 0, 0]'",
    ]


def test_wrong_type_and_bad_literal():
    text = SYSTEM.replace("  s:\n", "  s:\n    and: max\n    resolution: many\n")
    assert messages(text) == [
        "s.yaml:5:10: error[E203]: 'systems.s.and' must be one of 'min', 'prod', 'bounded_difference', "
        "'drastic_product', 'einstein_product', 'hamacher_product', 'nilpotent_minimum' or 'none', but found 'max'",
        "s.yaml:6:17: error[E203]: 'systems.s.resolution': input should be a valid integer, "
        "unable to parse string as an integer, but found 'many'",
    ]


@pytest.mark.parametrize("shape,params,message", [
    ("trapmf", "[0, 2, 1, 3]", "trapmf needs a <= b <= c <= d, but found '[0, 2, 1, 3]'"),
    ("gaussmf", "[0, 1]", "gaussmf needs sigma > 0, but found '[0, 1]'"),
    ("trimf", "[0, 1]", "trimf takes 3 parameters, but found 2"),
    ("zmf", "[1, 1]", "zmf needs a < b, but found '[1, 1]'"),
    ("trimf", "[0, .nan, 1]", "parameters must be finite numbers"),
])
def test_membership_parameters_validated(shape, params, message):
    text = SYSTEM.replace("{name: lo, mf: trimf, params: [0, 0, 1]}\n    outputs",
                          f"{{name: lo, mf: {shape}, params: {params}}}\n    outputs")
    assert messages(text) == [f"s.yaml:9:13: error[E204]: term 'lo': {message}"]


def test_non_utf8_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_bytes(b"fdd: 1\nkind: \xff\n")
    with pytest.raises(SpecError) as exc:
        load_spec(p, display="bad.yaml")
    assert exc.value.render() == "bad.yaml:2:7: error[E101]: the file is not valid UTF-8 text"


def test_valid_spec_is_frozen():
    from pydantic import ValidationError

    loaded = load_text(SYSTEM, "s.yaml")
    system = loaded.model.systems["s"]
    assert system.and_method == "min" and system.resolution == 101 and system.defuzzification == "centroid"
    with pytest.raises(ValidationError):
        system.resolution = 11
