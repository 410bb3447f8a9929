"""fuzzylite's whole vocabulary against pyfuzzylite 8, beyond what its 61 examples use.

Each case is one engine written as ``.fll`` text with every term class,
every hedge, parenthesised and/or antecedents, weights, two rule blocks
(the second chained on the first's output) and one choice of t-norm,
s-norm, activation method and defuzzifier; fdd's kernel and reference
interpreter must agree with pyfuzzylite 8 (the test-only oracle) on random
inputs, row by row, to 1e-9.
"""
from __future__ import annotations

import warnings

import numpy as np
import pytest

fl = pytest.importorskip("fuzzylite")

from fddcli.compile.check import check_fuzzy  # noqa: E402
from fddcli.fl.program import compile_fl  # noqa: E402
from fddcli.fl.reference import FlReference  # noqa: E402
from fddcli.rules.fll import read_fll, write_fll  # noqa: E402
from fddcli.spec.document import load_tree  # noqa: E402

ENGINE = """\
Engine: vocabulary
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: {lock_in}
  term: lo Ramp 0.800 0.100
  term: mid Triangle 0.200 0.500 0.800
  term: hi SShape 0.300 0.900
  term: bump Bell 0.500 0.200 2.000 0.900
  term: pi PiShape 0.100 0.300 0.600 0.900
  term: dsig SigmoidDifference 0.200 20.000 15.000 0.700
  term: psig SigmoidProduct 0.200 20.000 -15.000 0.700
  term: gp GaussianProduct 0.400 0.100 0.600 0.150
  term: bin Binary 0.400 inf
  term: rect Rectangle 0.250 0.650
  term: disc Discrete 0.000 0.000 0.300 1.000 0.600 0.400 1.000 0.000
InputVariable: b
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: lo ZShape 0.100 0.700
  term: mid Cosine 0.500 0.600
  term: hi Concave 0.600 0.900
  term: spike Spike 0.500 0.400
  term: ell SemiEllipse 0.200 0.800
  term: arc Arc 0.300 0.900
  term: gauss Gaussian 0.400 0.200
  term: sig Sigmoid 0.500 -12.000
  term: trap Trapezoid 0.100 0.300 0.500 0.900 0.700
  term: fn Function max(0, 1 - fabs(x - 0.5) * 2) * lt(a, 0.9)
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: {lock_out}
  aggregation: {agg}
  defuzzifier: {defuzz}
  default: {default}
  lock-previous: {lock_prev}
{y_terms}
OutputVariable: z
  enabled: true
  range: -1.000 2.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 300
  default: nan
  lock-previous: false
  term: low Triangle -1.000 0.000 1.000
  term: high Cosine 1.000 2.000
RuleBlock: first
  enabled: true
  conjunction: {tnorm}
  disjunction: {snorm}
  implication: {imp}
  activation: {activation}
  rule: if a is lo and b is hi then y is t1
  rule: if a is very mid or b is not lo then y is t2 with 0.700
  rule: if a is somewhat hi and (b is seldom mid or b is extremely spike) then y is t3
  rule: if a is any and b is lo then y is t4 with 0.500
  rule: if (a is bump or b is arc) and a is not extremely pi then y is t5
  rule: if a is dsig or a is psig or a is gp then y is t1 and z is high
  rule: if a is bin and b is ell or a is rect and b is gauss then y is very t2
  rule: if a is disc and b is sig or b is trap and b is fn then y is t3
  rule: if a is not any or b is fn then y is t6
RuleBlock: chained
  enabled: {block2}
  conjunction: Minimum
  disjunction: Maximum
  implication: AlgebraicProduct
  activation: General
  rule: if y is t1 or y is somewhat t2 then z is low
  rule: if y is t3 and b is mid then z is high with 0.500
"""
MAMDANI_TERMS = """\
  term: t1 Triangle 0.000 0.200 0.400
  term: t2 Gaussian 0.450 0.120
  term: t3 Trapezoid 0.400 0.600 0.700 0.900 0.800
  term: t4 SemiEllipse 0.100 0.500
  term: t5 Bell 0.800 0.100 3.000
  term: t6 Rectangle 0.600 0.950"""
TSUKAMOTO_TERMS = """\
  term: t1 Ramp 0.000 0.400
  term: t2 Sigmoid 0.500 -10.000
  term: t3 SShape 0.300 0.900
  term: t4 ZShape 0.100 0.700
  term: t5 Concave 0.600 0.900
  term: t6 Arc 0.900 0.300"""
SUGENO_TERMS = """\
  term: t1 Constant 0.200
  term: t2 Linear 0.500 -0.300 0.400
  term: t3 Function a * b + 0.1
  term: t4 Constant 0.700
  term: t5 Linear 1.000 1.000
  term: t6 Function (a + b) / 2"""

BASE = dict(lock_in="false", lock_out="false", agg="Maximum", defuzz="Centroid 200", default="nan",
            lock_prev="false", y_terms=MAMDANI_TERMS, tnorm="Minimum", snorm="Maximum", imp="Minimum",
            activation="General", block2="true")
CASES = (
    [dict(tnorm=t, imp=t) for t in ("AlgebraicProduct", "BoundedDifference", "DrasticProduct", "EinsteinProduct",
                                    "HamacherProduct", "NilpotentMinimum")]
    + [dict(snorm=s, agg=s) for s in ("AlgebraicSum", "BoundedSum", "DrasticSum", "EinsteinSum", "HamacherSum",
                                      "NilpotentMaximum", "NormalizedSum", "UnboundedSum")]
    + [dict(defuzz=d) for d in ("Bisector 200", "SmallestOfMaximum 200", "LargestOfMaximum 200",
                                "MeanOfMaximum 200", "Centroid")]
    + [dict(activation=a) for a in ("First 2 0.1", "Last 3 0.0", "Threshold >= 0.3", "Highest 2", "Lowest 3",
                                    "Proportional")]
    + [dict(y_terms=TSUKAMOTO_TERMS, agg="none", defuzz="WeightedAverage Tsukamoto"),
       dict(y_terms=TSUKAMOTO_TERMS, agg="Maximum", defuzz="WeightedSum"),
       dict(y_terms=SUGENO_TERMS, agg="none", defuzz="WeightedAverage TakagiSugeno"),
       dict(y_terms=SUGENO_TERMS, agg="AlgebraicSum", defuzz="WeightedSum"),
       dict(lock_in="true", lock_out="true", default="0.250", block2="false"),
       dict(lock_prev="true", activation="Threshold > 0.6")]
)


def _text(case: dict) -> str:
    return ENGINE.format(**(BASE | case))


def _checked(text: str):
    return next(iter(check_fuzzy(load_tree(*read_fll(text, "v.fll"), ("fuzzy",), text)).values()))


@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(str(v).split()[0] for v in c.values())[:60])
def test_engine_matches_pyfuzzylite(case):
    text = _text(case)
    rng = np.random.default_rng(7)
    X = rng.uniform(-0.1, 1.1, size=(60, 2))
    X[::13, 1] = np.nan
    engine = fl.FllImporter().from_string(text)
    want = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for row in X:
            engine.input_variable("a").value, engine.input_variable("b").value = row
            engine.process()
            # .item(): pyfuzzylite 8 keeps a value of shape (1,) here, which numpy 2 refuses to float()
            want.append([np.asarray(engine.output_variable(n).value).item() for n in ("y", "z")])
    want = np.array(want)
    checked = _checked(text)
    got = compile_fl(checked).evaluate(X)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)
    ref = FlReference(checked)
    np.testing.assert_allclose([ref.process(row) for row in X], want, rtol=1e-9, atol=1e-12)
    # the writer keeps every setting: its text reads back to the same engine
    assert _checked(write_fll(checked.name, checked.system, ())).system == checked.system


def test_function_term_runs_through_checked_byte_code():
    text = _text({}).replace("max(0, 1 - fabs(x - 0.5) * 2) * lt(a, 0.9)", "sin(x) + os")
    from fddcli.errors import SpecError

    with pytest.raises(SpecError) as exc:
        compile_fl(_checked(text))
    assert "os" in exc.value.issues[0].message and exc.value.issues[0].code.startswith("E6")


def test_rule_needing_a_missing_connective_is_a_spec_error():
    from fddcli.errors import SpecError

    with pytest.raises(SpecError) as exc:
        compile_fl(_checked(_text({"tnorm": "none"})))
    assert exc.value.issues[0].code == "E410" and "no conjunction" in exc.value.issues[0].message
