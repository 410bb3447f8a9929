"""``fdd check``: any file fdd reads, validated by its content as the command that reads it would."""
from __future__ import annotations

from ..errors import ExitCode


def check_files(paths) -> list:
    """One :class:`fddcli.validate.FileCheck` per path, in order; never raises for a bad file."""
    from ..validate import check_file

    return [check_file(path) for path in paths]


def check_status(checks) -> ExitCode:
    """How ``fdd check`` exits on ``checks``: SPEC (3) when a spec has an error, DATA (4) when only a
    file read as data (.gen, .fsm) has one, OK (0) when every file is valid."""
    from ..validate import DATA_CODE

    bad = [i for c in checks for i in c.issues if i.severity == "error"]
    if any(i.code != DATA_CODE for i in bad):
        return ExitCode.SPEC
    return ExitCode.DATA if bad else ExitCode.OK
