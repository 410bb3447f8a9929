"""``fdd diagnoser tune``: extraction settings chosen by isolation on held-out runs (registered on ``diagnoser``)."""
from __future__ import annotations

import dataclasses
from typing import List, Optional

import typer

from ..errors import OptionError, command_line_text
from .dataopts import comma_list


def _list(text: str, kind, option: str) -> list:
    try:
        return [kind(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise typer.BadParameter(f"expected numbers separated by commas, but found '{text}'",
                                 param_hint=option) from None


def _extract_defaults() -> dict:
    """``fdd extract kmeans``'s defaults of the settings tuned (but its k-means restarts: the comparison uses --restarts)."""
    from .extract_cmd import KMEANS_DEFAULTS

    return dict(KMEANS_DEFAULTS)


def _flags(text: str) -> list[bool]:
    words = [w.strip() for w in text.split(",") if w.strip()]
    if not words or any(w not in ("no", "yes") for w in words):
        raise typer.BadParameter(f"expected no, yes or no,yes, but found '{text}'", param_hint="--train-noise")
    return [w == "yes" for w in words]


def _confusion_table(title: str, held) -> object:
    from rich.table import Table

    cols = sorted({k for row in held.confusion.values() for k in row}, key=lambda k: (k != "none", k))
    t = Table(title=f"{title}: score {held.score:g} (isolated {held.counts.isolated}, missed {held.counts.missed}, "
                    f"wrong {held.counts.wrong}, false alarms {held.counts.false_alarm})")
    t.add_column("fault type \\ isolated")
    for c in cols:
        t.add_column(c)
    for name, row in held.confusion.items():
        t.add_row(name, *[str(row.get(c, 0)) for c in cols])
    return t


def register(app: typer.Typer) -> None:
    diag_app = next(g.typer_instance for g in app.registered_groups if g.name == "diagnoser")

    @diag_app.command("tune")
    def tune(
        spec: str = typer.Argument(..., metavar="PLANT.yaml", help="Plant spec (kind: plant) whose fault model is "
                                                                  "simulated."),
        scenarios: Optional[List[str]] = typer.Option(None, "--scenarios", "-s",
                                                      help="Fault types, as fdd extract kmeans takes them (default "
                                                           "'single:0.5')."),
        faults: Optional[str] = typer.Option(None, "--faults", help="Comma-separated faults the single/double/"
                                                                    "triple generators combine."),
        base: str = typer.Option("nominal", "--base", help="Scenario whose inputs (and noise, for the "
                                                           "selection and held-out runs) every run uses."),
        start: float = typer.Option(0.0, "--start", help="Time at which the faults start."),
        centres: str = typer.Option("4,8,16", "--centres", "-k", help="k-means centre counts to try."),
        sequence: str = typer.Option("5,10,20", "--sequence", "-n", help="Super-event lengths N to try."),
        spacing: str = typer.Option("1,10", "--spacing", help="Sub-event spacings (samples) to try."),
        cut: str = typer.Option("0.01,0.9", "--cut", help="Super-event cuts to try."),
        threshold: str = typer.Option("0.1,0.25", "--threshold", help="Place alarm thresholds to try."),
        noise: str = typer.Option("no,yes", "--train-noise", metavar="no,yes",
                                  help="Extract from the noise-free training runs (no, as fdd extract kmeans), "
                                       "from the same runs with the base scenario's noise, seed 0 (yes), or try "
                                       "both."),
        weights: Optional[str] = typer.Option(None, "--weights", metavar="missed=W,wrong=W,false=W",
                                              help="Weights of missed faults, wrong faults and false alarms in the "
                                                   "score (default 1 each)."),
        select: int = typer.Option(2, "--select", help="Seeds 1..N of the runs the settings are chosen on."),
        held_out: int = typer.Option(5, "--held-out", help="Seeds of the held-out runs after those (chosen and "
                                                           "fdd extract kmeans's default settings, with these "
                                                           "--restarts, are both scored on them)."),
        restarts: int = typer.Option(1, "--restarts", "-r", min=1, help="k-means restarts of each extraction."),
        seed: int = typer.Option(0, "--seed", help="Seed of the k-means starts."),
        output: str = typer.Option(..., "-o", "--output", help="Write the chosen extraction's rule spec here."),
        diagnoser: Optional[str] = typer.Option(None, "--diagnoser", help="Write its diagnoser spec here; default "
                                                                          "RULES_diagnoser.yaml beside -o."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary (chosen settings, every "
                                                           "candidate, confusion matrices) on stdout."),
    ) -> None:
        """Choose extraction settings by isolation on held-out simulated runs and write the diagnoser.

        Every combination of --centres, --sequence, --spacing, --cut and
        --threshold is extracted from the noise-free fault model runs and run
        on noisy selection runs; the one with the least weighted count of
        missed faults, wrong faults and false alarms is written. It and fdd
        extract kmeans's defaults are then scored on held-out runs, whose
        confusion matrices are printed on stderr.
        """
        from ..api.diagnosers import write_extraction
        from ..api.tune import DiagnoserTuneOptions, tune_diagnoser
        from .console import info, tracked
        from .output import emit_json

        try:
            opts = DiagnoserTuneOptions(
                scenarios=scenarios or ["single:0.5"],
                faults=comma_list(faults) if faults else None, base=base,
                start=start, centres=_list(centres, int, "--centres"), sequence=_list(sequence, int, "--sequence"),
                spacing=_list(spacing, int, "--spacing"), cut=_list(cut, float, "--cut"),
                threshold=_list(threshold, float, "--threshold"), noise=_flags(noise), weights=weights,
                select=select, held_out=held_out, restarts=restarts, seed=seed, default=_extract_defaults())
            with tracked("extracting the settings grid") as advance:
                doc = tune_diagnoser(spec, options=opts, progress=advance)
        except OptionError as exc:
            raise typer.BadParameter(command_line_text(exc.args[0]), param_hint=exc.option) from None
        diag = write_extraction(doc.extraction, output, diagnoser)
        doc = dataclasses.replace(doc, rules_file=output, diagnoser_file=diag)
        c = doc.chosen
        info(f"chosen: centres {c.centres}, sequence {c.sequence}, spacing {c.spacing}, cut {c.cut:g}, "
             f"threshold {c.threshold:g}, {'noisy' if c.noise else 'noise-free'} training (best of {len(doc.candidates)} on seeds "
             f"{doc.selection_seeds[0]}-{doc.selection_seeds[-1]}); wrote {output} and {diag}")
        info(_confusion_table(f"tuned, held-out seeds {doc.held_out_seeds[0]}-{doc.held_out_seeds[-1]}", doc.tuned))
        info(_confusion_table("fdd extract kmeans defaults, same runs", doc.untuned))
        if as_json:
            emit_json(doc)
