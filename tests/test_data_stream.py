"""Streaming: every row-wise command gives the same bytes whatever the chunk size (1, 7, all rows),
which equals the single-pass library result; state (detector, latch, super-event history, places,
lags, the sample step) is carried across chunk boundaries. Peak memory does not grow with the input."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fddcli.data import read_table, write_table

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
CHUNKS = ("1", "7", "1000000")


def _runs(cli, *args):
    """stdout of ``fdd ARGS --chunk-rows N`` for each chunk size (all equal), and its exit code."""
    outs = []
    for n in CHUNKS:
        res = cli(*args, "--chunk-rows", n)
        assert res.code in (0, 1), res.err
        outs.append((res.code, res.out))
    assert outs[0] == outs[1] == outs[2]
    return outs[0][1]


def test_eval_chunks(cli, tmp_path):
    rng = np.random.default_rng(0)
    x = np.column_stack([rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50), rng.random(50), rng.random(50)])
    f = tmp_path / "in.csv"
    write_table(["speed_residual", "current_residual", "zero_winding", "winding"], x, str(f))
    out = _runs(cli, "eval", "--rules", SPECS / "motor_winding.yaml", "--kind", "fdeds", f)
    summaries = {cli("eval", "--rules", SPECS / "motor_winding.yaml", "--kind", "fdeds", f, "--json",
                     "--chunk-rows", n).out for n in CHUNKS}
    assert len(summaries) == 1 and json.loads(summaries.pop())["samples"] == 50
    from fddcli.compile.check import check_fuzzy, load_fuzzy
    from fddcli.compile.program import compile_system

    program = compile_system(check_fuzzy(load_fuzzy(str(SPECS / "motor_winding.yaml")))["fdeds"])
    t = read_table(str(tmp_path / "in.csv"))
    X = t.select(program.input_names)
    write_table([*program.input_names, *program.output_names], np.hstack([X, program.evaluate(X)]),
                str(tmp_path / "ref.csv"))
    assert out == (tmp_path / "ref.csv").read_text()


def _events(tmp_path, n=40, seed=1, events=("alpha", "beta", "sigma")):
    rng = np.random.default_rng(seed)
    mu = rng.random((n, len(events)))
    f = tmp_path / "ev.csv"
    write_table(["time", *events], np.column_stack([np.arange(n) * 0.5, mu]), str(f))
    return f, mu


@pytest.mark.parametrize("spec", ["actuator_fdes.yaml", "actuator_fdeds.yaml"])
def test_des_run_chunks_equal_the_single_trajectory(cli, tmp_path, spec):
    f, mu = _events(tmp_path, events=("alpha", "beta") if "fdeds" in spec else ("alpha", "beta", "sigma"))
    out = _runs(cli, "des", "run", SPECS / "examples" / spec, f)
    from fddcli.des.model import load_model
    from fddcli.des.run import simulate

    auto = load_model(str(SPECS / "examples" / spec))
    traj = simulate(auto, auto.initial[None], mu[None])[0]
    got = np.loadtxt(out.splitlines()[1:], delimiter=",")
    assert out.splitlines()[0] == "step,time," + ",".join(auto.places)
    np.testing.assert_array_equal(got[:, 0], np.arange(len(traj)))
    np.testing.assert_array_equal(got[:, 2:], traj)


def test_des_run_solve_ivp_chunks(cli, tmp_path):
    f, _ = _events(tmp_path, 12, events=("alpha", "beta"))
    _runs(cli, "des", "run", SPECS / "examples" / "actuator_fdeds.yaml", f, "--integrator", "solve_ivp")


def test_observability_chunks(cli, tmp_path):
    f, _ = _events(tmp_path)
    state = tmp_path / "q.csv"
    assert cli("des", "run", SPECS / "examples" / "actuator_fdes.yaml", f, "-o", state).code == 0
    out = _runs(cli, "observability", state)
    assert out.splitlines()[0] == "time,fo" and len(out.splitlines()) == 42
    docs = {cli("observability", state, "--json", "--chunk-rows", n).out for n in CHUNKS}
    assert len(docs) == 1


def test_simulate_and_residuals_write_the_same_bytes_in_any_chunking(cli, tmp_path):
    # both compute over the whole horizon (an adaptive ODE solve, noise drawn for every sample) and
    # then write a chunk at a time: the text equals the trajectory's own CSV (Trajectory.to_csv)
    args = ("simulate", SPECS / "two_tank.yaml", "--duration", "30", "--dt", "0.1", "--seed", "3")
    sim = _runs(cli, *args)
    from fddcli import api

    traj = api.simulate(api.load_plant(str(SPECS / "two_tank.yaml")), "nominal", duration=30.0, dt=0.1, seed=3)
    assert sim == traj.to_csv() and len(sim.splitlines()) == 302
    (tmp_path / "sim.csv").write_text(sim)
    res = _runs(cli, "residuals", SPECS / "two_tank.yaml", tmp_path / "sim.csv")
    table = api.residuals(str(SPECS / "two_tank.yaml"), str(tmp_path / "sim.csv"))
    write_table(list(table.columns), table.data, str(tmp_path / "ref.csv"))
    assert res == (tmp_path / "ref.csv").read_text() and res.splitlines()[0].startswith("time,r.")


def test_detect_with_lags_and_persistence_chunks(cli, tmp_path):
    rng = np.random.default_rng(3)
    train = rng.standard_normal((300, 3))
    train[:, 2] += train[:, 0]
    write_table(["a", "b", "c"], train, str(tmp_path / "train.csv"))
    assert cli("pca", "fit", tmp_path / "train.csv", "--lags", "2", "-o", tmp_path / "m.yaml").code == 0
    test = rng.standard_normal((60, 3))
    test[30:, 1] += 4.0
    write_table(["time", "a", "b", "c"], np.column_stack([np.arange(60) * 0.1, test]), str(tmp_path / "t.csv"))
    out = _runs(cli, "detect", tmp_path / "t.csv", "--monitor", tmp_path / "m.yaml", "--persist", "3")
    alarm = [ln.split(",")[5] for ln in out.splitlines()[1:]]
    assert alarm[:30].count("1") < alarm[30:].count("1")


def _heli_residuals(path, n=90, seed=4):
    rng = np.random.default_rng(seed)
    r = rng.normal(0, 0.01, (n, 6))
    r[40:, 2] += 0.4
    r[40:, 3] -= 0.2
    cols = ["time"] + [f"r.y_{c}" for c in "uvwpqr"]
    write_table(cols, np.column_stack([np.arange(n) * 0.02, r]), str(path))
    return path


def test_diagnose_super_events_detector_chunks_equal_the_single_pass_run(cli, tmp_path):
    data = _heli_residuals(tmp_path / "r.csv")
    spec = SPECS / "helicopter_diagnoser.yaml"
    out = _runs(cli, "diagnose", "--rules", spec, data, "--exit-zero")
    docs = {cli("diagnose", "--rules", spec, data, "--json", "--exit-zero", "--chunk-rows", n).out for n in CHUNKS}
    assert len(docs) == 1
    from fddcli.diagnose.build import build
    from fddcli.diagnose.stream import run
    from fddcli.spec.document import load_spec

    res = run(build(load_spec(str(spec), ("diagnoser", "fuzzy"))), read_table(str(data)))
    with_thr = [i for i, t in enumerate(res.thresholds) if not np.isnan(t)]
    write_table(["time", *res.place_names, *(f"alarm.{res.place_names[i]}" for i in with_thr)],
                np.column_stack([res.time, res.degrees, res.alarms[:, with_thr].astype(float)]), str(tmp_path / "ref.csv"))
    assert out == (tmp_path / "ref.csv").read_text()
    assert json.loads(docs.pop())["detected_at"] == pytest.approx(res.time[np.argmax(res.gate)])


def test_diagnose_fdeds_step_from_the_time_column_chunks(cli):
    out = _runs(cli, "diagnose", "--rules", SPECS / "motor_winding.yaml", REPO / "data" / "motor_residuals.csv",
                "--kind", "fdeds", "--exit-zero")
    assert len(out.splitlines()) == 51


def _peak_rss_mb(rows: int, tmp: Path) -> float:
    code = f"""
import resource, sys
import numpy as np
from fddcli.data import write_table
rng = np.random.default_rng(0)
path = {str(tmp / f'big{rows}.csv')!r}
from fddcli.data import open_table
with open_table(path, ['time', 'G', 'P', 'Q']) as w:
    for s in range(0, {rows}, 100000):
        n = min(100000, {rows} - s)
        w.write(np.column_stack([np.arange(s, s + n) * 0.1, rng.random((n, 3))]))
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
from fddcli.cli.app import main
code = main(['-q', 'observability', path, '-o', {str(tmp / 'fo.csv')!r}])
assert code == 0
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True,
                         env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"})
    return float(res.stdout.strip())


def test_peak_memory_does_not_grow_with_the_input(tmp_path):
    small, large = _peak_rss_mb(100_000, tmp_path), _peak_rss_mb(800_000, tmp_path)
    # 8x the rows: the whole input as float64 alone would add 25 MB, its text 30 MB more
    assert large < small + 20, (small, large)


LOCK_PREVIOUS_FLL = """\
Engine: holds
InputVariable: a
  enabled: true
  range: 0.000 1.000
  term: lo Triangle 0.000 0.000 0.500
  term: hi Triangle 0.500 1.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: true
  term: lo Triangle 0.000 0.000 1.000
  term: hi Triangle 0.000 1.000 1.000
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is lo then y is lo
  rule: if a is hi then y is hi
"""


def test_eval_of_a_lock_previous_engine_carries_its_state_across_chunks(cli, tmp_path):
    """At a = 0.5 no rule fires and fuzzylite's lock-previous keeps the last value: in every chunk
    size that value is the previous row's, even when that row ended the previous chunk."""
    fll = tmp_path / "holds.fll"
    fll.write_text(LOCK_PREVIOUS_FLL)
    a = np.where(np.arange(40) % 3 == 0, 0.5, np.random.default_rng(2).random(40))
    a[0] = 0.1
    f = tmp_path / "a.csv"
    write_table(["a"], a[:, None], str(f))
    out = _runs(cli, "eval", "--rules", fll, f)
    y = np.array([float(line.split(",")[1]) for line in out.splitlines()[1:]])
    held = np.flatnonzero(a == 0.5)
    assert held.size == 13 and np.isfinite(y).all()
    np.testing.assert_array_equal(y[held], y[held - 1])
