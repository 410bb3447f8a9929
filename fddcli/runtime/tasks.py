"""What one asset of a fleet runs: one frozen option object per command, and its API call.

Each ``*Options`` holds what the command line gave besides the inputs, the output and the fleet
options, validated at the edge (the command parses it once for the whole fleet). Its task runs
the command's API function on one asset, writes the output and its sidecar as the single
command does, and returns an :class:`Outcome`: the exit code the single command would give, the
rows (for commands with ``--json``) and the faults. So a fleet asset is the single run by
construction, without rebuilding a command line or reading a JSON document back. A task's
``cache`` is the job's :class:`fddcli.api.LoadCache` (None: load afresh, as a single run does).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from ..diagnose.gate import DiagnoseOptions
from ..errors import ExitCode, at_least_one
from ..result import finite  # JSON values as the --json documents hold them (NaN as null)


@dataclass(frozen=True)
class Outcome:
    """One asset's run: the exit code of the single command, its rows and its faults."""

    code: int
    rows: int | None = None
    faults: tuple[dict, ...] = field(default_factory=tuple)


@dataclass(frozen=True)
class EvalOptions:
    """``fdd eval``: the rule base and the command's :class:`~fddcli.compile.stream.EvaluateOptions`."""

    command: ClassVar[str] = "eval"
    reports_rows: ClassVar[bool] = True
    #: a library OptionError reaches the command line as an fdd error line (no usage bridge)
    bridges_options: ClassVar[bool] = False

    rules: str
    options: object = None  # a fddcli.compile.stream.EvaluateOptions (None: the defaults)

    def run(self, path: str, out: str | None, cache=None) -> Outcome:
        from ..api import evaluate
        from ..data.sidecar import write_sidecar

        res = evaluate(self.rules, path, out or False, options=self.options, cache=cache)
        if out:
            write_sidecar(out, "evaluation", command="eval", spec=self.rules, system=res.kind)
        return Outcome(int(ExitCode.OK), res.samples)


@dataclass(frozen=True)
class ResidualsOptions:
    """``fdd residuals``: the plant spec, the fields of its
    :class:`fddcli.detect.residuals.ResidualOptions` (``settings``, made into the option object per
    asset) and how the rows are written."""

    command: ClassVar[str] = "residuals"
    reports_rows: ClassVar[bool] = False  # the command has no --json summary
    bridges_options: ClassVar[bool] = True

    spec: str
    settings: tuple[tuple[str, object], ...] = ()
    fmt: str | None = None
    chunk_rows: int = 65536

    def __post_init__(self):
        at_least_one(self, "chunk_rows")

    def run(self, path: str, out: str | None, cache=None) -> Outcome:
        from ..api import residuals
        from ..detect.residuals import ResidualOptions
        from ..data.sidecar import write_sidecar

        options = ResidualOptions(**dict(self.settings))
        residuals(self.spec, path, out or "-", options=options, fmt=self.fmt, chunk_rows=self.chunk_rows)
        extra = {} if options.method == "fdeds" else {"normalised": not options.raw}
        write_sidecar(out, "residuals", command="residuals", spec=self.spec, method=options.method, **extra)
        return Outcome(int(ExitCode.OK))


@dataclass(frozen=True)
class DetectOptions:
    """``fdd detect``: the PCA monitor, the fields of the command's
    :class:`~fddcli.api.monitoring.MonitorOptions` and whether an alarm still exits 0. Each asset
    builds the option object, so a bad option is each asset's error line, as its single run gives."""

    command: ClassVar[str] = "detect"
    reports_rows: ClassVar[bool] = True
    bridges_options: ClassVar[bool] = True

    monitor: str
    fields: tuple[tuple[str, object], ...] = ()  # (name, value) of MonitorOptions
    exit_zero: bool = False

    def run(self, path: str, out: str | None, cache=None) -> Outcome:
        from ..api import monitor
        from ..api.monitoring import MonitorOptions
        from ..data.sidecar import write_sidecar

        res = monitor(self.monitor, path, out or False, options=MonitorOptions(**dict(self.fields)), cache=cache)
        if out:
            write_sidecar(out, "detect", command="detect", monitor=self.monitor, statistic=res.statistic,
                          persist=res.persist)
        faults = ()
        if res.first_alarm is not None:
            faults = ({"name": "pca-alarm", "degree": None, "first_time": finite(res.first_alarm.time), "rank": 1},)
        code = ExitCode.FAULT if res.first_alarm is not None and not self.exit_zero else ExitCode.OK
        return Outcome(int(code), res.samples, faults)


@dataclass(frozen=True)
class DiagnoseTask:
    """``fdd diagnose``: the diagnoser, the command's :class:`~fddcli.diagnose.gate.DiagnoseOptions`,
    the exit and each asset as a chain of tasks of ``task_rows`` rows (:mod:`fddcli.runtime.series`)."""

    command: ClassVar[str] = "diagnose"
    reports_rows: ClassVar[bool] = True
    bridges_options: ClassVar[bool] = False

    rules: str
    options: DiagnoseOptions = DiagnoseOptions()
    exit_zero: bool = False
    task_rows: int | None = None

    def run(self, path: str, out: str | None, cache=None) -> Outcome:
        from ..api import diagnose, load_diagnoser
        from ..diagnose.gate import failing
        from .series import series_runner

        o = self.options
        runner = series_runner(self.rules, o.bind, self.task_rows, [path], None, None, o.follow)
        diag = load_diagnoser(self.rules, o.bind, cache=cache)
        gate = o.gate(tuple(diag.place_names))
        d = diagnose(diag, path, out if out else False, options=o, runner=runner)
        if out:
            write_diagnosis_sidecar(out, self.rules, d)
        faults = tuple({"name": f.name, "degree": finite(f.degree), "first_time": finite(f.first_time),
                        "rank": f.rank} for f in d.faults)
        return Outcome(int(ExitCode.FAULT if failing(d.faults, gate) and not self.exit_zero else ExitCode.OK),
                       d.samples, faults)


def write_diagnosis_sidecar(out: str | None, rules: str, d) -> None:
    """The sidecar of a diagnosis CSV: the diagnoser spec, kind, form and the places' thresholds."""
    from ..data.sidecar import write_sidecar

    write_sidecar(out, "diagnosis", command="diagnose", spec=rules, diagnoser_kind=d.kind, form=d.form,
                  thresholds={p.name: p.threshold for p in d.places if p.threshold is not None})


#: the option object of each fleet command
OPTIONS = {o.command: o for o in (EvalOptions, ResidualsOptions, DetectOptions, DiagnoseTask)}


def error_line(exc: BaseException, bridges_options: bool) -> tuple[int, str]:
    """The exit code and the last error line the single command prints for ``exc``.

    A command that bridges the library's :class:`~fddcli.errors.OptionError` prints it in the
    command line's usage form; any other failure is a bug, reported as the command line does.
    """
    from ..errors import FddError, OptionError, command_line_render, command_line_text

    if isinstance(exc, OptionError) and bridges_options:
        where = f" for {exc.option}" if exc.option else ""
        return int(ExitCode.USAGE), f"Error: Invalid value{where}: {command_line_text(exc.args[0])}"
    if isinstance(exc, FddError):
        lines = [ln for ln in command_line_render(exc).splitlines() if ln.strip()]
        return int(exc.exit_code), lines[-1] if lines else f"exit {int(exc.exit_code)}"
    return int(ExitCode.INTERNAL), (f"internal error: {type(exc).__name__}: {exc} "
                                    "(run with --debug for the traceback)")


__all__ = ["DetectOptions", "DiagnoseTask", "EvalOptions", "OPTIONS", "Outcome", "ResidualsOptions", "write_diagnosis_sidecar",
           "error_line"]
