"""The ``fdd`` command: a thin typer layer over the library.

``main`` maps every exception to an :class:`~fddcli.errors.ExitCode`; an
uncaught exception is exit 70 (never 1, which would read as "fault found").
"""
from __future__ import annotations

import importlib
import sys
from typing import Optional

import typer
from typer.core import TyperGroup

from ..errors import ExitCode, FddError, command_line_render
from .console import SETTINGS

#: commands in the order of the pipeline they form (``fdd --help`` lists them so)
PIPELINE: list[str] = [
    "check", "plant", "structure", "simulate", "residuals", "observer", "pca", "detect", "rules", "eval", "diagnose", "diagnoser",
    "extract", "identify", "invert", "des", "observability", "diagnosability", "report", "plot", "reproduce",
    "schema",
]


class PipelineGroup(TyperGroup):
    """The root command group: subcommands listed in :data:`PIPELINE` order, not alphabetically."""

    def list_commands(self, ctx):
        rank = {n: i for i, n in enumerate(PIPELINE)}
        return sorted(self.commands, key=lambda n: (rank.get(n, len(rank)), n))


app = typer.Typer(
    name="fdd",
    cls=PipelineGroup,
    help="Fault detection and diagnosis for nonlinear dynamical systems.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)

#: command modules under fddcli.cli; each defines ``register(app)``
COMMAND_MODULES: list[str] = [
    "check_cmd",
    "des_cmd",
    "simulate_cmd",
    "schema_cmd",
    "eval_cmd",
    "rules_cmd",
    "tune_cmd",
    "diagnoser_tune_cmd",
    "pca_cmd",
    "detect_cmd",
    "residuals_cmd",
    "observer_cmd",
    "diagnose_cmd",
    "extract_cmd",
    "estimate_cmd",
    "report_cmd",
    "structure_cmd",
]


def _version(value: bool) -> None:
    if value:
        from .versions import version_text

        sys.stdout.write(version_text())
        raise typer.Exit(0)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Silence tables and progress bars on stderr."),
    color: str = typer.Option("auto", "--color", help="Colour on stderr: auto, always or never (NO_COLOR is honoured)."),
    version: Optional[bool] = typer.Option(None, "--version", callback=_version, is_eager=True,
                                           help="Print the version of fdd and its dependencies."),
) -> None:
    """Fault detection and diagnosis for nonlinear dynamical systems."""
    if color not in ("auto", "always", "never"):
        raise typer.BadParameter(f"expected 'auto', 'always' or 'never', but found '{color}'", param_hint="--color")
    SETTINGS.debug, SETTINGS.quiet, SETTINGS.color = debug, quiet, color


#: the top-level commands each module of :data:`COMMAND_MODULES` registers or adds subcommands to
#: (tests/test_meta_startup.py checks it against what each ``register`` does): ``fdd eval ...`` loads
#: only the modules of 'eval'.  A module not listed here is loaded for every command, so a module
#: added to COMMAND_MODULES works before it is listed.
COMMAND_NAMES: dict[str, tuple[str, ...]] = {
    "check_cmd": ("check",),
    "des_cmd": ("des", "diagnosability", "diagnoser", "observability"),
    "simulate_cmd": ("plant", "simulate"),
    "schema_cmd": ("schema",),
    "eval_cmd": ("eval",),
    "rules_cmd": ("rules",),
    "tune_cmd": ("rules",),
    "diagnoser_tune_cmd": ("diagnoser",),
    "pca_cmd": ("pca",),
    "detect_cmd": ("detect",),
    "residuals_cmd": ("residuals",),
    "observer_cmd": ("observer",),
    "diagnose_cmd": ("diagnose",),
    "extract_cmd": ("extract",),
    "estimate_cmd": ("identify", "invert"),
    "report_cmd": ("plot", "report", "reproduce"),
    "structure_cmd": ("structure",),
}

#: the command modules registered so far, in the order of :data:`COMMAND_MODULES`
_LOADED: list[str] = []


def load_commands(name: str | None = None) -> None:
    """Register the command modules ``fdd NAME`` needs: those whose :data:`COMMAND_NAMES` hold
    ``name`` and every unlisted one; all modules when ``name`` is None or no listed command
    (``fdd --help``, a typo that click reports with the full list).  Modules register in
    :data:`COMMAND_MODULES` order, so one that extends another's group (``rules tune``) comes after it.
    """
    known = {n for names in COMMAND_NAMES.values() for n in names}
    for module in COMMAND_MODULES:
        if module in _LOADED:
            continue
        if name in known and module in COMMAND_NAMES and name not in COMMAND_NAMES[module]:
            continue
        importlib.import_module(f"fddcli.cli.{module}").register(app)
        _LOADED.append(module)


#: modules (``module``) and loaders (``module:function``) a command needs once its input has arrived,
#: loaded first when that input is a pipe on standard input: the shell starts a pipeline's commands
#: together, so this runs while the command before it still computes, not after it (``simulate |
#: residuals | diagnose``: the open loop's ODE solvers, which residuals needs only once it has read
#: the end of its input; diagnose's Python rule path and its summary table)
PIPE_WARM = {"residuals": ("fddcli.simulate.solvers:load_light",),
             "diagnose": ("fddcli.compile.scalar", "rich.console", "rich.table")}


def _warm(name: str | None, args: list[str]) -> None:
    """Load :data:`PIPE_WARM`'s entries of command ``name`` when it reads ``-`` and stdin is a pipe."""
    import os
    import stat

    if name not in PIPE_WARM or "-" not in args:
        return
    try:
        if not stat.S_ISFIFO(os.fstat(0).st_mode):
            return
    except OSError:
        return
    for entry in PIPE_WARM[name]:
        module, _, function = entry.partition(":")
        loaded = importlib.import_module(module)
        if function:
            getattr(loaded, function)()


def command_name(args: list[str]) -> str | None:
    """The subcommand of a (hoisted) command line: its first word after the root options, or None."""
    k = 0
    while k < len(args) and args[k].startswith("-") and args[k] != "--":
        k += 2 if args[k] in _GLOBAL_VALUED else 1
    return args[k] if k < len(args) else None


class _ClosedOutput:
    """sys.stdout when fd 1 was closed at start (``>&-``): writing to it is a usage error (exit 2)."""

    closed = True
    encoding = "utf-8"

    def _fail(self, *_args, **_kwargs):
        from ..errors import UsageError

        raise UsageError("standard output is closed; give -o FILE or let the output go somewhere")

    write = writelines = _fail
    buffer = property(_fail)

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False

    def fileno(self) -> int:
        raise OSError("standard output is closed")


def _closed_standard_streams() -> None:
    """Make closed standard streams harmless: Python sets them to ``None`` when their fd is closed.

    Each closed fd is first held by /dev/null, so no file fdd opens later lands on fd 0, 1 or 2
    (where a stray write would go into it). A closed stderr is silent (the exit code is what it
    would be), a closed stdout makes a write to it a clean exit-2 error, a closed stdin is reported
    by the data layer when '-' is read.
    """
    import os

    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        if getattr(sys, name) is not None:
            continue
        try:
            os.fstat(fd)
        except OSError:
            got = os.open(os.devnull, os.O_RDONLY if fd == 0 else os.O_WRONLY)
            if got != fd:
                os.dup2(got, fd)
                os.close(got)
        if name == "stdout":
            sys.stdout = _ClosedOutput()
        elif name == "stderr":
            sys.stderr = open(os.devnull, "w", encoding="utf-8")


_CLICK = None
_CLICK_MODULES = -1


def _click_command():
    """The click command tree, built once for the modules loaded: typer rebuilds it on every
    ``app()`` call, which costs more than most commands themselves when tests run fdd in-process
    hundreds of times; it is rebuilt when :func:`load_commands` registered more."""
    global _CLICK, _CLICK_MODULES
    if _CLICK is None or _CLICK_MODULES != len(_LOADED):
        from .examples import attach_examples

        _CLICK = typer.main.get_command(app)
        _CLICK_MODULES = len(_LOADED)
        attach_examples(_CLICK)
        try:
            from .coerce import plain_coercion
        except ImportError:  # an older typer (the 0.12 floor) has no typer._coercion: it converts values its own way
            return _CLICK
        plain_coercion()  # no pydantic adapter for a plain value (fddcli.cli.coerce)
    return _CLICK


#: the root's options, which may also follow the subcommand (``fdd eval ... -q``)
_GLOBAL_FLAGS = ("-q", "--quiet", "--debug")
_GLOBAL_VALUED = ("--color",)


def hoist_global_options(args: list[str]) -> list[str]:
    """Move global options given after the subcommand in front of it.

    ``fdd eval --rules r.yaml x.csv -q`` becomes ``fdd -q eval --rules r.yaml
    x.csv``; ``--color X`` / ``--color=X`` move with their value.  Nothing
    after ``--`` moves.  No subcommand defines these names.
    """
    k = 0
    while k < len(args) and args[k].startswith("-") and args[k] != "--":  # root options before the command
        k += 2 if args[k] in _GLOBAL_VALUED else 1
    if k >= len(args):
        return list(args)
    head, rest, moved = list(args[:k]), [], []
    i = k
    while i < len(args):
        a = args[i]
        if a == "--":
            rest += args[i:]
            break
        if a in _GLOBAL_FLAGS or a.startswith("--color="):
            moved.append(a)
        elif a in _GLOBAL_VALUED and i + 1 < len(args):
            moved += [a, args[i + 1]]
            i += 1
        else:
            rest.append(a)
        i += 1
    return head + moved + rest


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code.

    typer runs in standalone mode, so a bad command line is reported by click
    itself (exit 2) and a command's ``typer.Exit(code)`` arrives as
    ``SystemExit``; fdd's own errors and bugs propagate to here.
    """
    args = hoist_global_options(sys.argv[1:] if argv is None else argv)
    SETTINGS.debug = "--debug" in args
    load_commands(command_name(args))
    _closed_standard_streams()
    try:
        _warm(command_name(args), args)
        _click_command()(args=args, prog_name="fdd", standalone_mode=True)
        return 0
    except SystemExit as exc:
        if type(sys.stdout).__name__.endswith("PacifyFlushWrapper"):
            return 0  # click met a broken pipe (`fdd ... | head`) and exits 1: the reader stopped, not a fault
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else int(ExitCode.USAGE))
    except FddError as exc:
        if SETTINGS.debug:
            import traceback

            traceback.print_exc()
        sys.stderr.write(command_line_render(exc) + "\n")
        return int(exc.exit_code)
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return int(ExitCode.INTERRUPTED)
    except BrokenPipeError:
        return 0
    except Exception as exc:  # every other failure is a bug: exit 70, not 1
        if SETTINGS.debug:
            import traceback

            traceback.print_exc()
        sys.stderr.write(f"internal error: {type(exc).__name__}: {exc} (run with --debug for the traceback)\n")
        return int(ExitCode.INTERNAL)
