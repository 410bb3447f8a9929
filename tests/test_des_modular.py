"""Modular diagnosability of a plant given as components (fddcli.des.modular).

libFAUDES 2.34 (the `faudes` package) writes every component and local specification and is the oracle
for IsModularDiagnosable; the abstraction is checked against the verdict on the full product.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fddcli.des.gen import read_gen
from fddcli.des.language import spec_problem
from fddcli.des.codiagnosability import codiagnosability
from fddcli.des.modular import (abstraction_alphabet, is_loop_preserving_observer, lift, modular_diagnosability,
                                parallel, project)
from fddcli.des.model import from_edges

SHARED = ("s", "t")


def component(rng, i, n, signature):
    """Component i over a_i, b_i, z_i (observable), u_i, f_i (unobservable) and the shared s, t (observable).

    Normal part 0..k-1, faulty part k..n-1 entered by f_i. Private events only go to higher states, so no
    cycle hides in a component and no abstraction has a self-loop on an event another component does not
    observe (where libFAUDES gives a confused plant's self-loop weight 0). With ``signature`` the fault's
    state offers only z_i, an event the normal part never shows.
    """
    k = max(1, min(n - 1, n // 2))
    edges = []
    for x in range(n):
        lo, hi = (0, k) if x < k else (k, n)
        for e in SHARED:
            if rng.random() < 0.6:
                edges.append((x, e, int(rng.integers(lo, hi))))
        for e in (f"a{i}", f"b{i}", f"u{i}"):
            if x + 1 < hi and rng.random() < 0.4:
                edges.append((x, f"z{i}" if signature and x >= k and e != f"u{i}" else e,
                              int(rng.integers(x + 1, hi))))
    if signature:
        edges = [x for x in edges if x[0] != k] + [(k, f"z{i}", int(rng.integers(k + 1, n)) if k + 1 < n else k)]
        edges.append((int(rng.integers(0, k)), f"f{i}", k))
    else:
        edges.append((int(rng.integers(0, k)), f"f{i}", int(rng.integers(k, n))))
    seen, out = set(), []
    for x, e, y in edges:
        if (x, e) not in seen:
            seen.add((x, e))
            out.append((x, e, y))
    return out, (f"a{i}", f"b{i}", f"z{i}", f"u{i}", f"f{i}") + SHARED


def _faudes(kind, n, events, edges, unobservable):
    import faudes

    g = faudes.System() if kind == "system" else faudes.Generator()
    for e in events:
        g.InsEvent(e)
        if kind == "system" and e in unobservable:
            g.ClrObservable(e)
    for s in range(n):
        g.InsState(f"s{s}")
    for x, e, y in edges:
        g.SetTransition(f"s{x}", e, f"s{y}")
    g.SetInitState("s0")
    return g


def draw(seed, tmp_path):
    """Two or three components (every third draw three), each with its fault-free part as K_i, as libFAUDES
    writes them and fdd reads them back; families: a free faulty part, or a signature event after the fault."""
    import faudes

    rng = np.random.default_rng(seed)
    gv, kv, comps, specs = faudes.SystemVector(), faudes.GeneratorVector(), [], []
    for i in range(3 if seed % 3 == 0 else 2):
        n = int(rng.integers(3, 6))
        edges, events = component(rng, i, n, seed % 2 == 0)
        g = _faudes("system", n, events, edges, {f"u{i}", f"f{i}"})
        k = _faudes("generator", n, events, [x for x in edges if x[1] != f"f{i}"], ())
        for obj, name, vec, out in ((g, "g", gv, comps), (k, "k", kv, specs)):
            path = tmp_path / f"{name}{seed}_{i}.gen"
            obj.Write(str(path))
            vec.Append(obj)
            out.append(read_gen(str(path)))
    return gv, kv, comps, specs


def monolithic(comps, specs):
    """Each component's verdict on the full product G_1 || ... || G_n (its observable events only)."""
    out = []
    for c, k in zip(comps, specs):
        obs = {e for e, o in zip(c.events, c.observable) if o}
        g = parallel(comps, obs, "G")
        v = codiagnosability(g, {"i": tuple(e for e in g.events if e in obs)}, [spec_problem(g, lift(k, g.events))],
                             delay=False)
        out.append(v.diagnosable)
    return out


#: libFAUDES' IsModularDiagnosable on the files of each draw ("g1,g2;k1,k2" per argument), one verdict a line;
#: run in batches in fresh processes, since each call in one process is slower than the last (libFAUDES 2.34)
ORACLE = """
import sys, faudes
for arg in sys.argv[1:]:
    gs, ks = (part.split(",") for part in arg.split(";"))
    gv, kv = faudes.SystemVector(), faudes.GeneratorVector()
    for g in gs:
        gv.Append(faudes.System(g))
    for k in ks:
        kv.Append(faudes.Generator(k))
    print(int(bool(faudes.IsModularDiagnosable(gv, kv))))
"""


def libfaudes_verdicts(tmp_path, seeds, batch=50):
    import subprocess
    import sys

    args = [";".join(",".join(str(tmp_path / f"{kind}{seed}_{i}.gen") for i in range(3 if seed % 3 == 0 else 2))
                     for kind in "gk") for seed in seeds]
    out = []
    for at in range(0, len(args), batch):
        proc = subprocess.run([sys.executable, "-c", ORACLE, *args[at:at + batch]], capture_output=True, text=True,
                              check=True)
        out += [line == "1" for line in proc.stdout.split()]
    return out


def test_verdicts_equal_libfaudes_ismodulardiagnosable_on_files_it_writes(tmp_path):
    pytest.importorskip("faudes")
    draws = [draw(seed, tmp_path)[2:] for seed in range(300)]
    verdicts = {True: 0, False: 0}
    three = 0
    for seed, ((comps, specs), expected) in enumerate(zip(draws, libfaudes_verdicts(tmp_path, range(300)))):
        v = modular_diagnosability(comps, specs)
        assert v.diagnosable is expected, (seed, v.components)
        verdicts[expected] += 1
        three += len(comps) == 3
        if seed % 10 == 0:      # the abstraction keeps the verdict of the full product
            assert [r.verdict == "diagnosable" for r in v.components] == monolithic(comps, specs), seed
    assert verdicts[True] >= 50 and verdicts[False] >= 50 and three >= 50, (verdicts, three)


def _comp(name, events, edges, unobservable=(), initial="0"):
    places = sorted({a for a, _, _ in edges} | {b for _, _, b in edges} | {initial})
    return from_edges(places, events, edges, [initial], [e not in unobservable for e in events],
                      ["F" if e in ("f", "g") else None for e in events], name=name)


def test_a_hidden_self_loop_of_another_component_breaks_modular_diagnosability_unlike_libfaudes():
    # B can run b forever (a self-loop A never sees) while A, after its fault, waits to show z: A's diagnoser is
    # not certain within a bounded number of events of the plant. libFAUDES' loop test looks at SCCs of two or
    # more states only, so B's abstraction drops b, and it says modular diagnosable.
    faudes = pytest.importorskip("faudes")
    a = _comp("A", ("f", "a", "s", "z"), [("0", "a", "0"), ("0", "s", "0"), ("0", "f", "1"), ("1", "z", "1")],
              ("f",))
    b = _comp("B", ("b", "s"), [("0", "s", "0"), ("0", "b", "0")])
    ka = _comp("KA", ("f", "a", "s", "z"), [("0", "a", "0"), ("0", "s", "0")])
    kb = _comp("KB", ("b", "s"), [("0", "s", "0"), ("0", "b", "0")])
    v = modular_diagnosability([a, b], [ka, kb])
    assert v.verdict == "not-modular-diagnosable"
    assert v.components[1].abstraction == ["b", "s"] and v.components[1].verdict == "diagnosable"
    w = v.components[0].witness.to_dict()
    assert w["faulty"] == {"prefix": ["f"], "cycle": ["b"]} and w["observation"] == {"prefix": [], "cycle": []}
    gv, kv = faudes.SystemVector(), faudes.GeneratorVector()
    for g, unobs in ((a, {"f"}), (b, set())):
        src, ev, dst = g.edges()
        gv.Append(_faudes("system", g.n_places, g.events, [(int(x), g.events[e], int(y))
                                                            for x, e, y in zip(src, ev, dst)], unobs))
    for k in (ka, kb):
        src, ev, dst = k.edges()
        kv.Append(_faudes("generator", k.n_places, k.events, [(int(x), k.events[e], int(y))
                                                               for x, e, y in zip(src, ev, dst)], ()))
    assert bool(faudes.IsModularDiagnosable(gv, kv)) is True


def test_abstraction_is_a_loop_preserving_observer_and_adds_what_the_observer_needs():
    # after s the component may be where t follows at once or only after its private a: projected onto {s, t}
    # the estimate {1, 2} allows t, but from 1 t needs a first (observer holds); with a hidden a-b cycle the
    # projection must keep a or b
    g = _comp("G", ("s", "t", "a", "b"), [("0", "s", "1"), ("0", "s", "2"), ("1", "a", "2"), ("2", "t", "0")])
    assert is_loop_preserving_observer(g, {"s", "t"})
    assert abstraction_alphabet(g, {"s", "t"}) == ("s", "t")
    h = _comp("H", ("s", "t", "a", "b"), [("0", "s", "1"), ("0", "s", "3"), ("1", "a", "2"), ("2", "b", "1"),
                                          ("1", "t", "0"), ("3", "b", "3")])
    assert not is_loop_preserving_observer(h, {"s", "t"})
    keep = abstraction_alphabet(h, {"s", "t"})
    assert is_loop_preserving_observer(h, set(keep)) and set(keep) > {"s", "t"}
    p = project(g, ("s", "t"))
    assert p.n_places == 2 and sorted(p.events[e] for e in p.edges()[1]) == ["s", "t"]


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 10_000))
def test_modular_diagnosable_implies_the_product_is_codiagnosable_and_diagnosable(seed):
    import pathlib
    import tempfile

    pytest.importorskip("faudes")
    with tempfile.TemporaryDirectory() as tmp:
        _, _, comps, specs = draw(seed, pathlib.Path(tmp))
    v = modular_diagnosability(comps, specs)
    assert [r.verdict == "diagnosable" for r in v.components] == monolithic(comps, specs)
    if v.diagnosable:
        # a violation of K = the intersection of the lifted K_i is some K_i's: its component is certain
        g = parallel(comps, {e for c in comps for e, o in zip(c.events, c.observable) if o}, "G")
        sites = {c.name: tuple(e for e, o in zip(c.events, c.observable) if o) for c in comps}
        k = parallel([lift(ki, ci.events) for ki, ci in zip(specs, comps)], set(), "K")
        assert codiagnosability(g, sites, [spec_problem(g, k)], delay=False).diagnosable is True
        allobs = tuple(dict.fromkeys(e for s in sites.values() for e in s))
        assert codiagnosability(g, {"all": allobs}, [spec_problem(g, k)], delay=False).diagnosable is True


def test_components_and_specifications_are_checked():
    a = _comp("A", ("f", "a", "s"), [("0", "a", "0"), ("0", "f", "1")], ("f",))
    b = _comp("B", ("b", "s"), [("0", "b", "0")])
    with pytest.raises(Exception, match="at least two components"):
        modular_diagnosability([a])
    with pytest.raises(Exception, match="component .B. marks no fault event"):
        modular_diagnosability([a, b])
    with pytest.raises(Exception, match="one local specification per component"):
        modular_diagnosability([a, b], [a])
    with pytest.raises(Exception, match="which the component does not declare"):
        modular_diagnosability([a, b], [a, a])


BELT, SORTER, QUIET = (f"specs/examples/modular_{n}.yaml" for n in ("belt", "sorter", "sorter_quiet"))


def _json(capsys, argv, code=0):
    import json

    from fddcli.cli.app import main

    assert main(argv) == code, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def test_cli_modular_document_validates_and_names_the_failing_component(capsys):
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    doc = _json(capsys, ["diagnosability", "--component", BELT, "--component", SORTER, "--json"])
    assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
    assert doc["verdict"] == "modular-diagnosable" and doc["diagnosable"] is True
    assert [(c["name"], c["verdict"], c["abstraction"]) for c in doc["components"]] == [
        ("modular_belt", "diagnosable", ["pass", "jam"]), ("modular_sorter", "diagnosable", ["pass"])]
    doc = _json(capsys, ["diagnosability", "--component", BELT, "--component", QUIET, "--json"])
    assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
    assert doc["verdict"] == "not-modular-diagnosable"
    w = doc["components"][1]["witness"]
    assert w["faulty"]["prefix"][:2] == ["pass", "misroute"] and "misroute" not in w["normal"]["prefix"]
    assert w["observation"] == {"prefix": ["pass", "sort"], "cycle": []}


def test_cli_local_specifications_and_bad_command_lines(capsys, tmp_path):
    from fddcli.cli.app import main

    # K_belt forbids a second start: the belt's diagnoser sees it, so that component stays diagnosable
    k = tmp_path / "k_belt.yaml"
    k.write_text("fdd: 1\nkind: des\nname: once\nplaces: [a, b]\nevents: [start]\ninitial: a\n"
                 "transitions:\n  - {from: a, to: b, event: start}\n")
    ks = tmp_path / "k_sorter.yaml"
    ks.write_text("fdd: 1\nkind: des\nname: any\nplaces: [a]\nevents: [pass]\ninitial: a\n"
                  "transitions:\n  - {from: a, to: a, event: pass}\n")
    doc = _json(capsys, ["diagnosability", "--component", BELT, "--component", SORTER, "--spec-component", str(k),
                         "--spec-component", str(ks), "--json"])
    assert [c["verdict"] for c in doc["components"]] == ["diagnosable", "diagnosable"]
    assert main(["diagnosability", "--component", BELT]) == 2
    assert "at least two components" in capsys.readouterr().err
    assert main(["diagnosability", "--component", BELT, "--component", SORTER, "--spec-component", str(k)]) == 2
    assert "one local specification per component" in capsys.readouterr().err
    assert main(["diagnosability", BELT, "--component", SORTER, "--component", SORTER]) == 2
    assert main(["diagnosability"]) == 2
    assert main(["diagnosability", BELT, "--spec-component", str(k)]) == 2


def test_component_diagnosers_agree_with_libfaudes_modular_diagnoser(tmp_path):
    # walked in step from their initial states over the component's observable events: the same events
    # are possible and the diagnoser is as sure (normal, uncertain, failed) after each (libFAUDES' plant
    # states differ from fdd's where the two abstractions do, so estimates are compared by their labels)
    faudes = pytest.importorskip("faudes")
    from fddcli.des.modular import component_diagnosers
    from test_des_codiag import _faudes_diagnoser

    compared = stand_in = 0
    for seed in range(25):
        gv, kv, comps, specs = draw(900 + seed, tmp_path)
        dv = faudes.GeneratorVector()
        faudes.ModularDiagnoser(gv, kv, dv)
        verdicts = modular_diagnosability(comps, specs).components
        for i, (v, mine) in enumerate(component_diagnosers(comps, specs)):
            if verdicts[i].verdict != "diagnosable":
                continue          # libFAUDES builds a diagnoser only for a diagnosable component
            est, trans, init = _faudes_diagnoser(dv.At(i), _PlaceNames())
            if not any(lab for st in mine.states for _, _, lab in st):
                # no failure the component can see: libFAUDES writes a one-state normal stand-in
                assert len(est) == 1 and {lab for _, lab in est[init]} == {False}
                stand_in += 1
                continue
            mt = {(f, v.plant.events[e]): t for f, e, t in mine.transitions}
            pairs, queue = {0: init}, [0]
            while queue:
                k = queue.pop()
                assert {bool(lab) for _, _, lab in mine.states[k]} == {lab for _, lab in est[pairs[k]]}, seed
                assert sorted(e for (f, e) in mt if f == k) == sorted(e for (f, e) in trans if f == pairs[k])
                for (f, e), t in mt.items():
                    if f == k and t not in pairs:
                        pairs[t] = trans[(pairs[k], e)]
                        queue.append(t)
            compared += 1
    assert compared >= 25, (compared, stand_in)


class _PlaceNames:
    """Stands in for the plant in _faudes_diagnoser: libFAUDES' verification plant is not at hand."""

    def StateName(self, index):
        return str(index)


def test_a_verification_plant_beyond_the_bound_is_refused(monkeypatch):
    import fddcli.des.modular as modular
    from fddcli.errors import DataError

    monkeypatch.setattr(modular, "MAX_PRODUCT_STATES", 3)
    a = _comp("A", ("f", "a", "s"), [("0", "a", "1"), ("1", "a", "2"), ("2", "s", "0"), ("0", "f", "3"),
                                    ("3", "s", "3")], ("f",))
    b = _comp("B", ("b", "s", "g"), [("0", "b", "1"), ("1", "s", "0"), ("0", "g", "2"), ("2", "s", "2")], ("g",))
    with pytest.raises(DataError, match="more than 3 states"):
        modular.modular_diagnosability([a, b])
