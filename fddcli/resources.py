"""The specs, data and man pages shipped with fdd, found in a source checkout or an installed wheel.

A source checkout keeps them at the top of the repository (``specs/``,
``data/``, ``man/``); the wheel installs ``specs/`` and ``data/`` as the
package data ``fddcli/_specs`` and ``fddcli/_data`` (pyproject.toml maps
them) and the man pages under ``share/man``. :func:`spec_path` lets a command
name a shipped spec by its name: ``fdd simulate quadruple_tank`` (a path that
exists always wins).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent


def specs_dir() -> Path:
    """The folder of the shipped specs: the installed package data's (``_specs``) or the checkout's (``specs``)."""
    from importlib.resources import files

    inside = files("fddcli") / "_specs"
    if inside.is_dir():
        return Path(str(inside))  # a wheel installs real files, so the resource is a path
    return _CHECKOUT / "specs"


def man_dir() -> Path:
    """The man-page tree (``man1``, ``man5``, ``man7``): the checkout's ``man/`` or ``PREFIX/share/man``."""
    checkout = _CHECKOUT / "man"
    if (checkout / "man1").is_dir():
        return checkout
    return Path(sys.prefix) / "share" / "man"


def shipped_specs() -> list[str]:
    """Names of the shipped specs (relative to the specs folder, without '.yaml'), sorted."""
    root = specs_dir()
    return sorted(str(p.relative_to(root).with_suffix("")) for p in root.rglob("*.yaml"))


def spec_path(name_or_path) -> str:
    """A spec argument as a path: an existing file as given, else the shipped spec of that name.

    ``"quadruple_tank"``, ``"quadruple_tank.yaml"`` and ``"examples/actuator_fdes"``
    name shipped specs; anything else is returned unchanged, so the loader
    reports a missing file as before. ``-`` and non-strings pass through.
    """
    if not isinstance(name_or_path, (str, os.PathLike)):
        return name_or_path
    text = os.fspath(name_or_path)
    if text == "-" or os.path.exists(text):
        return text
    root = specs_dir()
    for candidate in (text, f"{text}.yaml"):
        path = root / candidate
        if path.is_file() and root in path.resolve().parents:
            return str(path)
    return text
