"""The detection delay (K-diagnosability: ``fdd diagnosability --delay``, and with sites) and the
co-verifier's memory bound.

The oracle is brute force over strings, independent of the verifier: every string of the plant up
to length L, each with the fault-free states a site may believe in after it.  A faulty string is
confused when each site sees in it what it sees in some fault-free string; the delay is one more
than the most events after the fault of a confused faulty string.
"""
import numpy as np
import pytest

from des_factory import EVENTS, random_live
from fddcli.api import diagnosability
from fddcli.cli.app import main
from fddcli.des.codiagnosability import codiagnosability
from fddcli.des.model import from_edges

OBSERVABLE = ("a", "b", "c", "s")
#: brute force reaches strings of this length (every draw below keeps its witness within it or says so)
L = 8


def plant(edges, n, observable=OBSERVABLE):
    return from_edges([str(i) for i in range(n)], EVENTS, edges, ["0"], [e in observable for e in EVENTS],
                      ["f" if e == "f" else None for e in EVENTS])


def _succ(edges):
    succ = {}
    for x, e, y in edges:
        succ.setdefault(x, []).append((e, y))
    return succ


def brute_delay(edges, sites, length=L):
    """The delay over the plant's strings up to ``length`` (None when no fault occurs within it).

    Each string carries, per site, the fault-free states some fault-free string with the same
    projection onto the site's events reaches (closed under the events the site does not see)."""
    succ = _succ(edges)

    def close(states, site):
        out, todo = set(states), list(states)
        while todo:
            for e, y in succ.get(todo.pop(), ()):
                if e != "f" and e not in site and y not in out:
                    out.add(y)
                    todo.append(y)
        return frozenset(out)

    best = None
    stack = [("0", (), tuple(close({"0"}, site) for site in sites))]
    while stack:
        x, w, est = stack.pop()
        if "f" in w and all(est):          # a faulty string no site can tell from a fault-free one
            after = len(w) - 1 - w.index("f")
            best = after if best is None else max(best, after)
        if len(w) < length:
            for e, y in succ.get(x, ()):
                nest = tuple(close({z for q in E for ee, z in succ.get(q, ()) if ee == e}, site) if e in site else E
                             for E, site in zip(est, sites))
                stack.append((y, w + (e,), nest))
    return None if best is None else best + 1


def _replay_confused(edges, witness, sites):
    """The delay witness runs on the plant, and each site's fault-free string runs too and shows that site
    what the faulty string shows it."""
    succ = {(x, e): y for x, e, y in edges}

    def run(word):
        x = "0"
        for e in word:
            x = succ.get((x, e))
            if x is None:
                return None
        return x

    assert run(witness.faulty) is not None
    for name, events in sites.items():
        t = witness.sites[name]
        assert "f" not in t.normal and run(t.normal) is not None
        assert [e for e in t.normal if e in events] == [e for e in witness.faulty if e in events] == t.observation


def _draws(count=240):
    for seed in range(count):
        rng = np.random.default_rng(seed)
        n = int(rng.integers(3, 6))
        yield seed, n, random_live(n, seed, seed % 3 == 0)


def test_the_central_delay_equals_brute_force_over_strings():
    equal = 0
    for seed, n, edges in _draws():
        doc = diagnosability(plant(edges, n), delay=True)
        if not doc.diagnosable:
            assert "delay" not in doc.to_dict()
            continue
        bf = brute_delay(edges, [OBSERVABLE])
        w = doc.delay_witness
        if w is None:                     # the fault is unreachable
            assert doc.delay == 0 and bf is None
            continue
        assert w.after_fault == doc.delay - 1 == len(w.faulty) - 1 - w.faulty.index("f")
        _replay_confused(edges, w, {"observer": OBSERVABLE})
        assert bf is not None and bf <= doc.delay, seed
        if len(w.faulty) <= L:            # brute force sees the witness: it finds exactly the delay
            assert bf == doc.delay, seed
            equal += 1
    assert equal >= 40


def test_the_co_diagnosability_delay_equals_brute_force_over_strings():
    pairs = [(("a", "s"), ("b", "c")), (("a", "b", "s"), ("c", "s")), (("a", "b"), ("b", "c", "s"))]
    equal = 0
    for seed, n, edges in _draws():
        if seed % 2:
            continue
        sites = dict(zip("AB", pairs[seed % 3]))
        v = diagnosability(plant(edges, n), sites=sites)
        if not v.diagnosable:
            continue
        w = v.delay_witness
        bf = brute_delay(edges, list(sites.values()))
        if w is None:
            assert v.delay == 0 and bf is None
            continue
        _replay_confused(edges, w, sites)
        assert bf <= v.delay
        if len(w.faulty) <= L:
            assert bf == v.delay, seed
            equal += 1
    assert equal >= 15


def test_delay_laws():
    # seeing more never lengthens the delay; sites never beat the centre seeing their union; another site
    # never lengthens it; an unobservable reachable fault needs at least one event
    checked = 0
    for seed, n, edges in _draws():
        if seed % 4:
            continue
        full = diagnosability(plant(edges, n), delay=True)
        if not full.diagnosable:
            continue
        for hidden in ("a", "b", "c"):
            fewer = diagnosability(plant(edges, n, tuple(e for e in OBSERVABLE if e != hidden)), delay=True)
            if fewer.diagnosable:
                assert fewer.delay >= full.delay, (seed, hidden)
                checked += 1
        a = plant(edges, n)
        two = codiagnosability(a, {"A": ("a", "s"), "B": ("b", "c", "s")})
        if two.diagnosable:
            assert two.delay >= full.delay
            three = codiagnosability(a, {"A": ("a", "s"), "B": ("b", "c", "s"), "C": ("a", "b")})
            assert three.diagnosable and three.delay <= two.delay
        if full.delay_witness is not None:
            assert full.delay >= 1
    assert checked >= 12


def test_delay_on_the_command_line(capsys):
    assert main(["diagnosability", "specs/examples/valve_des.yaml", "--delay"]) == 0
    out = capsys.readouterr()
    assert out.out == "diagnosable\n"
    assert "detection delay: the diagnoser is certain at most 2 events after every failure" in out.err
    assert "stick open_cmd  (1 event after the failure, not yet certain)" in out.err
    assert main(["diagnosability", "specs/examples/valve_des.yaml", "--delay", "--json"]) == 0
    import json

    doc = json.loads(capsys.readouterr().out)
    assert doc["delay"] == 2 and doc["delay_witness"] == {
        "fault": "stick", "faulty": ["stick", "open_cmd"], "after_fault": 1,
        "sites": {"observer": {"normal": ["open_cmd"], "observation": ["open_cmd"]}}}
    assert main(["diagnosability", "specs/examples/valve_des.yaml", "--json"]) == 0
    assert "delay" not in json.loads(capsys.readouterr().out)
    # not diagnosable: no delay to give
    assert main(["diagnosability", "specs/examples/pump_indicator.yaml", "--delay", "--json"]) == 0
    assert "delay" not in json.loads(capsys.readouterr().out)


def _rings(n):
    """A normal a-ring of n states and, after the fault f from 0, a faulty a-ring of n - 1; b jumps inside each
    ring.  Every string runs on both rings, so a site seeing a and b stays unsure forever, which the search
    finds only on the pairs' a-cycle, lcm(n, n - 1) states long."""
    edges = [(str(i), "a", str((i + 1) % n)) for i in range(n)] + [(str(i), "b", str(3 * i % n)) for i in range(n)]
    edges += [(str(n + i), "a", str(n + (i + 1) % (n - 1))) for i in range(n - 1)]
    edges += [(str(n + i), "b", str(n + 3 * i % (n - 1))) for i in range(n - 1)] + [("0", "f", str(n))]
    return from_edges([str(i) for i in range(2 * n - 1)], ("a", "b", "f"), edges, ["0"], [True, True, False],
                      [None, None, "f"])


def test_a_verifier_beyond_the_memory_bound_is_refused_with_the_bound(monkeypatch, capsys, tmp_path):
    from fddcli.des import coverifier
    from fddcli.des.gen import to_gen
    from fddcli.errors import DataError

    a = _rings(300)
    v = codiagnosability(a, {"A": ("a", "b")})
    assert v.verdict == "not-co-diagnosable" and v.verifier_states > 89_700
    monkeypatch.setattr(coverifier, "MAX_TABLE_BYTES", 2**16)
    with pytest.raises(DataError, match=r"^the co-diagnosability verifier of failure 'f' reached [\d,]+ states, "
                                        r"whose table and search path would exceed 64 KiB \(it has up to "
                                        r"717,602 states: 599\^1 normal copies × 1 × 599 × 2\); use fewer "
                                        r"sites or a smaller model$"):
        codiagnosability(a, {"A": ("a", "b")})
    g = tmp_path / "rings.gen"
    g.write_text(to_gen(a))
    assert main(["diagnosability", str(g), "--faults", "f", "--site", "A=a,b", "--site", "B=a,b"]) == 4
    err = capsys.readouterr().err
    assert err.startswith("error: the co-diagnosability verifier of failure 'f' reached ") and "64 KiB" in err
    assert err.count("\n") == 1
