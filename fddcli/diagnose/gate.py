"""The diagnosis gate of a replay job: which isolated faults fail the run.

A CI job that replays recorded plant data after a rule change fails on the
faults the team chose: ``--fail-on`` names them (or ``any``, or ``none``) and
``--max-degree`` lets a fault through while its degree stays at or below it.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import Named, UsageError, did_you_mean
from ..priority import FaultAssessment


@dataclass(frozen=True)
class Gate:
    """A parsed ``--fail-on`` / ``--max-degree`` pair.

    ``faults`` is None for ``any`` and empty for ``none``.
    """

    faults: frozenset[str] | None = None
    max_degree: float | None = None

    def fails(self, fault: FaultAssessment) -> bool:
        """True when this isolated fault fails the run."""
        if self.faults is not None and fault.name not in self.faults:
            return False
        return self.max_degree is None or fault.degree > self.max_degree


def parse_gate(fail_on: str, max_degree: float | None, places: tuple[str, ...]) -> Gate:
    """The gate ``--fail-on`` and ``--max-degree`` describe; exit 2 naming an unknown fault place."""
    word = fail_on.strip()
    if max_degree is not None and not 0.0 <= max_degree <= 1.0:
        raise UsageError(Named(f"{{max_degree}} takes a degree in [0, 1], but found '{max_degree:g}'", "max_degree"))
    if word == "any":
        return Gate(None, max_degree)
    if word == "none":
        return Gate(frozenset(), max_degree)
    names = [w.strip() for w in word.split(",") if w.strip()]
    if not names:
        raise UsageError(Named("{fail_on} takes 'any', 'none' or fault place names separated by commas, but found ''",
                               "fail_on"))
    for n in names:
        if n not in places:
            raise UsageError(Named(f"{{fail_on}} names no fault place '{n}'{did_you_mean(n, places)}; expected 'any', "
                                   f"'none' or one of " + ", ".join(f"'{p}'" for p in places), "fail_on"))
    return Gate(frozenset(names), max_degree)


def failing(faults: list[FaultAssessment], gate: Gate) -> list[FaultAssessment]:
    """The isolated faults that fail the run under ``gate``, in rank order."""
    return [f for f in faults if gate.fails(f)]


__all__ = ["Gate", "failing", "parse_gate"]
