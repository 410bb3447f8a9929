"""Crisp diagnosability (verifier), the Sampath diagnoser and the automaton file formats."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.des.diagnosability import diagnosability
from fddcli.des.diagnoser import build_diagnoser
from fddcli.des.formats import read_fsm, read_gen, to_dot, to_fsm, to_gen
from fddcli.des.model import from_edges


def auto(edges, unobs=("f",), faults=("f",), init="0"):
    states = sorted({a for a, _, _ in edges} | {b for _, _, b in edges})
    events = sorted({e for _, e, _ in edges})
    return from_edges(states, events, edges, [init], [e not in unobs for e in events],
                      [e if e in faults else None for e in events])


# Sampath et al. (1995)-style minimal cases: after the unobservable fault f the plant either
# repeats the normal observation forever (not diagnosable) or shows a new event (diagnosable).
SAME_OBSERVATION = [("0", "a", "1"), ("0", "f", "2"), ("1", "b", "1"), ("2", "a", "3"), ("3", "b", "3")]
NEW_EVENT = [("0", "a", "1"), ("0", "f", "2"), ("1", "b", "1"), ("2", "a", "3"), ("3", "c", "3")]
# libFAUDES diagnosis tutorial system diag_system_3: diagnosable (the fault forces 'beta beta')
FAUDES_SYSTEM_3 = [("1", "alpha", "2"), ("2", "beta", "1"), ("2", "f", "3"), ("3", "beta", "2")]


def test_not_diagnosable_with_witness_of_equal_observation():
    v = diagnosability(auto(SAME_OBSERVATION))
    assert v.verdict == "not-diagnosable" and v.diagnosable is False
    w = v.witness.to_dict()
    assert w["faulty"] == {"prefix": ["f", "a"], "cycle": ["b"]}
    assert w["normal"] == {"prefix": ["a"], "cycle": ["b"]}
    assert w["observation"] == {"prefix": ["a"], "cycle": ["b"]}


def test_diagnosable_cases():
    assert diagnosability(auto(NEW_EVENT)).verdict == "diagnosable"
    assert diagnosability(auto(FAUDES_SYSTEM_3, init="1")).diagnosable is True


def test_yoo_lafortune_style_delayed_confusion():
    # the faulty branch mimics the normal loop for two steps, then diverges: still diagnosable
    edges = [("0", "a", "1"), ("1", "b", "0"), ("0", "f", "2"), ("2", "a", "3"), ("3", "b", "4"),
             ("4", "c", "4")]
    assert diagnosability(auto(edges)).verdict == "diagnosable"
    # with a second fault class g that is diagnosable and f that is not
    edges2 = SAME_OBSERVATION + [("1", "g", "5"), ("5", "d", "5")]
    v = diagnosability(auto(edges2, unobs=("f", "g"), faults=("f", "g")))
    assert v.faults == {"f": "not-diagnosable", "g": "diagnosable"}


def test_assumption_violations_are_their_own_verdict():
    dead = auto([("0", "a", "1"), ("0", "f", "2"), ("1", "b", "1")])
    v = diagnosability(dead)
    assert v.verdict == "assumption-violated" and v.diagnosable is None
    assert v.reason == "the language is not live: state '2' is reachable and has no outgoing transition"
    cyc = auto([("0", "u", "1"), ("1", "u", "0"), ("0", "f", "2"), ("2", "a", "2"), ("1", "a", "1")],
               unobs=("u", "f"))
    v = diagnosability(cyc)
    assert v.verdict == "assumption-violated"
    assert v.reason == "there is a cycle of unobservable events through the states 0 -> 1 -> 0"


def random_plant(seed, fault_observable):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    edges = []
    for s in range(n):
        for e in ("a", "b"):
            if rng.random() < 0.7 or e == "a":
                edges.append((str(s), e, str(int(rng.integers(0, n)))))
    src = str(int(rng.integers(0, n)))
    edges.append((src, "f", str(int(rng.integers(0, n)))))
    return auto(edges, unobs=() if fault_observable else ("f",))


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 100_000))
def test_theorem_5_2_2_1_crisp_observable_fault_events_give_diagnosability(seed):
    # with every event observable the plant is observable; it is then diagnosable iff the
    # fault events are observable (theorem of section 5.2.2.1)
    assert diagnosability(random_plant(seed, True)).verdict == "diagnosable"


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 100_000))
def test_theorem_5_2_2_1_crisp_unobservable_self_loop_fault_is_not_diagnosable(seed):
    # a fault into a twin of the initial state (same outgoing events and targets) cannot be
    # recovered from the outputs, although every normal event is observable
    base = random_plant(seed, True)
    src, ev, dst = base.edges()
    edges = [(base.places[s], base.events[e], base.places[d]) for s, e, d in zip(src, ev, dst)
             if base.events[e] != "f"]
    edges += [("0f", e, d) for s, e, d in edges if s == "0"]
    edges.append(("0", "f", "0f"))
    v = diagnosability(auto(edges))
    assert v.verdict == "not-diagnosable"
    w = v.witness.to_dict()
    assert "f" in w["faulty"]["prefix"] + w["faulty"]["cycle"]
    assert "f" not in w["normal"]["prefix"] + w["normal"]["cycle"]


def test_verifier_agrees_with_the_diagnoser_on_certainty():
    d = build_diagnoser(auto(FAUDES_SYSTEM_3, init="1"))
    assert [d.status(k)["f"] for k in range(len(d.states))] == ["normal", "normal", "uncertain", "faulty",
                                                                  "faulty"]
    assert d.state_label(2) == "{1:N 2:f}"
    d2 = build_diagnoser(auto(SAME_OBSERVATION))
    assert {d2.status(k)["f"] for k in range(len(d2.states))} == {"normal", "uncertain"}


GEN = """<Generator>
"Generator"
<Alphabet>
"alpha"  "beta"  "f" +o+
</Alphabet>
<States>
1 2 3
</States>
<TransRel>
1 "alpha" 2
2 "beta" 1
2 "f" 3
3 "beta" 2
</TransRel>
<InitStates>
1
</InitStates>
<MarkedStates>
</MarkedStates>
</Generator>
"""

XML = """<Generator name="g"><Alphabet><Event name="a"/><Event name="f"><Unobservable/></Event></Alphabet>
<StateSet><State id="1" name="s1"><Initial/></State><State id="2" name="s2"/></StateSet>
<TransitionRelation><Transition x1="1" event="a" x2="1"/><Transition x1="1" event="f" x2="2"/>
<Transition x1="2" event="a" x2="2"/></TransitionRelation></Generator>"""


def test_gen_token_and_xml_read_and_round_trip(tmp_path):
    p = tmp_path / "sys.gen"
    p.write_text(GEN)
    g = read_gen(str(p))
    assert g.events == ("alpha", "beta", "f") and g.observable.tolist() == [True, True, False]
    assert g.places == ("1", "2", "3") and g.initial.tolist() == [1, 0, 0]
    assert diagnosability(g.with_overrides(faults=["f"])).verdict == "diagnosable"
    back = tmp_path / "back.gen"
    back.write_text(to_gen(g))
    g2 = read_gen(str(back))
    assert np.array_equal(g2.structure, g.structure) and g2.observable.tolist() == g.observable.tolist()
    x = tmp_path / "x.gen"
    x.write_text(XML)
    gx = read_gen(str(x))
    assert gx.places == ("s1", "s2") and gx.observable.tolist() == [True, False]
    assert diagnosability(gx.with_overrides(faults=["f"])).verdict == "not-diagnosable"


def test_fsm_round_trip(tmp_path):
    a = auto(SAME_OBSERVATION)
    p = tmp_path / "m.fsm"
    p.write_text(to_fsm(a))
    b = read_fsm(str(p))
    def named(x):
        src, ev, dst = x.edges()
        return {(x.places[s], x.events[e], x.places[d]) for s, e, d in zip(src, ev, dst)}

    assert b.places == a.places and named(b) == named(a)
    assert dict(zip(b.events, b.observable.tolist())) == dict(zip(a.events, a.observable.tolist()))


def test_dot_export_marks_unobservable_and_fault_edges():
    text = to_dot(auto(SAME_OBSERVATION))
    assert '"0" -> "2" [label="f", style=dashed, color=red];' in text
    assert '__start -> "0";' in text


def test_override_with_unknown_event_names_it():
    with pytest.raises(ValueError, match="unknown event 'g'"):
        auto(SAME_OBSERVATION).with_overrides(faults=["g"])


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 40), st.booleans())
def test_symmetric_search_decides_as_the_plain_verifier(seed, n, signature):
    # the deciding search stores each label-0 pair once; it must find a confusing cycle exactly when
    # the plain verifier search does, and reach no more states
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from des_factory import EVENTS, UNOBSERVABLE, random_live

    from fddcli.des.verifier import OBS_NORMAL, UO_FAULT, UO_NORMAL, _search

    a = from_edges([str(i) for i in range(n)], EVENTS, random_live(n, seed, signature), ["0"],
                   [e not in UNOBSERVABLE for e in EVENTS])
    src, ev, dst = a.edges()
    kind = np.where(a.observable, OBS_NORMAL, UO_NORMAL)
    kind[EVENTS.index("f")] = UO_FAULT
    m = len(EVENTS)
    order = np.lexsort((ev, src))
    sp = np.cumsum(np.bincount(src[order] * m + ev[order] + 1, minlength=n * m + 1))
    out = []
    for sym in (True, False):
        marks = np.zeros((2 * n * n + 31) // 32, np.uint64)
        res = _search((n, m, sp, dst[order], ev[order], kind), np.array([0]), marks, 4, sym)
        out.append((res[0], res[6]))
    (f_sym, s_sym), (f_plain, s_plain) = out
    assert f_sym == f_plain
    if not f_plain:
        assert s_sym <= s_plain


def test_a_verifier_too_large_for_memory_is_refused_before_anything_is_allocated():
    from fddcli.des.automaton import from_index_edges
    from fddcli.errors import DataError

    n = 50_000  # a live ring with an unobservable fault chord: only the verifier's size is in the way
    src = np.concatenate([np.arange(n), [0]])
    dst = np.concatenate([(np.arange(n) + 1) % n, [n // 2]])
    ev = np.concatenate([np.zeros(n, np.int64), [1]])
    a = from_index_edges([str(i) for i in range(n)], ["a", "f"], (src, ev, dst), [0], [True, False], [None, "f"])
    with pytest.raises(DataError, match=r"^the automaton has 50,000 states: its verifier has 5,000,000,000 possible "
                                        r"states, whose marks would take 1\.2 GiB \(at most 1 GiB\); split the model "
                                        r"or abstract it first$"):
        diagnosability(a)
