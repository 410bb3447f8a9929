"""Command-line ergonomics (#11 part 5): option placement, command order, examples, option names."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from fddcli.cli import manpage
from fddcli.cli.app import PIPELINE, hoist_global_options
from fddcli.cli.examples import EXAMPLES

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
DATA = REPO / "data"


@pytest.mark.parametrize("argv, want", [
    (["eval", "--rules", "r.yaml", "x.csv", "-q"], ["-q", "eval", "--rules", "r.yaml", "x.csv"]),
    (["-q", "eval", "x.csv", "--color", "never", "--debug"], ["-q", "--color", "never", "--debug", "eval", "x.csv"]),
    (["rules", "show", "--color=always", "f.yaml"], ["--color=always", "rules", "show", "f.yaml"]),
    (["--color", "never", "eval", "x"], ["--color", "never", "eval", "x"]),
    (["eval", "--", "-q"], ["eval", "--", "-q"]),
    (["--version"], ["--version"]),
])
def test_hoist_global_options(argv, want):
    assert hoist_global_options(argv) == want


def test_global_options_after_the_command(cli):
    before = cli("-q", "eval", "--rules", SPECS / "motor_winding.yaml", DATA / "motor_residuals.csv")
    after = cli("eval", "--rules", SPECS / "motor_winding.yaml", DATA / "motor_residuals.csv", "-q")
    assert after.code == before.code == 0 and after.out == before.out and after.err == before.err == ""
    loud = cli("eval", "--rules", SPECS / "motor_winding.yaml", DATA / "motor_residuals.csv", "--color", "never")
    assert loud.code == 0 and "winding_next" in loud.err
    bad = cli("simulate", "nope.yaml", "--debug")
    assert bad.code == 3 and "Traceback" in bad.err


def test_help_lists_commands_in_pipeline_order(cli):
    res = cli("--help")
    listed = re.findall(r"^  ([a-z]+) ", res.out.split("Commands:")[1], re.M)
    assert listed == PIPELINE


def _doc_commands() -> set[str]:
    """Every command line of README.md and docs/**/*.md (console '$ ' lines and sh block lines)."""
    out = set()
    for page in [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]:
        for block in re.findall(r"^```(?:console|sh)\n(.*?)^```", page.read_text(), re.S | re.M):
            for line in block.splitlines():
                out.add(line[2:] if line.startswith("$ ") else line)
    return out


def test_every_command_has_examples_taken_verbatim_from_the_docs():
    docs = _doc_commands()
    for node in manpage.command_tree():
        lines = manpage.examples(node.path)
        assert lines, f"'{node.title}' has no example in fddcli/cli/examples.py EXAMPLES"
        for line in lines:
            assert line in docs, f"example of '{node.title}' is in no README/docs block: {line}"
            words = line.split("|")[0].split()
            assert words[0] == "fdd"
    assert set(EXAMPLES) <= {" ".join(n.path) for n in manpage.command_tree()}


def test_help_and_man_page_show_the_examples(cli):
    res = cli("diagnose", "--help")
    assert res.code == 0
    assert res.out.split("Examples:\n", 1)[1].splitlines()[0].strip() == EXAMPLES["diagnose"][0]
    page = (REPO / "man" / "man1" / "fdd-diagnose.1").read_text()
    assert ".SH EXAMPLES" in page and manpage.roff_escape(EXAMPLES["diagnose"][0]) in page
    group = cli("rules", "--help")
    assert "Examples:" in group.out and "fdd rules check" in group.out.split("Examples:")[1]


def test_rules_convert_and_des_convert_select_the_format_the_same_way(cli, tmp_path):
    # --to names the format; without it the suffix of -o does, in both commands
    for fmt, suffix in (("fis", ".fis"), ("fll", ".fll"), ("yaml", ".yaml")):
        by_suffix, by_to = tmp_path / f"a{suffix}", tmp_path / f"b{suffix}.txt"
        assert cli("rules", "convert", SPECS / "motor_winding.yaml", "--system", "fdes", "-o", by_suffix).code == 0
        assert cli("rules", "convert", SPECS / "motor_winding.yaml", "--system", "fdes", "--to", fmt,
                   "-o", by_to).code == 0
        assert by_suffix.read_text() == by_to.read_text()
    valve = SPECS / "examples" / "valve_des.yaml"
    for fmt in ("gen", "fsm", "dot", "yaml"):
        by_suffix, by_to = tmp_path / f"v.{fmt}", tmp_path / f"w{fmt}.txt"
        assert cli("des", "convert", valve, "-o", by_suffix).code == 0
        assert cli("des", "convert", valve, "--to", fmt, "-o", by_to).code == 0
        assert by_suffix.read_text() == by_to.read_text()
    res = cli("des", "convert", valve, "-o", "-", "--to", "gen")
    assert res.code == 0 and res.out == (tmp_path / "v.gen").read_text()
    for argv in (("rules", "convert", SPECS / "motor_winding.yaml", "--system", "fdes"),
                 ("des", "convert", valve, "-o", tmp_path / "x.txt")):
        res = cli(*argv)
        assert res.code == 2 and res.err.startswith("error: give the output format with --to (")
    res = cli("des", "convert", valve, "--to", "xml", "-o", tmp_path / "x.gen")
    assert res.code == 2 and "expected one of gen, fsm, yaml, dot, but found 'xml'" in res.err


def test_fault_columns_are_named_alike_in_simulate_and_estimate(cli, tmp_path):
    import json

    run = tmp_path / "run.csv"
    assert cli("-q", "simulate", SPECS / "quadruple_tank.yaml", "--scenario", "leak_tank1_noiseless",
               "--duration", "400", "-o", run).code == 0
    header = run.read_text().split("\n", 1)[0].split(",")
    res = cli("-q", "identify", SPECS / "quadruple_tank.yaml", run, "--window", "350:400", "--starts", "1",
              "--faults", "fault.a_leak1,a_leak2", "--json")
    assert res.code == 0
    faults = json.loads(res.out)["faults"]
    assert {f["name"] for f in faults} == {"a_leak1", "a_leak2"}
    for f in faults:
        assert f["column"] == f"fault.{f['name']}" and f["column"] in header
    top = min(faults, key=lambda f: f["rank"])
    truth = float(run.read_text().splitlines()[-1].split(",")[header.index(top["column"])])
    assert top["name"] == "a_leak1" and top["estimate"] == pytest.approx(truth, rel=0.05)


@pytest.mark.parametrize("argv", [
    ["eval", "-r", "specs/motor_winding.yaml", "{big}"],          # rows written by the data layer
    ["simulate", "specs/quadruple_tank.yaml", "--scenario", "leak_tank1"],  # text written by the command itself
])
def test_a_reader_that_stops_early_is_not_a_fault(tmp_path, argv):
    """`fdd ... | head -1`: the broken pipe ends fdd with exit 0 and no message (click alone exits 1)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    big = tmp_path / "big.csv"
    rows = "\n".join(f"{0.01 * (k % 90):.2f},0.1,1,0" for k in range(200_000))
    big.write_text("speed_residual,current_residual,zero_winding,winding\n" + rows + "\n")
    proc = subprocess.Popen([sys.executable, "-m", "fddcli", "-q", *[a.format(big=big) for a in argv]],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=repo,
                            env={**os.environ, "PYTHONPATH": str(repo)})
    assert proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0
    assert err == ""
