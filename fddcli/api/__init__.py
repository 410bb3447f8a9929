"""fdd as a library: every command's work as a function with a typed result.

Each function accepts paths (or a shipped spec's name) or already-loaded
objects, raises :class:`~fddcli.errors.FddError` subclasses like the command
line does, and returns a frozen model whose ``to_dict()`` is exactly what the
matching command prints with ``--json`` (:mod:`fddcli.api.results`). The
commands in :mod:`fddcli.cli` parse their options, call one of these and emit
the result. ``import fddcli`` re-exports them lazily (docs/api.md), and this
package imports each area module on first use of one of its functions.

One module per area, in pipeline order: :mod:`.rules`, :mod:`.plants`,
:mod:`.detection`, :mod:`.monitoring`, :mod:`.estimate`, :mod:`.des`,
:mod:`.diagnosers`, :mod:`.experiments`; :mod:`.common` holds what they share.
"""
import sys
import types

#: the area module of each re-exported function, imported on first use (PEP 562): a command pays
#: only for its own areas (``fdd eval`` loads api/rules.py, not the DES, detection or tuning code)
_AREAS = {
    "codiag": ("fuse_sites", "modular_diagnosability", "site_diagnosers"),
    "common": ("keep_loaded", "read_table"),
    "des": ("abstract", "alpha_beta", "diagnosability", "evolve", "evolve_stream", "load_model", "observability",
            "observability_stream"),
    "detection": ("residuals", "train_observer", "write_residuals"),
    "diagnosers": ("diagnose", "diagnose_options", "diagnose_stream", "extraction", "load_diagnoser"),
    "estimate": ("identification_result", "identify", "invert"),
    "experiments": ("reproduce", "reproduction_document"),
    "monitoring": ("fit_monitor", "load_monitor", "monitor", "monitor_summary"),
    "plants": ("describe_plant", "load_plant", "simulate", "write_simulation"),
    "structure": ("diagnose_consistency", "write_structural_residuals"),
    "rules": ("check_rules", "convert_rules", "evaluate", "evaluate_stream", "load_rules", "pick_system",
              "plot_rules", "show_rules"),
    "tune": ("tune", "tune_diagnoser"),
}
_AREA_OF = {name: area for area, names in _AREAS.items() for name in names}
#: submodules re-exported as such: ``api.structure.show``, ``.isolability``, ``.sets``, ``.sensors``, ``.resgen``
_SUBMODULES = ("structure",)


class _Package(types.ModuleType):
    """This package's type: once a submodule has run, the import system binds it on its package, which
    would make ``api.tune`` the module api/tune.py; a re-exported function's name stays the function."""

    def __setattr__(self, name, value):
        if not (name in _AREA_OF and isinstance(value, types.ModuleType)):
            super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str):
    import importlib

    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    area = _AREA_OF.get(name)
    if area is None:
        raise AttributeError(f"module 'fddcli.api' has no attribute '{name}'")
    value = getattr(importlib.import_module(f"{__name__}.{area}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *_AREA_OF, *_SUBMODULES})


__all__ = [
    "load_rules", "check_rules", "evaluate", "load_plant", "describe_plant", "simulate", "residuals",
    "fit_monitor", "load_monitor", "monitor_summary", "monitor", "identify", "invert", "load_model", "evolve",
    "abstract", "observability", "alpha_beta", "diagnosability", "load_diagnoser", "diagnose", "extraction",
    "reproduce", "reproduction_document", "read_table", "write_residuals", "write_simulation",
    "evaluate_stream", "diagnose_stream", "evolve_stream", "observability_stream", "pick_system", "keep_loaded",
    "diagnose_options", "identification_result", "show_rules", "convert_rules", "plot_rules", "train_observer", "site_diagnosers", "fuse_sites",
    "modular_diagnosability",
    "structure", "tune", "tune_diagnoser", "write_structural_residuals", "diagnose_consistency",
]
