"""Diagnosers: load, diagnose (``fdd diagnose``) and rule extraction (``fdd extract kmeans|ga``)."""
from __future__ import annotations

import os
from typing import Callable, Sequence

# re-exported: fdd diagnose's options and the gate of a replay job (``--fail-on/--max-degree``), a stdlib-only leaf
from ..diagnose.gate import DiagnoseOptions, Gate, failing, parse_gate  # noqa: F401
from ..resources import spec_path
from .common import LoadCache, as_table, cached, is_loaded, options_of
from .results import Diagnosis, Extraction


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


def diagnose(diagnoser, data, output=None, *, options=None, cache: LoadCache | None = None,
             runner: Callable | None = None, **fields) -> Diagnosis:
    """Diagnose faults from residuals with an FDES or FDEDS diagnoser (``fdd diagnose``, chapters 5 and 6).

    ``options`` is a :class:`~fddcli.diagnose.gate.DiagnoseOptions`, or its fields are given as
    keywords (``kind`` 'fdes' or 'fdeds'; ``form`` 'rules' or 'transitions', default rules when
    the spec has them; ``bind``; ``fmt``, ``chunk_rows``, ``follow``). Without ``output`` the
    residuals (a path, '-', a Table) are diagnosed in memory and the result keeps the arrays over
    time; with ``output`` (a path, '-' for stdout, ``False`` for nothing) they are read chunk by
    chunk, ``time``, the places and ``alarm.<place>`` are written as they go, and the result has no
    arrays (memory does not grow with the input). ``runner`` replaces
    :func:`fddcli.diagnose.stream.diagnose_stream` (same arguments, same result): the series run
    as chained tasks on workers (``fdd diagnose --task-rows``).
    """
    from ..diagnose.stream import diagnose_stream, run

    options = options_of(DiagnoseOptions, options, fields)
    diag = load_diagnoser(diagnoser, options.bind, cache=cache)
    if output is None and runner is None:
        return run(diag, as_table(data), options.kind, options.form)
    return (runner or diagnose_stream)(diag, data, output, options)


def extraction_types(plant, options) -> tuple:
    """The fault types an extraction trains on (``--scenarios``, ``--faults``, ``--ramp`` of an
    :class:`~fddcli.diagnose.extract.ExtractOptions`), the healthy one first."""
    from ..diagnose.extract import parse_scenarios, with_ramps
    from .plants import load_plant

    plant = load_plant(plant)
    return tuple(with_ramps(parse_scenarios(plant, list(options.scenarios),
                                            list(options.faults) if options.faults else None), options.ramp))


def extraction_training(plant, options=None, progress: Callable | None = None):
    """Simulate the training of ``fdd extract``: the fault model vs the healthy model for each fault type
    (Figure 6.9), and ``options.noise_runs`` healthy noisy runs of the base scenario; a
    :class:`~fddcli.diagnose.extract.TrainingSet`.

    ``options``: an :class:`~fddcli.diagnose.extract.ExtractOptions` (None: the command's defaults);
    ``progress(i, n, name)`` before each training simulation.
    """
    from ..diagnose.extract import ExtractOptions, training_set
    from .plants import load_plant

    options = options or ExtractOptions()
    plant = load_plant(plant)
    seeds = tuple(10000 + options.noise_runs * options.seed + i for i in range(options.noise_runs))
    return training_set(plant, list(extraction_types(plant, options)), options.base, options.start,
                        progress=progress, noise_seeds=seeds)


def _ambiguous(plant, data, spec: str | None) -> tuple[tuple[str, ...], ...]:
    """The groups of two or more trained faults in one structural ambiguity group of the plant
    (:func:`fddcli.api.structure.isolability`), in the plant's fault order; none when there is no plant
    spec ``spec`` or it has no structural model."""
    from ..errors import FddError
    from .structure import isolability

    if spec is None:
        return ()
    places = [f for f in plant.faults if any(ft.size(f) for ft in data.types)]
    try:
        groups = isolability(spec).ambiguity_groups
    except (FddError, ValueError, KeyError):
        return ()
    return tuple(tuple(f for f in places if f in g) for g in groups if sum(f in places for f in g) > 1)


def _kmeans(plant, options, fields: dict, spec, progress):
    """The k-means extraction both methods start from: the loaded plant, the options, the training set,
    the structural ambiguity groups and the extracted rules."""
    from ..diagnose.extract import ExtractOptions, extract_kmeans as kmeans
    from .plants import load_plant

    options = options_of(ExtractOptions, options, fields)
    spec = spec if spec is not None else (None if is_loaded(plant) else os.fspath(plant))
    plant = load_plant(plant)
    data = extraction_training(plant, options, progress)
    groups = _ambiguous(plant, data, spec)
    return options, data, groups, kmeans(plant, data, options, groups)


def extract_kmeans(plant, output: str, *, options=None, diagnoser: str | None = None, spec: str | None = None,
                   progress: Callable | None = None, **fields) -> Extraction:
    """Extract rules by k-means (``fdd extract kmeans``, 5.2.4.3.2, 6.3.2.1) from a simulated training
    of ``plant`` (a path, a shipped spec's name or a loaded plant), write the rule spec to ``output``
    and the diagnoser spec beside it (or to ``diagnoser``), and run it on its training runs.

    ``options`` is an :class:`~fddcli.diagnose.extract.ExtractOptions`, or its fields are given as
    keywords; ``spec``: the plant spec's path when ``plant`` is loaded (for its structural
    isolability); ``progress(i, n, name)`` before each training simulation (:func:`extraction_training`).
    Trained faults that the plant's structure cannot isolate from each other (an ambiguity group of
    :func:`fddcli.api.structure.isolability`) get one place standing for them all, whose verdict is
    "f1 or f2" (:func:`fddcli.diagnose.extract.grouped_places`)."""
    from ..diagnose.extract import written
    from ..diagnose.ga import fitness, fitness_data

    options, data, groups, ex = _kmeans(plant, options, fields, spec, progress)
    return written(ex, data, output, diagnoser, fitness(fitness_data(ex, data), ex.consequents), options.strict,
                   groups)


def extract_ga(plant, output: str, *, options=None, ga=None, diagnoser: str | None = None, spec: str | None = None,
               progress: Callable | None = None, **fields) -> Extraction:
    """Extract rules by a genetic algorithm over the k-means rules' consequents (``fdd extract ga``,
    5.2.4.3.1, eqs 5-12, 5-13), as :func:`extract_kmeans` does otherwise.

    ``ga`` is a :class:`~fddcli.diagnose.ga.GAOptions`; the keywords that are its fields make one
    (the others are the ``options``' fields). ``progress(i, n, name)`` before each training
    simulation, then ``progress(done, total, best fitness)`` after each generation."""
    from dataclasses import fields as fields_of

    from ..diagnose.extract import written
    from ..diagnose.ga import GAOptions, fitness, fitness_data, genetic, with_consequents

    names = {f.name for f in fields_of(GAOptions)}
    ga = options_of(GAOptions, ga, {k: fields.pop(k) for k in list(fields) if k in names})
    options, data, groups, ex = _kmeans(plant, options, fields, spec, progress)
    fd = fitness_data(ex, data, stride=ga.fitness_stride)
    res = genetic(fd, len(ex.rule_types), [len(lv) for lv in ex.levels], ga, options.seed, progress)
    out = with_consequents(ex, res.consequents, "ga", {"population": ga.population, "generations": ga.generations})
    return written(out, data, output, diagnoser, res.fitness, options.strict, groups,
                   history=list(res.history), kmeans_fitness=fitness(fd, ex.consequents))


def __getattr__(name: str):
    # the extraction's option objects and writer, defined beside their algorithms (numpy loads on first use)
    if name in ("DEFAULT_SCENARIOS", "ExtractOptions", "GAOptions", "write_extraction"):
        from ..diagnose import extract, ga

        return getattr(extract if name != "GAOptions" else ga, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
