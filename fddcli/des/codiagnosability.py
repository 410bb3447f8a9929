"""Co-diagnosability: does some site always learn of a failure? (Moreira, Jesus & Basilio 2011).

Several sites watch one plant, site i observing the events Σ_i.  A failure
is a string that leaves the normal language: for fault events, the strings
of the plant with no event of the fault class; for a specification K (see
:mod:`.language`), the strings of K.  The plant is co-diagnosable when after
every failure, within a bounded number of events, some site has no normal
string with the same projection onto its events — that site is then certain.
As in libFAUDES' ``IsCoDiagnosable``, a failure after which the plant
deadlocks while every site is still confused counts as not co-diagnosable,
and the plant need not be live.  Nor need every cycle be observed: a cycle
no site observes after a failure is a failure no site learns of (the
verifier finds it), one before any failure is harmless.  So, unlike the
central test, this one has no assumption to violate.

:mod:`.coverifier` searches the verifier on the fly; this module builds its
index arrays, bounds its state count before anything is allocated, and turns
what it finds into replayable witnesses: a faulty lasso and, per site, a
normal lasso with the same projection onto that site's events; for a
co-diagnosable plant the detection delay (the smallest K for which the plant
is K-co-diagnosable) and a faulty string that shows K − 1 events do not
suffice.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError, Named, UsageError, did_you_mean
from .automaton import Automaton
from .problem import Problem, fault_parts
from .results import CoWitness, DelayWitness, Lasso, SiteLasso, SiteTrace, SiteVerdict, Verdict, Witness

#: verifier codes beyond this many (|X_N|^k · |T| · |X| · 2) are refused before the search
MAX_CODES = 2**40


def fault_problem(auto: Automaton, fault: str) -> Problem:
    """N = the plant without the events of fault class ``fault``; T: one state, those events leave it."""
    in_class, (spN, dN), (spG, dG), init = fault_parts(auto, fault)
    tT = np.where(in_class, -1, 0).astype(np.int64)
    return Problem(fault, auto.n_places, spN, dN, init, 1, tT, 0, auto.n_places, spG, dG, init)


def failure_problems(auto: Automaton, spec: Automaton | None = None, name: str | None = None) -> list[Problem]:
    """One :class:`Problem` per fault class of ``auto``, or the one of leaving the specification ``spec``."""
    if spec is not None:
        from .language import spec_problem

        return [spec_problem(auto, spec, name)]
    classes = auto.fault_classes()
    if not classes:
        raise UsageError(Named("the model marks no fault event; mark events with 'fault: true' or pass {faults}",
                               "faults"))
    return [fault_problem(auto, c) for c in classes]


def site_bits(auto: Automaton, sites: dict[str, tuple[str, ...]]) -> np.ndarray:
    """Bit i of entry e: site i observes event e (only observable events are observed).

    Raises ``UsageError`` for an unknown event or an event the model marks unobservable.
    """
    if not sites:
        raise UsageError("expected at least one site")
    if len(sites) > 62:
        raise UsageError(f"at most 62 sites are supported, but {len(sites)} were given")
    bits = np.zeros(auto.n_events, np.int64)
    for i, (name, events) in enumerate(sites.items()):
        for e in events:
            if e not in auto.events:
                raise UsageError(f"site '{name}' lists unknown event '{e}'{did_you_mean(e, auto.events)}; the model "
                                 f"declares {', '.join(repr(x) for x in auto.events)}")
            k = auto.events.index(e)
            if not auto.observable[k]:
                raise UsageError(f"site '{name}' lists event '{e}', which the model marks unobservable; a site "
                                 "observes observable events only")
            bits[k] |= 1 << i
    return bits


def code_bound(p: Problem, k: int) -> int:
    """How many verifier codes there are: |X_N|^k · |T| · |X| · 2 (an exact Python integer)."""
    return p.nN ** k * p.nT * p.nG * 2


def _size(n: int) -> str:
    """A byte count as the largest binary unit it fills: '1 GiB', '64 KiB'."""
    unit = max(u for u in range(4) if n >= 1024**u)
    return f"{n / 1024**unit:g} {('bytes', 'KiB', 'MiB', 'GiB')[unit]}"


def _starts(p: Problem, k: int) -> np.ndarray:
    grids = np.meshgrid(*([p.initN] * k), np.array([p.initT]), p.initG, indexing="ij")
    codes = np.zeros(grids[0].size, np.int64)
    for i in range(k):
        codes = codes * p.nN + grids[i].ravel()
    codes = (codes * p.nT + grids[k].ravel()) * p.nG + grids[k + 1].ravel()
    return np.unique(codes * 2)


def _args(p: Problem, k: int, m: int, bits: np.ndarray, what: str):
    """The search's arguments: each copy's moves (:func:`.coverifier.copy_moves`) stacked, then the tracker
    and the plant.  Raises ``DataError`` when the copy moves alone would exceed the memory bound."""
    from .coverifier import MAX_TABLE_BYTES, copy_moves

    sps, ds, off = [], [], 0
    for i in range(k):
        seen = ((bits >> i) & 1).astype(np.bool_)
        sp, d = copy_moves(p.nN, m, p.spN, p.dN, ~seen, seen, MAX_TABLE_BYTES // 8 - off)
        if len(sp) == 0:
            raise DataError(f"the co-diagnosability verifier of {what} has more than {MAX_TABLE_BYTES // 8:,} "
                            f"copy moves (a normal state, an observed event and a state it reaches after "
                            f"unobserved events, over {k} site(s)); use fewer sites or a smaller model")
        sps.append(sp + off)
        ds.append(d)
        off += len(d)
    return (k, m, p.nN, np.stack(sps), np.concatenate(ds), p.nT, p.tT, p.nG, p.spG, p.dG, bits)


def _components(c: int, p: Problem, k: int) -> list:
    """The copies' N-states of verifier code c (the inverse of the mixed radix, without ℓ, s and x)."""
    c = (c >> 1) // p.nG // p.nT
    out = []
    for _ in range(k):
        out.append(c % p.nN)
        c //= p.nN
    return out[::-1]


def _unobserved_run(p: Problem, m: int, bits: np.ndarray, i: int, a: int, ev: int, b: int) -> list:
    """A shortest run of events site i does not observe from N-state a to one whose ``ev`` reaches b."""
    parent, frontier = {a: None}, [a]
    while frontier:
        nxt = []
        for q in frontier:
            if b in p.dN[p.spN[q * m + ev]:p.spN[q * m + ev + 1]].tolist():
                run = []
                while parent[q] is not None:
                    q, e = parent[q]
                    run.append(e)
                return run[::-1]
            for e in range(m):
                if not (int(bits[e]) >> i) & 1:
                    for y in p.dN[p.spN[q * m + e]:p.spN[q * m + e + 1]].tolist():
                        if y not in parent:
                            parent[y] = (q, e)
                            nxt.append(y)
        frontier = nxt
    raise RuntimeError("a copy move without its run of unobserved events")   # copy_moves found one


def _moves(steps: list, p: Problem, k: int, m: int, bits: np.ndarray) -> list:
    """Verifier steps [(target, source, event)] as moves [(who, event)]: before each plant step (who -1)
    every copy that observes its event runs the unobserved events of its copy move alone (who i)."""
    out = []
    for tgt, src, ev in steps:
        a, b = _components(src, p, k), _components(tgt, p, k)
        for i in range(k):
            if (int(bits[ev]) >> i) & 1:
                out += [(i, e) for e in _unobserved_run(p, m, bits, i, a[i], ev, b[i])]
        out.append((-1, ev))
    return out


@dataclass(frozen=True)
class _Found:
    status: int
    states: int
    memory: int
    prefix: list        # [(who, event)]
    cycle: list
    delay: int
    delay_steps: list


def _path(args, starts, target, max_slots, table=None, goal_best=-1) -> np.ndarray:
    from .coverifier import bfs_path

    tab = table if table is not None else np.zeros(0, np.int64)
    return bfs_path(args, np.asarray(starts, np.int64), np.int64(target), max_slots, tab, goal_best)


def _steps(rows) -> list:
    """Verifier rows as steps (target, source, event)."""
    return [(int(r[0]), int(r[2]), int(r[3])) for r in rows]


def _stack_steps(args, codes, cursors) -> list:
    """The steps the search path took: level j left by its successor row cursor - 1."""
    from .coverifier import path_rows

    return _steps(path_rows(args, np.asarray(codes, np.int64), np.asarray(cursors, np.int32)))


def _short_prefix(args, starts, target, states, stack, table=None, goal_best=-1) -> list:
    """A shortest path to ``target`` (see :func:`.coverifier.bfs_path` for ``goal_best``) if a breadth-first
    search finds it within a few times the states the search reached (the witness reads better) and in
    the memory bound, else the search's own path (``stack()``)."""
    from .coverifier import MAX_TABLE_BYTES

    budget = min(1 << max(16, (4 * states).bit_length()), MAX_TABLE_BYTES // 48)
    rows = _path(args, starts, target, budget, table, goal_best)
    return _steps(rows) if len(rows) or target in set(np.asarray(starts).tolist()) else stack()


def search_problem(p: Problem, bits: np.ndarray, k: int, m: int, what: str, want_delay: bool,
                   want_witness: bool = True) -> _Found:
    """One verifier search: the verdict's evidence for failure class ``p`` and the sites in ``bits``."""
    from .coverifier import CYCLE, DEADLOCK, DONE, MAX_TABLE_BYTES, TOO_BIG, best_of, search, successor_rows

    if (bound := code_bound(p, k)) > MAX_CODES:
        raise DataError(f"the co-diagnosability verifier of {what} has up to {bound:,} states "
                        f"({p.nN:,}^{k} normal copies × {p.nT:,} tracker × {p.nG:,} plant states × 2), "
                        f"more than the {MAX_CODES:,} allowed; use fewer sites or a smaller model")
    args = _args(p, k, m, bits, what)
    starts = _starts(p, k)
    # a breadth-first path search keeps 48 bytes a slot (code, parent row, queue entry)
    max_slots = MAX_TABLE_BYTES // 48
    # 4-byte codes when they all fit (8 bytes a table slot), else 8-byte ones
    tab = np.full(2048, -1, np.int32 if bound < 2**31 else np.int64)
    (status, pcodes, pcurs, last, states, dmax, dsrc, dtgt, dcodes, dcurs, tab,
     peak) = search(args, starts, MAX_TABLE_BYTES, tab)
    if status == TOO_BIG:
        raise DataError(f"the co-diagnosability verifier of {what} reached {states:,} states, whose table and "
                        f"search path would exceed {_size(MAX_TABLE_BYTES)} (it has up to "
                        f"{bound:,} states: "
                        f"{p.nN:,}^{k} normal copies × {p.nT:,} × {p.nG:,} × 2); use fewer sites or a smaller model")
    if status != DONE and not want_witness:
        return _Found(status, int(states), int(peak), [], [], -1, [])

    def moves(steps):
        return _moves(steps, p, k, m, bits)

    if status == DEADLOCK:
        prefix = _short_prefix(args, starts, int(last), states, lambda: _stack_steps(args, pcodes, pcurs))
        return _Found(status, int(states), int(peak), moves(prefix), [], -1, [])
    if status == CYCLE:
        v = int(pcodes[-1])
        back = [] if int(last) == v else _steps(_path(args, [int(last)], v, max_slots, tab))
        prefix = _short_prefix(args, starts, v, states, lambda: _stack_steps(args, pcodes[:-1], pcurs[:-1]))
        cycle = _stack_steps(args, pcodes[-1:], pcurs[-1:]) + back
        while prefix and prefix[-1] == cycle[-1]:     # the lasso enters its cycle earlier: rotate it
            cycle = [prefix.pop()] + cycle[:-1]
        return _Found(status, int(states), int(peak), moves(prefix), moves(cycle), -1, [])
    # status is DONE: the whole reachable verifier was searched
    delay_steps: list = []
    if want_delay and dmax >= 0:
        # a shortest string into the failure with the largest count (the search's own one otherwise)
        delay_steps = _short_prefix(args, starts, -2, states, lambda: _stack_steps(args, dcodes, dcurs), tab,
                                    int(dmax))
        u, b = delay_steps[-1][0], int(dmax)
        while b > 0:
            # every step after the failure counts one: a successor whose count is one less
            r = next(r for r in successor_rows(np.int64(u), args) if int(best_of(tab, r[0])) == b - 1)
            delay_steps.append((int(r[0]), u, int(r[3])))
            u, b = int(r[0]), b - 1
    return _Found(status, int(states), int(peak), [], [], int(dmax), moves(delay_steps))


def traces(steps: list, events: tuple, bits: np.ndarray, k: int):
    """The plant's string and each copy's normal string along verifier steps [(who, event)]."""
    plant, copies = [], [[] for _ in range(k)]
    for who, e in steps:
        if who == -1:
            plant.append(events[e])
            for i in range(k):
                if (int(bits[e]) >> i) & 1:
                    copies[i].append(events[e])
        else:
            copies[who].append(events[e])
    return plant, copies


def _observed(trace: list, events: tuple, bits: np.ndarray, i: int) -> list:
    return [e for e in trace if (int(bits[events.index(e)]) >> i) & 1]


def codiagnosability(auto: Automaton, sites: dict[str, tuple[str, ...]], problems: list[Problem] | None = None,
                     *, delay: bool = True, central: bool = False) -> Verdict:
    """Decide co-diagnosability of a crisp automaton for the given sites (Moreira, Jesus & Basilio 2011).

    Parameters
    ----------
    auto : Automaton
        The plant (crisp); its fault classes are the failures unless ``problems`` is given.
    sites : dict of str to tuple of str
        Site name -> the (observable) events it observes.
    problems : list of Problem, optional
        The failure classes to test (:func:`fault_problem` per fault class by default;
        :func:`.language.spec_problem` for a specification).
    delay : bool
        Also compute the detection delay and its witness when co-diagnosable.
    central : bool
        ``sites`` is the one site that observes every observable event: the verdict is then central
        diagnosability ('diagnosable' / 'not-diagnosable', the witness a :class:`~.results.Witness`,
        no per-site verdicts).

    Returns
    -------
    Verdict
        ``sites`` says per site whether it diagnoses every failure by itself; ``delay``
        (co-diagnosable only) is the most events after a failure before some site is
        certain, attained by ``delay_witness``.
    """
    bits = site_bits(auto, sites)
    names = list(sites)
    k = len(names)
    if problems is None:
        problems = failure_problems(auto)
    m = auto.n_events
    per, witness, total, memory, worst, worst_w = {}, None, 0, 0, -1, None
    for p in problems:
        f = search_problem(p, bits, k, m, f"failure '{p.name}'", delay)
        total += f.states
        memory = max(memory, f.memory)
        per[p.name] = "co-diagnosable" if f.status == 0 else "not-co-diagnosable"
        if f.status != 0 and witness is None:
            witness = _lasso_witness(p.name, f, auto.events, bits, names)
        if f.status == 0 and f.delay + 1 > worst:
            worst = f.delay + 1
            worst_w = _delay_witness(p.name, f, auto.events, bits, names) if f.delay >= 0 else None
    rename = {"co-diagnosable": "diagnosable", "not-co-diagnosable": "not-diagnosable"} if central else {}
    extra: dict = {}
    if not central:
        extra["sites"] = {name: SiteVerdict(events=list(sites[name]), alone=_alone(problems, bits, i, m, name))
                          for i, name in enumerate(names)}
    if witness is None and delay:
        extra.update(delay=worst, delay_witness=worst_w)
    if witness is None:
        verdict, how = "co-diagnosable", "after every failure some site is certain within a bounded number of events"
    else:
        verdict = "not-co-diagnosable"
        how = ("the plant deadlocks after failure '{f}' while no site is certain" if not witness.faulty.cycle
               else "an arbitrarily long string after failure '{f}' leaves every site with a normal string of the "
                    "same observation").format(f=witness.fault)
        if central:
            witness = one_site_witness(witness)
    return Verdict(verdict=rename.get(verdict, verdict), diagnosable=witness is None, witness=witness, reason=how,
                   faults={c: rename.get(x, x) for c, x in per.items()}, verifier_states=total, memory_bytes=memory,
                   **extra)


def _alone(problems: list[Problem], bits: np.ndarray, i: int, m: int, name: str) -> str:
    """Whether site ``i`` (bit i of ``bits``) diagnoses every failure by itself."""
    one = np.where((bits >> i) & 1, 1, 0).astype(np.int64)
    ok = all(search_problem(p, one, 1, m, f"failure '{p.name}' at site '{name}'", False, False).status == 0
             for p in problems)
    return "diagnosable" if ok else "not-diagnosable"


def one_site_witness(w: CoWitness) -> Witness:
    """The faulty lasso of a one-site co-witness and the normal lasso that site confuses it with."""
    (s,) = w.sites.values()
    return Witness(fault=w.fault, faulty=w.faulty, normal=s.normal, observation=s.observation)


def _lasso_witness(name: str, f: _Found, events: tuple, bits: np.ndarray, names: list) -> CoWitness:
    k = len(names)
    pf, pc = traces(f.prefix, events, bits, k)
    cf, cc = traces(f.cycle, events, bits, k)
    return CoWitness(fault=name, faulty=Lasso(prefix=pf, cycle=cf),
                     sites={s: SiteLasso(normal=Lasso(prefix=pc[i], cycle=cc[i]),
                                         observation=Lasso(prefix=_observed(pf, events, bits, i),
                                                           cycle=_observed(cf, events, bits, i)))
                            for i, s in enumerate(names)})


def _delay_witness(name: str, f: _Found, events: tuple, bits: np.ndarray, names: list) -> DelayWitness:
    k = len(names)
    plant, copies = traces(f.delay_steps, events, bits, k)
    return DelayWitness(fault=name, faulty=plant, after_fault=f.delay,
                        sites={s: SiteTrace(normal=copies[i], observation=_observed(plant, events, bits, i))
                               for i, s in enumerate(names)})
