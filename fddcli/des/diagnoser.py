"""The Sampath diagnoser: an observer of (state, fault label) pairs for on-line use.

A diagnoser state is the set of pairs (x, ℓ) the plant may be in after an
observed string, ℓ the set of fault classes that have occurred (Sampath,
Sengupta, Lafortune, Sinnamohideen & Teneketzis 1995).  Its size can grow
exponentially in the number of plant states (bench/bench_des.py shows it
next to the polynomial verifier).
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from ..errors import Named, UsageError
from .model import Automaton


@dataclass(frozen=True)
class Diagnoser:
    """States (frozensets of (place index, frozenset of fault classes)) and transitions."""

    automaton: Automaton
    states: list
    transitions: list          # (from index, event index, to index)

    def status(self, k: int) -> dict[str, str]:
        """Per fault class: 'normal', 'faulty' or 'uncertain' in diagnoser state ``k``."""
        out = {}
        for c in self.automaton.fault_classes():
            has = [c in lab for _, lab in self.states[k]]
            out[c] = "faulty" if all(has) else ("normal" if not any(has) else "uncertain")
        return out

    def state_label(self, k: int) -> str:
        """Sampath's notation, e.g. ``{2:N 3:F1}`` (N for no fault)."""
        parts = []
        for x, lab in sorted(self.states[k], key=lambda p: (p[0], sorted(p[1]))):
            parts.append(f"{self.automaton.places[x]}:{'N' if not lab else '+'.join(sorted(lab))}")
        return "{" + " ".join(parts) + "}"

    def as_dict(self) -> dict:
        a = self.automaton
        return {
            "model": a.name,
            "initial": 0,
            "states": [{"id": k, "estimate": [{"place": a.places[x], "faults": sorted(lab)}
                                              for x, lab in sorted(s, key=lambda p: (p[0], sorted(p[1])))],
                        "status": self.status(k)} for k, s in enumerate(self.states)],
            "transitions": [{"from": f, "event": a.events[e], "to": t} for f, e, t in self.transitions],
        }


def explore(initial, moves, max_states: int, what: str) -> tuple[list, list[tuple[int, int, int]]]:
    """Breadth-first reachable states of an observer from ``initial``: ``moves(state)`` yields the
    (event, next state) pairs out of a state, in event order. Returns the states (``initial`` first)
    and the (from, event, to) transitions; a UsageError naming ``what`` beyond ``max_states`` states."""
    states, index, transitions, queue = [initial], {initial: 0}, [], deque([0])
    while queue:
        k = queue.popleft()
        for e, nxt in moves(states[k]):
            if nxt not in index:
                if len(states) >= max_states:
                    raise UsageError(Named(f"{what} has more than {max_states} states; "
                                           "raise {max_states} or use 'fdd diagnosability' (polynomial)", "max_states"))
                index[nxt] = len(states)
                states.append(nxt)
                queue.append(index[nxt])
            transitions.append((k, e, index[nxt]))
    return states, transitions


def build_diagnoser(auto: Automaton, max_states: int = 100_000) -> Diagnoser:
    """Build the diagnoser of a crisp automaton by subset construction over observable events.

    Parameters
    ----------
    auto : Automaton
    max_states : int
        Stop with a usage error beyond this many diagnoser states.
    """
    src, ev, dst = auto.edges()
    succ: dict[int, list[tuple[int, int]]] = {}
    for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist()):
        succ.setdefault(s, []).append((e, d))
    obs = auto.observable.tolist()
    fclass = auto.fault_class

    def label(lab: frozenset, e: int) -> frozenset:
        return lab | {fclass[e]} if fclass[e] is not None else lab

    def unobservable_reach(pairs):
        seen = set(pairs)
        stack = list(pairs)
        while stack:
            x, lab = stack.pop()
            for e, d in succ.get(x, ()):
                if not obs[e]:
                    p = (d, label(lab, e))
                    if p not in seen:
                        seen.add(p)
                        stack.append(p)
        return seen

    initial = frozenset((int(x), frozenset()) for x in (auto.initial > 0).nonzero()[0])
    observable = [e for e in range(auto.n_events) if obs[e]]

    def moves(state):
        reach = unobservable_reach(state)
        for e in observable:
            nxt = frozenset((d, label(lab, e)) for x, lab in reach for ee, d in succ.get(x, ()) if ee == e)
            if nxt:
                yield e, nxt

    states, transitions = explore(initial, moves, max_states, "the diagnoser")
    return Diagnoser(auto, states, transitions)
