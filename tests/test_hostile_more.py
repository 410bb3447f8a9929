"""Hostile input, what issue 31 (part 5) found left: absurd CSV rows, deeply nested or long .fll
rules, signals in the middle of a run, a fleet's -o, and error lines without a position.

Each case ends in a clean exit with one positioned line (exact text), in bounded memory.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from interrupt import with_terminal_sigint
from test_hostile_fuzz import FLL  # the same two-rule engine the fuzzing starts from

REPO = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(REPO), "NO_COLOR": "1"}
MOTOR_HEADER = "speed_residual,current_residual,zero_winding,winding"


def _wide_line(fields: int) -> str:
    return ",".join(["0.5"] * fields) + "\n"


# ---------------------------------------------------------------- absurd rows
@pytest.mark.parametrize("command,header", [
    (("eval", "--rules", REPO / "specs" / "motor_winding.yaml"), MOTOR_HEADER),
    (("observability",), "time,G,P,Q"),
])
def test_a_row_of_millions_of_cells_is_refused_at_its_row(cli, tmp_path, command, header):
    # 3 million cells in one 12 MB line under a 4-column header: past the block and the line
    # limit, so it is refused after its first MiB is read
    p = tmp_path / "wide.csv"
    p.write_text(f"{header}\n{_wide_line(3_000_000)}0.1,0.1,1,0\n")
    res = cli(*command, p)
    assert res.code == 4 and res.out == ""
    assert res.err == (f"{p}:2: error: the row is longer than 1048576 bytes; expected 4 cells as in the header, "
                       f"but found more than {(2**21 - len(header) - 1 + 2**20) // 4}\n")


def test_a_wide_row_inside_a_block_gets_its_exact_count(cli, tmp_path):
    # 200,000 cells (800 kB): inside the first block, counted without splitting it into strings
    p = tmp_path / "w.csv"
    p.write_text(f"{MOTOR_HEADER}\n0.1,0.1,1,0\n{_wide_line(200_000)}")
    res = cli("eval", "--rules", REPO / "specs" / "motor_winding.yaml", p)
    assert (res.code, res.err) == (4, f"{p}:3: error: expected 4 cells as in the header, but found 200000\n")


def test_an_event_file_with_a_wide_row_gets_its_exact_count(cli, tmp_path):
    p = tmp_path / "ev.csv"
    p.write_text("event\nalpha\n" + "alpha," * 300_000 + "alpha\n")
    res = cli("des", "run", REPO / "specs" / "examples" / "actuator_fdes.yaml", p)
    assert (res.code, res.err) == (4, f"{p}:3: error: expected 1 cells as in the header, but found 300001\n")


def test_a_file_of_nul_bytes_is_refused_at_its_header(cli, tmp_path):
    p = tmp_path / "nul.csv"
    p.write_bytes(b"\0" * (3 << 20))
    res = cli("observability", p)
    assert (res.code, res.err) == (4, f"{p}:1: error: the header row is longer than 1048576 bytes; "
                                      "expected a line of column names\n")
    q = tmp_path / "nul2.csv"
    q.write_bytes(b"ab\0c\n1\n")
    res = cli("observability", q)
    assert (res.code, res.err) == (4, f"{q}:1:3: error: the header row holds a NUL byte; expected CSV or TSV text "
                                      "(is it a binary file?)\n")


def test_a_long_row_is_refused_on_every_read_path(tmp_path):
    from fddcli.data import iter_table_chunks, iter_text_lines
    from fddcli.data.read import iter_text_span
    from fddcli.errors import DataError

    p = tmp_path / "x.csv"
    p.write_text("a,b\n1,2\n3,4\n" + _wide_line(1_000_000))
    for follow in (False, True):
        with pytest.raises(DataError) as exc:
            list(iter_table_chunks(str(p), follow=follow))
        assert exc.value.row == 4 and exc.value.render().startswith(f"{p}:4: error: the row is longer than")
    with pytest.raises(DataError) as exc:
        name, cols, sep, blocks = iter_text_lines(str(p))
        list(blocks)
    assert exc.value.row == 4 and "longer than 1048576 bytes; expected 2 cells" in exc.value.message
    nul = tmp_path / "nul.csv"
    nul.write_bytes(b"\0" * (3 << 20))
    with pytest.raises(DataError) as exc:
        list(iter_text_span(str(nul), 0, 100, 2))  # a --task-rows span reads the header by itself
    assert exc.value.render() == f"{nul}:1: error: the header row is longer than 1048576 bytes; expected a line of column names"


_PEAK = textwrap.dedent("""\
    import resource, sys
    from fddcli.data import iter_table_chunks
    from fddcli.errors import DataError
    list(iter_table_chunks(sys.argv[2]))  # every import and thread the read needs, on a small file
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    try:
        list(iter_table_chunks(sys.argv[1]))
    except DataError as exc:
        print(exc.row, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before)
    """)


@pytest.mark.parametrize("kind", ["wide", "nul"])
def test_hostile_files_are_refused_in_bounded_memory(tmp_path, kind):
    # main before issue 31 grew by about 250 bytes per cell of a wide row (polars, then a string a
    # cell) and by three times the size of a file of NUL bytes (the header was read whole)
    p = tmp_path / "h.csv"
    if kind == "wide":
        p.write_text(f"{MOTOR_HEADER}\n{_wide_line(2_000_000)}")
    else:
        p.write_bytes(b"\0" * (64 << 20))
    small = tmp_path / "s.csv"
    small.write_text("a,b\n1,2\n")
    run = subprocess.run([sys.executable, "-c", _PEAK, str(p), str(small)], capture_output=True, text=True,
                         env=ENV, timeout=300)
    row, grown_kb = map(int, run.stdout.split())
    assert row == (2 if kind == "wide" else 1), run.stderr
    assert grown_kb < 32 * 1024  # a block (2 MiB) and the line limit (1 MiB), with room to spare


# ---------------------------------------------------------------- .fll nesting and long chains


@pytest.mark.parametrize("command", [("rules", "check"), ("rules", "convert", "--to", "yaml")])
def test_parentheses_nested_too_deeply_are_a_positioned_spec_error(cli, tmp_path, command):
    p = tmp_path / "deep.fll"
    p.write_text(FLL + "  rule: if " + "(" * 5000 + "r is lo" + ")" * 5000 + " then d is no\n")
    res = cli(*command, p)
    assert res.code == 3 and res.out == ""
    assert res.err.splitlines()[0] == f"{p}:23:76: error[E320]: parentheses are nested too deeply: expected at most 64 levels"


def test_64_levels_of_parentheses_are_fine(cli, tmp_path):
    p = tmp_path / "d64.fll"
    p.write_text(FLL + "  rule: if " + "(" * 64 + "r is hi or r is lo" + ")" * 64 + " then d is yes\n")
    assert cli("rules", "check", p).code == 0


def test_function_calls_nested_too_deeply_are_a_positioned_spec_error(cli, tmp_path):
    p = tmp_path / "f.fll"
    p.write_text(FLL.replace("term: yes Triangle 0.000 1.000 1.000", "term: yes Function " + "sin(" * 3000 + "r"
                             + ")" * 3000))
    res = cli("rules", "check", p)
    assert res.code == 3
    assert res.err.splitlines()[0] == (f"{p}:14:9: error[E333]: term 'yes': the formula's function calls are nested "
                                       "too deeply: expected at most 64 levels")


@pytest.mark.parametrize("op", ["and", "or"])
def test_a_long_chain_of_and_or_or_is_legal(cli, tmp_path, op):
    # 5,000 propositions: a chain is one node, so checking, converting and evaluating never recurse
    # per proposition; the chain of 'r is lo' is 'r is lo' (min and max are idempotent)
    chain = f" {op} ".join(["r is lo"] * 5000)
    p = tmp_path / "chain.fll"
    p.write_text(FLL.replace("rule: if r is lo then d is no", f"rule: if {chain} then d is no"))
    plain = tmp_path / "plain.fll"
    plain.write_text(FLL)
    assert cli("rules", "check", p).code == 0
    res = cli("rules", "convert", p, "--to", "fll")
    assert res.code == 0 and f"  rule: if {chain} then d is no\n" in res.out
    data = tmp_path / "r.csv"
    data.write_text("r\n0.1\n0.35\n0.9\n")
    got = cli("eval", "--rules", p, data)
    assert got.code == 0 and got.out == cli("eval", "--rules", plain, data).out


def test_chains_keep_fuzzylite_grouping_and_text():
    from fddcli.errors import Span
    from fddcli.rules.fltree import FlOp, format_fl_node, parse_fl_rule

    def ant(text):
        return parse_fl_rule(f"if {text} then y is z", lambda col: Span("f", 1, col + 1)).antecedent

    a, b, c = (ant(f"{v} is t") for v in "abc")
    assert ant("a is t and b is t and c is t") == FlOp("and", (a, b, c)) == ant("(a is t and b is t) and c is t")
    assert ant("a is t and (b is t and c is t)") == FlOp("and", (a, FlOp("and", (b, c))))
    assert ant("a is t or b is t and c is t") == FlOp("or", (a, FlOp("and", (b, c))))
    for text in ("a is t and b is t and c is t", "a is t and (b is t and c is t)", "(a is t or b is t) and c is t",
                 "a is t or b is t and c is t"):
        assert format_fl_node(ant(text)) == text


# ---------------------------------------------------------------- signals
def _kill_mid_write(tmp_path, argv, target):
    """Run ``python -m fddcli ARGV``, send SIGTERM once the output's temporary sibling holds rows;
    the return code and what the folder holds then."""
    fdd = subprocess.Popen([sys.executable, "-m", "fddcli", "-q", *map(str, argv)], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, env=ENV, cwd=REPO)
    try:
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline and fdd.poll() is None:
            tmp = [p for p in target.parent.iterdir() if p.name.startswith(f".{target.name}.")]
            if tmp and tmp[0].stat().st_size > 0:
                break
            time.sleep(0.05)
        assert fdd.poll() is None, fdd.communicate()
        fdd.send_signal(signal.SIGTERM)
        _, err = fdd.communicate(timeout=120)
    finally:
        fdd.kill()
        fdd.wait()
    return fdd.returncode, err.decode(), sorted(p.name for p in target.parent.iterdir())


def test_sigterm_during_eval_leaves_no_temporary_output(tmp_path):
    data = tmp_path / "in" / "m.csv"
    data.parent.mkdir()
    data.write_text(f"{MOTOR_HEADER}\n" + "0.25,0.5,1,0\n0.75,0.125,0,1\n" * 500_000)
    out = tmp_path / "out" / "o.csv"
    out.parent.mkdir()
    code, err, left = _kill_mid_write(tmp_path, ["eval", "--rules", REPO / "specs" / "motor_winding.yaml", data,
                                                 "-o", out], out)
    assert (code, left) == (-signal.SIGTERM, []), err
    assert "Traceback" not in err


def test_sigterm_during_simulate_leaves_no_temporary_output(tmp_path):
    out = tmp_path / "s.csv"
    code, err, left = _kill_mid_write(tmp_path, ["simulate", REPO / "specs" / "two_tank.yaml", "--duration", "3e4",
                                                 "-o", out], out)
    assert (code, left) == (-signal.SIGTERM, []), err
    assert "Traceback" not in err


def test_sigterm_during_a_fleet_leaves_no_temporary_output_in_the_workers(tmp_path):
    # the workers are terminated by the pool as fdd unwinds; each removes its asset's temporary
    fleet = tmp_path / "in"
    fleet.mkdir()
    for name in ("a1", "a2"):
        (fleet / f"{name}.csv").write_text(f"{MOTOR_HEADER}\n" + "0.25,0.5,1,0\n0.75,0.125,0,1\n" * 300_000)
    out = tmp_path / "out"
    out.mkdir()
    code, err, left = _kill_mid_write(tmp_path, ["eval", "--rules", REPO / "specs" / "motor_winding.yaml", fleet,
                                                 "-o", f"{out}/", "--workers", 2], out / "a1.csv")
    assert (code, left) == (-signal.SIGTERM, []), err


_INTERRUPT_AT_START = textwrap.dedent("""\
    import os, runpy, signal, sys

    class Interrupt:  # Ctrl-C while the command modules are imported
        def find_spec(self, name, path=None, target=None):
            if name == "fddcli.cli.app":
                os.kill(os.getpid(), signal.SIGINT)
            return None

    sys.meta_path.insert(0, Interrupt())
    sys.argv = ["fdd", "--help"]
    runpy.run_module("fddcli", run_name="__main__")
    """)


def test_ctrl_c_during_start_up_is_exit_130_without_a_traceback():
    run = subprocess.run([sys.executable, "-c", with_terminal_sigint(_INTERRUPT_AT_START)], capture_output=True, text=True, env=ENV,
                         cwd=REPO, timeout=300)
    assert (run.returncode, run.stdout, run.stderr) == (130, "", "interrupted\n")


# ---------------------------------------------------------------- a fleet's -o
def _fleet(tmp_path) -> Path:
    d = tmp_path / "assets"
    d.mkdir()
    for name, w in (("m1", 0), ("m2", 1)):
        (d / f"{name}.csv").write_text(f"{MOTOR_HEADER}\n0.25,0.5,1,{w}\n0.75,0.125,0,{w}\n")
    return d


@pytest.mark.parametrize("output", ["o.csv", "new"])
def test_a_fleet_refuses_an_output_that_is_not_a_folder(cli, tmp_path, output):
    out = tmp_path / output
    res = cli("-q", "eval", "-r", REPO / "specs" / "motor_winding.yaml", _fleet(tmp_path), "-o", out, "--workers", 1)
    assert (res.code, res.out) == (2, "")
    assert res.err == (f"{out}: error: a fleet writes one file per asset: -o takes a folder (DIR/), but this is no "
                       "folder; end it in '/' to create it\n")
    assert not out.exists()


def test_a_fleet_writes_into_an_existing_folder_or_one_ending_in_a_slash(cli, tmp_path):
    fleet = _fleet(tmp_path)
    spec = REPO / "specs" / "motor_winding.yaml"
    (tmp_path / "have").mkdir()
    for out in (tmp_path / "have", f"{tmp_path / 'made'}/"):
        res = cli("-q", "eval", "-r", spec, fleet, "-o", out, "--workers", 1)
        assert res.code == 0, res.err
        assert sorted(p.name for p in Path(out).iterdir() if p.suffix == ".csv") == ["m1.csv", "m2.csv"]


# ---------------------------------------------------------------- every error line has a position
@pytest.mark.parametrize("text,row,message", [
    ("1\n\ns0 0 1\na zz\n", 4, "transition to undeclared state 'zz' (from 's0')"),
    ("2\n\ns0 0 0\ns1 0 2\nb s0\nc zz\n", 6, "transition to undeclared state 'zz' (from 's1')"),
    ("1\n# one state\ns0 0 2\na s0\n", 4, "state 's0' announces 2 transitions, but the file ends"),
    ("# nothing\n", 1, "the file is empty; expected the number of states"),
])
def test_fsm_errors_name_their_line(cli, tmp_path, text, row, message):
    p = tmp_path / "tt.fsm"
    p.write_text(text)
    res = cli("des", "convert", p, "-o", tmp_path / "tt.yaml")
    assert (res.code, res.err) == (4, f"{p}:{row}: error: {message}\n")


def test_a_missing_or_unreadable_spec_names_the_file(cli, tmp_path):
    missing = tmp_path / "nope.yaml"
    res = cli("check", missing)
    assert (res.code, res.err) == (3, f"{missing}:1:1: error[E100]: no such file '{missing}'\n")
    (tmp_path / "f").write_text("x")
    under_a_file = tmp_path / "f" / "p.yaml"
    res = cli("simulate", under_a_file)
    assert (res.code, res.err) == (3, f"{under_a_file}:1:1: error[E100]: cannot read '{under_a_file}': Not a directory\n")


def test_output_path_errors_name_the_path(cli, tmp_path):
    spec = REPO / "specs" / "two_tank.yaml"
    res = cli("-q", "simulate", spec, "-o", tmp_path)
    assert (res.code, res.err) == (2, f"{tmp_path}: error: it is a directory; expected a file name for the output\n")
    target = tmp_path / "no" / "x.csv"
    res = cli("-q", "simulate", spec, "-o", target)
    assert (res.code, res.err) == (2, f"{target}: error: cannot write the output: no such directory "
                                      f"'{tmp_path / 'no'}'\n")


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs /proc, where no file can be created")
def test_an_output_that_cannot_be_created_names_the_path(cli):
    res = cli("-q", "simulate", REPO / "specs" / "two_tank.yaml", "-o", "/proc/fdd-out.csv")
    assert (res.code, res.err) == (2, "/proc/fdd-out.csv: error: cannot write the output: No such file or directory\n")


def test_a_fleet_output_that_is_a_file_names_it(cli, tmp_path):
    f = tmp_path / "file.csv"
    f.write_text("x\n")
    res = cli("-q", "eval", "-r", REPO / "specs" / "motor_winding.yaml", _fleet(tmp_path), "-o", f, "--workers", 1)
    assert (res.code, res.err) == (2, f"{f}: error: a fleet writes one file per asset: -o takes a folder (DIR/), "
                                      "but this is a file\n")


def test_fuzzylite_semantics_in_another_notation_names_the_file(cli, tmp_path):
    p = tmp_path / "t.fll"
    p.write_text(FLL)
    res = cli("rules", "convert", p, "--to", "native")
    assert (res.code, res.err) == (3, f"{p}:1:1: error[E333]: '{p}' has fuzzylite semantics, which 'native' cannot "
                                      "hold; convert it to yaml, fll or readable\n")
