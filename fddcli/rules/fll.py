"""fuzzylite ``.fll`` files: read into a fuzzy spec tree, write back.

The FuzzyLite Language, as fuzzylite's ``FllExporter`` writes it::

    Engine: tipper
    InputVariable: service
      enabled: true
      range: 0 10
      lock-range: false
      term: poor Gaussian 0 1.5
    OutputVariable: tip
      enabled: true
      range: 0 30
      lock-range: false
      aggregation: Maximum
      defuzzifier: Centroid 101
      default: nan
      lock-previous: false
      term: cheap Triangle 0 5 10
    RuleBlock: mamdani
      enabled: true
      conjunction: Minimum
      disjunction: Maximum
      implication: Minimum
      activation: General
      rule: if service is poor or food is rancid then tip is cheap

Term classes map to MATLAB shapes with fuzzylite's own parameter order
(``Gaussian mean sigma`` is ``gaussmf [sigma mean]``, ``Bell center width
slope`` is ``gbellmf [width slope center]``, as fuzzylite's FIS importer
maps them).  The defuzzifier's resolution is fdd's ``resolution``; note that
fuzzylite integrates on that many midpoints, MATLAB and fdd on that many
points including both ends.  Issue codes: E330 syntax, E331 missing
section, E333 a term class or feature with no MATLAB equivalent, E334
settings that differ between outputs (fdd has one per system).
"""
from __future__ import annotations

import re
from typing import Sequence

from ..errors import Issue, Span, SpecError
from ..source import SourceMap
from .ast import Rule
from .format import format_number, format_rules

#: fuzzylite term class -> (MATLAB shape, permutation: MATLAB param i = fll param perm[i])
TERMS: dict[str, tuple[str, tuple[int, ...] | None]] = {
    "Triangle": ("trimf", (0, 1, 2)),
    "Trapezoid": ("trapmf", (0, 1, 2, 3)),
    "Gaussian": ("gaussmf", (1, 0)),
    "GaussianProduct": ("gauss2mf", (1, 0, 3, 2)),
    "Bell": ("gbellmf", (1, 2, 0)),
    "Sigmoid": ("sigmf", (1, 0)),
    "SigmoidDifference": ("dsigmf", (1, 0, 2, 3)),
    "SigmoidProduct": ("psigmf", (1, 0, 2, 3)),
    "ZShape": ("zmf", (0, 1)),
    "SShape": ("smf", (0, 1)),
    "PiShape": ("pimf", (0, 1, 2, 3)),
    "Constant": ("constant", (0,)),
    "Linear": ("linear", None),
}
_SHAPES = {shape: (cls, perm) for cls, (shape, perm) in TERMS.items()}
_TNORM = {"Minimum": "min", "AlgebraicProduct": "prod"}
_SNORM = {"Maximum": "max", "AlgebraicSum": "probor", "UnboundedSum": "sum"}
_DEFUZZ = {"Centroid": "centroid", "Bisector": "bisector", "MeanOfMaximum": "mom", "SmallestOfMaximum": "som",
           "LargestOfMaximum": "lom", "WeightedAverage": "wtaver", "WeightedSum": "wtsum"}
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")


def _inverse(d: dict[str, str]) -> dict[str, str]:
    return {v: k for k, v in d.items()}


class _Entry:
    __slots__ = ("key", "value", "line", "col", "vcol")

    def __init__(self, key: str, value: str, line: int, col: int, vcol: int):
        self.key, self.value, self.line, self.col, self.vcol = key, value, line, col, vcol


def _entries(text: str, file: str, issues: list[Issue]) -> list[tuple[_Entry, list[_Entry]]]:
    """Sections (a top-level ``Key: value``) with their indented entries."""
    out: list[tuple[_Entry, list[_Entry]]] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0].rstrip()
        if not body.strip():
            continue
        indent = len(body) - len(body.lstrip())
        stripped = body.strip()
        key, sep, value = stripped.partition(":")
        if not sep:
            issues.append(Issue("E330", f"expected 'key: value', but found '{stripped}'", Span(file, no, indent + 1)))
            continue
        vcol = indent + len(key) + 2 + (len(value) - len(value.lstrip())) if value.strip() else indent + len(key) + 2
        entry = _Entry(key.strip().lower(), value.strip(), no, indent + 1, vcol)
        if entry.key in [s.lower() for s in _SECTIONS]:
            out.append((entry, []))
        elif not out:
            issues.append(Issue("E330", f"expected 'Engine:' or a variable, but found '{stripped}'",
                                Span(file, no, indent + 1)))
        else:
            out[-1][1].append(entry)
    return out


def read_fll(text: str, file: str) -> tuple[dict, SourceMap]:
    """Parse ``.fll`` text into a ``kind: fuzzy`` spec tree and its source map.

    Raises
    ------
    SpecError
        E330, E331, E333 and E334 issues (all of them); schema and rule
        issues are left to ``load_tree`` and ``check_fuzzy``.
    """
    issues: list[Issue] = []
    smap = SourceMap(file)
    for p in (("fdd",), ("kind",), ()):
        smap.spans[p] = Span(file, 1, 1)
    sections = _entries(text, file, issues)
    engines = [s for s in sections if s[0].key == "engine"]
    name = engines[0][0].value if engines and engines[0][0].value else "fll"
    spath = ("systems", name)
    head = engines[0][0] if engines else None
    root = Span(file, head.line, head.col) if head else Span(file, 1, 1)
    smap.spans[("systems",)] = smap.spans[spath] = smap.key_spans[spath] = root
    if head:
        smap.spans[("name",)] = Span(file, head.line, head.vcol)
    system: dict = {}
    tree = {"fdd": 1, "kind": "fuzzy", "name": name, "systems": {name: system}}
    for entry in (engines[0][1] if engines else []):
        if entry.key == "description" and entry.value:
            system["description"] = entry.value
            smap.spans[spath + ("description",)] = Span(file, entry.line, entry.vcol)
    inputs: list[dict] = []
    outputs: list[dict] = []
    out_settings: dict[str, tuple[str, str, _Entry]] = {}
    blocks = [s for s in sections if s[0].key == "ruleblock"]
    rules: list[str] = []
    for sec, entries in sections:
        if sec.key in ("inputvariable", "outputvariable"):
            is_in = sec.key == "inputvariable"
            target = inputs if is_in else outputs
            vpath = spath + ("inputs" if is_in else "outputs", len(target))
            smap.spans[vpath[:-1]] = smap.spans.get(vpath[:-1], Span(file, sec.line, sec.col))
            target.append(_variable(sec, entries, vpath, smap, file, issues, out_settings, spath))
    for key, (skey, value, entry) in out_settings.items():
        system[skey] = value
        smap.spans[spath + (skey,)] = Span(file, entry.line, entry.vcol)
        smap.key_spans[spath + (skey,)] = Span(file, entry.line, entry.col)
    if any(v == "wtaver" or v == "wtsum" for _, v, _ in out_settings.values()):
        system["type"] = "sugeno"
    if len(blocks) > 1:
        issues.append(Issue("E333", "fdd reads one rule block per engine, but found another 'RuleBlock'",
                            Span(file, blocks[1][0].line, blocks[1][0].col)))
    rpath = spath + ("rules",)
    if blocks:
        bsec, bentries = blocks[0]
        smap.spans[rpath] = smap.key_spans[rpath] = Span(file, bsec.line, bsec.col)
        for entry in bentries:
            if entry.key == "rule":
                smap.spans[rpath + (len(rules),)] = Span(file, entry.line, entry.vcol)
                rules.append(entry.value)
            elif entry.key in ("conjunction", "disjunction", "implication", "activation"):
                _norm(entry, system, spath, smap, file, issues)
            elif entry.key == "enabled":
                _enabled(entry, file, issues)
            elif entry.key != "description":
                issues.append(Issue("E330", f"unknown key '{entry.key}' in a rule block", Span(file, entry.line,
                                                                                              entry.col)))
    else:
        issues.append(Issue("E331", "missing 'RuleBlock:' section with the rules", root))
    system["notation"] = "readable"
    system["inputs"], system["outputs"], system["rules"] = inputs, outputs, rules
    if not engines:
        issues.append(Issue("E331", "missing 'Engine:' line naming the engine", Span(file, 1, 1)))
    if issues:
        raise SpecError(issues)
    return tree, smap


def _enabled(entry: _Entry, file: str, issues: list[Issue]) -> None:
    if entry.value.lower() != "true":
        issues.append(Issue("E333", f"expected 'enabled: true' (fdd has no disabled parts), but found "
                                    f"'{entry.value}'", Span(file, entry.line, entry.vcol)))


def _norm(entry: _Entry, system: dict, spath: tuple, smap: SourceMap, file: str, issues: list[Issue]) -> None:
    value = entry.value.split()[0] if entry.value else ""
    if entry.key == "activation":
        if value in ("", "General", "none"):
            return
        if value not in _TNORM:
            issues.append(Issue("E333", f"activation '{value}' has no MATLAB equivalent; expected 'General'",
                                Span(file, entry.line, entry.vcol)))
            return
        key = "implication"  # fuzzylite 5 wrote the implication as 'activation'
    else:
        key = {"conjunction": "and", "disjunction": "or", "implication": "implication"}[entry.key]
    if value in ("", "none"):
        return
    table = _SNORM if key == "or" else _TNORM
    system[key] = table.get(value, value)
    smap.spans[spath + (key,)] = Span(file, entry.line, entry.vcol)
    smap.key_spans[spath + (key,)] = Span(file, entry.line, entry.col)


def _variable(sec: _Entry, entries: list[_Entry], vpath: tuple, smap: SourceMap, file: str, issues: list[Issue],
              out_settings: dict, spath: tuple) -> dict:
    var: dict = {"name": sec.value}
    smap.spans[vpath] = Span(file, sec.line, sec.col)
    smap.spans[vpath + ("name",)] = Span(file, sec.line, sec.vcol)
    terms: list[dict] = []
    tpath = vpath + ("terms",)
    smap.spans[tpath] = Span(file, sec.line, sec.col)
    output = vpath[-2] == "outputs"
    for entry in entries:
        span = Span(file, entry.line, entry.vcol)
        if entry.key == "range":
            parts = entry.value.split()
            if len(parts) != 2 or not all(_NUMBER.match(p) for p in parts):
                issues.append(Issue("E330", f"expected a range such as '0 10', but found '{entry.value}'", span))
                continue
            var["range"] = [float(p) for p in parts]
            smap.spans[vpath + ("range",)] = span
        elif entry.key == "term":
            term = _term(entry, span, file, issues)
            if term is not None:
                smap.spans[tpath + (len(terms),)] = span
                smap.spans[tpath + (len(terms), "params")] = span
                terms.append(term)
        elif entry.key == "description":
            if entry.value:
                var["description"] = entry.value
        elif entry.key == "enabled":
            _enabled(entry, file, issues)
        elif output and entry.key in ("aggregation", "accumulation", "defuzzifier"):
            _output_setting(sec.value, entry, span, issues, out_settings)
        elif entry.key in ("lock-range", "lock-valid", "lock-previous", "default"):
            continue
        else:
            issues.append(Issue("E330", f"unknown key '{entry.key}' in variable '{sec.value}'",
                                Span(file, entry.line, entry.col)))
    var["terms"] = terms
    return var


def _output_setting(var: str, entry: _Entry, span: Span, issues: list[Issue], out_settings: dict) -> None:
    parts = entry.value.split()
    if not parts or parts[0] == "none":
        return
    settings: list[tuple[str, str]] = []
    if entry.key in ("aggregation", "accumulation"):
        settings.append(("aggregation", _SNORM.get(parts[0], parts[0])))
    else:
        settings.append(("defuzzification", _DEFUZZ.get(parts[0], parts[0])))
        if len(parts) > 1 and parts[1].isdigit():
            settings.append(("resolution", int(parts[1])))
    for key, value in settings:
        if key in out_settings and out_settings[key][1] != value:
            issues.append(Issue("E334", f"output '{var}' sets {key} '{value}', but an earlier output sets "
                                        f"'{out_settings[key][1]}'; fdd uses one {key} per system", span))
            continue
        out_settings[key] = (key, value, entry)


def _term(entry: _Entry, span: Span, file: str, issues: list[Issue]) -> dict | None:
    parts = entry.value.split()
    if len(parts) < 2:
        issues.append(Issue("E330", f"expected 'term: name Class parameters...', but found '{entry.value}'", span))
        return None
    name, cls, raw = parts[0], parts[1], parts[2:]
    if cls not in TERMS:
        issues.append(Issue("E333", f"term class '{cls}' has no MATLAB equivalent; expected one of "
                                    f"{', '.join(repr(c) for c in TERMS)}", span))
        return None
    if not all(_NUMBER.match(p) for p in raw):
        issues.append(Issue("E330", f"expected numbers after '{cls}', but found '{' '.join(raw)}'", span))
        return None
    params = [float(p) for p in raw]
    shape, perm = TERMS[cls]
    if perm is None:
        return {"name": name, "mf": shape, "params": params}
    if len(params) == len(perm) + 1:
        if params[-1] != 1.0:
            issues.append(Issue("E333", f"term '{name}' has height {format_number(params[-1])}; MATLAB membership "
                                        "functions have height 1", span))
            return None
        params = params[:-1]
    if len(params) != len(perm):
        issues.append(Issue("E330", f"term '{name}': {cls} takes {len(perm)} parameters, but found {len(params)}",
                            span))
        return None
    return {"name": name, "mf": shape, "params": [params[i] for i in perm]}


def _fll_params(shape: str, params: Sequence[float]) -> tuple[str, list[float]]:
    cls, perm = _SHAPES[shape]
    if perm is None:
        return cls, list(params)
    out = [0.0] * len(perm)
    for i, j in enumerate(perm):
        out[j] = params[i]
    return cls, out


def _line(text: str) -> str:
    return " ".join(text.split())


def write_fll(name: str, system, rules: Sequence[Rule]) -> str:
    """The ``.fll`` text of a system (fuzzylite ``FllExporter`` layout).

    Parameters
    ----------
    name : str
        The engine's name.
    system : fddcli.spec.fuzzy.System
        The system's model.
    rules : sequence of Rule
        Its resolved rules (written in readable notation, hedges included).
    """
    readable = format_rules(rules, "readable", len(system.inputs), len(system.outputs))
    lines = [f"Engine: {name}"]
    if system.description:
        lines.append(f"  description: {_line(system.description)}")
    for kind, variables in (("InputVariable", system.inputs), ("OutputVariable", system.outputs)):
        for var in variables:
            lines += [f"{kind}: {var.name}"]
            if var.description:
                lines.append(f"  description: {_line(var.description)}")
            lines += ["  enabled: true", f"  range: {' '.join(format_number(v) for v in var.range)}",
                      "  lock-range: false"]
            if kind == "OutputVariable":
                sugeno = system.type == "sugeno"
                agg = "none" if sugeno else _inverse(_SNORM)[system.aggregation]
                defuzz = _inverse(_DEFUZZ)[system.defuzzification]
                arg = "TakagiSugeno" if sugeno else str(system.resolution)
                lines += [f"  aggregation: {agg}", f"  defuzzifier: {defuzz} {arg}", "  default: nan",
                          "  lock-previous: false"]
            for t in var.terms:
                cls, params = _fll_params(t.mf, t.params)
                lines.append(f"  term: {t.name} {cls} {' '.join(format_number(v) for v in params)}")
    lines += [f"RuleBlock: {system.type}", "  enabled: true",
              f"  conjunction: {_inverse(_TNORM)[system.and_method]}",
              f"  disjunction: {_inverse(_SNORM)[system.or_method]}",
              f"  implication: {_inverse(_TNORM)[system.implication]}", "  activation: General"]
    lines += [f"  rule: {r}" for r in readable]
    return "\n".join(lines) + "\n"
