"""``fdd observer train``: learn a Luenberger observer gain (eqs 5-7 … 5-9; eq 5-11 for an FDEDS)."""
from __future__ import annotations

from typing import Optional

import typer

from .console import info


def train(
    spec: str = typer.Argument(..., metavar="PLANT.yaml",
                               help="Plant spec (kind: plant), or an FDEDS model (kind: fdeds) for the "
                                    "event-based observer of eq. 5-11."),
    data: str = typer.Argument(..., metavar="TRAIN.csv|-",
                               help="Fault-free training trajectory: 'time', the plant's inputs and measured "
                                    "outputs (fdeds: 'time', the observable events and the measured places)."),
    epochs: int = typer.Option(50, "--epochs", min=1, metavar="N", help="Largest number of gradient steps."),
    learning_rate: float = typer.Option(1.0, "--learning-rate", metavar="ETA",
                                        help="Step size eta of the steepest descent L <- L - eta dJ/dL."),
    tol: float = typer.Option(1e-4, "--tol", metavar="TOL",
                              help="Stop when the loss changes by less than this fraction between epochs."),
    init: str = typer.Option("zero", "--init", metavar="START",
                             help="Initial gain: 'zero' (the open-loop model) or 'kalman' (designed on the "
                                  "linearised model)."),
    measured: Optional[str] = typer.Option(None, "--measured", metavar="P1,P2,...",
                                           help="fdeds: the measured places (default: every place with a "
                                                "column in the data)."),
    output: Optional[str] = typer.Option(None, "--output", "-o", metavar="OBSERVER.yaml",
                                         help="Write the observer here (default: stdout)."),
) -> None:
    """Train the constant gain L of the observer of eq. 5-7 (eq. 5-11 for an FDEDS) by steepest descent on the squared output error."""
    from ..api import train_observer
    from ..data import atomic_output
    from .output import options

    def report(k: int, loss: float) -> None:
        info(f"epoch {k}: loss {loss:.6g}")

    with options():
        trained = train_observer(spec, data, epochs=epochs, learning_rate=learning_rate, tol=tol, init=init,
                                 measured=measured, progress=report)
    with atomic_output(output) as fh:
        fh.write(trained.document)
    info(training_summary(trained.result.losses, trained.result.converged, tol))


def training_summary(losses, converged: bool, tol: float) -> str:
    """The last line of ``fdd observer train``: converged, stalled (the loss did not fall by
    ``tol``) or out of epochs (the loss still changing)."""
    first, last = losses[0], losses[-1]
    fell = (first - last) / first if first > 0 else 0.0
    head = f"after {len(losses)} epoch{'s' * (len(losses) != 1)}: loss {first:.6g} -> {last:.6g}"
    change = f"fell by {100 * fell:.3g} %" if fell >= 0 else f"rose by {-100 * fell:.3g} %"
    if converged:
        return f"converged {head} ({change}, then changed by less than --tol {tol:g})"
    if len(losses) > 1 and abs(losses[-2] - last) <= tol * max(last, 1e-300):
        return (f"did not converge {head}: the loss {change}, not more than --tol {tol:g}, "
                "so the gradient steps left the gain where it started; raise --learning-rate or start "
                "from another --init")
    return (f"did not converge {head}: the loss still changes by more than --tol {tol:g} per epoch; "
            "raise --epochs")


def register(app: typer.Typer) -> None:
    obs = typer.Typer(name="observer", help="Luenberger observers for residual generation (thesis 5.2.2).",
                      no_args_is_help=True, rich_markup_mode=None)
    obs.command("train")(train)
    app.add_typer(obs, name="observer")
