"""Structural residuals of static networks (issue 27): MSO sets found for a required isolability without
enumerating them all, and static generators solved at every sample.

The targeted sets are checked against the full enumeration (shipped plants, random structures): each is
one of the enumerated MSO sets, and together they give the isolability and detectability of all of them.
On the thesis' gas network (redundancy 18, too many MSO sets to list) every shipped scenario alarms
exactly the residuals its faults' FSM rows predict and the healthy one none; the same on a network that is
not the thesis' (specs/examples/gas_ring.yaml: two supplies, a ring, noisy sensors, leaks with onsets).
A generator that solves the pipe laws (Newton) is checked against an independent solve of the
square-root flow law of eq 3-12 with scipy.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from fddcli.api.structure import write_structural_residuals
from fddcli.structure.generators import generator
from fddcli.data import Table
from fddcli.plants import load_plant
from fddcli.simulate.run import simulate
from fddcli.structure import from_matrices, load_structure
from fddcli.structure import isolability as iso
from fddcli.structure.mso import _plus, mso_sets
from fddcli.structure.residuals import Bank, Plan
from fddcli.structure.targeted import reduce_to_mso, targeted_sets

GAS = "specs/gas_pipeline.yaml"
RING = "specs/examples/gas_ring.yaml"


def _targeted(s):
    det, I = iso.detectable(s), iso.isolability(s)
    return targeted_sets(s, det, I), det, I


def _is_mso(s, eqs) -> bool:
    rows = [list(s.rows[e]) for e in eqs]
    redundancy = len(eqs) - len({x for r in rows for x in r})
    return redundancy == 1 and len(_plus(rows)) == len(eqs)  # PSO and redundancy 1: an MSO set


@pytest.mark.parametrize("name", ["three_tank", "dc_motor", "cstr", "two_tank", "quadruple_tank",
                                  "induction_motor", "examples/example_5_1", "examples/example_5_2"])
def test_targeted_sets_are_enumerated_msos_with_the_isolability_of_all(name):
    s = load_structure(f"specs/{name}.yaml")
    found, det, I = _targeted(s)
    every = set(mso_sets([list(r) for r in s.rows], 100_000))
    assert found and set(found) <= every
    S = iso.fsm(s, found)
    everything = iso.fsm(s, sorted(every))
    assert np.array_equal(iso.isolability_of_tests(S), iso.isolability_of_tests(everything))
    assert np.array_equal(iso.isolability_of_tests(S), I)  # the plant's structural isolability
    assert tuple(S.any(axis=0)) == det == tuple(everything.any(axis=0))


@pytest.mark.parametrize("path", [GAS, RING, "specs/helicopter.yaml"])
def test_targeted_sets_of_models_too_large_to_enumerate_are_msos(path):
    s = load_structure(path)
    found, det, I = _targeted(s)
    assert all(_is_mso(s, m) for m in found)
    S = iso.fsm(s, found)
    assert np.array_equal(iso.isolability_of_tests(S), I) and tuple(S.any(axis=0)) == det
    if path != "specs/helicopter.yaml":  # each leak has its own set: the leak node and the pipe's flow sensors
        info = load_plant(path).network_spec
        leaky = [info.base.pipes[k] for k in info.leak_pipe]
        assert [sorted(s.equations[e] for e in m) for m in found] == [
            sorted([f"node:m_{p}", f"out:qin_{p}", f"out:qout_{p}"]) for p in leaky]


@st.composite
def structures(draw):
    """Random static structures: 5-9 unknowns, redundancy 1-4, faults in one or two equations."""
    nx = draw(st.integers(5, 9))
    ne = nx + draw(st.integers(1, 4))
    X = np.zeros((ne, nx), int)
    for e in range(ne):
        X[e, draw(st.lists(st.integers(0, nx - 1), min_size=1, max_size=3, unique=True))] = 1
    nf = draw(st.integers(2, 4))
    F = np.zeros((ne, nf), int)
    for f in range(nf):
        F[draw(st.lists(st.integers(0, ne - 1), min_size=1, max_size=2, unique=True)), f] = 1
    return from_matrices(X, F)


@settings(max_examples=120, deadline=None)
@given(structures())
def test_targeted_sets_of_random_structures_equal_the_enumeration_s_isolability(s):
    found, det, I = _targeted(s)
    every = mso_sets([list(r) for r in s.rows], 100_000)
    assert set(found) <= set(every)
    S = iso.fsm(s, found)
    assert np.array_equal(iso.isolability_of_tests(S), iso.isolability_of_tests(iso.fsm(s, every)))
    assert tuple(S.any(axis=0)) == det


def test_the_reduction_keeps_the_fault_and_returns_a_smallest_choice():
    # e1..e4 chain x1-x2 with two sensors of x1: {e1, e2, e3} and {e1, e4, e5} hold e1
    s = from_matrices([[1, 1], [0, 1], [1, 0], [1, 1], [0, 1], [1, 0]], [[1], [0], [0], [0], [0], [0]])
    m = reduce_to_mso([list(r) for r in s.rows], range(6), {0})
    assert 0 in m and _is_mso(s, m) and len(m) == 3


def _run(path, scenario, seed=1):
    plant = load_plant(path)
    tr = simulate(plant, scenario, None, seed=seed)
    cols, data = tr.columns()
    return tr, Table(tuple(cols), data, f"{scenario}.csv")


def _alarms(path, scenario):
    tr, table = _run(path, scenario)
    rep = write_structural_residuals(path, table, False)
    active = {f for k, f in enumerate(tr.faults) if np.any(tr.f[k])}
    alarmed = {r.name for r in rep.residuals if r.peak > r.threshold}
    expected = {r.name for r in rep.residuals if active & set(r.faults)}
    return alarmed, expected, rep


@pytest.mark.parametrize("scenario", ["nominal", "single_pipe5", "single_pipe3", "single_pipe6", "multiple_56",
                                      "multiple_234", "multiple_3456", "multiple_23456"])
def test_every_gas_network_scenario_alarms_exactly_its_fsm_rows(scenario):
    alarmed, expected, rep = _alarms(GAS, scenario)
    assert alarmed == expected and (scenario != "nominal" or not alarmed)
    assert [r.equation for r in rep.residuals] == [f"out:qin_p{k}" for k in range(1, 7)]
    tr, _ = _run(GAS, scenario)
    for r, k in zip(rep.residuals, range(6)):  # r = (qin - qout) / qin nominal: the leak over the pipe's flow
        assert r.peak == pytest.approx(tr.f[k][0] / 100.0, rel=1e-6, abs=1e-9)
        assert r.threshold == pytest.approx(1e-4)  # noise-free: 100 x rtol


@pytest.mark.parametrize("scenario", ["nominal", "leak_b", "leak_c", "both"])
def test_a_network_that_is_not_the_thesis_alarms_exactly_its_fsm_rows(scenario):
    alarmed, expected, rep = _alarms(RING, scenario)
    assert alarmed == expected and (scenario != "nominal" or not alarmed)
    plant = load_plant(RING)
    for r in rep.residuals:  # qin - qout of a pipe with 50 SCF/h on each sensor: 6 sigma over the flow
        pipe = r.equation.split("_", 1)[1]
        flow = abs(plant.network_spec.nominal_flow[plant.network_spec.base.pipes.index(pipe)])
        assert r.threshold == pytest.approx(6 * np.hypot(50, 50) / flow, rel=0.35)


def test_a_generator_through_the_pipe_laws_equals_an_independent_solve():
    from scipy.optimize import brentq

    from fddcli.spec.document import load_spec

    loaded = load_spec(GAS, expected=("plant",))
    plant = load_plant(GAS)
    s = load_structure(GAS)
    names = ["pipe:p6_a", "pipe:p6_b", "node:m_p6", "out:P_n4", "out:P_n5", "out:qin_p6"]
    eqs = [s.equations.index(n) for n in names]
    assert _is_mso(s, eqs)
    r, steps = generator(s, eqs, "int")
    assert s.equations[r] == "out:P_n4" and any(len(u) == 1 and u[0] == "P:m_p6" for _, u, _ in steps)
    plan = Plan("P6", ("leak6",), s.equations[r], tuple((h, tuple(u), tuple(e)) for h, u, e in steps))
    bank = Bank(loaded.model, plant, s, [plan], calibrate=False)
    net = plant.network
    k = net.pipes.index("p6_a")
    for scenario in ("nominal", "single_pipe6", "multiple_56"):
        tr, table = _run(GAS, scenario)
        y = dict(zip(tr.outputs, tr.y))
        known = np.vstack([table.column(c) for c in bank.known])
        got = bank.residuals(tr.t, np.zeros((0, tr.t.size)), known)[0]
        # the healthy model from the far end: P_m from pipe b, P_n4 from pipe a, the flow q_b = q_a = qin
        q = y["qin_p6"]

        def up(P_lo, qk, i):  # the pressure upstream of segment i carrying qk (eq 3-12 inverted by brentq)
            g = lambda P: net.a[i] * np.sqrt((P ** 2 - P_lo ** 2) / net.length[i]) - qk  # noqa: E731
            return brentq(g, P_lo, 2 * P_lo, xtol=1e-12)

        Pm = up(y["P_n5"][0], q[0], k + 1)
        P4 = up(Pm, q[0], k)
        assert got[0] == pytest.approx(y["P_n4"][0] - P4, abs=1e-7)
        assert (abs(got[0]) < 1e-7) == (scenario == "nominal")


def test_static_residuals_stream_chunk_by_chunk_and_diagnose(tmp_path, cli):
    data = tmp_path / "both.csv"
    assert cli("simulate", RING, "--scenario", "both", "--seed", "1", "-o", data).code == 0
    outs = []
    for rows in ("7", "65536"):
        out = tmp_path / f"r{rows}.csv"
        res = cli("residuals", RING, data, "--method", "structural", "--chunk-rows", rows, "-o", out)
        assert res.code == 0, res.err
        outs.append(out.read_bytes())
    assert outs[0] == outs[1] and outs[0].count(b"\n") == 42
    res = cli("diagnose", tmp_path / "r7.csv", "--match", "exact", "--json")
    doc = json.loads(res.out)
    assert res.code == 1 and sorted(doc["alarmed"]) == sorted(r["name"] for r in doc["residuals"])
    assert min(r["first_alarm"] for r in doc["residuals"]) == 20.0
    res = cli("structure", "resgen", GAS, "--json")
    assert [g["mso"] for g in json.loads(res.out)["generators"]] == [f"T{k}" for k in range(1, 7)]
    res = cli("residuals", GAS, data, "--method", "structural", "--mso", "T9")
    assert res.code == 2 and "no MSO set 'T9' in plant 'gas_pipeline'" in res.err \
        and "the targeted search finds 6 sets T1 to T6" in res.err

