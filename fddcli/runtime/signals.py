"""SIGTERM, which CI runners, schedulers and a process pool send, unwinds a run like an exception.

Every output being written goes to a temporary sibling (:func:`fddcli.data.atomic_output`) and
every spill folder is removed on the way out, so a terminated run leaves no half-written file;
then the process ends by SIGTERM itself, so its parent sees the signal, as when it is not caught.
Standard library only: the command line's entry point imports it before anything else.
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys


class Terminated(BaseException):
    """SIGTERM arrived: raised in the main thread by the handler, caught by :func:`terminating`
    only (a ``BaseException``, so no ``except Exception`` of a command catches it on the way)."""


def _terminate(signum, frame):
    raise Terminated


@contextlib.contextmanager
def terminating():
    """Run the block with SIGTERM raising :class:`Terminated`; once the block has unwound, end
    the process by SIGTERM. Used by the command line's ``main`` and by each task of a local worker."""
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        yield
    except Terminated:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        sys.stderr.flush()
        os.kill(os.getpid(), signal.SIGTERM)
        raise SystemExit(128 + signal.SIGTERM) from None  # the signal ends the process before this (POSIX)
    finally:
        if signal.getsignal(signal.SIGTERM) is _terminate:
            signal.signal(signal.SIGTERM, previous)


def run_terminable(fn, *args):
    """``fn(*args)`` under :func:`terminating`: a task of a local worker process, which the pool
    terminates when the run stops (its temporary outputs are removed before it ends)."""
    with terminating():
        return fn(*args)


__all__ = ["Terminated", "run_terminable", "terminating"]
