"""One stage of a stream run ahead in a thread: the reader parses the next block and the writer
formats and writes the last chunk while the command computes the current one.

polars' CSV parser and writer, file reads and writes and the numba kernels release the GIL, so
on two cores the stages overlap (wall time falls towards the slowest stage; the CPU time is
the same). Order is kept, an error in the thread is raised in the caller at the point where the
sequential run would have raised it, and at most ``depth`` items wait in between (memory stays
bounded). Live runs (``--follow``) stay sequential: each row is handed on at once anyway.
"""
from __future__ import annotations

import queue
import threading
from typing import Iterator

_END = object()


def _put(q: queue.Queue, item, stop: threading.Event) -> bool:
    """Put ``item`` unless ``stop`` is set first; whether it was put."""
    while not stop.is_set():
        try:
            q.put(item, timeout=0.05)
            return True
        except queue.Full:
            continue
    return False


def read_ahead(gen: Iterator, depth: int = 1) -> Iterator:
    """The items of generator ``gen``, produced by a thread up to ``depth`` items ahead."""
    q: queue.Queue = queue.Queue(depth)
    stop = threading.Event()

    def run():
        try:
            for item in gen:
                if not _put(q, (True, item), stop):
                    return
            _put(q, (True, _END), stop)
        except BaseException as exc:  # handed to the caller, raised there
            _put(q, (False, exc), stop)
        finally:
            gen.close()

    worker = threading.Thread(target=run, name="fdd-read-ahead", daemon=True)
    worker.start()
    try:
        while True:
            ok, item = q.get()
            if not ok:
                raise item
            if item is _END:
                return
            yield item
    finally:
        stop.set()
        # a worker blocked in a read of a silent pipe (Ctrl-C while waiting) is a daemon: not waited for
        worker.join(timeout=1.0)


class WriteBehind:
    """Call ``write(item)`` for each item :meth:`put` in a thread, in order, at most ``depth`` behind.

    A failure in the thread is raised by the next :meth:`put` or by :meth:`close`.
    """

    def __init__(self, write, depth: int = 1):
        self._write = write
        self._q: queue.Queue = queue.Queue(depth)
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._worker = threading.Thread(target=self._run, name="fdd-write-behind", daemon=True)
        self._worker.start()

    def _run(self):
        while True:
            try:
                item = self._q.get(timeout=0.05)
            except queue.Empty:
                if self._stop.is_set():
                    return
                continue
            if item is _END:
                return
            if self._error is not None or self._stop.is_set():
                continue  # after a failure or an abort: drop the rest
            try:
                self._write(item)
            except BaseException as exc:
                self._error = exc

    def _raise(self):
        if self._error is not None:
            exc, self._error = self._error, None
            self._stop.set()
            raise exc

    def put(self, item) -> None:
        self._raise()
        if not _put(self._q, item, self._stop):
            self._raise()

    def close(self) -> None:
        """Wait until everything put is written; raise a failure of the thread."""
        if self._worker.is_alive():
            _put(self._q, _END, self._stop)
            self._worker.join()
        self._raise()

    def abort(self) -> None:
        """Stop without writing what still waits (the run failed)."""
        self._stop.set()
        self._worker.join()
        self._error = None
