"""``fdd simulate`` and ``fdd plant check``."""
from __future__ import annotations

from typing import Optional

import typer

from .console import info, shows_progress
from .dataopts import CHUNK_OPTION, FORMAT_OPTION


def register(app: typer.Typer) -> None:
    app.command("simulate", help="Simulate a plant spec under a scenario and write a CSV of time, inputs, "
                                 "measured outputs, states and the true fault values (fault.<name>).")(simulate_cmd)
    plant_app = typer.Typer(help="Inspect plant specs.", no_args_is_help=True)
    plant_app.command("check", help="Check a plant spec and print its states, inputs, outputs, parameters, "
                                    "equilibrium, linearisation and controllability/observability ranks.")(check_cmd)
    app.add_typer(plant_app, name="plant")


def simulate_cmd(
    spec: str = typer.Argument(..., help="Plant spec file (kind: plant)."),
    scenario: str = typer.Option("nominal", "--scenario", "-s", help="Name of the scenario to run."),
    duration: Optional[float] = typer.Option(None, "--duration", help="Simulated time in seconds (default: the scenario's)."),
    dt: Optional[float] = typer.Option(None, "--dt", help="Sampling interval of the output in seconds."),
    seed: int = typer.Option(0, "--seed", help="Seed of the noise and intermittent-fault generator."),
    method: Optional[str] = typer.Option(None, "--method", help="Solver: RK45, RK23, DOP853, Radau, BDF or LSODA "
                                                               "(default: the spec's)."),
    rtol: Optional[float] = typer.Option(None, "--rtol", help="Relative tolerance of the solver."),
    atol: Optional[float] = typer.Option(None, "--atol", help="Absolute tolerance of the solver."),
    max_step: Optional[float] = typer.Option(None, "--max-step", help="Largest solver step in seconds."),
    no_noise: bool = typer.Option(False, "--no-noise", help="Leave out the scenario's measurement noise."),
    list_: bool = typer.Option(False, "--list", help="List the scenario names, one per line, and exit."),
    output: Optional[str] = typer.Option(None, "--output", "-o", help="Write the CSV here instead of stdout."),
    fmt: Optional[str] = FORMAT_OPTION,
    chunk_rows: int = CHUNK_OPTION,
) -> None:
    from .. import api
    from ..data import check_format
    from ..data.sidecar import write_sidecar

    plant = api.load_plant(spec)
    if list_:
        import sys

        sys.stdout.write("".join(f"{name}\n" for name in plant.scenarios))
        return
    kw = dict(duration=duration, dt=dt, seed=seed, noise=not no_noise, method=method, rtol=rtol, atol=atol,
              max_step=max_step, fmt=check_format(fmt), chunk_rows=chunk_rows)
    if shows_progress():  # off a terminal (a pipe, CI) rich is not loaded for a bar that would not show
        from .console import progress

        bar = progress()
        with bar:
            task = bar.add_task(f"simulating {plant.name}/{scenario}", total=1.0)
            api.simulate(plant, scenario, "-" if output is None else output, **kw,
                         progress=lambda t, end: bar.update(task, completed=t / end if end else 1.0))
    else:
        api.simulate(plant, scenario, "-" if output is None else output, **kw)  # written a block at a time
    write_sidecar(output, "simulation", command="simulate", spec=spec, seed=seed, scenario=scenario)


def check_cmd(
    spec: str = typer.Argument(..., help="Plant spec file (kind: plant)."),
    json_: bool = typer.Option(False, "--json", help="Print one JSON document on stdout instead of tables."),
) -> None:
    from ..api import describe_plant
    from .output import emit_json

    report = describe_plant(spec)
    if json_:
        emit_json(report)
        return
    for table in _tables(report.to_dict()):
        info(table)


def _tables(report: dict):
    """Rich tables of a ``describe`` report (rendering only)."""
    from rich.table import Table

    head = Table(title=f"plant '{report['name']}' ({report['type']})", show_header=False)
    head.add_row("scenarios", ", ".join(report["scenarios"]))
    if report.get("controllability_rank") is not None:
        head.add_row("controllability rank", f"{report['controllability_rank']} of {report['order']}")
        head.add_row("observability rank", f"{report['observability_rank']} of {report['order']} "
                                           "(measured outputs)")
    yield head
    for key, cols in (("states", ("name", "initial", "unit")), ("inputs", ("name", "nominal", "unit")),
                      ("outputs", ("name", "measured", "unit", "nominal")), ("parameters", ("name", "value")),
                      ("faults", ("name", "kind", "unit", "nominal", "relative_degree", "detectable",
                                  "not_isolable_from")),
                      ("pipes", ("name", "from", "to", "length", "a"))):
        rows = report.get(key) or []
        if not rows:
            continue
        t = Table(title=key)
        for c in cols:
            t.add_column(c)
        for r in rows:
            t.add_row(*(_fmt(r.get(c)) for c in cols))
        yield t
    if report.get("equilibrium") is not None:
        t = Table(title="equilibrium at the nominal inputs")
        for s in report["equilibrium"]:
            t.add_column(s)
        t.add_row(*(_fmt(v) for v in report["equilibrium"].values()))
        yield t
    lin = report.get("linearization")
    if lin:
        for key in "ABCD":
            t = Table(title=f"linearisation {key}", show_header=False)
            for row in lin[key]:
                t.add_row(*(_fmt(v) for v in row))
            yield t


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return ", ".join(map(str, v))
    return str(v)
