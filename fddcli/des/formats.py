"""Automata in other tools' formats: Graphviz DOT, libFAUDES ``.gen``, UMDES ``.fsm``, fdd YAML.

libFAUDES ``.gen`` (token and XML form) is read and written by :mod:`.gen`
(re-exported here).  UMDES ``.fsm``: the number of states, then one block per state ``name marked
n_transitions`` followed by ``event target c|uc o|uo`` lines; the first state
is the initial one.  Neither format marks fault events: use ``--faults``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import DataError, no_such_file
from .automaton import Automaton, from_edges
from .gen import read_gen, to_gen  # noqa: F401  (re-exported: formats is the one place to find a format)
from ..files import input_problem


def _quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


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
        lab = "" if auto.initial[k] == 1 else f' [label="{auto.initial[k]:g}"]'
        lines.append(f"  __start -> {_quote(auto.places[k])}{lab};")
    src, ev, dst = auto.edges()
    for s, e, d in zip(src, ev, dst):
        deg = auto.degree(e, s, d)
        label = auto.events[e] + ("" if deg == 1 else f"/{deg:g}")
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


def _row(rows, i: int, fields: int, ends: str, needs: str, name: str):
    """Row ``i`` of a UMDES file, with at least ``fields`` words: ``(line, words)``; a DataError saying
    ``ends`` past the last row, ``needs`` for a shorter one."""
    if i >= len(rows):
        raise DataError(ends, name, rows[-1][0])
    line, words = rows[i]
    if len(words) < fields:
        raise DataError(needs, name, line)
    return line, words


def read_fsm(path: str) -> Automaton:
    """Read a UMDES ``.fsm`` file."""
    name = str(path)
    if (why := input_problem(path)) is not None:
        raise DataError(f"cannot read the file: {why}", name)
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise no_such_file(name) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the file: {exc}", name) from None
    rows = [(k + 1, ln.split()) for k, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not rows:
        raise DataError("the file is empty; expected the number of states", name, 1)
    line, first = rows[0]
    try:
        count = int(first[0])
    except ValueError:
        raise DataError(f"expected the number of states, but found '{first[0]}'", name, line) from None
    if count < 1:
        raise DataError(f"expected a positive number of states, but found '{first[0]}'", name, line)
    states, events, edges, marked, obs = [], [], [], [], {}
    declared: dict[str, int] = {}
    edge_lines: list[int] = []
    i = 1
    for _ in range(count):
        line, head = _row(rows, i, 3, f"expected {count} state blocks, but the file ends after {len(states)}",
                          "a state line needs 'name marked n_transitions'", name)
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
            line, tr = _row(rows, i, 2, f"state '{head[0]}' announces {nt} transitions, but the file ends",
                            "a transition line needs 'event target [c|uc] [o|uo]'", name)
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
            edge_lines.append(line)
            i += 1
    for (a, _, b), line in zip(edges, edge_lines):
        if b not in declared:
            raise DataError(f"transition to undeclared state '{b}' (from '{a}')", name, line)
    return from_edges(states, events, edges, [states[0]], [obs[e] for e in events], name=Path(name).stem,
                      marked=marked)


def to_fsm(auto: Automaton) -> str:
    """UMDES ``.fsm`` text of a crisp automaton (the first initial state is listed first)."""
    auto.require_crisp("a UMDES .fsm file")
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
    kind = "des" if auto.is_crisp() else "fdes"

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
        out.append(f"  {q(auto.places[k])}: {auto.initial[k]:g}")
    out.append("transitions:")
    src, ev, dst = auto.edges()
    for s, e, d in zip(src, ev, dst):
        deg = auto.degree(e, s, d)
        extra = "" if deg == 1 else f", degree: {deg:g}"
        out.append(f"  - {{from: {q(auto.places[s])}, to: {q(auto.places[d])}, event: {q(auto.events[e])}{extra}}}")
    return "\n".join(out) + "\n"
