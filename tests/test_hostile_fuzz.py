"""Property-based fuzzing of every door a foreign file comes in by (issue 11, part 4).

Valid seeds (a plant spec, a fuzzy spec, an expression, a CSV, a .fis, a .fll,
a .gen and a .fsm) are mutated with hypothesis: characters and lines deleted,
duplicated or replaced, and hostile fragments inserted (deep brackets, YAML
anchors and aliases, '.nan', huge or undefined constants, control characters).
Each mutant is run through the command that reads it, in-process, and must
give

* an exit code of the documented set for that command (never 70: a crash),
* no traceback,
* a position in every error line (``FILE:LINE:COL: error[E...]`` for a spec,
  ``FILE[:ROW]: error:`` for data),
* no output file when the command failed.

Runs are bounded: a modest ``max_examples`` per door, no deadline (a loaded CI
machine is slow, the commands are not).
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

REPO = Path(__file__).resolve().parents[1]
FUZZ = settings(max_examples=40, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

PLANT = """\
fdd: 1
kind: plant
name: p
type: ode
parameters: {k: 1.5, c: 0.2}
states:
  x: {initial: 1.0, min: 0, max: 9}
  v: {initial: 0.0}
inputs:
  u: {nominal: 1}
equations:
  x: v
  v: "-k*x - c*v + sqrt(abs(u)) + where(x > 2, 1, 0)"
outputs:
  y: {expr: "x + 0.1*v", nominal: 2}
faults:
  drift: {kind: sensor, output: y}
duration: 1
dt: 0.1
scenarios:
  nominal: {}
"""

FUZZY = """\
fdd: 1
kind: fuzzy
name: f
systems:
  s:
    inputs:
      - name: r
        range: [0, 1]
        terms: [{name: lo, mf: trimf, params: [0, 0, 1]}, {name: hi, mf: trimf, params: [0, 1, 1]}]
    outputs:
      - name: d
        range: [0, 1]
        terms: [{name: no, mf: trimf, params: [0, 0, 1]}, {name: yes, mf: trimf, params: [0, 1, 1]}]
    rules: |
      if r is lo then d is no
      if r is hi then d is yes
"""

CSV = """\
speed_residual,current_residual,zero_winding,winding
0,0,1,0
0.1,0.25,0.9,0.1
-0.05,0.9,0.2,0.8
"""

FIS = """\
[System]
Name='t'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='r'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]

[Output1]
Name='d'
Range=[0 1]
NumMFs=2
MF1='no':'trimf',[0 0 1]
MF2='yes':'trimf',[0 1 1]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
"""

FLL = """\
Engine: t
InputVariable: r
  enabled: true
  range: 0.000 1.000
  term: lo Triangle 0.000 0.000 1.000
  term: hi Triangle 0.000 1.000 1.000
OutputVariable: d
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: no Triangle 0.000 0.000 1.000
  term: yes Triangle 0.000 1.000 1.000
RuleBlock: rb
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if r is lo then d is no
  rule: if r is hi then d is yes
"""

GEN = """\
<Generator>
"g"
<Alphabet>
"a" "b" "f" +o+
</Alphabet>
<States>
1 2 3
</States>
<TransRel>
1 "a" 2
2 "b" 1
1 "f" 3
3 "a" 3
</TransRel>
<InitStates>
1
</InitStates>
<MarkedStates>
</MarkedStates>
</Generator>
"""

FSM = """\
3

s1\t0\t2
a\ts2\tc\to
f\ts3\tuc\tuo

s2\t1\t1
b\ts1\tc\to

s3\t0\t1
a\ts3\tc\to
"""

#: fragments that broke fdd before (issue 11's fuzz run) or that probe a limit
HOSTILE = [
    "[" * 150, "{" * 150, "]" * 3, "}", "&a [x, x, x, x]", "*a", "&r [*r]", "<<: *a", ".nan", ".inf", "-.inf",
    "9^9^9", "2**100000", "1/0", "(-8)^(1/3)", "sqrt(-1)", "log(0)", "exp(1e308)", "1e999999", "+" * 50,
    "x/" * 300, "((((((((((", "'", '"', "\\", "\t", "\x00", "\x1b[31m", "\ufeff", "é", "%", "#", ":", "- ",
    "\n  - - - -", "!!python/object:os.system", "0x1F", "017", "1e-3", "on", "~", "null", "[]", "{}",
    "-1", "-99999999999999999999", "99999999999999999999", "<States>", "</Alphabet>", "</TransRel>",
    "+o+", "uo", "zz", "[System]", "[Input9]", "NumMFs=-1", "Range=[1 0]", "term:", "rule: if",
    "Engine:", "0,0,0,0", ",,,", '"2.00"', "nan", "inf", "1e400",
]

_mutation = st.one_of(
    st.tuples(st.just("insert"), st.integers(0, 10**6), st.sampled_from(HOSTILE)),
    st.tuples(st.just("insert"), st.integers(0, 10**6), st.text(max_size=8)),
    st.tuples(st.just("delete"), st.integers(0, 10**6), st.integers(1, 40)),
    st.tuples(st.just("line"), st.integers(0, 10**6), st.sampled_from(["drop", "dup", "swap"])),
)


def _mutate(text: str, ops) -> str:
    for op, at, arg in ops:
        if op == "insert":
            i = at % (len(text) + 1)
            text = text[:i] + arg + text[i:]
        elif op == "delete" and text:
            i = at % len(text)
            text = text[:i] + text[i + arg:]
        elif op == "line":
            lines = text.split("\n")
            i = at % len(lines)
            if arg == "drop":
                del lines[i]
            elif arg == "dup":
                lines.insert(i, lines[i])
            elif i + 1 < len(lines):
                lines[i], lines[i + 1] = lines[i + 1], lines[i]
            text = "\n".join(lines)
    return text


_SPEC_LINE = r"{name}:\d+:\d+: (error|warning)\[E\d+\]: \S"
_DATA_LINE = r"{name}(:\d+)?(:\d+)?: error: \S"


def _check(res, name: str, allowed: set[int], out: Path | None = None) -> None:
    """The contract every hostile input must keep (see the module docstring)."""
    assert res.code in allowed, (res.code, res.err)
    assert "Traceback" not in res.err and "internal error" not in res.err, res.err
    if res.code != 0:
        lines = [ln for ln in res.err.splitlines() if ln.strip()]
        assert lines, "a failure must say why"
        pattern = re.compile("(" + _SPEC_LINE.format(name=re.escape(name)) + ")|("
                             + _DATA_LINE.format(name=re.escape(name)) + ")")
        for ln in lines:
            assert pattern.match(ln), f"no position in {ln!r}"
        if out is not None:
            assert not out.exists(), "a failed run wrote its output"
            assert not list(out.parent.glob(".*tmp*")), "a temporary file was left behind"


def _write(tmp_path: Path, suffix: str, text: str) -> Path:
    p = tmp_path / f"in{suffix}"
    p.write_bytes(text.encode("utf-8", "surrogatepass"))
    for old in tmp_path.glob("out*"):
        old.unlink()
    return p


@FUZZ
@given(ops=st.lists(_mutation, min_size=1, max_size=4))
def test_spec_loader_plant(cli, tmp_path, ops):
    p = _write(tmp_path, ".yaml", _mutate(PLANT, ops))
    _check(cli("-q", "plant", "check", p), str(p), {0, 3})


@FUZZ
@given(ops=st.lists(_mutation, min_size=1, max_size=4))
def test_spec_loader_fuzzy(cli, tmp_path, ops):
    p = _write(tmp_path, ".yaml", _mutate(FUZZY, ops))
    _check(cli("-q", "rules", "check", p), str(p), {0, 3})


_atoms = st.sampled_from(["x", "v", "k", "c", "u", "t", "0", "1", "2.5", "1e-3", "1e308", "9", "-8", "0.5"])
_funcs = st.sampled_from(["sqrt", "exp", "log", "sin", "cos", "tanh", "abs"])


def _expr(depth: int = 3):
    if depth == 0:
        return _atoms
    sub = _expr(depth - 1)
    return st.one_of(
        _atoms,
        st.tuples(sub, st.sampled_from(["+", "-", "*", "/", "^", "**", "<", ">=", "=="]), sub).map(" ".join),
        st.tuples(_funcs, sub).map(lambda a: f"{a[0]}({a[1]})"),
        sub.map(lambda s: f"-({s})"),
        st.tuples(sub, sub, sub).map(lambda a: f"where({a[0]}, {a[1]}, {a[2]})"),
        st.tuples(sub, st.sampled_from(HOSTILE)).map(" ".join),
    )


@FUZZ
@given(expr=_expr())
def test_expression_language(cli, tmp_path, expr):
    text = PLANT.replace('"-k*x - c*v + sqrt(abs(u)) + where(x > 2, 1, 0)"', "'" + expr.replace("'", "''") + "'")
    p = _write(tmp_path, ".yaml", text)
    _check(cli("-q", "plant", "check", p), str(p), {0, 3})


@FUZZ
@given(ops=st.lists(_mutation, min_size=1, max_size=4))
def test_csv_reader(cli, tmp_path, ops):
    p = _write(tmp_path, ".csv", _mutate(CSV, ops))
    out = tmp_path / "out.csv"
    res = cli("-q", "eval", "--rules", REPO / "specs/motor_winding.yaml", p, "-o", out)
    _check(res, str(p), {0, 4}, out)


@pytest.mark.parametrize("suffix,seed", [(".fis", FIS), (".fll", FLL)], ids=["fis", "fll"])
@FUZZ
@given(ops=st.lists(_mutation, min_size=1, max_size=4))
def test_rule_importers(cli, tmp_path, suffix, seed, ops):
    p = _write(tmp_path, suffix, _mutate(seed, ops))
    out = tmp_path / "out.yaml"
    _check(cli("-q", "rules", "convert", p, "--to", "yaml", "-o", out), str(p), {0, 3}, out)


@pytest.mark.parametrize("suffix,seed", [
    (".gen", GEN), (".fsm", FSM)], ids=["gen", "fsm"])
@FUZZ
@given(ops=st.lists(_mutation, min_size=1, max_size=4))
def test_automaton_importers(cli, tmp_path, suffix, seed, ops):
    p = _write(tmp_path, suffix, _mutate(seed, ops))
    out = tmp_path / "out.yaml"
    _check(cli("-q", "des", "convert", p, "-o", out), str(p), {0, 4}, out)


def test_the_seeds_are_valid(cli, tmp_path):
    """Each door's seed passes, so the mutants probe the readers, not a broken seed."""
    for suffix, seed, args, extra in [
        (".yaml", PLANT, ("plant", "check"), ()), (".yaml", FUZZY, ("rules", "check"), ()),
        (".fis", FIS, ("rules", "convert"), ("--to", "yaml", "-o", tmp_path / "o1.yaml")),
        (".fll", FLL, ("rules", "convert"), ("--to", "yaml", "-o", tmp_path / "o2.yaml")),
        (".gen", GEN, ("des", "convert"), ("-o", tmp_path / "o3.yaml")),
        (".fsm", FSM, ("des", "convert"), ("-o", tmp_path / "o4.yaml")),
    ]:
        p = tmp_path / f"seed{suffix}"
        p.write_text(seed)
        res = cli("-q", *args, p, *extra)
        assert res.code == 0, (suffix, res.err)
    p = tmp_path / "seed.csv"
    p.write_text(CSV)
    res = cli("-q", "eval", "--rules", REPO / "specs/motor_winding.yaml", p, "-o", tmp_path / "o.csv")
    assert res.code == 0, res.err
    assert (tmp_path / "o.csv").read_text().count("\n") == 4
