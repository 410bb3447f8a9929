"""Source positions of a loaded document: the map from value paths to spans.

A leaf module (stdlib and :mod:`fddcli.errors` only) so that the YAML loader
(:mod:`fddcli.spec.loader`) and the .fis/.fll readers (:mod:`fddcli.rules`)
share it without the spec and rules packages importing each other.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .errors import Span


@dataclass
class SourceMap:
    """Spans of the values of a loaded document, keyed by path tuples."""

    file: str
    spans: dict[tuple, Span] = field(default_factory=dict)
    key_spans: dict[tuple, Span] = field(default_factory=dict)
    styles: dict[tuple, str] = field(default_factory=dict)

    def span(self, path: tuple) -> Span:
        """The span of the value at ``path`` or of its nearest known ancestor."""
        path = tuple(path)
        while path and path not in self.spans:
            path = path[:-1]
        return self.spans.get(path, Span(self.file, 1, 1))

    def key_span(self, path: tuple) -> Span:
        """The span of the mapping key that introduces ``path`` (else the value's)."""
        return self.key_spans.get(tuple(path)) or self.span(path)

    def string_span(self, path: tuple, offset: int = 0, line: int = 0) -> Span:
        """Span of a character inside a scalar string value.

        ``offset`` is the 0-based column within line ``line`` of the string's
        text; quoted scalars start one column after their opening quote, block
        scalars (``|``) on the line after the indicator.
        """
        base = self.span(path)
        style = self.styles.get(tuple(path), "")
        if style in ("|", ">"):
            indent = self.styles.get(("__indent__",) + tuple(path), 0)
            return Span(base.file, base.line + 1 + line, indent + 1 + offset)
        if line:
            return Span(base.file, base.line + line, 1 + offset)
        return Span(base.file, base.line, base.col + (1 if style in ("'", '"') else 0) + offset)
