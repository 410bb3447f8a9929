"""Indicator-event diagnosability (I-diagnosability, fddcli.des.indicator).

Oracles: libFAUDES' three-argument IsIndicatorEventDiagnosable (tests/faudes_indicator.py) on the families
where its trimming of the pair graph is exact, and everywhere an independent search (test_des_codiag's
observer_delay: the plant beside a subset-construction observer of the fault-free behaviour) on the plant
times a two-state tracker.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from des_factory import EVENTS, UNOBSERVABLE, faudes_diagnosable, faudes_system, random_live
from faudes_indicator import failure_type_map, indicator_diagnosable
from fddcli.des.codiagnosability import codiagnosability
from fddcli.des.diagnosability import check_assumptions, diagnosability
from fddcli.des.indicator import indicator_problems
from fddcli.des.model import from_edges
from test_des_codiag import _run, observer_delay, replay_lasso

OBSERVABLE = tuple(e for e in EVENTS if e not in UNOBSERVABLE)


def plant(edges, n):
    return from_edges([str(i) for i in range(n)], EVENTS, edges, ["0"], [e in OBSERVABLE for e in EVENTS],
                      ["f" if e == "f" else None for e in EVENTS])


def i_verdict(auto, indicators, delay=False):
    return codiagnosability(auto, {"all": OBSERVABLE}, indicator_problems(auto, tuple(indicators)), delay=delay)


def draw(seed):
    """Families: (0) every observable event an indicator; (1) the fault's target offers only the indicator
    'c' (a c self-loop where it had none); (2) the one indicator 's' or 'a'."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 10))
    edges = random_live(n, seed, seed % 2 == 0)
    family = seed % 3
    if family == 0:
        return n, edges, list(OBSERVABLE), family
    if family == 1:
        tgt = {y for _, e, y in edges if e == "f"}
        edges = [t for t in edges if t[0] not in tgt or t[1] == "c"]
        edges += [(y, "c", y) for y in sorted(tgt) if not any(t[0] == y and t[1] == "c" for t in edges)]
        return n, edges, ["c"], family
    return n, edges, [["s"], ["a"]][seed // 3 % 2], family


def independent(auto, indicators):
    """observer_delay on the plant x {fault-free, failed}: the failure is an indicator in the failed copy."""
    n = auto.n_places
    src, ev, dst = auto.edges()
    edges = []
    for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist()):
        name = auto.events[e]
        edges.append((f"{s}|0", name, f"{d}|{1 if name == 'f' else 0}"))
        edges.append((f"{s}|1", name, f"{d}|1"))
    aug = from_edges([f"{x}|{t}" for t in (0, 1) for x in range(n)], EVENTS, edges, ["0|0"],
                     [e in OBSERVABLE for e in EVENTS], ["f" if e == "f" else None for e in EVENTS])
    fault_free = {}
    for s, e, d in zip(*[a.tolist() for a in aug.edges()]):
        if aug.places[s].endswith("|0") and aug.events[e] != "f":
            fault_free.setdefault(s, []).append((aug.events[e], d))
    return observer_delay(aug, {"all": OBSERVABLE}, fault_free,
                          lambda x, e: aug.places[x].endswith("|1") and e in indicators)


def test_verdicts_equal_libfaudes_three_argument_indicator_test_and_an_independent_search(tmp_path):
    pytest.importorskip("faudes")
    verdicts = {True: 0, False: 0}
    libfaudes = {0: 0, 1: 0}
    differ = []
    for seed in range(330):
        n, edges, indicators, family = draw(seed)
        auto = plant(edges, n)
        assert check_assumptions(auto) is None, seed
        v = i_verdict(auto, indicators, delay=True)
        ok, delay = independent(auto, set(indicators))
        assert v.diagnosable is ok, (seed, indicators, v.witness)
        if ok:
            assert v.delay == delay, seed       # events after the indicator before the observer is certain
        verdicts[ok] += 1
        g = faudes_system(edges)
        expected = indicator_diagnosable(g, failure_type_map(tmp_path / "ftm.txt", ["f"], indicators))
        if family in (0, 1):
            assert ok is expected, (seed, family)
            libfaudes[family] += 1
        elif ok is not expected:
            differ.append((seed, ok))
        if faudes_diagnosable(g):              # diagnosable => I-diagnosable for any indicators
            assert ok
    assert verdicts[True] >= 50 and verdicts[False] >= 50, verdicts
    assert libfaudes[0] >= 100 and libfaudes[1] >= 100, libfaudes
    # with a single indicator libFAUDES' trimming errs both ways (the two tests below); here it differs on
    # a minority of the draws
    assert {ok for _, ok in differ} == {True, False} and len(differ) < 40, differ


def test_libfaudes_misses_an_indicator_that_gives_the_fault_away():
    # after f the plant loops a, b, c in state 2; the indicator c never occurs fault-free, so the diagnoser is
    # certain at the indicator. libFAUDES trims only pair-graph states with one incoming transition, keeps the
    # confused cycle f (a)* that no indicator follows, and says not I-diagnosable
    pytest.importorskip("faudes")
    edges = [("0", "a", "1"), ("1", "a", "0"), ("1", "b", "0"), ("2", "c", "2"), ("2", "a", "2"), ("2", "b", "2"),
             ("1", "f", "2")]
    v = i_verdict(plant(edges, 3), ["c"], delay=True)
    assert v.diagnosable is True and v.delay == 0      # certain at the indicator itself
    assert diagnosability(plant(edges, 3)).diagnosable is False
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        assert indicator_diagnosable(faudes_system(edges), failure_type_map(f"{tmp}/ftm.txt", ["f"], ["c"])) is False


def test_libfaudes_trims_away_a_confused_cycle_after_the_indicator():
    # b f c b a b (a b)* and u b c b a b (a b)* look alike; the indicator a comes after f, so the plant is not
    # I-diagnosable; libFAUDES says it is
    pytest.importorskip("faudes")
    edges = [("0", "b", "3"), ("0", "c", "3"), ("0", "a", "2"), ("0", "u", "1"), ("1", "c", "0"), ("1", "b", "2"),
             ("1", "u", "3"), ("2", "a", "1"), ("2", "c", "1"), ("3", "c", "3"), ("4", "c", "6"), ("4", "b", "6"),
             ("4", "a", "7"), ("4", "u", "5"), ("5", "c", "7"), ("6", "a", "7"), ("7", "b", "4"), ("3", "f", "5")]
    auto = plant(edges, 8)
    v = i_verdict(auto, ["a"])
    assert v.diagnosable is False
    # the faulty lasso has the indicator after the fault, the normal one no fault, both the same observation
    replay_lasso(auto, v.witness.to_dict(), {"all": OBSERVABLE},
                 lambda word: None if "f" in word else _run(auto, 0, word),
                 lambda word: "f" in word and "a" in word[word.index("f"):])
    assert sorted(v.witness.faulty.cycle) == ["a", "b"]
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        assert indicator_diagnosable(faudes_system(edges), failure_type_map(f"{tmp}/ftm.txt", ["f"], ["a"])) is True


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 9), st.sampled_from([("a",), ("s",), ("a", "b"), OBSERVABLE]))
def test_fewer_indicators_never_break_i_diagnosability_and_all_observable_indicators_give_the_central_verdict(
        seed, n, indicators):
    auto = plant(random_live(n, seed, seed % 2 == 0), n)
    one = i_verdict(auto, indicators).diagnosable
    # every string a subset's indicator makes a failure is one for the whole set too
    assert one is False or i_verdict(auto, indicators[:1]).diagnosable is True
    assert i_verdict(auto, OBSERVABLE).diagnosable is diagnosability(auto).diagnosable
    if diagnosability(auto).diagnosable:
        assert one is True


def test_an_unknown_indicator_is_refused():
    auto = plant(random_live(4, 1, False), 4)
    with pytest.raises(Exception, match="unknown indicator event 'x'"):
        indicator_problems(auto, ("x",))


def test_cli_indicator_document(capsys):
    import json

    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS
    from fddcli.cli.app import main

    pump = "specs/examples/pump_indicator.yaml"
    assert main(["diagnosability", pump, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "not-diagnosable"
    assert main(["diagnosability", pump, "--indicator", "demand", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
    assert doc["verdict"] == "diagnosable" and doc["indicators"] == ["demand"] and doc["faults"] == {
        "wear": "diagnosable"}
    # 'tick' as indicator: a worn pump ticks before any demand, and may tick forever
    assert main(["diagnosability", pump, "--indicator", "tick", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["verdict"] == "not-diagnosable" and doc["witness"]["faulty"] == {"prefix": ["wear", "tick"],
                                                                                 "cycle": ["tick"]}
    assert main(["diagnosability", pump, "--indicator", "demnd"]) == 2
    assert "did you mean 'demand'" in capsys.readouterr().err
