"""The structural model of a plant spec: equations, unknowns, known signals and faults as a bipartite graph.

One equation per state (``dyn:x``: ẋ = f(x, u, θ)), per measured or
unmeasured output (``out:y``), per differential constraint (``diff:x``: ẋ =
d/dt x, or x⁺ = shift of x for a discrete model), per definition that depends
on signals or faults (``def:d``), per faulty actuator (``act:u``: the applied
input ũ = u ∘ f, eqs 1-2 and the stuck model), per fault that enters several
equations (``fault:f``: an intermediate unknown ``effect:f`` carries it, so
that decoupling the fault means leaving out one equation), and for networks
per pipe segment (``pipe:k``, eq 3-12) and node balance (``node:i``, eq 3-13)
of the fault model of Figure 3.39.

Edges come from the free symbols of each expression tree; an edge whose
partial derivative is zero at the spec's parameters (at every one of a few
seeded sample points of the signals) is left out — ``(1 - gamma)*k*v`` with
``gamma: 1`` does not contain ``v`` — and so is a zero entry of a state-space
matrix. Parameters and definitions of parameters only are constants.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import IssueList, Span

#: sample points at which a symbolic partial derivative is evaluated (seeded: the structure is deterministic)
SAMPLES = 6


@dataclass(frozen=True)
class Structure:
    """A structural model: the incidence of unknowns, known signals and faults in named equations.

    ``rows[e]`` maps each unknown's index to its edge code (1; in a
    differential constraint 3 on the derivative and 2 on the integrated
    unknown, faultdiagnosistoolbox's codes); ``known_rows[e]`` and
    ``fault_rows[e]`` hold the known signals and faults of equation ``e``.
    ``candidates`` are the unknowns a new sensor may measure; ``spans`` the
    position in the spec that each equation comes from.
    """

    name: str
    equations: tuple[str, ...]
    unknowns: tuple[str, ...]
    known: tuple[str, ...]
    faults: tuple[str, ...]
    rows: tuple[dict, ...]
    known_rows: tuple[frozenset, ...]
    fault_rows: tuple[frozenset, ...]
    candidates: tuple[str, ...] = ()
    spans: dict = field(default_factory=dict, compare=False)
    file: str = ""

    @property
    def X(self) -> np.ndarray:
        """Incidence of unknowns, shape (equations, unknowns), codes 0-3."""
        out = np.zeros((len(self.equations), len(self.unknowns)), dtype=np.int64)
        for e, row in enumerate(self.rows):
            for x, k in row.items():
                out[e, x] = k
        return out

    @property
    def Z(self) -> np.ndarray:
        """Incidence of known signals, shape (equations, known), 0/1."""
        return self._matrix(self.known_rows, len(self.known))

    @property
    def F(self) -> np.ndarray:
        """Incidence of faults, shape (equations, faults), 0/1."""
        return self._matrix(self.fault_rows, len(self.faults))

    def _matrix(self, rows, n) -> np.ndarray:
        out = np.zeros((len(self.equations), n), dtype=np.int64)
        for e, row in enumerate(rows):
            out[e, sorted(row)] = 1
        return out

    def fault_equations(self, f: int) -> tuple[int, ...]:
        """The equations fault ``f`` enters."""
        return tuple(e for e, row in enumerate(self.fault_rows) if f in row)

    def with_sensors(self, measured: list[str], faulty: bool = False) -> "Structure":
        """The structure with one new sensor equation ``sensor:x`` (known ``y:x``) per entry of ``measured``.

        A repeated unknown gets a second sensor (``sensor:x#2``); ``faulty``
        gives each new sensor its own fault ``f:x``.
        """
        eqs, known, faults = list(self.equations), list(self.known), list(self.faults)
        rows, krows, frows = list(self.rows), list(self.known_rows), list(self.fault_rows)
        for x in measured:
            i = self.unknowns.index(x)
            tag = x if f"sensor:{x}" not in eqs else f"{x}#{sum(e.startswith(f'sensor:{x}') for e in eqs) + 1}"
            eqs.append(f"sensor:{tag}")
            known.append(f"y:{tag}")
            rows.append({i: 1})
            krows.append(frozenset({len(known) - 1}))
            if faulty:
                faults.append(f"f:{tag}")
                frows.append(frozenset({len(faults) - 1}))
            else:
                frows.append(frozenset())
        return replace(self, equations=tuple(eqs), known=tuple(known), faults=tuple(faults), rows=tuple(rows),
                       known_rows=tuple(krows), fault_rows=tuple(frows))


def from_matrices(X, F, Z=None, *, name: str = "model", unknowns=None, faults=None, known=None,
                  equations=None) -> Structure:
    """A structure from incidence matrices (faultdiagnosistoolbox's ``MatrixStruc`` form; tests, bench)."""
    X = np.asarray(X, dtype=np.int64)
    ne, nx = X.shape
    F = np.zeros((ne, 0), dtype=np.int64) if F is None else np.asarray(F, dtype=np.int64).reshape(ne, -1)
    Z = np.zeros((ne, 0), dtype=np.int64) if Z is None else np.asarray(Z, dtype=np.int64).reshape(ne, -1)
    return Structure(
        name=name, equations=tuple(equations or (f"e{i + 1}" for i in range(ne))),
        unknowns=tuple(unknowns or (f"x{i + 1}" for i in range(nx))),
        known=tuple(known or (f"z{i + 1}" for i in range(Z.shape[1]))),
        faults=tuple(faults or (f"f{i + 1}" for i in range(F.shape[1]))),
        rows=tuple({int(x): int(X[e, x]) for x in np.flatnonzero(X[e])} for e in range(ne)),
        known_rows=tuple(frozenset(int(z) for z in np.flatnonzero(Z[e])) for e in range(ne)),
        fault_rows=tuple(frozenset(int(f) for f in np.flatnonzero(F[e])) for e in range(ne)),
        candidates=tuple(unknowns or (f"x{i + 1}" for i in range(nx))))


class _Builder:
    """Collects equations with named unknowns, known signals and faults, then numbers them."""

    def __init__(self):
        self.eqs: list[tuple[str, dict, set, set, Span | None]] = []

    def add(self, name: str, unknowns: dict, known=(), faults=(), span: Span | None = None) -> None:
        self.eqs.append((name, dict(unknowns), set(known), set(faults), span))

    def build(self, name, unknown_order, known_order, fault_order, candidates, file, fault_spans) -> Structure:
        issues = IssueList()
        used = {f for _, _, _, fs, _ in self.eqs for f in fs}
        for f in fault_order:
            if f not in used:
                issues.add("E630", f"fault '{f}' enters no equation of the plant (its every partial derivative is "
                                   "zero at the spec's parameters, or nothing names it); write it into an "
                                   "equation or remove it", fault_spans.get(f))
        issues.raise_if_any()
        # a fault in several equations gets an intermediate unknown and one fault equation (effect:f = f)
        multi = [f for f in fault_order if sum(f in fs for _, _, _, fs, _ in self.eqs) > 1]
        eqs = list(self.eqs)
        unknown_order = list(unknown_order)
        for f in multi:
            v = f"effect:{f}"
            unknown_order.append(v)
            eqs = [(n, {**u, v: 1} if f in fs else u, k, fs - {f}, s) for n, u, k, fs, s in eqs]
            eqs.append((f"fault:{f}", {v: 1}, set(), {f}, fault_spans.get(f)))
        ui = {u: i for i, u in enumerate(unknown_order)}
        ki = {k: i for i, k in enumerate(known_order)}
        fi = {f: i for i, f in enumerate(fault_order)}
        return Structure(
            name=name, equations=tuple(n for n, *_ in eqs), unknowns=tuple(unknown_order),
            known=tuple(known_order), faults=tuple(fault_order),
            rows=tuple({ui[u]: c for u, c in sorted(us.items(), key=lambda p: ui[p[0]])} for _, us, *_ in eqs),
            known_rows=tuple(frozenset(ki[k] for k in ks) for _, _, ks, _, _ in eqs),
            fault_rows=tuple(frozenset(fi[f] for f in fs) for _, _, _, fs, _ in eqs),
            candidates=tuple(candidates), spans={n: s for n, *_, s in eqs if s is not None}, file=file)


def structure_of(spec, plant, smap) -> Structure:
    """The structural model of a checked plant spec (``spec`` the validated PlantSpec, ``plant`` its build).

    Raises
    ------
    SpecError
        E630 when a fault enters no equation.
    """
    fault_spans = {f: smap.key_span(("faults", f)) for f in spec.faults}
    if spec.type == "network":
        return _network(spec, plant, smap, fault_spans)
    b = _Builder()
    states = list(plant.states)
    discrete = plant.dt is not None
    dname = {s: f"{s}+" if discrete else f"{s}'" for s in states}
    applied = {}
    for fname, f in spec.faults.items():
        if f.kind in ("actuator", "stuck"):
            applied.setdefault(f.input, []).append(fname)
    signal = {u: (f"applied:{u}" if u in applied else u) for u in plant.inputs}
    measured = set(plant.measured)
    unmeasured = [o for o in plant.outputs if o not in measured]
    unknowns = states + [dname[s] for s in states]
    if spec.type == "ode":
        extra = _ode(spec, plant, smap, b, dname, signal, measured)
    else:
        extra = _state_space(spec, plant, smap, b, dname, signal, measured)
    unknowns += extra + unmeasured
    for s in states:
        b.add(f"diff:{s}", {dname[s]: 3, s: 2}, span=smap.key_span(("states", s)))
    for u, fs in applied.items():
        b.add(f"act:{u}", {f"applied:{u}": 1}, [u], fs, smap.key_span(("inputs", u)))
        unknowns.append(f"applied:{u}")
    for fname, f in spec.faults.items():
        if f.kind == "sensor":
            _add_fault(b, f"out:{f.output}", fname)
        elif f.kind == "additive":
            for key, prefix in (("states", "dyn"), ("outputs", "out")):
                for target, gain in (getattr(f, key) or {}).items():
                    if gain != 0:
                        _add_fault(b, f"{prefix}:{target}", fname)
    known = list(plant.inputs) + [o for o in plant.outputs if o in measured]
    return b.build(plant.name, unknowns, known, list(spec.faults), states + unmeasured, smap.file, fault_spans)


def _add_fault(b: _Builder, eq: str, fault: str) -> None:
    for i, (n, u, k, fs, s) in enumerate(b.eqs):
        if n == eq:
            b.eqs[i] = (n, u, k, fs | {fault}, s)


def _ode(spec, plant, smap, b: _Builder, dname, signal, measured) -> list[str]:
    """Equations of an ``ode`` plant; returns the unknowns it adds (the definitions of signals or faults)."""
    from ..estimate.symbolic import diff
    from .. import expr as E

    component = [f for f, d in spec.faults.items() if d.kind == "component"]
    params = dict(spec.parameters)
    trees = {("definitions", n): E.parse(t) for n, t in spec.definitions.items()}
    trees.update({("equations", s): E.parse(spec.equations[s]) for s in plant.states})
    trees.update({("outputs", o): E.parse(d.expr) for o, d in spec.outputs.items()})
    signals = set(plant.states) | set(plant.inputs) | set(component)
    variable_defs: list[str] = []
    for n in spec.definitions:
        if any(m.id in signals or m.id in variable_defs for m in E.names(trees[("definitions", n)])):
            variable_defs.append(n)
    # seeded sample points: positive values around each signal's nominal magnitude
    rng = np.random.default_rng(0)
    scale = {**{s: abs(x) for s, x in zip(plant.states, plant.x0)}, **{u: abs(x) for u, x in zip(plant.inputs, plant.u0)},
             **{f: abs(spec.faults[f].nominal or 0.0) for f in component}}
    envs = []
    for _ in range(SAMPLES):
        env = {**params, "t": float(rng.uniform(0.1, 1.0)), "pi": math.pi}
        for s in sorted(scale):
            env[s] = max(scale[s], 1.0) * float(rng.uniform(0.5, 1.5))
        for f in component:
            env[f] = max(scale[f], 1.0) * float(rng.uniform(0.05, 0.3))
        for n in spec.definitions:
            env[n] = _value(trees[("definitions", n)], env)
        envs.append(env)
    varset = set(variable_defs)

    def edges(tree) -> tuple[dict, set, set]:
        unknown, known, faults = {}, set(), set()
        for name in sorted({m.id for m in E.names(tree)}):
            if not (name in signals or name in varset) or not _nonzero(diff(tree, name, {}), envs):
                continue
            if name in component:
                faults.add(name)
            elif name in plant.inputs:
                if signal[name] == name:
                    known.add(name)
                else:
                    unknown[signal[name]] = 1
            else:
                unknown[name] = 1
        return unknown, known, faults

    for s in plant.states:
        u, k, f = edges(trees[("equations", s)])
        b.add(f"dyn:{s}", {dname[s]: 1, **u}, k, f, smap.key_span(("equations", s)))
    for o in spec.outputs:
        u, k, f = edges(trees[("outputs", o)])
        if o not in measured:
            u = {**u, o: 1}
        b.add(f"out:{o}", u, k | ({o} if o in measured else set()), f, smap.key_span(("outputs", o)))
    for n in variable_defs:
        u, k, f = edges(trees[("definitions", n)])
        b.add(f"def:{n}", {n: 1, **u}, k, f, smap.key_span(("definitions", n)))
    return variable_defs


def _value(tree, env) -> float:
    from .. import expr as E

    try:
        v = E.evaluate(tree, env)
    except (ArithmeticError, ValueError, KeyError, TypeError):
        return math.nan
    return v if math.isfinite(v) else math.nan


def _nonzero(tree, envs) -> bool:
    """Whether a partial derivative is nonzero somewhere among the sample points (kept if never finite)."""
    from .. import expr as E

    if isinstance(tree, E.Num):
        return tree.value != 0.0
    values = [_value(tree, env) for env in envs]
    finite = [v for v in values if not math.isnan(v)]
    return not finite or any(v != 0.0 for v in finite)


def _state_space(spec, plant, smap, b: _Builder, dname, signal, measured) -> list[str]:
    """Equations of a ``state_space`` plant from the nonzero entries of A, B, C, D and their parameter faults."""
    M, dM = plant.matrices, plant.dmatrices
    pf = [f for f, d in spec.faults.items() if d.kind == "parameter"]
    states, inputs = plant.states, plant.inputs

    def row(x, u, r, first):  # the edges of row r of the matrices x (states) and u (inputs)
        unknown = {**first, **{states[c]: 1 for c in np.flatnonzero(M[x][r])}}
        unknown.update({signal[inputs[c]]: 1 for c in np.flatnonzero(M[u][r]) if signal[inputs[c]] != inputs[c]})
        known = {inputs[c] for c in np.flatnonzero(M[u][r]) if signal[inputs[c]] == inputs[c]}
        return unknown, known, {pf[i] for i in range(len(pf)) if np.any(dM[x][i, r]) or np.any(dM[u][i, r])}

    for r, s in enumerate(states):
        b.add(f"dyn:{s}", *row("A", "B", r, {dname[s]: 1}), smap.span(("matrices", "A")))
    for r, o in enumerate(plant.outputs):
        u, k, f = row("C", "D", r, {})
        if o in measured:
            k.add(o)
        else:
            u[o] = 1
        span = smap.key_span(("outputs", o)) if o in spec.outputs else smap.span(("matrices", "C"))
        b.add(f"out:{o}", u, k, f, span)
    return []


def _network(spec, plant, smap, fault_spans) -> Structure:
    """Equations of the fault model of a gas network (Figure 3.39): pipe segments, node balances, sensors."""
    from .static import measures

    info = plant.network_spec
    net = plant.network
    base = info.base
    supplies = set(info.supplies)
    b = _Builder()
    unknowns = [f"P:{n}" for n in net.nodes]
    unknowns += [f"q:{p}" for p in net.pipes] + [f"Qs:{base.nodes[i]}" for i in info.supplies]
    for k, p in enumerate(net.pipes):
        b.add(f"pipe:{p}", {f"q:{p}": 1, f"P:{net.nodes[net.src[k]]}": 1, f"P:{net.nodes[net.dst[k]]}": 1}, (), (),
              smap.span(("network", "pipes", base.pipes[k // 2])))
    for i in info.supplies:  # a supply holds its node at the supply pressure, an input
        n = net.nodes[i]
        b.add(f"supply:{n}", {f"P:{n}": 1}, {f"Ps_{n}"}, (), smap.span(("network", "nodes", n)))
    leaks = {}
    for f, k in zip(spec.faults, info.leak_pipe):
        leaks.setdefault(int(info.mid[k]), []).append(f)
    for i, n in enumerate(net.nodes):
        u = {f"q:{net.pipes[k]}": 1 for k in range(len(net.pipes)) if net.src[k] == i or net.dst[k] == i}
        kn = set()
        if i in supplies:
            u[f"Qs:{n}"] = 1
        elif i < len(base.nodes):
            kn.add(f"Q_{n}")
        span = smap.span(("network", "nodes", n)) if i < len(base.nodes) else \
            smap.span(("network", "pipes", base.pipes[i - len(base.nodes)]))
        b.add(f"node:{n}", u, kn, leaks.get(i, ()), span)
    for o in plant.outputs:
        b.add(f"out:{o}", {measures(o): 1}, {o}, (), smap.span(("network",)))
    candidates = [u for u in unknowns if u.startswith(("P:", "q:"))]
    return b.build(plant.name, unknowns, list(plant.inputs) + list(plant.outputs), list(spec.faults), candidates,
                   smap.file, fault_spans)


def load_structure(path, display: str | None = None) -> Structure:
    """Load, check and build a plant spec and return its structure (SpecError on a bad spec, exit 3)."""
    from ..plants.build import build
    from ..spec.document import load_spec

    loaded = load_spec(path, expected=("plant",), display=display)
    plant = build(loaded.model, loaded.smap)
    return structure_of(loaded.model, plant, loaded.smap)
