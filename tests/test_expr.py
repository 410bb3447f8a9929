"""The safe expression language: parser, errors with offsets, compiled code == interpreter."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli import expr as E

SYMS = {"x": E.Symbol("x", 0), "y": E.Symbol("x", 1), "a": E.Symbol("p", 0), "t": E.Symbol("t")}


def compiled(text: str):
    return E.compile_vector([E.parse(text)], SYMS, ("t", "x", "p"), shape_from="x")


def run(text: str, x=1.5, y=-0.5, a=2.0, t=0.25) -> tuple[float, float, float]:
    """(interpreter, fast scalar path, numpy path) values of ``text``."""
    f = compiled(text)
    xs, ps = np.array([x, y]), np.array([a])
    ref = E.evaluate(E.parse(text), {"x": x, "y": y, "a": a, "t": t})
    return ref, float(f(t, xs, ps)[0]), float(f.vectorized(t, xs, ps)[0])


@pytest.mark.parametrize("text,value", [
    ("-2**2", -4.0), ("2**3**2", 512.0), ("2^3", 8.0), ("1 + 2*3", 7.0), ("(1 + 2)*3", 9.0),
    ("8/4/2", 1.0), ("x > 1", 1.0), ("x <= 1", 0.0), ("where(x > 1, 10, 20)", 10.0),
    ("min(3, x, 2)", 1.5), ("max(y, -1)", -0.5), ("clip(x, 0, 1)", 1.0), ("abs(y)", 0.5),
    ("sqrt(a*8)", 4.0), ("exp(0)", 1.0), ("log(exp(a))", 2.0), ("tanh(0)", 0.0),
    ("1.5e1", 15.0), (".5", 0.5), ("3.", 3.0), ("2E-1", 0.2), ("t*4", 1.0), ("+x", 1.5),
])
def test_values_and_precedence(text, value):
    ref, fast, vec = run(text)
    assert ref == pytest.approx(value)
    assert fast == pytest.approx(value)
    assert vec == pytest.approx(value)


def test_batch_on_the_last_axis():
    f = compiled("x*a + y")
    xs = np.array([[1.0, 2.0, 3.0], [10.0, 20.0, 30.0]])
    out = f(0.0, xs, np.array([2.0]))
    assert out.shape == (1, 3)
    np.testing.assert_allclose(out[0], [12.0, 24.0, 36.0])
    # parameters may be batched too (one parameter vector per sample)
    out = f(0.0, xs, np.array([[1.0, 2.0, 3.0]]))
    np.testing.assert_allclose(out[0], [11.0, 24.0, 39.0])


def test_domain_errors_fall_back_to_numpy_nan():
    f = compiled("sqrt(y)")
    with np.errstate(invalid="ignore"):
        assert math.isnan(f(0.0, np.array([1.0, -1.0]), np.array([0.0]))[0])
    g = compiled("1/(x - 1.5)")
    with np.errstate(divide="ignore"):
        assert g(0.0, np.array([1.5, 0.0]), np.array([0.0]))[0] == math.inf


@pytest.mark.parametrize("text,code,offset,message", [
    ("__import__('os')", "E604", 11, "strings are not allowed in an expression"),
    ("__import__(x)", "E603", 0, "unknown function '__import__'; expected one of sqrt, exp, log, sin, cos, "
                                 "tanh, abs, sign, min, max, clip, where"),
    ("x.real", "E604", 1, "attribute access is not allowed in an expression"),
    ("x[0]", "E604", 1, "indexing is not allowed in an expression"),
    ("sqr(x)", "E603", 0, "unknown function 'sqr' (did you mean 'sqrt'?); expected one of sqrt, exp, log, "
                          "sin, cos, tanh, abs, sign, min, max, clip, where"),
    ("sqrt(x, 2)", "E603", 0, "function 'sqrt' takes 1 argument, but found 2"),
    ("clip(x)", "E603", 0, "function 'clip' takes 3 arguments, but found 1"),
    ("max(x)", "E603", 0, "function 'max' takes at least 2 arguments, but found 1"),
    ("x +", "E601", 3, "expected a number, a name or '(', but found the end of the expression"),
    ("(x + 1", "E601", 6, "expected ')', but found the end of the expression"),
    ("x y", "E601", 2, "unexpected 'y' after a complete expression"),
    ("x = 1", "E601", 2, "unexpected '='; use '==' to compare"),
    ("0 < x < 1", "E601", 6, "chained comparisons are not allowed; combine them with where()"),
    ("1e+", "E601", 0, "malformed number '1e+': expected digits after the exponent"),
    ("2x", "E601", 0, "malformed number '2x'"),
    ("x $ 1", "E601", 2, "unexpected character '$'"),
    ("-" * 70 + "x", "E605", 64, "expression is nested too deeply: expected at most 64 levels"),
    ("(" * 70 + "x" + ")" * 70, "E605", 64, "expression is nested too deeply: expected at most 64 levels"),
])
def test_errors_carry_code_offset_and_text(text, code, offset, message):
    with pytest.raises(E.ExprError) as info:
        E.parse(text)
    assert (info.value.code, info.value.offset, info.value.message) == (code, offset, message)


def test_undeclared_names_with_suggestions():
    errs = E.check_names(E.parse("h1 + gama*h3"), ["h1", "h3", "gamma"])
    assert [(e.code, e.offset, e.message) for e in errs] == [
        ("E602", 5, "undeclared name 'gama' (did you mean 'gamma'?)")]


def test_length_bound():
    with pytest.raises(E.ExprError) as info:
        E.parse("x+" * 10001 + "x")
    assert info.value.code == "E605"


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="xya()+-*/^<>=!.,'\"_ 0123456789esqrtminax[]", max_size=40))
def test_parser_raises_only_its_own_error(text):
    try:
        tree = E.parse(text)
    except E.ExprError:
        return
    assert isinstance(tree, (E.Num, E.Name, E.Unary, E.Binary, E.Call))


_leaf = st.sampled_from(["x", "y", "a", "t", "0.5", "2", "3.25"])


def _combine(children):
    bin_ = st.tuples(children, st.sampled_from(["+", "-", "*"]), children).map(lambda p: f"({p[0]} {p[1]} {p[2]})")
    fn1 = st.tuples(st.sampled_from(["sin", "cos", "tanh", "abs"]), children).map(lambda p: f"{p[0]}({p[1]})")
    fn2 = st.tuples(st.sampled_from(["min", "max"]), children, children).map(lambda p: f"{p[0]}({p[1]}, {p[2]})")
    cmp = st.tuples(children, st.sampled_from(["<", ">=", "=="]), children, children, children).map(
        lambda p: f"where({p[0]} {p[1]} {p[2]}, {p[3]}, {p[4]})")
    safe = children.map(lambda c: f"sqrt(abs({c}))")
    return st.one_of(bin_, fn1, fn2, cmp, safe, children.map(lambda c: f"-{c}"))


@settings(max_examples=300, deadline=None)
@given(st.recursive(_leaf, _combine, max_leaves=12),
       st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3), st.floats(0, 5))
def test_compiled_code_equals_the_reference_interpreter(text, x, y, a, t):
    ref, fast, vec = run(text, x, y, a, t)
    assert fast == pytest.approx(ref, rel=1e-12, abs=1e-12)
    assert vec == pytest.approx(ref, rel=1e-12, abs=1e-12)
