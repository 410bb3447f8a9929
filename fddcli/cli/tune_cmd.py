"""``fdd rules tune``: tune a rule base's parameters to data (registered on the ``rules`` group)."""
from __future__ import annotations

import dataclasses
from typing import List, Optional

import typer

from ..errors import OptionError, UsageError, command_line_text
from .dataopts import comma_list


def register(app: typer.Typer) -> None:
    rules_app = next(g.typer_instance for g in app.registered_groups if g.name == "rules")

    @rules_app.command("tune")
    def tune(
        files: List[str] = typer.Argument(..., metavar="[RULES] DATA",
                                          help="The rule file to tune (YAML or .fis; leave it out with --init) and "
                                               "the training CSV ('-' for stdin)."),
        target: List[str] = typer.Option(..., "--target", metavar="COL",
                                         help="Column with the wanted value of each output, in the rule set's "
                                              "order (repeat the option or separate with commas)."),
        inputs: Optional[List[str]] = typer.Option(None, "--inputs", metavar="COL",
                                                   help="Columns feeding the input variables, in order (default: "
                                                        "the columns named as the inputs; with --init every column "
                                                        "but the targets and 'time')."),
        method: str = typer.Option("anfis", "--method", metavar="METHOD",
                                   help="lse (Sugeno consequents by least squares), anfis (Jang's hybrid), de "
                                        "(differential evolution), anneal (dual annealing) or powell."),
        parts: str = typer.Option("mf,consequents", "--tune", metavar="PARTS",
                                  help="What to tune: a comma-separated subset of mf (input membership "
                                       "functions), consequents (output terms), weights (rule weights)."),
        epochs: Optional[int] = typer.Option(None, "--epochs", metavar="N",
                                             help="Epochs, generations, iterations or sweeps (default: anfis 10, "
                                                  "de 30, anneal 100, powell 20)."),
        validation: Optional[str] = typer.Option(None, "--validation", metavar="FILE",
                                                 help="Validation CSV: return the epoch with the least validation "
                                                      "error (MATLAB anfis's check set)."),
        kfold: Optional[int] = typer.Option(None, "--kfold", metavar="K",
                                            help="Choose the number of epochs by K-fold cross-validation, then "
                                                 "tune on all rows for that many."),
        seed: int = typer.Option(0, "--seed", help="Seed of de, anneal and --init clusters."),
        init: Optional[str] = typer.Option(None, "--init", metavar="SPEC",
                                           help="Make the rule base from the data: grid:N[,SHAPE] (N membership "
                                                "functions per input, gbellmf, gaussmf or trimf) or clusters:K "
                                                "(fuzzy c-means, K rules)."),
        system: Optional[str] = typer.Option(None, "--system", metavar="NAME",
                                             help="Rule set to tune when the file holds several."),
        to: Optional[str] = typer.Option(None, "--to", metavar="FORMAT",
                                         help="Output format: yaml, fis or fll (default: from the suffix of -o, "
                                              "else yaml)."),
        output: Optional[str] = typer.Option(None, "-o", "--output",
                                             help="Write the tuned rule base here (atomically) instead of stdout."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary on stdout (needs -o)."),
    ) -> None:
        """Tune membership functions, consequents or rule weights of a rule base to data.

        The rule structure stays as it is and every membership function stays
        valid. Each epoch's training (and validation) RMSE is printed on
        stderr; the tuned rule base goes to -o (or stdout), in YAML, .fis or
        .fll.
        """
        from ..api.tune import TuneOptions, tune as run
        from ..data import atomic_output
        from .console import info
        from .output import emit_json
        from .rules_cmd import output_format

        if init is not None and len(files) != 1:
            raise UsageError(f"with --init give only the training data, but found {len(files)} files")
        if init is None and len(files) != 2:
            raise UsageError("give RULES and DATA (or --init SPEC and DATA)")
        rules, data = (None, files[0]) if init is not None else (files[0], files[1])
        if as_json and not output:
            raise UsageError("--json prints the summary on stdout; give -o for the rule base")
        fmt = output_format(to, output, ("yaml", "fis", "fll"), {"yml": "yaml"}) if (to or output) else "yaml"

        def progress(e) -> None:
            val = f", validation {e.validation:.6g}" if e.validation is not None else ""
            info(f"epoch {e.epoch}: training {e.training:.6g}{val}")

        try:
            opts = TuneOptions(targets=comma_list(target) or [], inputs=comma_list(inputs) or None, method=method,
                               parts=comma_list(parts), epochs=epochs, validation=validation, kfold=kfold, seed=seed,
                               init=init, system=system)
            res = run(rules, data, options=opts, progress=progress)
        except OptionError as exc:
            raise typer.BadParameter(command_line_text(exc.args[0]), param_hint=exc.option) from None
        text = res.text(fmt)
        with atomic_output(output) as fh:
            fh.write(text)
        res = dataclasses.replace(res, output=output)
        val = f", validation {res.validation_error:.6g}" if res.validation_error is not None else ""
        info(f"{res.method}: training RMSE {res.initial_error:.6g} -> {res.training_error:.6g}{val} "
             f"(epoch {res.chosen_epoch} of {len(res.epochs)}); {len(res.moved)} parameters moved")
        if as_json:
            emit_json(res)
