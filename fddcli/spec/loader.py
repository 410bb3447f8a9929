"""YAML text -> plain Python tree plus a source map of 1-based spans.

PyYAML's traps (STYLE.md) are closed here, once for every spec kind:

* duplicate keys are an error (PyYAML silently keeps the last one);
* ``1e-3`` and ``1E5`` are floats (YAML 1.1 needs a dot, so PyYAML reads a string);
* ``on/off/yes/no/y/n`` stay strings, only ``true``/``false`` are booleans;
* ``017`` and ``0o17`` are not octal: a leading-zero integer is a plain decimal
  only when it is ``0``; other leading zeros are an error (ambiguous);
* dates and timestamps stay strings;
* ``.nan``/``.inf`` are rejected where a finite number is needed (schema level).

The tree is built from ``yaml.compose`` nodes, so each value's position is
known; ``SourceMap.span(path)`` gives the span of the value at a path of keys
and list indices, falling back to the nearest enclosing node.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import Issue, Span, SpecError, no_such_file
from ..files import MAX_SPEC_BYTES, input_problem
from ..source import SourceMap  # noqa: F401 (re-exported: spec.loader.SourceMap)

_INT = re.compile(r"[-+]?(0|[1-9][0-9_]*)$")
_LEADING_ZERO = re.compile(r"[-+]?0[0-9_]+$|[-+]?0o[0-7]+$")
_HEXBIN = re.compile(r"[-+]?0x[0-9a-fA-F_]+$|[-+]?0b[01_]+$")
_FLOAT = re.compile(
    r"[-+]?(([0-9][0-9_]*)?\.[0-9_]*|[0-9][0-9_]*)([eE][-+]?[0-9]+)?$"
)
_SPECIAL = {".inf": float("inf"), "+.inf": float("inf"), "-.inf": float("-inf"),
            ".nan": float("nan"), ".Inf": float("inf"), "-.Inf": float("-inf"),
            ".NaN": float("nan"), ".INF": float("inf"), "-.INF": float("-inf")}
_NULL = {"null", "Null", "NULL", "~", ""}
_BOOL = {"true": True, "True": True, "TRUE": True,
         "false": False, "False": False, "FALSE": False}


def _scalar(node, file: str):
    """Resolve a scalar node by fdd's rules (not YAML 1.1's)."""
    import yaml

    v = node.value
    if node.style in ("'", '"', "|", ">"):
        return v
    tag = node.tag
    if tag not in (None, "?", "!", yaml.resolver.BaseResolver.DEFAULT_SCALAR_TAG) and not tag.startswith(
        "tag:yaml.org,2002:"
    ):
        raise SpecError(Issue("E103", f"unsupported YAML tag '{tag}'", _node_span(node, file)))
    if v in _NULL:
        return None
    if v in _BOOL:
        return _BOOL[v]
    if _LEADING_ZERO.match(v):
        raise SpecError(Issue(
            "E104", f"ambiguous number '{v}': leading zeros are not allowed "
            f"(YAML 1.1 reads it as octal); write '{v.lstrip('+-0o') or '0'}' or quote it",
            _node_span(node, file)))
    if _INT.match(v):
        return int(v.replace("_", ""))
    if _HEXBIN.match(v):
        return int(v.replace("_", ""), 0)
    if _FLOAT.match(v) and any(ch.isdigit() for ch in v):
        return float(v.replace("_", ""))
    if v in _SPECIAL:
        return _SPECIAL[v]
    return v


def _node_span(node, file: str) -> Span:
    return Span(file, node.start_mark.line + 1, node.start_mark.column + 1)


#: deepest nesting of mappings and lists in a spec (the shipped specs need fewer than 10)
MAX_NESTING = 100
#: the tree built from a text of n characters may hold ALIAS_FACTOR·n + ALIAS_ALLOWANCE values; a value
#: written out takes at least one character, so only aliases ('*name') that expand too much reach it
ALIAS_FACTOR, ALIAS_ALLOWANCE = 10, 10_000


@dataclass
class _Budget:
    """What the tree built from a YAML node graph may still cost (aliases share nodes)."""

    limit: int
    left: int
    ancestors: set = field(default_factory=set)


def _build(node, file: str, path: tuple, smap: SourceMap, text_lines: list[str], budget: _Budget):
    import yaml

    budget.left -= 1
    if budget.left < 0:
        raise SpecError(Issue(
            "E114", f"aliases ('*name') expand the document to more than {budget.limit:,} values here; "
            "write the values out or use fewer aliases", _node_span(node, file)))
    if len(path) > MAX_NESTING:
        raise SpecError(Issue("E109", f"mappings and lists are nested too deeply: expected at most "
                                      f"{MAX_NESTING} levels", _node_span(node, file)))
    smap.spans[path] = _node_span(node, file)
    if isinstance(node, yaml.ScalarNode):
        smap.styles[path] = node.style or ""
        if node.style in ("|", ">"):
            # indentation of the block's first content line
            ln = node.start_mark.line + 1
            while ln < len(text_lines) and not text_lines[ln].strip():
                ln += 1
            if ln < len(text_lines):
                smap.styles[("__indent__",) + path] = len(text_lines[ln]) - len(text_lines[ln].lstrip(" "))
        return _scalar(node, file)
    if id(node) in budget.ancestors:
        raise SpecError(Issue("E114", "recursive alias: this anchored value contains an alias ('*name') "
                                      "of itself", _node_span(node, file)))
    budget.ancestors.add(id(node))
    try:
        return _build_collection(node, file, path, smap, text_lines, budget)
    finally:
        budget.ancestors.discard(id(node))


def _build_collection(node, file: str, path: tuple, smap: SourceMap, text_lines: list[str], budget: _Budget):
    import yaml

    if isinstance(node, yaml.SequenceNode):
        return [_build(n, file, path + (i,), smap, text_lines, budget) for i, n in enumerate(node.value)]
    if isinstance(node, yaml.MappingNode):
        out: dict = {}
        seen: dict = {}
        for knode, vnode in node.value:
            if not isinstance(knode, yaml.ScalarNode):
                raise SpecError(Issue("E105", "mapping keys must be plain strings", _node_span(knode, file)))
            key = knode.value if knode.style else _scalar(knode, file)
            if knode.value == "<<":
                raise SpecError(Issue("E106", "YAML merge keys ('<<') are not supported", _node_span(knode, file)))
            if key in seen:
                first = seen[key]
                raise SpecError(Issue(
                    "E102", f"duplicate key '{key}' (first defined at line {first.line}); "
                    "each key may appear once", _node_span(knode, file)))
            seen[key] = _node_span(knode, file)
            smap.key_spans[path + (key,)] = seen[key]
            out[key] = _build(vnode, file, path + (key,), smap, text_lines, budget)
        return out
    raise SpecError(Issue("E103", "unsupported YAML node", _node_span(node, file)))  # pragma: no cover


def read_text(path: str | Path, display: str | None = None) -> str:
    """Read a spec file as UTF-8, turning I/O and decoding failures into spec errors."""
    name = display or str(path)
    why = input_problem(path, MAX_SPEC_BYTES)
    if why is not None:
        raise SpecError(Issue("E108", f"cannot read '{name}': {why}", Span(name, 1, 1)))
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        hint = no_such_file(str(path)).message[len("no such file"):]
        raise SpecError(Issue("E100", f"no such file '{name}'{hint}", Span(name, 1, 1))) from None
    except OSError as exc:
        raise SpecError(Issue("E100", f"cannot read '{name}': {exc.strerror}", Span(name, 1, 1))) from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise SpecError(Issue("E101", "the file is not valid UTF-8 text", Span(name, line, col))) from None


def _nesting_error(text: str, file: str) -> None:
    """Raise E109 at the first mapping or list nested deeper than :data:`MAX_NESTING`.

    The event parser keeps its own stack (no recursion), so this works where
    composing the node tree ran out of stack. It returns when the text is
    nested less deeply (or is invalid YAML before that point).
    """
    import yaml

    depth = 0
    try:
        # PyYAML's own parser: libyaml's scanner reads ahead and fails at its own depth limit first
        for ev in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                depth += 1
                if depth > MAX_NESTING:
                    raise SpecError(Issue("E109", f"mappings and lists are nested too deeply: expected at most "
                                                  f"{MAX_NESTING} levels", Span(file, ev.start_mark.line + 1,
                                                                                ev.start_mark.column + 1)))
            elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                depth -= 1
    except yaml.YAMLError:
        return


def load_yaml(text: str, file: str) -> tuple[object, SourceMap]:
    """Parse YAML text into a plain tree and its :class:`SourceMap`."""
    import yaml

    smap = SourceMap(file)
    try:
        # libyaml composes about 14x faster (the shipped helicopter rule spec:
        # 0.13 s against 1.9 s); on an error, PyYAML's own parser re-reads the
        # text so that messages do not depend on whether libyaml is installed
        try:
            node = yaml.compose(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
        except yaml.YAMLError as exc:
            if "nesting depth" in str(exc):  # libyaml stops at 1,000 levels; say where 100 are passed
                _nesting_error(text, file)
            node = yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        # PyYAML's own composer recurses once per level: find the level that is too deep
        _nesting_error(text, file)
        raise SpecError(Issue("E109", "mappings and lists are nested too deeply", Span(file, 1, 1))) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        span = Span(file, mark.line + 1, mark.column + 1) if mark else Span(file, 1, 1)
        problem = (exc.problem or "invalid YAML").strip()
        raise SpecError(Issue("E100", f"invalid YAML: {problem}", span)) from None
    except yaml.reader.ReaderError as exc:
        # a control character: the reader gives a character offset, not a line
        at = min(exc.position, len(text))
        line = text.count("\n", 0, at) + 1
        col = at - (text.rfind("\n", 0, at) + 1) + 1
        raise SpecError(Issue("E100", f"invalid YAML: unacceptable character #x{exc.character:04x} "
                                      "(a control character); remove it or quote it as an escape",
                              Span(file, line, col))) from None
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "invalid YAML"
        raise SpecError(Issue("E100", f"invalid YAML: {first}", Span(file, 1, 1))) from None
    if node is None:
        raise SpecError(Issue("E107", "the file is empty; expected a mapping starting with 'fdd: 1'", Span(file, 1, 1)))
    limit = ALIAS_ALLOWANCE + ALIAS_FACTOR * len(text)
    return _build(node, file, (), smap, text.splitlines(), _Budget(limit, limit)), smap


def load_file(path: str | Path, display: str | None = None) -> tuple[object, SourceMap]:
    """Read and parse a YAML spec file."""
    name = display or str(path)
    return load_yaml(read_text(path, name), name)
