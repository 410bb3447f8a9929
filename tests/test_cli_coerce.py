"""fddcli.cli.coerce: an option value coerced without pydantic is what typer's pydantic adapter gives."""
from __future__ import annotations

import math

import pytest
import typer
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("typer._coercion", reason="typer's pydantic coercion (fddcli.cli.coerce patches it) is newer")
from typer._coercion import build_runtime_param, resolve_type_descriptor  # noqa: E402
from typer.models import OptionInfo

from fddcli.cli.coerce import UNDECIDED, PlainParam, plain_value


def _adapter(annotation, low=None, high=None):
    info = OptionInfo(min=low, max=high)
    return build_runtime_param(resolve_type_descriptor(annotation, info)), info


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return math.copysign(1, a) == math.copysign(1, b) and (a == b or (a != a and b != b))
    return a == b and type(a) is type(b)


#: text an option may be given: decimal numbers and what typer (pydantic) reads or refuses beside them
NUMBER_TEXT = st.one_of(
    st.from_regex(r"\A-?[0-9]{1,4}(\.[0-9]{0,4})?([eE][-+]?[0-9]{1,3})?\Z"),
    st.sampled_from(["1_0", " 3", "3 ", "+3", "0x10", "inf", "-nan", "1e400", "", ".5", "5.", "1e-400", "007", "-0",
                     "-0.0", "abc", "3.0", "1e2", "١٢"]),
    st.integers(-10**20, 10**20).map(str),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
)


@settings(max_examples=300, deadline=None)
@given(text=NUMBER_TEXT, annotation=st.sampled_from([int, float, str]),
       low=st.sampled_from([None, 0, 1, 2]), high=st.sampled_from([None, 1, 1000]))
def test_plain_value_is_the_adapters_value(text, annotation, low, high):
    got = plain_value(annotation, text, low, high)
    runtime, _ = _adapter(annotation, low, high)
    try:
        want = runtime._coerce_value(text, param=None, ctx=None)
    except (typer.BadParameter, Exception):  # refused by typer: plain_value must not decide it
        assert got is UNDECIDED
        return
    assert got is UNDECIDED or _same(got, want), (text, got, want)


@pytest.mark.parametrize("annotation, value", [(int, 65536), (int, 0), (float, 0.99), (float, -0.0), (float, 1e300),
                                               (str, "auto"), (bool, True), (bool, False), (list[str], ("a", "b"))])
def test_defaults_pass_as_typer_passes_them(annotation, value):
    runtime, _ = _adapter(annotation)
    assert _same(plain_value(annotation, value), runtime._coerce_value(value, param=None, ctx=None))


def test_a_refused_value_gets_typers_own_message():
    """``--chunk-rows 0`` (min 1): PlainParam hands it to typer's adapter, which refuses it as before."""
    runtime, info = _adapter(int, 1)
    descriptor = resolve_type_descriptor(int, info)
    plain = PlainParam(parameter_info=info, annotation=int, descriptor=descriptor)
    with pytest.raises(typer.BadParameter) as ours:
        plain._coerce_value("0", param=None, ctx=None)
    with pytest.raises(typer.BadParameter) as theirs:
        runtime._coerce_value("0", param=None, ctx=None)
    assert ours.value.message == theirs.value.message
    assert plain._coerce_value("12", param=None, ctx=None) == 12


def test_every_option_of_fdd_is_of_a_plain_type():
    """The option types plain_value decides (others would still work, through typer's adapter)."""
    from fddcli.cli import app

    app.load_commands(None)
    root = app._click_command()

    def params(cmd):
        yield from cmd.params
        for sub in getattr(cmd, "commands", {}).values():
            yield from params(sub)

    kinds = set()
    for p in params(root):
        d = p.type_descriptor
        assert d.file_annotation is None and d.parameter_info.parser is None and not d.parameter_info.clamp, p.name
        kinds.add(repr(d.annotation))
    assert kinds <= {repr(t) for t in (str, bool, int, float, list[str])}, kinds
