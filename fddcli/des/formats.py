"""Automata in other tools' formats: Graphviz DOT, libFAUDES ``.gen``, UMDES ``.fsm``, fdd YAML.

libFAUDES token form::

    <Generator> "name" <Alphabet> "a" "f" +o+ </Alphabet> <States> 1 2 </States>
    <TransRel> 1 "a" 2 </TransRel> <InitStates> 1 </InitStates> <MarkedStates> </MarkedStates>
    </Generator>

(``+o+`` after an event marks it unobservable, ``+C+`` controllable); the XML
form (``<Generator><Alphabet><Event name=..>`` ...) is read as well.  UMDES
``.fsm``: the number of states, then one block per state ``name marked
n_transitions`` followed by ``event target c|uc o|uo`` lines; the first state
is the initial one.  Neither format marks fault events: use ``--faults``.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import DataError
from ..files import input_problem
from .model import Automaton, from_edges, structure_problem


def _quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _fmt(v: float) -> str:
    return f"{v:g}"


def to_dot(auto: Automaton) -> str:
    """Graphviz DOT text of an automaton; fuzzy degrees label the edges, unobservable events dashed."""
    lines = [f"digraph {_quote(auto.name)} {{", "  rankdir=LR;", "  node [shape=circle];",
             '  __start [shape=point, label=""];']
    for k, p in enumerate(auto.places):
        attrs = []
        if auto.fault_places[k]:
            attrs.append("style=filled, fillcolor=mistyrose")
        if p in auto.marked:
            attrs.append("shape=doublecircle")
        lines.append(f"  {_quote(p)}{' [' + ', '.join(attrs) + ']' if attrs else ''};")
    for k in np.flatnonzero(auto.initial > 0):
        lab = "" if auto.initial[k] == 1 else f' [label="{_fmt(auto.initial[k])}"]'
        lines.append(f"  __start -> {_quote(auto.places[k])}{lab};")
    src, ev, dst = auto.edges()
    for s, e, d in zip(src, ev, dst):
        deg = auto.structure[e, s, d]
        label = auto.events[e] + ("" if deg == 1 else f"/{_fmt(deg)}")
        style = [f"label={_quote(label)}"]
        if not auto.observable[e]:
            style.append("style=dashed")
        if auto.fault_class[e] is not None:
            style.append("color=red")
        lines.append(f"  {_quote(auto.places[s])} -> {_quote(auto.places[d])} [{', '.join(style)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def diagnoser_dot(diag) -> str:
    """Graphviz DOT text of a Sampath diagnoser (uncertain states in yellow, faulty in red)."""
    a = diag.automaton
    lines = [f"digraph {_quote(a.name + ' diagnoser')} {{", "  rankdir=LR;", "  node [shape=box];",
             '  __start [shape=point, label=""];', "  __start -> d0;"]
    for k in range(len(diag.states)):
        st = set(diag.status(k).values())
        color = "gold" if "uncertain" in st else ("salmon" if "faulty" in st else "white")
        lines.append(f"  d{k} [label={_quote(diag.state_label(k))}, style=filled, fillcolor={color}];")
    for f, e, t in diag.transitions:
        lines.append(f"  d{f} -> d{t} [label={_quote(a.events[e])}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


_TOKEN = re.compile(r'\s*(?:"((?:[^"\\]|\\.)*)"|(<[^>]*>)|(\+[A-Za-z]*\+)|([^\s"<]+))', re.S)


def _tokens(text: str, name: str):
    text = re.sub(r"%[^\n]*", "", text)  # libFAUDES comments run from '%' to the end of the line
    pos, out = 0, []
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip():
                raise DataError(f"cannot read token at '{' '.join(text[pos:pos + 20].split())}'", name,
                                text.count("\n", 0, pos) + 1)
            break
        pos = m.end()
        if m.group(1) is not None:
            out.append(("str", m.group(1).replace('\\"', '"')))
        elif m.group(2):
            out.append(("tag", m.group(2)))
        elif m.group(3):
            out.append(("opt", m.group(3)))
        elif m.group(4):
            out.append(("word", m.group(4)))
    return out


def read_gen(path: str) -> Automaton:
    """Read a libFAUDES generator file (token or XML form)."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("no such file", name) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the file: {exc}", name) from None
    if re.search(r"<Generator[^>]*\s\w+=", text) or "<StateSet" in text or "<TransitionRelation" in text:
        return _read_gen_xml(text, name)
    toks = _tokens(text, name)
    sections: dict[str, list] = {}
    gen_name = Path(path).stem
    cur = None
    for kind, val in toks:
        if kind == "tag":
            tag = val.strip("<>/ ").split()[0]
            if val.startswith("</"):
                cur = None
            elif tag == "Generator":
                cur = "Generator"
            else:
                cur = tag
                sections[cur] = []
        elif cur == "Generator" and kind == "str":
            gen_name = val
        elif cur is not None and cur != "Generator":
            sections[cur].append((kind, val))
    if "TransRel" not in sections:
        raise DataError("no <TransRel> section; expected a libFAUDES generator", name)
    events, unobs = [], set()
    for kind, val in sections.get("Alphabet", []):
        if kind == "opt":
            if events and "o" in val.strip("+"):
                unobs.add(events[-1])
        else:
            events.append(val)
    states = []
    for kind, val in sections.get("States", []):
        if kind in ("str", "word") and not val.startswith("+"):
            states.append(val)
    tr = [v for k, v in sections["TransRel"] if k != "opt"]
    if len(tr) % 3:
        raise DataError(f"<TransRel> needs triples 'from event to', but found {len(tr)} tokens", name)
    edges = [(tr[i], tr[i + 1], tr[i + 2]) for i in range(0, len(tr), 3)]
    for a, e, b in edges:
        for s in (a, b):
            if s not in states:
                states.append(s)
        if e not in events:
            events.append(e)
    init = [v for k, v in sections.get("InitStates", []) if k != "opt"]
    marked = [v for k, v in sections.get("MarkedStates", []) if k != "opt"]
    if not init:
        raise DataError("no initial state in <InitStates>", name)
    return from_edges(states, events, edges, init, [e not in unobs for e in events], name=gen_name,
                      marked=marked)


def _read_gen_xml(text: str, name: str) -> Automaton:
    import xml.etree.ElementTree as ET

    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise DataError("XML with a DOCTYPE or entities is not read", name)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise DataError(f"invalid XML: {exc}", name) from None
    events, unobs = [], set()
    for ev in root.iter("Event"):
        if ev.get("name") is None:
            continue
        events.append(ev.get("name"))
        if ev.find("Unobservable") is not None or ev.get("observable") == "false":
            unobs.add(ev.get("name"))
    ids, states, init, marked = {}, [], [], []
    for st in root.iter("State"):
        sid = st.get("id") or st.get("name")
        nm = st.get("name") or sid
        ids[sid] = nm
        states.append(nm)
        if st.find("Initial") is not None:
            init.append(nm)
        if st.find("Marked") is not None:
            marked.append(nm)
    edges = []
    for t in root.iter("Transition"):
        a, e, b = t.get("x1"), t.get("event"), t.get("x2")
        if None in (a, e, b):
            raise DataError("a <Transition> needs x1, event and x2 attributes", name)
        edges.append((ids.get(a, a), e, ids.get(b, b)))
        for s in (ids.get(a, a), ids.get(b, b)):
            if s not in states:
                states.append(s)
        if e not in events:
            events.append(e)
    if not init:
        raise DataError("no initial state (<Initial/>)", name)
    return from_edges(states, events, edges, init, [e not in unobs for e in events],
                      name=root.get("name", Path(name).stem), marked=marked)


def _crisp_check(auto: Automaton, what: str) -> None:
    vals = np.unique(auto.structure)
    if not set(vals.tolist()) <= {0.0, 1.0}:
        raise DataError(f"{what} holds crisp automata only, but the model has fuzzy transition degrees",
                        auto.name)


def to_gen(auto: Automaton) -> str:
    """libFAUDES token-form text of a crisp automaton (``+o+`` marks unobservable events)."""
    _crisp_check(auto, "a libFAUDES .gen file")
    out = ["<Generator>", _quote(auto.name), "", "<Alphabet>"]
    out.append(" ".join(_quote(e) + ("" if auto.observable[k] else " +o+") for k, e in enumerate(auto.events)))
    out += ["</Alphabet>", "", "<States>", " ".join(_quote(p) for p in auto.places), "</States>", "",
            "<TransRel>"]
    src, ev, dst = auto.edges()
    for s, e, d in zip(src, ev, dst):
        out.append(f"{_quote(auto.places[s])} {_quote(auto.events[e])} {_quote(auto.places[d])}")
    out += ["</TransRel>", "", "<InitStates>",
            " ".join(_quote(auto.places[k]) for k in np.flatnonzero(auto.initial > 0)), "</InitStates>", "",
            "<MarkedStates>", " ".join(_quote(p) for p in auto.marked), "</MarkedStates>", "", "</Generator>"]
    return "\n".join(out) + "\n"


def read_fsm(path: str) -> Automaton:
    """Read a UMDES ``.fsm`` file."""
    name = str(path)
    if (why := input_problem(path)) is not None:
        raise DataError(f"cannot read the file: {why}", name)
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise DataError("no such file", name) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the file: {exc}", name) from None
    rows = [(k + 1, ln.split()) for k, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not rows:
        raise DataError("the file is empty; expected the number of states", name)
    line, first = rows[0]
    try:
        count = int(first[0])
    except ValueError:
        raise DataError(f"expected the number of states, but found '{first[0]}'", name, line) from None
    if count < 1:
        raise DataError(f"expected a positive number of states, but found '{first[0]}'", name, line)
    if (why := structure_problem(count, 1)) is not None:  # refused before reading the blocks
        raise DataError(why, name, line)
    states, events, edges, marked, obs = [], [], [], [], {}
    declared: dict[str, int] = {}
    i = 1
    for _ in range(count):
        if i >= len(rows):
            raise DataError(f"expected {count} state blocks, but the file ends after {len(states)}", name)
        line, head = rows[i]
        if len(head) < 3:
            raise DataError("a state line needs 'name marked n_transitions'", name, line)
        try:
            nt = int(head[2])
        except ValueError:
            raise DataError(f"expected a transition count, but found '{head[2]}'", name, line) from None
        if nt < 0:
            raise DataError(f"expected a transition count of 0 or more, but found '{head[2]}'", name, line)
        if head[1] not in ("0", "1"):
            raise DataError(f"expected the marked flag 0 or 1, but found '{head[1]}'", name, line)
        if head[0] in declared:
            raise DataError(f"state '{head[0]}' is declared twice (first at line {declared[head[0]]})", name, line)
        declared[head[0]] = line
        states.append(head[0])
        if head[1] == "1":
            marked.append(head[0])
        i += 1
        for _ in range(nt):
            if i >= len(rows):
                raise DataError(f"state '{head[0]}' announces {nt} transitions, but the file ends", name)
            line, tr = rows[i]
            if len(tr) < 2:
                raise DataError("a transition line needs 'event target [c|uc] [o|uo]'", name, line)
            e, tgt = tr[0], tr[1]
            for flag, allowed, what in zip(tr[2:4], (("c", "uc"), ("o", "uo")), ("controllable", "observable")):
                if flag not in allowed:
                    raise DataError(f"expected '{allowed[0]}' or '{allowed[1]}' ({what} or not), but found "
                                    f"'{flag}'", name, line)
            if e not in events:
                events.append(e)
            flag = tr[3] if len(tr) > 3 else "o"
            obs[e] = obs.get(e, True) and flag != "uo"
            edges.append((head[0], e, tgt))
            i += 1
    for a, _, b in edges:
        if b not in declared:
            raise DataError(f"transition to undeclared state '{b}' (from '{a}')", name)
    return from_edges(states, events, edges, [states[0]], [obs[e] for e in events], name=Path(name).stem,
                      marked=marked)


def to_fsm(auto: Automaton) -> str:
    """UMDES ``.fsm`` text of a crisp automaton (the first initial state is listed first)."""
    _crisp_check(auto, "a UMDES .fsm file")
    init = list(np.flatnonzero(auto.initial > 0))
    order = init[:1] + [k for k in range(auto.n_places) if k not in init[:1]]
    src, ev, dst = auto.edges()
    out = [str(auto.n_places), ""]
    for k in order:
        mine = [(e, d) for s, e, d in zip(src, ev, dst) if s == k]
        out.append(f"{auto.places[k]}\t{1 if auto.places[k] in auto.marked else 0}\t{len(mine)}")
        for e, d in mine:
            out.append(f"{auto.events[e]}\t{auto.places[d]}\tc\t{'o' if auto.observable[e] else 'uo'}")
        out.append("")
    return "\n".join(out)


def to_yaml(auto: Automaton) -> str:
    """An fdd ``des``/``fdes`` spec (edge-list form) of an automaton."""
    kind = "des" if set(np.unique(auto.structure).tolist()) <= {0.0, 1.0} and \
        set(np.unique(auto.initial).tolist()) <= {0.0, 1.0} else "fdes"

    def q(s: str) -> str:
        return '"' + s.replace('"', '\\"') + '"'

    out = ["fdd: 1", f"kind: {kind}", f"name: {q(auto.name)}", f"composition: {auto.composition}", "places:"]
    for k, p in enumerate(auto.places):
        out.append(f"  - {{name: {q(p)}, fault: true}}" if auto.fault_places[k] else f"  - {q(p)}")
    out.append("events:")
    for k, e in enumerate(auto.events):
        attrs = [f"name: {q(e)}"]
        if not auto.observable[k]:
            attrs.append("observable: false")
        if auto.fault_class[k] is not None:
            attrs.append("fault: true" if auto.fault_class[k] == e else f"fault: {q(auto.fault_class[k])}")
        out.append(f"  - {{{', '.join(attrs)}}}")
    out.append("initial:")
    for k in np.flatnonzero(auto.initial > 0):
        out.append(f"  {q(auto.places[k])}: {_fmt(auto.initial[k])}")
    out.append("transitions:")
    src, ev, dst = auto.edges()
    for s, e, d in zip(src, ev, dst):
        deg = auto.structure[e, s, d]
        extra = "" if deg == 1 else f", degree: {_fmt(deg)}"
        out.append(f"  - {{from: {q(auto.places[s])}, to: {q(auto.places[d])}, event: {q(auto.events[e])}{extra}}}")
    return "\n".join(out) + "\n"
