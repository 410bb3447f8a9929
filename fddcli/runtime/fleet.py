"""Fleet runs: one row-wise command (eval, residuals, detect, diagnose) over many assets at once.

An asset is one input file (named after it), a file of a folder, a match of a
glob, or a partition ``asset=NAME`` of a partitioned dataset folder. Each
asset runs the command's API function with the command's option object
(:mod:`fddcli.runtime.tasks`) and its own output ``DIR/<asset>.csv``, so a
fleet result equals the per-file runs by construction and nothing of a
command's logic is written twice.

Where the assets run (:func:`run_assets`):

- one worker: in this process, one after the other;
- N workers: N local worker processes (``concurrent.futures``), each loading
  the specs and compiling the kernels once and reusing them for every asset it
  gets;
- a scheduler address ``tcp://HOST:PORT``: the tasks go to a dask.distributed
  cluster (``dask scheduler`` / ``dask worker``); the scheduler reruns the
  tasks of a worker lost mid-job, and every output is written to a temporary
  file and renamed, so a rerun replaces a file whole and a lost task leaves
  nothing half-written.
"""
from __future__ import annotations

import contextlib
import glob
import io
import os
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ExitCode, UsageError
from .workers import SCHEDULER_ENV, cool, dask_client, run_id, scheduler_address, warm, worker_pool

#: file endings an asset folder is scanned for (the data layer's formats)
DATA_SUFFIXES = (".csv", ".tsv", ".csv.gz", ".tsv.gz", ".parquet", ".arrow", ".ipc", ".feather")


@dataclass(frozen=True)
class Asset:
    """One series of a fleet: its name (outputs are ``DIR/<name>.csv``) and its file."""

    name: str
    path: str


@dataclass(frozen=True)
class AssetResult:
    """What one asset's run gave: its status, faults, rows and output file, or its error."""

    asset: str
    input: str
    status: str  # "ok", "fault" or "error"
    code: int
    rows: int | None = None
    faults: list = field(default_factory=list)
    output: str | None = None
    error: str | None = None

    def to_dict(self) -> dict:
        return {"asset": self.asset, "input": self.input, "status": self.status, "exit_code": self.code,
                "rows": self.rows, "faults": self.faults, "output": self.output, "error": self.error}


def _stem(path: str) -> str:
    name = Path(path).name
    for suffix in sorted(DATA_SUFFIXES, key=len, reverse=True):
        if name.lower().endswith(suffix):
            return name[: -len(suffix)]
    return Path(path).stem


def _is_data(path: Path) -> bool:
    return path.is_file() and path.name.lower().endswith(DATA_SUFFIXES) and not path.name.startswith(".")


def _folder(path: Path) -> list[Asset]:
    parts = sorted(p for p in path.iterdir() if p.is_dir() and p.name.startswith("asset="))
    if parts:  # a partitioned dataset: asset=NAME/ folders of files (Hive layout)
        out = []
        for p in parts:
            files = sorted(f for f in p.rglob("*") if _is_data(f))
            if len(files) != 1:
                raise UsageError(f"partition '{p}' holds {len(files)} data files; expected one per asset")
            out.append(Asset(p.name[len("asset="):], str(files[0])))
        return out
    return [Asset(_stem(str(f)), str(f)) for f in sorted(path.iterdir()) if _is_data(f)]


def expand(inputs: list[str]) -> list[Asset]:
    """The assets named by paths, folders and globs, in order; exit 2 for a name given twice or nothing found."""
    assets: list[Asset] = []
    for item in inputs:
        p = Path(item)
        if item != "-" and any(c in item for c in "*?[") and not p.exists():
            matches = sorted(glob.glob(item, recursive=True))
            if not matches:
                raise UsageError(f"the pattern '{item}' matches no file")
            assets += [Asset(_stem(m), m) for m in matches if Path(m).is_file()]
        elif p.is_dir():
            found = _folder(p)
            if not found:
                raise UsageError(f"the folder '{item}' holds no data file ({', '.join(DATA_SUFFIXES)})")
            assets += found
        else:
            assets.append(Asset(_stem(item) if item != "-" else "stdin", item))
    seen: dict[str, str] = {}
    for a in assets:
        if a.name in seen:
            raise UsageError(f"two inputs make the asset '{a.name}' ('{seen[a.name]}' and '{a.path}'); "
                             "rename one, or give them from different runs")
        seen[a.name] = a.path
    return assets


def fleet_assets(inputs: list[str]) -> list[Asset]:
    """:func:`expand`, refusing standard input as an asset (exit 2)."""
    assets = expand(inputs)
    _no_stdin(assets)
    return assets


def _no_stdin(assets: list[Asset]) -> None:
    if any(a.path == "-" for a in assets):
        raise UsageError("standard input ('-') cannot be one asset of a fleet; give files, a folder or a glob")


def fleet_mode(inputs: list[str]) -> bool:
    """True when the inputs are a fleet: several of them, a folder or a glob."""
    if len(inputs) != 1:
        return True
    item = inputs[0]
    return item != "-" and (Path(item).is_dir() or (any(c in item for c in "*?[") and not Path(item).exists()))


@dataclass(frozen=True)
class Job:
    """What every asset of a fleet runs: a command's option object and where outputs go."""

    options: object  # one of fddcli.runtime.tasks' *Options
    out_dir: str | None
    run: str = ""  # unique per fleet invocation: a worker reloads the specs for every new run


def run_asset(job: Job, asset: Asset) -> AssetResult:
    """Run one asset in this process: the command's task with its own output.

    What the task would print on stderr (warnings) is not shown, as a fleet reports each
    asset by its status, faults and error line; an error is a result, not an exception, so the
    other assets complete.
    """
    from .tasks import error_line

    cache = warm(job)
    out = str(Path(job.out_dir) / f"{asset.name}.csv") if job.out_dir else None
    try:
        with contextlib.redirect_stderr(io.StringIO()):
            done = job.options.run(asset.path, out, cache)
    except Exception as exc:  # noqa: BLE001 - every failure of one asset is reported, the others go on
        code, line = error_line(exc, job.options.bridges_options)
        return AssetResult(asset.name, asset.path, "error", code, error=line)
    rows = done.rows if job.options.reports_rows else None
    return AssetResult(asset.name, asset.path, "fault" if done.code == ExitCode.FAULT else "ok", done.code,
                       rows=rows, faults=list(done.faults), output=out)


def _run_local(job: Job, assets: list[Asset], workers: int, tick) -> list[AssetResult]:
    """``workers`` processes share the assets: this one and ``workers - 1`` spawned workers (none: the
    assets run here, one after the other).

    This process is ready at once, while a spawned worker first spends about 2 CPU-s importing
    fdd and loading numba's kernels, so running assets here too saves one worker's start-up and
    keeps as many processes busy as there are workers. Each worker imports fdd once and keeps
    its compiled kernels and loaded specs for every asset it gets (the job is the same for each
    of its tasks, :func:`fddcli.runtime.workers.warm`); one asset per task, and each worker has a
    second task queued so that it never waits for this process to hand it one. This process
    takes the next asset whenever no task has finished.
    """
    from concurrent.futures import FIRST_COMPLETED, wait

    from .signals import run_terminable

    workers = min(workers, len(assets))
    results: list[AssetResult | None] = [None] * len(assets)
    pending: dict = {}
    nxt = done = 0
    with worker_pool(workers - 1, share=workers) if workers > 1 else contextlib.nullcontext() as pool:
        try:
            while nxt < len(assets) or pending:
                while nxt < len(assets) and len(pending) < 2 * (workers - 1):
                    # terminated mid-task, a worker removes its temporary output first
                    pending[pool.submit(run_terminable, run_asset, job, assets[nxt])] = nxt
                    nxt += 1
                finished = [f for f in pending if f.done()]
                if not finished and nxt < len(assets):
                    results[nxt] = run_asset(job, assets[nxt])
                    nxt += 1
                    done += 1
                    tick(done, len(assets))
                    continue
                if not finished:
                    finished = wait(pending, return_when=FIRST_COMPLETED).done
                for f in finished:
                    results[pending.pop(f)] = f.result()
                    done += 1
                    tick(done, len(assets))
        finally:
            cool()  # this process goes on: later single commands load afresh
    return results


def _run_dask(job: Job, assets: list[Asset], scheduler: str, tick) -> list[AssetResult]:
    from distributed import as_completed

    with dask_client(scheduler) as client:
        futures = client.map(run_asset, [job] * len(assets), assets, pure=False, retries=2,
                             key=[f"fdd-{job.options.command}-{a.name}-{job.run}" for a in assets])
        index = {f.key: k for k, f in enumerate(futures)}
        results: list[AssetResult | None] = [None] * len(assets)
        for done, fut in enumerate(as_completed(futures), start=1):
            results[index[fut.key]] = fut.result()
            tick(done, len(assets))
    return results


def _no_tick(done: int, total: int) -> None:
    pass


def run_assets(options, assets: list[Asset], out_dir: str | None = None, *, workers: int | None = None,
               scheduler: str | None = None, tick=_no_tick) -> list[AssetResult]:
    """Run the command of ``options`` (a :mod:`fddcli.runtime.tasks` option object) over ``assets``.

    Outputs go to ``out_dir/<asset>.csv`` (None: none); the assets run on the dask
    ``scheduler`` (or ``$FDD_SCHEDULER``), else on ``workers`` local processes (default: the
    number of cores; 1 runs in this process). ``tick(done, total)`` is called as assets finish.
    Returns one result per asset, in the order of ``assets``.
    """
    _no_stdin(assets)
    job = Job(options, out_dir, run_id())
    address = scheduler_address(scheduler)
    if address:
        return _run_dask(job, assets, address, tick)
    return _run_local(job, assets, workers or os.cpu_count() or 1, tick)


def fleet_summary(command: str, results: list[AssetResult]) -> dict:
    """The fleet's JSON document: every asset, then the totals."""
    return {"version": 1, "command": command, "assets": [r.to_dict() for r in results],
            "totals": {"assets": len(results), "ok": sum(r.status == "ok" for r in results),
                       "faulty": sum(r.status == "fault" for r in results),
                       "errors": sum(r.status == "error" for r in results),
                       "rows": sum(r.rows or 0 for r in results),
                       "faults": sum(len(r.faults) for r in results)}}


__all__ = ["Asset", "AssetResult", "DATA_SUFFIXES", "Job", "SCHEDULER_ENV", "expand", "fleet_assets", "fleet_mode",
           "fleet_summary", "run_asset", "run_assets"]
