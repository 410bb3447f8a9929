"""Option values coerced without pydantic where the value is plainly of its type.

typer checks and converts every option value through a pydantic ``TypeAdapter``, which it builds
the first time the option is parsed: importing pydantic's validators and building the adapters of
one command costs about 0.1 CPU-s, more than many commands compute (``fdd observability`` uses
no other pydantic). fdd's options are only ``str``, ``int``, ``float``, ``bool`` and lists of
``str`` (``tests/test_cli_coerce.py`` checks it), and for a value that is already of its type (a
default) or a plain decimal number, the adapter returns what :func:`plain_value` returns
(``tests/test_cli_coerce.py`` compares the two on generated values). Every other value
(``--seed 1_0``, ``--alpha inf``, a value outside an option's range) goes to typer's own adapter,
so it is accepted or refused, with typer's message, exactly as before.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from typer._coercion import RuntimeParam, build_runtime_param

_INT = re.compile(r"-?(?:0|[1-9][0-9]{0,17})")
_FLOAT = re.compile(r"-?(?:0|[1-9][0-9]{0,17})(?:\.[0-9]{1,20})?(?:[eE]-?[0-9]{1,2})?")

#: the value :func:`plain_value` cannot decide (typer's adapter does)
UNDECIDED = object()


def plain_value(annotation, value, low=None, high=None):
    """``value`` as typer's adapter for ``annotation`` returns it, or :data:`UNDECIDED`.

    ``low``/``high`` are the option's ``min``/``max`` (typer's range, not clamped).
    """
    if annotation is str or annotation is bool:
        return value if type(value) is annotation else UNDECIDED
    if annotation == list[str]:
        return list(value) if all(type(v) is str for v in value) else UNDECIDED
    if annotation is int:
        if type(value) is str and _INT.fullmatch(value):
            value = int(value)
        elif type(value) is not int:
            return UNDECIDED
    elif annotation is float:
        if type(value) is str and _FLOAT.fullmatch(value):
            value = float(value)
        elif type(value) is not float:
            return UNDECIDED
        if not math.isfinite(value):
            return UNDECIDED
    else:
        return UNDECIDED
    if (low is not None and value < low) or (high is not None and value > high):
        return UNDECIDED
    return value


@dataclass(frozen=True)
class PlainParam(RuntimeParam):
    """typer's runtime coercion of one option: :func:`plain_value`, else typer's adapter (built then)."""

    descriptor: object = None

    def _coerce_value(self, value, param, ctx):
        info = self.descriptor.parameter_info
        if not info.clamp and info.parser is None and self.descriptor.file_annotation is None:
            got = plain_value(self.descriptor.annotation, value, info.min, info.max)
            if got is not UNDECIDED:
                return got
        return build_runtime_param(self.descriptor)._coerce_value(value, param=param, ctx=ctx)


def _runtime_param(self) -> RuntimeParam:
    """typer's ``_TyperParameter.get_runtime_param``, building a :class:`PlainParam`."""
    if self._runtime_param is None:
        d = self.type_descriptor
        self._runtime_param = PlainParam(parameter_info=d.parameter_info, annotation=d.annotation, descriptor=d)
    return self._runtime_param


def plain_coercion() -> None:
    """Have every typer parameter (click's help options too, made when asked for) coerce by :class:`PlainParam`."""
    from typer.core import _TyperParameter

    _TyperParameter.get_runtime_param = _runtime_param
