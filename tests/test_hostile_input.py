"""Hostile and broken input (issue 11, part 4): one golden test per message, exact text.

Each case is a file a person or a fuzzer could hand fdd; each must end in a
clean exit 3 (spec), 4 (data) or 5 (numerics) with one positioned line, fast,
and without writing the output.
"""
from __future__ import annotations

import os
import sys

import numpy as np
import pytest

PLANT = """\
fdd: 1
kind: plant
name: p
type: ode
parameters: {k: 1.0}
states:
  x: {initial: 1.0}
equations:
  x: "EQ"
outputs:
  y: {expr: "OUT"}
duration: 1
dt: 0.1
scenarios:
  nominal: {}
"""


def _plant(tmp_path, eq="-k*x", out="x", text=None):
    p = tmp_path / "p.yaml"
    p.write_text(text if text is not None else PLANT.replace("EQ", eq).replace("OUT", out))
    return p


def _simulate(cli, tmp_path, path):
    out = tmp_path / "out.csv"
    res = cli("simulate", path, "-o", out)
    assert not out.exists()
    return res


# ---------------------------------------------------------------- expressions
@pytest.mark.parametrize("eq,where,message", [
    ("-k*x + 9^9^9", "9:15: error[E606]", "constant expression overflows: its value is beyond ±1.8e+308"),
    ("-k*x + 2**100000", "9:15: error[E606]", "constant expression overflows: its value is beyond ±1.8e+308"),
    ("-k*x + 1/0", "9:15: error[E606]", "division by zero in a constant expression"),
    ("-k*x + (-8)^(1/3)", "9:18: error[E606]",
     "'(-8) ** 0.333333' has no real value (a negative number to a fractional power)"),
    ("sqrt(-1) - x", "9:7: error[E606]", "'sqrt(-1)' has no finite value"),
    ("log(0) - x", "9:7: error[E606]", "'log(0)' has no finite value"),
    ("exp(1e308) - x", "9:7: error[E606]", "'exp(1e+308)' has no finite value"),
    ("1e999999 - x", "9:7: error[E606]", "number is out of range: expected at most 1.8e+308 in magnitude"),
])
def test_constant_subexpressions_are_checked_before_compiling(cli, tmp_path, eq, where, message):
    p = _plant(tmp_path, eq=eq)
    res = _simulate(cli, tmp_path, p)
    assert res.code == 3
    assert res.err == f"{p}:{where}: {message}\n"


def test_a_constant_that_is_fine_is_not_an_error(cli, tmp_path):
    p = _plant(tmp_path, eq="-k*x + 2^10 - 1024 + sqrt(4) - 2 + (-8)^2 - 64")
    res = cli("simulate", p)
    assert res.code == 0, res.err
    x = [float(ln.split(",")[2]) for ln in res.out.splitlines()[1:]]
    np.testing.assert_allclose(x[-1], np.exp(-1.0), rtol=1e-5)


@pytest.mark.parametrize("op,count,col", [("/", 900, 7), ("+", 6000, 7), ("*", 250, 7)])
def test_long_operator_chains_are_bounded_by_the_tree_height(cli, tmp_path, op, count, col):
    from fddcli.expr import MAX_HEIGHT

    eq = op.join(["x"] * count)
    p = _plant(tmp_path, eq=eq)
    res = _simulate(cli, tmp_path, p)
    assert res.code == 3
    # the chain is left-deep: its MAX_HEIGHT-th operator is the first one over the bound
    offset = 2 * MAX_HEIGHT - 1
    assert res.err == (f"{p}:9:{col + offset}: error[E605]: expression is too deep: expected a tree of at most "
                       f"{MAX_HEIGHT} levels (each operator of a chain counts); split it into definitions\n")


def test_a_chain_under_the_bound_simulates(cli, tmp_path):
    p = _plant(tmp_path, eq="-(" + "+".join(["x"] * 150) + ")/150")
    res = cli("simulate", p)
    assert res.code == 0, res.err


@pytest.mark.parametrize("eq,out,message", [
    ("sqrt(x-2)", "x", "the equation of state 'x' ('sqrt(x-2)') gives nan at t = 0"),
    ("(x-2)^(1/3)", "x", "the equation of state 'x' ('(x-2)^(1/3)') gives nan at t = 0"),
    ("-k*x", "sqrt(x-0.5)", "output 'y' ('sqrt(x-0.5)') gives nan at t = 0.7"),
    ("-k*x", "log(x-0.5)", "output 'y' ('log(x-0.5)') gives nan at t = 0.7"),
    ("-k*x", "exp(1000*x)", "output 'y' ('exp(1000*x)') gives inf at t = 0"),
])
def test_non_finite_values_at_run_time_stop_simulate_with_exit_5(cli, tmp_path, eq, out, message):
    p = _plant(tmp_path, eq=eq, out=out)
    res = _simulate(cli, tmp_path, p)
    assert res.code == 5
    assert res.err == (f"error: {message}; expected a finite value: check the domain of sqrt, log, "
                       "division and powers\n")


def test_nan_in_a_number_field_is_refused(cli, tmp_path):
    text = PLANT.replace("EQ", "-k*x").replace("OUT", "x").replace("{initial: 1.0}", "{initial: 1.0, max: .nan}")
    p = _plant(tmp_path, text=text)
    res = _simulate(cli, tmp_path, p)
    assert res.code == 3
    assert res.err == f"{p}:7:26: error[E204]: 'max' must be a number, but found '.nan'\n"


# ---------------------------------------------------------------- YAML
HEAD = "fdd: 1\nkind: plant\n"


@pytest.mark.parametrize("body,where,message", [
    ("x: " + "[" * 20000 + "]" * 20000 + "\n", "3:103: error[E109]",
     "mappings and lists are nested too deeply: expected at most 100 levels"),
    ("x: " + "{a: " * 20000 + "}" * 20000 + "\n", "3:400: error[E109]",
     "mappings and lists are nested too deeply: expected at most 100 levels"),
    ("x:\n" + "".join("  " * i + "-\n" for i in range(1, 3000)), "103:201: error[E109]",
     "mappings and lists are nested too deeply: expected at most 100 levels"),
    ("a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 9)}]\n" for i in range(8)),
     "3:14: error[E114]", "aliases ('*name') expand the document to more than 13,970 values here; "
                          "write the values out or use fewer aliases"),
    ("zz: &r [*r]\n", "3:5: error[E114]",
     "recursive alias: this anchored value contains an alias ('*name') of itself"),
    ("zz: &r {a: *r}\n", "3:5: error[E114]",
     "recursive alias: this anchored value contains an alias ('*name') of itself"),
    ("b: \x1f2\n", "3:4: error[E100]",
     "invalid YAML: unacceptable character #x001f (a control character); remove it or quote it as an escape"),
], ids=["flow-lists", "flow-maps", "block-lists", "alias-bomb", "recursive-list", "recursive-map", "control"])
def test_hostile_yaml_is_a_positioned_spec_error(cli, tmp_path, body, where, message):
    p = tmp_path / "s.yaml"
    p.write_text(HEAD + body)
    res = _simulate(cli, tmp_path, p)
    assert res.code == 3
    assert res.err == f"{p}:{where}: {message}\n"


def test_a_few_aliases_are_fine(tmp_path):
    from fddcli.spec.loader import load_yaml

    tree, _ = load_yaml("a: &t [1, 2]\nb: *t\nc: {d: *t}\n", "s.yaml")
    assert tree == {"a": [1, 2], "b": [1, 2], "c": {"d": [1, 2]}}


def _special_files(tmp_path):
    d = tmp_path / "dir.yaml"
    d.mkdir()
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    return [(d, "a directory"), (fifo, "a FIFO (named pipe)"), ("/dev/zero", "a character device")]


@pytest.mark.skipif(sys.platform == "win32", reason="FIFOs and /dev/zero are POSIX")
def test_a_directory_fifo_or_device_is_not_read_as_a_spec(cli, tmp_path):
    for path, what in _special_files(tmp_path):
        res = _simulate(cli, tmp_path, path)
        assert res.code == 3
        assert res.err == (f"{path}:1:1: error[E108]: cannot read '{path}': it is {what}; expected a regular file "
                           "(use '-' to read standard input where it is accepted)\n")


@pytest.mark.skipif(sys.platform == "win32", reason="FIFOs and /dev/zero are POSIX")
def test_a_fifo_or_device_is_not_read_as_data(cli, tmp_path, repo):
    # a directory of data files is a fleet run (several assets), not an error
    for path, what in _special_files(tmp_path)[1:]:
        res = cli("eval", "--rules", repo / "specs/motor_winding.yaml", path)
        assert res.code == 4
        assert res.err == (f"{path}: error: cannot read the file: it is {what}; expected a regular file "
                           "(use '-' to read standard input where it is accepted)\n")


def test_a_spec_over_16_mb_is_refused_unread(cli, tmp_path):
    p = tmp_path / "big.yaml"
    with open(p, "wb") as fh:
        fh.truncate(16 * 2**20 + 1)  # sparse: nothing is written or read
    res = _simulate(cli, tmp_path, p)
    assert res.code == 3
    assert res.err == (f"{p}:1:1: error[E108]: cannot read '{p}': it is too large (16.0 MB); "
                       "expected at most 16.0 MB\n")


# ---------------------------------------------------------------- importers
@pytest.mark.parametrize("text,row,message", [
    ("-3\n", 1, "expected a positive number of states, but found '-3'"),
    ("0\n", 1, "expected a positive number of states, but found '0'"),
    ("1\n\ns0 7 0\n", 3, "expected the marked flag 0 or 1, but found '7'"),
    ("2\n\ns0 0 -1\n", 3, "expected a transition count of 0 or more, but found '-1'"),
    ("1\n\ns0 0 1\na s0 zz o\n", 4, "expected 'c' or 'uc' (controllable or not), but found 'zz'"),
    ("1\n\ns0 0 1\na s0 c x\n", 4, "expected 'o' or 'uo' (observable or not), but found 'x'"),
    ("2\n\ns0 0 0\ns0 0 0\n", 4, "state 's0' is declared twice (first at line 3)"),
    ("200000\n", 1, "expected 200000 state blocks, but the file ends after 0"),
])
def test_broken_fsm_files(cli, tmp_path, text, row, message):
    p = tmp_path / "m.fsm"
    p.write_text(text)
    out = tmp_path / "m.yaml"
    res = cli("des", "convert", p, "-o", out)
    assert res.code == 4
    assert res.err == f"{p}:{row}: error: {message}\n"
    assert not out.exists()


def test_a_valid_fsm_still_reads(tmp_path):
    from fddcli.des.formats import read_fsm

    p = tmp_path / "m.fsm"
    p.write_text("2\n\ns0\t0\t2\na\ts1\tc\to\nf\ts1\tuc\tuo\n\ns1\t1\t1\na\ts1\n")
    auto = read_fsm(p)
    assert auto.places == ("s0", "s1") and auto.events == ("a", "f")
    assert list(auto.observable) == [True, False] and auto.marked == ("s1",)


def test_a_model_too_large_for_memory_is_refused_before_allocating():
    """A crisp model keeps its edge list; the dense matrices are sized before numpy is asked for them."""
    from fddcli.des.model import from_edges
    from fddcli.errors import DataError

    n = 200_000
    places = [f"s{i}" for i in range(n)]
    auto = from_edges(places, ["a", "f"], [("s0", "a", "s1")], ["s0"])
    assert auto.edges()[0].tolist() == [0]
    with pytest.raises(DataError) as exc:
        auto.structure
    assert exc.value.render() == (
        "model: error: the model is too large: 200,000 states and 2 events need 596.0 GiB for the transition matrices "
        "(|events|·|states|² numbers), more than the 0.4 GiB allowed; 'fdd diagnosability', 'fdd des convert' "
        "and 'fdd des dot' work on it without them")


def test_fis_without_system_section(cli, tmp_path):
    p = tmp_path / "r.fis"
    p.write_text("[Input1]\nName='x'\nRange=[0 1]\nNumMFs=1\nMF1='a':'trimf',[0 0.5 1]\n")
    out = tmp_path / "r.yaml"
    res = cli("rules", "convert", p, "--to", "yaml", "-o", out)
    assert res.code == 3
    assert res.err == f"{p}:1:1: error[E331]: missing section '[System]'\n"
    assert not out.exists()
