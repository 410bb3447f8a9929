"""What ``fdd plant check`` reports: declarations, equilibrium, linearisation, ranks."""
from __future__ import annotations

import numpy as np

from .core import Plant


def controllability_rank(A: np.ndarray, B: np.ndarray, tol: float | None = None) -> int:
    """Rank of [B, AB, …, A^{n−1}B] (SVD rank with numpy's default tolerance)."""
    n = A.shape[0]
    blocks, M = [], B
    for _ in range(n):
        blocks.append(M)
        M = A @ M
    return int(np.linalg.matrix_rank(np.hstack(blocks), tol=tol))


def observability_rank(A: np.ndarray, C: np.ndarray, tol: float | None = None) -> int:
    """Rank of [C; CA; …; CA^{n−1}]."""
    return controllability_rank(A.T, C.T, tol)


def fault_relative_degree(A: np.ndarray, C: np.ndarray, E: np.ndarray, tol: float = 1e-9) -> int | None:
    """The smallest k >= 1 with C A^(k-1) E != 0 (None: the fault never reaches the outputs).

    For one additive fault direction E of the linearised plant, k is how many
    times the measured outputs must be differentiated to see the fault: with
    k defined the fault is reconstructable from u, y and their first k
    derivatives (diagnosable in the sense of Definition 5.2, Examples 5.1 and
    5.2); with none it is not.
    """
    n = A.shape[0]
    M = E.reshape(-1)
    scale = max(1.0, float(np.abs(A).max(initial=0.0))) ** n * max(1.0, float(np.abs(E).max(initial=0.0)))
    for k in range(1, n + 1):
        if np.abs(C @ M).max(initial=0.0) > tol * scale:
            return k
        M = A @ M
    return None


def fault_direction(plant: Plant, fault, x: np.ndarray, u: np.ndarray, B: np.ndarray, eps: float = 1e-6):
    """The state direction ∂f/∂(fault) of a component, parameter, additive or actuator fault at (x, u).

    None for other kinds (sensor, stuck, leak) and for a component or
    parameter fault whose effect vanishes at (x, u); an actuator whose input
    column is zero has the zero direction (it is undetectable).
    """
    if fault.param_index is not None and plant.rhs is not None:
        p = np.array(plant.params, float)
        h = eps * max(1.0, abs(p[fault.param_index]))
        hi, lo = p.copy(), p.copy()
        hi[fault.param_index] += h
        lo[fault.param_index] -= h
        with np.errstate(all="ignore"):
            d = (plant.rhs(0.0, x, u, hi) - plant.rhs(0.0, x, u, lo)) / (2 * h)
        # a multiplicative fault may have no effect at this point (a parameter times a zero state): no direction
        return d if np.all(np.isfinite(d)) and np.abs(d).max(initial=0.0) > 0 else None
    if fault.F is not None:
        return np.asarray(fault.F, float)
    if fault.input_index is not None and fault.kind == "actuator":
        return B[:, fault.input_index]
    return None


def _list(a: np.ndarray) -> list:
    """Rows of floats; non-finite entries (a derivative at a square root's zero) become None."""
    return [[float(v) if np.isfinite(v) else None for v in row] for row in np.atleast_2d(a)]


def describe(plant: Plant) -> dict:
    """A JSON-ready description of ``plant`` (no NaN)."""
    out: dict = {
        "name": plant.name, "type": plant.type, "description": plant.description.strip(),
        "source": plant.source.strip(),
        "parameters": [{"name": n, "value": float(v)} for n, v in zip(plant.param_names, plant.params)
                       if n not in plant.faults],
        "faults": [{"name": f.name, "kind": f.kind, "unit": f.unit, "nominal": f.nominal}
                   for f in plant.faults.values()],
        "scenarios": list(plant.scenarios),
    }
    if plant.type == "network":
        net = plant.network_spec.base
        out["nodes"] = list(net.nodes)
        out["fault_model"] = {"nodes": len(plant.network.nodes), "pipes": len(plant.network.pipes),
                              "equations": len(plant.network.nodes) + len(plant.network.pipes)}
        out["pipes"] = [{"name": p, "from": net.nodes[s], "to": net.nodes[d], "length": float(L), "a": float(a)}
                        for p, s, d, L, a in zip(net.pipes, net.src, net.dst, net.length, net.a)]
        out["states"], out["inputs"] = [], []
        out["outputs"] = [{"name": o, "measured": True, "unit": plant.units.get(o, "")} for o in plant.outputs]
        return out
    out["states"] = [{"name": s, "initial": float(x), "unit": plant.units.get(s, "")}
                     for s, x in zip(plant.states, plant.x0)]
    out["inputs"] = [{"name": s, "nominal": float(u), "unit": plant.units.get(s, "")}
                     for s, u in zip(plant.inputs, plant.u0)]
    out["outputs"] = [{"name": o, "measured": o in plant.measured, "unit": plant.units.get(o, ""),
                       "nominal": plant.output_nominal.get(o)} for o in plant.outputs]
    xe = plant.equilibrium()
    out["equilibrium"] = None if xe is None else {s: float(v) for s, v in zip(plant.states, xe)}
    point = plant.x0 if xe is None else xe
    A, B, C, D = plant.linearize(point, plant.u0)
    Cm = C[plant.measured_index]
    out["linearization"] = {"at": {s: float(v) for s, v in zip(plant.states, point)},
                            "A": _list(A), "B": _list(B), "C": _list(C), "D": _list(D)}
    finite = bool(np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(Cm)))
    ev = np.linalg.eigvals(A) if finite else np.empty(0)
    out["eigenvalues"] = [{"real": float(e.real), "imag": float(e.imag)} for e in ev]
    out["controllability_rank"] = controllability_rank(A, B) if finite else None
    out["observability_rank"] = observability_rank(A, Cm) if finite else None
    out["order"] = len(plant.states)
    for entry, fault in zip(out["faults"], plant.faults.values()):
        E = fault_direction(plant, fault, point, plant.u0, B) if finite else None
        r = fault_relative_degree(A, Cm, E) if E is not None else None
        entry["relative_degree"] = r
        entry["diagnosable"] = None if E is None else r is not None
    return out
