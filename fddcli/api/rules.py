"""Fuzzy rule bases: load, check, show, convert, draw and evaluate (``fdd rules``, ``fdd eval``)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from ..compile.stream import EvaluateOptions
from ..errors import Issue, Named, OptionError, SpecError, UsageError, did_you_mean
from ..resources import spec_path
from .common import LoadCache, cached, input_name, is_loaded, options_of, table_chunks
from .results import Evaluation, IssueDoc, OutputRange, RuleFileReport, RulesCheck, RuleSetSummary


def pick_system(checked: dict, kind: str | None, file: str):
    """The checked system ``kind`` names: default the only one, else ``fdes``; UsageError otherwise."""
    names = ", ".join(f"'{k}'" for k in checked)
    if kind is None:
        if len(checked) == 1:
            return next(iter(checked.values()))
        if "fdes" in checked:
            return checked["fdes"]
        raise UsageError(Named(f"'{file}' holds several rule sets ({names}); choose one with {{system}}", "system"))
    if kind not in checked:
        raise UsageError(f"no rule set '{kind}' in '{file}'{did_you_mean(kind, checked)}; expected one of {names}")
    return checked[kind]


def load_rules(path, system: str | None = None, *, cache: LoadCache | None = None):
    """Load, check and compile a rule base (YAML ``kind: fuzzy``, MATLAB .fis or fuzzylite .fll).

    Parameters
    ----------
    path : str or Path
        The rule file, or the name of a shipped spec (``"motor_winding"``).
    system : str, optional
        The rule set to compile when the file holds several (default: the only
        one, else ``fdes``).
    cache : LoadCache, optional
        Where a caller running many tasks keeps compiled rule bases (default: load afresh).

    Returns
    -------
    fddcli.compile.program.CompiledSystem
        ``.input_names``, ``.output_names`` and ``.evaluate(X)``: inputs
        (n, len(input_names)) to outputs (n, len(output_names)).
    """
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..fl.program import compile_any

    if is_loaded(path):
        return path
    path = spec_path(path)

    def build():
        loaded = load_fuzzy(path)
        return compile_any(pick_system(check_fuzzy(loaded), system, path), loaded.smap.span)

    return cached(cache, "rules", path, system, build)


def _rule_file_report(path: str) -> RuleFileReport:
    from ..compile.check import check_fuzzy, load_fuzzy

    issues, model, checked, error = [], None, {}, None
    try:
        loaded = load_fuzzy(spec_path(path))
        model = loaded.model
        checked = check_fuzzy(loaded)
    except SpecError as exc:
        issues, error = [IssueDoc.of(i) for i in exc.issues], exc
    systems, inputs, outputs, rules = [], [], [], 0
    if model is not None:
        for name, system in model.systems.items():
            ins = [v.name for v in system.inputs]
            outs = [v.name for v in system.outputs]
            n = len(checked[name].rules) + sum(len(b) for b in checked[name].blocks) if name in checked else 0
            systems.append(RuleSetSummary(name=name, inputs=ins, outputs=outs, rules=n))
            inputs += [v for v in ins if v not in inputs]
            outputs += [v for v in outs if v not in outputs]
            rules += n
    return RuleFileReport(path=path, valid=error is None, issues=issues, inputs=inputs, outputs=outputs,
                          rules=rules, systems=systems, error=error)


def check_rules(paths: Sequence[str]) -> RulesCheck:
    """Validate rule files (``fdd rules check``); each report's ``.error`` is its SpecError or None."""
    return RulesCheck(files=[_rule_file_report(str(p)) for p in paths])


def evaluate(rules, data, output=None, *, options: EvaluateOptions | None = None, cache: LoadCache | None = None,
             **fields) -> Evaluation:
    """Evaluate a rule base over every row of a table (``fdd eval``).

    ``options``: an :class:`~fddcli.compile.stream.EvaluateOptions`, or its fields as keywords. Without
    ``output`` the table is one block and the result holds its ``X`` and ``Y``; with ``output`` (a path,
    '-', ``False`` for nothing) a path is read in chunks and the rows written as they go (no arrays
    kept). ``cache``: see :func:`load_rules`.

    When no rule fires for an output it takes the midpoint of the output's
    range (MATLAB's evalfis); ``no_rule_fired`` counts those samples.  A
    fuzzylite-semantics engine leaves such outputs NaN (or its ``default``):
    ``no_rule_fired`` then counts samples with a NaN output, and the ranges
    are over the defined values.
    """
    from ..compile.stream import evaluate_stream

    opts = options_of(EvaluateOptions, options, fields)
    name = input_name(rules, "<rules>")
    program = load_rules(rules, opts.system, cache=cache)
    whole = output is None
    run, X, Y = evaluate_stream(program, table_chunks(data, whole, opts.chunk_rows, opts.follow),
                                False if whole else output, opts)
    return Evaluation(
        rules=name, kind=program.name, samples=run.samples, inputs=list(program.input_names),
        outputs={n: OutputRange(**v) for n, v in run.outputs(program.output_names).items()},
        no_rule_fired=run.missing, X=X if whole else None, Y=Y if whole else None,
        output_names=tuple(program.output_names), n_rules=program.ir.n_rules, semantics=program.semantics)


#: the formats ``fdd rules convert`` writes
CONVERSIONS = ("yaml", "native", "appendix_a", "readable", "fis", "fll")


@dataclass(frozen=True)
class RuleListing:
    """One rule set's rules as ``fdd rules show`` prints them.

    ``lines`` holds one readable rule per line (fuzzylite's notation, block
    after block for a fuzzylite-semantics system); ``rows`` the same rules as
    (number, if, then, weight) cells, for MATLAB semantics only.
    """

    file: str
    system: str
    semantics: str
    blocks: int
    lines: tuple[str, ...]
    rows: tuple[tuple[str, str, str, str], ...]


def _fl_rule_texts(checked) -> list[str]:
    """A fuzzylite-semantics system's rules as written, block after block."""
    return [" ".join(r.split()) for block, _ in checked.system.fl_blocks() for r in block.rules]


def show_rules(path, system: str | None = None) -> RuleListing:
    """The rules of one rule set of a rule file (``fdd rules show``)."""
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..rules.format import format_number, format_readable

    file = str(path)
    chosen = pick_system(check_fuzzy(load_fuzzy(spec_path(file))), system, file)
    if chosen.system.semantics == "fuzzylite":
        return RuleListing(file=file, system=chosen.name, semantics="fuzzylite", blocks=len(chosen.blocks),
                           lines=tuple(_fl_rule_texts(chosen)), rows=())
    rows = []
    for k, rule in enumerate(chosen.rules, start=1):
        cond, _, rest = format_readable(rule)[3:].partition(" then ")
        rows.append((str(rule.number or k), cond, rest.split(" with ")[0], format_number(rule.weight)))
    return RuleListing(file=file, system=chosen.name, semantics="matlab", blocks=1,
                       lines=tuple(format_readable(rule) for rule in chosen.rules), rows=tuple(rows))


def convert_rules(path, to: str, system: str | None = None) -> str:
    """A rule file's text in format ``to`` (one of :data:`CONVERSIONS`; ``fdd rules convert``).

    'yaml' writes every rule set unless ``system`` names one; the other formats
    write one rule set. A fuzzylite-semantics system converts to yaml, fll or
    readable only (E333).
    """
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..rules.fis import write_fis
    from ..rules.fll import write_fll
    from ..rules.format import format_rules
    from ..spec.dump import dump_fuzzy

    file = str(path)
    loaded = load_fuzzy(spec_path(file))
    checked = check_fuzzy(loaded)
    if to == "yaml":
        if system is not None:
            pick_system(checked, system, file)
        return dump_fuzzy(loaded.model, [system] if system else None)
    chosen = pick_system(checked, system, file)
    spec = chosen.system
    if spec.semantics == "fuzzylite" and to != "fll":
        if to != "readable":
            raise SpecError(Issue("E333", f"'{file}' has fuzzylite semantics, which '{to}' cannot hold; "
                                          "convert it to yaml, fll or readable",
                                  loaded.smap.span(("systems", chosen.name, "semantics"))))
        return "".join(line + "\n" for line in _fl_rule_texts(chosen))
    if to == "fis":
        return write_fis(chosen.name, spec, chosen.rules)
    if to == "fll":
        return write_fll(chosen.name, spec, chosen.rules)
    numbered = any(r.number is not None for r in chosen.rules)
    lines = format_rules(chosen.rules, to, len(spec.inputs), len(spec.outputs), numbered)
    return "".join(line + "\n" for line in lines)


def _parse_at(text: str, names: list[str]) -> dict[str, float]:
    """``IN=V,IN=V`` as a mapping; OptionError on an unknown input or a bad number."""
    out: dict[str, float] = {}
    for part in text.split(","):
        name, sep, value = part.partition("=")
        name = name.strip()
        if not sep or name not in names:
            raise OptionError(f"expected IN=V with IN one of {', '.join(names)}, but found '{part.strip()}'"
                              + (did_you_mean(name, names) if sep else ""), "at")
        try:
            out[name] = float(value)
        except ValueError:
            raise OptionError(f"expected a number for '{name}', but found '{value.strip()}'", "at") from None
    return out


def plot_rules(path, fmt: str, system: str | None = None, surface: str | None = None, output: str | None = None,
               at: str | None = None) -> bytes:
    """A picture (``fmt`` 'svg' or 'png') of a rule set (``fdd rules plot``).

    Its membership functions (plotmf); with ``surface`` 'IN1,IN2' an output
    over two inputs (gensurf); with ``at`` 'IN=V,...' alone each rule's firing,
    implication, the aggregate and the defuzzified value (ruleview).
    """
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..fl.program import compile_any
    from ..report.rule_plots import rules_plot

    file = str(path)
    loaded = load_fuzzy(spec_path(file))
    chosen = pick_system(check_fuzzy(loaded), system, file)
    names = [v.name for v in chosen.system.inputs]
    point = _parse_at(at, names) if at else None
    pair = None
    if surface is not None:
        pair = tuple(s.strip() for s in surface.split(","))
        if len(pair) != 2 or any(p not in names for p in pair) or pair[0] == pair[1]:
            raise OptionError(f"expected two different inputs of {', '.join(names)}, but found '{surface}'",
                              "surface")
        outs = [v.name for v in chosen.system.outputs]
        if output is not None and output not in outs:
            raise OptionError(f"no output '{output}'{did_you_mean(output, outs)}; expected one of {', '.join(outs)}",
                              "output")
    program = compile_any(chosen, loaded.smap.span) if pair else None
    return rules_plot(chosen, program, pair, output, point, fmt)
