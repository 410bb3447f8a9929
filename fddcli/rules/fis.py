"""MATLAB Fuzzy Logic Toolbox ``.fis`` files: read into a fuzzy spec tree, write back.

A ``.fis`` file (as ``writefis`` saves it) is INI-like::

    [System]
    Name='tipper'
    Type='mamdani'
    Version=2.0
    NumInputs=2
    NumOutputs=1
    NumRules=3
    AndMethod='min'
    OrMethod='max'
    ImpMethod='min'
    AggMethod='max'
    DefuzzMethod='centroid'

    [Input1]
    Name='service'
    Range=[0 10]
    NumMFs=3
    MF1='poor':'gaussmf',[1.5 0]
    ...
    [Rules]
    1 1, 1 (1) : 2

:func:`read_fis` returns the plain tree of a ``kind: fuzzy`` spec with one
system named after ``Name``, and a :class:`~fddcli.spec.loader.SourceMap`
that points every value at its ``.fis`` line, so schema and rule issues are
reported there.  Issue codes: E330 syntax, E331 missing section or key,
E332 a count (``NumInputs``, ``NumMFs``, ...) that disagrees with the file.
``.fis`` has no resolution setting: it is dropped on export (MATLAB
evaluates on 101 points, fdd's default).
"""
from __future__ import annotations

import re
from collections import namedtuple
from typing import Sequence

from ..errors import Issue, Span, SpecError
from ..source import SourceMap
from .ast import Rule
from .format import format_number, format_rules

_SECTION = re.compile(r"\[\s*([A-Za-z]+)\s*([0-9]*)\s*\]$")
_KEYVAL = re.compile(r"([A-Za-z][A-Za-z0-9]*)\s*=\s*(.*)$")
_MF = re.compile(r"'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*$")
_NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")

#: [System] key -> spec key
_SYSTEM_KEYS = {"Type": "type", "AndMethod": "and", "OrMethod": "or", "ImpMethod": "implication",
                "AggMethod": "aggregation", "DefuzzMethod": "defuzzification"}
#: keys read and checked, but not stored
_COUNT_KEYS = {"Version", "NumInputs", "NumOutputs", "NumRules", "NumMFs"}


#: a line of a section: its 1-based number and column and its stripped text
_Line = namedtuple("_Line", "no col text")


def _numbers(text: str) -> list[float] | None:
    parts = [p for p in re.split(r"[\s,;]+", text.strip()) if p]
    if not all(_NUMBER.match(p) for p in parts):
        return None
    return [float(p) for p in parts]


def read_fis(text: str, file: str) -> tuple[dict, SourceMap]:
    """Parse ``.fis`` text into a ``kind: fuzzy`` spec tree and its source map.

    Parameters
    ----------
    text : str
        The file's contents.
    file : str
        The name used in spans.

    Raises
    ------
    SpecError
        E330-E332 issues of the file's structure (all of them); schema and
        rule issues are left to ``load_tree`` and ``check_fuzzy``.
    """
    smap = SourceMap(file)
    issues: list[Issue] = []
    sections: list[tuple[str, int | None, _Line, list[_Line]]] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.strip()
        if not stripped or stripped.startswith("%"):
            continue
        line = _Line(no, len(raw) - len(raw.lstrip()) + 1, stripped)
        m = _SECTION.match(stripped)
        if m:
            sections.append((m.group(1), int(m.group(2)) if m.group(2) else None, line, []))
        elif not sections:
            issues.append(Issue("E330", f"expected a section header such as '[System]', but found '{stripped}'",
                                Span(file, no, line.col)))
        else:
            sections[-1][3].append(line)
    if issues:
        raise SpecError(issues)
    smap.spans.update(dict.fromkeys((("fdd",), ("kind",), ()), Span(file, 1, 1)))
    by_kind: dict[str, list] = {}
    for sec in sections:
        by_kind.setdefault(sec[0], []).append(sec)
    for kind, secs in by_kind.items():
        if kind not in ("System", "Input", "Output", "Rules"):
            issues.append(Issue("E330", f"unknown section '[{kind}]'; expected [System], [InputN], [OutputN] "
                                        "or [Rules]", Span(file, secs[0][2].no, secs[0][2].col)))
    if "System" not in by_kind:
        raise SpecError(issues + [Issue("E331", "missing section '[System]'", Span(file, 1, 1))])
    _, _, sys_head, sys_lines = by_kind["System"][0]
    values = _keyvals(sys_lines, "System", file, issues)
    name_v = values.get("Name")
    name = _string(name_v, file, issues) if name_v else None
    if name is None:
        name = "fis"
        if name_v is None:
            issues.append(Issue("E331", "missing key 'Name' in section [System]", Span(file, sys_head.no, sys_head.col)))
    spath = ("systems", name)
    smap.spans[("systems",)] = smap.spans[spath] = smap.key_spans[spath] = Span(file, sys_head.no, sys_head.col)
    system: dict = {}
    tree = {"fdd": 1, "kind": "fuzzy", "name": name, "systems": {name: system}}
    if name_v:
        smap.spans[("name",)] = Span(file, *name_v[:2])
    for key, (line, vcol, raw) in values.items():
        if key in _SYSTEM_KEYS:
            skey = _SYSTEM_KEYS[key]
            value = _string((line, vcol, raw), file, issues)
            if value is not None:
                system[skey] = value
                smap.spans[spath + (skey,)] = Span(file, line, vcol)
                smap.key_spans[spath + (skey,)] = Span(file, line, 1)
        elif key not in _COUNT_KEYS and key != "Name":
            issues.append(Issue("E330", f"unknown key '{key}' in section [System]", Span(file, line, 1)))
    system["notation"] = "native"
    for kind, skey in (("Input", "inputs"), ("Output", "outputs")):
        variables = _variables(by_kind.get(kind, []), kind, spath + (skey,), smap, file, issues)
        system[skey] = variables
        count = values.get("NumInputs" if kind == "Input" else "NumOutputs")
        _check_count(count, len(variables), f"{kind.lower()} sections", file, issues)
        if not variables:
            issues.append(Issue("E331", f"missing section '[{kind}1]'", smap.span(spath)))
    rules: list[str] = []
    rpath = spath + ("rules",)
    if "Rules" in by_kind:
        _, _, rhead, rlines = by_kind["Rules"][0]
        smap.spans[rpath] = smap.key_spans[rpath] = Span(file, rhead.no, rhead.col)
        for k, line in enumerate(rlines):
            rules.append(line.text)
            smap.spans[rpath + (k,)] = Span(file, line.no, line.col)
            smap.styles[rpath + (k,)] = ""
    else:
        issues.append(Issue("E331", "missing section '[Rules]'", smap.span(spath)))
    system["rules"] = rules
    _check_count(values.get("NumRules"), len(rules), "rules in [Rules]", file, issues)
    if issues:
        raise SpecError(issues)
    return tree, smap


def _keyvals(lines: Sequence[_Line], section: str, file: str,
             issues: list[Issue]) -> dict[str, tuple[int, int, str]]:
    """``Key=Value`` lines of a section -> key: (line, value column, raw value)."""
    out: dict[str, tuple[int, int, str]] = {}
    for line in lines:
        m = _KEYVAL.match(line.text)
        if not m:
            issues.append(Issue("E330", f"expected 'Key=Value' in section [{section}], but found '{line.text}'",
                                Span(file, line.no, line.col)))
            continue
        key = m.group(1)
        if key in out:
            issues.append(Issue("E330", f"duplicate key '{key}' in section [{section}] (first at line "
                                        f"{out[key][0]})", Span(file, line.no, line.col)))
            continue
        out[key] = (line.no, line.col + m.start(2), m.group(2).strip())
    return out


def _string(v: tuple[int, int, str], file: str, issues: list[Issue]) -> str | None:
    line, col, raw = v
    if len(raw) >= 2 and raw[0] == raw[-1] == "'":
        return raw[1:-1]
    issues.append(Issue("E330", f"expected a quoted text such as 'min', but found '{raw}'", Span(file, line, col)))
    return None


def _check_count(v: tuple[int, int, str] | None, actual: int, what: str, file: str, issues: list[Issue]) -> None:
    if v is None:
        return
    line, col, raw = v
    if not _NUMBER.match(raw) or float(raw) != actual:
        issues.append(Issue("E332", f"the count says '{raw}', but the file has {actual} {what}", Span(file, line, col)))


def _variables(secs: list, kind: str, path: tuple, smap: SourceMap, file: str, issues: list[Issue]) -> list[dict]:
    numbered = sorted((s for s in secs if s[1] is not None), key=lambda s: s[1])
    for s in secs:
        if s[1] is None:
            issues.append(Issue("E330", f"section '[{kind}]' needs a number, as in '[{kind}1]'",
                                Span(file, s[2].no, s[2].col)))
    out: list[dict] = []
    for k, (_, num, head, lines) in enumerate(numbered):
        if num != k + 1:
            issues.append(Issue("E331", f"expected section '[{kind}{k + 1}]' next, but found '[{kind}{num}]'",
                                Span(file, head.no, head.col)))
            break
        vpath = path + (k,)
        smap.spans[path] = smap.spans.get(path, Span(file, head.no, head.col))
        smap.spans[vpath] = Span(file, head.no, head.col)
        values = _keyvals(lines, f"{kind}{num}", file, issues)
        var: dict = {}
        if "Name" in values:
            vname = _string(values["Name"], file, issues)
            if vname is not None:
                var["name"] = vname
                smap.spans[vpath + ("name",)] = Span(file, *values["Name"][:2])
        else:
            issues.append(Issue("E331", f"missing key 'Name' in section [{kind}{num}]", Span(file, head.no, head.col)))
        if "Range" in values:
            line, col, raw = values["Range"]
            nums = _numbers(raw[1:-1]) if raw.startswith("[") and raw.endswith("]") else None
            if nums is None:
                issues.append(Issue("E330", f"expected a range such as '[0 10]', but found '{raw}'",
                                    Span(file, line, col)))
            else:
                var["range"] = nums
                smap.spans[vpath + ("range",)] = Span(file, line, col)
        else:
            issues.append(Issue("E331", f"missing key 'Range' in section [{kind}{num}]", Span(file, head.no, head.col)))
        mfs = sorted(((int(key[2:]), v) for key, v in values.items() if re.fullmatch(r"MF[0-9]+", key)),
                     key=lambda kv: kv[0])
        terms: list[dict] = []
        tpath = vpath + ("terms",)
        for j, (mnum, (line, col, raw)) in enumerate(mfs):
            if mnum != j + 1:
                issues.append(Issue("E331", f"expected 'MF{j + 1}' next in section [{kind}{num}], but found "
                                            f"'MF{mnum}'", Span(file, line, 1)))
                break
            m = _MF.match(raw)
            nums = _numbers(m.group(3)) if m else None
            if nums is None:
                issues.append(Issue("E330", "expected a membership function such as "
                                            f"'poor':'trimf',[0 0 5], but found '{raw}'", Span(file, line, col)))
                continue
            terms.append({"name": m.group(1), "mf": m.group(2), "params": nums})
            smap.spans[tpath + (j,)] = Span(file, line, col)
            smap.spans[tpath + (j, "name")] = Span(file, line, col)
            smap.spans[tpath + (j, "mf")] = Span(file, line, col + m.start(2) - 1)
            smap.spans[tpath + (j, "params")] = Span(file, line, col + m.start(3) - 1)
        var["terms"] = terms
        smap.spans[tpath] = Span(file, head.no, head.col)
        _check_count(values.get("NumMFs"), len(terms), f"membership functions in [{kind}{num}]", file, issues)
        for key, (line, _, _) in values.items():
            if key not in ("Name", "Range", "NumMFs") and not re.fullmatch(r"MF[0-9]+", key):
                issues.append(Issue("E330", f"unknown key '{key}' in section [{kind}{num}]", Span(file, line, 1)))
        out.append(var)
    return out


def _fis_numbers(values: Sequence[float]) -> str:
    return "[" + " ".join(format_number(v) for v in values) + "]"


def write_fis(name: str, system, rules: Sequence[Rule]) -> str:
    """The ``.fis`` text of a system (MATLAB ``writefis`` layout).

    Parameters
    ----------
    name : str
        The system's name (``Name=``).
    system : fddcli.spec.fuzzy.System
        The system's model.
    rules : sequence of Rule
        Its resolved rules.

    Raises
    ------
    SpecError
        E312 when a rule uses a hedge MATLAB cannot express.
    """
    native = format_rules(rules, "native", len(system.inputs), len(system.outputs))
    lines = [
        "[System]", f"Name='{name}'", f"Type='{system.type}'", "Version=2.0",
        f"NumInputs={len(system.inputs)}", f"NumOutputs={len(system.outputs)}", f"NumRules={len(rules)}",
        f"AndMethod='{system.and_method}'", f"OrMethod='{system.or_method}'",
        f"ImpMethod='{system.implication}'", f"AggMethod='{system.aggregation}'",
        f"DefuzzMethod='{system.defuzzification}'",
    ]
    for kind, variables in (("Input", system.inputs), ("Output", system.outputs)):
        for k, var in enumerate(variables, start=1):
            lines += ["", f"[{kind}{k}]", f"Name='{var.name}'", f"Range={_fis_numbers(var.range)}",
                      f"NumMFs={len(var.terms)}"]
            lines += [f"MF{j}='{t.name}':'{t.mf}',{_fis_numbers(t.params)}" for j, t in enumerate(var.terms, start=1)]
    lines += ["", "[Rules]"] + native
    return "\n".join(lines) + "\n"

