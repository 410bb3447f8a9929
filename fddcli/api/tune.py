"""Tuning rule bases from data (``fdd rules tune``): :func:`tune` and its typed result."""
from __future__ import annotations

import os
from typing import Any, Callable, Literal, Sequence

from ..diagnose.tune import CandidateScore, DiagnoserTuneOptions, ExtractionSettings, IsolationCounts
from ..errors import DataError, Named, OptionError, UsageError
from ..tune.options import FLAGS, TuneOptions, named
from .model import Result, meta
from .results import MODELS, result


@result
class TuneEpoch(Result):
    """One epoch's errors: RMSE over every target value of the training and the validation rows."""

    epoch: int = meta(minimum=1)
    training: float = meta(minimum=0)
    validation: float | None = meta(description="null without a validation set")


@result
class MovedParameter(Result):
    """A parameter the tuning changed."""

    parameter: str = meta(description="'input X term T: P', 'output Y term T: P' or 'weight: rule N'")
    before: float
    after: float


@result
class Tuning(Result):
    """A tuned rule base: what was tuned, every epoch's errors and the chosen epoch.

    Python attributes beyond the document: ``system`` (the tuned
    :class:`~fddcli.spec.fuzzy.System`), ``resolved`` (its rules), ``spec``
    (the whole spec with the tuned system in place) and :meth:`text`.
    """

    version: Literal[1] = 1
    rules: str = meta(description="the rule file tuned, or '--init SPEC' for a rule base made from the data")
    system: str = meta(description="the rule set's name")
    method: str
    tuned: list[str] = meta(description="mf, consequents, weights")
    inputs: list[str]
    targets: list[str]
    samples: int = meta(minimum=1, description="training rows")
    validation_samples: int = meta(minimum=0, description="rows of --validation (0 without)")
    kfold: int = meta(minimum=0, description="folds of the cross-validation that chose the epoch count (0: none)")
    seed: int
    initial_error: float = meta(minimum=0, description="training RMSE before tuning")
    training_error: float = meta(minimum=0, description="training RMSE of the returned rule base")
    validation_error: float | None = meta(description="validation RMSE of the returned rule base")
    chosen_epoch: int = meta(minimum=1, description="the epoch returned: least validation error, else least "
                                                   "training error (anfis) or the last (lse, de, anneal, powell)")
    epochs: list[TuneEpoch]
    cross_validation: list[float] = meta(description="--kfold: mean validation RMSE over the folds per epoch")
    moved: list[MovedParameter]
    output: str | None = meta(description="the file written (-o)")
    tuned_system: Any = meta(json=False, default=None)
    resolved: Any = meta(json=False, default=())
    spec: Any = meta(json=False, default=None)

    def text(self, fmt: str) -> str:
        """The tuned rule base as ``yaml`` (the whole spec), ``fis`` or ``fll`` text (fdd's writers)."""
        from ..rules.fis import write_fis
        from ..rules.fll import write_fll
        from ..spec.dump import dump_fuzzy

        if fmt == "yaml":
            return dump_fuzzy(self.spec.model_copy(update={"systems": {**self.spec.systems,
                                                                       self.system: self.tuned_system}}))
        if fmt == "fis":
            return write_fis(self.system, self.tuned_system, self.resolved)
        if fmt == "fll":
            return write_fll(self.system, self.tuned_system, self.resolved)
        raise OptionError(f"expected yaml, fis or fll, but found '{fmt}'", "to")


def _finite(table, names: Sequence[str]):
    import numpy as np

    A = table.select(list(names))
    bad = np.argwhere(~np.isfinite(A))
    if bad.size:
        i, j = bad[0]
        raise DataError(f"column '{names[j]}' is not a finite number ({A[i, j]}); tuning needs finite inputs "
                        "and targets", table.file, table.row_of(int(i)))
    return A


def _load(rules, table, options: TuneOptions):
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..resources import spec_path
    from ..source import SourceMap
    from ..spec.document import load_tree
    from ..tune.init import initial_system
    from .rules import pick_system

    init, targets = options.init, list(options.targets)
    if init is not None:
        names = list(options.inputs or [c for c in table.columns if c not in targets and c != "time"])
        X = _finite(table, names)
        tree = initial_system(init, X, _finite(table, targets)[:, 0], names, targets[0], options.seed)
        loaded = load_tree(tree, SourceMap("<init>"), ("fuzzy",))
        return loaded.model, check_fuzzy(loaded)["tuned"], f"--init {init}"
    if rules is None:
        raise UsageError(Named("give a rule file to tune, or {init} grid:N or {init} clusters:K to make one from the "
                               "data", "init"))
    path = spec_path(rules)
    loaded = load_fuzzy(path)
    return loaded.model, pick_system(check_fuzzy(loaded), options.system, path), os.fspath(rules)


def _check_rule_base(options: TuneOptions, checked):
    """What ``options.method`` and ``options.parts`` need of the rule base ``checked``."""
    from ..tune.init import MAX_RULES

    method, parts, sysm = options.method, options.parts, checked.system
    if sysm.semantics != "matlab":
        raise UsageError(f"rule set '{checked.name}' has fuzzylite semantics; fdd tunes MATLAB-semantics rule "
                         "bases (YAML or .fis), and writes the result as .fll if you want one")
    if method in ("lse", "anfis"):
        if sysm.type != "sugeno":
            raise OptionError(named(f"{{method}} {method} tunes Sugeno rule bases, but '{checked.name}' is Mamdani; "
                                    "use {method} de, anneal or powell", "method"), "method")
        if "weights" in parts:
            raise OptionError(named(f"{{method}} {method} does not tune rule weights; use de, anneal or powell",
                                    "method"), "parts", FLAGS["parts"])
        if method == "lse" and parts != ("consequents",):
            raise OptionError(named("{method} lse solves the consequents only; give {parts} consequents, or use "
                                    "{method} anfis to tune the membership functions too", "method", "parts"),
                              "parts", FLAGS["parts"])
        if "mf" in parts:
            from ..tune.gradients import DIFFERENTIABLE

            for var in sysm.inputs:
                for t in var.terms:
                    if t.mf not in DIFFERENTIABLE:
                        raise OptionError(named(f"input '{var.name}' term '{t.name}' ('{t.mf}') has no "
                                                "derivative; use {method} de, anneal or powell", "method"), "method")
    if len(checked.rules) > MAX_RULES:
        raise UsageError(named(f"rule set '{checked.name}' has {len(checked.rules)} rules, more than the {MAX_RULES} "
                               "fdd tunes; tune a smaller rule base (fewer terms per input, or {init} clusters:K)",
                               "init"))


def _run(options: TuneOptions, system, rules, X, Y, epochs, check, progress):
    """One tuning run: ``(system, rules, history, chosen)``."""
    from ..tune import anfis, lse, search
    from ..tune.firing import Structure, sugeno_outputs
    from ..tune.params import Parametrisation

    method, parts = options.method, options.parts
    if method in ("lse", "anfis"):
        structure = Structure.of(system, rules)
        n_par = sum(len(t.params) for v in system.outputs for t in v.terms)
        if n_par > X.shape[0]:
            raise UsageError(named(f"the least-squares step has {n_par} consequent parameters but only {X.shape[0]} "
                                   "training rows; give more data, or a smaller rule base (fewer terms per input, "
                                   "{init} clusters:K)", "init"))
        if method == "lse":
            tuned = anfis.with_consequents(system, lse.solve(system, structure, X, Y))
            trn = anfis.rmse(Y, sugeno_outputs(tuned, structure, X))
            chk = anfis.rmse(check[1], sugeno_outputs(tuned, structure, check[0])) if check else None
            epoch = anfis.Epoch(1, trn, chk, 0.0)
            if progress is not None:
                progress(epoch)
            return tuned, tuple(rules), [epoch], 1
        hybrid = anfis.Hybrid(epochs, consequents="consequents" in parts, premises="mf" in parts)
        tuned, history, chosen, _, _ = anfis.train(system, rules, X, Y, hybrid, check=check, progress=progress)
        return tuned, tuple(rules), history, chosen
    par = Parametrisation(system, rules, list(parts))
    if par.size == 0:
        raise OptionError(named(f"{{parts}} {','.join(parts)} selects no parameter of '{system}'", "parts"), "parts",
                          FLAGS["parts"])
    theta, history, chosen = search.optimise(par, X, Y, method, epochs, options.seed, check=check, progress=progress)
    tuned, new_rules = par.apply(theta)
    return tuned, new_rules, history, chosen


def _moved(before_sys, before_rules, after_sys, after_rules) -> list[MovedParameter]:
    import numpy as np

    from ..tune.params import PARTS, Parametrisation

    a = Parametrisation(before_sys, before_rules, PARTS)
    b = Parametrisation(after_sys, after_rules, PARTS)
    scale = np.maximum(np.abs(a.x0), 1.0)
    return [MovedParameter(parameter=a.names[k], before=float(a.x0[k]), after=float(b.x0[k]))
            for k in np.flatnonzero(np.abs(b.x0 - a.x0) > 1e-12 * scale)]


def _cross_validated(options: TuneOptions, checked, X, Y) -> list[float]:
    """``options.kfold``: the mean validation RMSE over the folds (consecutive rows) per epoch."""
    import numpy as np

    kfold = options.kfold
    if kfold > X.shape[0]:
        raise OptionError(named(f"{{kfold}} {kfold} needs at least {kfold} rows, but the data has "
                                f"{X.shape[0]}", "kfold"), "kfold")
    curves = []
    for held in np.array_split(np.arange(X.shape[0]), kfold):
        keep = np.setdiff1d(np.arange(X.shape[0]), held)
        _, _, hist, _ = _run(options, checked.system, checked.rules, X[keep], Y[keep], options.n_epochs,
                             (X[held], Y[held]), None)
        curves.append([e.validation for e in hist])
    length = min(len(c) for c in curves)
    return [float(v) for v in np.mean([c[:length] for c in curves], axis=0)]


def tune(rules, data, targets: Sequence[str] = (), *, options: TuneOptions | None = None,
         progress: Callable | None = None, **fields) -> Tuning:
    """Tune a rule base's parameters to data (``fdd rules tune``).

    Parameters
    ----------
    rules : str, Path or None
        The rule file (YAML, .fis); None with ``init``.
    data : str, Path, Table or (columns, array)
        Training rows: the input columns and the ``targets``.
    targets : sequence of str
        One column per output variable, in the system's order (a field of the options).
    options : :class:`~fddcli.tune.options.TuneOptions`, or its fields as keywords
        (``inputs``, ``method``, ``parts``, ``epochs``, ``validation``, ``kfold``, ``seed``,
        ``init``, ``system``).
    progress : callable, optional
        Called with each epoch (``epoch``, ``training``, ``validation``, ``step``).

    Raises
    ------
    OptionError, UsageError
        A bad option, or a rule base too large to tune (with what to do).
    DataError
        Missing or non-finite columns.
    """
    import numpy as np

    from ..tune.anfis import rmse
    from ..tune.search import engine_outputs
    from .common import as_table, options_of

    opts = options_of(TuneOptions, options, {**fields, "targets": tuple(targets)} if targets else fields)
    table = as_table(data)
    targets = list(opts.targets)
    spec, checked, source = _load(rules, table, opts)
    _check_rule_base(opts, checked)
    sysm = checked.system
    names = list(opts.inputs) if opts.inputs else [v.name for v in sysm.inputs]
    if len(names) != len(sysm.inputs):
        raise OptionError(named(f"rule set '{checked.name}' has {len(sysm.inputs)} inputs, but {{inputs}} names "
                                f"{len(names)} columns", "inputs"), "inputs")
    if len(targets) != len(sysm.outputs):
        raise OptionError(named(f"rule set '{checked.name}' has {len(sysm.outputs)} outputs "
                                f"({', '.join(v.name for v in sysm.outputs)}), but {len(targets)} {{targets}} columns "
                                "were given", "targets"), "targets", FLAGS["targets"])
    X, Y = _finite(table, names), _finite(table, targets)
    check = None
    if opts.validation is not None:
        vt = as_table(opts.validation)
        check = (_finite(vt, names), _finite(vt, targets))
    curve, n_epochs = [], opts.n_epochs
    if opts.kfold is not None:
        curve = _cross_validated(opts, checked, X, Y)
        n_epochs = int(np.argmin(curve)) + 1 if opts.method != "lse" else 1
    tuned, new_rules, history, chosen = _run(opts, sysm, checked.rules, X, Y, n_epochs, check, progress)
    final_chk = rmse(check[1], engine_outputs(tuned, new_rules, check[0])) if check is not None else None
    return Tuning(
        rules=source, system=checked.name, method=opts.method, tuned=list(opts.parts), inputs=names, targets=targets,
        samples=int(X.shape[0]), validation_samples=int(check[0].shape[0]) if check is not None else 0,
        kfold=opts.kfold or 0, seed=opts.seed, initial_error=rmse(Y, engine_outputs(sysm, checked.rules, X)),
        training_error=rmse(Y, engine_outputs(tuned, new_rules, X)), validation_error=final_chk, chosen_epoch=chosen,
        epochs=[TuneEpoch(epoch=e.epoch, training=e.training, validation=e.validation) for e in history],
        cross_validation=curve, moved=_moved(sysm, checked.rules, tuned, new_rules),
        output=None, tuned_system=tuned, resolved=tuple(new_rules), spec=spec)


# --- fdd diagnoser tune ---------------------------------------------------------------------------------

@result
class HeldOut(Result):
    """A diagnoser on the held-out runs: score, counts and the confusion matrix."""

    score: float = meta(minimum=0)
    counts: IsolationCounts
    confusion: dict[str, dict[str, int]] = meta(description="fault type -> what was isolated ('none', or places "
                                                            "joined by '+') -> runs")


@result
class DiagnoserTuningDoc(Result):
    """``fdd diagnoser tune``: the settings chosen on the selection runs, and chosen vs default on held-out runs."""

    version: Literal[1] = 1
    plant: str
    types: list[str] = meta(description="the fault types trained on, the healthy one first")
    weights: dict[str, float] = meta(description="missed, wrong and false (false alarms)")
    selection_seeds: list[int]
    held_out_seeds: list[int]
    chosen: ExtractionSettings
    default: ExtractionSettings
    tuned: HeldOut
    untuned: HeldOut = meta(description="the default settings (fdd extract kmeans's) on the same held-out runs")
    candidates: list[CandidateScore]
    rules_file: str
    diagnoser_file: str
    extraction: Any = meta(json=False, default=None)
    training: Any = meta(json=False, default=None)


def tune_diagnoser(plant, *, options: DiagnoserTuneOptions | None = None, progress: Callable | None = None,
                   **fields) -> DiagnoserTuningDoc:
    """Choose extraction settings by isolation on labelled simulated runs (``fdd diagnoser tune``).

    ``options`` is a :class:`~fddcli.diagnose.tune.DiagnoserTuneOptions`, or its fields as keywords.
    The grid's every point is extracted from the training runs of ``scenarios`` (as ``fdd extract
    kmeans``) and scored on the selection runs (every fault type and the healthy plant under seeds
    ``1..select`` with the base scenario's noise); the best, and the ``default`` settings, are then
    scored on the held-out runs (seeds ``select+1..select+held_out``), see
    :mod:`fddcli.diagnose.tune`. ``progress(done, total, what)`` follows the grid.

    Raises
    ------
    OptionError, UsageError
        A bad grid, weight or scenario.
    """
    from ..diagnose.extract import parse_scenarios, training_set
    from ..diagnose.tune import confusion, counts, labelled_runs, noisy_training, score, tune_extraction
    from .common import options_of
    from .plants import load_plant

    opts = options_of(DiagnoserTuneOptions, options, fields)
    plant = load_plant(plant)
    types = parse_scenarios(plant, list(opts.scenarios), list(opts.faults) if opts.faults else None)
    base, start, w = opts.base, opts.start, opts.weights
    data = training_set(plant, types, base, start)  # UsageError on an unknown base scenario
    places = [f for f in plant.faults if any(ft.size(f) for ft in types)]
    sel_seeds = list(range(1, opts.select + 1))
    held_seeds = list(range(opts.select + 1, opts.select + opts.held_out + 1))
    sel = labelled_runs(plant, types, base, start, sel_seeds, places)
    held = labelled_runs(plant, types, base, start, held_seeds, places)
    trainings = {False: data}
    if True in opts.noise:
        trainings[True] = noisy_training(data, labelled_runs(plant, types, base, start, [0], places))
    res = tune_extraction(plant, trainings, opts, sel, held, progress)

    def assessed(outs):
        c = counts(list(outs))
        return HeldOut(score=score(list(outs), w), counts=IsolationCounts(**c), confusion=confusion(list(outs)))

    return DiagnoserTuningDoc(
        plant=plant.name, types=[t.name for t in types], weights=w, selection_seeds=sel_seeds,
        held_out_seeds=held_seeds, chosen=res.chosen, default=res.default, tuned=assessed(res.held_out),
        untuned=assessed(res.held_out_default), candidates=list(res.candidates),
        rules_file="", diagnoser_file="", extraction=res.extraction, training=data)


#: the --json schemas of both commands (fdd schema), registered beside their models
MODELS["rules tune"] = (Tuning,)
MODELS["diagnoser tune"] = (DiagnoserTuningDoc,)
