"""fdd: fault detection and diagnosis for nonlinear dynamical systems.

The library API (docs/api.md) is re-exported here from :mod:`fddcli.api` on
first use, so ``import fddcli`` (and ``fdd --help``) stays instant::

    import fddcli
    rules = fddcli.load_rules("motor_winding")
    diagnosis = fddcli.diagnose("motor_diagnoser", "data/motor_residuals.csv")
"""

__version__ = "0.1.0"
#: fixed date stamped into generated man pages, so regeneration is byte-stable
RELEASE_DATE = "2026-12-13"

#: the public functions, defined in fddcli.api
API = (
    "load_rules", "check_rules", "evaluate", "load_plant", "describe_plant", "simulate", "residuals",
    "fit_monitor", "load_monitor", "monitor_summary", "monitor", "identify", "invert", "load_model", "evolve",
    "abstract", "observability", "alpha_beta", "diagnosability", "load_diagnoser", "diagnose", "reproduce",
    "read_table",
)

__all__ = ["__version__", *API]


def __getattr__(name: str):
    # lazy re-export (PEP 562): importing the API pulls in pydantic and, per function, numpy
    if name in API:
        import importlib

        return getattr(importlib.import_module("fddcli.api"), name)
    raise AttributeError(f"module 'fddcli' has no attribute '{name}'")
