"""``fdd diagnose``'s options, and the diagnosis gate of a replay job: which isolated faults fail the run.

A CI job that replays recorded plant data after a rule change fails on the
faults the team chose: ``--fail-on`` names them (or ``any``, or ``none``) and
``--max-degree`` lets a fault through while its degree stays at or below it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..errors import Named, UsageError, at_least_one, did_you_mean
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


@dataclass(frozen=True, kw_only=True)
class DiagnoseOptions:
    """How ``fdd diagnose`` runs a diagnoser: checked once, where they are made.

    ``kind`` 'fdes' (rules give the fault degree) or 'fdeds' (its change, integrated over the
    sample time); ``form`` 'rules' or 'transitions' (None: rules when the spec has them);
    ``bind`` ``INPUT=COLUMN[:SCALE]`` overrides of the source bindings (applied when the
    diagnoser is loaded from a path); the gate ``fail_on`` / ``max_degree``
    (:func:`parse_gate`, checked against the places in :meth:`gate`); the
    output's ``fmt``, the input's ``chunk_rows`` and ``follow``. A bad value raises UsageError
    naming the parameter (:class:`~fddcli.errors.Named`: a command prints its flag).
    """

    kind: Literal["fdes", "fdeds"] = "fdes"
    form: Literal["rules", "transitions"] | None = None
    bind: tuple[str, ...] | None = None
    fail_on: str = "any"
    max_degree: float | None = None
    fmt: str | None = None
    chunk_rows: int = 65536
    follow: bool = False

    def __post_init__(self):
        if self.kind not in ("fdes", "fdeds"):
            raise UsageError(Named(f"{{kind}} must be 'fdes' or 'fdeds', but found '{self.kind}'", "kind"))
        if self.form not in (None, "rules", "transitions"):
            raise UsageError(Named(f"{{form}} must be 'rules' or 'transitions', but found '{self.form}'", "form"))
        at_least_one(self, "chunk_rows")
        object.__setattr__(self, "bind", tuple(self.bind) if self.bind else None)

    def gate(self, places: tuple[str, ...]) -> Gate:
        """The exit gate over ``places``; UsageError naming an unknown place or a degree outside [0, 1]."""
        return parse_gate(self.fail_on, self.max_degree, places)


def failing(faults: list[FaultAssessment], gate: Gate) -> list[FaultAssessment]:
    """The isolated faults that fail the run under ``gate``, in rank order."""
    return [f for f in faults if gate.fails(f)]


__all__ = ["DiagnoseOptions", "Gate", "failing", "parse_gate"]
