"""Diagnosers: load, diagnose (``fdd diagnose``) and the summary of a rule extraction (``fdd extract``)."""
from __future__ import annotations

from typing import Callable, Sequence

# re-exported: the gate of a replay job (``fdd diagnose --fail-on/--max-degree``), a stdlib-only leaf
from ..diagnose.gate import Gate, failing, parse_gate  # noqa: F401
from ..errors import UsageError
from ..resources import spec_path
from .common import as_table, is_loaded, memo
from .results import CostPoint, Diagnosis, Extraction, IsolatedFault, PlaceSummary


def load_diagnoser(path, binds: Sequence[str] | None = None):
    """A built FDES/FDEDS diagnoser from a diagnoser spec or a rule spec (YAML, .fis, .fll) with 'fdes'/'fdeds' systems.

    ``binds`` are ``INPUT=COLUMN[:SCALE]`` overrides of the source bindings
    (``fdd diagnose --bind``).
    """
    from ..diagnose.build import build
    from ..spec.document import load_spec

    if is_loaded(path):
        return path
    path = spec_path(path)
    bound = tuple(binds) if binds else None
    return memo("diagnoser", path, bound, lambda: build(load_spec(path, ("diagnoser", "fuzzy")),
                                                         list(bound) if bound else None))


def diagnose_options(kind: str, form: str | None) -> None:
    """Check a diagnoser kind ('fdes', 'fdeds') and FDES form (None, 'rules', 'transitions'); UsageError if not."""
    if kind not in ("fdes", "fdeds"):
        raise UsageError(f"--kind must be 'fdes' or 'fdeds', but found '{kind}'")
    if form not in (None, "rules", "transitions"):
        raise UsageError(f"--form must be 'rules' or 'transitions', but found '{form}'")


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
        faults=[IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                              rank=f.rank) for f in res.faults],
        places=[PlaceSummary(name=n, threshold=None if np.isnan(res.thresholds[i]) else float(res.thresholds[i]),
                             final=float(res.places[-1, i]), peak=float(res.places[:, i].max()))
                for i, n in enumerate(res.place_names)],
        run=res)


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
        faults=[IsolatedFault(name=f.name, degree=f.degree, percent=f.percent, peak=f.peak, first_time=f.first_time,
                              rank=f.rank) for f in res.faults],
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
        diagnoser_file=diagnoser_file, **extra)
