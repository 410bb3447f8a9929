"""Modular diagnosability: a plant given as components G_1 … G_n, each with a local specification K_i.

The plant is G = G_1 ‖ … ‖ G_n (synchronous product over the union of the
components' alphabets Σ_i).  Component i's failure is a string that leaves
its local specification K_i (a language over Σ_i, lifted to Σ: events K_i
does not declare are free), and its diagnoser observes only the events G_i
marks observable.  G is *modular diagnosable* when every component's
diagnoser, observing its own events, becomes certain of every violation of
its K_i within a bounded number of events of G (Contant, Lafortune &
Teneketzis 2006 for fault events; Schmidt 2013 and libFAUDES'
``IsModularDiagnosable`` for local specifications).

The test does not build G.  As libFAUDES does, each component j is replaced
for the others by its projection P_j(G_j) onto an abstraction alphabet
Σ'_j ⊇ Σ_j ∩ Σ_shared (the events at least two components declare) for
which P_j is a *loop-preserving observer* of L(G_j):

* observer: for every s ∈ L(G_j) and t ∈ Σ'_j*, if P_j(s)t ∈ P_j(L(G_j))
  there is u with su ∈ L(G_j) and P_j(su) = P_j(s)t;
* loop-preserving: no cycle of G_j's reachable part uses only events
  outside Σ'_j (self-loops included).

Component i is then verified on G_i ‖ (‖_{j≠i} P_j(G_j)) against K_i with
the language verifier of :mod:`.language` (one site: G_i's observable
events).  Since Σ'_j holds the shared events, that product's language is
the projection of L(G) onto Σ_i ∪ ⋃_{j≠i} Σ'_j, and the two properties make
its verdict the verdict on G: every hidden continuation of another
component is finite (loop-preserving) and never blocks what the
abstraction still allows (observer).  Σ'_j is the smallest extension of
Σ_j ∩ Σ_shared found by trying extensions in order of size (as libFAUDES'
``LoopPreservingObserver``); beyond :data:`MAX_TRIES` candidate alphabets
the whole Σ_j is kept, which is always a loop-preserving observer (the
component then enters the verification whole: a correct verdict, without
the saving).

Assumptions (as libFAUDES): one local specification per component; K_i
deterministic with one initial state and no event outside Σ_i.  fdd
refuses other input with a usage error (exit 2) or, for a
nondeterministic K_i, a data error (exit 4); so is a verification plant beyond
:data:`MAX_PRODUCT_STATES` states, while it is built.  Where libFAUDES differs:
its loop test counts only cycles of two or more states
(``IsLoopPreservingObserver`` looks at SCCs of size > 1), so a hidden
self-loop of another component may be abstracted away; fdd keeps it.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from ..errors import DataError, UsageError
from .automaton import Automaton, from_edges
from .problem import Problem
from .results import ComponentVerdict, ModularVerdict

#: candidate abstraction alphabets tried per component before the whole alphabet is kept
MAX_TRIES = 256
#: verification plants (a component with the others' abstractions) beyond this many states are refused
MAX_PRODUCT_STATES = 2_000_000


def _succ(auto: Automaton) -> dict:
    src, ev, dst = auto.edges()
    out: dict = {}
    for s, e, d in zip(src.tolist(), ev.tolist(), dst.tolist()):
        out.setdefault(s, []).append((auto.events[e], d))
    return out


def _close(states, succ, keep) -> frozenset:
    out, stack = set(states), list(states)
    while stack:
        q = stack.pop()
        for e, d in succ.get(q, ()):
            if e not in keep and d not in out:
                out.add(d)
                stack.append(d)
    return frozenset(out)


def _step(states, succ, keep, e) -> frozenset:
    return _close({d for q in states for ee, d in succ.get(q, ()) if ee == e}, succ, keep)


def _observer_states(auto: Automaton, succ, keep) -> tuple[frozenset, dict]:
    """The subset construction of P(L(G)) over ``keep``: initial estimate and {estimate: {event: estimate}}."""
    start = _close(set(np.flatnonzero(auto.initial > 0).tolist()), succ, keep)
    delta, stack = {start: {}}, [start]
    while stack:
        s = stack.pop()
        for e in sorted({ee for q in s for ee, _ in succ.get(q, ()) if ee in keep}):
            t = _step(s, succ, keep, e)
            delta[s][e] = t
            if t not in delta:
                delta[t] = {}
                stack.append(t)
    return start, delta


def is_loop_preserving_observer(auto: Automaton, keep: set) -> bool:
    """Whether the projection onto ``keep`` is a loop-preserving observer of L(auto) (definitions above).

    Both properties are checked on the deterministic automaton of L(auto) (a string reaches one state there).
    """
    det = project(auto, auto.events)
    return _lpo(det, _succ(det), keep)


def _lpo(auto: Automaton, succ: dict, keep: set) -> bool:
    _, delta = _observer_states(auto, succ, keep)
    reach = set().union(*delta)
    # loop-preserving: no cycle of hidden events among the reachable states (depth-first, colours)
    colour = dict.fromkeys(reach, 0)
    for root in reach:
        if colour[root]:
            continue
        stack = [(root, iter([d for e, d in succ.get(root, ()) if e not in keep]))]
        colour[root] = 1
        while stack:
            q, it = stack[-1]
            d = next(it, None)
            if d is None:
                colour[q] = 2
                stack.pop()
            elif colour[d] == 1:
                return False
            elif colour[d] == 0:
                colour[d] = 1
                stack.append((d, iter([dd for e, dd in succ.get(d, ()) if e not in keep])))
    # observer: from every state x of every estimate S, x's projected future contains S's
    seen, stack = set(), []
    for s in delta:
        for x in s:
            pair = (_close({x}, succ, keep), s)
            if pair not in seen:
                seen.add(pair)
                stack.append(pair)
    while stack:
        xs, s = stack.pop()
        for e, t in delta[s].items():
            nx = _step(xs, succ, keep, e)
            if not nx:
                return False
            if (nx, t) not in seen:
                seen.add((nx, t))
                stack.append((nx, t))
    return True


def abstraction_alphabet(auto: Automaton, initial: set) -> tuple[str, ...]:
    """The smallest Σ' ⊇ ``initial`` (tried by size, then in the model's event order) whose projection is a
    loop-preserving observer of L(auto); the whole alphabet beyond :data:`MAX_TRIES` candidates."""
    rest = [e for e in auto.events if e not in initial]
    det = project(auto, auto.events)
    succ = _succ(det)
    tries = 0
    for size in range(len(rest) + 1):
        for extra in combinations(rest, size):
            keep = set(initial) | set(extra)
            if _lpo(det, succ, keep):
                return tuple(e for e in auto.events if e in keep)
            tries += 1
            if tries >= MAX_TRIES:
                return auto.events
    return auto.events


def project(auto: Automaton, keep: tuple[str, ...]) -> Automaton:
    """The deterministic automaton of P(L(auto)) over ``keep`` (subset construction; states named e0, e1, …)."""
    succ = _succ(auto)
    start, delta = _observer_states(auto, succ, set(keep))
    names = {start: "e0"}
    for s in delta:
        names.setdefault(s, f"e{len(names)}")
    edges = [(names[s], e, names[t]) for s, row in delta.items() for e, t in row.items()]
    obs = [bool(auto.observable[auto.events.index(e)]) for e in keep]
    return from_edges(list(names.values()), keep, edges, ["e0"], obs, name=f"P({auto.name})")


def parallel(autos: list[Automaton], observable: set, name: str) -> Automaton:
    """The reachable synchronous product (shared events move together); ``observable`` marks its observable events."""
    events = tuple(dict.fromkeys(e for a in autos for e in a.events))
    succs = [_succ(a) for a in autos]
    owns = [set(a.events) for a in autos]
    inits = [np.flatnonzero(a.initial > 0).tolist() for a in autos]
    starts = [()]
    for init in inits:
        starts = [s + (x,) for s in starts for x in init]
    index = {s: k for k, s in enumerate(starts)}
    queue, edges, head = list(starts), [], 0
    while head < len(queue):
        state = queue[head]
        head += 1
        if len(queue) > MAX_PRODUCT_STATES:
            raise DataError(f"the product '{name}' has more than {MAX_PRODUCT_STATES:,} states; use smaller "
                            "components or fewer of them")
        for e in events:
            options = [()]
            for k, x in enumerate(state):
                if e in owns[k]:
                    nxt = [d for ee, d in succs[k].get(x, ()) if ee == e]
                    options = [o + (d,) for o in options for d in nxt]
                else:
                    options = [o + (x,) for o in options]
                if not options:
                    break
            for t in options:
                if t not in index:
                    index[t] = len(queue)
                    queue.append(t)
                edges.append((str(index[state]), e, str(index[t])))
    return from_edges([str(k) for k in range(len(queue))], events, edges, [str(index[s]) for s in starts],
                      [e in observable for e in events], name=name)


def fault_free_spec(auto: Automaton) -> Automaton:
    """The local specification of a component with fault events: one state, every non-fault event a self-loop."""
    free = [e for e, c in zip(auto.events, auto.fault_class) if c is None]
    return from_edges(["ok"], tuple(auto.events), [("ok", e, "ok") for e in free], ["ok"], name=f"{auto.name}-ok")


def lift(spec: Automaton, events: tuple[str, ...]) -> Automaton:
    """K over ``events``: the events of ``events`` that K does not declare become self-loops everywhere."""
    free = [e for e in events if e not in spec.events]
    src, ev, dst = spec.edges()
    edges = [(spec.places[s], spec.events[e], spec.places[d]) for s, e, d in zip(src.tolist(), ev.tolist(),
                                                                                  dst.tolist())]
    edges += [(p, e, p) for p in spec.places for e in free]
    init = [spec.places[k] for k in np.flatnonzero(spec.initial > 0)]
    return from_edges(spec.places, tuple(spec.events) + tuple(free), edges, init, name=spec.name)


@dataclass(frozen=True)
class Verification:
    """Component ``name``'s verification problem: the plant G_i ‖ (‖_{j≠i} P_j(G_j)), its failure problem
    against the lifted K_i, the events its diagnoser observes, and the component's abstraction."""

    name: str
    plant: Automaton
    problem: Problem
    observed: tuple[str, ...]
    abstraction: Automaton
    component: Automaton


def verifications(components: list[Automaton], specs: list[Automaton] | None = None,
                  names: list[str] | None = None) -> list[Verification]:
    """The per-component verification problems of the modular test (the assumptions checked here).

    Parameters
    ----------
    components : list of Automaton
        The crisp components G_i (each with its own alphabet and observable events).
    specs : list of Automaton, optional
        The local specifications K_i, one per component; by default K_i is G_i's fault-free
        behaviour (:func:`fault_free_spec`, the failures are G_i's fault events).
    names : list of str, optional
        Component names for messages and the result (default: the automata's names).
    """
    from .language import spec_problem

    names = names or [c.name for c in components]
    if len(components) < 2:
        raise UsageError(f"modular diagnosability needs at least two components, but {len(components)} "
                         "was given (one component: use the model itself)")
    if specs is None:
        for name, c in zip(names, components):
            if not c.fault_classes():
                raise UsageError(f"component '{name}' marks no fault event; mark events with 'fault: true', "
                                 "override its faults or give one local specification per component")
        specs = [fault_free_spec(c) for c in components]
    if len(specs) != len(components):
        raise UsageError(f"expected one local specification per component, but found {len(specs)} for "
                         f"{len(components)} components")
    for name, c, k in zip(names, components, specs):
        foreign = [e for e in k.events if e not in c.events]
        if foreign:
            raise UsageError(f"the specification of component '{name}' lists "
                             f"{', '.join(repr(e) for e in foreign)}, which the component does not declare; "
                             "a local specification speaks of its component's events only")
    shared = {e for e, k in Counter(e for c in components for e in c.events).items() if k > 1}
    abstractions = [project(c, abstraction_alphabet(c, shared & set(c.events))) for c in components]
    out = []
    for i, (name, c, k) in enumerate(zip(names, components, specs)):
        obs = {e for e, o in zip(c.events, c.observable) if o}
        plant = parallel([c] + [a for j, a in enumerate(abstractions) if j != i], obs, f"{name}-verification")
        out.append(Verification(name, plant, spec_problem(plant, lift(k, plant.events), name),
                                tuple(e for e in plant.events if e in obs), abstractions[i], c))
    return out


def modular_diagnosability(components: list[Automaton], specs: list[Automaton] | None = None,
                           names: list[str] | None = None) -> ModularVerdict:
    """Decide modular diagnosability without building the product of the components.

    Parameters are those of :func:`verifications`; each component's problem is searched by the
    co-verifier with one site (its observable events).

    Returns
    -------
    ModularVerdict
    """
    from .codiagnosability import _lasso_witness, one_site_witness, search_problem, site_bits

    rows, total, memory, failing = [], 0, 0, []
    for v in verifications(components, specs, names):
        name, plant = v.name, v.plant
        bits = site_bits(plant, {name: v.observed})
        found = search_problem(v.problem, bits, 1, plant.n_events, f"component '{name}'", False)
        total += found.states
        memory = max(memory, found.memory)
        ok = found.status == 0
        if not ok:
            failing.append(name)
        rows.append(ComponentVerdict(
            name=name, verdict="diagnosable" if ok else "not-diagnosable", abstraction=list(v.abstraction.events),
            component_states=v.component.n_places, abstraction_states=v.abstraction.n_places,
            verification_states=plant.n_places,
            witness=None if ok else one_site_witness(_lasso_witness(name, found, plant.events, bits, [name]))))
    return ModularVerdict(verdict="not-modular-diagnosable" if failing else "modular-diagnosable",
                          diagnosable=not failing,
                          reason=f"the diagnoser of component{'s' if len(failing) > 1 else ''} "
                                 f"{', '.join(repr(n) for n in failing)} cannot always tell a violation of its "
                                 "local specification from a string that keeps it" if failing else
                                 "every component's diagnoser is certain of every violation of its local "
                                 "specification within a bounded number of events",
                          components=rows, verifier_states=total, memory_bytes=memory)


def component_diagnosers(components: list[Automaton], specs: list[Automaton] | None = None,
                         names: list[str] | None = None, max_states: int = 100_000) -> list:
    """Each component's diagnoser on its verification plant (libFAUDES' ``ModularDiagnoser``): an observer of
    (state, failed) pairs over the component's observable events (:func:`.sites.build_site_diagnoser`).

    Returns
    -------
    list of (Verification, fddcli.des.sites.SiteDiagnoser)
    """
    from .sites import build_site_diagnoser

    return [(v, build_site_diagnoser(v.plant, v.problem, v.name, v.observed, max_states))
            for v in verifications(components, specs, names)]
