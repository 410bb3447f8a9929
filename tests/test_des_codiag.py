"""Co-diagnosability across sites, diagnosability against a specification K and the detection delay.

libFAUDES 2.34 (the `faudes` package) writes the plants and specifications and is the oracle for
IsCoDiagnosable and IsLanguageDiagnosable; an independent subset-construction search (per-site
observers of the normal behaviour, run beside the plant) checks the detection delay; witnesses
replay on the model.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from des_factory import EVENTS, random_live
from fddcli.des.codiagnosability import codiagnosability, fault_problem
from fddcli.des.diagnosability import diagnosability
from fddcli.des.language import spec_problem
from fddcli.des.model import from_edges

#: des_factory's events and 't', a second signature event of the faulty part
ALL = EVENTS + ("t",)
OBSERVABLE = ("a", "b", "c", "s", "t")
#: site pairs covering every observable event (no cycle escapes all sites)
SITE_PAIRS = [(("a", "s"), ("b", "c")), (("a", "b"), ("b", "c", "s")), (("a", "b", "c"), ("s",)),
              (("a", "c"), ("b", "s")), (("a", "s"), ("a", "b", "c")), (("a", "b", "s"), ("c", "s")),
              (("a", "b"), ("b", "c"))]
SPLIT_PAIRS = [(("a", "b", "s"), ("b", "c", "t")), (("a", "b", "c", "s"), ("a", "b", "c", "t")), (("s",), ("t",))]


def plant(edges, n):
    return from_edges([str(i) for i in range(n)], ALL, edges, ["0"], [e in OBSERVABLE for e in ALL],
                      ["f" if e == "f" else None for e in ALL])


def draw(seed):
    """One draw: n states, four families (free faulty part, signature event, deadlocks, two signatures)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 22))
    family = seed % 4
    edges = random_live(n, seed, family in (1, 3))
    if family == 2:      # some states lose their events: deadlocks, counted as libFAUDES does
        edges = [x for x in edges if x[1] == "f" or rng.random() < 0.8]
    if family == 3:      # the faulty part shows 's' into even states, 't' into odd ones; each seen by one site
        edges = [(x, "t" if e == "s" and int(y) % 2 else e, y) for x, e, y in edges]
        return n, edges, SPLIT_PAIRS[seed // 4 % len(SPLIT_PAIRS)]
    return n, edges, SITE_PAIRS[seed % len(SITE_PAIRS)]


def _run(auto, start, word):
    """The state after ``word`` from ``start`` in a deterministic automaton (None when it blocks)."""
    src, ev, dst = auto.edges()
    step = {(int(s), auto.events[e]): int(d) for s, e, d in zip(src, ev, dst)}
    x = start
    for e in word:
        x = step.get((x, e))
        if x is None:
            return None
    return x


def _alone(v):
    """Per site, whether it diagnoses every failure alone."""
    return {s: x.alone for s, x in v.sites.items()}


def _project(word, site):
    return [e for e in word if e in site]


def replay_lasso(auto, witness, sites, normal_ok, failed):
    """A not-co-diagnosable witness: the faulty lasso runs on the plant and fails; each site's normal
    lasso runs on the normal behaviour with the same projection (prefix and cycle alike)."""
    f = witness["faulty"]
    x = _run(auto, _x0(auto), f["prefix"])
    assert x is not None and failed(f["prefix"])
    if f["cycle"]:
        assert _run(auto, x, f["cycle"]) == x
    else:                 # a deadlock after the failure
        assert int((auto.edges()[0] == x).sum()) == 0
    for name, events in sites.items():
        w = witness["sites"][name]
        nrm = w["normal"]
        y = normal_ok(nrm["prefix"])
        assert y is not None
        if nrm["cycle"]:
            assert normal_ok(nrm["prefix"] + nrm["cycle"]) == y
        for part in ("prefix", "cycle"):
            assert _project(nrm[part], events) == _project(f[part], events) == w["observation"][part]


def observer_delay(auto, sites, fault_free, leaves):
    """Independent oracle: the plant beside one subset-construction observer per site (the normal
    states consistent with that site's observation so far). Returns (co-diagnosable, delay)."""
    src, ev, dst = auto.edges()
    succ = {}
    for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist()):
        succ.setdefault(s, []).append((auto.events[e], d))
    names = list(sites)

    def close(states, site):
        out, stack = set(states), list(states)
        while stack:
            q = stack.pop()
            for e, d in fault_free.get(q, ()):
                if e not in site and d not in out:
                    out.add(d)
                    stack.append(d)
        return frozenset(out)

    def moves(state):
        x, lab, est = state
        for e, d in succ.get(x, []):
            nest = tuple(close({y for q in E for ee, y in fault_free.get(q, ()) if ee == e}, sites[s])
                         if e in sites[s] else E for E, s in zip(est, names))
            nlab = 1 if lab or leaves(x, e) else 0
            if not nlab or all(nest):        # a failed string nobody is certain of yet
                yield (d, nlab, nest)

    memo, onpath = {}, set()

    def confused(state):
        """The most further events with every site unsure (a cycle or deadlock raises _Cycle)."""
        if state in memo:
            return memo[state]
        if state in onpath or not succ.get(state[0]):
            raise _Cycle
        onpath.add(state)
        memo[state] = max((1 + confused(w) for w in moves(state)), default=0)
        onpath.discard(state)
        return memo[state]

    x0 = int(np.flatnonzero(auto.initial > 0)[0])
    start = (x0, 0, tuple(close({x0}, sites[s]) for s in names))
    seen, stack, entry = {start}, [start], []
    try:
        while stack:
            for w in moves(stack.pop()):
                if w[1]:
                    entry.append(confused(w))
                elif w not in seen:
                    seen.add(w)
                    stack.append(w)
    except _Cycle:
        return False, None
    return True, (max(entry) + 1 if entry else 0)


class _Cycle(Exception):
    pass


def _fault_free(auto):
    src, ev, dst = auto.edges()
    out = {}
    for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist()):
        if auto.events[e] != "f":
            out.setdefault(s, []).append((auto.events[e], d))
    return out


def _system(edges, n):
    """A libFAUDES System over the states s0..s{n-1} (initial s0), 'f' and 'u' unobservable."""
    import faudes

    g = faudes.System()
    for e in ALL:
        g.InsEvent(e)
        if e not in OBSERVABLE:
            g.ClrObservable(e)
    for i in range(n):
        g.InsState("s" + str(i))
    for x, e, y in edges:
        g.SetTransition("s" + x, e, "s" + y)
    g.SetInitState("s0")
    return g


def _write_pair(tmp_path, k, edges, n, spec_edges, write=True):
    """The plant and a specification as libFAUDES writes them, and as fdd reads them back."""
    from fddcli.des.gen import read_gen

    out = []
    for name, es in (("g", edges), ("k", spec_edges)):
        g = _system(es, n)
        faults = ["f"] if name == "g" and any(e == "f" for _, e, _ in es) else []
        if write:
            path = tmp_path / f"{name}{k}.gen"
            g.Write(str(path))
            out += [g, read_gen(str(path)).with_overrides(faults=faults)]
        else:
            out += [g, from_edges([f"s{i}" for i in range(n)], ALL, [("s" + x, e, "s" + y) for x, e, y in es],
                                  ["s0"], [e in OBSERVABLE for e in ALL], ["f" if e in faults else None for e in ALL])]
    return out


def _alphabets(sites):
    import faudes

    av = faudes.EventSetVector()
    for events in sites:
        es = faudes.EventSet()
        for e in events:
            es.Insert(e)
        av.Append(es)
    return av


def test_verdicts_equal_libfaudes_iscodiagnosable_on_files_it_writes(tmp_path):
    faudes = pytest.importorskip("faudes")
    verdicts = {True: 0, False: 0}
    central_only = no_site_alone = deadlocks = 0
    for seed in range(300):
        n, edges, pair = draw(seed)
        g, auto, spec, _ = _write_pair(tmp_path, seed, edges, n, [x for x in edges if x[1] != "f"])
        expected = bool(faudes.IsCoDiagnosable(g, spec, _alphabets(pair)))
        sites = {"A": pair[0], "B": pair[1]}
        v = codiagnosability(auto, sites)
        assert v.diagnosable is expected, (seed, n, pair, v.verdict)
        verdicts[expected] += 1
        fault_free = _fault_free(auto)
        ok, delay = observer_delay(auto, sites, fault_free, lambda x, e: e == "f")
        assert ok is expected
        if expected:
            assert v.delay == delay, seed
            no_site_alone += set(_alone(v).values()) == {"not-diagnosable"}
            w = None if v.delay_witness is None else v.delay_witness.to_dict()
            if w is not None:    # the failure, then after_fault = delay - 1 events with every site unsure
                assert _run(auto, _x0(auto), w["faulty"]) is not None
                assert len(w["faulty"]) - 1 - w["faulty"].index("f") == w["after_fault"] == delay - 1
                for s, events in sites.items():
                    assert _project(w["sites"][s]["normal"], events) == _project(w["faulty"], events)
                    assert "f" not in w["sites"][s]["normal"]
        else:
            central = codiagnosability(auto, {"all": OBSERVABLE}, delay=False)
            central_only += central.diagnosable is True
            deadlocks += not v.witness.to_dict()["faulty"]["cycle"]
            replay_lasso(auto, v.witness.to_dict(), sites, lambda word: _run_normal(auto, word),
                         lambda word: "f" in word)
    # both verdicts often; the cases the issue names occur: centrally diagnosable yet not co-diagnosable,
    # co-diagnosable with no site diagnosing alone, and confused deadlocks
    assert verdicts[True] >= 50 and verdicts[False] >= 50, verdicts
    assert central_only >= 10 and no_site_alone >= 15 and deadlocks >= 3, (central_only, no_site_alone, deadlocks)


def _run_normal(auto, word):
    return None if "f" in word else _run(auto, _x0(auto), word)


def _x0(auto):
    return int(np.flatnonzero(auto.initial > 0)[0])


def language_draw(seed):
    """A plant whose failures are ordinary events K forbids: random_live's fault edges relabelled with an
    event their source lacks, K the normal part. Failed strings end in states K has not, so libFAUDES'
    verifier, whose state order ignores the confusion label, never merges a confused state with a normal one."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 16))
    edges = random_live(n, seed, seed % 2 == 0)
    k = max(1, min(n - 1, int(round(n * 0.5))))
    used = {(x, e) for x, e, _ in edges}
    out = []
    for x, e, y in edges:
        if e == "f":
            free = [c for c in ("u", "a", "b", "c") if (x, c) not in used]
            if not free:
                continue
            e = free[int(rng.integers(len(free)))]
            used.add((x, e))
        out.append((x, e, y))
    return out, n, [x for x in out if int(x[0]) < k and int(x[2]) < k]


def test_specification_verdicts_equal_libfaudes_language_and_codiagnosability(tmp_path):
    faudes = pytest.importorskip("faudes")
    verdicts = {True: 0, False: 0}
    for seed in range(90):
        g, auto, kg, spec = _write_pair(tmp_path, seed, *language_draw(5000 + seed))
        p = spec_problem(auto, spec, "K")
        pair = SITE_PAIRS[seed % len(SITE_PAIRS)]
        sites = {"A": pair[0], "B": pair[1]}
        v = codiagnosability(auto, sites, [p], delay=False)
        expected = bool(faudes.IsCoDiagnosable(g, kg, _alphabets(pair)))
        assert v.diagnosable is expected, (seed, pair, v.verdict)
        verdicts[expected] += 1
        central = codiagnosability(auto, {"all": OBSERVABLE}, [p], delay=False)
        assert central.diagnosable is bool(faudes.IsLanguageDiagnosable(g, kg)), seed
        if not expected:
            kstep = {(spec.places[s], spec.events[e]): spec.places[d] for s, e, d in zip(*spec.edges())}

            def in_k(word):
                q = "s0"
                for e in word:
                    q = kstep.get((q, e))
                    if q is None:
                        return None
                return q

            replay_lasso(auto, v.witness.to_dict(), sites, lambda word: in_k(word) and _run(auto, _x0(auto), word),
                         lambda word: in_k(word) is None)
    assert verdicts[True] >= 15 and verdicts[False] >= 15, verdicts


def test_a_failure_libfaudes_misses_because_its_verifier_merges_confused_and_normal_states():
    # after u c the plant left K (K lacks 3 -c-> 3) but is in state 3 as the normal string c is; libFAUDES'
    # VerifierState::operator< ignores the label, so the confused state (3, 3, 3) is taken for the normal one
    faudes = pytest.importorskip("faudes")
    edges = [("0", "u", "3"), ("0", "c", "3"), ("3", "c", "3"), ("3", "a", "1"), ("1", "a", "1")]
    spec_edges = [x for x in edges if x != ("3", "c", "3")]
    g, auto, kg, spec = _write_pair(None, 0, edges, 4, spec_edges, write=False)
    assert bool(faudes.IsLanguageDiagnosable(g, kg)) is True
    v = codiagnosability(auto, {"all": OBSERVABLE}, [spec_problem(auto, spec, "K")])
    assert v.verdict == "not-co-diagnosable"
    w = v.witness.to_dict()
    assert w["faulty"] == {"prefix": ["u", "c", "a"], "cycle": ["a"]}
    assert w["sites"]["all"]["normal"] == {"prefix": ["c", "a"], "cycle": ["a"]}


# libFAUDES' decentralised-diagnosis tutorial (diag_4_decentralizeddiagnosis.cpp, data/diag_system_4_*),
# transcribed by hand: a, b, c unobservable; b and c leave the specification K.
TUTORIAL_1 = [("1", "b", "2"), ("1", "a", "3"), ("1", "c", "4"), ("2", "e", "5"), ("3", "e", "6"), ("4", "h", "7"),
              ("5", "f", "2"), ("5", "i", "8"), ("6", "f", "3"), ("6", "d", "9")]
TUTORIAL_1_K = [("1", "a", "3"), ("3", "e", "6"), ("6", "f", "3"), ("6", "d", "9")]
TUTORIAL_2 = [("1", "b", "2"), ("1", "a", "3"), ("1", "c", "4"), ("2", "i", "5"), ("3", "d", "6"), ("4", "h", "7")]
TUTORIAL_2_K = [("1", "a", "3"), ("3", "d", "6")]


def _tutorial(edges, spec_edges):
    events = sorted({e for _, e, _ in edges})
    states = sorted({a for a, _, _ in edges} | {b for _, _, b in edges}, key=int)
    obs = [e not in ("a", "b", "c") for e in events]
    g = from_edges(states, events, edges, ["1"], obs)
    k = from_edges(sorted({a for a, _, _ in spec_edges} | {b for _, _, b in spec_edges}, key=int), events,
                   spec_edges, ["1"], obs)
    return g, spec_problem(g, k, "K")


def test_libfaudes_tutorial_decentralised_examples():
    g, p = _tutorial(TUTORIAL_1, TUTORIAL_1_K)
    v = codiagnosability(g, {"1": ("d", "e", "f", "i"), "2": ("d", "h")}, [p])
    # the tutorial's system 1 is not co-diagnosable: after b, site 1 sees (e f)* as after a, site 2 nothing
    assert v.verdict == "not-co-diagnosable" and _alone(v) == {"1": "not-diagnosable", "2": "not-diagnosable"}
    assert v.witness.to_dict()["faulty"] == {"prefix": ["b", "e"], "cycle": ["f", "e"]}
    assert v.witness.to_dict()["sites"]["1"]["normal"] == {"prefix": ["a", "e"], "cycle": ["f", "e"]}
    g2, p2 = _tutorial(TUTORIAL_2, TUTORIAL_2_K)
    v2 = codiagnosability(g2, {"1": ("d", "i"), "2": ("d", "h")}, [p2])
    # system 2 is: site 1 sees i after b, site 2 sees h after c; neither alone (the other failure deadlocks)
    assert v2.verdict == "co-diagnosable" and _alone(v2) == {"1": "not-diagnosable", "2": "not-diagnosable"}
    assert v2.delay == 1
    faudes = pytest.importorskip("faudes")
    for edges, spec_edges, sites, ok in ((TUTORIAL_1, TUTORIAL_1_K, (("d", "e", "f", "i"), ("d", "h")), False),
                                         (TUTORIAL_2, TUTORIAL_2_K, (("d", "i"), ("d", "h")), True)):
        events = sorted({e for _, e, _ in edges})

        def gen(es):
            x = faudes.System()
            for e in events:
                x.InsEvent(e)
                if e in ("a", "b", "c"):
                    x.ClrObservable(e)
            for a, e, b in es:
                for q in (a, b):
                    if not x.ExistsState(q):
                        x.InsState(q)
                x.SetTransition(a, e, b)
            x.SetInitState("1")
            return x

        assert bool(faudes.IsCoDiagnosable(gen(edges), gen(spec_edges), _alphabets(sites))) is ok


def _auto(seed, n, signature):
    return plant(random_live(n, seed, signature), n)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 100_000), st.integers(3, 24), st.booleans())
def test_one_site_seeing_every_observable_event_gives_the_central_verdict(seed, n, signature):
    a = _auto(seed, n, signature)
    central = diagnosability(a).verdict
    one = codiagnosability(a, {"all": OBSERVABLE}, delay=False).verdict
    assert {"co-diagnosable": "diagnosable", "not-co-diagnosable": "not-diagnosable"}[one] == central


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 100_000), st.integers(3, 24), st.booleans(), st.integers(0, len(SITE_PAIRS) - 1),
       st.sampled_from(OBSERVABLE))
def test_site_laws(seed, n, signature, which, extra):
    a = _auto(seed, n, signature)
    pair = SITE_PAIRS[which]
    sites = {"A": pair[0], "B": pair[1]}
    v = codiagnosability(a, sites, delay=False)
    bigger = codiagnosability(a, {"A": tuple(sorted(set(pair[0]) | {extra})), "B": pair[1]}, delay=False)
    central = codiagnosability(a, {"all": OBSERVABLE}, delay=False)
    if v.diagnosable:
        assert bigger.diagnosable          # more observations never break co-diagnosability
        assert central.diagnosable         # co-diagnosable => centrally diagnosable
    if "diagnosable" in _alone(v).values():
        assert v.diagnosable               # a site diagnosing alone => co-diagnosable


def test_three_sites_and_a_nondeterministic_plant():
    # the plant branches on 'a' after the fault; three sites each see one event
    edges = [("0", "a", "1"), ("1", "b", "0"), ("0", "f", "2"), ("2", "a", "3"), ("2", "a", "4"), ("3", "b", "2"),
             ("4", "c", "4")]
    a = plant(edges, 5)
    v = codiagnosability(a, {"A": ("a",), "B": ("b",), "C": ("c",)})
    # f a b (a b)* looks normal to every site
    assert v.verdict == "not-co-diagnosable"
    assert v.witness.to_dict()["faulty"] == {"prefix": ["f", "a"], "cycle": ["b", "a"]}
    assert set(v.witness.to_dict()["sites"]) == {"A", "B", "C"}
    edges2 = [x for x in edges if x != ("3", "b", "2")] + [("3", "c", "3")]
    v2 = codiagnosability(plant(edges2, 5), {"A": ("a",), "B": ("b",), "C": ("c",)})
    # after f a the plant shows c, which the normal part never does: site C alone diagnoses within 2 events
    assert v2.verdict == "co-diagnosable" and _alone(v2) == {"A": "not-diagnosable", "B": "not-diagnosable",
                                                          "C": "diagnosable"}
    assert v2.delay == 2 and v2.delay_witness.faulty[-2:] == ["f", "a"] and v2.delay_witness.after_fault == 1


def test_a_site_listing_an_unobservable_or_unknown_event_is_refused():
    from fddcli.errors import UsageError

    a = _auto(1, 6, False)
    with pytest.raises(UsageError, match="^site 'A' lists event 'u', which the model marks unobservable; a site "
                                         "observes observable events only$"):
        codiagnosability(a, {"A": ("u",)})
    with pytest.raises(UsageError, match="^site 'A' lists unknown event 'x'"):
        codiagnosability(a, {"A": ("x",)})


def test_a_cycle_no_site_observes_is_harmless_before_the_failure_and_fatal_after_it():
    # 'a b' loops before the fault and c loops after it; site C sees only c, site B only b
    edges = [("0", "a", "1"), ("1", "b", "0"), ("0", "f", "2"), ("2", "c", "2")]
    assert codiagnosability(plant(edges, 3), {"C": ("c",)}).verdict == "co-diagnosable"
    v = codiagnosability(plant(edges, 3), {"B": ("b",)})
    assert v.verdict == "not-co-diagnosable"
    assert v.witness.to_dict()["faulty"] == {"prefix": ["f"], "cycle": ["c"]}
    assert v.witness.to_dict()["sites"]["B"]["observation"] == {"prefix": [], "cycle": []}
    assert "f" not in v.witness.to_dict()["sites"]["B"]["normal"]["prefix"]


def test_a_verifier_beyond_the_bound_is_refused_before_the_search():
    from fddcli.des.automaton import from_index_edges
    from fddcli.errors import DataError

    n = 20_000
    src = np.concatenate([np.arange(n), [0]])
    dst = np.concatenate([(np.arange(n) + 1) % n, [n // 2]])
    ev = np.concatenate([np.zeros(n, np.int64), [1]])
    a = from_index_edges([str(i) for i in range(n)], ["a", "f"], (src, ev, dst), [0], [True, False], [None, "f"])
    with pytest.raises(DataError, match=r"^the co-diagnosability verifier of failure 'f' has up to "
                                        r"320,000,000,000,000,000 states \(20,000\^3 normal copies × 1 tracker × "
                                        r"20,000 plant states × 2\), more than the 1,099,511,627,776 allowed; use "
                                        r"fewer sites or a smaller model$"):
        codiagnosability(a, {"A": ("a",), "B": ("a",), "C": ("a",)})
    assert fault_problem(a, "f").nN == n


def _faudes_diagnoser(d, g):
    """A libFAUDES diagnoser (token text) as {state: estimate} and {(state, event): state}, initial state."""
    import re

    text = d.ToString()
    states_part = text.split("<States>", 1)[1].split("</States>", 1)[0]
    est, cur, mode = {}, None, "<States>"
    for tok in re.findall(r"<[^>]+>|\S+", states_part):
        if tok.startswith("<"):
            mode = tok
            continue
        if mode in ("<States>", "</StateEstimates>") or cur is None:
            cur = int(tok)
            est[cur] = set()
            mode = "<States>"
        elif mode in ("<StateEstimates>", "</DiagLabels>"):
            place = g.StateName(int(tok))
        elif mode == "<DiagLabels>":
            est[cur].add((place, tok != "N"))
    toks = text.split("<TransRel>", 1)[1].split("</TransRel>", 1)[0].split() if "<TransRel>" in text else []
    trans = {(int(toks[j]), toks[j + 1]): int(toks[j + 2]) for j in range(0, len(toks), 3)}
    init = int(text.split("<InitStates>", 1)[1].split("</InitStates>", 1)[0].split()[0])
    return est, trans, init


def test_site_diagnosers_equal_libfaudes_decentralized_diagnoser():
    faudes = pytest.importorskip("faudes")
    from fddcli.des.sites import build_site_diagnoser

    compared = 0
    for seed in range(60):
        n, edges, pair = draw(700 + seed)
        g = _system(edges, n)
        kg = _system([x for x in edges if x[1] != "f"], n)
        dv = faudes.GeneratorVector()
        faudes.DecentralizedDiagnoser(g, kg, _alphabets(pair), dv)
        auto = plant(edges, n)
        for i, events in enumerate(pair):
            mine = build_site_diagnoser(auto, fault_problem(auto, "f"), "AB"[i], events)
            est, trans, init = _faudes_diagnoser(dv.At(i), g)
            if not any(lab for st in mine.states for _, _, lab in st):
                # no failure the site can see: libFAUDES special-cases it (one normal state)
                assert est[init] == {("s0", False)}
                continue
            # walk both from the initial state: the same estimates, the same observable moves
            pairs, queue = {0: init}, [0]
            mt = {(f, auto.events[e]): t for f, e, t in mine.transitions}
            while queue:
                k = queue.pop()
                assert {("s" + auto.places[x], bool(lab)) for x, _, lab in mine.states[k]} == est[pairs[k]]
                for (f, e), t in mt.items():
                    if f == k:
                        assert (pairs[k], e) in trans
                        if t not in pairs:
                            pairs[t] = trans[(pairs[k], e)]
                            queue.append(t)
                assert len([1 for (f, _) in trans if f == pairs[k]]) == len([1 for (f, _) in mt if f == k])
            assert len(pairs) == len(est)
            compared += 1
    assert compared >= 60


def test_fusion_alarms_when_a_site_is_certain_and_names_it():
    from fddcli.des.sites import fuse

    g, p = _tutorial(TUTORIAL_2, TUTORIAL_2_K)
    sites = {"1": ("d", "i"), "2": ("d", "h")}
    idx = [g.events.index(e) for e in ("c", "h")]
    f = fuse(g, [p], sites, idx)
    assert f.decided == (2, "2", "K")
    assert [r[2] for r in f.rows] == [{"1": "normal", "2": "normal"}, {"1": "normal", "2": "faulty"}]
    normal = fuse(g, [p], sites, [g.events.index(e) for e in ("a", "d")])
    assert normal.decided is None and normal.rows[-1][2] == {"1": "normal", "2": "normal"}


def _fuzzy(seed):
    """A random FDES of 5 places (the last two fault places) and 4 observable events."""
    from fddcli.des.automaton import Automaton

    rng = np.random.default_rng(seed)
    s = rng.random((4, 5, 5)) * (rng.random((4, 5, 5)) < 0.4)
    q0 = np.array([1.0, 0.3, 0.0, 0.0, 0.0])
    return Automaton(tuple("pqrxy"), ("a", "b", "c", "d"), s, q0, np.ones(4, bool), (None,) * 4,
                     np.array([False, False, False, True, True]), kind="fdes", name="fz")


@pytest.mark.parametrize("seed", range(6))
def test_per_site_gamma_delta_tables_of_a_fuzzy_model(seed):
    from fddcli.api import diagnosability as api_diagnosability

    a = _fuzzy(seed)
    central = api_diagnosability(a, samples=600, horizon=3, seed=seed)
    v = api_diagnosability(a, samples=600, horizon=3, seed=seed, sites={"all": ["a", "b", "c", "d"],
                                                                         "one": ["a"], "two": ["b", "c"]})
    def rows(table):
        return [r.to_dict() for r in table]

    assert "sites" not in central.to_dict() and rows(v.table) == rows(central.table)
    # the same sampled pairs: a site seeing every event gives the central table; a site seeing fewer
    # events admits at least the same pairs, so its delta is never smaller
    assert rows(v.sites["all"].table) == rows(central.table)
    for name in ("one", "two"):
        for mine, full in zip(v.sites[name].table, central.table):
            assert mine.pairs >= full.pairs and mine.delta >= full.delta
