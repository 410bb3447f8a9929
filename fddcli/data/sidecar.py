"""The JSON sidecar fdd writes beside every output file (stdlib only; a leaf module).

``OUT.csv`` gets ``OUT.csv.fdd.json``::

    {"fdd_sidecar": 1, "kind": "simulation", "fdd_version": "0.1.0",
     "command": "simulate", "spec": "specs/two_tank.yaml",
     "spec_sha256": "…", "seed": 0}

``kind`` names what the file holds (one of :data:`KINDS`) so that ``fdd report``
need not guess from the columns; ``spec_sha256`` (of the spec file's bytes) and
``seed`` say how to regenerate it. Outputs written to stdout get no sidecar:
``fdd report`` then recognises them by their columns. The sidecar is written
after its output and atomically, so a sidecar never describes a half-written
file.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

from .. import __version__
from ..errors import DataError
from .formats import format_of
from .write import atomic_output

#: version of the sidecar layout
FORMAT = 1
SUFFIX = ".fdd.json"

#: kinds of output, the command that writes each and what the file holds
KINDS: dict[str, str] = {
    "simulation": "fdd simulate: time, inputs, measured outputs, states, fault.<name>",
    "residuals": "fdd residuals: time, r.<output>",
    "detect": "fdd detect: time, t2, t2_limit, spe, spe_limit, alarm, spe_scaled",
    "detect-summary": "fdd detect --json: alarm rate, first alarm, contributions",
    "monitor": "fdd pca fit: a PCA monitor (kind: monitor)",
    "pca-show": "fdd pca show --json: the variance table",
    "diagnosis": "fdd diagnose: time, one column per place, alarm.<place>",
    "diagnosis-summary": "fdd diagnose --json: isolated faults and places",
    "des-run": "fdd des run: step, time, one column per place",
    "observability": "fdd observability: time, fo",
    "evaluation": "fdd eval: input and output variables",
    "estimation": "fdd identify / fdd invert: created and estimated fault values",
}


def sidecar_path(output: str | os.PathLike) -> Path:
    """The sidecar of ``output``: the same path with ``.fdd.json`` appended."""
    p = Path(output)
    return p.with_name(p.name + SUFFIX)


def spec_hash(path: str | os.PathLike) -> str | None:
    """SHA-256 (hex) of a spec file's bytes; ``None`` when it cannot be read (e.g. stdin)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def sidecar_document(kind: str, *, command: str | None = None, spec: str | os.PathLike | None = None,
                     seed: int | None = None, **extra) -> dict:
    """The sidecar of an output of ``kind`` as a dict (see the module docstring)."""
    if kind not in KINDS:
        raise ValueError(f"unknown sidecar kind '{kind}'")
    doc: dict = {"fdd_sidecar": FORMAT, "kind": kind, "fdd_version": __version__}
    if command is not None:
        doc["command"] = command
    if spec is not None:
        doc["spec"] = str(spec)
        doc["spec_sha256"] = spec_hash(spec)
    if seed is not None:
        doc["seed"] = int(seed)
    doc.update(extra)
    return doc


def write_sidecar(output: str | os.PathLike | None, kind: str, *, command: str | None = None,
                  spec: str | os.PathLike | None = None, seed: int | None = None, **extra) -> Path | None:
    """Write the sidecar of ``output`` (nothing for stdout, ``None`` or ``-``).

    Call it after the output itself has been written. ``extra`` keys (JSON
    values) are stored as given, e.g. ``scenario="leak_tank1"``.

    Returns
    -------
    pathlib.Path or None
        The sidecar written, or ``None`` for stdout.
    """
    if output is None or str(output) == "-":
        return None
    doc = sidecar_document(kind, command=command, spec=spec, seed=seed, **extra)
    target = sidecar_path(output)
    text = json.dumps(doc, indent=2, sort_keys=True, allow_nan=False) + "\n"
    if format_of(str(output)) == "parquet":
        embed_parquet_metadata(str(output), text)
    with atomic_output(str(target)) as fh:
        fh.write(text)
    return target


#: the key of the sidecar in a Parquet output's key-value metadata
PARQUET_KEY = "fdd.sidecar"


def embed_parquet_metadata(path: str, text: str) -> None:
    """Store the sidecar ``text`` under :data:`PARQUET_KEY` in the key-value metadata of Parquet ``path``.

    The file is rewritten by a streaming scan (bounded memory) into a temporary sibling and renamed.
    """
    import polars as pl

    if not Path(path).is_file():
        return
    with atomic_output(path, "wb") as fh:
        pl.scan_parquet(path).sink_parquet(fh, metadata={PARQUET_KEY: text})


def _version_tuple(text: str) -> tuple[int, ...]:
    """The leading release numbers of a version ('0.2.0rc1' -> (0, 2, 0))."""
    m = re.match(r"\d+(?:\.\d+)*", text)
    return tuple(int(p) for p in m.group(0).split(".")) if m else ()


def read_sidecar(output: str | os.PathLike) -> dict | None:
    """The sidecar of ``output`` as a dict, or ``None`` when it has none.

    Raises
    ------
    DataError
        (exit 4) when the sidecar is not a JSON object, names an unknown kind,
        or was written by a newer fdd or in a newer layout.
    """
    if str(output) == "-":
        return None
    path = sidecar_path(output)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the sidecar: {exc}", str(path)) from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise DataError(f"the sidecar is not valid JSON: {exc.msg}", str(path), exc.lineno) from None
    if not isinstance(doc, dict) or not isinstance(doc.get("fdd_sidecar"), int):
        raise DataError("expected an fdd sidecar (a JSON object with 'fdd_sidecar'), but found something else",
                        str(path))
    version = str(doc.get("fdd_version", ""))
    if doc["fdd_sidecar"] > FORMAT or _version_tuple(version) > _version_tuple(__version__):
        raise DataError(f"written by fdd '{version}' (sidecar layout {doc['fdd_sidecar']}), newer than this "
                        f"fdd '{__version__}'; upgrade fdd to read it", str(path))
    if doc.get("kind") not in KINDS:
        raise DataError(f"unknown output kind '{doc.get('kind')}'; expected one of "
                        f"{', '.join(repr(k) for k in KINDS)}", str(path))
    return doc
