"""Residual-based detector (section 6.2.1): thresholds with persistence and hysteresis.

"If there is a difference between the observer and system outputs ...
detector tells the diagnoser unit to start working. To prevent false alarms
suitable threshold values are used."  Per residual ``r``: the alarm is raised
once ``|r|`` has exceeded its threshold ``tau`` on ``persistence``
consecutive samples, and released once ``|r|`` has stayed below
``tau - hysteresis`` on ``persistence`` consecutive samples.  The detection is
the OR (or AND) of the residual alarms; with ``latch`` the diagnoser, once
started, keeps running.
"""
from __future__ import annotations

import numpy as np

_CACHE: dict = {}


def _build():
    import numba

    @numba.njit(cache=True, nogil=True)
    def alarms(r, tau, release, persistence, state_on, state_run):
        """Per-residual alarm state, r (B, T, S) -> (B, T, S) bool; (B, S) state in and out."""
        B, T, S = r.shape
        out = np.zeros((B, T, S), np.bool_)
        for b in range(B):
            for s in range(S):
                on = state_on[b, s]
                run = state_run[b, s]
                for t in range(T):
                    a = abs(r[b, t, s])
                    if not on:
                        run = run + 1 if a > tau[s] else 0
                        if run >= persistence[s]:
                            on = True
                            run = 0
                    else:
                        run = run + 1 if a < release[s] else 0
                        if run >= persistence[s]:
                            on = False
                            run = 0
                    out[b, t, s] = on
                state_on[b, s] = on
                state_run[b, s] = run
        return out

    _CACHE["alarms"] = alarms


def residual_alarms(residuals, threshold, persistence, hysteresis, state=None) -> np.ndarray:
    """Alarm state of each residual (section 6.2.1).

    Parameters
    ----------
    residuals : (T, S) or (B, T, S) float64
        Normalised residuals.
    threshold : (S,) float64
        Raise level ``tau`` per residual (on ``|r|``).
    persistence : (S,) int
        Consecutive samples needed to raise or release (>= 1).
    hysteresis : (S,) float64
        The alarm is released below ``tau - hysteresis``.
    state : tuple of two (B, S) arrays (bool, int64), optional
        Alarm state and run length before the first sample, updated in place to the state
        after the last one (for chunk-by-chunk use: the chunks then give the single-pass result).

    Returns
    -------
    bool array of the shape of ``residuals``
    """
    if not _CACHE:
        _build()
    r = np.asarray(residuals, np.float64)
    single = r.ndim == 2
    tau = np.asarray(threshold, np.float64)
    rb = np.ascontiguousarray(r[None] if single else r)
    if state is None:
        state = (np.zeros((rb.shape[0], rb.shape[2]), np.bool_), np.zeros((rb.shape[0], rb.shape[2]), np.int64))
    out = _CACHE["alarms"](rb, tau, tau - np.asarray(hysteresis, np.float64), np.asarray(persistence, np.int64),
                           state[0], state[1])
    return out[0] if single else out


def gate(alarms: np.ndarray, combine: str = "any", latch: bool = True) -> np.ndarray:
    """Diagnoser gate from residual alarms (..., T, S) -> (..., T) bool.

    ``combine`` "any" or "all"; with ``latch`` the gate stays open after the
    first detection.
    """
    det = alarms.any(axis=-1) if combine == "any" else alarms.all(axis=-1)
    return np.logical_or.accumulate(det, axis=-1) if latch else det


__all__ = ["gate", "residual_alarms"]
