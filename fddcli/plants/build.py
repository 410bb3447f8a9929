"""Check a ``kind: plant`` spec and build the :class:`~fddcli.plants.core.Plant`.

All issues of a file are collected (E6xx) before :class:`SpecError` is raised:

E601 expression syntax · E602 undeclared name · E603 unknown function or arity ·
E604 forbidden construct (attribute, index, string) · E605 too deep/long ·
E606 constant subexpression with no finite value ·
E610 matrix shape · E611 duplicate or invalid name · E612 missing section · E613 no equilibrium ·
E620 fault model reference · E621 scenario reference · E622 time profile ·
E623 noise σ · E624 controller · E625 network.
"""
from __future__ import annotations

import re

import numpy as np

from ..errors import Issue, IssueList, Span, SpecError, did_you_mean
from .faults import Fault
from ..spec.loader import SourceMap
from ..spec.plant import PlantSpec
from .. import expr as E
from .checks import check_scenarios
from .core import Loop, Plant

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
RESERVED = {"t"} | set(E.FUNCTIONS)


def _expr_span(smap: SourceMap, path: tuple, text: str, offset: int) -> Span:
    line = text.count("\n", 0, offset)
    col = offset - (text.rfind("\n", 0, offset) + 1)
    return smap.string_span(path, col, line)


def _parse(text: str, path: tuple, smap: SourceMap, issues: IssueList, declared) -> E.Node | None:
    try:
        tree = E.parse(text)
    except E.ExprError as exc:
        issues.add(exc.code, exc.message, _expr_span(smap, path, text, exc.offset))
        return None
    for err in E.check_names(tree, declared) + E.constant_errors(tree):
        issues.add(err.code, err.message, _expr_span(smap, path, text, err.offset))
    return tree


def _names_ok(spec: PlantSpec, smap: SourceMap, issues: IssueList) -> None:
    seen: dict[str, str] = {}
    groups = [("parameters", spec.parameters), ("definitions", spec.definitions), ("states", spec.states),
              ("inputs", spec.inputs), ("outputs", spec.outputs), ("faults", spec.faults)]
    for group, decl in groups:
        for name in decl:
            where = smap.key_span((group, name))
            if not _IDENT.match(name):
                issues.add("E611", f"'{name}' is not a valid name; expected letters, digits and '_', "
                                   "not starting with a digit", where)
            elif name in RESERVED:
                issues.add("E611", f"'{name}' is reserved (time or a function name); choose another name", where)
            elif name in seen:
                issues.add("E611", f"'{name}' is declared twice, in '{seen[name]}' and in '{group}'", where)
            else:
                seen[name] = group


def _array(rows) -> np.ndarray:
    rows = [list(r) for r in rows]
    return np.array(rows, dtype=float).reshape(len(rows), len(rows[0]) if rows else 0)


def _matrix_ok(rows, name: str, shape: tuple[int | None, int | None], smap: SourceMap, issues: IssueList):
    """The shape of matrix ``name`` when its rows are even, of ``shape`` and finite, else None (E610)."""
    path = ("matrices", name)
    if len({len(r) for r in rows}) > 1:
        issues.add("E610", f"matrix '{name}' has rows of different lengths {sorted({len(r) for r in rows})}",
                   smap.span(path))
        return None
    arr = _array(rows)
    want_r, want_c = shape
    if (want_r is not None and arr.shape[0] != want_r) or (want_c is not None and arr.shape[1] != want_c):
        exp = f"{want_r if want_r is not None else 'any'}×{want_c if want_c is not None else 'any'}"
        issues.add("E610", f"matrix '{name}' must be {exp}, but found {arr.shape[0]}×{arr.shape[1]}",
                   smap.span(path))
        return None
    if not np.all(np.isfinite(arr)):
        issues.add("E610", f"matrix '{name}' must hold finite numbers", smap.span(path))
        return None
    return arr.shape


def _param_names(spec: PlantSpec) -> tuple[str, ...]:
    """The parameters, then the component and parameter faults (nominally 0)."""
    return tuple(spec.parameters) + tuple(k for k, f in spec.faults.items() if f.kind in ("component", "parameter"))


def build(spec: PlantSpec, smap: SourceMap) -> Plant:
    """Check ``spec`` (:func:`check_plant`, every issue collected) and lower it (:func:`lower_plant`)."""
    issues, plant = _check(spec, smap)
    if issues:
        raise SpecError(issues)
    return plant if plant is not None else lower_plant(spec)


def check_plant(spec: PlantSpec, smap: SourceMap) -> list[Issue]:
    """Every issue of a validated plant spec (E6xx, E204), in the order the sections are read.

    An ``initial: equilibrium`` plant is lowered once its spec has no other
    issue, to look for the equilibrium (E613).
    """
    return _check(spec, smap)[0]


def _check(spec: PlantSpec, smap: SourceMap) -> tuple[list[Issue], Plant | None]:
    """:func:`check_plant`'s issues, and the plant it lowered to find the equilibrium (else None),
    started there: :func:`build` returns it rather than lowering and solving a second time."""
    issues = IssueList()
    _names_ok(spec, smap, issues)
    if spec.type == "network":
        from .network_build import check_network

        check_network(spec, smap, issues)
        return issues.issues, None
    states, inputs = tuple(spec.states), tuple(spec.inputs)
    if not states:
        issues.add("E612", "a plant needs at least one state in 'states'", smap.span(()))
    shapes = None
    outputs: tuple[str, ...] = tuple(spec.outputs)
    if spec.type == "ode":
        _check_ode(spec, smap, issues, states, inputs, _param_names(spec))
    else:
        shapes, outputs = _check_ss(spec, smap, issues, len(states), len(inputs))
    _check_faults(spec, smap, issues, inputs, outputs, shapes)
    loops = _check_loops(spec.controllers, ("controllers",), smap, issues, inputs, outputs)
    for sname, sc in spec.scenarios.items():
        if sc.controllers is not None:
            _check_loops(sc.controllers, ("scenarios", sname, "controllers"), smap, issues, inputs, outputs)
    check_scenarios(spec, smap, issues, inputs, outputs, states, {c.input for c in loops})
    if spec.solver.rtol <= 0 or spec.solver.atol <= 0:
        issues.add("E204", "solver tolerances must be positive", smap.span(("solver",)))
    if issues.issues or spec.initial != "equilibrium":
        return issues.issues, None
    plant = _plant(spec)
    if plant.x0 is None:
        issues.add("E613", "no equilibrium found from the declared initial state at the nominal inputs; "
                           "set 'initial: declared' or give a closer initial state", smap.span(("initial",)))
        return issues.issues, None
    return issues.issues, plant


def lower_plant(spec: PlantSpec) -> Plant:
    """The :class:`Plant` of a checked spec (:func:`check_plant` found no issue), started at its
    equilibrium when it asks for one."""
    if spec.type == "network":
        from .network_build import lower_network

        return lower_network(spec)
    return _plant(spec)


def _plant(spec: PlantSpec) -> Plant:
    """The plant of a checked ode or state-space spec, at its declared initial state or at its
    equilibrium (None where none is found) when it asks for one."""
    states, inputs = tuple(spec.states), tuple(spec.inputs)
    param_names = _param_names(spec)
    params = np.array([*spec.parameters.values(), *([0.0] * (len(param_names) - len(spec.parameters)))],
                      dtype=float)
    matrices = dmatrices = None
    outputs: tuple[str, ...] = tuple(spec.outputs)
    if spec.type == "ode":
        rhs, output = _lower_ode(spec, states, inputs, param_names)
    else:
        matrices, outputs = _lower_ss(spec, len(states), len(inputs))
    faults = _lower_faults(spec, states, inputs, outputs, param_names)
    if matrices is not None:
        dmatrices = _parameter_deltas(spec, faults, matrices)
        rhs, output = _ss_functions(matrices, dmatrices, faults)
    measured = tuple(o for o in outputs if spec.outputs.get(o) is None or spec.outputs[o].measured)
    x0 = np.array([s.initial for s in spec.states.values()], dtype=float)
    u0 = np.array([i.nominal for i in spec.inputs.values()], dtype=float)
    xmin = np.array([-np.inf if s.min is None else s.min for s in spec.states.values()])
    xmax = np.array([np.inf if s.max is None else s.max for s in spec.states.values()])
    has_limits = bool(np.isfinite(xmin).any() or np.isfinite(xmax).any())
    units = {**{k: v.unit for k, v in spec.states.items()}, **{k: v.unit for k, v in spec.inputs.items()},
             **{k: v.unit for k, v in spec.outputs.items()}}
    plant = Plant(
        name=spec.name, type=spec.type, states=states, inputs=inputs, outputs=outputs, measured=measured,
        param_names=param_names, params=params, x0=x0, u0=u0, rhs=rhs, output=output, faults=faults,
        scenarios=dict(spec.scenarios), solver=spec.solver, duration=spec.duration, dt_sample=spec.dt,
        description=spec.description, source=spec.source,
        dt=spec.matrices.dt if spec.matrices is not None else None,
        x_min=xmin if has_limits else None, x_max=xmax if has_limits else None,
        loops=loops_from(spec.controllers, inputs, outputs),
        output_nominal={k: v.nominal for k, v in spec.outputs.items() if v.nominal is not None},
        units=units, matrices=matrices, dmatrices=dmatrices, equilibrium_start=spec.initial == "equilibrium")
    if plant.equilibrium_start:
        object.__setattr__(plant, "x0", plant.equilibrium())
    return plant


def _check_ode(spec, smap, issues, states, inputs, param_names) -> None:
    """Every expression parses and names only what is declared before it (E601-E606); every state has
    one equation and every output an ``expr`` (E612, E602)."""
    declared = dict.fromkeys(("t", *states, *inputs, *param_names))
    for name, text in spec.definitions.items():
        _parse(text, ("definitions", name), smap, issues, declared)
        declared[name] = None
    for s in states:
        if s not in spec.equations:
            issues.add("E612", f"state '{s}' has no equation in 'equations'", smap.key_span(("states", s)))
    for name, text in spec.equations.items():
        if name not in spec.states:
            issues.add("E602", f"equation for undeclared state '{name}'{did_you_mean(name, states)}",
                       smap.key_span(("equations", name)))
            continue
        _parse(text, ("equations", name), smap, issues, declared)
    for name, decl in spec.outputs.items():
        if decl.expr is None:
            issues.add("E612", f"output '{name}' of an ode plant needs 'expr'", smap.span(("outputs", name)))
            continue
        path = ("outputs", name, "expr") if ("outputs", name, "expr") in smap.spans else ("outputs", name)
        _parse(decl.expr, path, smap, issues, declared)


def _lower_ode(spec, states, inputs, param_names):
    """The compiled ``rhs`` and ``output`` of a checked ode spec, its state limits folded in."""
    symbols: dict[str, E.Symbol] = {"t": E.Symbol("t")}
    symbols.update({s: E.Symbol("x", i) for i, s in enumerate(states)})
    symbols.update({u: E.Symbol("u", i) for i, u in enumerate(inputs)})
    symbols.update({p: E.Symbol("p", i) for i, p in enumerate(param_names)})
    defs = [(name, E.parse(text)) for name, text in spec.definitions.items()]
    eqs = [E.parse(spec.equations[s]) for s in states]
    outs = [E.parse(decl.expr) for decl in spec.outputs.values()]
    eqs, defs, outs = _with_limits(spec, states, eqs, defs, outs)
    args = ("t", "x", "u", "p")
    rhs = E.compile_vector(eqs, symbols, args, defs, shape_from="x", name=f"{spec.name}_rhs", static="p",
                           labels=[spec.equations[s] for s in states])
    output = E.compile_vector(outs, symbols, args, defs, shape_from="x", name=f"{spec.name}_output", static="p",
                              labels=[spec.outputs[o].expr for o in spec.outputs])
    return rhs, output


def _rename(node, names_: dict):
    """The tree with every Name in ``names_`` replaced by its new name."""
    if isinstance(node, E.Name) and node.id in names_:
        return E.Name(names_[node.id], node.pos)
    return E.map_children(node, lambda child: _rename(child, names_))


def _with_limits(spec, states, eqs, defs, outs):
    """Compile the states' min/max into the equations (tank levels clamped at the tank height).

    A limited state h is read clamped, through an internal definition
    ``c:h = min(max(h, lo), hi)``, and its derivative d is zeroed where it
    would push the state further out: h' = where((h >= hi)(d > 0) +
    (h <= lo)(d < 0) > 0, 0, d), with d kept in a definition ``d:h``.
    """
    bounds = {s: (d.min, d.max) for s, d in spec.states.items() if d.min is not None or d.max is not None}
    if not bounds:
        return eqs, defs, outs
    clamped = {s: f"c:{s}" for s in bounds}
    pre = []
    for s, (lo, hi) in bounds.items():
        node: E.Node = E.Name(s, 0)
        if lo is not None:
            node = E.Call("max", (node, E.Num(lo, 0)), 0)
        if hi is not None:
            node = E.Call("min", (node, E.Num(hi, 0)), 0)
        pre.append((clamped[s], node))
    defs = pre + [(n, _rename(t, clamped)) for n, t in defs]
    outs = [_rename(t, clamped) for t in outs]
    new_eqs = []
    for s, tree in zip(states, eqs):
        tree = _rename(tree, clamped)
        if s not in bounds:
            new_eqs.append(tree)
            continue
        lo, hi = bounds[s]
        dname = f"d:{s}"
        defs.append((dname, tree))
        d, x = E.Name(dname, 0), E.Name(clamped[s], 0)
        cond: E.Node | None = None
        for bound, op_x, op_d in ((hi, ">=", ">"), (lo, "<=", "<")):
            if bound is None:
                continue
            term = E.Binary("*", E.Binary(op_x, x, E.Num(bound, 0), 0), E.Binary(op_d, d, E.Num(0.0, 0), 0), 0)
            cond = term if cond is None else E.Binary("+", cond, term, 0)
        new_eqs.append(E.Call("where", (E.Binary(">", cond, E.Num(0.0, 0), 0), E.Num(0.0, 0), d), 0))
    return new_eqs, defs, outs


def _check_ss(spec, smap, issues, n, m):
    """The matrices' shapes (None unless all four are right) and the outputs of a state-space spec (E610, E612)."""
    if spec.matrices is None:
        issues.add("E612", "a 'state_space' plant needs 'matrices' with A and B", smap.span(()))
        return None, tuple(spec.outputs)
    mat = spec.matrices
    A = _matrix_ok(mat.A, "A", (n, n), smap, issues)
    B = _matrix_ok(mat.B, "B", (n, m), smap, issues)
    C = (n, n) if mat.C is None else _matrix_ok(mat.C, "C", (None, n), smap, issues)
    ny = C[0] if C is not None else 0
    D = (ny, m) if mat.D is None else _matrix_ok(mat.D, "D", (ny, m), smap, issues)
    outputs = _ss_outputs(spec)
    if C is not None and len(outputs) != ny:
        issues.add("E610", f"'outputs' names {len(outputs)} outputs, but matrix 'C' has {ny} rows",
                   smap.span(("outputs",)) if spec.outputs else smap.span(("matrices", "C")))
    if mat.dt is not None and mat.dt <= 0:
        issues.add("E610", f"'dt' of a discrete model must be positive, but found '{mat.dt}'",
                   smap.span(("matrices", "dt")))
    if any(x is None for x in (A, B, C, D)):
        return None, outputs
    return {"A": A, "B": B, "C": C, "D": D}, outputs


def _ss_outputs(spec) -> tuple[str, ...]:
    return tuple(spec.outputs) if spec.outputs else (tuple(spec.states) if spec.matrices.C is None else ())


def _lower_ss(spec, n, m):
    """The matrices A, B, C, D (C = I and D = 0 when not given) and the outputs of a checked state-space spec."""
    mat = spec.matrices
    C = np.eye(n) if mat.C is None else _array(mat.C)
    D = np.zeros((C.shape[0], m)) if mat.D is None else _array(mat.D)
    return {"A": _array(mat.A), "B": _array(mat.B), "C": C, "D": D}, _ss_outputs(spec)


def _parameter_deltas(spec, faults, matrices):
    """∂M/∂f for each parameter fault: −M on its listed entries (M(f) = M∘(1 − f·mask))."""
    out = {}
    pf = [f for f in faults.values() if f.kind == "parameter"]
    for key in "ABCD":
        M = matrices[key]
        d = np.zeros((len(pf),) + M.shape)
        for i, f in enumerate(pf):
            for (r, c) in (spec.faults[f.name].entries or {}).get(key, []):
                d[i, r, c] = -M[r, c]
        out[key] = d
    return out


def _ss_functions(mat, dmat, faults):
    A, B, C, D = mat["A"], mat["B"], mat["C"], mat["D"]
    idx = np.array([f.param_index for f in faults.values() if f.kind == "parameter"], dtype=int)
    dA, dB, dC, dD = dmat["A"], dmat["B"], dmat["C"], dmat["D"]
    if idx.size == 0:
        def rhs(t, x, u, p):
            """x' = A x + B u (eq 6-2)."""
            return A @ x + B @ u

        def output(t, x, u, p):
            """y = C x + D u (eq 6-2)."""
            return C @ x + D @ u
        return rhs, output

    def _apply(M, dM, f, v):
        if f.ndim == 1:
            return (M + np.tensordot(f, dM, 1)) @ v
        # one parameter vector per sample: f (k, B), v (cols, B)
        Mb = M[None] + np.tensordot(f.T, dM, 1)
        return np.einsum("bij,jb->ib", Mb, np.broadcast_to(v, (M.shape[1], f.shape[1])))

    def rhs(t, x, u, p):
        """x' = A(f) x + B(f) u with A(f) = A + Σ f_k ΔA_k (eq 1-10)."""
        f = p[idx]
        return _apply(A, dA, f, x) + _apply(B, dB, f, u)

    def output(t, x, u, p):
        """y = C(f) x + D(f) u (eq 1-10)."""
        f = p[idx]
        return _apply(C, dC, f, x) + _apply(D, dD, f, u)
    return rhs, output


def _check_faults(spec, smap, issues, inputs, outputs, shapes) -> None:
    """Every fault's bounds, kind and the inputs, outputs, states or matrix entries it names (E620)."""
    for name, f in spec.faults.items():
        path = ("faults", name)
        if f.bounds is not None and f.bounds[0] > f.bounds[1]:
            issues.add("E620", f"fault '{name}': bounds [{f.bounds[0]}, {f.bounds[1]}] have lower > upper",
                       smap.span(path + ("bounds",)))
        if f.kind == "leak":
            issues.add("E620", f"fault '{name}': kind 'leak' is for network plants", smap.span(path + ("kind",)))
        elif f.kind == "parameter" and spec.type != "state_space":
            issues.add("E620", f"fault '{name}': kind 'parameter' scales state-space matrix entries; "
                               "in an ode plant use kind 'component' and write the fault into the equations",
                       smap.span(path + ("kind",)))
        if f.kind == "parameter":
            for key, ents in (f.entries or {}).items():
                if key not in "ABCD" or len(key) != 1:
                    issues.add("E620", f"fault '{name}': unknown matrix '{key}'; expected 'A', 'B', 'C' or 'D'",
                               smap.key_span(path + ("entries", key)))
                    continue
                for j, (r, c) in enumerate(ents if shapes is not None else ()):
                    if not (0 <= r < shapes[key][0] and 0 <= c < shapes[key][1]):
                        issues.add("E620", f"fault '{name}': entry [{r}, {c}] is outside matrix '{key}' "
                                           f"of shape {shapes[key][0]}×{shapes[key][1]} (0-based indices)",
                                   smap.span(path + ("entries", key, j)))
        elif f.kind in ("actuator", "stuck") and f.input not in inputs:
            issues.add("E620", f"fault '{name}' names unknown input '{f.input}'{did_you_mean(str(f.input), inputs)}",
                       smap.span(path + ("input",)))
        elif f.kind == "sensor" and f.output not in outputs:
            issues.add("E620", f"fault '{name}' names unknown output '{f.output}'"
                               f"{did_you_mean(str(f.output), outputs)}", smap.span(path + ("output",)))
        elif f.kind == "additive":
            for key, names_ in (("states", tuple(spec.states)), ("outputs", outputs)):
                for target in getattr(f, key) or {}:
                    if target not in names_:
                        issues.add("E620", f"fault '{name}' names unknown {key[:-1]} '{target}'"
                                           f"{did_you_mean(target, names_)}", smap.key_span(path + (key, target)))
            if not (f.states or f.outputs):
                issues.add("E620", f"additive fault '{name}' needs 'states' or 'outputs' with gains", smap.span(path))


def _lower_faults(spec, states, inputs, outputs, param_names) -> dict[str, Fault]:
    """The faults of a checked spec, their names resolved to parameter, input, output or gain positions."""
    out: dict[str, Fault] = {}
    for name, f in spec.faults.items():
        common = dict(name=name, kind=f.kind, nominal=f.nominal, bounds=f.bounds, unit=f.unit,
                      description=f.description, offset=f.offset)
        if f.kind in ("component", "parameter"):
            out[name] = Fault(param_index=param_names.index(name), **common)
        elif f.kind in ("actuator", "stuck"):
            out[name] = Fault(input_index=inputs.index(f.input), **common)
        elif f.kind == "sensor":
            out[name] = Fault(output_index=outputs.index(f.output), **common)
        else:  # additive
            F, Ev = np.zeros(len(states)), np.zeros(len(outputs))
            for key, names_, vec in (("states", states, F), ("outputs", outputs, Ev)):
                for target, gain in (getattr(f, key) or {}).items():
                    vec[names_.index(target)] = gain
            out[name] = Fault(F=F, E=Ev, **common)
    return out


def loops_from(controllers, inputs, outputs) -> tuple[Loop, ...]:
    """PI loops from checked controller declarations."""
    return tuple(Loop(inputs.index(c.input), outputs.index(c.measurement),
                      None if c.setpoint == "initial" else float(c.setpoint), c.K, c.Ti,
                      c.Tt if c.Tt is not None else c.Ti,
                      -np.inf if c.min is None else c.min, np.inf if c.max is None else c.max)
                 for c in controllers)


def _check_loops(controllers, base: tuple, smap, issues, inputs, outputs) -> list:
    """The controllers that name a known input and output and have positive time constants (E624)."""
    loops = []
    for i, c in enumerate(controllers):
        path = base + (i,)
        ok = True
        if c.input not in inputs:
            issues.add("E624", f"controller {i + 1} drives unknown input '{c.input}'{did_you_mean(c.input, inputs)}",
                       smap.span(path + ("input",)))
            ok = False
        if c.measurement not in outputs:
            issues.add("E624", f"controller {i + 1} measures unknown output '{c.measurement}'"
                               f"{did_you_mean(c.measurement, outputs)}", smap.span(path + ("measurement",)))
            ok = False
        if c.Ti <= 0 or (c.Tt is not None and c.Tt <= 0):
            issues.add("E624", f"controller {i + 1}: 'Ti' and 'Tt' must be positive", smap.span(path))
            ok = False
        if ok:
            loops.append(c)
    return loops
