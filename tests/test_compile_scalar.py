"""The Python-float rule path (fddcli.compile.scalar) gives the numba kernels' outputs, bit for bit.

A short recurrent diagnosis (the README's 3,001-step winding run) runs on it so that the
process never loads numba; one sample (``Sample.infer``) must equal ``infer_one`` exactly and
the recurrent loop (``scalar.run_rules``) must equal ``fddcli.diagnose.loops.run_rules``, FDES
and FDEDS, gate open and closed. Random systems (fuzzy_factory: every shape, hedge,
AND/OR/implication/aggregation method and defuzzifier, Sugeno too) and every shipped
MATLAB-semantics rule base.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fddcli.compile import scalar
from fddcli.compile.kernels import kernel
from fddcli.compile.program import compile_system
from fddcli.diagnose.loops import run_rules
from fuzzy_factory import random_inputs, random_system
from test_compile_vector import _shipped_matlab_systems

REPO = Path(__file__).resolve().parents[1]


def _samples_agree(ir, X):
    want = np.empty((X.shape[0], ir.n_outputs))
    kernel("infer_batch")(X, want, ir.workspace(), ir.arrays())
    one = scalar.Sample(ir)
    got = np.empty_like(want)
    for i, x in enumerate(X.tolist()):
        y = [0.0] * ir.n_outputs
        one.infer(x, y)
        got[i] = y
    np.testing.assert_array_equal(got, want)


def _recurrent_agree(ir, rng, ranges, dynamic: bool):
    """Each output writes a place; the last input reads place 0 (the FDES feedback), the others data."""
    N, O = ir.n_inputs, ir.n_outputs
    data = random_inputs(rng, ranges, 120)[None]
    signal = np.arange(N, dtype=np.int64)
    if N > 1:
        signal[-1] = N  # n_data + place 0
    places = np.arange(O, dtype=np.int64)
    gate = rng.random((1, 120)) < 0.8
    dt = rng.uniform(0.01, 0.2, (1, 120))
    q0 = rng.uniform(0, 1, O)
    gain = rng.uniform(0.5, 2, O)
    args = (data, gate, dt, q0, dynamic, gain, signal, places)
    want = run_rules(*args, (ir.workspace(), ir.arrays()))
    np.testing.assert_array_equal(scalar.run_rules(*args, ir), want)


@pytest.mark.parametrize("seed", range(40))
def test_python_path_is_the_kernel_on_random_systems(seed):
    rng = np.random.default_rng(100 + seed)
    sysm, rules, ranges = random_system(rng, sugeno=seed % 4 == 3)
    ir = compile_system(SimpleNamespace(name="s", system=sysm, rules=rules)).ir
    X = random_inputs(rng, ranges, 60)
    X[::13, 0] = np.array(ranges)[0, 0]  # the range ends, where ramps and shoulders meet
    _samples_agree(ir, X)
    _recurrent_agree(ir, rng, ranges, dynamic=seed % 2 == 1)


@pytest.mark.parametrize("checked", _shipped_matlab_systems())
def test_python_path_is_the_kernel_on_shipped_rule_bases(checked):
    rng = np.random.default_rng(5)
    ir = compile_system(checked).ir
    ranges = [v.range for v in checked.system.inputs]
    _samples_agree(ir, random_inputs(rng, ranges, 60))
    _recurrent_agree(ir, rng, ranges, dynamic=False)


def test_the_budget_sends_long_runs_to_numba(monkeypatch):
    sysm, rules, _ = random_system(np.random.default_rng(1))
    ir = compile_system(SimpleNamespace(name="s", system=sysm, rules=rules)).ir
    per_step = ir.n_rules + ir.n_outputs * ir.universe.shape[1]
    with monkeypatch.context() as mp:
        mp.delitem(sys.modules, "numba")
        mp.setattr(scalar, "_left", 10 * per_step)
        assert scalar.affordable(ir, 10) and scalar._left == 0
        assert not scalar.affordable(ir, 1)
    assert not scalar.affordable(ir, 1)  # numba loaded: the compiled loop


def test_the_readme_diagnosis_loads_no_numba(tmp_path):
    """fdd diagnose over 3,001 residual rows (the README pipeline's last stage) runs without numba,
    with the bytes the compiled loop gives (tests/test_docs_tour.py checks the shown output)."""
    residuals = tmp_path / "res.csv"
    rng = np.random.default_rng(0)
    rows = rng.normal(0.0, 0.4, (3001, 8))
    cols = ["r.va", "r.vb", "r.vc", "r.ia", "r.ib", "r.ic", "r.speed", "r.torque"]
    residuals.write_text("time," + ",".join(cols) + "\n" + "".join(
        f"{i / 600!r}," + ",".join(repr(float(v)) for v in row) + "\n" for i, row in enumerate(rows)))
    out = tmp_path / "places.csv"
    code = ("import sys\nfrom fddcli.cli.app import main\n"
            f"code = main(['diagnose', '--rules', 'specs/motor_winding.yaml', {str(residuals)!r}, '-o', "
            f"{str(out)!r}, '--exit-zero'])\n"
            "sys.stderr.write('\\nNUMBA ' + str('numba' in sys.modules) + ' ' + str(code) + '\\n')\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert run.stderr.rsplit("NUMBA ", 1)[1].split() == ["False", "0"], run.stderr
    import numba  # noqa: F401  (here the compiled loop runs)
    from fddcli.cli.app import main

    assert main(["diagnose", "--rules", str(REPO / "specs" / "motor_winding.yaml"), str(residuals), "-o",
                 str(tmp_path / "compiled.csv"), "--exit-zero"]) == 0
    assert out.read_bytes() == (tmp_path / "compiled.csv").read_bytes() and out.read_bytes().count(b"\n") == 3002
