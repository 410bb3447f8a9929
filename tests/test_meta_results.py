"""Every result is set whole by the code that builds it (issue 30, finding 2).

The drift these hold against: ``evaluate_stream`` once built its ``Evaluation`` without ``semantics``,
whose default ``"matlab"`` then told ``fdd eval`` that every rule base had MATLAB semantics, so its
fuzzylite warning could never fire, and no test noticed. Two checks close that door:

* no field of a result model has a default, except a one-value ``Literal`` (``version``, ``method``:
  a constant, not a value to compute) and an optional document key (absent until set): a path that
  forgets a field is then a TypeError on every run, not a silent default;
* each command with a streamed and a one-pass path gets the same result from both, field by field,
  non-JSON fields included (only the arrays over time that a stream does not keep are None there).
"""
from __future__ import annotations

import dataclasses
from typing import Literal, get_args

import numpy as np
import pytest

from fddcli.result import ABSENT, Result

#: "module.Class.field" -> why it still has a default; the test fails on a new one and on a fixed one left here
PENDING: dict[str, str] = {
    "fddcli.api.tune.Tuning.tuned_system": "fdd rules tune's result (api/tune.py), not moved yet",
    "fddcli.api.tune.Tuning.resolved": "fdd rules tune's result (api/tune.py), not moved yet",
    "fddcli.api.tune.Tuning.spec": "fdd rules tune's result (api/tune.py), not moved yet",
    "fddcli.api.tune.DiagnoserTuningDoc.extraction": "fdd diagnoser tune's result (api/tune.py), not moved yet",
    "fddcli.api.tune.DiagnoserTuningDoc.training": "fdd diagnoser tune's result (api/tune.py), not moved yet",
}


def _models() -> list[type]:
    """Every result model a command's document is made of: the registered ones and the models nested in them."""
    from fddcli.api import results
    from fddcli.result import _json_hints

    seen: dict[type, None] = {}

    def hints(h):
        yield h
        for a in get_args(h):
            yield from hints(a)

    def visit(cls):
        if cls in seen:
            return
        seen[cls] = None
        for h in _json_hints(cls).values():
            for t in hints(h):
                if isinstance(t, type) and issubclass(t, Result):
                    visit(t)

    for models in results.models().values():
        for m in models:
            visit(m)
    return list(seen)


def _constant(cls, f) -> bool:
    """A one-value Literal field (its default is the only value it can have)."""
    ann = f.type if isinstance(f.type, str) else repr(f.type)
    return ann.startswith("Literal[") and "," not in ann


def _defaults() -> dict[str, object]:
    out = {}
    for cls in _models():
        for f in dataclasses.fields(cls):
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                continue
            if f.default is ABSENT or _constant(cls, f):
                continue
            out[f"{cls.__module__}.{cls.__qualname__}.{f.name}"] = f.default
    return out


def test_the_walk_reaches_the_results_of_every_area():
    names = {f"{m.__module__}.{m.__qualname__}" for m in _models()}
    assert {"fddcli.estimate.results.Identification", "fddcli.estimate.results.NoiseLevel",
            "fddcli.des.results.Verdict", "fddcli.des.results.DelayWitness", "fddcli.des.results.Abstraction",
            "fddcli.api.results.Evaluation", "fddcli.diagnose.results.Diagnosis"} <= names
    assert len(names) >= 70


def test_no_result_field_has_a_default_but_constants_and_optional_keys():
    found = _defaults()
    new = sorted(k for k in found if k not in PENDING)
    assert not new, ("result fields with a default a path can silently keep (give every path the value, or "
                     f"make the key optional with meta(required=False)): {new}")
    fixed = sorted(k for k in PENDING if k not in found)
    assert not fixed, f"no longer defaulted: remove from PENDING: {fixed}"


def test_the_rule_catches_the_semantics_drift():
    """The field as it was when evaluate_stream drifted: the rule names it."""
    from fddcli.result import meta, result

    @result
    class Evaluation(Result):
        version: Literal[1] = 1
        samples: int
        semantics: str = meta(json=False, default="matlab")
        note: str = meta(required=False)

    flagged = [f.name for f in dataclasses.fields(Evaluation)
               if f.default not in (dataclasses.MISSING, ABSENT) and not _constant(Evaluation, f)]
    assert flagged == ["semantics"]
    with pytest.raises(TypeError):  # without the default, a path that forgets it cannot build the result
        result(type("Evaluation", (Result,), {"__annotations__": {"samples": "int", "semantics": "str"}}))(
            samples=1)


def _same_fields(one, streamed, arrays: tuple[str, ...]):
    """Every field equal between the one-pass and the streamed result, ``arrays`` None in the stream."""
    from fddcli.result import finite

    assert type(one) is type(streamed)
    assert finite(one.to_dict()) == finite(streamed.to_dict())  # NaN as null, as the document prints it
    for f in dataclasses.fields(one):
        a, b = getattr(one, f.name), getattr(streamed, f.name)
        if f.name in arrays:
            assert a is not None and b is None, f.name
        elif not f.metadata.get("json", True):
            assert type(a) is type(b) and (a == b if not isinstance(a, np.ndarray) else np.array_equal(a, b, equal_nan=True)), \
                (f.name, a, b)


FLL = ("Engine: one\nInputVariable: x\n  enabled: true\n  range: 0.000 1.000\n"
       "  term: low Ramp 0.500 0.000\n  term: high Ramp 0.500 1.000\n"
       "OutputVariable: y\n  enabled: true\n  range: 0.000 1.000\n  aggregation: Maximum\n"
       "  defuzzifier: Centroid 100\n  default: nan\n  term: small Triangle 0.000 0.250 0.500\n"
       "RuleBlock: rb\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
       "  implication: Minimum\n  activation: General\n  rule: if x is low then y is small\n")


@pytest.mark.parametrize("engine", ["matlab", "fuzzylite"])
def test_eval_streamed_and_one_pass_set_the_same_fields(engine, tmp_path):
    import fddcli.api as fdd

    if engine == "fuzzylite":
        rules = tmp_path / "one.fll"
        rules.write_text(FLL)
        data = tmp_path / "x.csv"
        data.write_text("x\n0.1\n0.9\n0.2\n1.0\n")
    else:
        rules, data = "specs/motor_winding.yaml", "data/motor_residuals.csv"
    one = fdd.evaluate(str(rules), str(data))
    streamed = fdd.evaluate(str(rules), str(data), False)
    assert one.semantics == streamed.semantics == engine
    _same_fields(one, streamed, ("X", "Y"))


def test_observability_streamed_and_one_pass_set_the_same_fields(tmp_path):
    import fddcli.api as fdd

    states = tmp_path / "q.csv"
    rng = np.random.default_rng(5)
    q = rng.uniform(size=(40, 3))
    q[7] = 0.0  # an undefined row
    states.write_text("time,a,b,c\n" + "".join(f"{i},{r[0]},{r[1]},{r[2]}\n" for i, r in enumerate(q)))
    one = fdd.observability(str(states), threshold=0.7, empty="nan")
    streamed = fdd.observability(str(states), False, threshold=0.7, empty="nan", chunk_rows=16)
    assert one.undefined_rows == [9] and one.below_threshold > 0
    _same_fields(one, streamed, ("fo", "table"))


@pytest.mark.parametrize("kind", ["fdes", "fdeds"])
def test_diagnose_streamed_and_one_pass_set_the_same_fields(kind, tmp_path):
    import fddcli.api as fdd

    rules, data = "specs/motor_winding.yaml", "data/motor_residuals.csv"
    one = fdd.diagnose(rules, data, kind=kind)
    streamed = fdd.diagnose(rules, data, str(tmp_path / "d.csv"), kind=kind, chunk_rows=7)
    assert bool(one.faults) == (kind == "fdes") and one.degrees.shape == (50, 2)
    _same_fields(one, streamed, ("time", "degrees", "alarms", "gate"))
