"""numba's BLAS check without ``scipy.linalg``'s package ``__init__``.

numba, on its first compiled call (loading a cached kernel too), checks that a BLAS exists by
importing ``scipy.linalg.cython_blas``; the package ``__init__`` that comes with it costs about
0.08 CPU-s (``scipy.linalg``'s solvers and decompositions), which fdd's kernels never call.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys


def blas_without_linalg() -> None:
    """Load scipy's ``cython_blas``/``cython_lapack`` without ``scipy.linalg``'s package ``__init__``.

    The two extension modules are loaded under a
    placeholder parent package, taken out of ``sys.modules`` again (as :mod:`fddcli.simulate.solvers`
    does for the ODE solvers); numba then finds them loaded, and a later ``import scipy.linalg``
    runs the real ``__init__``, to which :class:`_BindLoaded` gives the two as its attributes.
    Where anything of this fails (another scipy layout), numba imports the package as usual.
    """
    if "scipy.linalg" in sys.modules or "scipy.linalg.cython_blas" in sys.modules:
        return
    try:
        import scipy  # noqa: F401  (the placeholder's parent, imported as usual)

        spec = importlib.util.find_spec("scipy.linalg")
        if spec is None or spec.submodule_search_locations is None:
            return
        sys.modules["scipy.linalg"] = importlib.util.module_from_spec(spec)
        try:
            for name in _LOADED:
                importlib.import_module(f"scipy.linalg.{name}")
        finally:
            del sys.modules["scipy.linalg"]
    except ImportError:
        for name in _LOADED:
            sys.modules.pop(f"scipy.linalg.{name}", None)
        return
    sys.meta_path.insert(0, _BindLoaded())


#: the modules of ``scipy.linalg`` loaded by :func:`blas_without_linalg`
_LOADED = ("cython_blas", "cython_lapack")


class _BindLoaded:
    """A finder that, when ``scipy.linalg`` is imported, gives it the submodules loaded without it."""

    def find_spec(self, name, path=None, target=None):
        if name != "scipy.linalg":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            for sub in _LOADED:
                setattr(module, sub, sys.modules[f"scipy.linalg.{sub}"])

        spec.loader.exec_module = exec_module
        return spec
