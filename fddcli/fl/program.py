"""A compiled fuzzylite-semantics engine, and the one entry point that compiles either semantics."""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..compile.program import RuleEngine

if TYPE_CHECKING:
    from .lower import FlIR


@dataclass(frozen=True, eq=False)
class FlSystem(RuleEngine):
    """A ``semantics: fuzzylite`` engine ready to run (same interface as ``CompiledSystem``).

    ``evaluate(X)`` runs the rows in order through a fresh engine state, as
    fuzzylite evaluates a data set (``lock-previous`` and chained rules see
    the previous row).
    """

    semantics = "fuzzylite"
    ir: FlIR

    def evaluate_counted(self, X) -> tuple[np.ndarray, int]:
        """Outputs and the number of samples with an undefined (NaN) output."""
        return self.run()(X)

    def run(self):
        """``evaluate_counted`` for consecutive chunks of one data set: one engine state carried across
        them, so ``lock-previous`` and chained rules see the previous chunk's last row."""
        from .kernel import process

        ws = self.ir.state()

        def chunk(X) -> tuple[np.ndarray, int]:
            Y = process(self.ir, self.as_inputs(X), ws)
            return Y, int(np.isnan(Y).any(axis=1).sum()) if Y.size else 0

        return chunk


def compile_fl(checked, span_of=None) -> FlSystem:
    """Compile a checked ``semantics: fuzzylite`` system; ``span_of(path)`` locates messages."""
    from .lower import lower_fl  # numba (fl.ops): only a fuzzylite engine needs it

    return FlSystem.of(checked, lower_fl(checked, span_of))


def compile_any(checked, span_of=None):
    """The compiled engine of a checked system, by its semantics (MATLAB or fuzzylite)."""
    if checked.system.semantics == "fuzzylite":
        return compile_fl(checked, span_of)
    from ..compile.program import compile_system

    return compile_system(checked)
