"""``fdd eval`` over a table of any length: chunk by chunk, each chunk written when done.

Rule evaluation is row-wise (no state but a fuzzylite engine's), so the chunked result is
the single-pass result, which is this stream fed one block (:func:`evaluate_stream`); only the
summary (count, min, sum, max per output, rows with no rule fired) and a fuzzylite engine's
state are carried across chunks.
"""
from __future__ import annotations

import contextlib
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


@dataclass(frozen=True, kw_only=True)
class StreamOptions:
    """How a streamed command reads and writes its table: the output format ``fmt``, ``chunk_rows`` (at
    least 1) per chunk, ``follow`` (hand each row on as soon as it arrives); checked where made."""

    fmt: str | None = None
    chunk_rows: int = 65536
    follow: bool = False

    def __post_init__(self):
        from ..data import check_format
        from ..errors import at_least_one

        check_format(self.fmt)
        at_least_one(self, "chunk_rows")

    @contextlib.contextmanager
    def writer(self, output):
        """``write(columns, rows)`` onto ``output`` (``-``: stdout; ``False``: nothing) in this format, opened
        with the first block: a table failing in its first chunk writes nothing."""
        from ..data import open_table

        with contextlib.ExitStack() as stack:
            out = []

            def write(columns, rows):
                if output is not False and not out:
                    out.append(stack.enter_context(open_table(output, columns, self.fmt, follow=self.follow)))
                if out:
                    out[0].write(rows)

            yield write


@dataclass(frozen=True, kw_only=True)
class EvaluateOptions(StreamOptions):
    """``fdd eval`` (see :func:`fddcli.api.evaluate`): the rule set ``system`` and the stream's options."""

    system: str | None = None


def evaluate_stream(program, chunks, output, options: EvaluateOptions):
    """Evaluate compiled ``program`` over consecutive tables ``chunks`` (one: the in-memory run), writing
    inputs + outputs to ``output`` (``-``: stdout; ``False``: nothing) once the first chunk is good.
    Returns the :class:`EvalSummary` and the last chunk's inputs ``X`` and outputs ``Y``."""
    summary, evaluate = EvalSummary(), program.run()
    columns = list(program.input_names) + list(program.output_names)
    X = Y = None
    with options.writer(output) as write:
        for chunk in chunks:
            summary.file = chunk.file
            X = chunk.select(program.input_names)
            Y, missing = evaluate(X)
            summary.add(Y, missing)
            write(columns, np.hstack([X, Y]))
    return summary, X, Y
