"""MATLAB .fis and fuzzylite .fll import/export, and the YAML dump of fuzzy specs."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.compile.check import check_fuzzy
from fddcli.errors import SpecError
from fddcli.rules.fis import read_fis, write_fis
from fddcli.rules.fll import read_fll, write_fll
from fddcli.spec.document import load_text, load_tree
from fddcli.spec.dump import dump_fuzzy

# tipper.fis as MATLAB's Fuzzy Logic Toolbox ships it (writefis layout, Version=2.0)
TIPPER_FIS = """\
[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
"""

# examples/mamdani/matlab/tipper.fll as fuzzylite 5 exported it (older keys: accumulation, no activation)
TIPPER_FLL = """\
Engine: tipper
InputVariable: service
  enabled: true
  range: 0.000 10.000
  lock-range: false
  term: poor Gaussian 0.000 1.500
  term: good Gaussian 5.000 1.500
  term: excellent Gaussian 10.000 1.500
InputVariable: food
  enabled: true
  range: 0.000 10.000
  lock-range: false
  term: rancid Trapezoid 0.000 0.000 1.000 3.000
  term: delicious Trapezoid 7.000 9.000 10.000 10.000
OutputVariable: tip
  enabled: true
  range: 0.000 30.000
  lock-range: false
  accumulation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: cheap Triangle 0.000 5.000 10.000
  term: average Triangle 10.000 15.000 20.000
  term: generous Triangle 20.000 25.000 30.000
RuleBlock: 
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent or food is delicious then tip is generous
"""


def load_fis(text, name="t.fis"):
    return load_tree(*read_fis(text, name), ("fuzzy",), text)


def load_fll(text, name="t.fll"):
    return load_tree(*read_fll(text, name), ("fuzzy",), text)


def test_matlab_tipper_fis_imports():
    checked = check_fuzzy(load_fis(TIPPER_FIS))["tipper"]
    s = checked.system
    assert [v.name for v in s.inputs] == ["service", "food"] and s.outputs[0].name == "tip"
    assert s.inputs[0].terms[2].params == [1.5, 10.0] and s.inputs[1].terms[1].mf == "trapmf"
    assert (s.and_method, s.or_method, s.defuzzification) == ("min", "max", "centroid")
    r1, r2, r3 = checked.rules
    assert [(p.variable.name, p.term.name) for p in r1.antecedent] == [("service", "poor"), ("food", "rancid")]
    assert r1.connection == "or" and r2.connection == "and" and len(r2.antecedent) == 1
    assert r3.consequent[0].term.name == "generous"


def test_fis_export_reproduces_matlab_bytes():
    checked = check_fuzzy(load_fis(TIPPER_FIS))["tipper"]
    assert write_fis("tipper", checked.system, checked.rules) == TIPPER_FIS


def test_fuzzylite_written_fis_with_decimal_indices_imports():
    text = TIPPER_FIS.replace("1 1, 1 (1) : 2", "1.000 1.000 , 1.000 (1.000) : 2").replace("Version=2.0\n", "")
    assert len(check_fuzzy(load_fis(text))["tipper"].rules) == 3


def test_fis_schema_error_is_reported_at_the_fis_line():
    text = TIPPER_FIS.replace("MF2='average':'trimf',[10 15 20]", "MF2='average':'trimf',[10 25 20]")
    with pytest.raises(SpecError) as exc:
        load_fis(text)
    assert [i.render() for i in exc.value.issues] == [
        "t.fis:34:5: error[E204]: term 'average': trimf needs a <= b <= c, but found '[10, 25, 20]'"]


def test_fis_rule_error_is_reported_inside_the_rule_line():
    with pytest.raises(SpecError) as exc:
        check_fuzzy(load_fis(TIPPER_FIS.replace("3 2, 3 (1) : 2", "3 5, 3 (1) : 2")))
    assert [i.render() for i in exc.value.issues] == [
        "t.fis:40:3: error[E403]: variable 'food': expected an index from 1 to 2 (rancid, delicious), but found 5"]


@pytest.mark.parametrize("edit, expected", [
    (("NumMFs=2", "NumMFs=3"), "t.fis:25:8: error[E332]: the count says '3', but the file has 2 membership "
                               "functions in [Input2]"),
    (("Range=[0 30]", "Range=0 30"), "t.fis:31:7: error[E330]: expected a range such as '[0 10]', but found '0 30'"),
    (("[Input2]", "[Input3]"), "t.fis:22:1: error[E331]: expected section '[Input2]' next, but found '[Input3]'"),
    (("Type='mamdani'", "Type=mamdani"), "t.fis:3:6: error[E330]: expected a quoted text such as 'min', but "
                                         "found 'mamdani'"),
    (("Version=2.0", "Colour='red'"), "t.fis:4:1: error[E330]: unknown key 'Colour' in section [System]"),
])
def test_fis_structure_errors(edit, expected):
    text = TIPPER_FIS.replace(*edit)
    with pytest.raises(SpecError) as exc:
        read_fis(text, "t.fis")
    assert expected in [i.render() for i in exc.value.issues]


def test_published_fuzzylite_tipper_fll_imports_with_fuzzylite_semantics():
    """The .fll keeps fuzzylite's settings (fuzzylite 5 keys too) and evaluates as pyfuzzylite does."""
    fl = pytest.importorskip("fuzzylite")

    from fddcli.fl.program import compile_fl

    fll = check_fuzzy(load_fll(TIPPER_FLL))["tipper"]
    fis = check_fuzzy(load_fis(TIPPER_FIS))["tipper"]
    assert fll.system.semantics == "fuzzylite" and fis.system.semantics == "matlab"
    assert fll.system.inputs == fis.system.inputs
    assert fll.system.outputs[0].terms == fis.system.outputs[0].terms
    assert fll.system.fl_output(fll.system.outputs[0]) == ("max", "centroid", 200, "automatic")
    assert [len(b) for b in fll.blocks] == [3] and fll.blocks[0][0].antecedent.op == "or"
    X = np.array([[2.0, 1.0], [4.0, 5.0], [7.0, 8.0], [0.0, 10.0]])
    engine = fl.FllImporter().from_string(TIPPER_FLL.replace("accumulation", "aggregation")
                                           .replace("  implication: Minimum\n",
                                                    "  implication: Minimum\n  activation: General\n"))
    engine.input_variable("service").value, engine.input_variable("food").value = X[:, 0], X[:, 1]
    engine.process()
    np.testing.assert_allclose(compile_fl(fll).evaluate(X)[:, 0], engine.output_variable("tip").value, rtol=1e-12)


def test_fll_round_trip_keeps_hedges_weights_and_blocks():
    text = TIPPER_FLL.replace("if service is good then", "if service is very good and food is not somewhat rancid "
                              "then").replace("tip is average", "tip is average with 0.25")
    checked = check_fuzzy(load_fll(text))["tipper"]
    written = write_fll("tipper", checked.system, checked.rules)
    again = check_fuzzy(load_fll(written))["tipper"]
    assert again.blocks == checked.blocks and again.system == checked.system
    rule = again.blocks[0][1]
    assert rule.antecedent.operands[-1].hedges == ("not", "somewhat") and rule.weight == 0.25
    assert write_fll("tipper", again.system, again.rules) == written


def test_fll_unknown_term_class_is_reported():
    with pytest.raises(SpecError) as exc:
        read_fll(TIPPER_FLL.replace("poor Gaussian 0.000 1.500", "poor Wave 0 1"), "t.fll")
    assert exc.value.issues[0].render().startswith(
        "t.fll:6:9: error[E333]: unknown term class 'Wave'; expected one of 'Triangle', 'Trapezoid', ")


def test_fll_parameter_order_matches_fuzzylite_definitions():
    """fuzzylite's formulas on its own parameters equal scikit-fuzzy's on the imported MATLAB ones."""
    import skfuzzy as fuzz

    text = TIPPER_FLL.replace("  term: good Gaussian 5.000 1.500\n", "  term: good Bell 5 1.5 3\n").replace(
        "  term: excellent Gaussian 10.000 1.500\n", "  term: excellent Sigmoid 7 2.5\n")
    terms = check_fuzzy(load_fll(text))["tipper"].system.inputs[0].terms
    x = np.linspace(0, 10, 201)
    gauss = np.exp(-((x - 0.0) ** 2) / (2 * 1.5 ** 2))           # Gaussian(mean=0, sd=1.5)
    bell = 1 / (1 + np.abs((x - 5) / 1.5) ** (2 * 3))             # Bell(center=5, width=1.5, slope=3)
    sigmoid = 1 / (1 + np.exp(-2.5 * (x - 7)))                    # Sigmoid(inflection=7, slope=2.5)
    sigma, c = terms[0].params
    np.testing.assert_allclose(fuzz.gaussmf(x, c, sigma), gauss, atol=1e-12)
    np.testing.assert_allclose(fuzz.gbellmf(x, *terms[1].params), bell, atol=1e-12)
    a, c = terms[2].params
    np.testing.assert_allclose(fuzz.sigmf(x, c, a), sigmoid, atol=1e-12)


SPEC = """\
fdd: 1
kind: fuzzy
name: demo
description: "two systems: on/off and 1e-3 stay text"
systems:
  fdes:
    type: mamdani
    and: prod
    or: probor
    implication: prod
    aggregation: sum
    defuzzification: bisector
    resolution: 201
    inputs:
      - name: r1
        range: [-1, 1.5]
        description: "yes"
        terms:
          - {name: zero, mf: gaussmf, params: [0.25, 0]}
          - {name: big, mf: smf, params: [1e-05, 0.5]}
    outputs:
      - name: f
        range: [0, 1]
        terms:
          - {name: low, mf: trimf, params: [0, 0, 1]}
          - {name: high, mf: trimf, params: [0, 1, 1]}
    rules:
      - "1[1, 1 (1) : 1"
      - "3[-2, 2 (0.5) : 2"
    missing_rules: [2]
    notes: "rule 2 is elided by the thesis"
  sugeno:
    type: sugeno
    defuzzification: wtaver
    notation: readable
    inputs:
      - name: x
        range: [0, 1]
        terms: [{name: on, mf: trimf, params: [0, 1, 1]}]
    outputs:
      - name: y
        range: [0, 1]
        terms: [{name: line, mf: linear, params: [2, 0.5]}]
    rules:
      - if x is very on then y is line
"""


def test_dump_round_trip():
    loaded = load_text(SPEC, "s.yaml")
    text = dump_fuzzy(loaded.model)
    again = load_text(text, "d.yaml")
    assert again.model.model_dump(exclude={"systems"}) == loaded.model.model_dump(exclude={"systems"})
    assert again.model.systems["fdes"] == loaded.model.systems["fdes"]
    # very cannot be written natively: that system keeps readable rules
    assert again.model.systems["sugeno"] == loaded.model.systems["sugeno"]
    assert dump_fuzzy(again.model) == text
    a, b = check_fuzzy(loaded), check_fuzzy(again)
    assert all(a[k].rules == b[k].rules for k in a)


def test_dump_writes_native_rules_from_readable_ones():
    text = SPEC.replace('      - "1[1, 1 (1) : 1"\n      - "3[-2, 2 (0.5) : 2"\n',
                        "      - if r1 is zero then f is low\n      - if r1 is not big then f is high with 0.5\n")
    text = text.replace("    missing_rules: [2]\n", "")
    dumped = dump_fuzzy(load_text(text, "s.yaml").model, ["fdes"])
    assert '      - "1, 1 (1) : 1"\n      - "-2, 2 (0.5) : 1"\n' in dumped
    assert "sugeno" not in dumped


def test_dump_of_an_invalid_tree_raises_spec_error():
    with pytest.raises(SpecError):
        dump_fuzzy({"fdd": 1, "kind": "fuzzy", "systems": {}})


_TRI = st.lists(st.floats(-5, 5, allow_nan=False), min_size=3, max_size=3).map(sorted)


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_fis_and_fll_round_trip_random_systems(data):
    n_in, n_out = data.draw(st.integers(1, 3)), data.draw(st.integers(1, 2))
    def var(prefix, k):
        n = data.draw(st.integers(1, 4))
        terms = "".join(f"          - {{name: t{j}, mf: trimf, params: {data.draw(_TRI)}}}\n" for j in range(n))
        return f"      - name: {prefix}{k}\n        range: [-5, 5]\n        terms:\n{terms}", n
    ins = [var("x", k) for k in range(n_in)]
    outs = [var("y", k) for k in range(n_out)]
    rows = []
    for _ in range(data.draw(st.integers(1, 4))):
        a = [data.draw(st.integers(-n, n)) for _, n in ins]
        a[0] = a[0] or 1
        c = [data.draw(st.integers(1, n)) for _, n in outs]
        rows.append(f"      - \"{' '.join(map(str, a))}, {' '.join(map(str, c))} (1) : {data.draw(st.sampled_from([1, 2]))}\"\n")
    text = ("fdd: 1\nkind: fuzzy\nsystems:\n  s:\n    inputs:\n" + "".join(v for v, _ in ins) + "    outputs:\n"
            + "".join(v for v, _ in outs) + "    rules:\n" + "".join(rows))
    checked = check_fuzzy(load_text(text, "r.yaml"))["s"]
    fis = check_fuzzy(load_fis(write_fis("s", checked.system, checked.rules)))["s"]
    assert fis.rules == checked.rules
    assert fis.system.inputs == checked.system.inputs and fis.system.outputs == checked.system.outputs
    # a MATLAB system written as .fll reads back with fuzzylite semantics: same variables and terms,
    # the rules as readable text
    fll = check_fuzzy(load_fll(write_fll("s", checked.system, checked.rules)))["s"]
    assert fll.system.inputs == checked.system.inputs
    assert [v.terms for v in fll.system.outputs] == [v.terms for v in checked.system.outputs]
    assert [len(b) for b in fll.blocks] == [len(checked.rules)]


def test_fll_outputs_keep_their_own_defuzzifiers():
    second = ("OutputVariable: tip2\n  range: 0 30\n  aggregation: Maximum\n  defuzzifier: Bisector 101\n"
              "  term: cheap Triangle 0 5 10\nRuleBlock: \n")
    s = check_fuzzy(load_fll(TIPPER_FLL.replace("RuleBlock: \n", second)))["tipper"].system
    assert [s.fl_output(v) for v in s.outputs] == [("max", "centroid", 200, "automatic"),
                                                   ("max", "bisector", 101, "automatic")]


def test_fis_without_a_system_section():
    with pytest.raises(SpecError) as exc:
        read_fis(TIPPER_FIS[TIPPER_FIS.index("[Input1]"):], "t.fis")
    assert [i.render() for i in exc.value.issues] == ["t.fis:1:1: error[E331]: missing section '[System]'"]
