"""What a Ctrl-C test starts fdd with: SIGINT as a terminal gives it.

A child inherits its parent's ignored signals and its blocked-signal mask across ``exec``. A test
worker that has SIGINT blocked or ignored at the moment it starts fdd (a library of another test may
hold it so for a while) would give a child that never sees the Ctrl-C the test sends, and the test
would fail on the harness, not on fdd. ``FDD`` starts ``python -m fddcli`` with SIGINT unblocked
and at Python's default handler first; :func:`sigint_state` says what the child had, for the
message of a test that fails anyway.
"""
from __future__ import annotations

import sys
from pathlib import Path

_TERMINAL_SIGINT = ("import runpy, signal, sys; signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT}); "
                    "signal.signal(signal.SIGINT, signal.default_int_handler); ")
#: ``python -m fddcli`` with a terminal's SIGINT
FDD = [sys.executable, "-c", _TERMINAL_SIGINT + "sys.argv[0] = 'fdd'; runpy.run_module('fddcli', run_name='__main__')"]


def with_terminal_sigint(script: str) -> str:
    """``script`` (for ``python -c``) run after SIGINT is set as a terminal gives it."""
    return _TERMINAL_SIGINT + "\n" + script


def sigint_state(pid: int) -> str:
    """The signal masks of process ``pid`` from ``/proc`` (blocked, ignored, caught), or ''."""
    status = Path(f"/proc/{pid}/status")
    try:
        lines = status.read_text().splitlines()
    except OSError:
        return ""
    return " ".join(ln.replace("\t", "") for ln in lines if ln.startswith(("SigBlk", "SigIgn", "SigCgt")))
