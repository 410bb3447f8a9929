"""Packaging beyond what pyproject.toml can say: the shipped specs and data as package data.

The repository keeps ``specs/`` and ``data/`` at its top (the docs and tests
name them there); the wheel installs them inside the package as
``fddcli/_specs`` and ``fddcli/_data``, where :mod:`fddcli.resources` finds
them with importlib.resources. pyproject.toml cannot map a folder outside the
package into it while also finding the packages, so the package list is
computed here.
"""
from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["fddcli", "fddcli.*"]) + ["fddcli._specs", "fddcli._data"],
    package_dir={"fddcli._specs": "specs", "fddcli._data": "data"},
    package_data={"fddcli._specs": ["*.yaml", "*/*.yaml", "*/*.csv"], "fddcli._data": ["*.csv"]},
)
