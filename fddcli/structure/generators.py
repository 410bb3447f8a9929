"""Sequential residual generators of MSO sets under a causality, and the default selection of sets to build.

A generator takes one equation of the set as the residual and computes the unknowns from the others in
the order of their Hall blocks (:func:`generator`); :func:`default_selection` picks, per fault signature,
the set of shortest computation that has one, keeping the isolability the sets give (minimal hitting
sets, :mod:`.selection`). ``fdd structure resgen`` prints them, ``fdd residuals --method structural``
integrates them (:mod:`.residuals`).
"""
from __future__ import annotations

from ..errors import OptionError, did_you_mean


def check_causality(causality: str) -> str:
    """``causality`` when it is 'mixed', 'int' or 'der', else OptionError naming the parameter."""
    from .isolability import CAUSALITIES

    if causality not in CAUSALITIES:
        raise OptionError(f"expected 'mixed', 'int' or 'der', but found '{causality}'"
                          f"{did_you_mean(causality, CAUSALITIES)}", "causality")
    return causality

def generator(s, eqs, causality: str = "int", rank=None):
    """A residual equation and the computation order of the rest of an MSO set, or (None, []).

    The residual equation is the first, in the set's order with output
    equations first, whose removal leaves equations that determine every
    unknown with the causality's edges only: integral causality never
    computes a derivative from its state in a differential constraint (the
    derivative edge), derivative causality never a state from its derivative.
    With ``rank(steps)``, the one of least rank among those (the first of
    equal rank): the numerical residuals rank a generator by the unknowns it
    solves from equations whose Jacobian varies
    (:func:`fddcli.structure.residuals.varying_unknowns`).
    """
    from .dm import dm_parts

    allowed = causal_edges(s, causality)
    order = sorted(eqs, key=lambda e: (not s.equations[e].startswith(("out:", "sensor:")), e))
    best = None, []
    for r in order:
        rest = [e for e in eqs if e != r]
        adj = [allowed[e] for e in rest]
        cols = {x for e in rest for x in s.rows[e]}
        p = dm_parts(adj, cols)
        if p.under_vars or p.over_eqs:
            continue
        steps = []
        for rows, xs in p.blocks:
            names = [s.equations[rest[i]] for i in rows]
            how = "solve"
            codes = {s.rows[rest[i]].get(x) for i in rows for x in xs}
            if any(n.startswith("diff:") for n in names):
                how = "differentiate" if len(rows) == 1 and 3 in codes and causality != "int" else "integrate"
            steps.append((how, [s.unknowns[x] for x in xs], names))
        if rank is None:
            return r, steps
        if best[0] is None or rank(steps) < rank(best[1]):
            best = r, steps
    return best


def has_generator(s, eqs, causality: str = "int", allowed=None) -> bool:
    """Whether :func:`generator` finds a computation order for MSO set ``eqs``: one maximum matching with
    the causality's edges covers every unknown of the set. (Then the equation it leaves unmatched is a
    residual equation whose removal leaves a perfect matching, a just-determined rest; conversely such
    a rest matches every unknown. Every unknown of an MSO set is in the rest whichever equation leaves.)"""
    from .dm import matching

    if allowed is None:
        allowed = causal_edges(s, causality)
    row_match, _ = matching([allowed[e] for e in eqs])
    return sum(m >= 0 for m in row_match) == len({x for e in eqs for x in s.rows[e]})


def causal_edges(s, causality: str = "int") -> list[list[int]]:
    """Each equation's unknowns along the edges the causality allows (integral causality: no derivative
    edge of a differential constraint; derivative causality: no integral edge)."""
    banned = {"int": 3, "der": 2}.get(check_causality(causality))
    return [[x for x, k in row.items() if k != banned] for row in s.rows]


def default_selection(s, doc, causality: str = "int", usable=None, cost=None) -> list[int]:
    """The sets (indices into ``doc.sets``) of a minimal selection keeping the isolability that the sets
    with a generator under the causality give.

    One set per distinct fault signature stands for its class: the hitting sets then range over at most
    2^faults tests, not every set, and any set of a class can stand for it without losing a property.
    It is the class's first set, by fewest equations then number, that has a generator
    (:func:`has_generator`): the shortest computation from the known signals to the residual, so the
    fewest couplings through which a fault reaches it and the fewest integrations noise accumulates in.
    A selected set must also pass ``usable(k)``, when given (a numerical test); a set that fails gives
    its place to the next set of its class, and a class with none left leaves the selection, which is
    then made again. Without ``cost`` the selection is the first smallest hitting set; with it, every
    set of the smallest hitting sets is tested and ``cost(ks)`` (a dict, k -> cost) rates them, and the
    selection is the smallest hitting set of least largest cost (then the first): the generators' worst
    calibrated threshold, so a class whose generator drifts on healthy data is left out where classes
    of steadier generators give the same isolability. (Helicopter: 19,188 sets, 382 signatures, 10 with
    a generator.)
    """
    import numpy as np

    from .isolability import isolability_of_tests
    from .selection import select_tests

    index = {e: i for i, e in enumerate(s.equations)}
    allowed = causal_edges(s, causality)
    classes: dict[tuple, list[int]] = {}
    for k in range(len(doc.sets)):
        classes.setdefault(tuple(doc.fsm[k]), []).append(k)
    members = {sig: iter(k for k in sorted(ks, key=lambda k: (len(doc.sets[k].equations), k))
                         if has_generator(s, [index[e] for e in doc.sets[k].equations], causality, allowed))
               for sig, ks in classes.items()}
    reps = {sig: k for sig, it in members.items() if (k := next(it, None)) is not None}
    ok: dict[int, bool] = {}
    while True:
        order = sorted(reps.values())
        S = np.array([doc.fsm[k] for k in order], dtype=bool).reshape(len(order), len(s.faults))
        picks = select_tests(S, isolability_of_tests(S), S.any(axis=0)) if order else []
        picks = [[order[t] for t in p] for p in picks if len(p) == len(picks[0])][:None if cost else 1]
        chosen = sorted({k for p in picks for k in p})
        for k in chosen:
            if usable is not None and k not in ok:
                ok[k] = usable(k)
        bad = [k for k in chosen if not ok.get(k, True)]
        if not bad:
            if not picks:
                return []
            if cost is None:
                return picks[0]
            c = cost(chosen)
            return min(picks, key=lambda p: max(c[k] for k in p))
        for k in bad:
            sig = tuple(doc.fsm[k])
            nxt = next(members[sig], None)
            if nxt is None:
                del reps[sig]
            else:
                reps[sig] = nxt
