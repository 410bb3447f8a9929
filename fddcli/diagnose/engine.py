"""Recurrent diagnoser kernels: rule form (FDES/FDEDS) and transition-matrix form (FDES).

The diagnosers of section 5.2.3 (eqs 4-8, 4-9) evaluate their rule bases
once per time step with the *current places as rule inputs*, so the state
feeds back and the loop over time cannot be vectorised; it runs compiled.

Rule form.  All rule bases of one diagnoser are merged into one Mamdani
system (their inputs and outputs side by side, rules re-indexed) and lowered
once by :func:`fddcli.compile.lower.lower`; the loop calls the compiler's
numba single-sample kernel ``infer_one`` (``fddcli.compile.kernels``) with an
input vector gathered from the sample's data signals and the current places:

* FDES (eq 4-8): the defuzzified outputs *are* the next places;
* FDEDS (eq 4-9): the outputs are place changes, integrated
  ``q += gain * dq * dt`` (Euler) and clipped to [0, 1].

Transition-matrix form (section 6.2.4, eq 4-1): ``f(e, t) = min(mu_e(t), F_e)``
(for a crisp structure ``F_e`` this is the thesis' "matrix with the event's
membership where a transition exists")
and ``q_{k+1} = max_e (q_k o f(e, t))`` with max-min or max-product
composition.

In both forms the places change only where the detector's gate is open
(section 6.2.1: the detector tells the diagnoser to start).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..compile.ir import RuleBaseIR


@dataclass(frozen=True)
class Binding:
    """One rule base of a diagnoser and where its variables connect.

    Attributes
    ----------
    system : fddcli.spec.fuzzy.System
        The rule base's variables and inference methods (Mamdani).
    rules : tuple of fddcli.rules.ast.Rule
        Rules with every variable and term resolved to its 1-based index.
    inputs : tuple of int
        For each input variable, the signal it reads: ``0 .. n_data-1`` are the
        sample's data signals, ``n_data + p`` is place ``p``.
    outputs : tuple of int
        For each output variable, the place it writes.
    """

    system: object
    rules: tuple
    inputs: tuple[int, ...]
    outputs: tuple[int, ...]


@dataclass(frozen=True, eq=False)
class RuleProgram:
    """The merged, lowered rule bases of one diagnoser (no names left)."""

    ir: RuleBaseIR
    n_data: int
    n_places: int
    input_signal: np.ndarray  # (N,) int64: signal feeding each merged input
    output_place: np.ndarray  # (O,) int64: place written by each merged output


_METHODS = ("type", "and_method", "or_method", "implication", "aggregation", "defuzzification", "resolution")


def merge_problem(bindings: list[Binding], share: bool = True) -> str | None:
    """Why :func:`merge` cannot merge ``bindings`` (the diagnoser's E810), or None: the rule bases must
    share type, inference methods and resolution (one compiled kernel evaluates them all) and, with
    ``share``, outputs that write one place a range."""
    first = bindings[0].system
    for b in bindings[1:]:
        for m in _METHODS:
            if getattr(b.system, m) != getattr(first, m):
                return (f"the rule bases of one diagnoser must share '{m}', but found "
                        f"'{getattr(first, m)}' and '{getattr(b.system, m)}'")
    ranges: dict[int, tuple] = {}
    for b in bindings if share else ():
        for v, place in zip(b.system.outputs, b.outputs):
            if ranges.setdefault(place, tuple(v.range)) != tuple(v.range):
                return (f"outputs writing one place must share a range, but found "
                        f"{list(ranges[place])} and {list(v.range)}")
    return None


def merge(bindings: list[Binding], share: bool = True):
    """Merge bound rule bases into one system and one rule list.

    With ``share`` (FDES), outputs of several rule bases that write the same
    place become one output variable carrying all their terms, so every rule
    concluding on the next value of that place is aggregated before the one
    defuzzification, as in a single Mamdani rule base (section 6.2.3: Tables
    6.2 and 6.3 are "some rules" of the same 127-rule diagnosers whose other
    rules are Appendix B's).  Without it (FDEDS) every output stays its own
    variable: the place changes of several rule bases add (eq 4-9,
    ``dq = sum_b dq_b``).

    The bindings must be mergeable (:func:`merge_problem` finds nothing).

    Returns
    -------
    (System, tuple of Rule, input signals, output places)
    """
    from ..rules.ast import Ref
    from ..spec.fuzzy import System, Variable

    first = bindings[0].system
    inputs, rules, sig = [], [], []
    out_of_place: dict[int, int] = {}  # place -> merged output index
    out_terms: list[list] = []
    out_meta: list[tuple] = []  # (name, range)
    for k, b in enumerate(bindings):
        in0 = len(inputs)
        inputs += [Variable(name=f"b{k}_{v.name}", range=v.range, terms=v.terms) for v in b.system.inputs]
        sig += list(b.inputs)
        where = []  # per output of b: (merged output index, term offset)
        for v, place in zip(b.system.outputs, b.outputs):
            o = out_of_place.get(place) if share else None
            if o is None:
                o = len(out_terms)
                out_of_place[place if share else o] = o
                out_terms.append([])
                out_meta.append((f"b{k}_{v.name}", v.range))
            where.append((o, len(out_terms[o])))
            out_terms[o] += list(v.terms)
        for r in b.rules:
            ant = tuple(p.__class__(Ref(None, p.variable.index + in0), p.term, p.hedges) for p in r.antecedent)
            con = tuple(p.__class__(Ref(None, where[p.variable.index - 1][0] + 1),
                                    Ref(p.term.name, p.term.index + where[p.variable.index - 1][1]), p.hedges)
                        for p in r.consequent)
            rules.append(r.with_(antecedent=ant, consequent=con))
    # terms renamed t<k>_<name>, so that terms of merged outputs never clash by name
    outputs = [Variable(name=n, range=rg, terms=[t.model_copy(update={"name": f"t{k}_{t.name}"})
                                                 for k, t in enumerate(ts)]) for (n, rg), ts in zip(out_meta, out_terms)]
    places = [place for b in bindings for place in b.outputs] if not share else \
        sorted(out_of_place, key=out_of_place.get)
    merged = System(type=first.type, and_method=first.and_method, or_method=first.or_method,
                    implication=first.implication, aggregation=first.aggregation,
                    defuzzification=first.defuzzification, resolution=first.resolution,
                    inputs=inputs, outputs=outputs, rules=[])
    return merged, tuple(rules), np.asarray(sig, np.int64), np.asarray(places, np.int64)


def lower_rules(bindings: list[Binding], n_data: int, n_places: int, share: bool = True) -> RuleProgram:
    """Merge and lower a diagnoser's mergeable rule bases (see :func:`merge`; ``share``: FDES, False: FDEDS)."""
    from ..compile.lower import lower

    system, rules, sig, places = merge(bindings, share)
    return RuleProgram(lower(system, rules), n_data, n_places, sig, places)


def _kernel(name: str):
    """The compiled loop ``run_rules`` (imports numba on first use)."""
    from . import loops

    return getattr(loops, name)


def _batched(a: np.ndarray, ndim: int) -> np.ndarray:
    return a[None] if a.ndim == ndim else a


def run_rule_program(program: RuleProgram, data, gate, dt, q0, dynamic: bool, gain=None) -> np.ndarray:
    """Run the rule-form diagnoser recurrently (FDES eq 4-8, FDEDS eq 4-9).

    Parameters
    ----------
    program : RuleProgram
    data : (T, D) or (B, T, D) float64
        Data signals per sample (normalised residuals, event memberships, ...).
    gate : (T,) or (B, T) bool
        Detector output; the places change only where it is true.
    dt : (T,) or (B, T) float64
        Time since the previous sample (used by FDEDS).
    q0 : (P,) float64
        Initial places.
    dynamic : bool
        False: FDES (outputs are the next places); true: FDEDS (outputs are rates).
    gain : (P,) float64, optional
        FDEDS rate gain per place (default 1).

    Returns
    -------
    (T, P) or (B, T, P) float64
        Places after each sample.
    """
    from ..compile import scalar

    data = np.asarray(data, np.float64)
    single = data.ndim == 2
    g = np.ones(program.n_places) if gain is None else np.asarray(gain, np.float64)
    args = (np.ascontiguousarray(_batched(data, 2)), np.ascontiguousarray(_batched(np.asarray(gate, np.bool_), 1)),
            np.ascontiguousarray(_batched(np.asarray(dt, np.float64), 1)), np.asarray(q0, np.float64),
            bool(dynamic), g, program.input_signal, program.output_place)
    if scalar.affordable(program.ir, args[0].shape[0] * args[0].shape[1]):  # a short run: no numba, same bits
        hist = scalar.run_rules(*args, program.ir)
    else:
        hist = _kernel("run_rules")(*args, (program.ir.workspace(), program.ir.arrays()))
    return hist[0] if single else hist


def run_transition_matrices(events, gate, q0, matrices, composition: str = "max-min") -> np.ndarray:
    """Run the transition-matrix FDES diagnoser (section 6.2.4): q' = max_e q ∘ T(mu_e, F_e).

    The one FDES kernel, :func:`fddcli.des.evolve.evolve` (Example 4.5), that
    ``fdd des run`` uses too: T is the composition's t-norm (min for max-min,
    the product for max-product), so under max-product a fractional F_e[i, j]
    weighs q_i * mu_e * F_e[i, j] (see docs/diagnose.md). A sample with the
    gate closed applies the identity (an extra event of membership 1 whose
    matrix is I), which holds the state under either composition.

    Parameters
    ----------
    events : (T, E) or (B, T, E) float64
        Event memberships per sample.
    gate : (T,) or (B, T) bool
    q0 : (P,) float64
    matrices : (E, P, P) float64
        ``F_e[i, j]``: degree of the transition from place i to place j under event e.
    composition : {"max-min", "max-product"}

    Returns
    -------
    (T, P) or (B, T, P) float64
        The state after each sample.
    """
    from ..des.evolve import evolve

    events = np.asarray(events, np.float64)
    single = events.ndim == 2
    mu = _batched(events, 2)
    open_ = _batched(np.asarray(gate, np.bool_), 1)
    B, T, E = mu.shape
    P = np.shape(q0)[0]
    structure = np.concatenate([np.asarray(matrices, np.float64), np.eye(P)[None]])
    held = np.concatenate([np.where(open_[..., None], mu, 0.0), (~open_)[..., None].astype(np.float64)], axis=2)
    q = np.broadcast_to(np.asarray(q0, np.float64), (B, P))
    hist = evolve(structure, q, held, composition)[:, 1:]
    return hist[0] if single else hist


__all__ = ["Binding", "RuleProgram", "lower_rules", "merge", "run_rule_program", "run_transition_matrices"]
