"""Network plants (``type: network``): checking, lowering and the static "simulation".

The plant's :attr:`~fddcli.plants.core.Plant.network` is the *fault model* of
Figure 3.39 (a hypothetical node ``m_<pipe>`` in the middle of every pipe, its
consumption the leak), so ``plant.network.residual`` / ``.jacobian`` are the
23 equations of section 3.6.1 for the thesis' 5-node, 6-pipe system.

Columns of a run: inputs ``Ps_<supply>`` (supply pressure) and ``Q_<consumer>``
(demands); measured outputs ``P_<node>`` (pressures), ``qin_<pipe>`` and
``qout_<pipe>`` (flow leaving the pipe's from-node and arriving at its
to-node), ``Qs_<supply>`` (supplied flow); states ``Pm_<pipe>`` (pressure of
the hypothetical mid node); faults ``fault.<leak>`` in % of the pipe's nominal
(leak-free) flow.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import IssueList, NumericalError, did_you_mean
from .core import Plant
from .network import Network, weymouth_constant


@dataclass(frozen=True)
class NetworkInfo:
    """What a network plant adds to :class:`Plant` (``plant.network_spec``)."""

    base: Network
    mid: np.ndarray           # node indices of the hypothetical nodes in plant.network
    supplies: tuple[int, ...]
    consumers: tuple[int, ...]
    supply_pressure: np.ndarray  # (len(supplies),)
    demand: np.ndarray        # nominal consumptions of the real nodes (N,)
    nominal_flow: np.ndarray  # leak-free pipe flows at the nominal demands (K,)
    leak_pipe: tuple[int, ...]  # per fault: its pipe index


def check_network(spec, smap, issues: IssueList) -> None:
    """The ``network`` section, the leak faults and the scenarios (E612, E620-E625); a network with no
    other issue must have a leak-free solution with positive pressures at its nominal demands (E625)."""
    from .checks import check_scenarios

    net = spec.network
    if net is None:
        issues.add("E612", "a 'network' plant needs a 'network' section with nodes and pipes", smap.span(()))
        return
    nodes, pipes = tuple(net.nodes), tuple(net.pipes)
    for name, pipe in net.pipes.items():
        path = ("network", "pipes", name)
        for key, node in (("from", pipe.from_), ("to", pipe.to)):
            if node not in net.nodes:
                issues.add("E625", f"pipe '{name}' names unknown node '{node}'{did_you_mean(node, nodes)}",
                           smap.span(path + (key,)))
        if pipe.from_ == pipe.to:
            issues.add("E625", f"pipe '{name}' starts and ends at node '{pipe.to}'", smap.span(path))
        if not (pipe.length > 0 and pipe.diameter > 0):
            issues.add("E625", f"pipe '{name}' needs a positive length and diameter", smap.span(path))
    if not _supplies(net):
        issues.add("E625", "the network needs at least one supply node with a fixed 'pressure'",
                   smap.span(("network", "nodes")))
    for name, f in spec.faults.items():
        if f.kind != "leak":
            issues.add("E620", f"fault '{name}': a network plant takes faults of kind 'leak'",
                       smap.span(("faults", name, "kind")))
        elif f.pipe not in net.pipes:
            issues.add("E620", f"fault '{name}' names unknown pipe '{f.pipe}'{did_you_mean(str(f.pipe), pipes)}",
                       smap.span(("faults", name, "pipe")))
    check_scenarios(spec, smap, issues, *_columns(net), ())
    if issues.issues:
        return
    base, supplies, p_sup, demand = _base(net)
    P, _, _, ok = base.solve(dict(zip(supplies, p_sup)), demand)
    if not ok or np.any(P <= 0):
        issues.add("E625", "the leak-free network has no solution with positive pressures at the nominal "
                           "demands; lower the demands or raise the supply pressure", smap.span(("network",)))


def _supplies(net) -> tuple[int, ...]:
    return tuple(i for i, n in enumerate(net.nodes.values()) if n.pressure is not None)


def _columns(net) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
    """The plant's inputs, outputs and states (the module docstring names them)."""
    nodes, pipes, supplies = tuple(net.nodes), tuple(net.pipes), _supplies(net)
    inputs = (tuple(f"Ps_{nodes[i]}" for i in supplies)
              + tuple(f"Q_{nodes[i]}" for i in range(len(nodes)) if i not in supplies))
    outputs = (tuple(f"P_{n}" for n in nodes) + tuple(x for p in pipes for x in (f"qin_{p}", f"qout_{p}"))
               + tuple(f"Qs_{nodes[i]}" for i in supplies))
    return inputs, outputs, tuple(f"Pm_{p}" for p in pipes)


def _base(net):
    """The leak-free network, its supply nodes and pressures and the nominal demands."""
    nodes = tuple(net.nodes)
    friction = [p.friction if p.friction is not None else net.friction for p in net.pipes.values()]
    a = weymouth_constant(net.coefficient, net.base_temperature, net.base_pressure,
                          [p.diameter for p in net.pipes.values()], net.gas_gravity, net.temperature,
                          friction, net.compressibility)
    base = Network(nodes, tuple(net.pipes), np.array([nodes.index(p.from_) for p in net.pipes.values()]),
                   np.array([nodes.index(p.to) for p in net.pipes.values()]), np.asarray(a, float),
                   np.array([p.length for p in net.pipes.values()], float))
    supplies = _supplies(net)
    p_sup = np.array([net.nodes[nodes[i]].pressure for i in supplies], float)
    return base, supplies, p_sup, np.array([n.demand for n in net.nodes.values()], float)


def lower_network(spec) -> Plant:
    """The plant of a checked network spec: the fault model, its nominal flows and the leak faults."""
    from .faults import Fault

    net = spec.network
    pipes = tuple(net.pipes)
    base, supplies, p_sup, demand = _base(net)
    consumers = tuple(i for i in range(len(net.nodes)) if i not in supplies)
    inputs, outputs, states = _columns(net)
    fault_net, mid = base.with_leak_nodes()
    _, q, _, _ = base.solve(dict(zip(supplies, p_sup)), demand)
    leak_pipe = tuple(pipes.index(f.pipe) for f in spec.faults.values())
    info = NetworkInfo(base, mid, supplies, consumers, p_sup, demand, q, leak_pipe)
    faults = {name: Fault(name=name, kind="leak", nominal=f.nominal if f.nominal is not None else 100.0,
                          bounds=f.bounds, unit=f.unit or "%", description=f.description,
                          pipe_index=pipes.index(f.pipe)) for name, f in spec.faults.items()}
    u0 = np.concatenate([p_sup, demand[list(consumers)]])
    units = {**{n: "psia" for n in outputs if n.startswith("P")}, **{n: "psia" for n in states}}
    return Plant(name=spec.name, type="network", states=states, inputs=inputs, outputs=outputs, measured=outputs,
                 param_names=(), params=np.empty(0), x0=np.empty(0), u0=u0, rhs=None, output=None, faults=faults,
                 scenarios=dict(spec.scenarios), solver=spec.solver, duration=spec.duration, dt_sample=spec.dt,
                 description=spec.description, source=spec.source, units=units, network=fault_net,
                 network_spec=info)


def solve_leaks(plant: Plant, supply_pressure: np.ndarray, demand: np.ndarray, leak_percent: np.ndarray,
                guess: np.ndarray | None = None):
    """Solve the fault model for given supply pressures, consumer demands and leaks.

    Parameters
    ----------
    supply_pressure : (n_supplies,)
    demand : (n_consumers,)
    leak_percent : (n_faults,) leaks in % of each pipe's nominal flow.

    Returns
    -------
    (P, q, d): pressures of all nodes of the fault model (real then mid),
    flows of its pipes (``<pipe>_a``, ``<pipe>_b``), consumptions.
    """
    info: NetworkInfo = plant.network_spec
    net: Network = plant.network
    d = np.zeros(len(net.nodes))
    d[list(info.consumers)] = demand
    for k, pct in zip(info.leak_pipe, leak_percent):
        d[info.mid[k]] += pct / 100.0 * abs(info.nominal_flow[k])
    P, q, d, ok = net.solve(dict(zip(info.supplies, supply_pressure)), d, guess)
    if not ok or not np.all(np.isfinite(P)) or np.any(P <= 0):
        raise NumericalError("the network equations did not converge to positive pressures; "
                             "the leaks or demands may exceed what the supply can deliver")
    return P, q, d


def solve_leaks_at(plant: Plant, supply_pressure: np.ndarray, demand: np.ndarray, leak_percent: np.ndarray,
                   positions: dict[int, float]):
    """Like :func:`solve_leaks`, with leaks off the mid node: a finer discretisation of their pipes.

    Every pipe is split at 0.5 (the fault model's node, whose pressure is the
    plant's state) and at the positions of the leaks it carries (fault index ->
    fraction of the length from the pipe's ``from`` node); a point leak between
    two segments is exact for the steady Weymouth law (eq 3-12 holds on each
    segment). Returns what :func:`solve_leaks` returns, in the fault model's
    layout: real then mid-node pressures, the flows of ``<pipe>_a`` (the
    first segment, leaving the ``from`` node) and ``<pipe>_b`` (the last,
    entering the ``to`` node), and the consumptions of the fault model's nodes.
    """
    info: NetworkInfo = plant.network_spec
    base: Network = info.base
    n, K = len(base.nodes), len(base.pipes)
    cuts = [{0.5} for _ in range(K)]
    leak_at = {}
    for f, k in enumerate(info.leak_pipe):
        x = positions.get(f, 0.5)
        cuts[k].add(x)
        leak_at[f] = (k, x)
    names, src, dst, a, length, node_of = list(base.nodes), [], [], [], [], {}
    first, last = [0] * K, [0] * K
    for k in range(K):
        xs = sorted(cuts[k])
        ids = []
        for x in xs:
            node_of[(k, x)] = len(names)
            ids.append(len(names))
            names.append(f"x_{base.pipes[k]}_{x:g}")
        chain = [int(base.src[k])] + ids + [int(base.dst[k])]
        bounds = [0.0] + xs + [1.0]
        first[k] = len(src)
        for s_, d_, lo, hi in zip(chain[:-1], chain[1:], bounds[:-1], bounds[1:]):
            src.append(s_)
            dst.append(d_)
            a.append(base.a[k])
            length.append(base.length[k] * (hi - lo))
        last[k] = len(src) - 1
    fine = Network(tuple(names), tuple(f"s{i}" for i in range(len(src))), np.array(src), np.array(dst),
                   np.array(a), np.array(length))
    d = np.zeros(len(names))
    d[list(info.consumers)] = demand
    for f, pct in enumerate(leak_percent):
        k, x = leak_at[f]
        d[node_of[(k, x)]] += pct / 100.0 * abs(info.nominal_flow[k])
    P, qf, df, ok = fine.solve(dict(zip(info.supplies, supply_pressure)), d)
    if not ok or not np.all(np.isfinite(P)) or np.any(P <= 0):
        raise NumericalError("the discretised network equations did not converge to positive pressures; "
                             "the leaks or demands may exceed what the supply can deliver")
    net: Network = plant.network
    P_out = np.empty(len(net.nodes))
    P_out[:n] = P[:n]
    P_out[info.mid] = [P[node_of[(k, 0.5)]] for k in range(K)]
    q = np.empty(2 * K)
    q[0::2] = qf[first]
    q[1::2] = qf[last]
    d_out = np.zeros(len(net.nodes))
    d_out[:n] = df[:n]
    for f, pct in enumerate(leak_percent):
        d_out[info.mid[leak_at[f][0]]] += pct / 100.0 * abs(info.nominal_flow[leak_at[f][0]])
    return P_out, q, d_out
