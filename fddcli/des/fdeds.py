"""Fuzzy discrete event dynamical systems (eqs 4-9 ... 4-21).

A rule base (a ``kind: fuzzy`` spec, compiled by :mod:`fddcli.compile`) maps
the current event memberships and place memberships to state changes,
Δq = f̃(q, e) (eqs 4-15, 4-16), and the state is integrated
q(t + Δt) = q(t) + f̃(q(t), e(t)) Δt (eq 4-17; or with ``solve_ivp``, eq 4-20),
clipped to [0, 1] after every step.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import Issue, IssueList, SpecError, did_you_mean

if TYPE_CHECKING:
    from ..compile.program import CompiledSystem


@dataclass(frozen=True, eq=False)
class BoundRules:
    """A compiled rule base and where each of its inputs and outputs comes from.

    ``source_kind[k]`` is 0 when rule input k reads event ``source_index[k]``,
    1 when it reads place ``source_index[k]``; output k changes place ``target[k]``.
    """

    program: CompiledSystem
    source_kind: np.ndarray
    source_index: np.ndarray
    target: np.ndarray
    file: str
    system: str

    def rate(self, q: np.ndarray, mu: np.ndarray) -> np.ndarray:
        """State change f̃(q, e) (eq 4-15) for a batch: q (B, n), mu (B, m) -> (B, n)."""
        x = np.where(self.source_kind[None, :] == 0, mu[:, np.minimum(self.source_index, mu.shape[1] - 1)],
                     q[:, np.minimum(self.source_index, q.shape[1] - 1)])
        y = self.program.evaluate(x)
        out = np.zeros_like(q)
        out[:, self.target] = y
        return out


def _pairs(binding) -> list[tuple[str, str]]:
    return [(n, n) for n in binding] if isinstance(binding, list) else list(binding.items())


def _rule_systems(loaded):
    """The path of an ``fdeds`` model's rule spec and its checked systems (SpecError with the rule spec's issues)."""
    from ..compile.check import check_fuzzy
    from ..spec.document import load_spec

    file = loaded.model.rules.file
    base = Path(loaded.file).parent if loaded.file not in ("-", "<stdin>") else Path(".")
    path = Path(file) if Path(file).is_absolute() else base / file
    return path, check_fuzzy(load_spec(path, expected=("fuzzy",), display=str(path)))


def check_rules(loaded, places: list[str], events: list[str]) -> list[Issue]:
    """The issues of an ``fdeds`` model's rule spec (its own first), then of the system it names and of
    the binding of that system's inputs to events and places and its outputs to places (E509, E501, E502)."""
    smap, rules = loaded.smap, loaded.model.rules
    try:
        _, systems = _rule_systems(loaded)
    except SpecError as exc:
        return exc.issues
    issues = IssueList()
    if rules.system is None and len(systems) != 1:
        issues.add("E509", f"'{rules.file}' holds {len(systems)} rule systems "
                   f"({', '.join(repr(s) for s in systems)}); name one with 'rules.system'",
                   smap.key_span(("rules", "file")))
        return issues.issues
    name = next(iter(systems)) if rules.system is None else rules.system
    if name not in systems:
        issues.add("E509", f"unknown rule system '{name}'{did_you_mean(name, systems)} in '{rules.file}'",
                   smap.span(("rules", "system")))
        return issues.issues
    inputs, outputs = [v.name for v in systems[name].system.inputs], [v.name for v in systems[name].system.outputs]
    for var in _unbound(rules, (("events", "E502", events), ("places", "E501", places)), inputs, "input", name,
                        smap, issues):
        issues.add("E509", f"rule input '{var}' is bound to neither an event nor a place; "
                   "list it under 'rules.events' or 'rules.places'", smap.key_span(("rules",)))
    for var in _unbound(rules, (("changes", "E501", places),), outputs, "output", name, smap, issues):
        issues.add("E509", f"rule output '{var}' gives the change of no place; map it under 'rules.changes'",
                   smap.key_span(("rules", "changes")))
    return issues.issues


def _unbound(rules, sections, variables: list[str], role: str, name: str, smap, issues: IssueList) -> list[str]:
    """The ``variables`` (the system's inputs or outputs) that no entry of ``sections`` binds, each
    ``(section, code, names)``; every entry naming no such variable or no such event or place is an issue."""
    bound = set()
    for section, code, names in sections:
        binding = getattr(rules, section)
        for var, target in _pairs(binding):
            where = smap.span(("rules", section, var) if isinstance(binding, dict) else ("rules", section))
            if var not in variables:
                issues.add("E509", f"rule system '{name}' has no {role} '{var}'{did_you_mean(var, variables)}", where)
            elif target not in names:
                issues.add(code, f"unknown {'event' if code == 'E502' else 'place'} '{target}'"
                                 f"{did_you_mean(target, names)}", where)
            else:
                bound.add(var)
    return [v for v in variables if v not in bound]


def bind_rules(loaded, places: list[str], events: list[str]) -> BoundRules:
    """The compiled rule spec of a checked ``fdeds`` model (:func:`check_rules`), its variables bound."""
    from ..compile.program import compile_system

    rules = loaded.model.rules
    path, systems = _rule_systems(loaded)
    name = next(iter(systems)) if rules.system is None else rules.system
    program = compile_system(systems[name])
    inputs, outputs = list(program.input_names), list(program.output_names)
    kind = np.full(len(inputs), -1)
    index = np.zeros(len(inputs), np.int64)
    for section, k, names in (("events", 0, events), ("places", 1, places)):
        for var, target in _pairs(getattr(rules, section)):
            kind[inputs.index(var)] = k
            index[inputs.index(var)] = names.index(target)
    target = np.zeros(len(outputs), np.int64)
    for var, place in _pairs(rules.changes):
        target[outputs.index(var)] = places.index(place)
    return BoundRules(program, kind, index, target, str(path), name)


def integrate(rules: BoundRules, q0: np.ndarray, mu: np.ndarray, dt: float, method: str = "euler",
              first: int = 0) -> np.ndarray:
    """Integrate an FDEDS over piecewise-constant event memberships (eqs 4-17, 4-20).

    Parameters
    ----------
    rules : BoundRules
    q0 : ndarray, shape (B, n)
    mu : ndarray, shape (B, T, m)
        Event memberships, held constant over each step of length ``dt``.
    method : {'euler', 'solve_ivp'}
        Forward Euler (eq 4-17) or scipy's RK45 over each step (eq 4-20).
    first : int
        The number of the steps before ``mu[:, 0]`` (a stream's chunk), for messages.

    Returns
    -------
    ndarray, shape (B, T + 1, n)
        Row 0 is q0; every state is clipped to [0, 1].
    """
    b, t, _ = mu.shape
    n = q0.shape[1]
    out = np.empty((b, t + 1, n))
    out[:, 0] = np.clip(q0, 0.0, 1.0)
    if method == "euler":
        for k in range(t):
            out[:, k + 1] = np.clip(out[:, k] + rules.rate(out[:, k], mu[:, k]) * dt, 0.0, 1.0)
        return out
    from scipy.integrate import solve_ivp

    from ..errors import NumericalError

    for k in range(t):
        u = mu[:, k]

        def f(_t, y, u=u):
            return rules.rate(np.clip(y.reshape(b, n), 0.0, 1.0), u).ravel()

        sol = solve_ivp(f, (0.0, dt), out[:, k].ravel(), rtol=1e-6, atol=1e-9)
        if not sol.success:
            raise NumericalError(f"solve_ivp failed at step {first + k + 1}: {sol.message}")
        out[:, k + 1] = np.clip(sol.y[:, -1].reshape(b, n), 0.0, 1.0)
    return out
