"""One long series as a chain of tasks: ``fdd diagnose FILE --task-rows R`` (issue 16).

The file is cut at line boundaries into spans of about ``R`` rows. Task ``k`` diagnoses span
``k`` starting from the state task ``k - 1`` handed on (:meth:`DiagnoserStream.state`: the
places, each residual's detector state and run length, the latch, the super-event tail, the
sample step and the summary so far) and writes its rows to a part file beside the output; a last
step joins the parts into the output, atomically, and the parts are removed. The result is the
single-pass run's, byte for byte: the stream gives the same rows whatever its chunks
(``tests/test_data_stream.py``), and a task boundary is one more chunk boundary.

The chain is sequential: the places at row ``k`` depend on those at row ``k - 1`` through the
recurrent rule base or transition matrices (eqs 4-8, 4-9), so a single series gains no
parallelism from it. What it gives is a series of any length run on a cluster in tasks of
bounded size, each retried on its own (``--scheduler``: a worker lost mid-chain costs one span,
not the series), and memory bounded per task.

Where the tasks run: ``--scheduler`` (or ``FDD_SCHEDULER``) on a dask.distributed cluster, the
chain being one dask graph whose edges carry the state; else ``--workers 1`` in this process
and ``--workers N`` in a spawned local worker, the state pickled between tasks as on a cluster.
"""
from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass
from pathlib import Path

from ..errors import DataError, FddError, Named, UsageError
from .workers import run_id

#: bytes read from the start of a file to estimate its bytes per row
_SAMPLE_BYTES = 1 << 16


#: the command-line options whose names differ from this module's parameters
FLAGS = {"output": "-o", "as_json": "--json"}


@dataclass(frozen=True)
class SeriesJob:
    """What every task of one series runs: the diagnoser, the input, the output and its parts."""

    rules: str
    bind: tuple[str, ...] | None
    kind: str
    form: str | None
    data: str
    output: str | None  # the joined output file, or None: no output
    fmt: str | None  # output format (csv or tsv)
    chunk_rows: int
    run: str  # unique per invocation: names the parts, and a worker reloads the specs for a new run

    def part(self, k: int) -> str:
        out = Path(self.output)
        return str(out.parent / f".{out.name}.{self.run}.{k:05d}.part")


@dataclass(frozen=True)
class Span:
    """Bytes ``[start, end)`` of the input (whole lines), or the whole input (``start`` is None)."""

    index: int
    start: int | None
    end: int | None
    last: bool


def plan_spans(path: str, task_rows: int, fmt: str | None = None) -> list[Span]:
    """The spans of about ``task_rows`` rows each of a plain CSV/TSV file, cut after a newline.

    The cut points are found by seeking (the bytes per row estimated from the file's first
    64 KiB), so planning reads a few KiB per span, not the file. Other formats (gzip, Parquet,
    Arrow) are one span.
    """
    from ..data import format_of
    from ..data.formats import is_text

    found = format_of(path, fmt)
    if not is_text(found) or found.endswith(".gz"):
        return [Span(0, None, None, True)]
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(_SAMPLE_BYTES)
        header_end = head.find(b"\n") + 1
        if header_end == 0:
            return [Span(0, None, None, True)]
        body = head[header_end:]
        per_row = len(body) / max(body.count(b"\n"), 1)
        step = max(1, int(task_rows * per_row))
        cuts = [header_end]
        while cuts[-1] + step < size:
            fh.seek(cuts[-1] + step - 1)  # rows of the average length: the task_rows-th row's newline
            skipped = 0
            while True:
                block = fh.read(_SAMPLE_BYTES)
                nl = block.find(b"\n")
                if not block or nl >= 0:
                    break
                skipped += len(block)
            if nl < 0:
                break
            cut = cuts[-1] + step - 1 + skipped + nl + 1
            if cut >= size:
                break
            cuts.append(cut)
    ends = cuts[1:] + [size]
    return [Span(k, s, e, k == len(cuts) - 1) for k, (s, e) in enumerate(zip(cuts, ends))]


def _lines(path: str, start: int, end: int) -> int:
    """Newlines in the bytes ``[start, end)`` of a file: the rows a span covers, blank ones included."""
    n = 0
    with open(path, "rb") as fh:
        fh.seek(start)
        left = end - start
        while left > 0:
            block = fh.read(min(left, 1 << 22))
            if not block:
                break
            n += block.count(b"\n")
            left -= len(block)
    return n


def run_span(job: SeriesJob, span: Span, before: dict | None, diag=None) -> dict:
    """Diagnose one span from the state ``before`` (the previous task's result; None: the first).

    Returns the next task's ``before``: the stream's state, the file row the next span starts at,
    the part files so far, or the data error that stopped the chain (an error is a result, not
    an exception, so the scheduler retries lost workers and crashes, not bad data).
    """
    from ..data import iter_table_chunks, open_table
    from ..data.read import iter_text_span
    from ..diagnose.stream import DiagnoserStream, output_columns, output_rows

    if before is not None and before.get("error") is not None:
        return before
    try:
        if diag is None:
            from ..api import load_diagnoser
            from .workers import warm

            diag = load_diagnoser(job.rules, job.bind, cache=warm(job))
        stream = (DiagnoserStream(diag, job.kind, job.form) if before is None else
                  DiagnoserStream.resume(diag, job.kind, job.form, before["state"]))
        row = 2 if before is None else before["next_row"]
        columns, with_thr = output_columns(diag)
        chunks = (iter_table_chunks(job.data, job.chunk_rows) if span.start is None else
                  iter_text_span(job.data, span.start, span.end, row, job.chunk_rows))
        part = job.part(span.index) if job.output else None
        wrote = False
        with open_table(part, columns, job.fmt) if part else contextlib.nullcontext() as out:
            def emit(done) -> None:
                nonlocal wrote
                if done is not None and out is not None:
                    out.write(output_rows(done, with_thr))
                    wrote = True

            for chunk in chunks:
                emit(stream.push(chunk))
            if span.last:
                emit(stream.close())
                if stream.samples == 0:
                    raise DataError("the file has a header but no data rows", job.data, 1)
        parts = list(before["parts"]) if before else []
        if part:
            if wrote:
                parts.append(part)
            else:
                _remove([part])
        next_row = row if span.start is None else row + _lines(job.data, span.start, span.end)
        return {"state": stream.state(), "next_row": next_row, "parts": parts, "error": None}
    except FddError as exc:
        return {"state": None, "next_row": None, "parts": list(before["parts"]) if before else [], "error": exc}


def _remove(paths) -> None:
    for p in paths:
        try:
            os.unlink(p)
        except FileNotFoundError:
            pass


def join_parts(job: SeriesJob, last: dict) -> dict:
    """Join the parts of a finished chain into the output (atomically; the first part keeps its header)."""
    import shutil

    from ..data import atomic_output

    if last.get("error") is None and job.output:
        with atomic_output(job.output, "wb") as out:
            for k, part in enumerate(last["parts"]):
                with open(part, "rb") as fh:
                    if k:
                        fh.readline()  # each part has the header; the output has it once
                    shutil.copyfileobj(fh, out, 1 << 22)
    if job.output:
        _remove(last["parts"])
    return last


def _chain_local(job: SeriesJob, spans: list[Span], diag, workers: int, tick) -> dict:
    result = None
    if workers == 1:  # this process, with the diagnoser the command loaded
        for k, span in enumerate(spans):
            result = run_span(job, span, result, diag)
            tick(k + 1, len(spans))
        return join_parts(job, result)
    from .workers import worker_pool
    from .signals import run_terminable

    with worker_pool(1) as pool:  # one spawned worker, the state pickled from task to task as on a cluster
        for k, span in enumerate(spans):
            result = pool.submit(run_terminable, run_span, job, span, result).result()
            tick(k + 1, len(spans))
        return pool.submit(run_terminable, join_parts, job, result).result()


def _chain_dask(job: SeriesJob, spans: list[Span], scheduler: str, tick) -> dict:
    from .workers import dask_client

    with dask_client(scheduler) as client:
        name = Path(job.data).name
        prev = None
        futures = []
        for span in spans:  # one graph: each task's input is the previous task's result
            prev = client.submit(run_span, job, span, prev, pure=False, retries=2,
                                 key=f"fdd-series-{name}-{span.index:05d}-{job.run}")
            futures.append(prev)
        joined = client.submit(join_parts, job, prev, pure=False, retries=2, key=f"fdd-series-{name}-join-{job.run}")
        from distributed import as_completed

        for done, _ in enumerate(as_completed(futures), start=1):
            tick(done, len(spans))
        return joined.result()


@contextlib.contextmanager
def _no_progress(title: str):
    yield lambda done, total: None


def series_runner(rules: str, bind, task_rows: int | None, data: list[str], workers: int | None,
                  scheduler: str | None, follow: bool, progress=_no_progress):
    """The runner of ``fdd diagnose`` for one series split into tasks (None: the ordinary run).

    A runner is called like :func:`fddcli.diagnose.stream.diagnose_stream` and returns its
    :class:`~fddcli.diagnose.results.Diagnosis`: that of the chain's last state, the single-pass one.
    ``progress(title)`` is a context manager giving ``tick(done, total)``, called as tasks end.
    """
    if task_rows is None:
        return None
    if data == ["-"] or follow:
        raise UsageError(Named("{task_rows} splits a file into tasks; standard input and {follow} are read in one pass",
                               "task_rows", "follow"))
    from .workers import scheduler_address

    scheduler = scheduler_address(scheduler)

    def run(diag, path, output, options):
        from ..data import format_of
        from ..diagnose.stream import DiagnoserStream

        kind, form, fmt = options.kind, options.form, options.fmt
        if output is None:
            raise UsageError(Named("{task_rows} writes the output in parts beside its file: give {output} FILE (or "
                                   "{as_json} without the CSV)", "task_rows", "output", "as_json",
                                   flags=FLAGS))
        out = output or None
        out_fmt = format_of(out, fmt) if out else None
        if out and out_fmt not in ("csv", "tsv"):
            raise UsageError(Named(f"{{task_rows}} joins CSV or TSV outputs, but '{output}' is {out_fmt}", "task_rows"))
        job = SeriesJob(rules, tuple(bind) if bind else None, kind, form, path, out, out_fmt, options.chunk_rows,
                        run_id())
        if not Path(path).is_file():
            from ..data import iter_table_chunks

            next(iter_table_chunks(path))  # the reader's own message for a missing or unreadable file
        spans = plan_spans(path, task_rows)
        try:
            with progress(f"diagnose: {len(spans)} tasks") as tick:
                last = (_chain_dask(job, spans, scheduler, tick) if scheduler else
                        _chain_local(job, spans, diag, workers or 1, tick))
        finally:
            if out:  # a chain stopped by an error or an interrupt leaves no part behind
                _remove(job.part(s.index) for s in spans)
        if last["error"] is not None:
            raise last["error"]
        return DiagnoserStream.resume(diag, kind, form, last["state"]).result()

    return run


__all__ = ["SeriesJob", "Span", "join_parts", "plan_spans", "run_span", "series_runner"]
