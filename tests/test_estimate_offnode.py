"""Leaks off the fault model's node (section 3.6.2): the forward model splits the pipe at the leak,
the inverse model keeps its mid node (Figure 3.39), and the estimates err as the thesis' do."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fddcli.estimate.invert import InvertOptions, invert
from fddcli.data import Table
from fddcli.plants import load_plant
from fddcli.plants.network_build import solve_leaks, solve_leaks_at
from fddcli.simulate.run import simulate

#: the thesis' measurements (pressures, demands, supply) plus the one flow that makes six leaks solvable
MEASURED = ["P_*", "Q_*", "Ps_*", "Qs_*", "qin_p3"]


@pytest.fixture(scope="module")
def plant():
    return load_plant("specs/gas_pipeline.yaml")


def _at(plant, scenario: str, position: float) -> Table:
    """Scenario ``scenario`` with every leak moved to ``position`` along its pipe."""
    sc = plant.scenarios[scenario]
    moved = sc.model_copy(update={"faults": {k: v.model_copy(update={"position": position})
                                             for k, v in sc.faults.items()}})
    p = dataclasses.replace(plant, scenarios={**plant.scenarios, "moved": moved})
    names, data = simulate(p, "moved").columns()
    return Table(tuple(names), data, f"{scenario}@{position}")


def _estimate(plant, table, measure=None) -> dict:
    return {f.name: f.percent for f in invert(plant, table, InvertOptions(measure=measure)).faults}


def test_the_finer_discretisation_at_the_mid_node_is_the_fault_model(plant):
    ps, demand = plant.u0[:1], plant.u0[1:]
    leaks = np.array([0, 10, 20, 10, 30, 40.0])
    for a, b in zip(solve_leaks(plant, ps, demand, leaks), solve_leaks_at(plant, ps, demand, leaks, {1: 0.5})):
        assert np.allclose(a, b, rtol=1e-10, atol=1e-9)


def test_an_off_node_leak_changes_the_pressures_but_not_the_mass_balance(plant):
    ps, demand = plant.u0[:1], plant.u0[1:]
    leaks = np.array([0, 0, 0, 0, 10, 0.0])
    mid = solve_leaks(plant, ps, demand, leaks)
    off = solve_leaks_at(plant, ps, demand, leaks, {4: 0.2})
    assert abs(off[0][4] - mid[0][4]) > 0.5  # P_n5 moves by more than 0.5 psi
    q_mid, q_off = mid[1], off[1]
    # the leak is the difference of the flows at the pipe's two ends, wherever it sits
    assert q_off[8] - q_off[9] == pytest.approx(q_mid[8] - q_mid[9], rel=1e-9)


@pytest.mark.parametrize("position", [0.1, 0.25, 0.75, 0.9])
def test_with_every_flow_measured_an_off_node_leak_is_still_recovered(plant, position):
    est = _estimate(plant, _at(plant, "multiple_56", position))
    assert est["leak5"] == pytest.approx(50, abs=1e-3) and est["leak6"] == pytest.approx(30, abs=1e-3)
    assert max(v for k, v in est.items() if k not in ("leak5", "leak6")) < 1e-3


def test_with_the_thesis_measurements_an_off_node_leak_errs_like_table_3_6_ii(plant):
    # Table 3.6 II: pipe 5 10 % -> calculated 10.9, with spurious 1.08 (pipe 3) and 0.16 (pipe 1).
    # fdd, the leak at 0.45 of pipe 5: 9.5, spurious 0.7 (pipe 3) and 0.3 (pipe 2); at the mid node exact
    exact = _estimate(plant, _at(plant, "single_pipe5", 0.5), MEASURED)
    assert exact["leak5"] == pytest.approx(10, abs=1e-3) and max(exact.values()) == pytest.approx(10, abs=1e-3)
    est = _estimate(plant, _at(plant, "single_pipe5", 0.45), MEASURED)
    assert est["leak5"] == pytest.approx(9.5, abs=0.05)
    assert est["leak3"] == pytest.approx(0.7, abs=0.05) and est["leak2"] == pytest.approx(0.3, abs=0.05)
    assert max(est["leak1"], est["leak4"], est["leak6"]) < 0.05
    # the largest estimate is still the created leak (the thesis: 'the order of magnitude ... satisfies')
    assert max(est, key=est.get) == "leak5"


def test_position_is_checked(tmp_path, capsys):
    from fddcli.cli.app import main

    text = open("specs/gas_pipeline.yaml").read().replace("faults: {leak5: {value: 10}}",
                                                          "faults: {leak5: {value: 10, position: 1.5}}")
    spec = tmp_path / "g.yaml"
    spec.write_text(text)
    assert main(["simulate", str(spec), "-s", "single_pipe5"]) == 3
    err = capsys.readouterr().err
    assert "error[E622]: 'position' of fault 'leak5' must be a number between 0 and 1 (exclusive) on a leak " \
           "fault, but found '1.5' on a 'leak' fault" in err
