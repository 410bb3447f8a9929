"""Numba loop over time of the rule-form recurrent diagnoser (see :mod:`fddcli.diagnose.engine`).

The transition form runs on the one FDES kernel, :func:`fddcli.des.evolve.evolve`.

Module-level functions so numba's disk cache hits: a kernel defined inside a
function and closing over another dispatcher is recompiled in every process.
"""
from __future__ import annotations

import numba
import numpy as np

from ..compile.kernels import infer_one


@numba.njit(cache=True, nogil=True)
def run_rules(data, gate, dt, q0, dynamic, gain, input_signal, output_place, base):
    """Rule-form diagnoser over a batch: data (B, T, D), gate (B, T), dt (B, T) -> (B, T, P).

    ``base`` is the rule base as ``(RuleBaseIR.workspace(), RuleBaseIR.arrays())``.
    """
    ws, rb = base
    B, T, D = data.shape
    P = q0.shape[0]
    N = input_signal.shape[0]
    O = output_place.shape[0]
    hist = np.empty((B, T, P))
    x = np.empty(N)
    y = np.empty(O)
    q = np.empty(P)
    for b in range(B):
        for p in range(P):
            q[p] = q0[p]
        for t in range(T):
            if gate[b, t]:
                for i in range(N):
                    g = input_signal[i]
                    x[i] = data[b, t, g] if g < D else q[g - D]
                infer_one(x, y, ws, rb)
                for o in range(O):
                    p = output_place[o]
                    v = q[p] + gain[p] * y[o] * dt[b, t] if dynamic else y[o]
                    q[p] = 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)
            for p in range(P):
                hist[b, t, p] = q[p]
    return hist
