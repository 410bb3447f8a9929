"""scipy's ODE solver classes, loaded without the rest of ``scipy.integrate``.

``import scipy.integrate`` runs the package's ``__init__``, which imports quadrature, ``solve_bvp``
and the cubature rules, and with them ``scipy.special``, ``scipy.optimize`` and
``scipy.sparse.linalg``: about 0.3 CPU-s, more than a short simulation integrates. The
step-by-step solvers the streams use (:func:`fddcli.simulate.run.solver_class`) live in
``scipy.integrate._ivp``: ``LSODA`` needs only ``scipy.integrate._ode`` (the ODEPACK wrapper) and
the ``_ivp`` base classes, ``RK23``/``RK45``/``DOP853`` only the latter, about 0.1 CPU-s with
``scipy.sparse``. :func:`solver` loads those modules under placeholder parent packages, which it
then takes out of ``sys.modules`` again, so a later ``import scipy.integrate`` runs the real
``__init__``, which finds the solver modules already loaded and exports the same classes
(``scipy.integrate.LSODA is solver("LSODA")``). The solver is scipy's own code, so its steps and
numbers are the ones ``solve_ivp`` takes. Where anything of this fails (another scipy layout) or
for ``Radau``/``BDF`` (they need ``scipy.optimize``'s package), the public package is imported.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
import threading

#: the ``scipy.integrate._ivp`` module of each solver loaded without the package ``__init__``
LIGHT = {"LSODA": "lsoda", "RK23": "rk", "RK45": "rk", "DOP853": "rk"}
_PARENTS = ("scipy.integrate", "scipy.integrate._ivp")
_lock = threading.Lock()


def solver(method: str) -> type:
    """scipy's ``OdeSolver`` subclass named ``method`` (``"LSODA"``, ``"RK45"``, …)."""
    if method in LIGHT:
        with _lock:  # the placeholders stand in sys.modules only while this holds
            if "scipy.integrate" not in sys.modules:
                try:
                    return _light(method)
                except (ImportError, AttributeError):  # not the layout this was written for
                    pass
    import scipy.integrate

    return getattr(scipy.integrate, method)


def load_light() -> None:
    """Load every solver of :data:`LIGHT` now (``fdd residuals`` about to wait for a pipe: fddcli.cli.app.PIPE_WARM)."""
    for method in ("LSODA", "RK45"):
        solver(method)


def _light(method: str) -> type:
    import scipy  # noqa: F401  (the placeholders' parent, imported as usual)

    placed = []
    try:
        for name in _PARENTS:
            spec = importlib.util.find_spec(name)
            if spec is None or spec.submodule_search_locations is None:
                raise ImportError(name)
            sys.modules[name] = importlib.util.module_from_spec(spec)
            placed.append(name)
        if method == "LSODA":  # scipy.integrate._ivp.lsoda: ``from scipy.integrate import ode``
            sys.modules["scipy.integrate"].ode = importlib.import_module("scipy.integrate._ode").ode
        return getattr(importlib.import_module(f"scipy.integrate._ivp.{LIGHT[method]}"), method)
    finally:
        for name in placed:
            del sys.modules[name]
