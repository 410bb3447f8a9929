"""Tokens of rule text with 0-based line and column (stdlib only).

One lexer serves every notation: numbers (``1``, ``-2``, ``0.5``,
``000100``), words (``speed_residual``, ``if``), the punctuation of the
native notation (``[ ] , ( ) :``) and ``#`` comments to the end of a line.
Spaces and tabs separate tokens; any other character is an E301 issue.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

NUM, WORD, PUNCT = "number", "word", "punct"

_TOKEN = re.compile(
    r"(?P<space>[ \t\r\f\v]+)"
    r"|(?P<comment>\#.*)"
    r"|(?P<number>[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)"
    r"|(?P<word>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<punct>[\[\],():])"
)


@dataclass(frozen=True)
class Token:
    """A token: its kind, text and 0-based (line, column) in the rule source."""

    kind: str
    text: str
    line: int
    col: int

    def describe(self) -> str:
        """The token as a message shows it: ``'x'``."""
        return f"'{self.text}'"

    @property
    def is_unsigned_digits(self) -> bool:
        """True for a plain digit group such as ``1122`` or ``0001``."""
        return self.kind == NUM and self.text.isdigit()


def tokenize_line(text: str, line: int = 0) -> tuple[list[Token], int | None]:
    """Tokens of one line of rule text and the first bad character, if any.

    Parameters
    ----------
    text : str
        One line (no newline characters).
    line : int
        0-based line number recorded in the tokens.

    Returns
    -------
    tokens, bad
        The tokens before the first character that starts no token, and that
        character's 0-based column (``None`` when the whole line was read).
    """
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            return tokens, pos
        kind = m.lastgroup
        if kind in (NUM, WORD, PUNCT):
            tokens.append(Token(kind, m.group(), line, pos))
        pos = m.end()
    return tokens, None
