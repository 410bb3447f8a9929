"""The two-tank system of Example 4.3 and its discrete abstraction (eq 4-22, Tables 4.1-4.3).

ḣ₁ = (u₁F - u₂s√(2gh₁)) / A,  ḣ₂ = (u₂s√(2gh₁) - s√(2gh₂)) / A   (eq 4-22)

Each tank's level range is split into bands; a cell (place) is a pair of
bands, named in Table 4.1's order (tank 1 slow, tank 2 fast).  The abstraction
starts a grid of points inside every cell, integrates eq 4-22 under each
event's constant valve setting (scipy ``solve_ivp``, stopping when the level
leaves the cell) and records the cell entered first.  A cell some trajectory
never leaves within the horizon gets a self-loop (``self_loops``).

Simulating takes seconds, so a spec may store the result (``abstraction.computed``,
written by ``fdd des abstract --write``) under a key that fingerprints the settings
(:func:`settings_key`); a stored result whose key does not match is ignored and the
abstraction is simulated again (``Abstraction.stale``).
"""
from __future__ import annotations

import hashlib
import json

import numpy as np

from ..errors import did_you_mean
from .abstraction import Cells, simulate_cells
from .results import Abstraction, SelfLoop, TransitionEntry

#: Table 4.3 as printed (row = from, column = to; entries list the events, '' = 0).
#: Transcribed from the OCR of both copies of the table (the crisp f(...) and the
#: fuzzy f̄(...) version), which agree entry for entry; every entry is legible.
THESIS_TABLE_4_3: list[list[str]] = [
    ["", "2,4", "", "3,4", "4", "", "", "", ""],
    ["1,2,3,4", "", "2,4", "2", "3", "4", "", "", ""],
    ["", "1,2,3,4", "", "", "3", "3,4", "", "", ""],
    ["2", "2", "", "", "2,4", "", "3,4", "4", ""],
    ["", "2", "2", "1,3", "", "2,4", "3", "3,4", "4"],
    ["", "", "2", "", "1,3", "", "", "3", "3,4"],
    ["", "", "", "2", "2", "", "", "2,4", ""],
    ["", "", "", "", "2", "2", "1,3", "", "2,4"],
    ["", "", "", "", "", "2", "", "1,3", ""],
]
DEFAULTS = {"F": 5.0, "A": 2.0, "s": 0.3, "g": 9.8}
#: version of :func:`simulate`; part of every key, so a change of the method invalidates stored results
METHOD_VERSION = 1


def rhs(h: np.ndarray, u: tuple[float, float], p: dict) -> np.ndarray:
    """Right-hand side of eq 4-22 (levels clipped at 0 under the square roots)."""
    q1 = p["s"] * np.sqrt(2 * p["g"] * max(h[0], 0.0))
    q2 = p["s"] * np.sqrt(2 * p["g"] * max(h[1], 0.0))
    return np.array([(u[0] * p["F"] - u[1] * q1) / p["A"], (u[1] * q1 - q2) / p["A"]])


def check_abstraction(spec, places, events, smap, issues, base=None) -> None:
    """Semantic checks of an ``abstraction`` section (E510), collected into ``issues``; a
    ``model`` naming a plant spec (relative to the folder ``base``) is checked by
    :func:`fddcli.des.abstraction.check_plant_abstraction`."""
    from .abstraction import check_cells, check_inputs, check_plant_abstraction, is_plant_model

    if is_plant_model(spec):
        check_plant_abstraction(spec, places, events, smap, issues, base)
        if spec.computed is not None:
            _check_stored(spec.computed, places, events, smap, issues)
        return
    if spec.states:
        issues.add("E510", "'abstraction.states' names the partitioned states of a plant spec; the two-tank "
                   "model partitions its two levels", smap.key_span(("abstraction", "states")))
    bands = spec.bands
    where = smap.span(("abstraction", "bands"))
    if len(bands) != 2:
        issues.add("E510", f"the two-tank model needs band edges for 2 tanks, but found {len(bands)}", where)
        return
    if not check_cells(bands, ["tank 1", "tank 2"], places, smap, issues):
        return
    unknown = [p for p in spec.parameters if p not in DEFAULTS]
    for p in unknown:
        issues.add("E510", f"unknown two-tank parameter '{p}'; expected F, A, s or g",
                   smap.span(("abstraction", "parameters", p)))
    check_inputs(spec.inputs, events, "valve setting", smap, issues,
                 lambda e, u: None if len(u) == 2 and all(v in (0, 1) for v in u) else
                 f"valve setting of '{e}' must be two values 0 or 1 (u1, u2), but found '{u}'")
    if spec.computed is not None:
        _check_stored(spec.computed, places, events, smap, issues)


def _check_stored(stored, places, events, smap, issues) -> None:
    """Names in a stored ``abstraction.computed`` block must be the model's (E501, E502)."""
    base = ("abstraction", "computed")

    def known(name, names, code, what, path):
        if name not in names:
            issues.add(code, f"unknown {what} '{name}' in the stored abstraction{did_you_mean(name, names)}; "
                       "run 'fdd des abstract --write' to rebuild it", smap.span(base + path))

    for k, edge in enumerate(stored.transitions):
        known(edge.from_, places, "E501", "place", ("transitions", k, "from"))
        known(edge.to, places, "E501", "place", ("transitions", k, "to"))
        evs = [edge.event] if isinstance(edge.event, str) else edge.event
        for j, e in enumerate(evs):
            known(e, events, "E502", "event", ("transitions", k, "event") if isinstance(edge.event, str)
                  else ("transitions", k, "event", j))
        if edge.degree != 1.0:
            issues.add("E510", f"a stored abstraction transition has degree 1, but found '{edge.degree:g}'",
                       smap.span(base + ("transitions", k, "degree")))
    for section in ("stays", "leaves"):
        for p, evs in getattr(stored, section).items():
            known(p, places, "E501", "place", (section, p))
            for j, e in enumerate(evs):
                known(e, events, "E502", "event", (section, p, j))


def settings_key(spec, places, events, base=None) -> str:
    """Fingerprint of everything the simulated abstraction depends on (16 hex digits of SHA-256);
    for a plant spec its text is part of it."""
    from .abstraction import is_plant_model, plant_path

    plant = is_plant_model(spec)
    doc = {"method": METHOD_VERSION, "model": spec.model,
           "parameters": {k: float(v) for k, v in sorted(((dict() if plant else dict(DEFAULTS))
                                                           | dict(spec.parameters)).items())},
           "bands": [[float(x) for x in b] for b in spec.bands],
           "inputs": {e: [float(x) for x in spec.inputs[e]] for e in events if e in spec.inputs},
           "samples": spec.samples, "horizon": float(spec.horizon), "self_loops": spec.self_loops,
           "places": list(places), "events": list(events)}
    if plant:
        doc["plant"] = hashlib.sha256(plant_path(spec, base).read_bytes()).hexdigest()
        doc["states"] = list(spec.states)
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def abstract(spec, places, events, rebuild: bool = False, base=None, *, model: str, composition: str,
             loaded=None) -> Abstraction:
    """The discrete abstraction of eq 4-22: the stored result when its key is current, else simulated.

    Parameters
    ----------
    spec : AbstractionSpec
        Checked by :func:`check_abstraction`.
    places, events : sequence of str
    rebuild : bool
        Simulate even when the spec stores a current result.
    base : the folder a plant spec named by ``model`` is relative to.
    model, composition : the name and composition of the model the abstraction is lowered into.
    loaded : the des spec (``fdd des abstract --write`` stores the result in its text).
    """
    from .abstraction import is_plant_model, simulate_plant

    key = settings_key(spec, places, events, base)
    stored = spec.computed
    if stored is not None and not rebuild and stored.key == key:
        return report(spec, _from_stored(spec, stored, places, events), "stored", key, False, model, composition,
                      loaded)
    r = simulate_plant(spec, places, events, base) if is_plant_model(spec) else simulate(spec, places, events)
    return report(spec, r, "simulated", key, stored is not None and stored.key != key, model, composition, loaded)


def report(spec, cells: Cells, source: str, key: str, stale: bool, model: str, composition: str,
           loaded=None) -> Abstraction:
    """The abstraction ``cells`` as its result: its transitions compared entry by entry with Table 4.3
    (a plant spec's abstraction lists its transitions with nothing to agree with) and its self-loops."""
    from .abstraction import is_plant_model

    rows = compare_with_thesis(cells, () if is_plant_model(spec) else THESIS_TABLE_4_3)
    agree = sum(r["agree"] for r in rows)
    loops = [SelfLoop(place=p, events=[cells.events[e] for e in range(len(cells.events)) if cells.stays[e, k]])
             for k, p in enumerate(cells.places) if cells.stays[:, k].any()]
    return Abstraction(model=model, composition=composition, source=source, key=key,
                       transitions=[TransitionEntry(from_=r["from"], to=r["to"], fdd=r["fdd"], thesis=r["thesis"],
                                                    agree=r["agree"]) for r in rows],
                       agree=agree, differ=len(rows) - agree, self_loops=loops, cells=cells, stale=stale,
                       spec=loaded, automaton=None)


def _from_stored(spec, stored, places, events) -> Cells:
    pi = {p: k for k, p in enumerate(places)}
    ei = {e: k for k, e in enumerate(events)}
    m, n = len(events), len(places)
    structure = np.zeros((m, n, n))
    stays = np.zeros((m, n), bool)
    leaves = np.zeros((m, n), bool)
    for edge in stored.transitions:
        for e in [edge.event] if isinstance(edge.event, str) else edge.event:
            structure[ei[e], pi[edge.from_], pi[edge.to]] = 1.0
    for table, section in ((stays, stored.stays), (leaves, stored.leaves)):
        for p, evs in section.items():
            for e in evs:
                table[ei[e], pi[p]] = True
    if spec.self_loops:
        e, c = np.nonzero(stays)
        structure[e, c, c] = 1.0
    return Cells(structure, stays, leaves, tuple(places), tuple(events))


def computed_yaml(abst: Abstraction, key: str, indent: str = "  ") -> str:
    """The ``computed:`` block of an abstraction section (YAML text, ``indent`` = its key's indent)."""
    i2, i3 = indent + "  ", indent + "    "
    lines = [f"{indent}computed:  # written by 'fdd des abstract --write'; ignored once the settings change",
             f"{i2}key: '{key}'", f"{i2}transitions:"]
    n = len(abst.places)
    for a in range(n):
        for b in range(n):
            evs = [abst.events[e] for e in range(len(abst.events)) if a != b and abst.structure[e, a, b] > 0]
            if evs:
                lines.append(f"{i3}- {{from: {abst.places[a]}, to: {abst.places[b]}, event: [{', '.join(evs)}]}}")
    if lines[-1].endswith("transitions:"):
        lines[-1] += " []"
    for name, table in (("stays", abst.stays), ("leaves", abst.leaves_domain)):
        rows = [f"{abst.places[c]}: [{', '.join(abst.events[e] for e in np.flatnonzero(table[:, c]))}]"
                for c in range(n) if table[:, c].any()]
        lines.append(f"{i2}{name}: {{{', '.join(rows)}}}")
    return "\n".join(lines) + "\n"


def store_computed(text: str, smap, abst: Abstraction) -> str:
    """The spec text with its ``abstraction.computed`` block replaced by (or given) ``abst``.

    Only those lines change: the old block (the ``computed:`` key line and every following
    line indented deeper, or blank) is replaced; without one, the block goes after the last
    non-blank line of the ``abstraction`` section.
    """
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith("\n"):
        lines[-1] += "\n"

    def block_end(start: int, indent: int) -> int:
        end = start + 1
        while end < len(lines) and (not lines[end].strip() or _indent(lines[end]) > indent):
            end += 1
        while end > start + 1 and not lines[end - 1].strip():
            end -= 1
        return end

    child = smap.key_span(("abstraction", "model"))
    pad = " " * (child.col - 1)
    if ("abstraction", "computed") in smap.key_spans:
        start = smap.key_span(("abstraction", "computed")).line - 1
        end = block_end(start, _indent(lines[start]))
    else:
        top = smap.key_span(("abstraction",)).line - 1
        start = end = block_end(top, _indent(lines[top]))
    return "".join(lines[:start]) + computed_yaml(abst, abst.key, pad) + "".join(lines[end:])


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def simulate(spec, places, events) -> Cells:
    """Build the discrete abstraction of eq 4-22 by simulation from every cell under every event
    (:func:`fddcli.des.abstraction.simulate_cells`, the construction any plant spec's abstraction uses)."""
    p = dict(DEFAULTS) | dict(spec.parameters)
    inputs = {ev: tuple(spec.inputs[ev]) for ev in events}
    return simulate_cells(lambda t, h, u: rhs(h, u, p), np.zeros(2), [0, 1], spec, inputs, places, events)


def level_signs(u: tuple[float, float]) -> tuple[int, int]:
    """The qualitative sign of each level's change under valve setting ``u`` (eq 4-22, Table 4.2).

    A level rises while its tank is filled (tank 1 through V1, tank 2 through
    V2 from tank 1), falls while it only drains (tank 1 through V2, tank 2
    through its outlet, always open) and stays while its tank is closed both
    ways: e1 keeps h1 and lowers h2, e2 lowers h1 and raises h2, e3 raises h1
    and lowers h2, e4 raises both.  This is the abstraction Table 4.3 reads as;
    it ignores that tank 2 drains when h2 > h1 under e2/e4 (the simulated
    abstraction does not).
    """
    u1, u2 = bool(u[0]), bool(u[1])
    s1 = 1 if u1 else (-1 if u2 else 0)
    s2 = 1 if u2 else -1
    return s1, s2


def qualitative(spec, places, events) -> Cells:
    """The sign abstraction of eq 4-22: from each cell, the neighbouring and diagonal moves its signs allow.

    Under an event with level signs (s1, s2) (:func:`level_signs`) a cell
    (i, j) of bands moves to (i + s1, j), (i, j + s2) and (i + s1, j + s2) for
    the non-zero signs, inside the partition.  A cell with no such move stays
    (a self-loop with ``self_loops``) when its levels are held at the bottom
    of the range, and leaves the partition when a level would rise above it.
    """
    b1, b2 = spec.bands
    n1, n2 = len(b1) - 1, len(b2) - 1
    m, n = len(events), n1 * n2
    structure = np.zeros((m, n, n))
    stays = np.zeros((m, n), bool)
    leaves = np.zeros((m, n), bool)
    for ei, ev in enumerate(events):
        s1, s2 = level_signs(tuple(spec.inputs[ev]))
        for i in range(n1):
            for j in range(n2):
                c = i * n2 + j
                moved = False
                for d1, d2 in {(s1, 0), (0, s2), (s1, s2)} - {(0, 0)}:
                    i2, j2 = i + d1, j + d2
                    if 0 <= i2 < n1 and 0 <= j2 < n2:
                        structure[ei, c, i2 * n2 + j2] = 1.0
                        moved = True
                    elif i2 >= n1 or j2 >= n2:
                        leaves[ei, c] = True
                if not moved and not leaves[ei, c]:
                    stays[ei, c] = True
                    if spec.self_loops:
                        structure[ei, c, c] = 1.0
    return Cells(structure, stays, leaves, tuple(places), tuple(events))


def compare_with_thesis(abst: Cells | Abstraction, table=THESIS_TABLE_4_3) -> list[dict]:
    """Cell-by-cell comparison of the off-diagonal structure with Table 4.3 (or ``table``; none: ``()``).

    Returns one entry per (from, to) pair where either side has a transition:
    ``{"from", "to", "fdd": [events], "thesis": [events], "agree": bool}``.
    Events are compared by position (event k of the model = event k of Table 4.2).
    """
    rows = []
    n = len(abst.places)
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            ours = [abst.events[e] for e in range(len(abst.events)) if abst.structure[e, i, j] > 0]
            cell = table[i][j] if i < len(table) and j < len(table) else ""
            theirs = [abst.events[int(x) - 1] for x in cell.split(",") if x] if cell else []
            if ours or theirs:
                rows.append({"from": abst.places[i], "to": abst.places[j], "fdd": ours, "thesis": theirs,
                             "agree": ours == theirs})
    return rows
