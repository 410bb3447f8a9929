"""Streamed simulation (fddcli.simulate.run.run_simulation): the one pass's rows, a block at a time."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fddcli import api
from fddcli.simulate import run as simulate_run
from fddcli.simulate.run import resolve

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _streamed(tmp_path: Path, spec: str, scenario: str, chunk_rows: int, **kw) -> str:
    out = tmp_path / f"streamed_{chunk_rows}.csv"
    run = api.simulate(spec, scenario, str(out), chunk_rows=chunk_rows, **kw)
    text = out.read_text()
    assert run.samples == len(text.splitlines()) - 1 and ",".join(run.columns) == text.splitlines()[0]
    return text


@pytest.mark.parametrize("spec,scenario,kw", [
    ("quadruple_tank.yaml", "leak_tank1", {"duration": 500}),     # PI loops, noise on inputs and states, a leak
    ("helicopter.yaml", "abrupt_rotor_stuck", {}),                # a stuck actuator, breakpoints
    ("two_tank.yaml", "valve1_stuck", {"seed": 4}),
    ("induction_motor.yaml", "diag_winding", {"duration": 0.6}),  # LSODA
])
def test_the_stream_writes_the_one_pass_rows_in_any_block(tmp_path, spec, scenario, kw, monkeypatch):
    spec = str(SPECS / spec)
    plant = api.load_plant(spec)
    run, _, _ = resolve(plant, scenario, None, duration=kw.get("duration"))
    assert simulate_run.streamable(plant, run)
    want = api.simulate(spec, scenario, **kw).to_csv()
    blocks = []
    real = simulate_run._samples

    def watched(*a):
        write = a[5]
        return real(*a[:5], lambda b: blocks.append(b.shape[0]) or write(b), *a[6:])

    monkeypatch.setattr(simulate_run, "_samples", watched)
    for n in (1, 7, 65536):
        blocks.clear()
        assert _streamed(tmp_path, spec, scenario, n, **kw) == want, n
        rows = len(want.splitlines()) - 1
        assert sum(blocks) == rows and (len(blocks) > 1 or n >= rows)
    assert _streamed(tmp_path, spec, scenario, 7, noise=False, **kw) == api.simulate(
        spec, scenario, noise=False, **kw).to_csv()


def test_blocks_stay_small_but_wait_for_a_stuck_input(tmp_path, monkeypatch):
    sizes = []
    real = simulate_run._samples

    def watched(*a):
        return real(*a[:5], lambda b: sizes.append(b.shape[0]) or a[5](b), *a[6:])

    monkeypatch.setattr(simulate_run, "_samples", watched)
    _streamed(tmp_path, str(SPECS / "quadruple_tank.yaml"), "leak_tank1", 50, duration=2000)
    assert len(sizes) >= 20 and max(sizes) <= 200  # a block and one solver step's samples, against 2,001 rows
    sizes.clear()
    spec = str(SPECS / "two_tank.yaml")
    text = _streamed(tmp_path, spec, "valve1_stuck", 10)
    start = api.load_plant(spec).scenarios["valve1_stuck"].faults["valve1_stuck"].start
    times = np.array([float(r.split(",")[0]) for r in text.splitlines()[1:]])
    assert sizes[0] >= int(np.searchsorted(times, start))  # held back until the stuck value is known
    assert max(sizes[1:]) <= 20


def test_runs_the_stream_cannot_take_are_one_pass(tmp_path):
    spec = tmp_path / "tank.yaml"
    text = (SPECS / "two_tank.yaml").read_text()
    spec.write_text(text.replace("\nscenarios:\n  nominal:\n", "\nscenarios:\n  nominal:\n    disturbances: {u1: 0.05}\n", 1))
    plant = api.load_plant(str(spec))
    run, _, _ = resolve(plant, "nominal", None)
    assert run.disturbance is not None and not simulate_run.streamable(plant, run)
    assert _streamed(tmp_path, str(spec), "nominal", 7) == api.simulate(str(spec), "nominal").to_csv()
    gas = str(SPECS / "gas_pipeline.yaml")
    assert _streamed(tmp_path, gas, "nominal", 7, duration=5.0) == api.simulate(gas, duration=5.0).to_csv()


def test_the_noise_of_a_signal_drawn_in_blocks_is_its_draws_in_one_call():
    rng = np.random.default_rng(11)
    run = type("R", (), {"noise_u": np.array([0.0, 2.0]), "noise_y": np.array([1.0]), "noise_x": np.zeros(2)})
    noise = simulate_run._Noise(rng, run, 1000)
    whole = np.random.default_rng(11)
    u1, y0 = whole.standard_normal(1000), whole.standard_normal(1000)
    parts = [noise.add(0, np.zeros((2, n))) for n in (1, 300, 699)]
    ys = [noise.add(1, np.zeros((1, n))) for n in (500, 500)]
    assert np.array_equal(np.hstack(parts), np.vstack([np.zeros(1000), 2.0 * u1]))
    assert np.array_equal(np.hstack(ys)[0], y0)


def test_a_horizon_shorter_than_the_step_is_the_initial_state(tmp_path):
    spec = str(SPECS / "two_tank.yaml")
    want = api.simulate(spec, duration=0.05, dt=0.1, noise=False)
    assert want.t.tolist() == [0.0] and want.x[:, 0].tolist() == [4.5, 4.5]  # h1, h2 start at 4.5 m
    assert _streamed(tmp_path, spec, "nominal", 7, duration=0.05, dt=0.1, noise=False) == want.to_csv()


def test_the_options_name_the_parameter_and_the_command_its_flag(cli):
    from fddcli.errors import UsageError
    from fddcli.simulate.run import SimulateOptions

    with pytest.raises(UsageError) as err:
        SimulateOptions(max_step=-2.0)
    assert str(err.value) == "max_step must be positive, but found '-2.0'"
    res = cli("simulate", SPECS / "two_tank.yaml", "--max-step", "-2")
    assert res.code == 2 and res.err.strip() == "error: --max-step must be positive, but found '-2.0'"
    spec = str(SPECS / "two_tank.yaml")
    with pytest.raises(TypeError):
        api.simulate(spec, options=SimulateOptions(seed=1), seed=2)
    by_options = api.simulate(spec, "valve1_stuck", options=SimulateOptions(seed=4, duration=20.0))
    assert by_options.to_csv() == api.simulate(spec, "valve1_stuck", seed=4, duration=20.0).to_csv()
    assert by_options.u_applied.shape == (1, by_options.t.size) and by_options.applied == ("u1",)
