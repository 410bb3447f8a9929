"""``fdd structure``: structural analysis of a plant spec (show, isolability, mso, sensors, resgen)."""
from __future__ import annotations

from typing import Optional

import typer

from .console import show as _show
from .output import emit_json

SPEC = typer.Argument(..., help="Plant spec file (kind: plant) or a shipped plant's name.")
JSON = typer.Option(False, "--json", help="Print one JSON document on stdout instead of tables.")
UNKNOWN = typer.Option(None, "--unknown", metavar="SIGNAL",
                       help="Treat a known signal (an input that is not recorded, a disturbance) as an unknown; "
                            "repeatable.")


def register(app: typer.Typer) -> None:
    group = typer.Typer(name="structure", no_args_is_help=True, rich_markup_mode=None,
                        help="Structural analysis of a plant spec: which faults can be detected and isolated, "
                             "with which residuals (MSO sets) and which new sensors.")
    group.command("show", help="Print the structural model (equations, unknowns, known signals, faults) and its "
                               "Dulmage-Mendelsohn decomposition.")(show_cmd)
    group.command("isolability", help="Print which faults are detectable and which are isolable from which, "
                                      "under mixed, integral or derivative causality.")(isolability_cmd)
    group.command("mso", help="Print the MSO sets (or MTES), their fault signature matrix and a minimal "
                              "selection of residuals.")(mso_cmd)
    group.command("sensors", help="Print all minimal sets of new sensors that make every fault detectable "
                                  "or isolable.")(sensors_cmd)
    group.command("resgen", help="Print a sequential residual generator for each MSO set: which equation computes "
                                 "which unknown, in order, and the residual equation.")(resgen_cmd)
    app.add_typer(group, name="structure")


def _table(title: str, columns, rows):
    from rich.table import Table

    t = Table(title=title)
    for c in columns:
        t.add_column(c)
    for r in rows:
        t.add_row(*r)
    return t


def _line(text: str) -> None:
    import sys

    sys.stdout.write(text + "\n")


def show_cmd(spec: str = SPEC, unknown: Optional[list[str]] = UNKNOWN, json_: bool = JSON) -> None:
    """Print the structural model and its Dulmage-Mendelsohn decomposition.

    One equation per state (dyn:x), output (out:y), differential constraint
    (diff:x), definition of signals (def:d), faulty actuator (act:u) and
    fault entering several equations (fault:f). In the incidence matrix 'x'
    marks an unknown in an equation, 'I' and 'D' the integral and derivative
    edges of a differential constraint.
    """
    from ..api import structure as api

    rep = api.show(spec, unknown or [])
    if json_:
        emit_json(rep)
        return
    rows = [(e.name, ", ".join(e.unknowns), ", ".join(e.known), ", ".join(e.faults)) for e in rep.equations]
    _show(_table(f"structure of plant '{rep.plant}': {len(rep.equations)} equations, {len(rep.unknowns)} unknowns",
                 ("equation", "unknowns", "known", "faults"), rows), stderr=False)
    index = {u: i for i, u in enumerate(rep.unknowns)}
    mat = []
    for e in rep.equations:
        cells = ["."] * len(rep.unknowns)
        for u in e.unknowns:
            cells[index[u]] = "D" if u == e.derivative else "I" if u == e.integral else "x"
        mat.append((e.name, "".join(cells)))
    _show(_table("incidence (columns: " + " ".join(f"{i + 1}={u}" for i, u in enumerate(rep.unknowns)) + ")",
                 ("equation", "unknowns 1.." + str(len(rep.unknowns))), mat), stderr=False)
    dm = rep.dm
    parts = [("over-determined (M+)", dm.over), ("under-determined (M-)", dm.under)]
    rows = [(name, ", ".join(b.equations) or "none", ", ".join(b.unknowns) or "none") for name, b in parts]
    rows += [(f"Hall block {k + 1}", ", ".join(b.equations), ", ".join(b.unknowns)) for k, b in enumerate(dm.blocks)]
    _show(_table(f"Dulmage-Mendelsohn decomposition (structural redundancy {dm.redundancy})",
                 ("part", "equations", "unknowns"), rows), stderr=False)


def _matrix_rows(faults, isol):
    for i, f in enumerate(faults):
        yield (f, *("." if i == j else ("yes" if isol[i][j] else "no") for j in range(len(faults))))


def isolability_cmd(
    spec: str = SPEC,
    causality: Optional[str] = typer.Option(None, "--causality",
                                            help="mixed (default), int (integral: unknowns only integrated) or der "
                                                 "(derivative: unknowns only differentiated)."),
    require: Optional[str] = typer.Option(None, "--require", metavar="FILE",
                                          help="YAML file of required detectability and isolability ('detectable: "
                                               "all', 'isolable: [[f1, f2]]', optional 'causality'); exit 1 when "
                                               "the plant breaks one."),
    unknown: Optional[list[str]] = UNKNOWN,
    json_: bool = JSON,
) -> None:
    """Print which faults are detectable and which are isolable from which.

    Fault i is isolable from fault j when a residual can be sensitive to i and
    not to j: i is detectable in the model without the equations of j. The
    matrix reads row-wise: 'yes' in row i, column j means fault i is isolable
    from fault j. Exit status: 0, or 1 when --require names a detectability
    or isolability the plant does not have.
    """
    from ..api import structure as api
    from .console import info

    req = api.load_requirements(require, spec) if require else None
    cz = causality or (req.causality if req is not None else "mixed")
    rep = api.isolability(spec, cz, unknown or [], require=req)
    broken = [r.requirement for r in (rep.requirements if req is not None else []) if not r.met]
    if json_:
        emit_json(rep)
    else:
        n = len(rep.faults)
        _line(f"plant '{rep.plant}', {rep.causality} causality: {len(rep.detectable)} of {n} faults detectable")
        if rep.undetectable:
            _line("not detectable: " + ", ".join(rep.undetectable))
        _show(_table("isolability (row fault isolable from column fault?)", ("fault", *rep.faults),
                     _matrix_rows(rep.faults, rep.isolable)), stderr=False)
        for g in rep.ambiguity_groups:
            if len(g) > 1:
                _line(" and ".join((", ".join(g[:-1]), g[-1])) + " cannot be told apart: "
                      "no residual is sensitive to one and not to the other")
        for i, a in enumerate(rep.faults):
            for j, b in enumerate(rep.faults):
                if rep.isolable[i][j] and not rep.isolable[j][i] and b in rep.detectable:
                    _line(f"{a} is isolable from {b}, but {b} is not isolable from {a}")
    for text in broken:
        info(f"requirement broken: {text} ({rep.causality} causality)")
    if broken:
        raise typer.Exit(1)


def mso_cmd(
    spec: str = SPEC,
    mtes: bool = typer.Option(False, "--mtes", help="Minimal test equation supports (MTES) instead of MSO sets."),
    max_sets: Optional[int] = typer.Option(None, "--max-sets", metavar="N",
                                           help="Stop with exit 3 past N sets (default 20000)."),
    select: bool = typer.Option(False, "--select", help="Also print every minimal selection of sets that keeps "
                                                        "their detectability and isolability."),
    unknown: Optional[list[str]] = UNKNOWN,
    json_: bool = JSON,
) -> None:
    """Print the MSO sets (or MTES) and their fault signature matrix.

    An MSO set (minimal structurally overdetermined) is a smallest set of
    equations with one more equation than unknowns: one residual. The fault
    signature matrix marks the faults each set is sensitive to; with
    --select, the minimal hitting sets of the isolability properties pick
    the residuals to build.
    """
    from ..api import structure as api

    rep = api.sets(spec, "mtes" if mtes else "mso", max_sets, select, unknown or [])
    if json_:
        emit_json(rep)
        return
    _line(f"plant '{rep.plant}': {len(rep.sets)} {'MTES' if mtes else 'MSO sets'}")
    _show(_table("sets", ("set", "equations", "faults"),
                 ((d.name, ", ".join(d.equations), ", ".join(d.faults) or "none") for d in rep.sets)), stderr=False)
    _show(_table("fault signature matrix", ("set", *rep.faults),
                 ((d.name, *("x" if v else "." for v in row)) for d, row in zip(rep.sets, rep.fsm))), stderr=False)
    if select:
        sel = rep.selected
        _line("minimal selections: " + ("; ".join("{" + ", ".join(c) + "}" for c in sel[:10]) if sel else "none")
              + (f" (and {len(sel) - 10} more)" if len(sel) > 10 else ""))


def sensors_cmd(
    spec: str = SPEC,
    goal: str = typer.Option("detectability", "--goal", help="detectability or isolability."),
    candidate: Optional[list[str]] = typer.Option(None, "--candidate", metavar="UNKNOWN",
                                                  help="An unknown a new sensor may measure; repeatable, or "
                                                       "comma-separated (default: states and unmeasured outputs, a "
                                                       "network's pressures and flows)."),
    faulty: bool = typer.Option(False, "--faulty", help="New sensors can fail: each gets its own fault, which "
                                                        "must be isolable too."),
    unknown: Optional[list[str]] = UNKNOWN,
    json_: bool = JSON,
) -> None:
    """Print all minimal sets of new sensors for detectability or isolability.

    Each set is minimal: no sensor can be left out. An unknown listed twice
    is measured twice. Sensor placement needs a model without an
    under-determined part (exit 3 otherwise).
    """
    from ..api import structure as api

    cands = [c for item in (candidate or []) for c in item.split(",") if c]
    rep = api.sensors(spec, goal, cands or None, faulty, unknown or [])
    if json_:
        emit_json(rep)
        return
    _line(f"plant '{rep.plant}', {rep.goal}: {len(rep.sets)} minimal sensor set{'s' if len(rep.sets) != 1 else ''}"
          + (" (no new sensor is needed, or none of the candidates helps)" if not rep.sets else ""))
    for s in rep.sets:
        _line("  {" + ", ".join(s) + "}")
    _line("detectable with the first set: " + (", ".join(rep.detectable) or "none"))


def resgen_cmd(
    spec: str = SPEC,
    mso: Optional[list[str]] = typer.Option(None, "--mso", metavar="NAME",
                                            help="An MSO set by name (MSO1, ...) as 'fdd structure mso' numbers "
                                                 "them, for a static plant (a network) T1, ... as the default "
                                                 "selection names the sets it finds; repeatable (default: a "
                                                 "minimal selection)."),
    causality: str = typer.Option("int", "--causality", help="int (integrate the states, default), der or mixed."),
    unknown: Optional[list[str]] = UNKNOWN,
    json_: bool = JSON,
) -> None:
    """Print a sequential residual generator for MSO sets.

    One equation of the set becomes the residual; the others, in the order of
    their Hall blocks, compute the unknowns: 'integrate' a state from its
    derivative, 'differentiate' it, or solve an equation (a block of several
    equations is solved together). A set with no such order under the
    causality is reported so.
    """
    from ..api import structure as api

    rep = api.resgen(spec, mso or [], causality, unknown or [])
    if json_:
        emit_json(rep)
        return
    for g in rep.generators:
        if g.residual is None:
            _line(f"{g.mso}: no residual generator under {rep.causality} causality")
            continue
        _line(f"{g.mso} (faults: {', '.join(g.faults) or 'none'}), residual equation {g.residual}:")
        for st in g.steps:
            _line(f"  {st.how} {', '.join(st.unknowns)} from {', '.join(st.equations)}")
