"""Choosing a diagnoser's extraction settings by isolation on held-out labelled runs (``fdd diagnoser tune``).

Rule extraction (:mod:`fddcli.diagnose.extract`) has settings the thesis
sets by hand: the number of k-means centres (sub-events), the super-event
length ``N`` and the spacing of its sub-events, the super-event cut and the
places' alarm thresholds.  Here each combination of a grid is extracted from
the noise-free training runs, as ``fdd extract kmeans`` does, or (``noise``)
from the training types simulated once with the base scenario's noise (seed
0), so that the healthy type owns the super events noise makes; the diagnoser
it writes is run on *selection* runs: every faulty training type and the
healthy plant simulated again under other seeds, with their residuals as
``fdd residuals`` computes them.  Each run counts as isolated (the places that alarm are exactly the
faults it injected), missed (no place alarms), wrong (some other place
alarms) or, for a healthy run, a false alarm; the settings with the least
``w_missed * missed + w_wrong * wrong + w_false * false alarms`` win (ties:
the first in grid order).  The chosen and the default settings are then both
scored on *held-out* runs (yet other seeds) that took no part in the choice,
and the confusion matrices of both are reported.
"""
from __future__ import annotations

import itertools
import os
import tempfile
from dataclasses import dataclass, replace
from typing import Callable, Mapping

import numpy as np

from ..errors import Named, OptionError, UsageError
from ..result import Result, meta, result

#: the settings a tuned diagnoser is compared with when the caller gives none (``fdd diagnoser tune``
#: passes ``fdd extract kmeans``'s own option defaults); k-means restarts are the grid's
DEFAULTS = {"centres": "auto", "sequence": 20, "spacing": 1, "cut": 0.01, "threshold": 0.25}
OUTCOMES = ("isolated", "missed", "wrong", "false_alarm", "quiet")


#: the command-line option whose name differs from its field of :class:`DiagnoserTuneOptions`
FLAGS = {"noise": "--train-noise"}


@dataclass(frozen=True, kw_only=True)
class DiagnoserTuneOptions:
    """How ``fdd diagnoser tune`` chooses (:func:`fddcli.api.tune.tune_diagnoser`), checked once.

    The fault types ``scenarios`` (as ``fdd extract kmeans`` takes them; ``faults``: what the
    single/double/triple generators combine) simulated from the ``base`` scenario with the faults
    from ``start``; the grid: ``centres``, ``sequence``, ``spacing``, ``cut``, ``threshold`` and
    ``noise`` (extract from the noise-free training runs, False, or from the same types with the
    base scenario's noise under seed 0, True); the score's ``weights`` (``missed``, ``wrong``,
    ``false``: 'missed=W,...' or a mapping, default 1 each); ``select`` seeds (1..select) the
    settings are chosen on and ``held_out`` seeds after them; k-means ``restarts`` and ``seed``;
    ``default``: the settings compared with (:data:`DEFAULTS`). A bad value raises OptionError
    naming the field.
    """

    scenarios: tuple[str, ...] = ("single:0.5",)
    faults: tuple[str, ...] | None = None
    base: str = "nominal"
    start: float = 0.0
    centres: tuple[int, ...] = (4, 8, 16)
    sequence: tuple[int, ...] = (5, 10, 20)
    spacing: tuple[int, ...] = (1, 10)
    cut: tuple[float, ...] = (0.01, 0.9)
    threshold: tuple[float, ...] = (0.1, 0.25)
    noise: tuple[bool, ...] = (False, True)
    weights: str | Mapping[str, float] | None = None
    select: int = 2
    held_out: int = 5
    restarts: int = 1
    seed: int = 0
    default: Mapping[str, object] | None = None

    def __post_init__(self):
        def set_(name, value):  # normalised values on a frozen dataclass
            object.__setattr__(self, name, value)

        set_("scenarios", tuple(self.scenarios))
        set_("faults", tuple(self.faults) if self.faults else None)
        set_("weights", _weights(self.weights))
        for key, kind, lo, hi in (("centres", int, 1, None), ("sequence", int, 1, None), ("spacing", int, 1, None),
                                  ("cut", float, 0, 1), ("threshold", float, 0, 1), ("noise", bool, 0, 1)):
            values = tuple(kind(v) for v in getattr(self, key))
            set_(key, values)
            bad = [v for v in values if v < lo or (hi is not None and v > hi)]
            if bad or not values:
                rng = f"at least {lo}" if hi is None else f"in [{lo}, {hi}]"
                raise OptionError(Named(f"every {{{key}}} value must be {rng}, but found '{bad[0] if bad else ''}'",
                                        key, flags=FLAGS), key, FLAGS.get(key))
        if self.select < 1 or self.held_out < 1:
            raise OptionError(Named("{select} and {held_out} need at least one seed each", "select", "held_out"),
                              "select")

    @property
    def grid(self) -> dict[str, list]:
        """The settings grid: a list of values per setting."""
        return {key: list(getattr(self, key)) for key in ("centres", "sequence", "spacing", "cut", "threshold",
                                                           "noise")}


def _weights(text: str | Mapping[str, float] | None) -> dict[str, float]:
    """The score's weights from 'missed=W,wrong=W,false=W' (or a mapping); the missing ones are 1."""
    out = {"missed": 1.0, "wrong": 1.0, "false": 1.0}
    if isinstance(text, Mapping):
        items = text.items()
    else:
        items = []
        for part in (text or "").split(","):
            if part.strip():
                key, sep, value = part.partition("=")
                try:
                    items.append((key.strip(), float(value) if sep else float("nan")))
                except ValueError:
                    items.append((key.strip(), float("nan")))
    for key, value in items:
        if key not in out or not (value >= 0):
            raise OptionError(f"expected missed=W, wrong=W and false=W with W >= 0, but found '{key}={value}'",
                              "weights")
        out[key] = float(value)
    return out


@result
class ExtractionSettings(Result):
    """One point of the settings grid."""

    centres: int | str = meta(description="k-means centres, or 'auto' (the default's knee of the cost curve)")
    sequence: int = meta(minimum=1)
    spacing: int = meta(minimum=1)
    cut: float = meta(minimum=0, maximum=1)
    threshold: float = meta(minimum=0, maximum=1)
    noise: bool = meta(description="extracted from training runs with the base scenario's noise (seed 0)")


@result
class IsolationCounts(Result):
    """Runs by verdict: isolated exactly, missed (no alarm), wrong (another place), false alarm, quiet (healthy)."""

    isolated: int = meta(minimum=0)
    missed: int = meta(minimum=0)
    wrong: int = meta(minimum=0)
    false_alarm: int = meta(minimum=0)
    quiet: int = meta(minimum=0)


@result
class CandidateScore(Result):
    """A grid point's weighted score and counts on the selection runs."""

    settings: ExtractionSettings
    score: float = meta(minimum=0)
    counts: IsolationCounts


@dataclass(frozen=True)
class LabelledRun:
    """A simulated run: its fault type, the faults it injects and its normalised residuals (T, q)."""

    type: str
    injected: tuple[str, ...]
    seed: int
    residuals: np.ndarray


@dataclass(frozen=True)
class Outcome:
    """What a diagnoser isolated on one run, and how that counts."""

    type: str
    seed: int
    injected: tuple[str, ...]
    isolated: tuple[str, ...]

    @property
    def verdict(self) -> str:
        if not self.injected:
            return "false_alarm" if self.isolated else "quiet"
        if not self.isolated:
            return "missed"
        return "isolated" if set(self.isolated) == set(self.injected) else "wrong"


def counts(outcomes: list[Outcome]) -> dict[str, int]:
    """How many runs had each verdict (:data:`OUTCOMES`)."""
    out = dict.fromkeys(OUTCOMES, 0)
    for o in outcomes:
        out[o.verdict] += 1
    return out


def score(outcomes: list[Outcome], weights: dict[str, float]) -> float:
    """``w_missed * missed + w_wrong * wrong + w_false * false alarms``."""
    c = counts(outcomes)
    return weights["missed"] * c["missed"] + weights["wrong"] * c["wrong"] + weights["false"] * c["false_alarm"]


def confusion(outcomes: list[Outcome]) -> dict[str, dict[str, int]]:
    """Fault type -> {what was isolated ('none', or the places joined by '+') -> runs}."""
    out: dict[str, dict[str, int]] = {}
    for o in outcomes:
        key = "+".join(o.isolated) if o.isolated else "none"
        row = out.setdefault(o.type, {})
        row[key] = row.get(key, 0) + 1
    return out


def labelled_runs(plant, types, base: str, start: float, seeds, places) -> list[LabelledRun]:
    """Every fault type (the healthy one included) simulated under each seed, and its residuals.

    Each run is the base scenario (its inputs, setpoints, controllers and
    noise) with the type's faults from ``start``, simulated as ``fdd simulate
    --seed`` does, and its residuals are those ``fdd residuals`` writes
    (the open-loop model driven by the recorded inputs, normalised): what the
    diagnoser meets once deployed.
    """
    from ..detect.residuals import normalise, open_loop, signals_from_table
    from ..data import Table
    from ..simulate.run import simulate
    from ..spec.plant import FaultEvent

    sc = plant.scenarios[base]
    out = []
    for ft in types:
        faults = {f: FaultEvent(value=v, start=start) if not ft.ramp else
                  FaultEvent(value=v, start=start, profile="incipient", end=start + ft.ramp) for f, v in ft.faults}
        scen = sc.model_copy(update={"faults": faults})
        injected = tuple(p for p in places if ft.size(p))
        for s in seeds:
            cols, rows = simulate(plant, scen, seed=int(s)).columns()
            sig = signals_from_table(plant, Table(tuple(cols), np.asarray(rows, dtype=np.float64),
                                                  f"<{ft.name} seed {s}>"))
            r = normalise(sig.y - open_loop(plant, sig), plant)
            out.append(LabelledRun(ft.name, injected, int(s), np.ascontiguousarray(r.T)))
    return out


class _Compiled:
    """A written-and-built diagnoser of one extraction, run on labelled runs at several thresholds."""

    def __init__(self, ex, folder: str, dt: float):
        from ..spec.document import load_spec
        from .build import build
        from .extract import write_extraction

        diag = write_extraction(ex, os.path.join(folder, "rules.yaml"), os.path.join(folder, "diagnoser.yaml"))
        self.diag = build(load_spec(diag, ("diagnoser",)))
        self.ex, self.dt = ex, dt

    def outcomes(self, runs: list[LabelledRun], thresholds) -> dict[float, list[Outcome]]:
        from ..data import Table
        from .stream import run, summarise

        out: dict[float, list[Outcome]] = {float(t): [] for t in thresholds}
        for lr in runs:
            t = np.arange(lr.residuals.shape[0]) * self.dt
            res = run(self.diag, Table(("time", *self.ex.sources), np.column_stack([t, lr.residuals]),
                                       f"<run '{lr.type}' seed {lr.seed}>"))
            for thr in out:
                # the written thresholds are the extraction's threshold times a per-place scale
                d = replace(self.diag, thresholds=self.diag.thresholds * (thr / self.ex.threshold))
                found = summarise(d, res.kind, res.form, res.time, res.degrees, res.gate).faults
                out[thr].append(Outcome(lr.type, lr.seed, lr.injected, tuple(sorted(f.name for f in found))))
        return out


@dataclass(frozen=True)
class DiagnoserTuning:
    """The chosen extraction, every candidate's selection score, and chosen vs default on held-out runs."""

    extraction: object
    chosen: ExtractionSettings
    default: ExtractionSettings
    candidates: tuple[CandidateScore, ...]
    held_out: tuple[Outcome, ...]
    held_out_default: tuple[Outcome, ...]
    weights: dict


def noisy_training(data, runs: list[LabelledRun]):
    """``data`` (a TrainingSet) with its residuals replaced by the one noisy run of each of its types."""
    from .extract import TrainingSet

    by_type = {r.type: r.residuals for r in runs}
    return TrainingSet(data.types, tuple(by_type[t.name] for t in data.types), data.onset, data.outputs, data.dt)


def tune_extraction(plant, trainings: dict, options: DiagnoserTuneOptions, select_runs: list[LabelledRun],
                    held_runs: list[LabelledRun], progress: Callable | None = None) -> DiagnoserTuning:
    """Extract every grid point, choose by the weighted selection score, score chosen and default on held-out runs.

    Parameters
    ----------
    plant : the plant the training set came from
    trainings : dict
        ``{False: the noise-free training runs (fddcli.diagnose.extract.training_set),
        True: the same types with noise (noisy_training)}``; the default
        settings use the noise-free ones, as ``fdd extract kmeans`` does.
    options : DiagnoserTuneOptions
        The grid, the weights of the score, the k-means ``restarts`` and ``seed`` of every
        extraction, and the ``default`` settings compared with (:data:`DEFAULTS`; extracted
        with the same restarts as the grid).
    select_runs, held_runs : list of LabelledRun
        Runs the choice is made on, and runs it is only assessed on.
    progress : callable, optional
        ``progress(done, total, what)`` after each extraction.
    """
    from .extract import ExtractOptions, extract_kmeans

    grid, weights, default = options.grid, options.weights, options.default
    restarts, seed = options.restarts, options.seed
    data = trainings[False]
    T = data.residuals[0].shape[0]
    shapes = [(z, k, n, s) for z, k, n, s in itertools.product(grid["noise"], grid["centres"], grid["sequence"],
                                                                 grid["spacing"]) if (n - 1) * s + 1 <= T]
    if not shapes:
        raise UsageError(Named(f"every {{sequence}} and {{spacing}} of the grid spans more than the training runs ({T} "
                               "samples)", "sequence", "spacing"))
    base = {**DEFAULTS, **(default or {})}
    default = ExtractionSettings(centres=base["centres"], sequence=int(base["sequence"]), spacing=int(base["spacing"]),
                                 cut=float(base["cut"]), threshold=float(base["threshold"]), noise=False)
    candidates, best = [], None
    with tempfile.TemporaryDirectory(prefix="fdd-tune-") as folder:
        def compiled(z, k, n, s, cut, threshold=DEFAULTS["threshold"]):
            ex = extract_kmeans(plant, trainings[z], ExtractOptions(centres=k, sequence=n, restarts=restarts, seed=seed,
                                                                    cut=cut, spacing=s, threshold=threshold))
            return _Compiled(ex, folder, data.dt)

        for i, (z, k, n, s) in enumerate(shapes):
            for cut in grid["cut"]:
                c = compiled(z, k, n, s, cut)
                for thr, outs in c.outcomes(select_runs, grid["threshold"]).items():
                    st = ExtractionSettings(centres=k, sequence=n, spacing=s, cut=float(cut), threshold=thr,
                                            noise=bool(z))
                    cand = CandidateScore(settings=st, score=score(outs, weights),
                                          counts=IsolationCounts(**counts(outs)))
                    candidates.append(cand)
                    if best is None or cand.score < best[0].score:
                        best = (cand, c.ex)
            if progress is not None:
                progress(i + 1, len(shapes), f"centres {k}, sequence {n}, spacing {s}{', noisy' if z else ''}")
        chosen, ex = best
        ex = replace(ex, threshold=chosen.settings.threshold)
        held = _Compiled(ex, folder, data.dt).outcomes(held_runs, [chosen.settings.threshold])[chosen.settings.threshold]
        d = compiled(False, default.centres, min(default.sequence, (T - 1) // default.spacing + 1), default.spacing,
                     default.cut, default.threshold)
        held_default = d.outcomes(held_runs, [default.threshold])[default.threshold]
    return DiagnoserTuning(ex, chosen.settings, default, tuple(candidates), tuple(held), tuple(held_default),
                           dict(weights))
