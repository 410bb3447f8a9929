"""Small commands start like small programs: they load only what their work needs (issue 31 part 3).

Each case runs fdd in a fresh interpreter (what a shell pipeline pays) and
reads ``sys.modules`` when the command is done: ``fdd --help``, ``fdd check``
and ``fdd eval`` over the shipped 50-row residuals load neither numba, scipy,
matplotlib nor polars (a small rule evaluation runs on numpy, fddcli/compile/vector.py;
a small table is read and written by the data layer's exact Python paths, whose bytes
are polars' own: checked here), a command loads only the command modules that register
it, and only the API areas it calls. bench/bench_startup.py measures the time.
"""
from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import typer

from fddcli.cli import app as app_module

REPO = Path(__file__).resolve().parents[1]
HEAVY = ("numba", "scipy", "matplotlib", "skfuzzy", "polars")


def _run(argv: list[str], tmp_path) -> dict:
    code = ("import json, sys\n"
            "from fddcli.cli.app import main\n"
            f"code = main({argv!r})\n"
            "sys.stdout.flush()\n"
            "sys.stderr.write('\\nMODULES ' + json.dumps({'code': code, 'modules': sorted(sys.modules)}) + '\\n')\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stderr.rsplit("MODULES ", 1)[1])


@pytest.mark.parametrize("argv", [
    ["--help"],
    ["check", "specs/motor_winding.yaml"],
    ["eval", "--rules", "specs/motor_winding.yaml", "data/motor_residuals.csv", "-o", "{tmp}/out.csv"],
], ids=["help", "check", "eval"])
def test_small_commands_load_no_numba_scipy_matplotlib_or_polars(argv, tmp_path):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    got = _run(argv, tmp_path)
    assert got["code"] == 0
    loaded = [m for m in HEAVY if m in got["modules"]]
    assert loaded == [], f"'fdd {' '.join(argv)}' loads {loaded}"
    if argv[0] == "eval":
        lines = (tmp_path / "out.csv").read_text().splitlines()
        assert len(lines) == 51 and lines[-1] == "0.03,1,1,0,0.7740677966101694,0.22593220338983064"
        api = {m for m in got["modules"] if m.startswith("fddcli.api.")}
        assert api <= {f"fddcli.api.{m}" for m in ("rules", "common", "results", "model", "structure")}, api
    if argv[0] == "check":  # a spec check builds no result models (some 70 dataclasses)
        assert "fddcli.api.results" not in got["modules"]


def _touched(app) -> dict[str, int]:
    """Each top-level command of a typer app and the size of its subtree (a group's subcommands)."""
    out = {c.name or c.callback.__name__: 0 for c in app.registered_commands}
    for g in app.registered_groups:
        out[g.name] = 1 + len(g.typer_instance.registered_commands) + len(g.typer_instance.registered_groups)
    return out


def test_command_names_say_what_each_module_registers():
    """app.COMMAND_NAMES (what lets 'fdd NAME' load only NAME's modules) is what each register() does."""
    fresh = typer.Typer()
    found = {}
    for module in app_module.COMMAND_MODULES:
        before = _touched(fresh)
        importlib.import_module(f"fddcli.cli.{module}").register(fresh)
        after = _touched(fresh)
        found[module] = tuple(sorted(n for n in after if before.get(n) != after[n]))
    listed = {m: tuple(sorted(n)) for m, n in app_module.COMMAND_NAMES.items() if m in found}
    assert listed == {m: found[m] for m in listed}, "fix COMMAND_NAMES in fddcli/cli/app.py"
    assert set(app_module.COMMAND_NAMES) <= set(app_module.COMMAND_MODULES)


def test_a_command_loads_only_its_modules(tmp_path):
    got = _run(["eval", "--rules", "specs/motor_winding.yaml", "data/motor_residuals.csv", "-o",
                str(tmp_path / "o.csv")], tmp_path)
    commands = {m.rsplit(".", 1)[1] for m in got["modules"] if m.startswith("fddcli.cli.") and m.endswith("_cmd")}
    others = {m for m, names in app_module.COMMAND_NAMES.items() if "eval" not in names} - {"check_cmd", "rules_cmd"}
    assert commands & others == set(), f"'fdd eval' loads {sorted(commands & others)}"
    helped = _run(["--help"], tmp_path)
    assert {f"fddcli.cli.{m}" for m in app_module.COMMAND_MODULES} <= set(helped["modules"])


def test_in_process_commands_after_a_lazy_start_see_every_command(cli, repo, tmp_path):
    """One process running several commands (the tests' cli fixture, the API) registers each as needed."""
    assert cli("eval", "--rules", repo / "specs" / "motor_winding.yaml", repo / "data" / "motor_residuals.csv",
               "-o", tmp_path / "o.csv").code == 0
    assert cli("rules", "check", repo / "specs" / "motor_winding.yaml").code == 0
    res = cli("--help")
    assert res.code == 0 and all(f"  {n}" in res.out for n in ("check", "eval", "diagnose", "report", "schema"))


def _special_table(rng, n: int, m: int) -> np.ndarray:
    """Values whose text is easy to get wrong: -0.0, NaN, infinities, 1e-5..1e-4 (polars lays those out
    differently), whole numbers about 1e15, subnormals, and random magnitudes."""
    special = np.array([0.0, -0.0, np.nan, np.inf, -np.inf, 1e-5, 1.5e-5, -2.5e-5, 9.99e-5, 1e-4, 1e15, -1e15,
                        1e16, 123456789012345.0, 5e-324, 1e300, 1.0, 3.0, 0.1, 1 / 3, 2.0 ** 53, 1e22, 1e-7])
    d = rng.choice(special, (n, m))
    return np.where(rng.random((n, m)) < 0.5, rng.standard_normal((n, m)) * 10.0 ** rng.integers(-8, 18, (n, m)), d)


def test_python_rows_are_the_bytes_polars_writes(monkeypatch):
    """A small output is written without polars (fddcli.data.text._python_rows): the same bytes."""
    import polars  # noqa: F401  (rows_text's polars path)
    from fddcli.data import text

    rng = np.random.default_rng(31)
    for trial in range(120):
        d = _special_table(rng, int(rng.integers(1, 30)), int(rng.integers(1, 6)))
        if trial % 3 == 0:
            d = np.round(d)  # whole columns: the number style's integer path
        styles = [str(rng.choice(text.STYLES)) for _ in range(d.shape[1])]
        sep = "\t" if trial % 5 == 0 else ","
        by_polars = text.rows_text(d, styles, sep)
        with monkeypatch.context() as mp:
            mp.delitem(sys.modules, "polars")
            mp.setattr(text, "_small_left", text.SMALL_CELLS)
            assert text._python_rows(d, styles, sep) == by_polars, (d, styles)
    with monkeypatch.context() as mp:  # the budget: past it (or with polars loaded) polars writes
        mp.delitem(sys.modules, "polars")
        mp.setattr(text, "_small_left", 5)
        assert text._python_rows(np.zeros((2, 3)), ["number"] * 3, ",") is None
    assert text._python_rows(np.zeros((1, 1)), ["number"], ",") is None


def test_a_small_file_reads_to_the_numbers_polars_reads(monkeypatch, tmp_path):
    """A small block is parsed by the exact parser while polars is not loaded (fddcli.data.read._small):
    the same tables, bit for bit, as polars' parser gives."""
    import polars  # noqa: F401
    from fddcli.data import read

    rng = np.random.default_rng(3)
    d = _special_table(rng, 40, 4)
    d[~np.isfinite(d)] = 0.5
    cells = [[repr(float(v)) for v in row] for row in d]
    cells[3][1], d[3, 1] = "1e-05", 1e-05
    cells[7][2], d[7, 2] = '"2.5"', 2.5
    text = "a,b,c,d\n" + "".join(",".join(row) + ("\r\n" if i % 7 == 3 else "\n") for i, row in enumerate(cells))
    path = tmp_path / "t.csv"
    path.write_text(text)
    assert read.parse_fast(text.split("\n", 1)[1].encode(), 4, False) is not None  # polars reads it all

    def tables():
        return [(t.columns, t.data.tobytes(), t.first_row, None if t.rows is None else t.rows.tolist())
                for t in read.iter_table_chunks(str(path), chunk_rows=16)]

    monkeypatch.setattr(read, "_small_left", 0)
    by_polars = tables()
    with monkeypatch.context() as mp:
        mp.delitem(sys.modules, "polars")
        mp.setattr(read, "_small_left", read.SMALL_BYTES)
        assert read._small(b"1,2\n") and tables() == by_polars
        mp.setattr(read, "_small_left", 2)
        assert not read._small(b"1,2\n")
    assert by_polars[0][1] == np.ascontiguousarray(np.asarray(d[:16], np.float64)).tobytes()


def test_api_areas_load_on_first_use():
    """fddcli.api imports an area module when one of its functions is first used; every name resolves."""
    code = ("import sys, fddcli.api as api\n"
            "assert [m for m in sys.modules if m.startswith('fddcli.api.')] == []\n"
            "assert api.load_rules.__module__ == 'fddcli.api.rules' and 'fddcli.api.des' not in sys.modules\n"
            "import fddcli.api.tune\n"
            "assert callable(api.tune) and api.tune.__module__ == 'fddcli.api.tune'\n"
            "assert all(callable(getattr(api, n)) or n == 'structure' for n in api.__all__)\n"
            "assert set(api.__all__) <= set(dir(api))\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert run.returncode == 0, run.stderr


def test_the_streams_solvers_load_without_scipy_integrates_package(tmp_path):
    """fdd simulate steps scipy's own LSODA/RK45 classes without importing scipy.integrate's package
    (scipy.special, scipy.optimize: fddcli/simulate/solvers.py); a later import of the package
    exports those same classes and everything else."""
    got = _run(["simulate", "specs/two_tank.yaml", "--duration", "20", "-o", str(tmp_path / "m.csv")], tmp_path)
    assert got["code"] == 0
    assert not {"scipy.integrate", "scipy.special", "scipy.optimize"} & set(got["modules"])
    code = ("import sys\n"
            "from fddcli.simulate.solvers import solver\n"
            "light = {m: solver(m) for m in ('LSODA', 'RK45', 'DOP853')}\n"
            "assert not {'scipy.integrate', 'scipy.special', 'scipy.optimize'} & set(sys.modules)\n"
            "import scipy.integrate\n"
            "from scipy.integrate import solve_ivp, quad\n"
            "assert all(getattr(scipy.integrate, m) is c for m, c in light.items())\n"
            "assert solver('Radau') is scipy.integrate.Radau and solver('LSODA') is light['LSODA']\n"
            "sol = solve_ivp(lambda t, y: -y, (0.0, 1.0), [1.0], method=light['LSODA'], rtol=1e-10, atol=1e-12)\n"
            "assert abs(sol.y[0, -1] - 0.36787944117144233) < 1e-8 and abs(quad(lambda x: x, 0, 1)[0] - 0.5) < 1e-12\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert run.returncode == 0, run.stderr


def test_plain_lines_parse_to_what_the_row_by_row_parser_reads():
    """fddcli.data.read.parse_plain (every cell through float() at once) gives parse_rows' numbers, and
    declines (None) every block parse_rows must read itself: blank lines, ragged rows, quotes, empty or
    non-numeric cells, non-finite values where they are not allowed."""
    from fddcli.data import read

    rng = np.random.default_rng(5)
    d = _special_table(rng, 60, 4)
    cells = [[repr(float(v)) for v in row] for row in d]
    cells[1][0], cells[2][1], cells[3][2], cells[4][3] = " 1.5 ", "1_0", "-0", "1E3\r"
    lines = [",".join(row) for row in cells]
    cols = ("a", "b", "c", "d")
    for allow in (True, False):
        got = read.parse_plain(lines, 4, allow)
        if allow:
            want, rows = read.parse_rows(lines, cols, "t.csv", 2, True, False)
            assert got.tobytes() == want.tobytes() and rows.tolist() == list(range(2, 62))
        else:
            assert got is None  # the table holds NaN and infinities
    finite = [",".join(repr(float(v)) if np.isfinite(v) else "0.5" for v in row) for row in d]
    assert read.parse_plain(finite, 4, False).tobytes() == read.parse_rows(finite, cols, "t", 2, False, False)[0].tobytes()
    for bad in ("", "  ", "1,2,3", "1,2,3,4,5", '1,"2",3,4', "1,,3,4", "1,x,3,4"):
        assert read.parse_plain(finite[:3] + [bad] + finite[3:], 4, True) is None, bad


def test_residuals_on_a_pipe_loads_its_solvers_before_its_input_arrives(tmp_path):
    """'simulate | residuals': residuals loads the ODE solvers while it waits for its input
    (fddcli.cli.app.PIPE_WARM), not after the last row; the writer of the pipe here waits for them."""
    sim = tmp_path / "sim.csv"
    made = subprocess.run([sys.executable, "-m", "fddcli", "simulate", "specs/two_tank.yaml", "--duration", "20",
                           "-o", str(sim)], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert made.returncode == 0, made.stderr
    code = ("import os, sys, threading, time\n"
            "r, w = os.pipe()\n"
            "os.dup2(r, 0)\n"
            "sys.stdin = os.fdopen(0, 'r')\n"
            "early = []\n"
            "def feed():\n"
            "    t = time.monotonic()\n"
            "    while 'scipy.integrate._ivp.lsoda' not in sys.modules and time.monotonic() - t < 60:\n"
            "        time.sleep(0.01)\n"
            "    early.append('scipy.integrate._ivp.lsoda' in sys.modules)\n"
            f"    os.write(w, open({str(sim)!r}, 'rb').read())\n"
            "    os.close(w)\n"
            "threading.Thread(target=feed, daemon=True).start()\n"
            "from fddcli.cli.app import main\n"
            f"code = main(['-q', 'residuals', 'specs/two_tank.yaml', '-', '-o', {str(tmp_path / 'r.csv')!r}])\n"
            "assert code == 0 and early == [True], (code, early)\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=180)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "r.csv").read_text().startswith("time,r.")
    # diagnose on a pipe: its rule path (fddcli.compile.scalar) and its table are loaded before its input
    code = (code.replace("scipy.integrate._ivp.lsoda", "fddcli.compile.scalar").replace(str(sim), "data/motor_residuals.csv")
            .replace("['-q', 'residuals', 'specs/two_tank.yaml', '-',",
                     "['diagnose', '--rules', 'specs/motor_winding.yaml', '-', '--exit-zero',"))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=180)
    assert run.returncode == 0, run.stderr


def test_simulate_off_a_terminal_loads_no_progress_bar(tmp_path):
    # stderr is a pipe here: the bar would not show, so rich is not loaded for it (about 0.1 s)
    got = _run(["simulate", "specs/three_tank.yaml", "--duration", "5", "-o", str(tmp_path / "run.csv")], tmp_path)
    assert got["code"] == 0 and (tmp_path / "run.csv").read_text().count("\n") == 7  # header, t = 0 … 5
    assert not {"rich.progress", "rich.console"} & set(got["modules"])
