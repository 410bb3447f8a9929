"""Per-site diagnosers and their online fusion (decentralised diagnosis, protocol 3 of Debouk et al.).

Each site runs its own diagnoser: an observer of the triples (x, s, ℓ) the
plant may be in after the events the site saw — x the plant's state, s the
failure tracker's state (:class:`.codiagnosability.Problem`), ℓ = 1 once the
string has failed.  A site is certain of the failure when every triple has
ℓ = 1.  The fused alarm rises at the first event after which some site is
certain, and names that site; when the plant is co-diagnosable it rises within
the detection delay of every failure.

The diagnoser's states are the sets right after an observed event (as in
Sampath's construction and libFAUDES' ``LanguageDiagnoser``): the
unobservable closure is taken when the next observed event is processed.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError
from .automaton import Automaton
from .diagnoser import explore
from .problem import Problem


class SiteObserver:
    """The estimate of one site, stepped by the events the plant executes (its own observations only)."""

    def __init__(self, problem: Problem, observed: np.ndarray):
        self.p = problem
        self.obs = np.asarray(observed, bool)
        self.m = len(problem.tT) // problem.nT

    def initial(self) -> frozenset:
        return frozenset((int(x), self.p.initT, 0) for x in self.p.initG)

    def _moves(self, x: int, e: int):
        sp, d = self.p.spG, self.p.dG
        return d[sp[x * self.m + e]:sp[x * self.m + e + 1]]

    def closure(self, est: frozenset) -> set:
        """The triples reachable from ``est`` by events the site does not observe."""
        seen, stack = set(est), list(est)
        while stack:
            x, s, lab = stack.pop()
            for e in np.flatnonzero(~self.obs):
                for y in self._moves(x, e):
                    t = self._next(s, lab, e, int(y))
                    if t not in seen:
                        seen.add(t)
                        stack.append(t)
        return seen

    def _next(self, s: int, lab: int, e: int, y: int) -> tuple:
        if lab:
            return (y, 0, 1)
        t = int(self.p.tT[s * self.m + e])
        return (y, 0, 1) if t < 0 else (y, t, 0)

    def step(self, est: frozenset, e: int) -> frozenset:
        """The estimate after the site observes ``e`` (empty: the observation is impossible)."""
        return frozenset(self._next(s, lab, e, int(y)) for x, s, lab in self.closure(est) for y in self._moves(x, e))

    @staticmethod
    def status(est: frozenset) -> str:
        """'normal', 'faulty' (certain) or 'uncertain'."""
        labs = {lab for _, _, lab in est}
        return "faulty" if labs == {1} else ("normal" if labs <= {0} else "uncertain")


@dataclass(frozen=True)
class SiteDiagnoser:
    """One site's diagnoser: estimates (frozensets of (place, tracker state, failed)) and transitions."""

    site: str
    events: tuple[str, ...]
    failure: str
    states: list
    transitions: list            # (from index, event index, to index)

    def as_dict(self, auto: Automaton) -> dict:
        return {"model": auto.name, "site": self.site, "events": list(self.events), "failure": self.failure,
                "initial": 0,
                "states": [{"id": k, "estimate": [{"place": auto.places[x], "failed": bool(lab)}
                                                  for x, _, lab in sorted(est)],
                            "status": SiteObserver.status(est)} for k, est in enumerate(self.states)],
                "transitions": [{"from": f, "event": auto.events[e], "to": t} for f, e, t in self.transitions]}


def observed_mask(auto: Automaton, events) -> np.ndarray:
    return np.array([e in events for e in auto.events])


def build_site_diagnoser(auto: Automaton, problem: Problem, site: str, events, max_states: int = 100_000
                         ) -> SiteDiagnoser:
    """Subset construction over the site's observed events (exponential in the worst case).

    Raises ``UsageError`` beyond ``max_states`` diagnoser states.
    """
    ob = SiteObserver(problem, observed_mask(auto, events))
    init = ob.initial()
    seen_events = [e for e in range(auto.n_events) if ob.obs[e]]

    def moves(state):
        for e in seen_events:
            nxt = ob.step(state, e)
            if nxt:
                yield e, nxt

    states, transitions = explore(init, moves, max_states, f"the diagnoser of site '{site}'")
    return SiteDiagnoser(site, tuple(events), problem.name, states, transitions)


@dataclass(frozen=True)
class Fusion:
    """The fused online verdict over an event sequence.

    ``rows`` per event: (step, event, status per site); ``decided`` the first
    (step, site, failure) at which a site became certain, or None.
    """

    sites: tuple[str, ...]
    rows: list
    decided: tuple | None


def fuse(auto: Automaton, problems: list[Problem], sites: dict[str, tuple[str, ...]], events: list[int]) -> Fusion:
    """Run every site's observer over the plant's events; the alarm rises when any site is certain.

    Parameters
    ----------
    events : list of int
        Event indices the plant executed, in order (each site sees those it observes).
    """
    obs = {s: [SiteObserver(p, observed_mask(auto, ev)) for p in problems] for s, ev in sites.items()}
    est = {s: [o.initial() for o in obs[s]] for s in sites}
    rows, decided = [], None
    for step, e in enumerate(events, start=1):
        status = {}
        for s in sites:
            for j, o in enumerate(obs[s]):
                if o.obs[e]:
                    est[s][j] = o.step(est[s][j], e)
                    if not est[s][j]:     # the true state is always in the estimate
                        raise DataError(f"event '{auto.events[e]}' at step {step} cannot occur in the model after "
                                        "the events before it", auto.name)
            worst = [SiteObserver.status(x) for x in est[s]]
            status[s] = "faulty" if "faulty" in worst else ("uncertain" if "uncertain" in worst else "normal")
            if decided is None and status[s] == "faulty":
                decided = (step, s, problems[worst.index("faulty")].name)
        rows.append((step, auto.events[e], status))
    return Fusion(tuple(sites), rows, decided)
