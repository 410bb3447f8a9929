"""Inverse-model leak estimation of the gas pipeline (eqs 2-19 ... 2-21, Tables 3.6 and 3.7)."""
from __future__ import annotations

import numpy as np
import pytest

from fddcli.errors import DataError
from fddcli.estimate.invert import InvertOptions, invert, structure
from fddcli.data import Table
from fddcli.plants import load_plant
from fddcli.plants.network_build import solve_leaks
from fddcli.simulate.run import simulate

THESIS_MEASURED = ["P_*", "Q_*", "Ps_*", "Qs_*"]
SCENARIOS = {
    "nominal": {}, "single_pipe5": {"leak5": 10}, "single_pipe3": {"leak3": 30}, "single_pipe6": {"leak6": 40},
    "multiple_56": {"leak5": 50, "leak6": 30}, "multiple_234": {"leak2": 10, "leak3": 30, "leak4": 20},
    "multiple_3456": {"leak3": 10, "leak4": 20, "leak5": 10, "leak6": 10},
    "multiple_23456": {"leak2": 10, "leak3": 20, "leak4": 10, "leak5": 30, "leak6": 40},
}


@pytest.fixture(scope="module")
def plant():
    return load_plant("specs/gas_pipeline.yaml")


def _table(plant, scenario) -> Table:
    names, data = simulate(plant, scenario).columns()
    return Table(tuple(names), data, f"{scenario}.csv")


def test_counts_of_the_thesis_fault_model(plant):
    """11 nodes and 12 half pipes give 23 equations; 6 leaks make 24 unknowns (section 3.6.1)."""
    st = structure(plant, plant.inputs + plant.outputs[:5] + ("Qs_n1",), list(plant.faults))
    assert (st.n_unknowns, st.n_equations) == (24, 23)
    st5 = structure(plant, plant.inputs + plant.outputs[:5] + ("Qs_n1",), ["leak2", "leak3", "leak4", "leak5",
                                                                          "leak6"])
    assert (st5.n_unknowns, st5.n_equations) == (23, 23)


def test_six_leaks_are_refused_with_the_counts_and_a_fix(plant):
    with pytest.raises(DataError) as err:
        invert(plant, _table(plant, "multiple_23456"), InvertOptions(measure=THESIS_MEASURED))
    assert err.value.render() == (
        "multiple_23456.csv: error: the inverse model has 24 unknowns but only 23 independent equations "
        "(23 equations, 6 candidate leaks), so the leaks are not determined; measure 'qin_p3' too, or "
        "estimate at most 5 leaks with --faults")


@pytest.mark.parametrize("scenario", sorted(SCENARIOS))
def test_tables_3_6_and_3_7_leaks_recovered(plant, scenario):
    """Every created leak of Tables 3.6/3.7 comes back (noise-free data: to 0.01 %), the others ~0."""
    res = invert(plant, _table(plant, scenario), InvertOptions(measure=THESIS_MEASURED + ["qin_p3"]))
    assert (res.unknowns, res.equations, res.rank, res.solver) == (23, 23, 23, "hybr")
    assert res.converged
    got = dict(zip(res.names, res.values[0]))
    for name in plant.faults:
        assert got[name] == pytest.approx(SCENARIOS[scenario].get(name, 0.0), abs=1e-2)
    created = sorted(SCENARIOS[scenario].items(), key=lambda kv: -kv[1])
    if created:
        assert res.faults[0].name == created[0][0]


def test_five_candidates_without_the_extra_flow(plant):
    res = invert(plant, _table(plant, "multiple_3456"), InvertOptions(faults=["leak2", "leak3", "leak4", "leak5", "leak6"], measure=THESIS_MEASURED))
    np.testing.assert_allclose(res.values[0], [0, 10, 20, 10, 10], atol=1e-3)
    assert res.faults[0].name == "leak4" and res.faults[-1].name == "leak2"
    # pipes 3-6 form the even cycle n2-n3-n5-n4: singular at the leak-free start, regular with qin_p3
    assert (res.rank, res.rank_leak_free, res.suggested_measurement) == (23, 22, "qin_p3")


FIVE = ["leak2", "leak3", "leak4", "leak5", "leak6"]


def test_table_3_7_iv_has_two_roots_and_the_least_norm_one_is_reported(plant):
    """Scenario IV with the thesis' measurements: a second exact root (leak6 ~ 99 %) is found and flagged."""
    tab = _table(plant, "multiple_23456")
    res = invert(plant, tab, InvertOptions(faults=FIVE, measure=THESIS_MEASURED, starts=5, seed=0))
    assert res.converged and not res.unique
    assert len(res.roots) == 2 and {r.row for r in res.roots} == {1}
    chosen = [r for r in res.roots if r.chosen]
    other = [r for r in res.roots if not r.chosen][0]
    np.testing.assert_allclose(list(chosen[0].leaks.values()), [10, 20, 10, 30, 40], atol=1e-6)
    np.testing.assert_allclose(res.values[0], [10, 20, 10, 30, 40], atol=1e-6)
    leaks = np.array(list(other.leaks.values()))
    np.testing.assert_allclose(leaks, [10, 28.716, 7.233, 26.952, 99.486], atol=1e-3)
    assert np.linalg.norm(leaks) > np.linalg.norm(list(chosen[0].leaks.values()))
    # the other root is a true root: the forward fault model with its leaks reproduces every measurement
    info = plant.network_spec
    P, q, d = solve_leaks(plant, info.supply_pressure, info.demand[list(info.consumers)],
                          np.concatenate([[0.0], leaks]))
    for i, node in enumerate(info.base.nodes):
        assert P[i] == pytest.approx(tab.column(f"P_{node}")[0], rel=1e-9)
    assert -d[0] == pytest.approx(tab.column("Qs_n1")[0], rel=1e-9)
    assert res.suggested_measurement == "qin_p3"
    # measuring the suggested flow makes the leaks unique (the same starts)
    fixed = invert(plant, tab, InvertOptions(faults=FIVE, measure=THESIS_MEASURED + ["qin_p3"], starts=5, seed=0))
    assert fixed.unique and fixed.roots == []
    np.testing.assert_allclose(fixed.values[0], [10, 20, 10, 30, 40], atol=1e-6)


def test_starts_are_seeded(plant):
    tab = _table(plant, "multiple_23456")
    a = invert(plant, tab, InvertOptions(faults=FIVE, measure=THESIS_MEASURED, starts=4, seed=3))
    b = invert(plant, tab, InvertOptions(faults=FIVE, measure=THESIS_MEASURED, starts=4, seed=3))
    assert [r.leaks for r in a.roots] == [r.leaks for r in b.roots]


def test_redundant_measurements_use_levenberg_marquardt(plant):
    res = invert(plant, _table(plant, "multiple_56"))
    assert res.solver == "lm" and res.unknowns < res.equations
    np.testing.assert_allclose(res.values[0], [0, 0, 0, 0, 50, 30], atol=1e-6)


def test_noisy_rows_give_nonnegative_leaks_and_an_interval(plant):
    tab = _table(plant, "single_pipe5")
    rng = np.random.default_rng(0)
    rows = np.repeat(tab.data, 4, axis=0)
    for c in ("P_n2", "P_n3", "P_n4", "P_n5"):
        rows[:, tab.columns.index(c)] += rng.normal(0, 0.05, 4)
    res = invert(plant, Table(tab.columns, rows, "noisy.csv"), InvertOptions(measure=THESIS_MEASURED + ["qin_p3"]))
    assert np.all(res.values >= 0)
    assert res.faults[0].name == "leak5"
    j = res.names.index("leak5")
    assert res.interval[j, 0] <= res.faults[0].estimate <= res.interval[j, 1]
    assert 5 < res.faults[0].estimate < 15


def test_missing_supply_pressure(plant):
    tab = _table(plant, "nominal")
    keep = [i for i, c in enumerate(tab.columns) if c not in ("Ps_n1", "P_n1")]
    with pytest.raises(DataError) as err:
        invert(plant, Table(tuple(tab.columns[i] for i in keep), tab.data[:, keep], "x.csv"))
    assert err.value.render() == ("x.csv:1: error: missing column 'Ps_n1': the inverse model needs the supply "
                                  "pressure")
