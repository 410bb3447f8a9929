"""``fdd eval`` over a table of any length: chunk by chunk, each chunk written when done.

Rule evaluation is row-wise (no state but a fuzzylite engine's), so the chunked result is
the single-pass result, which is this stream fed one block (:class:`EvalStream`); only the
summary (count, min, sum, max per output, rows with no rule fired) is carried across chunks.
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


class EvalStream:
    """Evaluate consecutive chunks of one data set: :meth:`push` a table, get its inputs and outputs.

    The one evaluation of ``fdd eval``: :func:`evaluate_stream` pushes every chunk of a file, the
    in-memory :func:`fddcli.api.evaluate` pushes its whole table once; ``summary`` is carried
    across pushes (a fuzzylite engine carries its state too).
    """

    def __init__(self, program):
        self.program = program
        self.summary = EvalSummary()
        self._evaluate = program.run()

    def push(self, table) -> tuple[np.ndarray, np.ndarray]:
        """Inputs ``X`` (n, n_inputs) selected from ``table`` and their outputs ``Y`` (n, n_outputs)."""
        self.summary.file = table.file
        X = table.select(self.program.input_names)
        Y, missing = self._evaluate(X)
        self.summary.add(Y, missing)
        return X, Y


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

    stream = EvalStream(program)
    columns = list(program.input_names) + list(program.output_names)
    with contextlib.ExitStack() as stack:
        out = None
        for chunk in iter_table_chunks(data, chunk_rows, follow=follow):
            X, Y = stream.push(chunk)
            if write:
                if out is None:  # opened once the first chunk is good: a bad header writes nothing
                    out = stack.enter_context(open_table(output, columns, fmt, follow=follow))
                out.write(np.hstack([X, Y]))
    return stream.summary
