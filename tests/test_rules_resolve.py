"""Resolution against a system's variables and check_fuzzy: E4xx issues at rule positions."""
from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.compile.check import CheckedSystem, check_fuzzy
from fddcli.errors import SpecError
from fddcli.rules.ast import Proposition, Ref, Rule
from fddcli.rules.resolve import VarInfo, resolve_rules
from fddcli.spec.document import load_text

HEAD = """\
fdd: 1
kind: fuzzy
systems:
  fdes:
    inputs:
      - name: r1
        range: [0, 1]
        terms:
          - {name: zero, mf: trimf, params: [0, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: high, mf: trimf, params: [0.5, 1, 1]}
      - name: r2
        range: [0, 1]
        terms:
          - {name: zero, mf: trimf, params: [0, 0, 1]}
          - {name: big, mf: trimf, params: [0, 1, 1]}
    outputs:
      - name: fault
        range: [0, 1]
        terms:
          - {name: low, mf: trimf, params: [0, 0, 1]}
          - {name: high, mf: trimf, params: [0, 1, 1]}
"""
RULES_LINE = HEAD.count("\n") + 2  # the first rule item is on this line


def spec(rules: str, extra: str = "") -> str:
    return HEAD + "    rules:\n" + rules + extra


def issues(text: str) -> list[str]:
    with pytest.raises(SpecError) as exc:
        check_fuzzy(load_text(text, "s.yaml"))
    return [i.render() for i in exc.value.issues]


def test_resolved_rules_hold_names_and_indices():
    checked = check_fuzzy(load_text(spec('      - "3 -2, 2 (0.5) : 2"\n      - if r2 is big then fault is low\n'),
                                    "s.yaml"))
    sys_ = checked["fdes"]
    assert isinstance(sys_, CheckedSystem) and sys_.name == "fdes"
    assert sys_.rules == (
        Rule((Proposition(Ref("r1", 1), Ref("high", 3)), Proposition(Ref("r2", 2), Ref("big", 2), ("not",))),
             (Proposition(Ref("fault", 1), Ref("high", 2)),), "or", 0.5),
        Rule((Proposition(Ref("r2", 2), Ref("big", 2)),), (Proposition(Ref("fault", 1), Ref("low", 1)),)),
    )


L = RULES_LINE


@pytest.mark.parametrize("rules, expected", [
    ('      - if r11 is zero then fault is low\n',
     f"s.yaml:{L}:12: error[E401]: unknown input variable 'r11' (did you mean 'r1'?)"),
    ('      - if speed is zero then fault is low\n',
     f"s.yaml:{L}:12: error[E401]: unknown input variable 'speed'; expected one of 'r1', 'r2'"),
    ('      - if r1 is hgih then fault is low\n',
     f"s.yaml:{L}:12: error[E402]: unknown term 'hgih' for variable 'r1' (did you mean 'high'?)"),
    ('      - if r1 is zero then fault is xyz\n',
     f"s.yaml:{L}:28: error[E402]: unknown term 'xyz' for variable 'fault'; expected one of 'low', 'high'"),
    ('      - "4 1, 1 (1) : 1"\n',
     f"s.yaml:{L}:10: error[E403]: variable 'r1': expected an index from 1 to 3 (zero, medium, high), "
     "but found 4"),
    ('      - "1 -3, 1 (1) : 1"\n',
     f"s.yaml:{L}:12: error[E403]: variable 'r2': expected an index from 1 to 2 (zero, big), but found -3"),
    ('      - if fault is low then fault is high\n',
     f"s.yaml:{L}:12: error[E404]: output variable 'fault' cannot appear in the antecedent (the 'if' part); "
     "expected one of the inputs 'r1', 'r2'"),
    ('      - if r1 is zero then r2 is big\n',
     f"s.yaml:{L}:28: error[E404]: input variable 'r2' cannot appear in the consequent (the 'then' part); "
     "expected one of the outputs 'fault'"),
    ('      - if r1 is zero and r1 is high then fault is low\n',
     f"s.yaml:{L}:27: error[E405]: variable 'r1' appears twice in the antecedent (the 'if' part) of this rule; "
     "a MATLAB rule list holds one proposition per variable"),
    ('      - "1 1, 0 (1) : 1"\n',
     f"s.yaml:{L}:10: error[E407]: this rule has no consequent: every output index is 0 (unused)"),
    ('      - "0 0, 1 (1) : 1"\n',
     f"s.yaml:{L}:10: error[E408]: this rule has no antecedent: every input index is 0 (don't care)"),
    ("      []\n",
     f"s.yaml:{L - 1}:5: error[E406]: the rule base is empty; expected at least one rule"),
])
def test_error_messages(rules, expected):
    assert issues(spec(rules)) == [expected]


def test_missing_rule_listed_but_present():
    text = spec('      - "1[1 1, 1 (1) : 1"\n      - "2[2 1, 1 (1) : 1"\n', "    missing_rules: [3, 2]\n")
    assert issues(text) == [f"s.yaml:{L + 2}:24: error[E409]: rule 2 is listed in 'missing_rules', but the rule "
                            "base has a rule 2"]


def test_block_scalar_positions_and_all_issues_of_all_systems_collected():
    text = spec("      |\n        1 1, 1 (1) : 1\n        9 1, 1 (1) : 1\n        if r1 is hgih then fault is low\n")
    text += text[text.index("  fdes:"):].replace("  fdes:", "  fdeds:", 1)
    found = issues(text)
    assert len(found) == 4
    assert found[0] == (f"s.yaml:{L + 2}:9: error[E403]: variable 'r1': expected an index from 1 to 3 "
                        "(zero, medium, high), but found 9")
    assert found[1].startswith(f"s.yaml:{L + 3}:12: error[E402]: unknown term 'hgih'")


def test_quoted_string_with_several_thesis_rules_points_at_the_bad_one():
    found = issues(spec('      - "1[1 1, 1 (1) : 1 2[1 7, 1 (1) : 1"\n'))
    assert found == [f"s.yaml:{L}:31: error[E403]: variable 'r2': expected an index from 1 to 2 (zero, big), "
                     "but found 7"]


def test_unparsable_rules_do_not_also_report_an_empty_rule_base():
    assert [f.split(": ")[1] for f in issues(spec('      - "1 1 1, 1 (1) : 1"\n'))] == ["error[E303]"]


def test_resolve_checks_a_given_name_against_a_given_index():
    rule = Rule((Proposition(Ref("a", 1), Ref("x", 2)),), (Proposition(Ref("y", 1), Ref("p", 1)),))
    _, found = resolve_rules([rule], [VarInfo("a", ("x", "z"))], [VarInfo("y", ("p",))])
    assert [i.message for i in found] == ["variable 'a': term 'x' is term 1, but the rule says term 2"]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.text(st.sampled_from(list("012 -,():[if r1r2 is zero big high then fault low and or\"'")),
                        max_size=40), min_size=1, max_size=3))
def test_check_raises_only_spec_error(texts):
    text = spec("".join(f"      - {json.dumps(t)}\n" for t in texts))
    try:
        check_fuzzy(load_text(text, "s.yaml"))
    except SpecError as exc:
        assert all(i.code[1] in "34" and i.span.file == "s.yaml" for i in exc.issues)
