"""The discrete abstraction of any ``kind: plant`` spec with declared level partitions (chapter 4).

Example 4.3 abstracts the two-tank system of eq 4-22 (:mod:`fddcli.des.two_tank`); the same
construction works for any continuous plant: the ranges of some of its states (``states``, by
default the first ones) are split into bands, a cell (place) is one band of each, named in
row-major order (the first state slowest), and every event holds the plant's inputs at constant
values (``inputs``: one value per plant input). From a grid of starting points inside every cell
(the states not partitioned start at the plant's initial values) the plant is integrated under
each event (``solve_ivp``, stopping when a partitioned state leaves the cell) and the cell entered
first is recorded; a cell some trajectory never leaves within the horizon stays (a self-loop with
``self_loops``). ``parameters`` override the plant's parameters by name.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import did_you_mean


@dataclass(frozen=True)
class Cells:
    """The transition structure of an abstraction and how its cells behaved (simulated, stored or
    qualitative); :class:`fddcli.des.results.Abstraction` is the result that holds it."""

    structure: np.ndarray          # (m, n, n)
    stays: np.ndarray              # (m, n) bool: some trajectory stayed in the cell
    leaves_domain: np.ndarray      # (m, n) bool: some trajectory left the partitioned range
    places: tuple
    events: tuple


def plant_path(spec, base: str | Path | None) -> Path:
    """The plant spec an abstraction names (``model``), relative to the DES spec's folder."""
    p = Path(spec.model)
    return p if p.is_absolute() or base is None else Path(base) / p


def is_plant_model(spec) -> bool:
    """True when ``abstraction.model`` names a plant spec file rather than the builtin two-tank."""
    return spec.model != "two_tank"


def partitioned(spec, plant) -> list[str]:
    """The names of the partitioned states: ``states`` or the first ``len(bands)`` states."""
    return list(spec.states) if spec.states else list(plant.states[:len(spec.bands)])


def check_inputs(inputs: dict, events, what: str, smap, issues, problem) -> None:
    """Every event has its ``what`` in ``abstraction.inputs`` (E510), every entry there names an event
    (E502) and ``problem(event, values)`` finds nothing wrong with its values (else its E510 message)."""
    for e in events:
        if e not in inputs:
            issues.add("E510", f"event '{e}' has no {what} in 'abstraction.inputs'",
                       smap.span(("abstraction", "inputs")))
    for e, u in inputs.items():
        if e not in events:
            issues.add("E502", f"unknown event '{e}' in 'abstraction.inputs'", smap.span(("abstraction", "inputs", e)))
        elif (why := problem(e, u)) is not None:
            issues.add("E510", why, smap.span(("abstraction", "inputs", e)))


def check_cells(bands, labels, places, smap, issues) -> bool:
    """Each band list (``labels``: what it partitions, e.g. "state 'h1'") has at least two increasing
    edges, and the cells they make are as many as the model's places (E510 into ``issues``); False
    when a band list is bad (the cells are then not counted)."""
    cells = 1
    for k, b in enumerate(bands):
        if len(b) < 2 or any(x >= y for x, y in zip(b, b[1:])):
            issues.add("E510", f"band edges of {labels[k]} must be at least two increasing numbers",
                       smap.span(("abstraction", "bands", k)))
            return False
        cells *= len(b) - 1
    if cells != len(places):
        issues.add("E510", f"the bands make {cells} cells, so the model needs {cells} places, "
                   f"but it declares {len(places)}", smap.span(("places",)))
    return True


def check_plant_abstraction(spec, places, events, smap, issues, base) -> None:
    """Semantic checks of an ``abstraction`` naming a plant spec (E510), collected into ``issues``."""
    from ..errors import FddError

    where = smap.span(("abstraction", "model"))
    path = plant_path(spec, base)
    if not path.is_file():
        issues.add("E510", f"'abstraction.model' must be 'two_tank' or a plant spec file, but '{spec.model}' "
                   f"is neither (no file '{path}')", where)
        return
    try:
        from ..plants import load_plant

        plant = load_plant(str(path))
    except FddError as exc:
        issues.add("E510", f"the plant spec '{spec.model}' of the abstraction is not valid: "
                   f"{str(exc).splitlines()[0]}", where)
        return
    if plant.type != "ode":
        issues.add("E510", f"the abstraction integrates an 'ode' plant, but '{plant.name}' is '{plant.type}'", where)
        return
    for p in spec.parameters:
        if p not in plant.param_names:
            issues.add("E510", f"unknown parameter '{p}' of plant '{plant.name}'{did_you_mean(p, plant.param_names)}",
                       smap.span(("abstraction", "parameters", p)))
    names = partitioned(spec, plant)
    for k, s in enumerate(names):
        if s not in plant.states:
            issues.add("E510", f"unknown state '{s}' of plant '{plant.name}'{did_you_mean(s, plant.states)}",
                       smap.span(("abstraction", "states", k)))
            return
    if not 1 <= len(spec.bands) <= len(plant.states) or len(names) != len(spec.bands):
        issues.add("E510", f"the abstraction needs band edges for each of its {len(names)} partitioned states "
                   f"({', '.join(names)}), but found {len(spec.bands)}", smap.span(("abstraction", "bands")))
        return
    if not check_cells(spec.bands, [f"state '{s}'" for s in names], places, smap, issues):
        return
    check_inputs(spec.inputs, events, "input values", smap, issues,
                 lambda e, u: None if len(u) == len(plant.inputs) else
                 f"the inputs of '{e}' must be {len(plant.inputs)} values ({', '.join(plant.inputs)}), but found '{u}'")


def simulate_plant(spec, places, events, base):
    """The abstraction of the plant (:func:`check_plant_abstraction` passed), its parameters overridden,
    by simulation from a grid of points in every cell under every event (:func:`simulate_cells`)."""
    from ..plants import load_plant

    plant = load_plant(str(plant_path(spec, base)))
    p = np.array(plant.params, dtype=np.float64)
    for name, v in spec.parameters.items():
        p[plant.param_names.index(name)] = float(v)
    inputs = {ev: np.asarray(spec.inputs[ev], dtype=np.float64) for ev in events}
    return simulate_cells(lambda t, x, u: plant.rhs(t, x, u, p), np.array(plant.x0, dtype=np.float64),
                          [plant.states.index(s) for s in partitioned(spec, plant)], spec, inputs, places, events)


def simulate_cells(rhs, x0, idx, spec, inputs, places, events) -> Cells:
    """Eq 4-22's discrete abstraction by simulation: the structure of the cells of ``spec.bands``.

    ``rhs(t, x, u)`` is the continuous model, ``x0`` its state (the states not partitioned start
    there), ``idx`` the partitioned states (one band list of ``spec.bands`` each), ``inputs`` the
    input vector each event holds constant. From ``spec.samples`` grid points per partitioned
    state inside every cell, the model is integrated (``solve_ivp``) for ``spec.horizon`` or until
    a partitioned state leaves the cell; the cell it enters first (a step along the flow past the
    crossing) becomes a transition. A trajectory that never leaves, or a level at the bottom of
    the range that can only drain, stays (a self-loop with ``spec.self_loops``); one leaving the
    partitioned range is recorded in ``leaves_domain``.
    """
    from itertools import product

    from scipy.integrate import solve_ivp

    bands = [np.asarray(b, float) for b in spec.bands]
    counts = [len(b) - 1 for b in bands]
    d, m, n = len(bands), len(events), int(np.prod(counts))
    structure = np.zeros((m, n, n))
    stays = np.zeros((m, n), bool)
    leaves = np.zeros((m, n), bool)
    grid = (np.arange(spec.samples) + 0.5) / spec.samples
    strides = [int(np.prod(counts[k + 1:])) for k in range(d)]

    def cell_of(x) -> int:
        c = 0
        for k in range(d):
            i = int(np.searchsorted(bands[k], x[idx[k]], side="right")) - 1
            if not 0 <= i < counts[k]:
                return -1
            c += i * strides[k]
        return c

    for ei, ev in enumerate(events):
        u = inputs[ev]

        def f(t, x, u=u):
            return rhs(t, x, u)
        for cell in product(*[range(c) for c in counts]):
            c = sum(i * s for i, s in zip(cell, strides))
            lo = [bands[k][cell[k]] for k in range(d)]
            hi = [bands[k][cell[k] + 1] for k in range(d)]
            crossings = []
            for k in range(2 * d):
                def g(t, x, k=k):
                    return x[idx[k // 2]] - (lo if k % 2 == 0 else hi)[k // 2]
                g.terminal = True
                crossings.append(g)
            for point in product(grid, repeat=d):
                start = np.array(x0, dtype=np.float64)
                for k in range(d):
                    start[idx[k]] = lo[k] + point[k] * (hi[k] - lo[k])
                with np.errstate(invalid="ignore", divide="ignore"):
                    sol = solve_ivp(f, (0.0, spec.horizon), start, events=crossings, rtol=1e-6, atol=1e-9)
                if sol.status != 1:
                    stays[ei, c] = True
                    continue
                k = next(k for k in range(2 * d) if len(sol.t_events[k]))
                xk = sol.y_events[k][0]
                if k % 2 == 0 and lo[k // 2] <= 0.0:
                    stays[ei, c] = True  # a level already at the bottom of the range cannot drain further
                    continue
                dx = f(0.0, xk)
                sel = np.zeros_like(dx)
                sel[idx] = dx[idx]
                nxt = cell_of(xk + 1e-6 * sel / max(np.abs(sel).max(), 1e-12))
                if nxt < 0:
                    leaves[ei, c] = True
                elif nxt != c:
                    structure[ei, c, nxt] = 1.0
            if spec.self_loops and stays[ei, c]:
                structure[ei, c, c] = 1.0
    return Cells(structure, stays, leaves, tuple(places), tuple(events))
