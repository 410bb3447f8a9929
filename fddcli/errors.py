"""Error hierarchy, source spans and issues (stdlib only).

Every error fdd raises derives from :class:`FddError` and carries the exit
code the command line maps it to (:class:`ExitCode`; README.md shows the table).
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from enum import IntEnum


class ExitCode(IntEnum):
    """Process exit codes; the single source of the table in fdd(1)."""

    OK = 0
    FAULT = 1
    USAGE = 2
    SPEC = 3
    DATA = 4
    NUMERIC = 5
    INTERNAL = 70
    INTERRUPTED = 130


EXIT_CODE_MEANINGS: dict[ExitCode, str] = {
    ExitCode.OK: "success; for detect and diagnose: no fault found",
    ExitCode.FAULT: "the run completed and found a fault (--exit-zero turns this off)",
    ExitCode.USAGE: "bad command line",
    ExitCode.SPEC: "invalid spec (YAML, schema, rule notation, semantics)",
    ExitCode.DATA: "invalid data (missing columns, non-numeric or non-finite values)",
    ExitCode.NUMERIC: "numerical failure (a solver did not converge)",
    ExitCode.INTERNAL: "internal error (traceback only with --debug)",
    ExitCode.INTERRUPTED: "interrupted",
}


#: what each group of error codes covers (fdd-spec(5) DIAGNOSTICS; SARIF rule help)
CODE_GROUPS: dict[str, str] = {
    "E1": "YAML and the spec loader: unreadable or invalid YAML, duplicate keys, format version, kind",
    "E2": "the schema of the spec kind: unknown or missing keys, wrong types, values the kind rejects",
    "E3": "rule notation: MATLAB rule lists, super events, readable if-then rules",
    "E4": "names and semantics of fuzzy systems: unknown variables and terms, rule arity",
    "E5": "discrete-event models: places, events, transition matrices, initial states",
    "E6": "plants, expressions, fault models and scenarios",
    "E7": "PCA monitors and detection, observer gain files",
    "E8": "diagnosers and fault estimation",
    "E9": "model files of other tools (.gen, .fsm) and data files",
    "F": "a fault isolated by a diagnoser",
}


def code_help(code: str) -> str:
    """What an error code's group covers (the longest matching prefix of :data:`CODE_GROUPS`)."""
    return next((CODE_GROUPS[code[:n]] for n in range(len(code), 0, -1) if code[:n] in CODE_GROUPS), "fdd issue")


@dataclass(frozen=True)
class Span:
    """A 1-based position in a source file."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Issue:
    """One problem found in a spec: a code, a message and where it is."""

    code: str
    message: str
    span: Span | None = None
    severity: str = "error"

    def render(self) -> str:
        where = f"{self.span}: " if self.span else ""
        return f"{where}{self.severity}[{self.code}]: {self.message}"

    def as_dict(self) -> dict:
        d = {"code": self.code, "message": self.message, "severity": self.severity}
        if self.span:
            d.update(file=self.span.file, line=self.span.line, col=self.span.col)
        return d


class Named(str):
    """An error message that names parameters of a library function: ``{name}`` fields in the template.

    Its text (what ``str()`` and a caller of :mod:`fddcli.api` see) names each parameter as the
    function does (``window``); :meth:`with_flags` names the command line's option instead
    (``--window``; an underscore becomes a dash, ``flags`` overrides), which is what a command prints,
    so the library does not speak in flags while command-line messages stay as they were. Only the
    fields listed in ``names`` are replaced; other braces are text.
    """

    def __new__(cls, template: str, *names: str, flags: dict[str, str] | None = None):
        text = template
        for name in names:
            text = text.replace("{" + name + "}", name)
        self = super().__new__(cls, text)
        self.template, self.names, self.flags = template, names, dict(flags or {})
        return self

    def with_flags(self) -> str:
        """The message with each parameter as its command-line option."""
        text = self.template
        for name in self.names:
            text = text.replace("{" + name + "}", self.flags.get(name, "--" + name.replace("_", "-")))
        return text


def command_line_text(text: str) -> str:
    """``text`` as a command prints it: a :class:`Named` message with its flags, any other as it is."""
    return text.with_flags() if isinstance(text, Named) else text


def command_line_render(exc: "FddError") -> str:
    """How the command line prints ``exc``: its :meth:`FddError.render` with a :class:`Named`
    message naming the options (``--window``) instead of the parameters (``window``)."""
    rendered = exc.render()
    messages = [*exc.args, *(issue.message for issue in getattr(exc, "issues", ()))]
    for text in messages:
        if isinstance(text, Named):
            rendered = rendered.replace(str(text), text.with_flags())
    return rendered


class FddError(Exception):
    """Base of every error fdd raises on purpose."""

    exit_code: ExitCode = ExitCode.INTERNAL

    def render(self) -> str:
        return f"error: {self}"


class UsageError(FddError, ValueError):
    """A bad command line (exit 2); with ``file`` (a path on the command line, such as ``-o``'s),
    rendered ``FILE: error: message``."""

    exit_code = ExitCode.USAGE

    def __init__(self, message: str, file: str | None = None):
        self.file = file
        super().__init__(message)

    def render(self) -> str:
        return f"{self.file}: error: {self}" if self.file is not None else f"error: {self}"


class OptionError(UsageError):
    """A bad value of one parameter (exit 2): ``param`` names it as the library function does
    (``method``), ``option`` as the command line does (``--method``: ``flag``, else the parameter with
    dashes; a name given with its dashes is taken as the option itself).

    The library raises it for a bad argument; a command turns it into its
    command-line form (the usage line and ``Invalid value for '--method'``).
    """

    def __init__(self, message: str, param: str, flag: str | None = None):
        self.param = param.lstrip("-").replace("-", "_")
        self.option = flag or (param if param.startswith("--") else "--" + param.replace("_", "-"))
        super().__init__(message)


def at_least_one(options, *names: str) -> None:
    """UsageError naming the first of ``names`` whose value on ``options`` is below 1."""
    for name in names:
        if getattr(options, name) < 1:
            raise UsageError(Named(f"{{{name}}} must be at least 1, but found '{getattr(options, name)}'", name))


class SpecError(FddError, ValueError):
    """One or more issues in a spec (exit 3); renders one line per issue."""

    exit_code = ExitCode.SPEC

    def __init__(self, issues: list[Issue] | Issue):
        self.issues: list[Issue] = [issues] if isinstance(issues, Issue) else list(issues)
        super().__init__("\n".join(i.render() for i in self.issues))

    def render(self) -> str:
        return "\n".join(i.render() for i in self.issues)


def spec_error(code: str, message: str, span: Span | None = None) -> SpecError:
    """Shorthand for a :class:`SpecError` holding a single issue."""
    return SpecError(Issue(code, message, span))


class DataError(FddError, ValueError):
    """Invalid data (exit 4), rendered ``FILE:ROW: error: message``.

    ``row`` is the 1-based line number in the file (the header is row 1);
    ``col``, when given, the 1-based column (``FILE:ROW:COL: error: message``).
    """

    exit_code = ExitCode.DATA

    def __init__(self, message: str, file: str | None = None, row: int | None = None,
                 col: int | None = None):
        self.message, self.file, self.row, self.col = message, file, row, col
        super().__init__(message)

    def render(self) -> str:
        if self.file is None:
            return f"error: {self.message}"
        pos = "" if self.row is None else f":{self.row}" + ("" if self.col is None else f":{self.col}")
        return f"{self.file}{pos}: error: {self.message}"


def no_such_file(path: str) -> DataError:
    """The one error for an input file that does not exist (exit 4), with a did-you-mean among
    the files of its folder: ``FILE: error: no such file (did you mean 'x.csv'?)``."""
    import os

    folder, base = os.path.split(str(path))
    try:
        names = [n for n in os.listdir(folder or ".") if not n.startswith(".")]
    except OSError:
        names = []
    close = difflib.get_close_matches(base, names, n=1, cutoff=0.6) if base else []
    hint = f" (did you mean '{os.path.join(folder, close[0])}'?)" if close else ""
    return DataError(f"no such file{hint}", str(path))


class NumericalError(FddError, ArithmeticError):
    """A numerical method failed (exit 5)."""

    exit_code = ExitCode.NUMERIC


@dataclass
class IssueList:
    """Collects issues so a whole file is checked before stopping."""

    issues: list[Issue] = field(default_factory=list)

    def add(self, code: str, message: str, span: Span | None = None) -> None:
        self.issues.append(Issue(code, message, span))

    def extend(self, issues: list[Issue]) -> None:
        self.issues.extend(issues)

    def raise_if_any(self) -> None:
        if self.issues:
            raise SpecError(self.issues)


def did_you_mean(word: str, choices) -> str:
    """`` (did you mean 'x'?)`` for the closest choice, or an empty string."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
