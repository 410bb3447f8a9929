"""libFAUDES .gen files: libFAUDES 2.34 (the `faudes` package) writes them and is the oracle.

fdd must read every file libFAUDES writes (token form by name and by index, name#index, Consecutive
ranges, XML), give libFAUDES' IsEventDiagnosable verdict on it, and write files libFAUDES reads back
with the same states, events and transitions; everything else is an error with its position.
"""
import json
import re

import faudes
import numpy as np
import pytest

from des_factory import EVENTS, faudes_diagnosable, faudes_system, random_live
from fddcli.cli.app import main
from fddcli.des.gen import read_gen



def _write(g, path, style: int) -> None:
    """Four ways libFAUDES writes a generator: by name, anonymous (indices), with gaps, XML."""
    if style == 1:       # anonymous states: indices, <Consecutive> ranges
        h = faudes.System()
        for e in EVENTS:
            h.InsEvent(e)
            if not g.Observable(e):
                h.ClrObservable(e)
        ids = {}
        for x in sorted(_states(g)):
            ids[x] = h.InsState()
        for x1, ev, x2 in _transitions(g):
            h.SetTransition(ids[x1], h.EventIndex(ev), ids[x2])
        h.SetInitState(ids[g.StateName(next(iter(_init(g))))])
        g = h
    elif style == 2:     # a state deleted: the indices have a gap, so libFAUDES writes name#index
        g = faudes.System(g)
        extra = g.InsState("spare")
        g.InsState("spare2")
        g.DelState(extra)
    if style == 3:
        g.XWrite(str(path))
    else:
        g.Write(str(path))


def _states(g):
    return [g.StateName(x) for x in g.States()]


def _init(g):
    return [x for x in g.InitStates()]


def _transitions(g):
    it, out = g.TransRelBegin(), []
    while it != g.TransRelEnd():
        out.append((g.StateName(it.X1()), g.EventName(it.Ev()), g.StateName(it.X2())))
        it.Inc()
    return out


def _cases():
    """Sizes below and above 100 states (libFAUDES' writer switches to indices at 100 states); its
    IsEventDiagnosable takes ~0.5 s at 110 states and ~30 s at 200, so the large ones stay near 100."""
    small = [(int(n), seed, sig) for seed, n in enumerate(np.random.default_rng(18).integers(4, 48, 120))
             for sig in (False, True)]
    large = [(100 + 3 * k, 1000 + k, k % 2 == 1) for k in range(6)]
    return small + large


def test_fdd_gives_libfaudes_verdict_on_files_libfaudes_writes(tmp_path, capsys):
    verdicts = {True: 0, False: 0}
    large = 0
    for k, (n, seed, signature) in enumerate(_cases()):
        edges = random_live(n, seed, signature)
        g = faudes_system(edges)
        path = tmp_path / f"p{k}.gen"
        _write(g, path, k % 4)
        expected = faudes_diagnosable(g)
        assert main(["diagnosability", str(path), "--faults", "f", "--json"]) == 0, capsys.readouterr().err
        doc = json.loads(capsys.readouterr().out)
        assert doc["diagnosable"] is expected, (n, seed, signature, k % 4, doc)
        if not expected:   # the witness: a faulty and a normal trace of equal observation
            w = doc["witness"]
            assert "f" in w["faulty"]["prefix"] and "f" not in w["normal"]["prefix"] + w["normal"]["cycle"]
            assert w["observation"]["cycle"] and w["faulty"]["cycle"]
        verdicts[expected] += 1
        large += n >= 100
    # both verdicts occur, and above 100 states libFAUDES writes the transitions by index
    assert verdicts[True] > 50 and verdicts[False] > 50 and large == 6
    first_large = len(_cases()) - 6
    assert first_large % 4 == 0 and re.search(r"<TransRel>\s*\n\d+ ", (tmp_path / f"p{first_large}.gen").read_text())


@pytest.mark.parametrize("style", [0, 1, 2, 3])
def test_files_fdd_writes_read_back_by_libfaudes(tmp_path, style, capsys):
    edges = random_live(120, 7, False)
    g = faudes_system(edges)
    src = tmp_path / "src.gen"
    _write(g, src, style)
    mine = read_gen(str(src))
    out = tmp_path / "out.gen"
    assert main(["des", "convert", str(src), "-o", str(out)]) == 0, capsys.readouterr().err
    back = faudes.System(str(out))
    # the same states, events (observability included) and transitions, by name
    assert sorted(_states(back)) == sorted(mine.places) and back.Size() == mine.n_places
    assert {back.EventName(e): back.Observable(back.EventName(e)) for e in back.Alphabet()} == \
        dict(zip(mine.events, mine.observable.tolist()))
    s, e, d = mine.edges()
    ours = {(mine.places[a], mine.events[b], mine.places[c]) for a, b, c in zip(s, e, d)}
    assert set(_transitions(back)) == ours and len(ours) == len(edges)
    assert [back.StateName(x) for x in _init(back)] == [mine.places[k] for k in np.flatnonzero(mine.initial)]
    # and they are libFAUDES' own: its names (or its indices, for anonymous states) and transitions
    orig = faudes.System(str(src))
    label = {x: orig.StateName(x) or str(x) for x in orig.States()}
    it, theirs = orig.TransRelBegin(), set()
    while it != orig.TransRelEnd():
        theirs.add((label[it.X1()], orig.EventName(it.Ev()), label[it.X2()]))
        it.Inc()
    assert theirs == ours


def test_event_flags_and_names_as_libfaudes_writes_them(tmp_path):
    g = faudes.System()
    for e in ("a", "u", "f", "z"):
        g.InsEvent(e)
    g.SetControllable("a")
    g.ClrObservable("u")
    g.ClrObservable("f")
    g.SetForcible("z")
    for s in ("x", "y"):
        g.InsState(s)
    g.SetTransition("x", "a", "y")
    g.SetTransition("y", "u", "x")
    g.SetTransition("x", "f", "x")
    g.SetTransition("y", "z", "y")
    g.SetInitState("x")
    g.SetMarkedState("y")
    g.Name("plant")
    p = tmp_path / "g.gen"
    g.Write(str(p))
    assert p.read_text().startswith('<Generator name="plant" ftype="System">')
    a = read_gen(str(p))
    assert a.name == "plant" and dict(zip(a.events, a.observable.tolist())) == \
        {"a": True, "u": False, "f": False, "z": True}
    assert a.gen_flags == {"a": "C", "z": "F"} and a.marked == ("y",)
    out = tmp_path / "o.gen"
    assert main(["des", "convert", str(p), "-o", str(out)]) == 0
    back = faudes.System(str(out))
    assert back.Controllable("a") and back.Forcible("z") and not back.Observable("u") and back.Observable("a")


GOOD = """<Generator name="g">
% a comment
<Alphabet> a f +o+ </Alphabet>
<States> s1 s2 </States>
<TransRel>
s1 a s2
s2 a s2
s1 f s2
</TransRel>
<InitStates> s1 </InitStates>
</Generator>
"""


def test_the_libfaudes_token_forms_read():
    from fddcli.des.gen import tokenize

    text = """<Generator ftype="System"> "my sys"   % comment with "quotes" and <no tag>
<Alphabet> 'a' "b" +C+ 0x00 </Alphabet>"""
    toks = [(t.kind, t.value, t.line, t.col) for t in tokenize(text, "x")]
    assert toks == [("begin", "Generator", 1, 1), ("str", "my sys", 1, 28), ("begin", "Alphabet", 2, 1),
                    ("str", "a", 2, 12), ("str", "b", 2, 16), ("opt", "C", 2, 20), ("word", "0x00", 2, 24),
                    ("end", "Alphabet", 2, 29)]


def test_states_by_index_name_suffix_and_ranges(tmp_path):
    p = tmp_path / "g.gen"
    p.write_text("""<Generator> <Alphabet> a b +o+ </Alphabet>
<States> q#3 r#7 </States>
<TransRel> 3 a r  r b 3  q a 7 </TransRel> <InitStates> q </InitStates> <MarkedStates> 7 </MarkedStates>
</Generator>""")
    a = read_gen(str(p))
    assert a.places == ("q", "r") and a.marked == ("r",)
    s, e, d = a.edges()
    assert {(a.places[x], a.events[y], a.places[z]) for x, y, z in zip(s, e, d)} == \
        {("q", "a", "r"), ("r", "b", "q")}
    p.write_text("""<Generator> <Alphabet> a </Alphabet>
<States> 2 <Consecutive> 5 7 </Consecutive> </States>
<TransRel> 2 a 5 5 a 6 6 a 7 7 a 2 </TransRel> <InitStates> <Consecutive> 5 6 </Consecutive> </InitStates>
</Generator>""")
    a = read_gen(str(p))
    assert a.places == ("2", "5", "6", "7") and a.initial.tolist() == [0, 1, 1, 0]
    # no <States>: the transitions declare the states (libFAUDES 2.24e and later do the same)
    p.write_text("<Generator> <Alphabet> a </Alphabet> <TransRel> x a y y a x </TransRel> "
                 "<InitStates> x </InitStates> </Generator>")
    assert read_gen(str(p)).places == ("x", "y")


BAD = [
    # (file text, line, col, message)
    (GOOD.replace("<TransRel>\ns1 a s2", "<TransRel>\ns1 a s9"), 6, 6,
     "state 's9' in <TransRel> is not declared in <States>"),
    (GOOD.replace("s2 a s2", "s2 b s2"), 7, 4, "event 'b' in <TransRel> is not declared in <Alphabet>"),
    (GOOD.replace("<States> s1 s2", "<States> 1 2").replace("s1 a s2\ns2 a s2\ns1 f s2", "1 a 2\n2 a 70\n1 f 2")
     .replace("<InitStates> s1", "<InitStates> 1"), 7, 5,
     "state index 70 in <TransRel> is not declared in <States> (2 states, indices 1 to 2)"),
    (GOOD.replace("<States> s1 s2", "<States> s1 12345678901234567890"), 4, 13,
     "state index '12345678901234567890' is out of range; expected 1 to 4294967295"),
    (GOOD.replace(" </Alphabet>", ""), 4, 1,
     "missing '</Alphabet>' before '<States>' (the <Alphabet> section opened at line 3)"),
    (GOOD.replace("</Generator>\n", ""), 11, 1,
     "missing '</Generator>': the file ends inside the <Generator> opened at line 1"),
    (GOOD.replace("</TransRel>", "</Trans>"), 9, 1,
     "found '</Trans>', but expected '</TransRel>' to close the <TransRel> section opened at line 5"),
    (GOOD.replace("s1 f s2\n", "s1 f\n"), 8, 1,
     "a transition needs 'from event to', but <TransRel> ends after 's1' 'f'"),
    (GOOD.replace("f +o+", "f +ox+"), 3, 16,
     "unknown event attribute '+ox+' of 'f': 'x' is not a libFAUDES flag; expected letters from C c "
     "(controllable), O o (observable), F f (forcible), A a (high/low level)"),
    (GOOD.replace("<States> s1 s2", "<States> s1#1 s2"), 4, 15,
     "<States> mixes 'name#index' (line 4) and plain names (line 4); libFAUDES requires one or the other"),
    (GOOD.replace("<States> s1 s2", "<States> s1 s1"), 4, 13, "state 's1' is declared twice (indices 1 and 2)"),
    (GOOD.replace("<InitStates> s1", "<InitStates>"), 1, 1,
     "no initial state: <InitStates> (or <Initial/> in the XML form) names none"),
    (GOOD.replace("<InitStates>", "<Init>").replace("</InitStates>", "</Init>"), 10, 1,
     "unknown section '<Init>' in <Generator>; expected <Alphabet>, <States>, <TransRel>, <InitStates> or "
     "<MarkedStates> (or the XML <StateSet>, <TransitionRelation>)"),
    (GOOD.replace("<Alphabet> a", '<Alphabet> "a'), 3, 12,
     "unterminated string: no closing \" for the string that starts here"),
    (GOOD.replace("<Alphabet> a", '<Alphabet> "a').replace("s1 a s2", 's1 "a s2"'), 3, 12,
     "unterminated string: no closing \" on the line of the string that starts here (a name holds no '<', "
     "'>' or line break)"),
    ('<Generator> <Alphabet> a </Alphabet> <StateSet> <State id="99999999999999999999" name="x"> <Initial/> '
     '</State> </StateSet> <TransitionRelation> </TransitionRelation> </Generator>', 1, 49,
     "state index '99999999999999999999' is out of range; expected 1 to 4294967295"),
    ('<Generator> <Alphabet> a </Alphabet> <StateSet> <State id="1" name="x"> <Initial/> </State> </StateSet> '
     '<TransitionRelation> <Transition x1="1" event="a" x2="2"/> </TransitionRelation> </Generator>', 1, 126,
     "state index 2 in <TransitionRelation> is not declared in <States> (1 states, indices 1 to 1)"),
]


@pytest.mark.parametrize("text,line,col,message", BAD)
def test_what_the_reader_does_not_understand_is_an_error_with_its_position(tmp_path, capsys, text, line, col,
                                                                           message):
    p = tmp_path / "bad.gen"
    p.write_text(text)
    assert main(["diagnosability", str(p), "--faults", "f"]) == 4
    cap = capsys.readouterr()
    assert cap.out == ""
    assert cap.err == f"{p}:{line}:{col}: error: {message}\n"


def test_a_good_file_reads(tmp_path, capsys):
    p = tmp_path / "good.gen"
    p.write_text(GOOD)
    assert main(["diagnosability", str(p), "--faults", "f"]) == 0
    assert capsys.readouterr().out == "not-diagnosable\n"
