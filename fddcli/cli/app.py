"""The ``fdd`` command: a thin typer layer over the library.

``main`` maps every exception to an :class:`~fddcli.errors.ExitCode`; an
uncaught exception is exit 70 (never 1, which would read as "fault found").
"""
from __future__ import annotations

import importlib
import sys
from typing import Optional

import typer

from ..errors import ExitCode, FddError
from .console import SETTINGS

app = typer.Typer(
    name="fdd",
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
    "pca_cmd",
    "detect_cmd",
    "residuals_cmd",
    "observer_cmd",
    "diagnose_cmd",
    "extract_cmd",
    "estimate_cmd",
    "report_cmd",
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


for _name in COMMAND_MODULES:
    importlib.import_module(f"fddcli.cli.{_name}").register(app)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code.

    typer runs in standalone mode, so a bad command line is reported by click
    itself (exit 2) and a command's ``typer.Exit(code)`` arrives as
    ``SystemExit``; fdd's own errors and bugs propagate to here.
    """
    args = sys.argv[1:] if argv is None else argv
    SETTINGS.debug = "--debug" in args
    try:
        app(args=args, prog_name="fdd", standalone_mode=True)
        return 0
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else int(ExitCode.USAGE))
    except FddError as exc:
        if SETTINGS.debug:
            import traceback

            traceback.print_exc()
        sys.stderr.write(exc.render() + "\n")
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
