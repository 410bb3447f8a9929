"""The ``fdd`` program's entry point (the console script and ``python -m fddcli``).

It imports nothing heavy itself, so from its first line a Ctrl-C while the command modules
load ends fdd with exit 130 and the one line ``interrupted``, as a Ctrl-C during a run does
(:func:`fddcli.cli.app.main`). SIGTERM, which CI runners and schedulers send, unwinds the run
like an exception (:func:`fddcli.runtime.signals.terminating`): every output being written to a temporary sibling
(:func:`fddcli.data.atomic_output`) and every spill folder is removed on the way out, then
fdd ends by SIGTERM itself, so its parent sees the signal, as when it is not caught.
"""
from __future__ import annotations

import sys

from ..errors import ExitCode
from ..runtime.signals import terminating


def main(argv: list[str] | None = None) -> int:
    """Run fdd (:func:`fddcli.cli.app.main`); Ctrl-C is exit 130 from the start, SIGTERM unwinds."""
    with terminating():
        try:
            from .app import main as run

            return run(argv)
        except KeyboardInterrupt:
            sys.stderr.write("interrupted\n")
            return int(ExitCode.INTERRUPTED)
