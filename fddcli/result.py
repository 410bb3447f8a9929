"""Frozen result models: one definition gives the ``--json`` document and its JSON Schema.

Every algorithm returns its result as one of these, defined beside it
(``fddcli.estimate.results``, ``fddcli.des.results``); :mod:`fddcli.api.results` gathers them
per command. A root leaf (standard library only), so that every layer defines its results without
importing the API, and so that a command's result costs no pydantic import (the spec models' library):
the specs need validation, a result only a document and its schema.

A result model is a frozen dataclass whose fields, in order, are the keys of
the document a command prints with ``--json``. :meth:`Result.to_dict` builds
that document; :func:`json_schema` derives the JSON Schema (draft 2020-12)
from the same type hints, so the two cannot drift apart. Fields declared with
``meta(json=False)`` (arrays over time, loaded objects) stay on the Python
object only.

Type hints understood: ``str``, ``int``, ``float``, ``bool``, ``None``,
``Literal[...]``, ``X | None``, ``list[X]``, ``tuple[X, ...]``, ``dict[str, X]``,
``dict`` / ``Any`` (an open object / anything) and nested result models.
"""
from __future__ import annotations

import dataclasses
import math
import sys
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union, get_args, get_origin

DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: keyword arguments of :func:`meta` that are copied into the field's schema
_SCHEMA_KEYS = ("description", "minimum", "maximum", "pattern", "schema")


class _Absent:
    """The value of an optional key that a document leaves out."""

    def __repr__(self) -> str:
        return "ABSENT"


ABSENT: Any = _Absent()


def meta(*, json: bool = True, required: bool = True, key: str | None = None, default=dataclasses.MISSING,
         **schema) -> Any:
    """A dataclass field with schema keywords (``description``, ``minimum``, ``maximum``, ``pattern``).

    ``json=False`` keeps the field out of :meth:`Result.to_dict` and the schema;
    ``required=False`` makes the key optional: it defaults to :data:`ABSENT` and is
    left out of the document while it is; ``schema={...}`` replaces the schema
    derived from the type hint; ``key`` names the document key when it is not
    a Python identifier (``from``).
    """
    unknown = set(schema) - set(_SCHEMA_KEYS)
    if unknown:
        raise TypeError(f"unknown schema keyword(s) {sorted(unknown)}")
    if not required and default is dataclasses.MISSING:
        default = ABSENT
    kw = {} if default is dataclasses.MISSING else {"default": default}
    return dataclasses.field(metadata={"json": json, "required": required, "key": key, **schema}, **kw)


#: the frozen, keyword-only dataclass every result model is
result = dataclass(frozen=True, kw_only=True, eq=False)


def unit(**kw):
    """A field holding a degree or level in [0, 1]."""
    return meta(minimum=0, maximum=1, **kw)


def _key(f) -> str:
    return f.metadata.get("key") or f.name


class Result:
    """Base of the result models (frozen dataclasses): ``to_dict`` and ``schema``."""

    def to_dict(self) -> dict:
        """The ``--json`` document: the JSON fields in declaration order, nested models as dicts."""
        return {_key(f): _plain(v) for f in dataclasses.fields(self)
                if f.metadata.get("json", True) and (v := getattr(self, f.name)) is not ABSENT}

    @classmethod
    def schema(cls) -> dict:
        """The JSON Schema of :meth:`to_dict` (generated from the type hints)."""
        return json_schema(cls)


def _plain(value):
    """A JSON-ready copy: models to dicts, tuples to lists, numpy scalars to Python numbers."""
    if isinstance(value, Result):
        return value.to_dict()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (str, bool, int, float)) or value is None:
        return value
    item = getattr(value, "item", None)  # a numpy scalar
    if callable(item):
        return item()
    raise TypeError(f"cannot put a {type(value).__name__} into a JSON document")


_PRIMITIVES = {str: "string", int: "integer", float: "number", bool: "boolean", type(None): "null"}


def _hint_schema(hint) -> dict:
    if hint in _PRIMITIVES:
        return {"type": _PRIMITIVES[hint]}
    if hint is Any:
        return {}
    if hint is dict:
        return {"type": "object"}
    if isinstance(hint, type) and issubclass(hint, Result):
        return _model_schema(hint)
    origin, args = get_origin(hint), get_args(hint)
    if origin is Literal:
        return {"const": args[0]} if len(args) == 1 else {"enum": list(args)}
    if origin in (Union, types.UnionType):
        rest = [a for a in args if a is not type(None)]
        if len(rest) == len(args):
            return {"anyOf": [_hint_schema(a) for a in args]}
        if len(rest) == 1 and rest[0] in _PRIMITIVES:
            return {"type": [_PRIMITIVES[rest[0]], "null"]}
        if len(rest) == 1 and rest[0] is dict:
            return {"type": ["object", "null"]}
        return {"anyOf": [{"type": "null"}, *(_hint_schema(a) for a in rest)]}
    if origin in (list, tuple):
        item = args[0] if args else Any
        return {"type": "array", "items": _hint_schema(item)} if item is not Any else {"type": "array"}
    if origin is dict:
        return {"type": "object", "additionalProperties": _hint_schema(args[1])}
    raise TypeError(f"no JSON Schema for the type hint {hint!r}")


def _json_hints(cls) -> dict:
    """The type hints of the JSON fields of ``cls``, each evaluated in the module of the class declaring it.

    Only the JSON fields' hints are evaluated: the others may name types their module imports for type
    checking only (``numpy`` arrays, an automaton), which ``fdd --help`` never loads.
    """
    json = {f.name for f in dataclasses.fields(cls) if f.metadata.get("json", True)}
    hints: dict = {}
    for owner in reversed(cls.__mro__):
        own = {n: h for n, h in owner.__dict__.get("__annotations__", {}).items() if n in json}
        hints.update(typing.get_type_hints(types.SimpleNamespace(__annotations__=own),
                                           vars(sys.modules[owner.__module__])))
    return hints


def _model_schema(cls) -> dict:
    hints = _json_hints(cls)
    props, required = {}, []
    for f in dataclasses.fields(cls):
        if not f.metadata.get("json", True):
            continue
        s = dict(f.metadata["schema"]) if "schema" in f.metadata else _hint_schema(hints[f.name])
        s.update({k: f.metadata[k] for k in _SCHEMA_KEYS if k in f.metadata and k != "schema"})
        props[_key(f)] = s
        if f.metadata.get("required", True):
            required.append(_key(f))
    return {"type": "object", "required": required, "properties": props, "additionalProperties": False}


def json_schema(*models: type, title: str | None = None, description: str | None = None) -> dict:
    """A stand-alone JSON Schema of one model, or of exactly one of several (``oneOf``).

    The description defaults to the first paragraph of the (first) model's docstring.
    """
    head: dict = {"$schema": DIALECT}
    if title is not None:
        head["title"] = title
    doc = description
    if doc is None:
        doc = " ".join((models[0].__doc__ or "").strip().split("\n\n", 1)[0].split())
    if doc:
        head["description"] = doc
    if len(models) == 1:
        return head | _model_schema(models[0])
    return head | {"type": "object", "oneOf": [_model_schema(m) for m in models]}


# --- a validator for the subset of JSON Schema the generated schemas use (tests run it on real output) ---

_TYPES: dict[str, tuple[type, ...]] = {
    "object": (dict,), "array": (list,), "string": (str,), "boolean": (bool,),
    "integer": (int,), "number": (int, float), "null": (type(None),),
}


def _is(value, name: str) -> bool:
    if name in ("integer", "number") and isinstance(value, bool):
        return False
    return isinstance(value, _TYPES[name])


def schema_errors(document, schema: dict, where: str = "$") -> list[str]:
    """Where ``document`` breaks ``schema``, one message per violation (empty if valid).

    Understands ``type``, ``enum``, ``const``, ``properties``, ``required``,
    ``additionalProperties``, ``items``, ``minimum``, ``maximum``, ``pattern``,
    ``anyOf`` and ``oneOf``: what the generated schemas use.

    Parameters
    ----------
    document : object
        A parsed JSON document.
    schema : dict
        A JSON Schema.
    where : str
        The JSON path of ``document`` used in the messages.
    """
    import re

    errs: list[str] = []
    types = schema.get("type")
    if types is not None:
        names = [types] if isinstance(types, str) else list(types)
        if not any(_is(document, t) for t in names):
            return [f"{where}: expected {' or '.join(names)}, but found {type(document).__name__}"]
    if "enum" in schema and document not in schema["enum"]:
        errs.append(f"{where}: expected one of {schema['enum']}, but found {document!r}")
    if "const" in schema and document != schema["const"]:
        errs.append(f"{where}: expected {schema['const']!r}, but found {document!r}")
    if isinstance(document, (int, float)) and not isinstance(document, bool):
        if "minimum" in schema and document < schema["minimum"]:
            errs.append(f"{where}: expected at least {schema['minimum']}, but found {document}")
        if "maximum" in schema and document > schema["maximum"]:
            errs.append(f"{where}: expected at most {schema['maximum']}, but found {document}")
    if isinstance(document, str) and "pattern" in schema and not re.search(schema["pattern"], document):
        errs.append(f"{where}: {document!r} does not match {schema['pattern']!r}")
    if isinstance(document, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", []):
            if key not in document:
                errs.append(f"{where}: missing key '{key}'")
        extra = schema.get("additionalProperties", True)
        for key, value in document.items():
            if key in props:
                errs.extend(schema_errors(value, props[key], f"{where}.{key}"))
            elif extra is False:
                errs.append(f"{where}: unexpected key '{key}'")
            elif isinstance(extra, dict):
                errs.extend(schema_errors(value, extra, f"{where}.{key}"))
    if isinstance(document, list) and "items" in schema:
        for i, item in enumerate(document):
            errs.extend(schema_errors(item, schema["items"], f"{where}[{i}]"))
    if "anyOf" in schema and all(schema_errors(document, s, where) for s in schema["anyOf"]):
        errs.append(f"{where}: matches none of the alternatives")
    if "oneOf" in schema:
        matches = sum(not schema_errors(document, s, where) for s in schema["oneOf"])
        if matches != 1:
            errs.append(f"{where}: expected exactly one alternative to match, but {matches} do")
    return errs


def finite(value):
    """NaN and infinities as None (JSON has no NaN); everything else unchanged, recursively."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    return value
