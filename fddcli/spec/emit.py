"""The one YAML writer of fdd's generated specs (monitor, observer, fuzzy rules, diagnoser).

Hand-rolled rather than ``yaml.dump`` so the bytes are stable and nothing is
written that fdd's loader reads differently: strings that could be taken for
numbers, booleans or nulls are quoted, and numbers never use an exponent
YAML would read as a string. Every writer builds its lines from these
pieces; :func:`document` joins them.
"""
from __future__ import annotations

import json
import re

_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
_RESERVED = {"true", "false", "null", "yes", "no", "on", "off", "y", "n", "nan", "inf"}


def quoted(s: str, ascii_only: bool = True) -> str:
    """A double-quoted YAML string (JSON's escapes; ``ascii_only`` writes \\u escapes)."""
    return json.dumps(s, ensure_ascii=ascii_only)


def word(s: str) -> str:
    """A string plain when it is an identifier YAML cannot mistake, else double-quoted."""
    if _PLAIN.match(s) and s.lower() not in _RESERVED:
        return s
    return quoted(s, ascii_only=False)


def exact(v: float) -> str:
    """A float that reads back to the same bits (shortest repr)."""
    return repr(float(v))


def short(v: float) -> str:
    """Shortest round-tripping text; integers without '.0'."""
    from ..rules.format import format_number

    return format_number(v)


def fixed(v: float, digits: int = 8) -> str:
    """``digits`` significant digits, never an exponent."""
    import numpy as np

    text = np.format_float_positional(float(v), precision=digits, unique=False, fractional=False, trim="-")
    return "0" if text in ("-0", "0.") else text


def flow(items, fmt=str) -> str:
    """A flow sequence ``[a, b, c]`` of ``fmt(item)``."""
    return "[" + ", ".join(fmt(v) for v in items) + "]"


def header(kind: str, *, version: bool = False, name: str | None = None) -> list[str]:
    """The first lines of an fdd spec: ``fdd: 1``, ``kind:``, then ``fdd_version:`` or ``name:``."""
    lines = ["fdd: 1", f"kind: {kind}"]
    if version:
        from .. import __version__

        lines.append(f"fdd_version: {quoted(__version__)}")
    if name is not None:
        lines.append(f"name: {name}")
    return lines


def document(lines: list[str]) -> str:
    """The text of a document: its lines, each ending in a newline."""
    return "\n".join(lines) + "\n"
