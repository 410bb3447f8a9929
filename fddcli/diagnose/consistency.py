"""Fault isolation by consistency with structured residuals and their fault signature matrix.

A structured residual r_k is sensitive to the faults of row k of the fault
signature matrix S (Gertler's structured residuals, the "structured
residuals" of the thesis' section 2.2.1). Once the residuals are
thresholded into alarms, a single fault f is *consistent* with the alarm
pattern when it explains every alarmed residual: S[k, f] holds for every
alarmed k (de Kleer and Williams' consistency rule without exoneration: a
residual sensitive to f that stays quiet does not clear f, since a fault may
be too small to cross every threshold). ``exact`` asks for more: the alarmed
residuals are exactly the column of f. No alarm gives no fault.

Alarms are the residual detector's (:func:`fddcli.diagnose.detector.residual_alarms`:
threshold on |r|, persistence), and the pattern at a sample is the set of
residuals that have alarmed so far (latched), so a fault's pattern builds up
as its effects reach the residuals.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DataError

#: consistency rules: "consistent" (the fault explains every alarmed residual), "exact" (the alarms are its column)
RULES = ("consistent", "exact")


@dataclass(frozen=True)
class Signatures:
    """Residual columns, faults, the fault signature matrix ``fsm`` (residuals, faults) and alarm thresholds."""

    residuals: tuple[str, ...]
    faults: tuple[str, ...]
    fsm: np.ndarray
    thresholds: np.ndarray


def signatures_from(doc, file: str) -> Signatures:
    """The signatures in an ``fdd residuals --method structural`` sidecar or ``--json`` document (exit 4 if not).

    The thresholds are of the normalised residuals; for ``--raw`` residuals (``normalised: false``) they are
    multiplied by each residual's scale.
    """
    try:
        faults = tuple(str(f) for f in doc["faults"])
        entries = list(doc["residuals"])
        names = tuple(str(e["name"]) for e in entries)
        thresholds = np.array([float(e["threshold"]) for e in entries], dtype=np.float64)
        if doc.get("normalised") is False:  # --raw residuals: the thresholds in the residuals' own units
            thresholds = thresholds * np.array([float(e["scale"]) for e in entries], dtype=np.float64)
        fsm = np.array(doc["fsm"], dtype=bool).reshape(len(names), len(faults))
    except (KeyError, TypeError, ValueError):
        raise DataError("expected the fault signatures of structural residuals ('faults', 'residuals' with "
                        "'name' and 'threshold', 'fsm'), as 'fdd residuals --method structural' writes them in "
                        "its sidecar and --json", file) from None
    return Signatures(names, faults, fsm, thresholds)


def load_signatures(path: str) -> Signatures:
    """Read signatures from a JSON file: a residual file's sidecar or the ``--json`` of ``fdd residuals``."""
    import json

    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except OSError as exc:
        raise DataError(f"cannot read the signatures: {exc.strerror}", path) from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DataError(f"the signatures are not valid JSON: {exc}", path) from None
    return signatures_from(doc, path)


def consistent(alarmed: np.ndarray, fsm: np.ndarray, rule: str = "consistent") -> np.ndarray:
    """The faults consistent with alarm patterns.

    Parameters
    ----------
    alarmed : bool (..., residuals)
    fsm : bool (residuals, faults)
    rule : "consistent" (every alarmed residual is sensitive to the fault) or "exact" (the alarmed residuals
        are the fault's column)

    Returns
    -------
    bool (..., faults); all false where nothing is alarmed.
    """
    a = np.asarray(alarmed, dtype=bool)[..., :, None]
    S = np.asarray(fsm, dtype=bool)
    explains = np.all(~a | S, axis=-2)
    if rule == "exact":
        explains &= np.all(a | ~S, axis=-2)
    return explains & a.any(axis=-2)


class ConsistencyStream:
    """Alarms, latched patterns and consistent faults over residual rows pushed in chunks.

    The detector's alarm state and the latch carry from chunk to chunk, so any
    cut of the rows gives the one-pass result.
    """

    def __init__(self, sig: Signatures, thresholds: np.ndarray, persistence: int = 1, rule: str = "consistent"):
        k = len(sig.residuals)
        self.sig, self.rule = sig, rule
        self.tau = np.asarray(thresholds, dtype=np.float64)
        self.persistence = np.full(k, persistence, dtype=np.int64)
        self._state = (np.zeros((1, k), np.bool_), np.zeros((1, k), np.int64))
        self.latched = np.zeros(k, dtype=bool)
        self.first = [None] * k
        self.samples = 0

    def push(self, t: np.ndarray, r: np.ndarray):
        """Rows ``r`` (T, residuals) at times ``t`` (T,): (alarms (T, residuals), consistent faults (T, faults))."""
        from .detector import residual_alarms

        k = r.shape[1]
        alarms = residual_alarms(np.nan_to_num(r, nan=0.0), self.tau, self.persistence, np.zeros(k),
                                 self._state) if r.shape[0] else np.zeros((0, k), bool)
        pattern = np.logical_or.accumulate(np.vstack([self.latched[None, :], alarms]), axis=0)[1:]
        for j in np.flatnonzero(alarms.any(axis=0) & ~self.latched):
            self.first[j] = float(t[int(np.argmax(alarms[:, j]))])
        if pattern.shape[0]:
            self.latched = pattern[-1].copy()
        self.samples += r.shape[0]
        return alarms, consistent(pattern, self.sig.fsm, self.rule)
