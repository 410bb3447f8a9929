"""Where a runtime's tasks run: local worker processes, a dask.distributed cluster, warm specs.

Shared by fleets (:mod:`.fleet`) and chained series (:mod:`.series`): the spawned worker pool
with its thread caps, the dask client, the name of one invocation, and the load cache a worker
keeps for the tasks of one job.
"""
from __future__ import annotations

import contextlib
import os
import socket
import time

from ..errors import Named, UsageError

#: environment variable naming the dask scheduler when none is given
SCHEDULER_ENV = "FDD_SCHEDULER"


def run_id() -> str:
    """A name unique to one fleet or series invocation (host, process, time)."""
    return f"{socket.gethostname()}-{os.getpid()}-{time.time_ns()}"


_WARM: tuple | None = None  # (job, its LoadCache): the specs this process keeps loaded for one job


def warm(job):
    """The :class:`fddcli.api.LoadCache` of ``job`` (a fleet's or a series' job) in this process.

    The tasks of one job share it; a new job gets a new one, so the specs of another job are forgotten.
    """
    global _WARM
    from ..api import LoadCache

    if _WARM is None or _WARM[0] != job:
        _WARM = (job, LoadCache())
    return _WARM[1]


def cool() -> None:
    """Forget the specs kept for a job in this process: later single runs load afresh."""
    global _WARM
    _WARM = None


#: thread pools of the libraries a worker loads; each worker gets cores // workers threads, so N workers
#: do not run N times as many threads as there are cores (unless the user set these variables)
THREAD_VARIABLES = ("POLARS_MAX_THREADS", "NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                    "MKL_NUM_THREADS")


@contextlib.contextmanager
def worker_pool(workers: int, share: int | None = None):
    """``workers`` local worker processes (a :class:`concurrent.futures.ProcessPoolExecutor`), started by spawn.

    Spawn, not fork: polars' reader threads in this process would deadlock a forked child. A
    worker that dies (killed, out of memory) breaks the pool, and the run stops with an error
    instead of waiting for it. Each worker's thread pools are capped at ``cores // share``
    threads (``share``: the processes that run tasks, ``workers`` unless this process runs some
    too): the variables are read when a library is imported, so they are set in the environment
    the workers start from while the pool lives (a library this process loads while the pool
    lives gets the same cap; one loaded before keeps the user's settings). On leaving, the workers are
    terminated rather than joined: every task has returned by then and its outputs were renamed
    into place, and a worker's orderly exit (unloading numba and polars) costs about 0.4 s.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    threads = str(max(1, (os.cpu_count() or 1) // (share or workers)))
    saved = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    for k in THREAD_VARIABLES:
        os.environ.setdefault(k, threads)
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        yield pool
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
        procs = list((getattr(pool, "_processes", None) or {}).values())
        for proc in procs:
            proc.terminate()
        pool.shutdown(wait=True, cancel_futures=True)


@contextlib.contextmanager
def dask_client(scheduler: str):
    """A dask.distributed client of ``scheduler``, or a usage error (exit 2) naming what is missing."""
    try:
        from distributed import Client
    except ImportError:
        raise UsageError(Named("{scheduler} needs dask.distributed: pip install 'fdd[fleet]'", "scheduler")) from None
    try:
        client = Client(scheduler, timeout=30)
    except OSError as exc:
        raise UsageError(f"cannot reach the dask scheduler '{scheduler}': {exc}") from None
    with client:
        yield client


def scheduler_address(scheduler: str | None) -> str | None:
    """The dask scheduler to use: ``scheduler``, else ``$FDD_SCHEDULER``, else None (local workers)."""
    return scheduler or os.environ.get(SCHEDULER_ENV) or None


__all__ = ["SCHEDULER_ENV", "THREAD_VARIABLES", "cool", "dask_client", "run_id", "scheduler_address", "warm",
           "worker_pool"]
