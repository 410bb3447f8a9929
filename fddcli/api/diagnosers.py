"""Diagnosers: load, diagnose (``fdd diagnose``) and rule extraction (``fdd extract kmeans|ga``)."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Callable, Sequence

# re-exported: the gate of a replay job (``fdd diagnose --fail-on/--max-degree``), a stdlib-only leaf
from ..diagnose.gate import Gate, failing, parse_gate  # noqa: F401
from ..errors import Named, UsageError
from ..resources import spec_path
from .common import LoadCache, as_table, cached, is_loaded
from .results import CostPoint, Diagnosis, Extraction, IsolatedFault, PlaceSummary


def load_diagnoser(path, binds: Sequence[str] | None = None, *, cache: LoadCache | None = None):
    """A built FDES/FDEDS diagnoser from a diagnoser spec or a rule spec (YAML, .fis, .fll) with 'fdes'/'fdeds' systems.

    ``binds`` are ``INPUT=COLUMN[:SCALE]`` overrides of the source bindings
    (``fdd diagnose --bind``); ``cache`` keeps built diagnosers for a caller
    running many tasks (default: build afresh).
    """
    from ..diagnose.build import build
    from ..spec.document import load_spec

    if is_loaded(path):
        return path
    path = spec_path(path)
    bound = tuple(binds) if binds else None
    return cached(cache, "diagnoser", path, bound, lambda: build(load_spec(path, ("diagnoser", "fuzzy")),
                                                         list(bound) if bound else None))


def diagnose_options(kind: str, form: str | None) -> None:
    """Check a diagnoser kind ('fdes', 'fdeds') and FDES form (None, 'rules', 'transitions'); UsageError if not."""
    if kind not in ("fdes", "fdeds"):
        raise UsageError(Named(f"{{kind}} must be 'fdes' or 'fdeds', but found '{kind}'", "kind"))
    if form not in (None, "rules", "transitions"):
        raise UsageError(Named(f"{{form}} must be 'rules' or 'transitions', but found '{form}'", "form"))


def diagnose(diagnoser, data, kind: str = "fdes", form: str | None = None) -> Diagnosis:
    """Diagnose faults from residuals with an FDES or FDEDS diagnoser (``fdd diagnose``, chapters 5 and 6).

    ``form`` is 'rules' (recurrent rule base) or 'transitions' (event
    transition matrices); default: rules when the spec has them.
    """
    import numpy as np

    from ..diagnose.run import run

    diagnose_options(kind, form)
    diag = load_diagnoser(diagnoser)
    res = run(diag, as_table(data), kind, form)
    opened = np.flatnonzero(res.gate)
    return Diagnosis(
        diagnoser=diag.name, kind=kind, form=res.form, samples=int(res.time.size),
        # without a detector the places run from the first sample: nothing was detected
        detected_at=float(res.time[opened[0]]) if opened.size and diag.detector is not None else None,
        faults=[isolated_fault(diag, f) for f in res.faults],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                             final=float(res.places[-1, i]), peak=float(res.places[:, i].max()))
                for i, n in enumerate(res.place_names)],
        run=res)


def isolated_fault(diag, f) -> IsolatedFault:
    """The typed isolated fault of a ranked place; a place of an ambiguity group also names its
    faults and the verdict "f1 or f2 (...)" (:func:`fddcli.diagnose.build.group_reading`)."""
    p = diag.place_names.index(f.name)
    group = {"group": list(diag.groups[p]), "reading": diag.readings[p]} if diag.groups and diag.groups[p] else {}
    return IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                         rank=f.rank, **group)


def diagnose_stream(diagnoser, data, output=None, kind: str = "fdes", form: str | None = None, *,
                    fmt: str | None = None, chunk_rows: int = 65536, follow: bool = False,
                    runner: Callable | None = None) -> Diagnosis:
    """:func:`diagnose` chunk by chunk over a path or '-', writing ``time``, the places and
    ``alarm.<place>`` to ``output`` as it goes (``False``: nothing; ``None``: stdout).

    Memory does not grow with the input; ``run`` is a :class:`fddcli.diagnose.stream.Summary`
    (faults, place names, thresholds, final and peak places; no arrays over time). ``runner``
    replaces :func:`fddcli.diagnose.stream.diagnose_stream` (same arguments, same result): the
    series run as chained tasks on workers (``fdd diagnose --task-rows``).
    """
    import numpy as np

    from ..diagnose.stream import diagnose_stream as _stream

    diagnose_options(kind, form)
    diag = load_diagnoser(diagnoser)
    res = (runner or _stream)(diag, str(data), output, kind, form, fmt=fmt, chunk_rows=chunk_rows, follow=follow)
    return Diagnosis(
        diagnoser=diag.name, kind=kind, form=res.form, samples=res.samples, detected_at=res.detected_at if diag.detector is not None else None,
        faults=[isolated_fault(diag, f) for f in res.faults],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                             final=float(res.final[i]), peak=float(res.peak[i]))
                for i, n in enumerate(res.place_names)],
        run=res)


def extraction(ex, fitness: float, rules_file: str, diagnoser_file: str, **extra) -> Extraction:
    """The typed summary of a rule extraction (``fdd extract kmeans|ga``)."""
    return Extraction(
        method=ex.method, plant=ex.plant, types=len(ex.types), samples=ex.settings["samples"],
        centres=int(ex.centres.shape[0]), sequence=ex.sequence, super_events=int(ex.sequences.shape[0]),
        rules=len(ex.rule_types), without_rule=[ex.label(i) for i in ex.without_rule()], places=list(ex.places),
        cost=ex.cost,
        cost_curve=[CostPoint(centres=k, cost=j) for k, j in ex.costs], fitness=fitness, rules_file=rules_file,
        diagnoser_file=diagnoser_file, **extra, **({"groups": [list(g) for g in ex.groups if g]} if ex.groups else {}))


# --- rule extraction (fdd extract kmeans|ga, thesis 5.2.4.3, 6.3.2.1) ---------------------------------------

#: the training faults without --scenarios: each fault alone at three sizes spread over its bounds
#: (a tenth to four fifths of the way to its far bound, :func:`fddcli.diagnose.extract.spread_sizes`)
DEFAULT_SCENARIOS = "spread:3"
#: healthy noisy runs of the base scenario whose largest residual the written detector stays above
NOISE_RUNS = 3


@dataclass(frozen=True)
class ExtractOptions:
    """The settings of ``fdd extract kmeans|ga`` shared by both methods (the command's defaults).

    ``sweep`` is the ``--sweep`` text (centre counts, comma-separated); ``noise_runs`` healthy noisy
    runs of ``base`` (seeds ``10000 + NOISE_RUNS * seed + i``) set the floor of the detector's thresholds.
    """

    scenarios: tuple[str, ...] = (DEFAULT_SCENARIOS,)
    faults: tuple[str, ...] | None = None
    base: str = "nominal"
    start: float = 0.0
    centres: str = "auto"
    sweep: str | None = None
    sequence: int = 20
    restarts: int = 10
    seed: int = 0
    threshold: float = 0.5
    detect: float = 0.05
    sub_cut: float = 0.05
    cut: float = 0.01
    stride: int = 1
    ramp: float = 0.0
    spacing: int = 1
    strict: bool = False
    noise_runs: int = NOISE_RUNS

    def check(self) -> tuple[int, ...] | None:
        """UsageError (exit 2) for a bad setting; the ``--sweep`` centre counts (None: the default sweep)."""
        if self.centres != "auto" and not (str(self.centres).isdigit() and int(self.centres) >= 1):
            raise UsageError(Named(f"{{centres}} must be a positive whole number or 'auto', but found '{self.centres}'",
                                   "centres"))
        if self.sequence < 1:
            raise UsageError(Named(f"{{sequence}} must be at least 1, but found '{self.sequence}'", "sequence"))
        if not 0.0 <= self.threshold <= 1.0:
            raise UsageError(Named(f"{{threshold}} must be in [0, 1], but found '{self.threshold:g}'", "threshold"))
        try:
            ks = tuple(int(k) for k in self.sweep.split(",")) if self.sweep else None
        except ValueError:
            raise UsageError(Named(f"{{sweep}} expects whole numbers separated by commas, but found '{self.sweep}'",
                                   "sweep")) from None
        if self.ramp < 0:
            raise UsageError(Named(f"{{ramp}} must be 0 (abrupt only) or a positive number of seconds, but found "
                                   f"'{self.ramp:g}'", "ramp"))
        return ks


@dataclass(frozen=True)
class GAOptions:
    """The genetic algorithm's settings (``fdd extract ga``, eqs 5-12, 5-13)."""

    population: int = 30
    generations: int = 40
    elite: int = 2
    crossover: float = 0.8
    mutation: float = 0.01
    fitness_stride: int = 5

    def check(self) -> None:
        if self.elite >= self.population:
            raise UsageError(Named(f"{{elite}} must be smaller than {{population}} ({self.population}), but found "
                                   f"'{self.elite}'", "elite", "population"))


@dataclass(frozen=True, eq=False)
class ExtractionTraining:
    """The simulated training of an extraction: the plant, the settings and the residuals of each fault type."""

    plant: "Plant"  # noqa: F821 (fddcli.plants.model.Plant)
    options: ExtractOptions
    data: "TrainingSet"  # noqa: F821 (fddcli.diagnose.extract.TrainingSet)
    spec: str | None = None  # the plant spec's path, for its structural isolability

    @property
    def types(self) -> tuple:
        return self.data.types


@dataclass(frozen=True, eq=False)
class ExtractionOutcome:
    """A written extraction: the ``--json`` summary, the extracted rule base and the training isolation
    warning (None when the written diagnoser isolates every training fault)."""

    summary: Extraction
    extraction: "ExtractedRules"  # noqa: F821 (fddcli.diagnose.extract.Extraction)
    isolation_warning: str | None = None
    ambiguous: tuple[tuple[str, ...], ...] = ()  # trained faults no residual tells apart (structure)

    def notes(self) -> list[str]:
        """A line per group of trained faults the plant's structure cannot isolate from each other,
        naming the one place the diagnoser answers with for the group."""
        return [f"note: the training faults {' and '.join(repr(f) for f in g)} cannot be told apart: no residual "
                "of the plant is sensitive to one and not to the other (fdd structure isolability), so the "
                f"diagnoser names them as one answer, the place '{'_or_'.join(g)}' ({' or '.join(g)})"
                for g in self.ambiguous]

    @property
    def without_rule(self) -> list[str]:
        return self.summary.without_rule


def extraction_types(plant, options: ExtractOptions) -> tuple:
    """The fault types an extraction trains on (``--scenarios``, ``--faults``, ``--ramp``), the healthy one first."""
    from ..diagnose.extract import parse_scenarios, with_ramps
    from .plants import load_plant

    options.check()
    plant = load_plant(plant)
    return tuple(with_ramps(parse_scenarios(plant, list(options.scenarios),
                                            list(options.faults) if options.faults else None), options.ramp))


def extraction_training(plant, options: ExtractOptions = ExtractOptions(), progress: Callable | None = None,
                        types: Sequence | None = None, spec: str | None = None) -> ExtractionTraining:
    """Simulate the training of ``fdd extract``: the fault model vs the healthy model for each fault type
    (Figure 6.9), and ``options.noise_runs`` healthy noisy runs of the base scenario.

    ``progress(i, n, name)`` before each training simulation; ``types``: from :func:`extraction_types`;
    ``spec``: the plant spec's path when ``plant`` is a loaded plant (default: ``plant`` itself when a path).
    """
    from ..diagnose.extract import training_set
    from .plants import load_plant

    options.check()
    spec = spec if spec is not None else (str(plant) if isinstance(plant, (str, os.PathLike)) else None)
    plant = load_plant(plant)
    types = list(types) if types is not None else list(extraction_types(plant, options))
    seeds = tuple(10000 + options.noise_runs * options.seed + i for i in range(options.noise_runs))
    data = training_set(plant, types, options.base, options.start, progress=progress, noise_seeds=seeds)
    return ExtractionTraining(plant, options, data, spec)


def _ambiguous(training: ExtractionTraining) -> tuple[tuple[str, ...], ...]:
    """The groups of two or more trained faults in one structural ambiguity group of the plant
    (:func:`fddcli.api.structure.isolability`), in the plant's fault order; none when the spec has
    no structural model."""
    from ..errors import FddError
    from .structure import isolability

    if training.spec is None:
        return ()
    places = [f for f in training.plant.faults if any(ft.size(f) for ft in training.types)]
    try:
        groups = isolability(training.spec).ambiguity_groups
    except (FddError, ValueError, KeyError):
        return ()
    return tuple(tuple(f for f in places if f in g) for g in groups if sum(f in places for f in g) > 1)


def _kmeans(training: ExtractionTraining, groups=()):
    from ..diagnose.extract import extract_kmeans as _extract

    o = training.options
    ks = o.check()
    return _extract(training.plant, training.data, o.centres if o.centres == "auto" else int(o.centres), o.sequence,
                    o.restarts, o.seed, sub_cut=o.sub_cut, super_cut=o.cut, threshold=o.threshold, detect=o.detect,
                    sweep=list(ks) if ks else None, plant_name=training.plant.name, stride=o.stride,
                    spacing=o.spacing, groups=groups)


def write_extraction(ex, output: str, diagnoser: str | None = None) -> str:
    """Write an extraction's rule spec to ``output`` and its diagnoser spec beside it (or to
    ``diagnoser``; default ``RULES_diagnoser.yaml``), each atomically; the diagnoser's path."""
    import os

    from ..diagnose.extract import diagnoser_text, rules_text
    from ..data import atomic_output

    with atomic_output(output) as fh:
        fh.write(rules_text(ex))
    diag = diagnoser or os.path.join(os.path.dirname(output), os.path.splitext(os.path.basename(output))[0]
                                     + "_diagnoser.yaml")
    rel = os.path.relpath(output, os.path.dirname(os.path.abspath(diag)) or ".")
    with atomic_output(diag) as fh:
        fh.write(diagnoser_text(ex, rel))
    return diag


def _isolation(ex, data, output: str, diag: str, strict: bool):
    """Run the written diagnoser on its training runs: the typed isolations and the warning for every
    training fault it does not isolate (with ``strict``: NumericalError, the written files removed)."""
    import os

    from ..diagnose.extract import training_isolation
    from ..errors import NumericalError
    from .results import TrainingIsolation

    try:
        found = training_isolation(ex, data, diag)
        label = {t.name: ex.label(i) for i, t in enumerate(ex.types)}
        missed = [f for f in found if not f.hit]
        msg = None
        if missed:
            what = "; ".join(f"'{label[f.type]}' (isolated: " + (", ".join(repr(p) for p in f.isolated) or "none")
                             + ")" for f in missed)
            msg = (f"the extracted rules isolate {len(found) - len(missed)} of their {len(found)} training fault"
                   f"{'s' if len(found) > 1 else ''}: '{diag}' run on its own training residuals misses {what}; "
                   "try another --base scenario (one whose inputs make the fault show in the residuals), more "
                   "--centres or a lower --threshold")
            if strict:
                raise NumericalError(msg)
    except Exception:
        if strict:
            for path in (output, diag):
                if os.path.exists(path):
                    os.remove(path)
        raise
    return [TrainingIsolation(type=f.type, injected=list(f.injected), isolated=list(f.isolated), hit=f.hit)
            for f in found], msg


def extract_kmeans(training: ExtractionTraining, output: str, diagnoser: str | None = None) -> ExtractionOutcome:
    """Extract rules by k-means (``fdd extract kmeans``, 5.2.4.3.2, 6.3.2.1) from a simulated training,
    write the rule spec to ``output`` and the diagnoser spec beside it, and run it on its training runs.

    Trained faults that the plant's structure cannot isolate from each other (an ambiguity group of
    :func:`fddcli.api.structure.isolability`) get one place standing for them all, whose verdict is
    "f1 or f2" (:func:`fddcli.diagnose.extract.grouped_places`)."""
    from ..diagnose.ga import fitness, fitness_data

    groups = _ambiguous(training)
    ex = _kmeans(training, groups)
    diag = write_extraction(ex, output, diagnoser)
    isolation, msg = _isolation(ex, training.data, output, diag, training.options.strict)
    doc = extraction(ex, fitness(fitness_data(ex, training.data), ex.consequents), output, diag,
                     training_isolation=isolation)
    return ExtractionOutcome(doc, ex, msg, groups)


def extract_ga(training: ExtractionTraining, ga: GAOptions, output: str, diagnoser: str | None = None,
               progress: Callable | None = None) -> ExtractionOutcome:
    """Extract rules by a genetic algorithm over the k-means rules' consequents (``fdd extract ga``,
    5.2.4.3.1, eqs 5-12, 5-13); ``progress(done, total)`` after each generation."""
    from ..diagnose.ga import fitness, fitness_data, genetic, with_consequents

    ga.check()
    groups = _ambiguous(training)
    ex = _kmeans(training, groups)
    fd = fitness_data(ex, training.data, stride=ga.fitness_stride)
    res = genetic(fd, len(ex.rule_types), [len(lv) for lv in ex.levels], ga.population, ga.generations, ga.elite,
                  ga.crossover, ga.mutation, training.options.seed, progress=progress)
    out = with_consequents(ex, res.consequents, "ga", {"population": ga.population, "generations": ga.generations})
    diag = write_extraction(out, output, diagnoser)
    isolation, msg = _isolation(out, training.data, output, diag, training.options.strict)
    doc = extraction(out, res.fitness, output, diag, history=list(res.history), kmeans_fitness=fitness(fd, ex.consequents),
                     training_isolation=isolation)
    return ExtractionOutcome(doc, out, msg, groups)
