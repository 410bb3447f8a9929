"""fdd: fault detection and diagnosis for nonlinear dynamical systems.

The library API (docs/api.md) lives in :mod:`fddcli.api`; ``import fddcli.api
as fdd`` gives every function. The names that are not also subpackages are
re-exported here on first use, so ``import fddcli`` (and ``fdd --help``) stays
instant; ``simulate`` and ``diagnose`` are not, since ``fddcli.simulate.run`` and
``fddcli.diagnose`` are the modules that do the work (importing a submodule
rebinds its name on the package)::

    import fddcli.api as fdd
    rules = fdd.load_rules("motor_winding")
    diagnosis = fdd.diagnose("motor_winding", "data/motor_residuals.csv")
"""

__version__ = "0.1.0"
#: fixed date stamped into generated man pages, so regeneration is byte-stable
RELEASE_DATE = "2026-12-13"

#: the public functions of fddcli.api re-exported here (all but simulate and diagnose: see above)
API = (
    "load_rules", "check_rules", "evaluate", "load_plant", "describe_plant", "residuals",
    "fit_monitor", "load_monitor", "monitor_summary", "monitor", "identify", "invert", "load_model", "evolve",
    "abstract", "observability", "alpha_beta", "diagnosability", "load_diagnoser", "reproduce", "read_table",
)

__all__ = ["__version__", *API]


def __getattr__(name: str):
    # lazy re-export (PEP 562): importing the API pulls in pydantic and, per function, numpy
    if name in API:
        import importlib

        return getattr(importlib.import_module("fddcli.api"), name)
    raise AttributeError(f"module 'fddcli' has no attribute '{name}'")
