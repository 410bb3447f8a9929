"""fddcli.compile.blas: numba's kernels run without scipy.linalg's package, which stays importable whole."""
from __future__ import annotations

import subprocess
import sys

SCRIPT = r"""
import sys
import numpy as np
from fddcli.api.rules import load_rules

system = load_rules("motor_winding")
X = np.random.default_rng(0).uniform(0, 1, (5000, system.ir.n_inputs))
Y, _ = system.evaluate_counted(X)  # > NUMPY_ROWS: the numba kernel
from fddcli.compile.vector import infer_rows
assert np.array_equal(Y, infer_rows(system.ir, X)[0])  # the kernel's bits
assert "numba" in sys.modules and "scipy.linalg" not in sys.modules, "scipy.linalg was imported"
import scipy.linalg
from scipy.linalg import cython_blas
assert scipy.linalg.cython_blas is cython_blas is sys.modules["scipy.linalg.cython_blas"]
assert scipy.linalg.cython_lapack is sys.modules["scipy.linalg.cython_lapack"]
assert np.allclose(scipy.linalg.solve(np.array([[2.0, 1.0], [1.0, 3.0]]), np.array([3.0, 5.0])), [0.8, 1.4])
print("ok")
"""


def test_kernels_load_without_scipy_linalg_and_it_imports_whole_later():
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
