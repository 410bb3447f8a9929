"""The library does not speak in flags (issue 30): an error names the parameter, the command line its option.

A message that names a parameter is a :class:`fddcli.errors.Named`: its text says ``window`` (what a
caller of :mod:`fddcli.api` passes), and the command line prints ``--window`` (what the user typed),
so command-line messages stay byte for byte while the library's stop naming flags.
"""
from __future__ import annotations

import ast
import re

import pytest

from fddcli.errors import DataError, Named, UsageError, command_line_render, command_line_text
from fddcli.estimate.identify import IdentifyOptions
from test_meta_project import PACKAGE, REPO, _tree

FLAG = re.compile(r"(?<![\w-])--[a-z][a-z-]*")
#: library modules whose error messages still name command-line flags, with how many such strings,
#: while they move to Named; a module not listed must have none, and a listed one no more. Three name
#: another command's output, not a parameter (api/experiments.py: 'fdd reproduce --list';
#: diagnose/consistency.py: what 'fdd residuals --method structural' writes; report/inputs.py: '--json')
PENDING: dict[str, int] = {
    "fddcli/api/experiments.py": 1, "fddcli/diagnose/consistency.py": 1, "fddcli/report/inputs.py": 1,
}


def _flag_strings(path) -> int:
    """String pieces of the messages ``path`` raises that name a ``--flag``."""
    count = 0
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.Raise) and node.exc is not None:
            count += sum(1 for c in ast.walk(node.exc)
                         if isinstance(c, ast.Constant) and isinstance(c.value, str) and FLAG.search(c.value))
    return count


def test_library_messages_name_no_flags():
    over = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = str(path.relative_to(REPO))
        if "__pycache__" in path.parts or rel.startswith("fddcli/cli/"):
            continue
        n = _flag_strings(path)
        if n > PENDING.get(rel, 0):
            over[rel] = n
    assert not over, f"error messages naming --flags (raise a Named message naming the parameter): {over}"


def test_a_named_message_says_the_parameter_and_prints_the_flag():
    msg = Named("give either {window} or {trigger}, not both; {other} stays", "window", "trigger")
    assert str(msg) == "give either window or trigger, not both; {other} stays"
    assert msg.with_flags() == "give either --window or --trigger, not both; {other} stays"
    assert Named("{max_nfev} must be at least 1", "max_nfev").with_flags() == "--max-nfev must be at least 1"
    assert Named("{as_json} prints JSON", "as_json", flags={"as_json": "--json"}).with_flags() == "--json prints JSON"
    assert command_line_text("plain") == "plain"


@pytest.mark.parametrize("fields, text, line", [
    ({"segments": 0}, "segments must be at least 1, but found '0'", "--segments must be at least 1, but found '0'"),
    ({"max_nfev": 0}, "max_nfev must be at least 1, but found '0'", "--max-nfev must be at least 1, but found '0'"),
    ({"window": "5:1"}, "window needs T_IN < T_F, but found '5:1'", "--window needs T_IN < T_F, but found '5:1'"),
    ({"window": (1, 2), "trigger": 3.0}, "give either window or trigger, not both",
     "give either --window or --trigger, not both"),
    ({"fit_onset": True, "segments": 2}, "fit_onset fits one abrupt fault; it cannot be combined with segments",
     "--fit-onset fits one abrupt fault; it cannot be combined with --segments"),
    ({"bounds": ("a_leak1=2:1",)}, "bounds for 'a_leak1': lower bound '2' is greater than upper bound '1'",
     "--bounds for 'a_leak1': lower bound '2' is greater than upper bound '1'"),
    ({"baseline": "x"}, "baseline expects 'T0:T1' (two numbers, T0 < T1), but found 'x'",
     "--baseline expects 'T0:T1' (two numbers, T0 < T1), but found 'x'"),
])
def test_identify_options_are_checked_where_they_are_made(fields, text, line):
    with pytest.raises(UsageError) as err:
        IdentifyOptions(**fields)
    assert str(err.value) == text
    assert command_line_render(err.value) == f"error: {line}"


def test_identify_options_normalise_their_values():
    o = IdentifyOptions(faults=["a"], window="1:2", baseline="0:1", bounds={"a": (0, 1)})
    assert (o.faults, o.window, o.baseline, o.bounds) == (("a",), (1.0, 2.0), (0.0, 1.0), (("a", 0.0, 1.0),))
    assert IdentifyOptions(bounds=("a=0:0.5",)).bounds == (("a", 0.0, 0.5),)


def test_a_data_error_prints_its_flags_on_the_command_line():
    exc = DataError(Named("the trigger fires early; give {baseline} or {window}", "baseline", "window"), "run.csv")
    assert exc.render() == "run.csv: error: the trigger fires early; give baseline or window"
    assert command_line_render(exc) == "run.csv: error: the trigger fires early; give --baseline or --window"


@pytest.mark.parametrize("argv, line", [
    (["--segments", "0"], "error: --segments must be at least 1, but found '0'"),
    (["--window", "5:1"], "error: --window needs T_IN < T_F, but found '5:1'"),
    (["--window", "1:2", "--trigger", "3"], "error: give either --window or --trigger, not both"),
    (["--fit-onset", "--segments", "2"], "error: --fit-onset fits one abrupt fault; it cannot be combined with "
                                         "--segments"),
    (["--bounds", "nope=0:1"], "error: unknown fault 'nope' in --bounds"),
])
def test_identify_prints_the_flags(cli, tmp_path, argv, line):
    data = tmp_path / "run.csv"
    data.write_text("time,u\n0,1\n")
    r = cli("identify", REPO / "specs" / "three_tank.yaml", data, *argv)
    assert r.code == 2
    assert r.err.strip().splitlines()[-1].startswith(line)
