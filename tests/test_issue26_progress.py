"""Issue 26, part 3: never spin in silence.

A solve that stops making progress exits 5 within its evaluation budget, naming the time reached,
the state and the fault values, in the one pass and the stream alike; extract prints a line per
training simulation, identify a line as it starts and per optimiser start. On the main before
this change a three-tank leak 12,000x outside its bounds ran past a minute with no output.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

SPECS = Path(__file__).resolve().parent.parent / "specs"
TANK = str(SPECS / "three_tank.yaml")
STALL = re.compile(r"the solver 'RK45' stopped making progress at t = (\S+) \((\d+) evaluations of the equations, "
                   r"more than 1000 per sample interval of 1\): state h1 = (\S+), h2 = (\S+), h3 = (\S+); faults "
                   r"a_leak1 = 0\.3; check the fault values against their bounds, or try --method LSODA \(stiff "
                   r"equations\) or --max-step$")


def _check(message: str, start: float) -> None:
    from fddcli.simulate.run import STEP_FLOOR

    m = STALL.search(message)
    assert m, message
    t, evaluations, h1 = float(m.group(1)), int(m.group(2)), float(m.group(3))
    assert start <= t < start + 1.0          # stuck right after the leak opens: the tank drains to 0 at once
    assert STEP_FLOOR < evaluations <= STEP_FLOOR + 1000 * (t - start) + 10
    assert 0 <= h1 < 1e-6                   # tank 1 is empty; its level chatters at 0


def test_a_stalled_solve_exits_5_naming_time_state_and_faults_one_pass():
    from fddcli import api
    from fddcli.errors import NumericalError
    from fddcli.simulate.run import simulate

    plant = api.load_plant(TANK)
    with pytest.raises(NumericalError) as err:
        simulate(plant, {"a_leak1": 0.3})   # a 0.3 m2 hole in a 0.0154 m2 tank: 12,000x its upper bound
    _check(str(err.value), 0.0)


def test_a_stalled_solve_exits_5_in_the_stream(cli, tmp_path):
    text = (SPECS / "three_tank.yaml").read_text().replace("bounds: [0, 2.5e-5]", "bounds: [0, 1]")
    text = text.replace("a_leak1: {percent: 10, start: 300}", "a_leak1: {value: 0.3, start: 300}", 1)
    spec = tmp_path / "tank.yaml"
    spec.write_text(text)
    r = cli("simulate", spec, "-s", "leak1", "-o", tmp_path / "run.csv")
    assert r.code == 5
    line = r.err.strip().splitlines()[-1]
    assert line.startswith("error: the solver 'RK45' stopped making progress at t = 300.")
    _check(line, 300.0)
    assert not (tmp_path / "run.csv").exists()


def test_healthy_runs_stay_far_inside_the_budget():
    # the budget is 1000 evaluations per sample interval; the shipped plants' scenarios take at most ~16
    from fddcli import api
    from fddcli.simulate import run as sim

    calls = []
    original = sim.budgeted

    def counting(fn, lo, dt):
        g = original(fn, lo, dt)
        calls.append([0, lo, dt])

        def h(t, z):
            calls[-1][0] += 1
            calls[-1].append(t)
            return g(t, z)
        return h

    sim.budgeted = counting
    try:
        for spec, scenario in (("three_tank", "pump1_loss_pi"), ("quadruple_tank", "leak_tank1"),
                               ("two_tank", "valve1_stuck")):
            calls.clear()
            tr = sim.simulate(api.load_plant(str(SPECS / f"{spec}.yaml")), scenario)
            per_sample = sum(c[0] for c in calls) / (tr.t.size - 1)
            assert per_sample < 20, (spec, per_sample)
    finally:
        sim.budgeted = original


def test_extract_prints_a_line_per_training_simulation(cli, tmp_path):
    r = cli("extract", "kmeans", TANK, "--scenarios", "single:20%", "--faults", "a_leak1,pump1", "--centres", "2",
            "--restarts", "1", "--sequence", "3", "-o", tmp_path / "r.yaml")
    assert r.code == 0, r.err
    lines = r.err.splitlines()
    i = lines.index("simulating 3 fault types of 'three_tank' (fault model vs healthy model)")
    assert [ln.strip() for ln in lines[i + 1:i + 4]] == ["1/3: healthy", "2/3: a_leak1=1e-05", "3/3: pump1=0.2"]


def test_identify_says_when_it_starts_and_after_each_start(cli, tmp_path):
    assert cli("--quiet", "simulate", TANK, "-s", "leak1", "-o", tmp_path / "a.csv").code == 0
    r = cli("identify", TANK, tmp_path / "a.csv", "--faults", "a_leak1", "--starts", "2")
    assert r.code == 0, r.err
    lines = r.err.splitlines()
    assert any(ln.startswith("identify: estimating a_leak1 of 'three_tank' over the window [30") and ln.endswith(", 1000] from 2 "
                                                                                                   "starts")
               for ln in lines)
    starts = [ln.strip() for ln in lines if ln.strip().startswith("start ")]
    assert [s.split(":")[0] for s in starts] == ["start 1/2", "start 2/2"]
    assert all(re.fullmatch(r"start \d/2: cost \S+", s) for s in starts)
