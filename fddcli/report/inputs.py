"""What a report input is: its kind from the sidecar, or else from its columns or JSON keys."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DataError
from ..sidecar import read_sidecar

#: kinds a CSV can hold, recognised from its header when there is no sidecar; "table" is any other CSV
TABLE_KINDS = ("simulation", "residuals", "detect", "diagnosis", "des-run", "observability", "evaluation", "table")


@dataclass
class Input:
    """One report input: the file as given, its kind, and its table or JSON document."""

    file: str
    kind: str
    table: object = None  # fddcli.io.Table for CSV kinds
    document: dict | None = None  # JSON kinds and the monitor's YAML tree
    sidecar: dict | None = None
    units: dict[str, str] = field(default_factory=dict)  # column -> unit, from the plant spec the sidecar names


def kind_of_columns(columns: tuple[str, ...]) -> str | None:
    """The kind of fdd output a CSV header belongs to, or ``None``."""
    cols = set(columns)
    rest = [c for c in columns if c not in ("time", "step")]
    if {"t2", "t2_limit", "spe", "spe_limit", "alarm"} <= cols:
        return "detect"
    if "fo" in cols and cols <= {"time", "fo"}:
        return "observability"
    if any(c.startswith("fault.") for c in columns):
        return "simulation"
    if "time" in cols and rest and all(c.startswith("r.") for c in rest):
        return "residuals"
    if "time" in cols and any(c.startswith("alarm.") for c in columns):
        return "diagnosis"
    if "step" in cols and rest:
        return "des-run"
    return None


def kind_of_document(doc) -> str | None:
    """The kind of an fdd ``--json`` document, or ``None``."""
    if not isinstance(doc, dict):
        return None
    if doc.get("kind") == "detect" and "alarm_rate" in doc:
        return "detect-summary"
    if doc.get("kind") == "pca-show" and "table" in doc:
        return "pca-show"
    if "diagnoser" in doc and "places" in doc and "faults" in doc:
        return "diagnosis-summary"
    if doc.get("method") in ("identification", "inverse-model") and "faults" in doc:
        return "estimation"
    return None


def _expected() -> str:
    return "an output of fdd simulate, residuals, detect, diagnose, des run, observability, pca fit/show, eval, identify or invert"


def load(path: str) -> Input:
    """Read one report input and tell its kind.

    Raises
    ------
    DataError
        (exit 4) for a missing or empty file, an unknown kind, or a sidecar
        from a newer fdd.
    """
    from ..io import read_table

    meta = read_sidecar(path) if path != "-" else None
    kind = meta["kind"] if meta else None
    suffix = Path(path).suffix.lower()
    if kind in ("detect-summary", "pca-show", "diagnosis-summary", "estimation") or (kind is None and suffix == ".json"):
        doc = _read_json(path)
        kind = kind or kind_of_document(doc)
        if kind is None:
            raise DataError(f"unknown kind of JSON document; expected {_expected()} (--json)", path)
        return Input(path, kind, document=doc, sidecar=meta)
    if kind == "monitor" or (kind is None and suffix in (".yaml", ".yml")):
        return _monitor(path, meta)
    table = read_table(path, allow_empty_cells=True)
    # a CSV fdd did not write (no sidecar, unknown columns) is reported as a generic time series
    kind = kind or kind_of_columns(table.columns) or "table"
    if kind not in TABLE_KINDS:
        raise DataError(f"the sidecar says kind '{kind}', which is not a table, but the file is a CSV", path)
    return Input(table.file, kind, table=table, sidecar=meta, units=plant_units(meta, table.columns))


def plant_units(meta: dict | None, columns: tuple[str, ...]) -> dict[str, str]:
    """Units of a table's columns from the plant spec its sidecar names (``r.<output>`` and
    ``fault.<name>`` take the unit of the output or fault); empty when there is no readable plant."""
    spec = (meta or {}).get("spec")
    if not spec or not Path(spec).is_file():
        return {}
    from ..errors import FddError
    from ..plants import load_plant

    try:
        plant = load_plant(spec)
    except FddError:
        return {}  # the sidecar names a spec of another kind (a diagnoser) or one that changed since
    units = dict(plant.units)
    units.update({n: f.unit for n, f in plant.faults.items() if f.unit})
    out = {}
    for c in columns:
        base = c.split(".", 1)[1] if c.startswith(("r.", "fault.")) else c
        if units.get(base):
            out[c] = units[base]
    out["time"] = "s"
    return out


def _read_json(path: str) -> dict:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("no such file", path) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the file: {exc}", path) from None
    if not text.strip():
        raise DataError("the file is empty; expected a JSON document", path, 1)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise DataError(f"not valid JSON: {exc.msg}", path, exc.lineno) from None


def _monitor(path: str, meta: dict | None) -> Input:
    from ..detect.pca import model_from_spec
    from ..spec.monitor import load_monitor

    from ..spec.loader import load_file

    if not Path(path).is_file():
        raise DataError("no such file", path)
    if not Path(path).read_bytes().strip():
        raise DataError("the file is empty; expected a PCA monitor", path, 1)
    tree, _ = load_file(path)
    if not isinstance(tree, dict) or tree.get("kind") != "monitor":
        found = tree.get("kind") if isinstance(tree, dict) else None
        raise DataError(f"unknown kind of YAML input '{found}'; expected a PCA monitor (kind: monitor) "
                        "written by 'fdd pca fit'", path)
    model = model_from_spec(load_monitor(path))
    doc = {"columns": list(model.columns), "lags": model.lags, "samples": model.samples,
           "components": model.components, "confidence": model.confidence, "t2_limit": model.t2_limit,
           "spe_limit": model.spe_limit, "spe_limit_method": model.spe_limit_method,
           "eigenvalues": [float(v) for v in model.eigenvalues]}
    return Input(path, "monitor", document=doc, sidecar=meta)

