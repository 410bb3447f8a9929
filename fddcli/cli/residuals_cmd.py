"""``fdd residuals``: residuals r = y − ŷ of a modelled plant from measured data (sections 2.2.1, 6.2.1)."""
from __future__ import annotations

from typing import Optional

import typer

from .console import info
from .dataopts import FORMAT_OPTION

METHODS = ("model", "luenberger", "parity", "fdeds")


def _poles(text: str | None):
    if text is None:
        return None
    try:
        return [complex(p.strip().replace(" ", "")) for p in text.split(",")]
    except ValueError:
        raise typer.BadParameter(f"expected comma-separated numbers such as '-2,-3,-1+2j,-1-2j', but found '{text}'",
                                 param_hint="--poles") from None


def residuals(
    spec: str = typer.Argument(..., metavar="SPEC.yaml",
                               help="Plant spec (kind: plant); with --method fdeds an FDEDS model (kind: fdeds)."),
    data: str = typer.Argument(..., metavar="DATA.csv|-",
                               help="Measured data: 'time', the plant's inputs and measured outputs, or for "
                                    "--method fdeds the observable events and measured places ('-' for stdin)."),
    method: str = typer.Option("model", "--method", metavar="METHOD",
                               help="'model' (open-loop simulation with the measured inputs), 'luenberger' "
                                    "(observer, eqs 5-5/5-7), 'parity' (parity space, eqs 2-2/2-3) or 'fdeds' "
                                    "(event-based observer of an FDEDS model, eq 5-11)."),
    observer: Optional[str] = typer.Option(None, "--observer", metavar="OBSERVER.yaml",
                                           help="Observer gain file (kind: observer), e.g. from 'fdd observer "
                                                "train' (luenberger, fdeds)."),
    gain: str = typer.Option("kalman", "--gain", metavar="DESIGN",
                             help="Gain design without --observer: 'kalman' (steady-state Kalman gain on the "
                                  "(linearised) model) or 'place' (pole placement, with --poles)."),
    measured: Optional[str] = typer.Option(None, "--measured", metavar="PLACE,...",
                                           help="fdeds: the measured places (default: every place with a column "
                                                "in the data)."),
    states: bool = typer.Option(False, "--states",
                                help="fdeds: also write the observer's place estimates as 'q.<place>' columns."),
    poles: Optional[str] = typer.Option(None, "--poles", metavar="P1,P2,...",
                                        help="Observer poles for --gain place, one per state (e.g. '-5,-6,-1+2j,-1-2j')."),
    order: int = typer.Option(2, "--order", min=1, metavar="S", help="Window order s of the parity relations."),
    raw: bool = typer.Option(False, "--raw", help="Write y − ŷ in output units (no normalisation into [−1, 1])."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OUT.csv",
                                         help="Write the residual CSV here (default: stdout)."),
    fmt: Optional[str] = FORMAT_OPTION,
) -> None:
    """Write 'time' and one residual column 'r.<output>' per measured output, normalised by its nominal value."""
    import numpy as np

    from ..detect.observers import GAIN_METHODS, design_gain, run_observer
    from ..detect.residuals import normalise, open_loop, parity_residuals, signals_from_table
    from ..data import check_format, read_table, write_table
    from ..sidecar import write_sidecar
    from ..plants import load_plant

    if method not in METHODS:
        raise typer.BadParameter(f"expected 'model', 'luenberger', 'parity' or 'fdeds', but found '{method}'",
                                 param_hint="--method")
    if gain not in GAIN_METHODS:
        raise typer.BadParameter(f"expected 'kalman' or 'place', but found '{gain}'", param_hint="--gain")
    if method == "fdeds":
        _fdeds(spec, data, observer, gain, _poles(poles), measured, states, output, check_format(fmt))
        return
    plant = load_plant(spec)
    pole_list = _poles(poles)
    if method == "luenberger" and observer is None and gain == "place" and (
            pole_list is None or len(pole_list) != len(plant.states)):
        raise typer.BadParameter(f"--gain place needs --poles with {len(plant.states)} values, one per state",
                                 param_hint="--poles")
    table = read_table(data)
    sig = signals_from_table(plant, table)
    if method == "parity":
        r = parity_residuals(plant, sig, order, table.file)
        names = [f"r.parity{i + 1}" for i in range(r.shape[0])]
    else:
        if method == "model":
            y_hat = open_loop(plant, sig)
        else:
            if observer is not None:
                from ..spec.observer import load_observer

                L = np.asarray(load_observer(observer, plant).gain, dtype=np.float64)
            else:
                L = design_gain(plant, gain, pole_list)
            _, y_hat = run_observer(plant, sig, L)
        r = sig.y - y_hat
        if not raw:
            r = normalise(r, plant)
        names = [f"r.{m}" for m in plant.measured]
    write_table(["time", *names], np.vstack([sig.t[None, :], r]).T, output, check_format(fmt))
    write_sidecar(output, "residuals", command="residuals", spec=spec, method=method, normalised=not raw)
    peak = np.nanmax(np.abs(r), axis=1) if r.size else []
    info(f"{method} residuals of {len(names)} signals over {sig.t.size} samples; largest |r|: "
         + ", ".join(f"{n} {v:.3g}" for n, v in zip(names, peak)))


def _fdeds(spec: str, data: str, observer: str | None, gain: str, pole_list, measured: str | None,
           states: bool, output: str | None, fmt: str | None = None) -> None:
    """``--method fdeds``: the event-based Luenberger observer of eq 5-11 over an FDEDS model."""
    import numpy as np

    from ..des.model import lower
    from ..detect.fdeds_observer import check_measured, design_fdeds_gain, fdeds_data, run_fdeds_observer
    from ..io import read_table, write_table
    from ..sidecar import write_sidecar
    from ..spec.document import load_spec

    model = lower(load_spec(spec, expected=("fdeds",)))
    names = None
    if measured is not None:
        try:
            names = check_measured(model, [m.strip() for m in measured.split(",") if m.strip()])
        except ValueError as exc:
            raise typer.BadParameter(str(exc), param_hint="--measured") from None
    if observer is None and gain == "place" and (pole_list is None or len(pole_list) != model.n_places):
        raise typer.BadParameter(f"--gain place needs --poles with {model.n_places} values, one per place",
                                 param_hint="--poles")
    obs = fdeds_data(model, read_table(data), names)
    meas = [model.places[i] for i in obs.measured]
    if observer is not None:
        from types import SimpleNamespace

        from ..spec.observer import load_observer

        target = SimpleNamespace(name=model.name, states=model.places, measured=tuple(meas))
        L = np.asarray(load_observer(observer, target).gain, dtype=np.float64)
    else:
        L = design_fdeds_gain(model, obs.measured, obs.mu[0], gain, pole_list)
    q_hat, y_hat = run_fdeds_observer(model, obs, L)
    r = obs.y - y_hat
    cols = ["time", *(f"r.{m}" for m in meas)]
    blocks = [obs.t[:, None], r]
    if states:
        cols += [f"q.{p}" for p in model.places]
        blocks.append(q_hat)
    write_table(cols, np.hstack(blocks), output, fmt)
    write_sidecar(output, "residuals", command="residuals", spec=spec, method="fdeds")
    info(f"fdeds observer of '{model.name}' over {obs.t.size} samples (dt {obs.dt:g}), measured "
         f"{', '.join(meas)}; largest |r|: " + ", ".join(f"r.{m} {v:.3g}" for m, v in zip(meas, np.abs(r).max(axis=0))))


def register(app: typer.Typer) -> None:
    app.command("residuals")(residuals)
