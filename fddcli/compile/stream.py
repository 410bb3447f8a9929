"""``fdd eval`` over a table of any length: chunk by chunk, each chunk written when done.

Rule evaluation is row-wise (no state), so the chunked result is the single-pass
result; only the summary (count, min, sum, max per output, rows with no rule
fired) is carried across chunks.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class EvalSummary:
    """Running summary of an evaluation (per output variable)."""

    samples: int = 0
    missing: int = 0
    mins: np.ndarray = field(default_factory=lambda: np.empty(0))
    sums: np.ndarray = field(default_factory=lambda: np.empty(0))
    maxs: np.ndarray = field(default_factory=lambda: np.empty(0))
    file: str = ""

    def add(self, Y: np.ndarray, missing: int) -> None:
        if self.samples == 0:
            self.mins, self.sums, self.maxs = Y.min(axis=0), Y.sum(axis=0), Y.max(axis=0)
        else:
            self.mins = np.minimum(self.mins, Y.min(axis=0))
            self.maxs = np.maximum(self.maxs, Y.max(axis=0))
            self.sums = self.sums + Y.sum(axis=0)
        self.samples += Y.shape[0]
        self.missing += missing

    def outputs(self, names) -> dict:
        return {n: {"min": float(self.mins[j]), "mean": float(self.sums[j] / self.samples),
                    "max": float(self.maxs[j])} for j, n in enumerate(names)}


def evaluate_stream(program, data: str, output: str | None, write: bool = True, *, fmt: str | None = None,
                    chunk_rows: int = 65536, follow: bool = False) -> EvalSummary:
    """Evaluate compiled ``program`` over every row of ``data`` and write inputs + outputs.

    Parameters
    ----------
    program : fddcli.compile.program.CompiledSystem
    data : str
        Input table (``-`` for stdin); columns named after the input variables.
    output : str or None
        Output table (``None``/``-``: stdout); written only when ``write``.
    chunk_rows, follow
        Rows per chunk; hand each row on as soon as it arrives (live input).

    Returns
    -------
    EvalSummary
    """
    import contextlib

    from ..data import iter_table_chunks, open_table

    summary = EvalSummary()
    columns = list(program.input_names) + list(program.output_names)
    evaluate = program.run()  # one run over every chunk (a fuzzylite engine carries its state)
    with contextlib.ExitStack() as stack:
        out = None
        for chunk in iter_table_chunks(data, chunk_rows, follow=follow):
            summary.file = chunk.file
            X = chunk.select(program.input_names)
            Y, missing = evaluate(X)
            summary.add(Y, missing)
            if write:
                if out is None:  # opened once the first chunk is good: a bad header writes nothing
                    out = stack.enter_context(open_table(output, columns, fmt, follow=follow))
                out.write(np.hstack([X, Y]))
    return summary
