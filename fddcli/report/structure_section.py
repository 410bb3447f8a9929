"""The report section of a plant spec: its structure, the incidence matrix in Dulmage–Mendelsohn order, isolability.

A plant spec (YAML ``kind: plant``) given to ``fdd report`` gets one section:
the incidence of unknowns in equations with rows and columns permuted into
the DM order — the under-determined part M⁻ first, then the Hall blocks of
the just-determined part M⁰ in computation order, then the over-determined
part M⁺ (Krysander, Åslund and Nyberg 2008, section II) — with each part and
each Hall block outlined, and the single-fault isolability matrix under mixed
causality with fault names on both axes (fdd's convention, stated in
:mod:`fddcli.structure.isolability`: cell (i, j) is filled when fault i is
isolable from fault j). The analyses are those of ``fdd structure show`` and
``fdd structure isolability``; this module only draws them.
"""
from __future__ import annotations

import numpy as np

from .document import Figure, Section, Table
from .inputs import Input

#: edge codes of the incidence (fddcli.structure.dm): what each cell shows
EDGE_MARK = {1: "", 2: "I", 3: "D"}


def dm_order(parts) -> tuple[list[int], list[int]]:
    """Equations and unknowns in the DM order of :class:`fddcli.structure.dm.DMParts`: M⁻, the Hall blocks, M⁺."""
    rows = list(parts.under_eqs) + [e for eqs, _ in parts.blocks for e in eqs] + list(parts.over_eqs)
    cols = list(parts.under_vars) + [x for _, xs in parts.blocks for x in xs] + list(parts.over_vars)
    return rows, cols


def _outline(ax, r0: int, c0: int, nr: int, nc: int, color: str, width: float, label: str | None = None) -> None:
    from matplotlib.patches import Rectangle

    if nr or nc:
        ax.add_patch(Rectangle((c0 - 0.5, r0 - 0.5), nc, nr, fill=False, edgecolor=color, linewidth=width,
                               label=label))


def incidence_figure(s, parts, unknowns: int):
    """The incidence matrix in DM order with the parts and the Hall blocks outlined; (figure, rows, cols, X)."""
    from matplotlib.figure import Figure as MplFigure

    rows, cols = dm_order(parts)
    X = s.X[np.ix_(rows, cols)] if rows and cols else np.zeros((len(rows), len(cols)), dtype=np.int64)
    width = min(16.0, 2.5 + 0.24 * len(cols))
    height = min(20.0, 1.8 + 0.22 * len(rows))
    fig = MplFigure(figsize=(width, height), layout="constrained")
    ax = fig.subplots()
    ax.imshow(X > 0, cmap="Greys", vmin=0, vmax=1.6, aspect="equal", interpolation="nearest")
    for i, j in zip(*np.nonzero(X)):
        mark = EDGE_MARK.get(int(X[i, j]), "")
        if mark:
            ax.text(j, i, mark, ha="center", va="center", color="white", fontsize=6)
    nu_e, nu_x = len(parts.under_eqs), len(parts.under_vars)
    nj_e, nj_x = len(parts.just_eqs), len(parts.just_vars)
    _outline(ax, 0, 0, nu_e, nu_x, "tab:orange", 2.0, f"under-determined M⁻ ({nu_e} eq, {nu_x} unknowns)")
    _outline(ax, nu_e, nu_x, nj_e, nj_x, "tab:blue", 2.0, f"just-determined M⁰ ({len(parts.blocks)} Hall blocks)")
    r, c = nu_e, nu_x
    for eqs, xs in parts.blocks:
        if len(eqs) > 1:  # a block of one equation and one unknown is its own cell
            _outline(ax, r, c, len(eqs), len(xs), "tab:cyan", 1.0)
        r, c = r + len(eqs), c + len(xs)
    no_e, no_x = len(parts.over_eqs), len(parts.over_vars)
    _outline(ax, nu_e + nj_e, nu_x + nj_x, no_e, no_x, "tab:red", 2.0,
             f"over-determined M⁺ ({no_e} eq, {no_x} unknowns, redundancy {no_e - no_x})")
    ax.set_xticks(range(len(cols)), [s.unknowns[x] for x in cols], rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), [s.equations[e] for e in rows], fontsize=7)
    ax.set_xlim(-0.5, max(len(cols), 1) - 0.5)
    ax.set_ylim(max(len(rows), 1) - 0.5, -0.5)
    ax.set_title(f"{s.name}: incidence in Dulmage–Mendelsohn order ({unknowns} unknowns)", fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.02 - 0.6 / height), fontsize=7, frameon=False,
              ncol=1)
    return fig, rows, cols, X


def isolability_figure(s, isol: np.ndarray, det):
    """The single-fault isolability matrix, fault names on both axes (filled: row fault isolable from column)."""
    from matplotlib.figure import Figure as MplFigure

    nf = len(s.faults)
    size = min(12.0, 2.6 + 0.3 * nf)
    fig = MplFigure(figsize=(size, size), layout="constrained")
    ax = fig.subplots()
    ax.imshow(isol.astype(float), cmap="Greys", vmin=0, vmax=1.4, aspect="equal", interpolation="nearest")
    names = [f if d else f"{f} (not detectable)" for f, d in zip(s.faults, det)]
    ax.set_xticks(range(nf), names, rotation=90, fontsize=7)
    ax.set_yticks(range(nf), names, fontsize=7)
    ax.set_xlabel("from fault (column)", fontsize=8)
    ax.set_ylabel("fault (row) is isolable", fontsize=8)
    ax.set_title(f"{s.name}: single-fault isolability, mixed causality", fontsize=9)
    return fig


def structure(inp: Input, options: dict) -> Section:
    """The section of a plant spec: its structure in words, the DM incidence picture and the isolability picture."""
    from ..structure import isolability as iso
    from ..structure import load_structure
    from ..structure.dm import dm_parts

    s = load_structure(inp.file)
    parts = dm_parts([list(r) for r in s.rows], range(len(s.unknowns)))
    det = iso.detectable(s)
    isol = iso.isolability(s)
    groups = iso.ambiguity_groups(isol, det)
    sec = Section(f"structure of '{s.name}'", anchor=f"structure-{s.name}")
    sec.blocks.append(
        f"plant spec '{inp.file}': {len(s.equations)} equations, {len(s.unknowns)} unknowns, {len(s.known)} known "
        f"signals, {len(s.faults)} faults; structural redundancy {parts.redundancy} (the over-determined part has "
        f"{len(parts.over_eqs)} equations in {len(parts.over_vars)} unknowns); {len(parts.blocks)} Hall blocks "
        f"in the just-determined part; {sum(det)} of {len(det)} faults detectable.")
    fig, rows, cols, X = incidence_figure(s, parts, len(s.unknowns))
    sec.blocks.append(Figure(f"structure_{s.name}_dm",
                             f"incidence of '{s.name}' with equations (rows) and unknowns (columns) in "
                             "Dulmage–Mendelsohn order: under-determined part (orange), just-determined Hall "
                             "blocks in computation order (blue, blocks of more than one equation in cyan), "
                             "over-determined part (red); I and D mark the integral and derivative edges of a "
                             "differential constraint", fig, data={"rows": rows, "cols": cols, "X": X}))
    if s.faults:
        sec.blocks.append(Figure(f"structure_{s.name}_isolability",
                                 f"isolability of '{s.name}' under mixed causality: a filled cell (row i, column "
                                 "j) means fault i is isolable from fault j (fault j's equations left out, fault "
                                 "i is still detectable)", isolability_figure(s, isol, det),
                                 data={"faults": list(s.faults), "isolable": isol}))
        sec.blocks.append(Table(["ambiguity group", "faults"],
                                [[str(k + 1), ", ".join(s.faults[f] for f in g)] for k, g in enumerate(groups)]
                                + [["not detectable", ", ".join(f for f, d in zip(s.faults, det) if not d)]]
                                * (not all(det)),
                                title="faults that cannot be told apart (a single fault is fully isolable)"))
    return sec
