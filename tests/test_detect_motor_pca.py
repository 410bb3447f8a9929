"""The thesis' PCA experiments on the induction motor (section 3.4): what fdd gets.

Training data: the fault-free 5 s run of specs/induction_motor.yaml (3000
samples, start-up from standstill included, as the thesis' 3000-row matrices).
The variance tables reproduce Tables 3.1 and 3.2 closely. The detection
conclusions do not: see docs/pca.md for the per-scenario numbers.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fddcli.detect.pca import fit_monitor
from fddcli.detect.stream import MonitorStream
from fddcli.plants import load_plant
from fddcli.simulate.run import simulate

SPEC = Path(__file__).resolve().parents[1] / "specs" / "induction_motor.yaml"
IO = ["va", "vb", "vc", "ia", "ib", "ic", "speed"]
OUT = ["ia", "ib", "ic", "speed"]


@pytest.fixture(scope="module")
def runs():
    plant = load_plant(SPEC)
    out = {}
    for name in ("nominal", "bearing_abrupt", "voltage_drop"):
        traj = simulate(plant, name, noise=False)
        out[name] = (traj.t, {m: traj.y[i] for i, m in enumerate(traj.outputs)})
    return out


def data(runs, name, cols):
    return np.column_stack([runs[name][1][c] for c in cols])


def monitor(runs, cols, lags, t_from=0.0):
    t = runs["nominal"][0]
    return fit_monitor(data(runs, "nominal", cols)[t >= t_from], cols, lags, None, 0.8, 0.99,
                       "jackson-mudholkar", "nominal")


def test_table_3_1_static_and_dynamic_variances(runs):
    static, dynamic = monitor(runs, IO, 1), monitor(runs, IO, 6)
    assert runs["nominal"][0].size == 3001 and dynamic.width == 42
    # thesis Table 3.1 a: 2.5028 2.4724 1.0022 0.51344 0.50919 ~1e-27 ~5e-30
    np.testing.assert_allclose(static.eigenvalues[:5], [2.5028, 2.4724, 1.0022, 0.51344, 0.50919], rtol=0.2)
    assert static.rank == 5 and static.eigenvalues[5] < 1e-10
    # thesis Table 3.1 b: 14.923 14.788 6.0268 3.0536 3.0416 0.099618
    np.testing.assert_allclose(dynamic.eigenvalues[:5], [14.923, 14.788, 6.0268, 3.0536, 3.0416], rtol=0.2)
    # three PCs pass 80 % of the variance in both cases (thesis: 85.38 % and 85.09 %)
    for m, thesis in ((static, 85.3806), (dynamic, 85.09)):
        cum = 100 * np.cumsum(m.eigenvalues) / m.eigenvalues.sum()
        assert m.components == 3 and cum[1] < 80 < cum[2]
        assert cum[2] == pytest.approx(thesis, abs=3.5)


def test_table_3_2_output_only_variances(runs):
    dynamic = monitor(runs, OUT, 6)
    # thesis Table 3.2 b: 9.0524 8.8719 5.9611 0.086729 0.024018 0.0018705
    np.testing.assert_allclose(dynamic.eigenvalues[:3], [9.0524, 8.8719, 5.9611], rtol=0.02)
    np.testing.assert_allclose(dynamic.eigenvalues[4:6], [0.024018, 0.0018705], rtol=0.05)
    # the static output-only matrix has rank 3 (ia + ib + ic = 0; thesis: eigenvalue 4 is 5e-30), so the
    # thesis' 3 PCs leave no residual subspace: SPE is identically zero, which fdd refuses to fit
    from fddcli.errors import DataError

    with pytest.raises(DataError, match="selects 3 components and leaves no residual subspace"):
        monitor(runs, OUT, 1)


def alarms(m, runs, name, cols, t_lo, t_hi):
    t = runs[name][0]
    res = MonitorStream(m).push(data(runs, name, cols))
    w = (t >= t_lo) & (t < t_hi)
    return int(res.alarm[w].sum()), float(np.nanmax(res.spe[w]) / m.spe_limit)


def test_what_fdd_gets_for_the_scenarios(runs):
    dyn = monitor(runs, IO, 6)
    static = monitor(runs, IO, 1)
    # trained on the whole run (as Table 3.1), only the start-up transient exceeds the limits: after 1.5 s
    # neither the static nor the dynamic monitor alarms, on the bearing fault (1.8 s) or the voltage drop
    for m in (static, dyn):
        for name in ("nominal", "bearing_abrupt", "voltage_drop"):
            n, peak = alarms(m, runs, name, IO, 1.5, 5.1)
            assert n == 0 and peak < 0.2, (m.lags, name, peak)
        assert alarms(m, runs, "nominal", IO, 0.0, 0.5)[0] > 100
    # trained on the running motor only (t >= 0.5 s, no start-up): the input change alarms (not robust,
    # unlike the thesis) and the abrupt bearing fault still stays below the SPE limit
    run = monitor(runs, IO, 6, t_from=0.5)
    assert alarms(run, runs, "voltage_drop", IO, 1.5, 5.1)[1] > 5
    n, peak = alarms(run, runs, "bearing_abrupt", IO, 1.9, 5.1)
    assert peak < 1 and n == 0
