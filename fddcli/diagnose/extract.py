"""Off-line rule extraction from a plant's fault model (thesis 5.2.4.3, 6.3.2.1, Figure 6.9).

The fault model and the healthy model are simulated with the same inputs
over declared *fault types* (single, double, triple faults with their sizes);
the residuals ``r = y_fault - y_healthy``, normalised like ``fdd residuals``
writes them, are classified by k-means (:mod:`fddcli.diagnose.cluster`).
The centres are the sub-events; every window of the last ``N`` sub-events
(nearest centres) of a training run is a super event, owned by the fault
type in whose runs it occurs most often; the rule of fault type ``f`` is

    IF super event s_a OR s_b OR ... (those f owns) THEN place_1 is C_1 ... place_P is C_P

(eq 6-4, Appendix A), ``C_p`` the label of fault ``p``'s size in ``f``
(known, since fdd injected it).  :class:`ExtractedRules` holds the rule base;
:func:`rules_text` writes the ``kind: fuzzy`` rule spec in the Appendix A
notation and :func:`diagnoser_text` the ``kind: diagnoser`` spec with the
super-event generator that ``fdd diagnose`` runs it with.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..errors import Named, UsageError, did_you_mean
from ..spec.emit import document, fixed, header, quoted


#: the training faults without --scenarios: each fault alone at three sizes spread over its bounds
#: (a tenth to four fifths of the way to its far bound, :func:`spread_sizes`)
DEFAULT_SCENARIOS = "spread:3"
#: healthy noisy runs of the base scenario whose largest residual the written detector stays above
NOISE_RUNS = 3


@dataclass(frozen=True, kw_only=True)
class ExtractOptions:
    """How ``fdd extract kmeans|ga`` trains and extracts (the command's defaults), checked once, where they are made.

    The training: fault types ``scenarios`` (:func:`parse_scenarios`) of ``faults``, also ramped
    over ``ramp`` seconds, on the inputs of scenario ``base`` from ``start``; ``noise_runs``
    healthy noisy runs of ``base`` (seeds ``10000 + NOISE_RUNS * seed + i``) set the floor of the
    detector's thresholds. The extraction (:func:`extract_kmeans`): ``centres`` (a count or 'auto',
    sweeping ``sweep``: counts or their comma-separated text), ``sequence``, ``spacing``,
    ``stride``, ``restarts``, ``seed``, ``sub_cut``, ``cut``, the written ``threshold`` and
    ``detect``; ``strict``: fail when the written diagnoser misses a training fault. A bad value
    raises UsageError naming the parameter (:class:`~fddcli.errors.Named`: a command prints its flag).
    """

    scenarios: tuple[str, ...] = (DEFAULT_SCENARIOS,)
    faults: tuple[str, ...] | None = None
    base: str = "nominal"
    start: float = 0.0
    centres: int | Literal["auto"] = "auto"
    sweep: tuple[int, ...] | None = None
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

    def __post_init__(self):
        if self.centres != "auto" and not (str(self.centres).isdigit() and int(self.centres) >= 1):
            raise UsageError(Named(f"{{centres}} must be a positive whole number or 'auto', but found '{self.centres}'",
                                   "centres"))
        if self.sequence < 1:
            raise UsageError(Named(f"{{sequence}} must be at least 1, but found '{self.sequence}'", "sequence"))
        if not 0.0 <= self.threshold <= 1.0:
            raise UsageError(Named(f"{{threshold}} must be in [0, 1], but found '{self.threshold:g}'", "threshold"))
        try:
            raw = self.sweep or ()
            ks = tuple(int(k) for k in (raw.split(",") if isinstance(raw, str) else raw))
        except ValueError:
            raise UsageError(Named(f"{{sweep}} expects whole numbers separated by commas, but found '{self.sweep}'",
                                   "sweep")) from None
        if self.ramp < 0:
            raise UsageError(Named(f"{{ramp}} must be 0 (abrupt only) or a positive number of seconds, but found "
                                   f"'{self.ramp:g}'", "ramp"))
        object.__setattr__(self, "centres", self.centres if self.centres == "auto" else int(self.centres))
        object.__setattr__(self, "sweep", ks or None)
        object.__setattr__(self, "scenarios", tuple(self.scenarios))
        object.__setattr__(self, "faults", tuple(self.faults) if self.faults else None)


@dataclass(frozen=True)
class FaultType:
    """One training case: a name and the size of each fault it injects (empty: healthy).

    ``ramp`` > 0: the faults ramp in over that many seconds from the start
    (an incipient fault, Figure 1.1) instead of stepping in.
    """

    name: str
    faults: tuple[tuple[str, float], ...]
    ramp: float = 0.0

    def size(self, fault: str) -> float:
        return dict(self.faults).get(fault, 0.0)


@dataclass(frozen=True)
class TrainingSet:
    """Residuals of every fault type: ``r[i]`` (T, q) of ``types[i]``; ``onset`` the first faulty sample."""

    types: tuple[FaultType, ...]
    residuals: tuple[np.ndarray, ...]
    onset: int
    outputs: tuple[str, ...]
    dt: float
    noise: np.ndarray | None = None  # (q,) largest |r| of healthy noisy runs of the base scenario (None: not run)


@dataclass(frozen=True, eq=False)
class ExtractedRules:
    """An extracted rule base and the super-event generator that feeds it (:func:`written`: its files
    and the :class:`~fddcli.diagnose.results.Extraction` summary)."""

    plant: str
    sources: tuple[str, ...]  # residual columns, e.g. 'r.y_u'
    nominal: np.ndarray  # (q,) scale of each residual column into [-1, 1]
    centres: np.ndarray  # (K, q) sub-events, in normalised units
    sequence: int
    sequences: np.ndarray  # (Z, N) 0-based sub-event indices, oldest first
    owner: np.ndarray  # (Z,) fault-type index owning each super event
    types: tuple[FaultType, ...]
    places: tuple[str, ...]
    levels: tuple[tuple[float, ...], ...]  # per place: the fault sizes seen, the labels' centres
    sizes: np.ndarray  # (types, P) degree of each place's fault in each type
    consequents: np.ndarray  # (R, P) 1-based label index per rule (one rule per fault type with super events)
    rule_types: tuple[int, ...]  # fault type of each rule
    cost: float
    costs: tuple[tuple[int, float], ...] = ()  # (k, J) of the cost curve when swept
    sub_cut: float = 0.05
    super_cut: float = 0.01
    threshold: float = 0.25
    detect: float = 0.05
    method: str = "kmeans"
    settings: dict = field(default_factory=dict)
    spacing: int = 1  # samples between consecutive sub-events of a super event
    labels: tuple[str, ...] = ()  # readable name of each type, e.g. 'a_leak1 10 % (5e-06 m2)'
    detects: tuple[float, ...] = ()  # detector threshold of each residual column (default: detect)
    #: per place, the plant faults it stands for when they are two or more: an ambiguity group of the
    #: plant's structure (:func:`grouped_places`), which the place names as one answer; () for none
    groups: tuple[tuple[str, ...], ...] = ()

    def stands_for(self, p: int) -> tuple[str, ...]:
        """The plant faults place ``p`` stands for: its group, else the fault it is named after."""
        return (self.groups[p] if self.groups else ()) or (self.places[p],)

    def place_thresholds(self) -> np.ndarray:
        """The alarm threshold of each place (P,): ``threshold`` times the smallest size the place
        was trained at (its smallest non-zero degree), so that a fault is isolated at the same
        fraction of its trained size whatever that size is (a 20 % clog as well as a 200 % bias)."""
        smallest = [min((v for v in lev if v > 0), default=1.0) for lev in self.levels]
        return self.threshold * np.asarray(smallest, dtype=np.float64)

    def label(self, i: int) -> str:
        """The readable name of type ``i`` (its ``name`` when none was given)."""
        return self.labels[i] if self.labels else self.types[i].name

    def without_rule(self) -> list[int]:
        """The faulty types that got no rule: every super event of their runs occurs more often
        in another type's runs (or they have none), so the rules never name their faults."""
        have = set(self.rule_types)
        return [i for i, ft in enumerate(self.types) if ft.faults and i not in have]


def type_label(plant, ft: FaultType) -> str:
    """A readable name of a fault type: each fault with its size in % of its reference and in its
    unit (``a_leak1 10 % (5e-06 m2) + pump1 30 %``); ``~ramp`` marks an incipient type."""
    if not ft.faults:
        return ft.name
    parts = []
    for f, v in ft.faults:
        fault = plant.faults[f]
        pct = fault.percent(v)
        unit = f" {fault.unit}" if getattr(fault, "unit", "") and fault.unit != "1" else ""
        parts.append(f"{f} {v:g}{unit}" if pct is None else
                     f"{f} {pct:.3g} %" + ("" if not unit and fault.nominal == 1 else f" ({v:g}{unit})"))
    return " + ".join(parts) + (f" ramped over {ft.ramp:g} s" if ft.ramp else "")


def degree(plant, fault: str, value: float) -> float:
    """A fault's size as a degree: percent of its nominal scale / 100 when it has one, else the value."""
    pct = plant.faults[fault].percent(value)
    return float(value if pct is None else pct / 100.0)


def place_degree(plant, faults: tuple[str, ...], ft: FaultType) -> float:
    """The degree of a place standing for ``faults`` in fault type ``ft``: the largest magnitude of
    their degrees (:func:`degree`), so that a place crosses its threshold for a fault of either sign
    (a bias trained at -1 cm and +1 cm gives the label of 1 cm in both rules)."""
    return max(abs(degree(plant, f, ft.size(f))) for f in faults)


#: what a place standing for several plant faults says about them (its ``description``)
NOT_ISOLABLE = "not isolable with these sensors"


def grouped_places(places: list[str], groups) -> tuple[list[str], list[tuple[str, ...]]]:
    """The places after merging each ambiguity group of two or more ``places`` into one place.

    ``groups`` are the plant's structural ambiguity groups (faults no residual tells apart,
    :func:`fddcli.api.structure.isolability`); a group's trained faults become one place named
    ``f1_or_f2``, at the first member's position, standing for them all: the diagnoser then
    answers "f1 or f2" where no rule could tell which. Returns the place names and, per place,
    the faults it stands for when they are two or more (else ``()``).
    """
    member = {}
    for g in groups:
        g = tuple(f for f in places if f in set(g))
        if len(g) > 1:
            member.update({f: g for f in g})
    names, stands = [], []
    for f in places:
        g = member.get(f)
        if g is None:
            names.append(f)
            stands.append(())
        elif f == g[0]:
            names.append("_or_".join(g))
            stands.append(g)
    return names, stands


def parse_scenarios(plant, items: list[str], faults: list[str] | None = None) -> list[FaultType]:
    """Fault types from ``--scenarios`` items (the healthy type first).

    An item is a plant scenario name (its faults at their declared values),
    a combination ``a=0.5+b=0.5``, or a generator ``single:0.2/0.5``,
    ``double:0.5``, ``triple:0.5`` (every combination of 1, 2 or 3 faults of
    ``faults`` — default all the plant's faults — at each listed size; a
    fault given as ``name=size`` in ``faults`` always takes that size, e.g. a
    stuck actuator, which is either stuck or not), or ``spread:N`` (each fault
    alone at ``N`` sizes spread over its bounds, :func:`spread_sizes`).  An item ending in
    ``~SECONDS`` ramps its faults in over that many seconds (incipient)
    instead of stepping them in.  Several items may share one argument,
    separated by commas.
    """
    names = list(plant.faults)
    pool, fixed_size = [], {}
    for entry in (list(faults) if faults else names):
        f, eq, v = entry.partition("=")
        f = f.strip()
        if f not in plant.faults:
            raise UsageError(Named(f"{{faults}} names unknown fault '{f}'{did_you_mean(f, names)}; "
                                   f"expected some of {', '.join(repr(n) for n in names)}", "faults"))
        if eq:
            fixed_size[f] = plant.faults[f].size(v, "--faults")
        pool.append(f)
    out: dict[tuple, FaultType] = {((), 0.0): FaultType("healthy", ())}
    order = {n: i for i, n in enumerate(names)}

    def add(combo: dict[str, float], name: str | None = None, ramp: float = 0.0) -> None:
        key = tuple(sorted(combo.items(), key=lambda kv: order[kv[0]]))
        if key and (key, ramp) not in out:
            base = name or "+".join(f"{f}={v:g}" for f, v in key)
            out[(key, ramp)] = FaultType(f"{base}~ramp" if ramp else base, key, ramp)

    for arg in items:
        for item in (s.strip() for s in arg.split(",")):
            if not item:
                continue
            item, tilde, secs = item.partition("~")
            ramp = 0.0
            if tilde:
                try:
                    ramp = float(secs)
                except ValueError:
                    ramp = -1.0
                if not ramp > 0:
                    raise UsageError(Named(f"expected a ramp time in seconds after '~' in {{scenarios}}, such as "
                                           f"'{item}~0.5', but found '{secs}'", "scenarios"))
            gen = item.split(":", 1)
            if len(gen) == 2 and gen[0] == "spread":
                if not (gen[1].strip().isdigit() and int(gen[1]) >= 1):
                    raise UsageError(Named(f"expected a number of sizes such as 'spread:3' in {{scenarios}}, but found "
                                           f"'{item}'", "scenarios"))
                for f in pool:
                    for v in ((fixed_size[f],) if f in fixed_size else spread_sizes(plant.faults[f], int(gen[1]))):
                        add({f: v}, ramp=ramp)
            elif len(gen) == 2 and gen[0] in ("single", "double", "triple"):
                n = ("single", "double", "triple").index(gen[0]) + 1
                sizes = gen[1].split("/")
                for v in sizes:
                    if not v.strip().rstrip("%").strip():
                        raise UsageError(Named(f"expected sizes such as '{gen[0]}:0.2/0.5' or '{gen[0]}:20%/50%' in "
                                               f"{{scenarios}}, but found '{item}'", "scenarios"))
                for size in sizes:  # each fault's own size: a number in its unit, or a % of its reference
                    for combo in itertools.combinations(pool, n):
                        add({f: fixed_size[f] if f in fixed_size else plant.faults[f].size(size, "--scenarios")
                             for f in combo}, ramp=ramp)
            elif "=" in item:
                combo = {}
                for part in item.split("+"):
                    f, _, v = part.partition("=")
                    f = f.strip()
                    if f not in plant.faults:
                        raise UsageError(Named(f"unknown fault '{f}' in {{scenarios}}{did_you_mean(f, names)}",
                                               "scenarios"))
                    combo[f] = plant.faults[f].size(v, "--scenarios")
                add(combo, ramp=ramp)
            elif item in plant.scenarios:
                sc = plant.scenarios[item]
                add({f: (ev.value if ev.value is not None else ev.percent * plant.faults[f].nominal / 100.0)
                     for f, ev in sc.faults.items()}, item, ramp)
            else:
                raise UsageError(Named(f"unknown scenario '{item}' in {{scenarios}}"
                                       f"{did_you_mean(item, plant.scenarios)}; "
                                       "expected a scenario of the plant, 'fault=size+...', "
                                       "'single:|double:|triple:SIZES' or 'spread:N', optionally ending in '~SECONDS'",
                                       "scenarios"))
    return list(out.values())


#: the fractions of a fault's span that ``spread:N`` trains at: ``N`` sizes in geometric progression
#: from SPREAD[0] to SPREAD[1] of the way from the bound nearest 0 to the farthest
SPREAD = (0.1, 0.8)


def spread_sizes(fault, n: int) -> tuple[float, ...]:
    """``n`` training sizes of ``fault`` spread over its declared bounds (the ``spread:N`` generator).

    From the bound nearest zero (0 when the bounds contain it) towards the farthest bound, at the
    fractions ``0.1 ... 0.8`` of that span in geometric progression (``n = 3``: 0.1, 0.283, 0.8), so
    the rule base sees the fault small (incipient) and large, a factor 8 apart, and isolates it at
    sizes other than one trained size; the far end stays short of the bound, where a fault may
    saturate the plant. Bounds on both sides of zero (a bias of either sign) spread over each side,
    the positive one first: ``n`` sizes towards each bound, so a fault of either sign is trained
    (its place's degree is the size's magnitude, :func:`place_degree`). Without bounds, the span is
    the fault's reference (its ``nominal``).
    """
    if fault.bounds is not None and fault.bounds[1] > fault.bounds[0]:
        lo, hi = fault.bounds
        if lo < 0.0 < hi:
            spans = [(0.0, hi), (0.0, lo)]
        else:
            near = 0.0 if lo <= 0.0 <= hi else (lo if abs(lo) < abs(hi) else hi)
            spans = [(near, hi if abs(hi - near) >= abs(lo - near) else lo)]
    elif fault.reference() is not None:
        spans = [(0.0, fault.reference()[0])]
    else:
        raise UsageError(Named(f"fault '{fault.name}' declares neither bounds nor a nominal value, so 'spread:{n}' in "
                               "{scenarios} has nothing to spread its sizes over; give its sizes, e.g. "
                               "'single:0.1/0.5'",
                               "scenarios"))
    fr = (np.geomspace(SPREAD[0], SPREAD[1], n) if n > 1 else np.asarray([np.sqrt(SPREAD[0] * SPREAD[1])]))
    return tuple(float(near + (far - near) * v) for near, far in spans for v in fr)


def with_ramps(types: list[FaultType], ramp: float) -> list[FaultType]:
    """``types`` and, for every faulty one, the same faults ramped in over ``ramp`` seconds (``name~ramp``)."""
    if ramp <= 0:
        return list(types)
    have = {(ft.faults, ft.ramp) for ft in types}
    return list(types) + [FaultType(f"{ft.name}~ramp", ft.faults, float(ramp)) for ft in types
                          if ft.faults and not ft.ramp and (ft.faults, float(ramp)) not in have]


def training_set(plant, types: list[FaultType], base: str = "nominal", start: float = 0.0,
                 progress=None, noise_seeds: tuple[int, ...] = ()) -> TrainingSet:
    """Residuals of each fault type: the fault model vs the healthy model with the same commanded inputs
    (Figure 6.9; under controllers, the commands of the faulty run, as ``fdd residuals`` reads them).

    Every type injects its faults at ``start`` into the ``base`` scenario's
    inputs, abruptly or ramped over the type's ``ramp``; residuals are normalised by the outputs' nominal
    values and clipped into [-1, 1], as ``fdd residuals`` writes them. With ``noise_seeds``, the
    base scenario is also run healthy with its declared noise under each seed and ``noise`` holds the
    largest |r| of those runs per residual column (:func:`detector_thresholds` keeps the detector
    above it).
    """
    from ..detect.residuals import normalise
    from ..simulate.run import simulate
    from ..spec.plant import FaultEvent, Scenario

    if base not in plant.scenarios:
        raise UsageError(f"unknown base scenario '{base}'{did_you_mean(base, plant.scenarios)}")
    sc = plant.scenarios[base]
    point = dict(inputs=sc.inputs, setpoints=sc.setpoints, duration=sc.duration, dt=sc.dt, parameters=sc.parameters,
                 nominal_inputs=sc.nominal_inputs, controllers=sc.controllers)  # the base scenario's loops too
    healthy = simulate(plant, Scenario(**point), noise=False)
    # under controllers a fault's residual is against the commands it provoked (an actuator loss the loop
    # makes up for leaves the outputs as the healthy run's); open loop the commands are the healthy run's
    closed = bool(plant.loops if sc.controllers is None else sc.controllers)
    open_run = Scenario(duration=sc.duration, dt=sc.dt, parameters=sc.parameters, nominal_inputs=sc.nominal_inputs,
                        controllers=[])
    res = []
    for i, ft in enumerate(types):
        if progress:
            progress(i, len(types), ft.name)
        if not ft.faults:
            res.append(np.zeros((healthy.t.size, len(plant.measured))))
            continue
        run = Scenario(**point,
                       faults={f: FaultEvent(value=v, start=start) if not ft.ramp else
                               FaultEvent(value=v, start=start, profile="incipient", end=start + ft.ramp)
                               for f, v in ft.faults})
        tr = simulate(plant, run, healthy.t, noise=False)
        # closed loop: the healthy model driven by the run's commanded inputs, as fdd residuals computes it
        ref = simulate(plant, open_run, healthy.t, inputs=tr.u, noise=False).y if closed else healthy.y
        res.append(normalise(tr.y - ref, plant).T.copy())
    floor = None
    if noise_seeds:  # the healthy residual as fdd residuals computes it of a noisy healthy run
        floor = np.zeros(len(plant.measured))
        for s in noise_seeds:
            tr = simulate(plant, Scenario(**point, noise=sc.noise), healthy.t, seed=int(s), noise=True)
            ref = simulate(plant, open_run, healthy.t, inputs=tr.u, noise=False).y if closed else healthy.y
            floor = np.maximum(floor, np.abs(normalise(tr.y - ref, plant)).max(axis=1))
    onset = int(np.searchsorted(healthy.t, start - 1e-12))
    dt = float(healthy.t[1] - healthy.t[0]) if healthy.t.size > 1 else 1.0
    return TrainingSet(tuple(types), tuple(res), onset, tuple(plant.measured), dt, floor)


def windows(labels: np.ndarray, n: int, first: int, stride: int = 1, spacing: int = 1) -> np.ndarray:
    """The windows of ``n`` labels ``spacing`` samples apart ending at or after sample ``first``,
    every ``stride``-th: (W, n), oldest first."""
    T = labels.shape[0]
    ends = np.arange(max(first, (n - 1) * spacing), T, stride)
    if ends.size == 0:
        return np.zeros((0, n), np.int64)
    return labels[ends[:, None] - spacing * np.arange(n - 1, -1, -1)[None, :]]


def super_events(labels: list[np.ndarray], n: int, onset: int, stride: int = 1,
                 spacing: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Distinct sub-event windows of the training runs and the fault type owning each.

    A window seen in several types belongs to the one where it occurs most
    often (ties: the earlier type, the healthy type first).  The healthy run
    contributes all its windows, a faulty run those ending after the onset;
    with ``stride`` only every ``stride``-th window is taken (fewer super events); ``spacing``
    is the number of samples between two sub-events of a window (the sub-event period).

    Returns
    -------
    sequences (Z, n) int64, owner (Z,) int64 — ordered by owner, then first occurrence
    """
    seen: dict[bytes, tuple] = {}  # window -> (its count in each type's runs, its first index in each, the window)
    big = np.iinfo(np.int64).max
    for i, lab in enumerate(labels):
        w = windows(lab, n, 0 if i == 0 else onset, stride, spacing)
        uniq, idx, cnt = np.unique(w, axis=0, return_index=True, return_counts=True)
        for row, k, c in zip(uniq, idx, cnt):
            if row.tobytes() not in seen:
                seen[row.tobytes()] = (np.zeros(len(labels), np.int64), np.full(len(labels), big), row)
            counts, first, _ = seen[row.tobytes()]
            counts[i] += c
            first[i] = min(first[i], int(k))
    owner = {key: int(np.argmax(c)) for key, (c, _, _) in seen.items()}
    keys = sorted(seen, key=lambda k: (owner[k], seen[k][1][owner[k]]))
    if not keys:
        return np.zeros((0, n), np.int64), np.zeros(0, np.int64)
    return np.stack([seen[k][2] for k in keys]).astype(np.int64), np.asarray([owner[k] for k in keys], np.int64)


def consequents(types: list[FaultType], places: list[tuple[str, ...]], plant) -> tuple[tuple[tuple[float, ...], ...],
                                                                                   np.ndarray]:
    """The labels of each place (degrees seen, 0 included) and each type's 1-based label per place;
    ``places`` are the plant faults each place stands for (:func:`place_degree`)."""
    levels = []
    table = np.zeros((len(types), len(places)), np.int64)
    for p, faults in enumerate(places):
        sizes = sorted({0.0} | {place_degree(plant, faults, ft) for ft in types})
        levels.append(tuple(sizes))
        for i, ft in enumerate(types):
            table[i, p] = sizes.index(place_degree(plant, faults, ft)) + 1
    return tuple(levels), table


def steady_state_centres(centres: np.ndarray, finals: list[np.ndarray], own: tuple[int, ...] = ()) -> np.ndarray:
    """The k-means centres (K, q), with the healthy residual (0) and a faulty type's final residual
    added where the clustering would not tell that fault's steady state from health, and the final
    residual of each type in ``own`` added as its own centre.

    k-means places its centres where the residuals are large: a small fault (a 5 mm level-sensor
    bias beside leaks that empty a tank) shares the centre of the zero residual, its super events
    are the healthy run's and no rule names it. A final residual nearer to the centre of 0 than to
    any other is such a fault: its own centre (and one at 0, to keep it apart) make it a sub-event.
    ``own`` are the types of a fault trained at both signs: their steady states lie on either side
    of zero, and k-means merges a sign's with another fault's nearby (a -4 cm bias of the tank-2
    level with the clog of the pipe into tank 2, which lowers that level too) into one centre
    between them, which the runs of both then match.
    """
    from .cluster import squared_distances

    out = np.asarray(centres, dtype=np.float64)
    zero = np.zeros((1, out.shape[1]))
    for v in finals:
        if not np.any(v):
            continue  # the fault leaves no residual under these inputs: nothing to tell apart
        near = int(np.argmin(squared_distances(v[None, :], out)[0]))
        if near != int(np.argmin(squared_distances(zero, out)[0])):
            continue
        if not np.any(np.all(out == 0.0, axis=1)):
            out = np.vstack([out, zero])
        out = np.vstack([out, v[None, :]])
    for i in own:
        v = finals[i]
        if np.any(v) and squared_distances(v[None, :], out)[0].min() > 0:
            out = np.vstack([out, v[None, :]])
    return out


def both_signs(types: list[FaultType]) -> tuple[int, ...]:
    """The indices among the faulty ``types[1:]`` of the types injecting a fault that the training
    has at both signs (:func:`steady_state_centres`)."""
    neg = {f for ft in types for f, v in ft.faults if v < 0}
    pos = {f for ft in types for f, v in ft.faults if v > 0}
    return tuple(i for i, ft in enumerate(types[1:]) if any(f in neg & pos for f, _ in ft.faults))


#: the detector threshold is at least this many times the largest healthy noisy residual of training
NOISE_MARGIN = 2.0


def detector_thresholds(finals: list[np.ndarray], detect: float, noise: np.ndarray | None = None) -> tuple[float, ...]:
    """The detector threshold of each residual column (section 6.2.1, "to prevent false alarms
    suitable threshold values are used"): ``detect``, lowered to half the smallest final residual a
    trained fault leaves on that column (ignoring what is below 1e-3 of the column's largest), so
    that the smallest trained fault still opens the detector, but never below ``NOISE_MARGIN``
    times ``noise``, the largest healthy residual of the training's noisy healthy runs (same scale)."""
    f = np.abs(np.asarray(finals, dtype=np.float64)).reshape(len(finals), -1)
    out = []
    for c, col in enumerate(f.T):
        seen = col[col >= 1e-3 * col.max()] if col.size and col.max() > 0 else col[:0]
        thr = float(min(detect, 0.5 * seen.min())) if seen.size else float(detect)
        out.append(max(thr, NOISE_MARGIN * float(noise[c])) if noise is not None else thr)
    return tuple(out)


#: ``--centres auto`` sweeps its cost curve over every n-th training sample, n the smallest that leaves
#: at most this many: the knee of J(k) is a property of where the samples lie, which an even subsample
#: keeps, and the sweep's cost grows with samples x centres x iterations (the final k-means uses all)
SWEEP_SAMPLES = 2000


def extract_kmeans(plant, data: TrainingSet, options: ExtractOptions = ExtractOptions(), groups=()) -> ExtractedRules:
    """Extract a rule base by k-means (5.2.4.3.2, 6.3.2.1) from the training set ``data`` of ``plant``.

    ``options`` gives ``centres`` (a count, or 'auto': sweep ``sweep`` and take the knee of the
    cost curve of an even subsample of at most :data:`SWEEP_SAMPLES` samples,
    ``settings['sweep_every']`` saying which when it thins), the super-event length ``sequence``
    (the thesis uses 20), ``restarts`` and ``seed`` (the lowest ``J`` of eq 5-14 is kept), every
    ``stride``-th training window as a super event, ``spacing`` samples between its sub-events (a
    super event spans ``(sequence - 1) * spacing + 1`` samples), ``sub_cut``, ``cut``, the written
    ``threshold`` and ``detect``. The places are the faults some type injects; the trained faults of
    each of the plant's structural ambiguity ``groups`` become one place (:func:`grouped_places`).
    """
    o = options
    centres, sequence, restarts, seed, spacing = o.centres, o.sequence, o.restarts, o.seed, o.spacing
    from .cluster import cost_curve, elbow, kmeans, squared_distances

    T = data.residuals[0].shape[0]
    if (sequence - 1) * spacing + 1 > T:
        raise UsageError(Named(f"{{sequence}} {sequence}" + (f" with {{spacing}} {spacing}" if spacing > 1 else "")
                               + f" spans {(sequence - 1) * spacing + 1} samples, more than the training runs ({T} "
                               "samples)", "sequence", "spacing"))
    nominal = np.max([np.abs(r).max(axis=0) for r in data.residuals], axis=0)
    nominal = np.where(nominal > 0, nominal, 1.0)
    # samples: the healthy run once, the faulty runs from the onset
    x = np.concatenate([data.residuals[0][:1]] + [r[data.onset:] for r in data.residuals[1:]]) / nominal
    curve: tuple[tuple[int, float], ...] = ()
    thin = 1
    if centres == "auto":  # the cost curve of an even subsample of at most SWEEP_SAMPLES samples
        thin = -(-x.shape[0] // SWEEP_SAMPLES)
        ks = [k for k in (o.sweep or [2, 4, 8, 16, 32, 64, 101, 128]) if k <= x[::thin].shape[0]]
        js = cost_curve(x[::thin], ks, restarts, seed)
        curve = tuple((int(k), float(j)) for k, j in zip(ks, js))
        k = elbow(ks, js)
    else:
        k = int(centres)
    if k > x.shape[0]:
        raise UsageError(Named(f"{{centres}} {k} is more than the {x.shape[0]} training samples", "centres"))
    km = kmeans(x, k, restarts, seed)
    # an explicit --centres is taken at its word; 'auto' also gives every fault it would hide a centre
    centre_set = (steady_state_centres(km.centres, [r[-1] / nominal for r in data.residuals[1:]],
                                       both_signs(list(data.types)))
                  if centres == "auto" else km.centres)
    labels = [np.argmin(squared_distances(r / nominal, centre_set), axis=1) for r in data.residuals]
    seqs, owner = super_events(labels, sequence, data.onset, o.stride, spacing)
    types = list(data.types)
    places, grouped = grouped_places([f for f in plant.faults if any(ft.size(f) for ft in types)], groups)
    stands = [g or (p,) for p, g in zip(places, grouped)]
    levels, table = consequents(types, stands, plant)
    rule_types = tuple(sorted(set(owner.tolist())))
    return ExtractedRules(
        plant=plant.name, sources=tuple(f"r.{m}" for m in data.outputs), nominal=nominal,
        centres=centre_set, sequence=sequence, sequences=seqs, owner=owner, types=tuple(types),
        places=tuple(places), levels=levels,
        sizes=np.asarray([[place_degree(plant, f, ft) for f in stands] for ft in types]).reshape(len(types), -1),
        consequents=table[list(rule_types)], rule_types=rule_types,
        cost=km.cost, costs=curve, sub_cut=o.sub_cut, super_cut=o.cut, threshold=o.threshold, detect=o.detect,
        settings={"centres": k, **({"sweep_every": thin} if thin > 1 else {}), "sequence": sequence, **({"spacing": spacing} if spacing > 1 else {}),
                  "stride": o.stride, "restarts": restarts, "seed": seed, "samples": int(x.shape[0]),
                  "types": len(types)}, spacing=int(spacing),
        labels=tuple(type_label(plant, ft) for ft in types),
        detects=detector_thresholds([r[-1] / nominal for r in data.residuals[1:]], o.detect,
                                    None if data.noise is None else data.noise / nominal),
        groups=tuple(grouped) if any(grouped) else ())


# --- writers -----------------------------------------------------------------------------------------

def _num(v: float) -> str:
    """8 significant digits, never an exponent (which YAML would read as a string)."""
    return fixed(v, 8)


def _terms(levels: tuple[float, ...]) -> tuple[list[tuple[str, list[float]]], tuple[float, float]]:
    """Triangles centred on each size, reaching the neighbouring sizes (symmetric at the ends)."""
    out = []
    for i, c in enumerate(levels):
        left = levels[i - 1] if i > 0 else None
        right = levels[i + 1] if i + 1 < len(levels) else None
        w_left = c - left if left is not None else (right - c if right is not None else 0.5)
        w_right = right - c if right is not None else w_left
        out.append((f"f{int(round(c * 100))}", [c - w_left, c, c + w_right]))  # f50: 50 % of the reference
    lo = min(t[1][0] for t in out)
    hi = max(t[1][2] for t in out)
    return out, (lo, hi)


def rule_lines(ex: ExtractedRules) -> list[str]:
    """The rules in Appendix A notation: ``n[bits,c1 c2 ...(1):connection``, one per fault type."""
    lines = []
    for n, (ti, cons) in enumerate(zip(ex.rule_types, ex.consequents), start=1):
        bits = (ex.owner == ti).astype(np.int8)
        conn = 2 if bits.sum() > 1 else 1
        lines.append(f"{n}[{''.join(map(str, bits.tolist()))},{' '.join(map(str, cons.tolist()))}(1):{conn}")
    return lines


def rules_text(ex: ExtractedRules) -> str:
    """The ``kind: fuzzy`` rule spec (system ``fdes``) of an extraction, deterministic bytes."""
    out = header("fuzzy", name=f"{ex.plant}_rules") + [
        "description: >-",
        f"  Rules extracted by fdd extract {ex.method} from the fault model of '{ex.plant}' (thesis 5.2.4.3,",
        "  6.3.2): one rule per fault type seen in training, IF its super events THEN the fault sizes it",
        "  injected. Inputs are super-event memberships (see the diagnoser spec that feeds them).",
        "source: " + quoted(", ".join(f"{k} {v}" for k, v in ex.settings.items())),
        "systems:", "  fdes:", "    notation: appendix_a", "    inputs:"]
    for z in range(ex.sequences.shape[0]):
        out.append(f"      - {{name: s{z + 1}, range: [0, 1], terms: [{{name: on, mf: trimf, params: [0, 1, 1]}}]}}")
    out.append("    outputs:")
    for place, lev in zip(ex.places, ex.levels):
        terms, (lo, hi) = _terms(lev)
        out.append(f"      - name: {place}")
        out.append(f"        range: [{_num(lo)}, {_num(hi)}]")
        out.append("        terms:")
        for name, p in terms:
            out.append(f"          - {{name: {name}, mf: trimf, params: [{', '.join(_num(v) for v in p)}]}}")
    out.append("    rules:")
    for ti, line in zip(ex.rule_types, rule_lines(ex)):
        out.append(f"      # {ex.label(ti)}")
        out.append(f"      - \"{line}\"")
    return document(out)


def diagnoser_text(ex: ExtractedRules, rules_file: str) -> str:
    """The ``kind: diagnoser`` spec running the extracted rules on ``fdd residuals`` output."""
    out = header("diagnoser", name=f"{ex.plant}_diagnoser") + [
        "description: >-",
        f"  FDES diagnoser of '{ex.plant}' (thesis 6.3.2.2): residuals -> sub-event memberships (distances to",
        "  the k-means centres) -> super events (the last N sub-events) -> the extracted rules -> fault",
        f"  degrees. Written by fdd extract {ex.method}.",
        "source: " + quoted(", ".join(f"{k} {v}" for k, v in ex.settings.items())),
        "sources:"]
    for name, nom in zip(ex.sources, ex.nominal):
        out.append(f"  - {{name: {name.replace('.', '_')}, column: {name}, nominal: {_num(nom)}}}")
    out += ["detector:", "  combine: any", "  latch: true", "  residuals:"]
    for name, thr in zip(ex.sources, ex.detects or (ex.detect,) * len(ex.sources)):
        out.append(f"    {name.replace('.', '_')}: {{threshold: {_num(thr)}, persistence: 2}}")
    out.append("places:")
    # each place stands for the plant fault it is named after, which lets a report grade the
    # diagnosis against a simulation; its threshold is a fraction of its smallest trained size
    # a place of an ambiguity group stands for each of its faults and says why it names them together
    for k, (p, thr) in enumerate(zip(ex.places, ex.place_thresholds())):
        group = len(ex.stands_for(k)) > 1
        out.append(f"  - {{name: {p}, initial: 0, threshold: {_num(thr)}, faults: [{', '.join(ex.stands_for(k))}]"
                   + (f", description: {quoted(NOT_ISOLABLE)}}}" if group else "}"))
    out += ["super_events:", f"  sequence: {ex.sequence}", *([f"  spacing: {ex.spacing}"] if ex.spacing > 1 else []),
            f"  sub_cut: {_num(ex.sub_cut)}",
            f"  cut: {_num(ex.super_cut)}", "  centres:"]
    for c in ex.centres:
        out.append("    - [" + ", ".join(_num(v) for v in c) + "]")
    out.append("  events:")
    for z, seq in enumerate(ex.sequences):
        out.append(f"    s{z + 1}: [" + ", ".join(str(int(v) + 1) for v in seq) + "]")
    out += ["fdes:", "  rules:", f"    - {{file: {rules_file}, system: fdes}}"]
    return document(out)


def training_isolation(ex: ExtractedRules, data: TrainingSet, diagnoser_file: str) -> list:
    """Run the written diagnoser over every faulty training run (the residuals it was extracted from): a
    :class:`~fddcli.diagnose.results.TrainingIsolation` each.

    Rules that isolate none of their own training faults are no diagnoser
    (e.g. a fault that leaves the residuals at zero under the base scenario's
    inputs gives one all-zero super event); ``fdd extract`` warns about it.
    """
    from ..data import Table
    from ..spec.document import load_spec
    from .build import build
    from .results import TrainingIsolation
    from .stream import run

    diag = build(load_spec(diagnoser_file, ("diagnoser",)))
    out = []
    for i, ft in enumerate(data.types):
        injected = tuple(p for k, p in enumerate(ex.places) if ex.sizes[i, k] > 0)
        if not injected:
            continue
        r = data.residuals[i]
        t = np.arange(r.shape[0]) * data.dt
        res = run(diag, Table(("time", *ex.sources), np.column_stack([t, r]), f"<training run '{ft.name}'>"))
        isolated = [f.name for f in res.faults]
        out.append(TrainingIsolation(type=ft.name, injected=list(injected), isolated=isolated,
                                     hit=bool(set(injected) & set(isolated))))
    return out


def write_extraction(ex: ExtractedRules, output: str, diagnoser: str | None = None) -> str:
    """Write an extraction's rule spec to ``output`` and its diagnoser spec beside it (or to
    ``diagnoser``; default ``RULES_diagnoser.yaml``), each atomically; the diagnoser's path."""
    import os

    from ..data import atomic_output

    with atomic_output(output) as fh:
        fh.write(rules_text(ex))
    diag = diagnoser or os.path.splitext(output)[0] + "_diagnoser.yaml"
    rel = os.path.relpath(output, os.path.dirname(os.path.abspath(diag)) or ".")
    with atomic_output(diag) as fh:
        fh.write(diagnoser_text(ex, rel))
    return diag


def _isolation(ex: ExtractedRules, data: TrainingSet, output: str, diag: str, strict: bool):
    """Run the written diagnoser on its training runs: the typed isolations and the warning for every
    training fault it does not isolate (with ``strict``: NumericalError, the written files removed)."""
    import os

    from ..errors import NumericalError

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
    return found, msg


def written(ex: ExtractedRules, data: TrainingSet, output: str, diagnoser: str | None, fitness: float, strict: bool,
            ambiguous=(), **extra) -> "Extraction":  # noqa: F821 (fddcli.diagnose.results.Extraction)
    """Write the rule base ``ex`` extracted from ``data`` (:func:`write_extraction`), run the written
    diagnoser on its training runs and return the extraction's summary: its counts, cost curve,
    ``fitness`` (eq 5-13), files, training isolation and the ``extra`` keys of the GA."""
    from .results import CostPoint, Extraction

    diag = write_extraction(ex, output, diagnoser)
    isolation, msg = _isolation(ex, data, output, diag, strict)
    return Extraction(
        method=ex.method, plant=ex.plant, types=len(ex.types), samples=ex.settings["samples"],
        centres=int(ex.centres.shape[0]), sequence=ex.sequence, super_events=int(ex.sequences.shape[0]),
        rules=len(ex.rule_types), without_rule=[ex.label(i) for i in ex.without_rule()], places=list(ex.places),
        cost=ex.cost, cost_curve=[CostPoint(centres=k, cost=j) for k, j in ex.costs], fitness=fitness,
        rules_file=output, diagnoser_file=diag, training_isolation=isolation, **extra,
        **({"groups": [list(g) for g in ex.groups if g]} if ex.groups else {}),
        rule_base=ex, isolation_warning=msg, ambiguous=tuple(ambiguous))


__all__ = ["DEFAULT_SCENARIOS", "NOT_ISOLABLE", "ExtractOptions", "ExtractedRules", "FaultType",
           "TrainingSet", "consequents", "degree", "diagnoser_text", "extract_kmeans", "grouped_places", "parse_scenarios", "place_degree", "training_isolation", "rule_lines", "rules_text", "super_events", "training_set", "windows", "write_extraction",
           "written"]
