"""The I/O edge (issue 11 part 4): closed standard streams, bad -o targets, missing input files."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fddcli.cli.app import main

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
EX = SPECS / "examples"
ENV = {**os.environ, "PYTHONPATH": str(REPO)}

#: every command that reads '-', with the arguments before it
READS_STDIN = {
    "eval": ["eval", "-r", str(SPECS / "motor_winding.yaml")],
    "observability": ["observability"],
    "des run": ["des", "run", str(EX / "actuator_fdes.yaml")],
    "diagnose": ["diagnose", "-r", str(SPECS / "motor_bearing.yaml")],
    "detect": ["detect", "-m", str(SPECS / "monitors" / "motor_dynamic.yaml")],
    "pca fit": ["pca", "fit"],
    "residuals": ["residuals", str(SPECS / "two_tank.yaml")],
}


@pytest.mark.parametrize("name", sorted(READS_STDIN))
def test_closed_stdin_is_a_clean_usage_error(name, monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", None)      # what Python makes of a closed fd 0 ('<&-')
    assert main([*READS_STDIN[name], "-"]) == 2
    assert capsys.readouterr().err == "error: standard input is closed; give a file name or pipe the data into '-'\n"


def _real(args, redirect):
    """Run fdd in a subprocess with one standard stream closed (``<&-``, ``>&-`` or ``2>&-``)."""
    return subprocess.run(["/bin/sh", "-c", f'"$0" -m fddcli "$@" {redirect}', sys.executable, *args],
                          capture_output=redirect != ">&- 2>&-", text=True, env=ENV, cwd=REPO)


def test_closed_stdin_stdout_stderr_in_a_real_process(tmp_path):
    data = tmp_path / "in.csv"
    data.write_text("speed_residual,current_residual,zero_winding,winding\n0,0.5,1,0\n")
    rules = str(SPECS / "motor_winding.yaml")
    res = _real(["eval", "-r", rules, "-"], "<&-")
    assert (res.returncode, res.stderr) == (2, "error: standard input is closed; give a file name or pipe the "
                                               "data into '-'\n")
    res = _real(["eval", "-r", rules, str(data)], ">&-")
    assert (res.returncode, res.stderr.splitlines()[-1]) == (
        2, "error: standard output is closed; give -o FILE or let the output go somewhere")
    out = tmp_path / "out.csv"
    res = _real(["eval", "-r", rules, str(data), "-o", str(out)], ">&-")
    assert res.returncode == 0 and out.read_text().startswith("speed_residual,")
    # closing stderr does not change the exit code: 4 for bad data, 0 for good
    assert _real(["eval", "-r", rules, str(tmp_path / "nope.csv")], "2>&-").returncode == 4
    assert _real(["eval", "-r", rules, str(data), "-o", str(tmp_path / "o2.csv")], "2>&-").returncode == 0


def test_closed_stdout_in_process(monkeypatch, capsys):
    from fddcli.cli.app import _ClosedOutput

    monkeypatch.setattr(sys, "stdout", _ClosedOutput())
    assert main(["-q", "simulate", str(SPECS / "two_tank.yaml")]) == 2
    assert capsys.readouterr().err.endswith("error: standard output is closed; give -o FILE or let the output "
                                            "go somewhere\n")


@pytest.mark.parametrize("target,code,message", [
    ("/no/dir/x.csv", 2, "/no/dir/x.csv: error: cannot write the output: no such directory '/no/dir'"),
    ("", 2, "error: the output file name is empty; give a file name, or '-' for stdout"),
    ("/dev/full", 4, "/dev/full: error: cannot write the output: No space left on device"),
])
@pytest.mark.parametrize("command", ["simulate", "eval", "des run", "des dot"])
def test_bad_output_targets(command, target, code, message, tmp_path, capsys):
    if target == "/dev/full" and not Path("/dev/full").exists():
        pytest.skip("no /dev/full here")
    data = tmp_path / "in.csv"
    data.write_text("speed_residual,current_residual,zero_winding,winding\n0,0.5,1,0\n")
    ev = tmp_path / "ev.csv"
    ev.write_text("event\nalpha\n")
    argv = {"simulate": ["simulate", str(SPECS / "two_tank.yaml")],
            "eval": ["eval", "-r", str(SPECS / "motor_winding.yaml"), str(data)],
            "des run": ["des", "run", str(EX / "actuator_fdes.yaml"), str(ev)],
            "des dot": ["des", "dot", str(EX / "actuator_fdes.yaml")]}[command]
    assert main(["-q", *argv, "-o", target]) == code
    assert capsys.readouterr().err.splitlines()[-1] == message


def test_output_into_a_directory(tmp_path, capsys):
    assert main(["-q", "simulate", str(SPECS / "two_tank.yaml"), "-o", str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"{tmp_path}: error: it is a directory; expected a file name for the output\n"


@pytest.mark.parametrize("command", ["eval", "observability", "des run", "diagnose", "detect", "pca fit",
                                     "residuals", "des dot gen", "report"])
def test_a_missing_input_file_is_one_message_file_first_with_a_suggestion(command, tmp_path, capsys):
    (tmp_path / "plant.csv").write_text("time,x\n0,1\n")
    (tmp_path / "model.gen").write_text("")
    missing = str(tmp_path / ("modle.gen" if command == "des dot gen" else "plnat.csv"))
    near = str(tmp_path / ("model.gen" if command == "des dot gen" else "plant.csv"))
    argv = {"des dot gen": ["des", "dot", missing], "report": ["report", missing]}.get(
        command, [*READS_STDIN.get(command, []), missing])
    assert main(argv) == 4
    assert capsys.readouterr().err == f"{missing}: error: no such file (did you mean '{near}'?)\n"


def test_a_run_that_fails_part_way_prints_every_row_handed_over_before_it(cli, tmp_path, monkeypatch):
    """stdout holds the rows of every chunk computed before the failing one, however far the
    write-behind thread had got (a slow writer here): the same bytes on every run."""
    import time

    from fddcli.data.write import TableWriter

    write = TableWriter._write_text

    def slow(self, data):
        time.sleep(0.002)
        write(self, data)
    monkeypatch.setattr(TableWriter, "_write_text", slow)
    good = [f"{k},{0.2 + 0.0001 * k},0.5" for k in range(3000)]
    path = tmp_path / "fo.csv"
    path.write_text("\n".join(["time,G,P", *good, "3000,0,0", "3001,0.3,0.5"]) + "\n")
    res = cli("-q", "observability", "--chunk-rows", 7, path)
    assert res.code == 4 and res.err.startswith(f"{path}:3002: error: every place has membership 0")
    handed = 7 * (3000 // 7)  # the chunk holding row 3002 fails as a whole
    whole = tmp_path / "good.csv"
    whole.write_text("\n".join(["time,G,P", *good[:handed]]) + "\n")
    ok = cli("-q", "observability", "--chunk-rows", 7, whole)
    assert ok.code == 0 and res.out == ok.out and res.out.count("\n") == handed + 1
