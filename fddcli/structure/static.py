"""Static residual generators: a network plant's fault model as expression trees, and its operating point.

A static MSO set (no differential constraint) has a generator of solve steps
only: at each sample the just-determined rest is solved for its unknowns
from the known signals (Newton's method on the Jacobian of the trees'
symbolic derivatives, :class:`fddcli.structure.residuals.Bank`, every
sample of a chunk at once, started at the nominal operating point) and the
residual equation is evaluated there. These are the equations of
:func:`fddcli.structure.model.structure_of` for a network, fault-free:

* ``pipe:k`` from node i to node j, the flow law of eq 3-12 squared,
  P_i² − P_j² = (L_k / a_k²) q_k |q_k| (smooth in the flow, where
  q = a sign(ΔP²) sqrt(|ΔP²| / L) has an infinite slope at zero flow);
* ``node:i``, the balance of eq 3-13, Σ q_in − Σ q_out = Q_i (a consumer's
  demand), = −Qs_i (a supply's injection) or = 0 (a leak node of Figure 3.39,
  its leak absent);
* ``supply:i``, P_i = Ps_i; ``out:y``, the measured pressure, pipe-end flow or
  supplied flow equals its unknown.
"""
from __future__ import annotations

import numpy as np


def network_trees(plant) -> dict[str, tuple[str | None, object, object]]:
    """The fault-free equations of a network plant: name -> (defined, lhs, rhs), as
    :func:`fddcli.structure.residuals.equation_trees` gives them for other plants."""
    from .. import expr as E
    from ..expr.nodes import add, mul, neg, sub

    info = plant.network_spec
    net = plant.network
    n_real = len(info.base.nodes)

    def P(i):
        return E.Name(f"P:{net.nodes[i]}", 0)

    def q(k):
        return E.Name(f"q:{net.pipes[k]}", 0)

    def square(x):
        return mul(x, x)

    out: dict[str, tuple] = {}
    for k, pipe in enumerate(net.pipes):
        c = float(net.length[k] / net.a[k] ** 2)
        out[f"pipe:{pipe}"] = (None, sub(square(P(int(net.src[k]))), square(P(int(net.dst[k])))),
                               mul(E.Num(c, 0), mul(q(k), E.Call("abs", (q(k),), 0))))
    for i in info.supplies:
        n = net.nodes[i]
        out[f"supply:{n}"] = (f"P:{n}", E.Name(f"P:{n}", 0), E.Name(f"Ps_{n}", 0))
    for i, n in enumerate(net.nodes):
        flow = E.Num(0.0, 0)
        for k in range(len(net.pipes)):
            if net.dst[k] == i:
                flow = add(flow, q(k))
            elif net.src[k] == i:
                flow = sub(flow, q(k))
        if i in info.supplies:
            rhs = neg(E.Name(f"Qs:{n}", 0))
        else:
            rhs = E.Name(f"Q_{n}", 0) if i < n_real else E.Num(0.0, 0)
        out[f"node:{n}"] = (None, flow, rhs)
    for o in plant.outputs:
        out[f"out:{o}"] = (None, E.Name(o, 0), E.Name(measures(o), 0))
    return out


def measures(output: str) -> str:
    """The unknown a network output measures: ``P_n`` the pressure ``P:n``, ``qin_k``/``qout_k`` the flow of
    the first/last segment of pipe k, ``Qs_n`` the supplied flow ``Qs:n``."""
    kind, _, what = output.partition("_")
    return {"P": f"P:{what}", "Qs": f"Qs:{what}", "qin": f"q:{what}_a", "qout": f"q:{what}_b"}[kind]


def network_point(plant, index: dict[str, int]) -> np.ndarray:
    """Every variable (``index``: name -> position) at the network's nominal operating point: the
    leak-free fault model solved at the spec's supply pressures and demands, the outputs it gives."""
    from ..plants.network_build import solve_leaks

    info = plant.network_spec
    net = plant.network
    P, q, d = solve_leaks(plant, info.supply_pressure, info.demand[list(info.consumers)],
                          np.zeros(len(plant.faults)))
    value = {f"P:{n}": p for n, p in zip(net.nodes, P)}
    value.update({f"q:{k}": x for k, x in zip(net.pipes, q)})
    value.update({f"Qs:{net.nodes[i]}": -d[i] for i in info.supplies})
    value.update(dict(zip(plant.inputs, plant.u0)))
    value.update({o: value[measures(o)] for o in plant.outputs})
    v = np.zeros(len(index))
    for name, i in index.items():
        v[i] = value.get(name, 0.0)
    return v
