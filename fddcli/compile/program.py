"""A compiled rule system: lower once, evaluate batches with the numba kernel."""
from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from .ir import RuleBaseIR
from .lower import lower


@dataclass(frozen=True, eq=False)
class RuleEngine:
    """What every compiled engine shares (MATLAB's here, fuzzylite's in :mod:`fddcli.fl.program`): its name,
    lowered ``ir`` (with ``n_inputs``) and variable names; a subclass has ``evaluate_counted``.
    """

    #: whose inference the engine follows: 'matlab' here, 'fuzzylite' for :class:`fddcli.fl.program.FlSystem`
    semantics = "matlab"

    name: str
    ir: object
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]

    @classmethod
    def of(cls, checked, ir):
        """The engine of a checked system (``fddcli.compile.check.CheckedSystem``) running ``ir``."""
        system = checked.system
        return cls(checked.name, ir, tuple(v.name for v in system.inputs), tuple(v.name for v in system.outputs))

    def as_inputs(self, X) -> np.ndarray:
        """``X`` as C-contiguous float64 of shape (n, n_inputs); ValueError for any other shape."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != self.ir.n_inputs:
            raise ValueError(f"expected inputs of shape (n, {self.ir.n_inputs}), but found {X.shape}")
        return X

    def evaluate(self, X) -> np.ndarray:
        """Outputs of shape (n, n_outputs) for inputs of shape (n, n_inputs)."""
        return self.evaluate_counted(X)[0]

    def run(self):
        """``evaluate_counted`` for consecutive chunks of one data set (a stateless engine: the same function)."""
        return self.evaluate_counted


@dataclass(frozen=True, eq=False)
class CompiledSystem(RuleEngine):
    """A rule system ready to run.

    ``evaluate(X)`` maps inputs of shape (n, n_inputs), columns in the order
    of ``input_names``, to outputs of shape (n, n_outputs).
    """

    ir: RuleBaseIR

    def evaluate_counted(self, X) -> tuple[np.ndarray, int]:
        """Outputs and the number of samples with an output for which no rule fired.

        Up to :data:`NUMPY_ROWS` rows, while numba is not loaded, numpy computes the kernel's
        values (:mod:`fddcli.compile.vector`, the same bits): a small ``fdd eval`` never loads numba.
        """
        X = self.as_inputs(X)
        if X.shape[0] <= NUMPY_ROWS and "numba" not in sys.modules:
            from .vector import infer_rows

            return infer_rows(self.ir, X)
        from .kernels import kernel

        Y = np.empty((X.shape[0], self.ir.n_outputs))
        missing = kernel("infer_batch")(X, Y, self.ir.workspace(), self.ir.arrays())
        return Y, int(missing)


#: rows up to which a process without numba evaluates with numpy (4,000 rows of the 54-rule winding
#: base: 0.13 CPU-s, where loading numba and scipy costs about 0.5)
NUMPY_ROWS = 4096


def compile_system(checked) -> CompiledSystem:
    """Compile a checked system (``fddcli.compile.check.CheckedSystem``: name, system, resolved rules)."""
    return CompiledSystem.of(checked, lower(checked.system, checked.rules))
