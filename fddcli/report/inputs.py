"""What a report input is: its kind from the sidecar, or else from its columns or JSON keys."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DataError, no_such_file
from ..data.sidecar import read_sidecar

#: kinds a CSV can hold, recognised from its header when there is no sidecar; "table" is any other CSV
TABLE_KINDS = ("simulation", "residuals", "detect", "diagnosis", "des-run", "observability", "evaluation", "table")


@dataclass
class Input:
    """One report input: the file as given, its kind, and its table or JSON document."""

    file: str
    kind: str
    table: object = None  # fddcli.data.Table for CSV kinds
    document: dict | None = None  # JSON kinds and the monitor's YAML tree
    sidecar: dict | None = None
    units: dict[str, str] = field(default_factory=dict)  # column -> unit, from the plant spec the sidecar names
    rule_bases: list["RuleBase"] = field(default_factory=list)  # kind "rules": a rule file, or a diagnoser's


@dataclass
class RuleUse:
    """How a diagnoser wires one system of a rule base (a ``fdes.rules`` / ``fdeds.rules`` entry)."""

    diagnoser: str  # the diagnoser spec's path as given
    name: str  # the diagnoser's name
    kind: str  # fdes or fdeds
    index: int  # 1-based position in that section's rule list
    inputs: dict[str, str] = field(default_factory=dict)  # rule input -> the diagnoser signal it reads
    outputs: dict[str, str] = field(default_factory=dict)  # rule output -> the place it writes
    reverse_labels: list[str] = field(default_factory=list)


@dataclass
class RuleBase:
    """One rule file shown in a report: every system of it, checked as ``fdd rules check`` does.

    ``checked`` holds the systems whose rules resolve; ``issues`` maps a system
    (or '' for the file's ``sources``/``places``) to the issues found, which
    the report shows as warnings instead of refusing the file.
    """

    file: str
    format: str  # yaml, fis or fll
    loaded: object  # fddcli.spec.document.Loaded
    checked: dict = field(default_factory=dict)  # name -> fddcli.compile.check.CheckedSystem
    issues: dict[str, list] = field(default_factory=dict)  # system name ('' for the file) -> [Issue]
    systems: list[str] = field(default_factory=list)  # the systems shown, in file order
    uses: dict[str, list[RuleUse]] = field(default_factory=dict)  # system -> the diagnoser entries using it

    @property
    def name(self) -> str:
        return self.loaded.model.name or Path(self.file).stem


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


def load(path: str) -> Input:
    """Read one report input and tell its kind.

    Raises
    ------
    DataError
        (exit 4) for a missing or empty file, an unknown kind, or a sidecar
        from a newer fdd.
    """
    from ..data import read_table

    meta = read_sidecar(path) if path != "-" else None
    kind = meta["kind"] if meta else None
    suffix = Path(path).suffix.lower()
    if kind is None and path != "-" and _foreign_rules(path):
        return rule_input(path)
    if kind in ("detect-summary", "pca-show", "diagnosis-summary", "estimation") or (kind is None and suffix == ".json"):
        doc = _read_json(path)
        kind = kind or kind_of_document(doc)
        if kind is None:
            raise DataError("unknown kind of JSON document; expected an output of fdd simulate, residuals, detect, "
                            "diagnose, des run, observability, pca fit/show, eval, identify or invert (--json)", path)
        return Input(path, kind, document=doc, sidecar=meta)
    if kind == "monitor" or (kind is None and suffix in (".yaml", ".yml")):
        return _yaml(path, meta)
    table = read_table(path, allow_empty_cells=True)
    # a CSV fdd did not write (no sidecar, unknown columns) is reported as a generic time series
    kind = kind or kind_of_columns(table.columns) or "table"
    if kind not in TABLE_KINDS:
        raise DataError(f"the sidecar says kind '{kind}', which is not a table, but the file is a CSV", path)
    return Input(table.file, kind, table=table, sidecar=meta, units=plant_units(meta, table.columns))


def plant_units(meta: dict | None, columns: tuple[str, ...]) -> dict[str, str]:
    """Units of a table's columns from the plant spec its sidecar names (``r.<output>`` and
    ``fault.<name>`` take the unit of the output or fault; normalised residuals, divided by the
    output's nominal value, have none); empty when there is no readable plant."""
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
    normalised = bool((meta or {}).get("normalised"))
    for c in (c for c in columns if not (normalised and c.startswith("r."))):
        base = c.split(".", 1)[1] if c.startswith(("r.", "fault.")) else c
        if units.get(base):
            out[c] = units[base]
    out["time"] = "s"
    return out


def _read_json(path: str) -> dict:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise no_such_file(path) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read the file: {exc}", path) from None
    if not text.strip():
        raise DataError("the file is empty; expected a JSON document", path, 1)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise DataError(f"not valid JSON: {exc.msg}", path, exc.lineno) from None


def _foreign_rules(path: str) -> str | None:
    """'fis' or 'fll' for a MATLAB .fis or fuzzylite .fll rule base (by suffix, else by its first line)."""
    from ..files import sniff

    suffix = Path(path).suffix.lower()
    if suffix in (".fis", ".fll"):
        return suffix[1:]
    if suffix in (".csv", ".json", ".yaml", ".yml", ".parquet", ".arrow", ".feather"):
        return None
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096).decode("utf-8", "replace")
    except OSError:
        return None
    found = sniff(path, head)
    return found if found in ("fis", "fll") else None


def _yaml(path: str, meta: dict | None) -> Input:
    """A YAML input: a PCA monitor, a rule base (kind: fuzzy) or a diagnoser (the rule bases it uses)."""
    from ..spec.loader import load_file

    if not Path(path).is_file():
        raise no_such_file(path)
    if not Path(path).read_bytes().strip():
        raise DataError("the file is empty; expected a PCA monitor, a rule base or a diagnoser spec", path, 1)
    tree, _ = load_file(path)
    found = tree.get("kind") if isinstance(tree, dict) else None
    if found == "fuzzy":
        return rule_input(path)
    if found == "diagnoser":
        return diagnoser_input(path)
    if found == "plant":  # its structure: the DM incidence and isolability pictures (report/structure_section.py)
        return Input(path, "plant")
    if found != "monitor":
        raise DataError(f"unknown kind of YAML input '{found}'; expected a PCA monitor (kind: monitor) "
                        "written by 'fdd pca fit', a rule base (kind: fuzzy), a diagnoser (kind: diagnoser) or a "
                        "plant (kind: plant)", path)
    return _monitor(path, meta)


def read_rule_base(path: str, display: str | None = None) -> RuleBase:
    """Load a rule file and check every system of it; issues are kept, not raised.

    Raises
    ------
    SpecError
        (exit 3) only when the file cannot be read as a rule base at all
        (YAML syntax, schema): then there is nothing to show.
    """
    from ..compile.check import check_rule_sources, check_system, load_fuzzy

    shown = display or path
    fmt = _foreign_rules(path) or "yaml"
    loaded = load_fuzzy(path, shown, None if fmt == "yaml" else fmt)
    base = RuleBase(shown, fmt, loaded, systems=list(loaded.model.systems))
    for name, system in loaded.model.systems.items():
        checked, issues = check_system(name, system, loaded.smap)
        if checked is not None:
            base.checked[name] = checked
        if issues:
            base.issues[name] = issues
    more = check_rule_sources(loaded.model, loaded.smap)
    if more:
        base.issues[""] = more
    return base


def rule_input(path: str) -> Input:
    """A rule base given to the report (.fis, .fll or YAML ``kind: fuzzy``): every system of it."""
    if not Path(path).is_file():
        raise no_such_file(path)
    return Input(path, "rules", rule_bases=[read_rule_base(path)])


def diagnoser_input(path: str) -> Input:
    """A diagnoser spec given to the report: the rule bases its ``fdes``/``fdeds`` sections run.

    Each rule file appears once, with the systems the diagnoser uses and how
    it wires their inputs and outputs.
    """
    import os

    from ..spec.document import load_spec

    loaded = load_spec(path, ("diagnoser",))
    spec = loaded.model
    folder = Path(path).parent
    bases: dict[str, RuleBase] = {}
    for kind in ("fdes", "fdeds"):
        sec = getattr(spec, kind)
        for k, rb in enumerate(sec.rules if sec is not None else []):
            file = str(folder / rb.file)
            key = os.path.realpath(file)
            if key not in bases:
                bases[key] = read_rule_base(file)
                bases[key].systems = []
            base = bases[key]
            if rb.system not in base.loaded.model.systems:
                from ..errors import Issue, SpecError, did_you_mean

                systems = base.loaded.model.systems
                raise SpecError([Issue("E804", f"rule spec '{file}' has no system '{rb.system}'"
                                               f"{did_you_mean(rb.system, systems)}; expected one of "
                                               f"{', '.join(repr(s) for s in systems)}",
                                       loaded.smap.span((kind, "rules", k, "system")))])
            if rb.system not in base.systems:
                base.systems.append(rb.system)
            base.uses.setdefault(rb.system, []).append(
                RuleUse(path, spec.name or Path(path).stem, kind, k + 1, dict(rb.inputs), dict(rb.outputs),
                        list(rb.reverse_labels)))
    if not bases:
        raise DataError("the diagnoser runs no rule base (no 'rules' in its 'fdes' or 'fdeds' section); "
                        "expected a diagnoser with rule bases, or give a rule file", path)
    return Input(path, "rules", document={"diagnoser": spec.name or Path(path).stem},
                 rule_bases=list(bases.values()))


def _monitor(path: str, meta: dict | None) -> Input:
    """A PCA monitor (kind: monitor, from 'fdd pca fit'); :func:`_yaml` has checked the file and its kind."""
    from ..detect.pca import model_from_spec
    from ..spec.monitor import load_monitor

    model = model_from_spec(load_monitor(path))
    doc = {"columns": list(model.columns), "lags": model.lags, "samples": model.samples,
           "components": model.components, "confidence": model.confidence, "t2_limit": model.t2_limit,
           "spe_limit": model.spe_limit, "spe_limit_method": model.spe_limit_method,
           "eigenvalues": [float(v) for v in model.eigenvalues]}
    return Input(path, "monitor", document=doc, sidecar=meta)

