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

An engine read from ``.fll`` has ``semantics: fuzzylite``: it keeps every
setting of the file (per-output aggregation, defuzzifier and resolution,
defaults, lock flags, several rule blocks with their own operators and
activation methods) and evaluates as fuzzylite 8 does (docs/engine.md).
Term classes that MATLAB also has map to MATLAB's shapes with fuzzylite's
own parameter order (``Gaussian mean sigma`` is ``gaussmf [sigma mean]``,
``Bell center width slope`` is ``gbellmf [width slope center]``, as
fuzzylite's FIS importer maps them); the others keep fuzzylite's names
(``ramp``, ``discrete``, ...) and order.  An optional last parameter is the
term's height.  ``Function`` formulas are rewritten into fdd's expression
language (``lt(x, 1)`` is ``(x < 1)``, ``fabs`` is ``abs``) and back.
Issue codes: E330 syntax, E331 missing section, E333 a feature fdd cannot
represent.
"""
from __future__ import annotations

import re
from collections import namedtuple
from typing import Sequence

from ..errors import Issue, Span, SpecError
from ..source import SourceMap
from .ast import Rule
from .format import format_number, format_rules
from .fltree import MAX_NESTING

#: fuzzylite term class -> (fdd shape, permutation: fdd param i = fll param perm[i]; None: as is)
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
    "Ramp": ("ramp", (0, 1)),
    "Rectangle": ("rectangle", (0, 1)),
    "Cosine": ("cosine", (0, 1)),
    "Concave": ("concave", (0, 1)),
    "Spike": ("spike", (0, 1)),
    "Arc": ("arc", (0, 1)),
    "Binary": ("binary", (0, 1)),
    "SemiEllipse": ("semiellipse", (0, 1)),
    "Discrete": ("discrete", None),
    "Function": ("function", None),
}
_SHAPES = {shape: (cls, perm) for cls, (shape, perm) in TERMS.items()}
TNORM_CLASSES = {"Minimum": "min", "AlgebraicProduct": "prod", "BoundedDifference": "bounded_difference",
                 "DrasticProduct": "drastic_product", "EinsteinProduct": "einstein_product",
                 "HamacherProduct": "hamacher_product", "NilpotentMinimum": "nilpotent_minimum"}
SNORM_CLASSES = {"Maximum": "max", "AlgebraicSum": "probor", "BoundedSum": "bounded_sum", "DrasticSum": "drastic_sum",
                 "EinsteinSum": "einstein_sum", "HamacherSum": "hamacher_sum",
                 "NilpotentMaximum": "nilpotent_maximum", "NormalizedSum": "normalized_sum", "UnboundedSum": "sum"}
DEFUZZ_CLASSES = {"Centroid": "centroid", "Bisector": "bisector", "MeanOfMaximum": "mom", "SmallestOfMaximum": "som",
                  "LargestOfMaximum": "lom", "WeightedAverage": "wtaver", "WeightedSum": "wtsum"}
_WEIGHTED = {"Automatic": "automatic", "TakagiSugeno": "takagi_sugeno", "Tsukamoto": "tsukamoto"}
_ACTIVATIONS = ("General", "First", "Last", "Threshold", "Highest", "Lowest", "Proportional")
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")
_PARAM = re.compile(r"[-+]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|inf)$")
#: fuzzylite's default integral-defuzzifier resolution (``IntegralDefuzzifier.default_resolution``)
FL_RESOLUTION = 1000


def _inverse(d: dict[str, str]) -> dict[str, str]:
    return {v: k for k, v in d.items()}


#: ``key: value`` of a line: the key lower case, the value stripped, 1-based line, key and value columns
_Entry = namedtuple("_Entry", "key value line col vcol")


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
    """Parse ``.fll`` text into a ``kind: fuzzy`` spec tree (``semantics: fuzzylite``) and its source map.

    Raises
    ------
    SpecError
        E330, E331 and E333 issues (all of them); schema and rule issues are
        left to ``load_tree`` and ``check_fuzzy``.
    """
    issues: list[Issue] = []
    smap = SourceMap(file)
    smap.spans.update(dict.fromkeys((("fdd",), ("kind",), ()), Span(file, 1, 1)))
    sections = _entries(text, file, issues)
    engines = [s for s in sections if s[0].key == "engine"]
    name = engines[0][0].value if engines and engines[0][0].value else "fll"
    spath = ("systems", name)
    head = engines[0][0] if engines else None
    root = Span(file, head.line, head.col) if head else Span(file, 1, 1)
    smap.spans[("systems",)] = smap.spans[spath] = smap.key_spans[spath] = root
    if head:
        smap.spans[("name",)] = Span(file, head.line, head.vcol)
    system: dict = {"semantics": "fuzzylite"}
    tree = {"fdd": 1, "kind": "fuzzy", "name": name, "systems": {name: system}}
    for entry in (engines[0][1] if engines else []):
        if entry.key == "description" and entry.value:
            system["description"] = entry.value
            smap.spans[spath + ("description",)] = Span(file, entry.line, entry.vcol)
    inputs: list[dict] = []
    outputs: list[dict] = []
    blocks: list[dict] = []
    linear: list[tuple[dict, Span]] = []
    for sec, entries in sections:
        if sec.key in ("inputvariable", "outputvariable"):
            is_in = sec.key == "inputvariable"
            target = inputs if is_in else outputs
            vpath = spath + ("inputs" if is_in else "outputs", len(target))
            smap.spans[vpath[:-1]] = smap.spans.get(vpath[:-1], Span(file, sec.line, sec.col))
            target.append(_variable(sec, entries, vpath, smap, file, issues, linear))
        elif sec.key == "ruleblock":
            bpath = spath + ("blocks", len(blocks))
            smap.spans.setdefault(bpath[:-1], Span(file, sec.line, sec.col))
            blocks.append(_block(sec, entries, bpath, smap, file, issues))
    for term, span in linear:  # fuzzylite's Linear may omit the constant (then 0)
        if len(term["params"]) == len(inputs):
            term["params"].append(0.0)
        elif len(term["params"]) != len(inputs) + 1:
            issues.append(Issue("E330", f"term '{term['name']}': Linear takes {len(inputs)} coefficients and an "
                                        f"optional constant, but found {len(term['params'])} numbers", span))
    if not blocks:
        issues.append(Issue("E331", "missing 'RuleBlock:' section with the rules", root))
    system["inputs"], system["outputs"], system["blocks"] = inputs, outputs, blocks
    if not engines:
        issues.append(Issue("E331", "missing 'Engine:' line naming the engine", Span(file, 1, 1)))
    if issues:
        raise SpecError(issues)
    return tree, smap


def _flag(entry: _Entry, file: str, issues: list[Issue]) -> bool:
    v = entry.value.lower()
    if v not in ("true", "false"):
        issues.append(Issue("E330", f"expected 'true' or 'false', but found '{entry.value}'",
                            Span(file, entry.line, entry.vcol)))
    return v == "true"


def _block(sec: _Entry, entries: list[_Entry], bpath: tuple, smap: SourceMap, file: str,
           issues: list[Issue]) -> dict:
    block: dict = {"name": sec.value}
    smap.spans[bpath] = smap.key_spans[bpath] = Span(file, sec.line, sec.col)
    rules: list[str] = []
    rpath = bpath + ("rules",)
    smap.spans[rpath] = smap.key_spans[rpath] = Span(file, sec.line, sec.col)
    for entry in entries:
        span = Span(file, entry.line, entry.vcol)
        if entry.key == "rule":
            smap.spans[rpath + (len(rules),)] = span
            rules.append(entry.value)
        elif entry.key in ("conjunction", "disjunction", "implication", "activation"):
            key, value = _operator(entry, span, issues)
            if key is not None:
                block[key] = value
                smap.spans[bpath + (key,)] = span
                smap.key_spans[bpath + (key,)] = Span(file, entry.line, entry.col)
        elif entry.key == "enabled":
            block["enabled"] = _flag(entry, file, issues)
        elif entry.key == "description":
            if entry.value:
                block["description"] = entry.value
        else:
            issues.append(Issue("E330", f"unknown key '{entry.key}' in a rule block", Span(file, entry.line,
                                                                                          entry.col)))
    block["rules"] = rules
    return block


def _operator(entry: _Entry, span: Span, issues: list[Issue]) -> tuple[str | None, str | None]:
    parts = entry.value.split()
    value = parts[0] if parts else "none"
    if entry.key == "activation":
        if value in TNORM_CLASSES:  # fuzzylite 5 wrote the implication as 'activation'
            return "implication", TNORM_CLASSES[value]
        if value == "none":
            return None, None
        if value not in _ACTIVATIONS:
            issues.append(Issue("E333", f"unknown activation '{value}'; expected one of "
                                        f"{', '.join(repr(a) for a in _ACTIVATIONS)}", span))
            return None, None
        return "activation", " ".join([value.lower()] + parts[1:])
    key = {"conjunction": "and", "disjunction": "or", "implication": "implication"}[entry.key]
    table = SNORM_CLASSES if key == "or" else TNORM_CLASSES
    if value == "none":
        return key, "none"
    if value not in table:
        kind = "s-norm" if key == "or" else "t-norm"
        issues.append(Issue("E333", f"unknown {kind} '{value}'; expected one of {', '.join(repr(c) for c in table)}",
                            span))
        return None, None
    return key, table[value]


def _variable(sec: _Entry, entries: list[_Entry], vpath: tuple, smap: SourceMap, file: str, issues: list[Issue],
              linear: list) -> dict:
    var: dict = {"name": sec.value}
    smap.spans[vpath] = Span(file, sec.line, sec.col)
    smap.spans[vpath + ("name",)] = Span(file, sec.line, sec.vcol)
    terms: list[dict] = []
    tpath = vpath + ("terms",)
    smap.spans[tpath] = Span(file, sec.line, sec.col)
    output = vpath[-2] == "outputs"
    for entry in entries:
        span = Span(file, entry.line, entry.vcol)
        key = entry.key
        if key == "range":
            parts = entry.value.split()
            if len(parts) != 2 or not all(_NUMBER.match(p) for p in parts):
                issues.append(Issue("E330", f"expected a range such as '0 10', but found '{entry.value}'", span))
                continue
            var["range"] = [float(p) for p in parts]
            smap.spans[vpath + ("range",)] = span
        elif key == "term":
            term = _term(entry, span, file, issues)
            if term is not None:
                smap.spans[tpath + (len(terms),)] = span
                smap.spans[tpath + (len(terms), "params")] = span
                smap.spans[tpath + (len(terms), "expression")] = span
                if term["mf"] == "linear":
                    linear.append((term, span))
                terms.append(term)
        elif key == "description":
            if entry.value:
                var["description"] = entry.value
        elif key in ("enabled", "lock-range") or (output and key == "lock-previous"):
            var[key] = _flag(entry, file, issues)
            smap.spans[vpath + (key,)] = span
        elif key == "lock-valid":
            continue
        elif output and key in ("aggregation", "accumulation"):
            value = entry.value.split()[0] if entry.value else "none"
            if value != "none" and value not in SNORM_CLASSES:
                issues.append(Issue("E333", f"unknown s-norm '{value}'; expected one of "
                                            f"{', '.join(repr(c) for c in SNORM_CLASSES)}", span))
                continue
            var["aggregation"] = SNORM_CLASSES.get(value, "none")
            smap.spans[vpath + ("aggregation",)] = span
        elif output and key == "defuzzifier":
            _defuzzifier(var, entry, span, issues)
            smap.spans[vpath + ("defuzzification",)] = smap.spans[vpath + ("resolution",)] = span
        elif output and key == "default":
            if entry.value.lower() != "nan":
                if not _NUMBER.match(entry.value):
                    issues.append(Issue("E330", f"expected a number or 'nan', but found '{entry.value}'", span))
                    continue
                var["default"] = float(entry.value)
                smap.spans[vpath + ("default",)] = span
        else:
            issues.append(Issue("E330", f"unknown key '{entry.key}' in variable '{sec.value}'",
                                Span(file, entry.line, entry.col)))
    var["terms"] = terms
    return var


def _defuzzifier(var: dict, entry: _Entry, span: Span, issues: list[Issue]) -> None:
    parts = entry.value.split()
    if not parts or parts[0] == "none":
        return
    if parts[0] not in DEFUZZ_CLASSES:
        issues.append(Issue("E333", f"unknown defuzzifier '{parts[0]}'; expected one of "
                                    f"{', '.join(repr(c) for c in DEFUZZ_CLASSES)}", span))
        return
    var["defuzzification"] = DEFUZZ_CLASSES[parts[0]]
    weighted = parts[0].startswith("Weighted")
    if len(parts) > 2:
        issues.append(Issue("E330", f"expected '{parts[0]} [parameter]', but found '{entry.value}'", span))
    elif weighted:
        kind = parts[1] if len(parts) > 1 else "Automatic"
        if kind not in _WEIGHTED:
            issues.append(Issue("E330", f"expected 'Automatic', 'TakagiSugeno' or 'Tsukamoto' after '{parts[0]}', "
                                        f"but found '{kind}'", span))
        else:
            var["weighted"] = _WEIGHTED[kind]
    elif len(parts) > 1 and not parts[1].isdigit():
        issues.append(Issue("E330", f"expected a resolution after '{parts[0]}', but found '{parts[1]}'", span))
    else:
        var["resolution"] = int(parts[1]) if len(parts) > 1 else FL_RESOLUTION


def _term(entry: _Entry, span: Span, file: str, issues: list[Issue]) -> dict | None:
    parts = entry.value.split()
    if len(parts) < 2:
        issues.append(Issue("E330", f"expected 'term: name Class parameters...', but found '{entry.value}'", span))
        return None
    name, cls, raw = parts[0], parts[1], parts[2:]
    if cls not in TERMS:
        issues.append(Issue("E333", f"unknown term class '{cls}'; expected one of "
                                    f"{', '.join(repr(c) for c in TERMS)}", span))
        return None
    shape, perm = TERMS[cls]
    if cls == "Function":
        formula = entry.value.split(None, 2)[2] if len(parts) > 2 else ""
        try:
            return {"name": name, "mf": "function", "expression": fl_to_fdd_formula(formula)}
        except ValueError as exc:
            issues.append(Issue("E333", f"term '{name}': {exc}", span))
            return None
    if not all(_PARAM.match(p) for p in raw):
        issues.append(Issue("E330", f"expected numbers after '{cls}', but found '{' '.join(raw)}'", span))
        return None
    params = [float(p) for p in raw]
    term: dict = {"name": name, "mf": shape}
    if perm is None:  # Linear and Discrete as written; a Discrete's odd last number is its height
        if cls == "Discrete" and len(params) % 2:
            term["height"] = params.pop()
        term["params"] = params
        return term
    if len(params) == len(perm) + 1 and cls != "Constant":
        term["height"] = params.pop()
    if len(params) != len(perm):
        issues.append(Issue("E330", f"term '{name}': {cls} takes {len(perm)} parameters (and an optional height), "
                                    f"but found {len(params)}", span))
        return None
    term["params"] = [params[i] for i in perm]
    return term


# ------------------------------------------------------------- Function formulas
_FTOKEN = re.compile(r"\s*(?:(?P<num>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_.]*)"
                     r"|(?P<op>\*\*|<=|>=|==|!=|[-+*/^(),<>%!~]))")
_FL_CMP = {"lt": "<", "le": "<=", "gt": ">", "ge": ">=", "eq": "==", "neq": "!="}
_CMP_FL = {v: k for k, v in _FL_CMP.items()}
#: functions both languages have (fuzzylite name -> fdd name)
_FL_FUNCS = {"sqrt": "sqrt", "exp": "exp", "log": "log", "sin": "sin", "cos": "cos", "tanh": "tanh", "fabs": "abs",
             "abs": "abs", "min": "min", "max": "max"}


def _ftokens(text: str) -> list[str]:
    out, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        m = _FTOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ValueError(f"unexpected character '{text[pos:].strip()[:1]}' in the formula '{text}'")
        out.append(m.group(0).strip())
        pos = m.end()
    return out


def _groups(tokens: list[str], i: int) -> tuple[list[list[str]], int]:
    """Split the comma-separated arguments after ``tokens[i] == '('``; returns them and the index after ')'."""
    depth, args, cur = 0, [], []
    j = i + 1
    while j < len(tokens):
        t = tokens[j]
        if t == "(":
            depth += 1
        elif t == ")":
            if depth == 0:
                args.append(cur)
                return args, j + 1
            depth -= 1
        elif t == "," and depth == 0:
            args.append(cur)
            cur = []
            j += 1
            continue
        cur.append(t)
        j += 1
    raise ValueError("unbalanced parentheses in the formula")


def _join(tokens: list[str]) -> str:
    """Tokens as text with one canonical spacing (``f(a, b) * (c < d)``), so conversions reach a fixed point."""
    out = ""
    for i, t in enumerate(tokens):
        prev = tokens[i - 1] if i else ""
        glue = i == 0 or t in (")", ",") or prev == "(" or (t == "(" and re.match(r"[A-Za-z_]", prev))
        out += t if glue else " " + t
    return out


def _call(name: str, args: list[list[str]]) -> list[str]:
    """The tokens of ``name(arg, ...)``."""
    out = [name, "("]
    for k, a in enumerate(args):
        out += ([","] if k else []) + a
    return out + [")"]


def _fl_to_fdd(tokens: list[str], depth: int = 0) -> list[str]:
    if depth > MAX_NESTING:
        raise ValueError(f"the formula's function calls are nested too deeply: expected at most {MAX_NESTING} levels")
    out, i = [], 0
    while i < len(tokens):
        t = tokens[i]
        if t in ("%", "!", "~"):
            raise ValueError(f"the operator '{t}' is not in fdd's expression language")
        if re.match(r"[A-Za-z_]", t) and i + 1 < len(tokens) and tokens[i + 1] == "(":
            args, i = _groups(tokens, i + 1)
            conv = [_fl_to_fdd(a, depth + 1) for a in args]
            if t in _FL_CMP:
                if len(conv) != 2:
                    raise ValueError(f"'{t}' takes 2 arguments, but found {len(conv)}")
                out += ["(", *conv[0], _FL_CMP[t], *conv[1], ")"]
            elif t in _FL_FUNCS:
                out += _call(_FL_FUNCS[t], conv)
            else:
                raise ValueError(f"the function '{t}' is not in fdd's expression language (it has "
                                 f"{', '.join(sorted(set(_FL_FUNCS) | set(_FL_CMP)))})")
            continue
        out.append(t)
        i += 1
    return out


def fl_to_fdd_formula(formula: str) -> str:
    """A fuzzylite ``Function`` formula in fdd's expression language (comparisons as operators)."""
    if not formula.strip():
        raise ValueError("a Function term needs a formula")
    return _join(_fl_to_fdd(_ftokens(formula)))


def _split_cmp(tokens: list[str]) -> int | None:
    depth = 0
    for k, t in enumerate(tokens):
        depth += t == "("
        depth -= t == ")"
        if depth == 0 and t in _CMP_FL:
            return k
    return None


def _fdd_to_fl(tokens: list[str]) -> list[str]:
    # a comparison is the loosest operator of fdd's grammar: it splits its whole group
    k = _split_cmp(tokens)
    if k is not None:
        return _call(_CMP_FL[tokens[k]], [_fdd_to_fl(tokens[:k]), _fdd_to_fl(tokens[k + 1:])])
    out, i = [], 0
    while i < len(tokens):
        t = tokens[i]
        if t == "**":
            out.append("^")
            i += 1
        elif t == "(":
            (inner,), i = _groups(tokens, i)
            conv = _fdd_to_fl(inner)
            out += conv if _split_cmp(inner) is not None else ["(", *conv, ")"]
        elif re.match(r"[A-Za-z_]", t) and i + 1 < len(tokens) and tokens[i + 1] == "(":
            args, i = _groups(tokens, i + 1)
            conv = [_fdd_to_fl(a) for a in args]
            if t == "where":
                raise ValueError("fuzzylite's formulas have no 'where'")
            if t == "clip":
                out += _call("min", [_call("max", conv[:2]), conv[2]])
            else:
                out += _call("fabs" if t == "abs" else t, conv)
        else:
            out.append(t)
            i += 1
    return out


def fdd_to_fl_formula(expression: str) -> str:
    """fdd's expression text as a fuzzylite formula (``a < b`` is ``lt(a, b)``, ``abs`` is ``fabs``)."""
    return _join(_fdd_to_fl(_ftokens(expression)))


def fl_params(shape: str, params: Sequence[float]) -> tuple[str, list[float]]:
    """The fuzzylite class of fdd shape ``shape`` and ``params`` in that class's order (see :data:`TERMS`)."""
    cls, perm = _SHAPES[shape]
    if perm is None:
        return cls, list(params)
    out = [0.0] * len(perm)
    for i, j in enumerate(perm):
        out[j] = params[i]
    return cls, out


def _line(text: str) -> str:
    return " ".join(text.split())


def _term_line(t) -> str:
    if t.mf == "function":
        try:
            return f"  term: {t.name} Function {fdd_to_fl_formula(t.expression)}"
        except ValueError as exc:
            raise SpecError(Issue("E333", f"term '{t.name}': {exc}")) from None
    cls, params = fl_params(t.mf, t.params)
    if t.height != 1.0:
        params = list(params) + [t.height]
    return f"  term: {t.name} {cls} {' '.join(format_number(v) for v in params)}".rstrip()


def _flag_text(v: bool) -> str:
    return "true" if v else "false"


def write_fll(name: str, system, rules: Sequence[Rule]) -> str:
    """The ``.fll`` text of a system (fuzzylite ``FllExporter`` layout).

    Parameters
    ----------
    name : str
        The engine's name.
    system : fddcli.spec.fuzzy.System
        The system's model.
    rules : sequence of Rule
        Its resolved rules (written in readable notation, hedges included);
        a ``semantics: fuzzylite`` system writes its rule blocks' texts.
    """
    fl = system.semantics == "fuzzylite"
    snorm, tnorm, defuzz = _inverse(SNORM_CLASSES), _inverse(TNORM_CLASSES), _inverse(DEFUZZ_CLASSES)
    snorm["none"] = tnorm["none"] = "none"
    weighted = _inverse(_WEIGHTED)
    lines = _heading("Engine", name, system.description)
    for kind, variables in (("InputVariable", system.inputs), ("OutputVariable", system.outputs)):
        for var in variables:
            lines += _heading(kind, var.name, var.description)
            lines += [f"  enabled: {_flag_text(var.enabled)}",
                      f"  range: {' '.join(format_number(v) for v in var.range)}",
                      f"  lock-range: {_flag_text(var.lock_range)}"]
            if kind == "OutputVariable":
                if fl:
                    agg, method, resolution, kind_w = system.fl_output(var)
                    d = defuzz[method]
                    if method in ("wtaver", "wtsum"):
                        d += "" if kind_w == "automatic" else f" {weighted[kind_w]}"
                    elif resolution != FL_RESOLUTION:
                        d += f" {resolution}"
                else:  # MATLAB's settings are the system's, the resolution always written
                    sugeno = system.type == "sugeno"
                    agg = "none" if sugeno else system.aggregation
                    d = f"{defuzz[system.defuzzification]} {'TakagiSugeno' if sugeno else system.resolution}"
                default = "nan" if var.default is None else format_number(var.default)
                lines += [f"  aggregation: {snorm[agg]}", f"  defuzzifier: {d}", f"  default: {default}",
                          f"  lock-previous: {_flag_text(var.lock_previous)}"]
            lines += [_term_line(t) for t in var.terms]
    if fl:
        blocks = [(b.name, b.description, b.enabled, b.and_method, b.or_method, b.implication, b.activation,
                   [_line(r) for r in b.rules]) for b, _ in system.fl_blocks()]
    else:
        blocks = [(system.type, None, True, system.and_method, system.or_method, system.implication, "general",
                   format_rules(rules, "readable", len(system.inputs), len(system.outputs)))]
    for block, description, enabled, conj, disj, imp, activation, texts in blocks:
        lines.append(f"RuleBlock: {block}".rstrip())
        if description:
            lines.append(f"  description: {_line(description)}")
        words = activation.split()
        activation = " ".join([next(a for a in _ACTIVATIONS if a.lower() == words[0])] + words[1:])
        lines += [f"  enabled: {_flag_text(enabled)}", f"  conjunction: {tnorm[conj]}",
                  f"  disjunction: {snorm[disj]}", f"  implication: {tnorm[imp]}", f"  activation: {activation}"]
        lines += [f"  rule: {r}" for r in texts]
    return "\n".join(lines) + "\n"


def _heading(kind: str, name: str, description: str | None) -> list[str]:
    """``Kind: name`` and its ``description:`` line when it has one (an engine's or a variable's)."""
    return [f"{kind}: {name}"] + ([f"  description: {_line(description)}"] if description else [])
