"""fdd as a library: every command's work as a function with a typed result.

Each function takes paths (or a shipped spec's name) or loaded objects, raises
:class:`~fddcli.errors.FddError` subclasses as the command line does, and returns a frozen
model whose ``to_dict()`` is what the command prints with ``--json`` (:mod:`.results`). One module
per area (:data:`_AREAS`), imported on first use; ``import fddcli`` re-exports them (docs/api.md).
"""
import importlib
import sys
import types

#: each re-exported function's area module, imported on first use (PEP 562: ``fdd eval`` loads rules only)
_AREAS = {
    "codiag": ("fuse_sites", "modular_diagnosability", "site_diagnosers"),
    "common": ("LoadCache", "read_table"),
    "des": ("abstract", "alpha_beta", "diagnosability", "evolve", "load_model", "observability"),
    "detection": ("residuals", "train_observer"),
    "diagnosers": ("diagnose", "load_diagnoser"),
    "estimate": ("identify", "invert"),
    "experiments": ("reproduce", "reproduction_document"),
    "monitoring": ("fit_monitor", "load_monitor", "monitor", "monitor_summary"),
    "plants": ("describe_plant", "load_plant", "simulate"),
    "structure": ("diagnose_consistency", "write_structural_residuals"),
    "rules": ("check_rules", "convert_rules", "evaluate", "load_rules", "pick_system", "plot_rules", "show_rules"),
    "tune": ("tune", "tune_diagnoser"),
}
_AREA_OF = {name: area for area, names in _AREAS.items() for name in names}
_SUBMODULES = ("structure",)  # re-exported as a module: api.structure.show, .isolability, .sets, .sensors


class _Package(types.ModuleType):
    """Keeps a re-exported function's name the function when the import system binds its module here."""

    def __setattr__(self, name, value):
        if not (name in _AREA_OF and isinstance(value, types.ModuleType)):
            super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str):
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


__all__ = [*_AREA_OF, *_SUBMODULES]
