"""The numpy rule path (fddcli.compile.vector) gives the numba kernel's outputs, bit for bit.

Small ``fdd eval`` inputs run on it so that the process never loads numba;
its outputs must equal the kernel's exactly (the same scalar code, the same
order of operations, the centroid's four summation lanes included).  Random systems (fuzzy_factory: every shape, hedge, AND/OR/implication/aggregation
method and defuzzifier, Sugeno too) and every shipped MATLAB-semantics rule base.
"""
from __future__ import annotations

import functools
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fddcli.compile.check import check_fuzzy, load_fuzzy
from fddcli.compile import membership
from fddcli.compile.kernels import kernel
from fddcli.compile.program import compile_system
from fddcli.compile.vector import infer_rows
from fddcli.errors import FddError
from fuzzy_factory import MAMDANI_SHAPES, random_inputs, random_params, random_system

REPO = Path(__file__).resolve().parents[1]


def _agree(checked, X):
    ir = compile_system(checked).ir
    want = np.empty((X.shape[0], ir.n_outputs))
    want_missing = kernel("infer_batch")(X, want, ir.workspace(), ir.arrays())
    got, got_missing = infer_rows(ir, X)
    assert got_missing == want_missing
    np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("seed", range(60))
def test_numpy_path_is_the_kernel_on_random_systems(seed):
    rng = np.random.default_rng(seed)
    sysm, rules, ranges = random_system(rng, sugeno=seed % 4 == 3)
    X = random_inputs(rng, ranges, 80)
    X[::17, 0] = np.array(ranges)[0, 0]  # the range ends, where ramps and shoulders meet
    _agree(SimpleNamespace(name="s", system=sysm, rules=rules), X)


@functools.cache  # test_compile_scalar.py parametrizes over the same list
def _shipped_matlab_systems():
    out = []
    for path in sorted((REPO / "specs").rglob("*.yaml")):
        try:
            systems = check_fuzzy(load_fuzzy(path))
        except (FddError, ValueError, KeyError, TypeError):
            continue
        out += [pytest.param(c, id=f"{path.name}:{name}") for name, c in systems.items()
                if getattr(c.system, "semantics", "matlab") == "matlab"]
    return out


@pytest.mark.parametrize("checked", _shipped_matlab_systems())
def test_numpy_path_is_the_kernel_on_shipped_rule_bases(checked):
    rng = np.random.default_rng(3)
    ranges = [v.range for v in checked.system.inputs]
    _agree(checked, random_inputs(rng, ranges, 200))


def test_there_are_shipped_rule_bases():
    assert len(_shipped_matlab_systems()) >= 4


@pytest.mark.parametrize("shape", MAMDANI_SHAPES)
def test_python_membership_loop_is_the_compiled_one(shape):
    """Up to PYTHON_POINTS points membership.evaluate loops in Python (lowering needs no numba):
    the same values as the numba loop it uses beyond."""
    rng = np.random.default_rng(11)
    params = random_params(rng, shape, -2.0, 3.0)
    x = np.r_[rng.uniform(-3, 4, size=3000), params]
    small = membership.evaluate(shape, params, x)
    big = membership.evaluate(shape, params, np.tile(x, membership.PYTHON_POINTS // x.size + 1))[:x.size]
    np.testing.assert_array_equal(small, big)


def test_a_small_evaluation_loads_no_numba():
    """A process that has not loaded numba evaluates up to NUMPY_ROWS rows on numpy, and stays without it."""
    code = ("import sys, numpy as np; from fddcli.api import load_rules; "
            "p = load_rules('motor_winding'); y = p.evaluate(np.zeros((50, len(p.input_names)))); "
            "print(y.shape, 'numba' in sys.modules)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["(50,", "2)", "False"]
