"""Frozen pydantic base model and the schema-validation step.

``validate`` turns pydantic's errors into :class:`~fddcli.errors.Issue` lines
at the YAML position of the offending value, collecting all of them.
"""
from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError, ValidationInfo, field_validator

from ..errors import Issue, SpecError, did_you_mean
from .loader import SourceMap


class SpecModel(BaseModel):
    """Base of every spec model: immutable, unknown keys rejected."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=False)

    @field_validator("*", mode="after")
    @classmethod
    def _no_nan(cls, v, info: ValidationInfo):
        # '.nan' compares false with every bound, so a NaN limit or value would pass every
        # later check unnoticed; a number field that is NaN is refused here (mappings and
        # lists of numbers are checked by the models that hold them)
        if isinstance(v, float) and math.isnan(v):
            raise ValueError(f"'{info.field_name}' must be a number, but found '.nan'")
        return v


def _describe(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"'{str(value).lower()}'"
    if isinstance(value, (dict,)):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    text = str(value)
    if "\n" in text.strip() or len(text) > 60:
        # one line per message: a block of text is shown by its start
        return f"'{text.strip().splitlines()[0][:40]}…'" if text.strip() else "''"
    return f"'{text.strip() if chr(10) in text else text}'"


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the model reached by ``loc`` (best effort, for did-you-mean)."""
    import typing

    cur: Any = model
    in_container = False  # the previous step entered a dict/list of models
    for part in loc:
        if isinstance(part, int) or cur is None:
            in_container = False
            continue
        fields = getattr(cur, "model_fields", None)
        if not fields or part not in fields:
            if in_container:
                in_container = False
                continue
            return []
        ann = fields[part].annotation
        in_container = typing.get_origin(ann) in (dict, list, tuple) or any(
            typing.get_origin(a) in (dict, list) for a in typing.get_args(ann))
        cur = _first_model(ann)
    if cur is None or not hasattr(cur, "model_fields"):
        return []
    return [f.alias or n for n, f in cur.model_fields.items()]


def _first_model(ann):
    import typing

    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return ann
    for arg in typing.get_args(ann):
        m = _first_model(arg)
        if m is not None:
            return m
    return None


def issues_from_validation(exc: ValidationError, smap: SourceMap, model: type[BaseModel],
                           prefix: tuple = ()) -> list[Issue]:
    """Translate a pydantic ``ValidationError`` into positioned issues."""
    out: list[Issue] = []
    seen: set = set()
    for err in exc.errors(include_url=False):
        # pydantic inserts union-member / tagged-union names into loc; drop non-data parts
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-")))
        loc = _data_loc(loc, smap, prefix)
        full = prefix + loc
        typ = err["type"]
        where = ".".join(str(p) for p in full) or "document"
        if typ == "extra_forbidden":
            key = full[-1]
            hint = did_you_mean(str(key), _allowed_keys(model, loc[:-1]))
            allowed = _allowed_keys(model, loc[:-1])
            exp = f"; expected one of {', '.join(repr(a) for a in allowed)}" if allowed and not hint else ""
            issue = Issue("E201", f"unknown key '{key}'{hint}{exp}", smap.key_span(full))
        elif typ == "missing":
            issue = Issue("E202", f"missing required key '{full[-1]}' in '{'.'.join(map(str, full[:-1])) or 'document'}'",
                          smap.span(full[:-1]))
        elif typ in ("value_error", "assertion_error"):
            msg = err["msg"].removeprefix("Value error, ")
            issue = Issue("E204", msg, smap.span(full))
        elif typ == "literal_error":
            exp = err.get("ctx", {}).get("expected", "")
            issue = Issue("E203", f"'{where}' must be one of {exp}, but found {_describe(err.get('input'))}",
                          smap.span(full))
        else:
            msg = err["msg"][0].lower() + err["msg"][1:]
            issue = Issue("E203", f"'{where}': {msg}, but found {_describe(err.get('input'))}", smap.span(full))
        key = (issue.code, issue.span, issue.message)
        if key not in seen:
            seen.add(key)
            out.append(issue)
    return out


def _data_loc(loc: tuple, smap: SourceMap, prefix: tuple) -> tuple:
    """Drop the union-member tags pydantic inserts into ``loc`` (they are not data keys).

    A string part that is neither in the data nor the last element (a missing
    or unknown key) is such a tag.
    """
    out: tuple = ()
    for i, p in enumerate(loc):
        cand = prefix + out + (p,)
        last = i == len(loc) - 1
        if isinstance(p, str) and not last and cand not in smap.spans:
            continue
        out += (p,)
    return out


def validate(model: type[SpecModel], tree: Any, smap: SourceMap, prefix: tuple = ()) -> SpecModel:
    """Validate ``tree`` against ``model``; raise :class:`SpecError` with every issue."""
    try:
        return model.model_validate(tree)
    except ValidationError as exc:
        raise SpecError(issues_from_validation(exc, smap, model, prefix)) from None
