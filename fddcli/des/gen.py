"""libFAUDES generator files (``.gen``) as libFAUDES 2.34 reads and writes them.

One tokenizer serves both forms, as in libFAUDES itself (``Token::Read``):
markup ``<Tag attr="v">``, ``</Tag>`` and ``<Tag/>``; quoted strings
``"..."`` or ``'...'`` with the XML entities ``&amp; &quot; &apos; &lt;
&gt;``; options ``+...+``; unquoted words, which are indices when they are
decimal digits (or ``0x`` hex); ``%`` comments to the end of the line;
``<?xml ?>``, ``<!DOCTYPE ..>`` and ``<!-- -->`` are skipped.

Token form (``Generator::Write``)::

    <Generator name="sys" ftype="System">       % or: <Generator> "sys"
    <Alphabet> a +C+ u +o+ f +o+ </Alphabet>    % flags: C/c controllable, O/o observable,
                                                % F/f forcible, A/a high/low level; or 0x.. bits
    <States> s0 s1#2 7 <Consecutive> 8 120 </Consecutive> </States>
    <TransRel> s0 a 2  2 u 7 </TransRel>        % a state by name or by index
    <InitStates> s0 </InitStates> <MarkedStates> 7 </MarkedStates>
    </Generator>

A state in ``<States>`` is an index (anonymous; fdd names it by its index),
a name (its index is its position, counting from 1) or ``name#index``
(explicit, as libFAUDES writes a generator whose indices are not 1..n; then
every name carries one). ``<Consecutive> a b </Consecutive>`` declares the
anonymous states a..b. Transitions and the initial and marked sets name a
state by name or by index. The XML form (``Generator::XWrite``:
``<StateSet>`` of ``<State id= name=>`` with ``<Initial/>`` and
``<Marked/>``, ``<TransitionRelation>`` of ``<Transition x1= event= x2=/>``,
``<Event name=>`` with ``<Observable value="false"/>``) is read by the same
parser.

As in libFAUDES 2.24e and later, a transition may introduce its states only
when the file declares no ``<States>``, and its events only when it
declares no ``<Alphabet>``; otherwise a name or index that is not declared is
an error. Every error names the file, line and column (exit 4): nothing the
reader does not understand becomes a new state.
"""
from __future__ import annotations

import bisect
import re
from pathlib import Path

import numpy as np

from ..errors import DataError, no_such_file
from .automaton import Automaton, from_index_edges

#: libFAUDES indices are 32-bit unsigned (``Idx``); 0 is no state
MAX_INDEX = 2**32 - 1
#: the most states a file may declare (a <Consecutive> range could ask for four billion)
MAX_STATES = 5_000_000
FLAG_LETTERS = "CcOoFfAa"
#: libFAUDES AttributeCFlags bits (a hex flags token replaces the default 0x0a)
_CONTROLLABLE, _OBSERVABLE, _FORCIBLE, _HIGHLEVEL = 0x01, 0x02, 0x04, 0x08
_SECTIONS = {"A": "Alphabet", "S": "States", "T": "TransRel", "I": "InitStates", "M": "MarkedStates"}
_ENTITIES = {"&amp;": "&", "&quot;": '"', "&apos;": "'", "&lt;": "<", "&gt;": ">"}

_SPACE = re.compile(r"(?:\s+|%[^\n\r]*)+")
_WORD = re.compile(r"[^\s<>\"']+")
_ATTR = re.compile(r"\s*([^\s=>/]+)\s*=\s*(?:\"([^\"]*)\"|'([^']*)'|([^\s>/]+))")


class _Tok:
    """One token: kind in begin/end/empty/str/word/opt, its value, attributes and position."""

    __slots__ = ("kind", "value", "attrs", "line", "col")

    def __init__(self, kind, value, line, col, attrs=None):
        self.kind, self.value, self.line, self.col, self.attrs = kind, value, line, col, attrs or {}

    def show(self) -> str:
        return {"begin": "<{}>", "empty": "<{}/>", "end": "</{}>"}.get(self.kind, "{}").format(self.value)

    def index(self) -> int | None:
        """The integer of an unquoted decimal or hex word, else None."""
        if self.kind != "word":
            return None
        v = self.value
        if v.isdigit() and v.isascii():
            return int(v)
        if len(v) > 2 and v[:2] == "0x" and all(c in "0123456789abcdefABCDEF" for c in v[2:]):
            return int(v, 16)
        return None


def _unescape(s: str) -> str:
    return re.sub(r"&[a-z]+;", lambda m: _ENTITIES.get(m.group(0), m.group(0)), s) if "&" in s else s


def _one_line(msg: str) -> str:
    """An error message on one line: a quoted piece of the file shows its line breaks as ``\\n``."""
    return msg.replace("\r", "\\r").replace("\n", "\\n")


def tokenize(text: str, name: str) -> list[_Tok]:
    """The libFAUDES tokens of ``text`` with 1-based line and column."""
    out: list[_Tok] = []
    starts = [0] + [m.end() for m in re.finditer(r"\n", text)]

    def where(pos: int) -> tuple[int, int]:
        ln = bisect.bisect_right(starts, pos)
        return ln, pos - starts[ln - 1] + 1

    def fail(msg: str, pos: int):
        ln, col = where(pos)
        raise DataError(_one_line(msg), name, ln, col)

    pos, n = 0, len(text)
    while True:
        m = _SPACE.match(text, pos)
        if m:
            pos = m.end()
        if pos >= n:
            return out
        c = text[pos]
        ln, col = where(pos)
        if c in "\"'":
            end = text.find(c, pos + 1)
            if end < 0:
                fail(f"unterminated string: no closing {c} for the string that starts here", pos)
            body = text[pos + 1:end]
            if end >= 0 and ("<" in body or ">" in body or "\n" in body):
                fail(f"unterminated string: no closing {c} on the line of the string that starts here "
                     "(a name holds no '<', '>' or line break)", pos)
            out.append(_Tok("str", _unescape(body), ln, col))
            pos = end + 1
        elif c == "+":
            end = text.find("+", pos + 1)
            if end < 0 or not re.fullmatch(r"[A-Za-z]*", text[pos + 1:end]):
                fail("an attribute option must be letters between two '+', like '+o+'", pos)
            out.append(_Tok("opt", text[pos + 1:end], ln, col))
            pos = end + 1
        elif c == "<":
            if text.startswith("<!--", pos):
                end = text.find("-->", pos)
                if end < 0:
                    fail("unterminated comment '<!--'", pos)
                pos = end + 3
            elif text.startswith("<?", pos):
                end = text.find("?>", pos)
                if end < 0:
                    fail("unterminated '<?'", pos)
                pos = end + 2
            elif text.startswith("<!DOCTYPE", pos) or text.startswith("<!doctype", pos):
                end = text.find(">", pos)
                if end < 0 or "[" in text[pos:end]:
                    fail("a DOCTYPE with an internal subset is not read; expected '<!DOCTYPE name SYSTEM \"...\">'",
                         pos)
                pos = end + 1
            else:
                end = text.find(">", pos)
                if end < 0:
                    fail("unterminated tag: no '>' after '<'", pos)
                body = text[pos + 1:end]
                closing = body.startswith("/")
                empty = body.endswith("/") and not closing
                body = body[1:] if closing else (body[:-1] if empty else body)
                tm = re.match(r"\s*([A-Za-z_:][\w.:\-]*)", body)
                if not tm or (closing and body[tm.end():].strip()):
                    shown = " ".join(text[pos + 1:end].split())
                    fail(f"cannot read the tag '<{shown[:40]}{'…' if len(shown) > 40 else ''}>'", pos)
                attrs, rest = {}, body[tm.end():]
                while rest.strip():
                    am = _ATTR.match(rest)
                    if not am:
                        fail(f"cannot read the attributes of '<{tm.group(1)}>': '{rest.strip()}'", pos)
                    attrs[am.group(1)] = _unescape(next(g for g in am.groups()[1:] if g is not None))
                    rest = rest[am.end():]
                out.append(_Tok("end" if closing else ("empty" if empty else "begin"), tm.group(1), ln, col, attrs))
                pos = end + 1
        elif c == ">":
            fail("unexpected '>'", pos)
        else:
            m = _WORD.match(text, pos)
            out.append(_Tok("word", m.group(0), ln, col))
            pos = m.end()


class _Reader:
    """The parser over the token list; it keeps libFAUDES' index <-> name tables."""

    def __init__(self, toks: list[_Tok], name: str, eof: tuple[int, int]):
        self.toks, self.k, self.file, self.eof = toks, 0, name, eof
        self.index_of: dict[str, int] = {}      # state name -> libFAUDES index
        self.label: dict[int, str] = {}         # index -> fdd place name, in declaration order
        self.named: set[int] = set()
        self.events: list[str] = []
        self.event_pos: dict[str, int] = {}
        self.event_index: dict[str, int] = {}
        self.flags: dict[str, str] = {}         # event -> libFAUDES options other than o/O
        self.unobservable: set[str] = set()
        self.edges: list[tuple[int, int, int]] = []
        self.init: list[int] = []
        self.marked: list[int] = []
        self.declared_states = self.declared_events = False

    def error(self, msg: str, tok: _Tok | None):
        line, col = (tok.line, tok.col) if tok is not None else self.eof
        raise DataError(_one_line(msg), self.file, line, col)

    def peek(self) -> _Tok | None:
        return self.toks[self.k] if self.k < len(self.toks) else None

    def next(self) -> _Tok | None:
        t = self.peek()
        self.k += 1
        return t

    def section_tokens(self, begin: _Tok):
        """Yield the tokens of the section ``begin`` opens, up to its end tag (consumed)."""
        if begin.kind == "empty":
            return
        while True:
            t = self.next()
            if t is None:
                self.error(f"missing '</{begin.value}>': the file ends inside the <{begin.value}> section "
                           f"opened at line {begin.line}", None)
            if t.kind == "end":
                if t.value != begin.value:
                    self.error(f"found '</{t.value}>', but expected '</{begin.value}>' to close the "
                               f"<{begin.value}> section opened at line {begin.line}", t)
                return
            if t.kind in ("begin", "empty") and (t.value in _SECTIONS.values() or t.value in _SECTIONS
                                                 or t.value in ("StateSet", "TransitionRelation", "Generator")):
                self.error(f"missing '</{begin.value}>' before '{t.show()}' (the <{begin.value}> section opened "
                           f"at line {begin.line})", t)
            yield t

    def check_index(self, v: int, tok: _Tok) -> int:
        if not 1 <= v <= MAX_INDEX:
            self.error(f"state index '{tok.value}' is out of range; expected 1 to {MAX_INDEX}", tok)
        return v

    def add_state(self, index: int, name: str | None, tok: _Tok) -> None:
        if index in self.label:
            self.error(f"state index {index} is declared twice (as '{self.label[index]}' and "
                       f"'{name or index}')", tok)
        label = name if name is not None else str(index)
        if label in self.index_of:
            self.error(f"state '{label}' is declared twice (indices {self.index_of[label]} and {index})", tok)
        if len(self.label) >= MAX_STATES:
            self.error(f"more than {MAX_STATES:,} states; fdd reads at most that many", tok)
        if name is not None:
            _check_symbol(self, name, "state", tok)
            self.named.add(index)
        self.index_of[label] = index
        self.label[index] = label

    def state_ref(self, tok: _Tok, where: str, may_declare: bool = False) -> int:
        """The index of a state named or numbered by ``tok`` in section ``where``."""
        if tok.kind not in ("str", "word"):
            self.error(f"expected a state name or index in <{where}>, but found '{tok.show()}'", tok)
        v = tok.index()
        if v is not None:
            self.check_index(v, tok)
            if v in self.label:
                return v
            if may_declare:
                self.add_state(v, None, tok)
                return v
            lab = self.label
            have = f"{len(lab):,} states, indices {min(lab)} to {max(lab)}" if lab else "which declares no state"
            self.error(f"state index {v} in <{where}> is not declared in <States> ({have})", tok)
        name = tok.value
        if name in self.index_of and self.index_of[name] in self.named:
            return self.index_of[name]
        if "#" in name:
            self.error(f"state '{name}' in <{where}>: a '#index' suffix is only allowed in <States>", tok)
        if may_declare:
            v = max(self.label, default=0) + 1
            self.add_state(v, name, tok)
            return v
        self.error(f"state '{name}' in <{where}> is not declared in <States>", tok)

    def read_states(self, begin: _Tok) -> None:
        self.declared_states = True
        explicit = implicit = None
        count = 0
        for t in self.section_tokens(begin):
            if t.kind in ("begin", "empty") and t.value == "Consecutive":
                lo, hi = self.consecutive(t)
                if hi - lo + 1 + len(self.label) > MAX_STATES:
                    self.error(f"<Consecutive> {lo} {hi} declares {hi - lo + 1:,} states; fdd reads at most "
                               f"{MAX_STATES:,}", t)
                for v in range(lo, hi + 1):
                    self.add_state(v, None, t)
                count += hi - lo + 1
                continue
            if t.kind == "word" and t.index() is not None:
                self.add_state(self.check_index(t.index(), t), None, t)
            elif t.kind in ("str", "word"):
                name, sep, suffix = t.value.partition("#")
                if sep:
                    if not suffix.isdigit() or not suffix.isascii():
                        self.error(f"state '{t.value}': expected 'name#index' with a decimal index after '#'", t)
                    explicit = explicit or t
                    v = self.check_index(int(suffix), _Tok("word", suffix, t.line, t.col))
                else:
                    implicit = implicit or t
                    v = count + 1
                if explicit is not None and implicit is not None:
                    self.error(f"<States> mixes 'name#index' (line {explicit.line}) and plain names "
                               f"(line {implicit.line}); libFAUDES requires one or the other", t)
                self.add_state(v, name, t)
            else:
                self.error(f"expected a state name, an index or <Consecutive> in <States>, but found "
                           f"'{t.show()}'", t)
            count += 1

    def consecutive(self, t: _Tok) -> tuple[int, int]:
        if t.kind == "empty":   # XML form <Consecutive from=".." to=".."/>
            vals = [t.attrs.get("from"), t.attrs.get("to")]
            toks = [_Tok("word", v or "", t.line, t.col) for v in vals]
        else:
            toks = list(self.section_tokens(t))
        if len(toks) != 2 or any(x.index() is None for x in toks):
            self.error("<Consecutive> needs two indices 'first last'", t)
        lo, hi = (self.check_index(x.index(), x) for x in toks)
        if hi < lo:
            self.error(f"<Consecutive> {lo} {hi}: the last index is below the first", t)
        return lo, hi

    def read_state_set(self, begin: _Tok, target: list[int]) -> None:
        where = begin.value if begin.value not in _SECTIONS else _SECTIONS[begin.value]
        for t in self.section_tokens(begin):
            if t.kind in ("begin", "empty") and t.value == "Consecutive":
                lo, hi = self.consecutive(t)
                for v in range(lo, hi + 1):
                    if v not in self.label:
                        self.error(f"<Consecutive> {lo} {hi} in <{where}>: state index {v} is not declared in "
                                   "<States>", t)
                    target.append(v)
            else:
                target.append(self.state_ref(t, where))

    def read_state_set_xml(self, begin: _Tok) -> None:
        self.declared_states = True
        for t in self.section_tokens(begin):
            if t.value == "Consecutive" and t.kind == "empty":
                lo, hi = self.consecutive(t)
                for v in range(lo, hi + 1):
                    self.add_state(v, None, t)
                continue
            if t.kind not in ("begin", "empty") or t.value != "State":
                self.error(f"expected <State> in <StateSet>, but found '{t.show()}'", t)
            name = t.attrs.get("name")
            sid = t.attrs.get("id")
            if sid is not None:
                idt = _Tok("word", sid, t.line, t.col)
                if idt.index() is None:
                    self.error(f"state id '{sid}' is not an index; expected an integer from 1 to {MAX_INDEX}", t)
                v = self.check_index(idt.index(), idt)
            elif name is not None:
                v = max(self.label, default=0) + 1
            else:
                self.error("a <State> needs an 'id' or a 'name' attribute", t)
            self.add_state(v, name, t)
            for c in self.section_tokens(t):
                if c.value in ("Initial", "Marked") and c.kind in ("empty", "begin"):
                    if c.attrs.get("value", "1").lower() not in ("0", "false"):
                        (self.init if c.value == "Initial" else self.marked).append(v)
                    if c.kind == "begin":
                        list(self.section_tokens(c))
                else:
                    self.error(f"unexpected '{c.show()}' in <State>; expected <Initial/> or <Marked/>", c)

    def add_event(self, name: str, tok: _Tok) -> None:
        if name in self.event_pos:
            self.error(f"event '{name}' is declared twice in <Alphabet> (first at line "
                       f"{self.event_pos[name]})", tok)
        _check_symbol(self, name, "event", tok)
        self.event_pos[name] = tok.line
        self.event_index[name] = len(self.events)
        self.events.append(name)

    def set_flags(self, event: str, letters: str, tok: _Tok) -> None:
        bad = sorted(set(letters) - set(FLAG_LETTERS))
        if bad:
            self.error(f"unknown event attribute '+{letters}+' of '{event}': '{bad[0]}' is not a libFAUDES flag; "
                       "expected letters from C c (controllable), O o (observable), F f (forcible), "
                       "A a (high/low level)", tok)
        obs = event not in self.unobservable
        if "o" in letters:
            obs = False
        if "O" in letters:
            obs = True
        (self.unobservable.discard if obs else self.unobservable.add)(event)
        kept = "".join(c for c in letters if c not in "oO")
        if kept:
            self.flags[event] = self.flags.get(event, "") + kept

    def read_alphabet(self, begin: _Tok) -> None:
        self.declared_events = True
        last = None
        for t in self.section_tokens(begin):
            if t.kind == "opt" or (t.kind == "word" and t.value.startswith("0x")):
                if last is None or last.kind not in ("str", "word"):
                    self.error(f"event attribute '{t.show()}' follows no event name", t)
                ev = self.events[-1]
                if t.kind == "opt":
                    self.set_flags(ev, t.value, t)
                else:
                    bits = t.index()
                    if bits is None:
                        self.error(f"event flags '{t.value}' of '{ev}' are not a hex number", t)
                    letters = ("C" if bits & _CONTROLLABLE else "") + ("O" if bits & _OBSERVABLE else "o") + \
                              ("F" if bits & _FORCIBLE else "") + ("A" if bits & _HIGHLEVEL else "a")
                    self.set_flags(ev, letters, t)
                last = t
            elif t.kind in ("str", "word"):
                self.add_event(t.value, t)
                last = t
            elif t.kind in ("begin", "empty") and t.value == "Event":
                name = t.attrs.get("name")
                if name is None:
                    self.error("an <Event> needs a 'name' attribute", t)
                self.add_event(name, t)
                if t.attrs.get("observable", "").lower() == "false":
                    self.unobservable.add(name)
                for c in self.section_tokens(t):
                    flag = {"Controllable": "C", "Observable": "O", "Forcible": "F", "HighLevel": "A",
                            "LowLevel": "a", "Unobservable": "o"}.get(c.value)
                    if flag is None or c.kind not in ("empty", "begin"):
                        self.error(f"unexpected '{c.show()}' in <Event>; expected <Controllable/>, "
                                   "<Observable/>, <Forcible/>, <HighLevel/> or <LowLevel/>", c)
                    if c.attrs.get("value", "1").lower() in ("0", "false"):
                        flag = flag.swapcase() if flag != "o" else "O"
                    self.set_flags(name, flag, c)
                    if c.kind == "begin":
                        list(self.section_tokens(c))
                last = t
            else:
                self.error(f"expected an event name in <Alphabet>, but found '{t.show()}'", t)

    def event_ref(self, tok: _Tok, where: str) -> int:
        if tok.kind not in ("str", "word"):
            self.error(f"expected an event name in <{where}>, but found '{tok.show()}'", tok)
        if tok.value in self.event_index:
            return self.event_index[tok.value]
        if not self.declared_events:
            self.add_event(tok.value, tok)
            return len(self.events) - 1
        self.error(f"event '{tok.value}' in <{where}> is not declared in <Alphabet>", tok)

    def read_transrel(self, begin: _Tok) -> None:
        free = not self.declared_states
        triple: list[_Tok] = []
        for t in self.section_tokens(begin):
            if t.kind == "opt":
                self.error(f"unexpected attribute '{t.show()}' in <TransRel>; a System's transitions carry none",
                           t)
            triple.append(t)
            if len(triple) == 3:
                a = self.state_ref(triple[0], "TransRel", free)
                e = self.event_ref(triple[1], "TransRel")
                b = self.state_ref(triple[2], "TransRel", free)
                self.edges.append((a, e, b))
                triple = []
        if triple:
            self.error(f"a transition needs 'from event to', but <TransRel> ends after "
                       f"{' '.join(repr(x.value) for x in triple)}", triple[0])

    def read_transrel_xml(self, begin: _Tok) -> None:
        for t in self.section_tokens(begin):
            if t.kind not in ("begin", "empty") or t.value != "Transition":
                self.error(f"expected <Transition> in <TransitionRelation>, but found '{t.show()}'", t)
            vals = [t.attrs.get(k) for k in ("x1", "event", "x2")]
            if None in vals:
                self.error("a <Transition> needs x1, event and x2 attributes", t)
            x1, ev, x2 = (_Tok("word", v, t.line, t.col) for v in vals)
            self.edges.append((self.state_ref(x1, "TransitionRelation"), self.event_ref(ev, "TransitionRelation"),
                               self.state_ref(x2, "TransitionRelation")))
            list(self.section_tokens(t))

    def read(self, stem: str) -> Automaton:
        head = self.next()
        if head is None or head.kind != "begin" or head.value != "Generator":
            self.error(f"expected '<Generator>' to begin a libFAUDES generator, but found "
                       f"'{head.show() if head else 'the end of the file'}'", head)
        gen_name = head.attrs.get("name", stem)
        if self.peek() is not None and self.peek().kind in ("str", "word"):
            gen_name = self.next().value
        seen: dict[str, int] = {}
        readers = {"Alphabet": self.read_alphabet, "States": self.read_states, "StateSet": self.read_state_set_xml,
                   "TransRel": self.read_transrel, "TransitionRelation": self.read_transrel_xml,
                   "InitStates": lambda b: self.read_state_set(b, self.init),
                   "MarkedStates": lambda b: self.read_state_set(b, self.marked)}
        while True:
            t = self.next()
            if t is None:
                self.error(f"missing '</Generator>': the file ends inside the <Generator> opened at line "
                           f"{head.line}", None)
            if t.kind == "end":
                if t.value != "Generator":
                    self.error(f"found '</{t.value}>', but expected '</Generator>'", t)
                break
            if t.kind not in ("begin", "empty"):
                self.error(f"unexpected '{t.show()}' in <Generator>; expected a section such as <Alphabet>", t)
            sec = _SECTIONS.get(t.value, t.value)
            if sec not in readers:
                self.error(f"unknown section '<{t.value}>' in <Generator>; expected <Alphabet>, <States>, "
                           "<TransRel>, <InitStates> or <MarkedStates> (or the XML <StateSet>, "
                           "<TransitionRelation>)", t)
            if sec in seen:
                self.error(f"a second <{t.value}> section (the first is at line {seen[sec]})", t)
            seen[sec] = t.line
            readers[sec](t)
        extra = self.peek()
        if extra is not None:
            self.error(f"unexpected '{extra.show()}' after '</Generator>'", extra)
        if "TransRel" not in seen and "TransitionRelation" not in seen:
            self.error("no <TransRel> section; expected a libFAUDES generator", head)
        if not self.init:
            self.error("no initial state: <InitStates> (or <Initial/> in the XML form) names none", head)
        order = list(self.label)           # places in declaration order; libFAUDES indices -> positions
        pos = {v: k for k, v in enumerate(order)}
        keys = np.array(order, np.int64)
        sorter = np.argsort(keys)
        e = np.array(self.edges, np.int64).reshape(-1, 3)
        src, dst = (sorter[np.searchsorted(keys, e[:, c], sorter=sorter)] for c in (0, 2))
        return from_index_edges([self.label[v] for v in order], self.events, (src, e[:, 1], dst),
                                sorted({pos[v] for v in self.init}),
                                [ev not in self.unobservable for ev in self.events], name=gen_name,
                                marked=[self.label[v] for v in dict.fromkeys(self.marked)], gen_flags=self.flags)


def _symbol(name: str) -> bool:
    """libFAUDES SymbolTable::ValidSymbol: not empty, no space, '"', '#' or unprintable character."""
    return name != "" and not any(ch.isspace() or ch in '"#' or not ch.isprintable() for ch in name)


def _check_symbol(reader: _Reader, name: str, what: str, tok: _Tok) -> None:
    if not _symbol(name):
        reader.error(f"{what} name '{name}' is not a libFAUDES symbol (empty, or it holds a space, '\"' or '#')",
                     tok)


def read_gen(path: str) -> Automaton:
    """Read a libFAUDES generator file, token or XML form (see the module docstring)."""
    name = str(path)
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise no_such_file(name) from None
    except OSError as exc:
        raise DataError(f"cannot read the file: {exc}", name) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")   # libFAUDES declares ISO-8859-1 in its XML files
    lines = text.split("\n")
    eof = (len(lines), len(lines[-1]) + 1)
    return _Reader(tokenize(text, name), name, eof).read(Path(name).stem)


def _gen_str(s: str) -> str:
    """A quoted libFAUDES string token (XML entity escapes; the name holds no '"')."""
    return '"' + s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") + '"'


def to_gen(auto: Automaton) -> str:
    """libFAUDES token-form text of a crisp automaton, as libFAUDES reads it back.

    Unobservable events get ``+o+`` (with any other flags the file was read
    with); states and events are written by name.  Raises ``DataError`` for a
    name libFAUDES cannot hold (a space, '"' or '#').
    """
    auto.require_crisp("a libFAUDES .gen file")
    for what, names in (("state", auto.places), ("event", auto.events)):
        for nm in names:
            if not _symbol(nm):
                raise DataError(f"{what} name '{nm}' cannot be written to a libFAUDES file (it holds a space, "
                                "'\"' or '#'); rename it first", auto.name)
    flags = auto.gen_flags
    P = [_gen_str(p) for p in auto.places]
    E = [_gen_str(e) for e in auto.events]
    opts = [flags.get(e, "") + ("" if auto.observable[k] else "o") for k, e in enumerate(auto.events)]
    out = ["<Generator>", _gen_str(auto.name), "", "<Alphabet>",
           " ".join(E[k] + (f" +{o}+" if o else "") for k, o in enumerate(opts)),
           "</Alphabet>", "", "<States>", " ".join(P), "</States>", "", "<TransRel>"]
    src, ev, dst = auto.edges()
    out += [f"{P[s]} {E[e]} {P[d]}" for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist())]
    out += ["</TransRel>", "", "<InitStates>", " ".join(P[k] for k in np.flatnonzero(auto.initial > 0)),
            "</InitStates>", "", "<MarkedStates>", " ".join(_gen_str(p) for p in auto.marked), "</MarkedStates>",
            "", "</Generator>"]
    return "\n".join(out) + "\n"
