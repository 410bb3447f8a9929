"""Indicator-event diagnosability (I-diagnosability; Sampath, Sengupta, Lafortune, Sinnamohideen & Teneketzis 1995).

A failure need only be diagnosed once an *indicator* event has occurred
after it: the plant is I-diagnosable for fault class F and indicators I when
there is an n such that for every string s ending in an F event and every
continuation t of s that contains an event of I, every continuation u of st
with n or more events leaves no fault-free string with the observation of
stu.  Strings whose failure is never followed by an indicator need never be
diagnosed.

The test is the verifier of :mod:`.coverifier` with one site observing every
observable event: the normal copies run on the plant without F events, and
the plant's tracker has two states, *fault-free* and *failed, no indicator
yet*; an F event moves it to the second, an indicator from the second is the
failure the verifier counts (a cycle of plant steps after it with a normal
string of the same observation, or a deadlock, is not I-diagnosable).

This is libFAUDES' ``IsIndicatorEventDiagnosable(G, FailureTypeMap, report)``
(the three-argument C++ function, whose failure type map carries the
indicator events).  Its two-argument overload, the one the ``faudes`` Python
binding exposes, calls ``IsEventDiagnosable`` and so ignores the indicators
(diag_eventdiagnosis.cpp).  As libFAUDES does, the test requires the plant
to be live, to have no cycle of unobservable events and unobservable fault
events; fdd reports a violation as the verdict 'assumption-violated'.
"""
from __future__ import annotations

import numpy as np

from ..errors import UsageError, did_you_mean
from .automaton import Automaton
from .problem import Problem, fault_parts


def indicator_problem(auto: Automaton, fault: str, indicators: tuple[str, ...]) -> Problem:
    """The verifier's arrays for fault class ``fault`` with indicator events ``indicators``.

    N = the plant without ``fault`` events; T has state 0 (fault-free) and 1 (failed, no indicator yet):
    a fault event takes 0 to 1, an indicator leaves 1 (the failure the verifier counts), every other
    event keeps the state (eq. of I-diagnosability above).
    """
    for e in indicators:
        if e not in auto.events:
            raise UsageError(f"unknown indicator event '{e}'{did_you_mean(e, auto.events)}; the model declares "
                             f"{', '.join(repr(x) for x in auto.events)}")
    in_class, (spN, dN), (spG, dG), init = fault_parts(auto, fault)
    n, m = auto.n_places, auto.n_events
    tT = np.zeros(2 * m, np.int64)
    tT[:m] = np.where(in_class, 1, 0)
    tT[m:] = 1
    tT[m + np.array([auto.events.index(e) for e in indicators], np.int64)] = -1
    return Problem(fault, n, spN, dN, init, 2, tT, 0, n, spG, dG, init)


def indicator_problems(auto: Automaton, indicators: tuple[str, ...]) -> list[Problem]:
    """One :func:`indicator_problem` per fault class of ``auto`` (the same indicators for each); a model
    without fault classes and an empty ``indicators`` are refused by the caller (:func:`fddcli.api.diagnosability`)."""
    return [indicator_problem(auto, c, tuple(indicators)) for c in auto.fault_classes()]
