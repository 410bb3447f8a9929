"""The sections of a rule base in a report: what it is, its terms, its rule table and its surfaces.

One section per system of each rule file (a ``.fis``, a ``.fll``, a YAML
``kind: fuzzy`` spec, or the rule bases a diagnoser spec runs): the system's
inference settings, a table of every variable's terms with their parameters,
the membership functions (:func:`~fddcli.report.rule_plots.membership_figure`),
the rule table (compact: one column per variable, long tables folded), and the
output surfaces over pairs of inputs with the others at mid-range
(:func:`~fddcli.report.rule_plots.surface_grid`), computed by the same
compiled engine as ``fdd eval``.  :class:`SystemView` carries what the verdict
says about each system (its size, semantics and warnings).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import rule_plots
from .document import Caveat, Figure, Section, Table, slug
from .inputs import Input, RuleBase, RuleUse

#: surfaces drawn per system at most (pairs of inputs times outputs); the rest are named
MAX_SURFACES = 6
#: grid points per surface axis (MATLAB's gensurf draws 15; 41 shows the term edges)
SURFACE_POINTS = 41
#: rule-table rows shown before the rest folds
RULES_SHOWN = 12
#: a system with more inputs than this gets its rules as text (a column per input would not fit)
WIDE = 8
#: variables listed by name in one group before the list is shortened to 'first … last'
GROUP_NAMES = 4
#: membership panels per figure
PANELS = 8

FORMATS = {"yaml": "YAML rule spec", "fis": "MATLAB .fis", "fll": "fuzzylite .fll"}


@dataclass
class SystemView:
    """What a report says about one system of a rule file (the verdict's row and its warnings)."""

    file: str
    name: str  # the rule spec's name
    system: str
    anchor: str
    type: str
    semantics: str
    inputs: list[str]
    outputs: list[str]
    rules: int | None  # None: the rules do not resolve
    uses: list[RuleUse] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    input_names: list[str] = field(default_factory=list)
    output_names: list[str] = field(default_factory=list)


def anchor(file: str, system: str) -> str:
    """The HTML id of the section of ``system`` of the rule file ``file``."""
    return slug(f"rules {file} {system}")


def _g(v: float) -> str:
    return f"{float(v):g}"


def _num(v: float) -> str:
    from ..rules.format import format_number

    return format_number(v)


def _var_label(var) -> str:
    unit = f" [{var.unit}]" if var.unit else ""
    return f"{var.name}{unit} on [{_g(var.range[0])}, {_g(var.range[1])}]"


def _names(names: list[str]) -> str:
    if len(names) <= GROUP_NAMES:
        return ", ".join(names)
    return f"{names[0]} … {names[-1]} ({len(names)} variables with the same terms)"


def _signature(var):
    return (var.unit, tuple(var.range), tuple((t.name, t.mf, tuple(t.params), t.height, t.expression)
                                              for t in var.terms))


def variable_groups(system) -> list[tuple[str, list]]:
    """``(role, [variables])`` in declaration order, variables of one role with equal terms grouped."""
    groups: list[tuple[str, list]] = []
    index: dict[tuple, int] = {}
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for var in variables:
            key = (role, _signature(var))
            if key in index:
                groups[index[key]][1].append(var)
            else:
                index[key] = len(groups)
                groups.append((role, [var]))
    return groups


def _settings(system) -> str:
    if system.semantics == "fuzzylite":
        blocks = [f"block {k + 1}{' ' + b.name if b.name else ''}: and {b.and_method}, or {b.or_method}, "
                  f"implication {b.implication}, activation {b.activation}" + ("" if b.enabled else " (disabled)")
                  for k, (b, _) in enumerate(system.fl_blocks())]
        outs = []
        for var in system.outputs:
            agg, defuzz, res, _ = system.fl_output(var)
            outs.append(f"{var.name}: aggregation {agg}, defuzzifier {defuzz} (resolution {res})")
        return "; ".join(blocks + outs)
    parts = [f"and {system.and_method}", f"or {system.or_method}"]
    if system.type == "mamdani":
        parts += [f"implication {system.implication}", f"aggregation {system.aggregation}",
                  f"defuzzification {system.defuzzification} (resolution {system.resolution})"]
    else:
        parts.append(f"output: {system.defuzzification} of the rule outputs")
    return ", ".join(parts)


def _use_text(use: RuleUse) -> str:
    text = f"used by the diagnoser '{use.name}' ('{use.diagnoser}') as {use.kind} rule base {use.index}"
    wired = [f"{v} reads '{s}'" for v, s in use.inputs.items()] + [f"{v} writes '{p}'" for v, p in use.outputs.items()]
    if wired:
        text += "; " + ", ".join(wired)
    if use.reverse_labels:
        text += ("; the diagnoser reads the labels of " + ", ".join(use.reverse_labels)
                 + " in reverse order (the table shows the file's rules)")
    return text + "."


def _term_rows(system) -> list[list[str]]:
    rows = []
    for role, variables in variable_groups(system):
        var = variables[0]
        for k, t in enumerate(var.terms):
            params = t.expression if t.mf == "function" else " ".join(_num(p) for p in t.params)
            if t.height != 1.0:
                params += f" (height {_num(t.height)})"
            first = k == 0
            rows.append([_names([v.name for v in variables]) if first else "", role if first else "",
                         (var.unit or "") if first else "",
                         f"[{_num(var.range[0])}, {_num(var.range[1])}]" if first else "", t.name, t.mf, params])
    return rows


def _prop_text(p) -> str:
    return " ".join([*p.hedges, p.term.name])


def _rule_table(checked) -> Table:
    """The rules as a compact table: one column per variable, a blank cell where a rule does not test it."""
    from ..rules.format import format_readable

    system = checked.system
    rules = checked.rules
    n = len(rules)
    title = f"{n} rule{'s' * (n != 1)}"
    if system.semantics == "fuzzylite":
        rows = []
        blocks = system.fl_blocks()
        for k, (block, _) in enumerate(blocks):
            rows += [[str(len(rows) + 1), *([str(k + 1)] if len(blocks) > 1 else []), " ".join(r.split())]
                     for r in block.rules]
        n = len(rows)
        return Table(["#", *(["block"] if len(blocks) > 1 else []), "rule (fuzzylite notation)"], rows,
                     f"{n} rule{'s' * (n != 1)}, as written", RULES_SHOWN)
    weights = any(r.weight != 1.0 for r in rules)
    if len(system.inputs) > WIDE:
        rows = []
        for k, r in enumerate(rules):
            cond, _, rest = format_readable(r)[3:].partition(" then ")
            rows.append([str(r.number or k + 1), cond, rest.split(" with ")[0], *([_num(r.weight)] if weights else [])])
        return Table(["#", "if", "then", *(["weight"] if weights else [])], rows,
                     title + f" ({len(system.inputs)} inputs: each rule names the ones it tests)", RULES_SHOWN)
    ors = any(r.connection == "or" and len(r.antecedent) > 1 for r in rules)
    ins = [v.name for v in system.inputs]
    outs = [v.name for v in system.outputs]
    rows = []
    for k, r in enumerate(rules):
        a = {name: [] for name in ins}
        c = {name: [] for name in outs}
        for p in r.antecedent:
            a[p.variable.name].append(_prop_text(p))
        for q in r.consequent:
            c[q.variable.name].append(_prop_text(q))
        join = f" {r.connection} "
        rows.append([str(r.number or k + 1), *(join.join(a[v]) for v in ins),
                     *([r.connection if len(r.antecedent) > 1 else ""] if ors else []),
                     *(", ".join(c[v]) for v in outs), *([_num(r.weight)] if weights else [])])
    header = ["#", *(f"if {v}" for v in ins), *(["connective"] if ors else []), *(f"then {v}" for v in outs),
              *(["weight"] if weights else [])]
    return Table(header, rows, title + ("; a blank cell: the rule does not test that input" if ins else ""),
                 RULES_SHOWN)


def surface_plan(checked) -> tuple[list[tuple[tuple[str, str], str]], int]:
    """The surfaces to draw, ``((in1, in2), output)``, and how many more there would be.

    The inputs some rule tests are paired in declaration order (1-2, 3-4, …;
    an odd last one with the one before it), each pair for every output, at
    most :data:`MAX_SURFACES`.
    """
    system = checked.system
    if system.semantics == "fuzzylite":
        used = [v.name for v in system.inputs]
    else:
        tested = {p.variable.name for r in checked.rules for p in r.antecedent}
        used = [v.name for v in system.inputs if v.name in tested] or [v.name for v in system.inputs]
    if len(used) < 2:
        return [], 0
    pairs = [(used[k], used[k + 1]) for k in range(0, len(used) - 1, 2)]
    if len(used) % 2:
        pairs.append((used[-2], used[-1]))
    plan = [(pair, o.name) for pair in pairs for o in system.outputs]
    return plan[:MAX_SURFACES], max(0, len(plan) - MAX_SURFACES)


def _held(system, pair: tuple[str, str], base: np.ndarray) -> str:
    held = [(v.name, base[k]) for k, v in enumerate(system.inputs) if v.name not in pair]
    if not held:
        return ""
    if len(held) > GROUP_NAMES:
        values = {float(b) for _, b in held}
        each = f" (each {_g(values.pop())})" if len(values) == 1 else ""
        return f"; the other {len(held)} inputs held at the midpoints of their ranges{each}"
    return "; held at mid-range: " + ", ".join(f"{n} = {_g(b)}" for n, b in held)


def _no_rule_where(grid, brief: bool = False) -> str:
    """The box of a grid's points where no rule fires: ``speed_residual = 1, current_residual 0 … 1``.

    ``brief`` leaves out an input whose whole range the box spans ('' when it spans both).
    """
    rows, cols = np.nonzero(grid.mask)

    def span(name, values, axis):
        lo, hi = values.min(), values.max()
        if brief and lo == axis[0] and hi == axis[-1]:
            return None
        return f"{name} = {_g(lo)}" if _g(lo) == _g(hi) else f"{name} {_g(lo)} … {_g(hi)}"

    parts = [span(grid.inputs[0], grid.a[cols], grid.a)]
    if grid.inputs[1] != grid.inputs[0]:
        parts.append(span(grid.inputs[1], grid.b[rows], grid.b))
    return ", ".join(p for p in parts if p)


def _no_rule_caption(system, grid) -> str:
    default = ("the output there is the midpoint of its range, MATLAB's default" if system.semantics == "matlab"
               else "the output there is undefined (NaN) or the output's default")
    return f"no rule fires on {grid.no_rule} of {grid.Z.size} grid points ({_no_rule_where(grid)}): {default}"


def _surfaces(inp_file: str, checked, program, view: SystemView) -> list:
    system = checked.system
    blocks: list = []
    outs = {v.name: v for v in system.outputs}
    ins = {v.name: v for v in system.inputs}
    if len(system.inputs) == 1:
        for o in system.outputs:
            grid = rule_plots.response_grid(checked, program, system.inputs[0].name, o.name)
            caption = (f"output {_var_label(o)} of system '{checked.name}' of '{inp_file}' over its one input "
                       f"{_var_label(system.inputs[0])} ({grid.a.size} points, computed as 'fdd eval' does)")
            if grid.no_rule:
                caption += "; " + _no_rule_caption(system, grid)
                where = _no_rule_where(grid, brief=True)
                view.warnings.append(f"no rule fires for {o.name} on {100 * grid.no_rule / grid.Z.size:.0f} % of "
                                     f"its range of {system.inputs[0].name}" + (f" ({where})" if where else ""))
            blocks.append(Figure(f"{slug(inp_file)}-{checked.name}-{o.name}", caption,
                                 rule_plots.response_figure(checked, grid), grid))
        return blocks
    plan, more = surface_plan(checked)
    gaps: dict[tuple, list[str]] = {}  # (pair, where) -> the outputs no rule reaches there
    for pair, out in plan:
        grid = rule_plots.surface_grid(checked, program, pair, out, None, SURFACE_POINTS)
        caption = (f"surface of {_var_label(outs[out])} of system '{checked.name}' of '{inp_file}' over "
                   f"{_var_label(ins[pair[0]])} and {_var_label(ins[pair[1]])} ({SURFACE_POINTS} × "
                   f"{SURFACE_POINTS} grid, computed as 'fdd eval' does)" + _held(system, pair, grid.base))
        if grid.no_rule:
            caption += "; " + _no_rule_caption(system, grid)
            gaps.setdefault((pair, _no_rule_where(grid, brief=True), grid.no_rule), []).append(out)
        title = f"{checked.name}: {out} over {pair[0]}, {pair[1]}" + (" (the others at mid-range)"
                                                                     if len(system.inputs) > 2 else "")
        blocks.append(Figure(f"{slug(inp_file)}-{checked.name}-{out}-{pair[0]}-{pair[1]}", caption,
                             rule_plots.surface_figure(checked, program, pair, out, grid=grid, title=title), grid))
    if gaps:  # one warning per system, every surface with a gap in it
        every = len(system.outputs) > 1 and all(len(n) == len(system.outputs) for n in gaps.values())
        parts = [f"{100 * count / SURFACE_POINTS ** 2:.0f} % of the {pair[0]} × {pair[1]} surface"
                 + (f" ({where})" if where else "") + ("" if every else f" for {', '.join(names)}")
                 for (pair, where, count), names in gaps.items()]
        view.warnings.append(("no rule fires for any output on " if every else "no rule fires on ") + "; ".join(parts)
                             + ("; the other inputs at mid-range" if len(system.inputs) > 2 else ""))
    if more:
        blocks.append(f"{more} more surface{'s' * (more != 1)} (other input pairs or outputs) are not drawn; draw "
                      f"any with 'fdd rules plot {inp_file} --system {checked.name} --surface IN1,IN2 --output OUT "
                      "--at IN=V,... -o surface.svg'.")
    return blocks


def _membership(inp_file: str, checked) -> list[Figure]:
    system = checked.system
    panels = []
    for role, variables in variable_groups(system):
        var = variables[0]
        label = (f"{role} {_names([v.name for v in variables])}" + (f" [{var.unit}]" if var.unit else "")
                 + f"   range [{_g(var.range[0])}, {_g(var.range[1])}]")
        panels.append((role, var, label, variables))
    figs = []
    chunks = [panels[k:k + PANELS] for k in range(0, len(panels), PANELS)]
    for k, chunk in enumerate(chunks):
        listed = "; ".join(f"{role} {_names([v.name for v in vs])}" + (f" [{vs[0].unit}]" if vs[0].unit else "")
                           + f" on [{_g(vs[0].range[0])}, {_g(vs[0].range[1])}]: terms "
                           + ", ".join(t.name for t in vs[0].terms) for role, _, _, vs in chunk)
        part = f" ({k + 1} of {len(chunks)})" if len(chunks) > 1 else ""
        caption = f"membership functions of system '{checked.name}' of '{inp_file}'{part}: {listed}"
        fig = rule_plots.membership_figure(checked, [(r, v, lab) for r, v, lab, _ in chunk],
                                           f"{checked.name}: membership functions ({system.semantics} semantics)"
                                           + part)
        figs.append(Figure(f"{slug(inp_file)}-{checked.name}-membership-{k + 1}", caption, fig))
    return figs


def _written_rules(system) -> Table:
    if system.semantics == "fuzzylite":
        texts = [r for b, _ in system.fl_blocks() for r in b.rules]
    else:
        texts = [system.rules] if isinstance(system.rules, str) else list(system.rules)
    lines = [ln for t in texts for ln in t.splitlines() if ln.strip()]
    return Table(["#", "rule as written"], [[str(k + 1), " ".join(ln.split())] for k, ln in enumerate(lines)],
                 "the rules as written (they do not resolve: see the warnings)", RULES_SHOWN)


def system_section(base: RuleBase, name: str) -> tuple[Section, SystemView]:
    """The section of one system of a rule file, and what the verdict says about it."""
    from ..compile.check import CheckedSystem
    from ..fl.program import compile_any

    system = base.loaded.model.systems[name]
    checked = base.checked.get(name)
    n_rules = None if checked is None else (len(checked.rules) if system.semantics == "matlab"
                                            else sum(len(b) for b in checked.blocks))
    view = SystemView(base.file, base.name, name, anchor(base.file, name), system.type, system.semantics,
                      [_var_label(v) for v in system.inputs], [_var_label(v) for v in system.outputs], n_rules,
                      list(base.uses.get(name, [])), [], [v.name for v in system.inputs],
                      [v.name for v in system.outputs])
    sec = Section(f"rule base '{name}': {base.file}", anchor=view.anchor)
    count = "rules that do not resolve" if n_rules is None else f"{n_rules} rule{'s' * (n_rules != 1)}"
    sec.blocks.append(f"'{base.file}' ({FORMATS[base.format]} '{base.name}'), system '{name}': {system.type} with "
                      f"{system.semantics} semantics ({_settings(system)}); {len(system.inputs)} input"
                      f"{'s' * (len(system.inputs) != 1)}, {len(system.outputs)} output"
                      f"{'s' * (len(system.outputs) != 1)}, {count}.")
    sec.blocks += [_use_text(u) for u in view.uses]
    about = system.description or (base.loaded.model.description if len(base.loaded.model.systems) == 1 else None)
    if about:
        sec.blocks.append(" ".join(about.split()))
    for issue in base.issues.get(name, []) + base.issues.get("", []):
        text = issue.render()
        view.warnings.append(text)
        sec.blocks.append(Caveat(f"fdd rules check: {text}"))
    sec.blocks.append(Table(["variable", "role", "unit", "range", "term", "shape", "parameters"], _term_rows(system),
                            "variables and their terms (parameters in the spec's order)", RULES_SHOWN * 2))
    sec.blocks += _membership(base.file, checked if checked is not None else CheckedSystem(name, system, ()))
    if checked is None:
        sec.blocks += [_written_rules(system), "No surfaces: the rules do not resolve (see the warnings above)."]
        return sec, view
    sec.blocks.append(_rule_table(checked))
    program = compile_any(checked, base.loaded.smap.span)
    sec.blocks += _surfaces(base.file, checked, program, view)
    return sec, view


def rule_sections(inp: Input) -> list[tuple[Section, SystemView]]:
    """One section per system shown of each rule base of ``inp`` (kind 'rules')."""
    return [system_section(base, name) for base in inp.rule_bases for name in base.systems]


__all__ = ["MAX_SURFACES", "RULES_SHOWN", "SURFACE_POINTS", "SystemView", "anchor", "rule_sections", "surface_plan",
           "system_section", "variable_groups"]
