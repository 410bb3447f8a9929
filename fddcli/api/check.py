"""``fdd check``: any file fdd reads, validated by its content as the command that reads it would.

:func:`check_file` runs the same loading, validation and semantic checks as
the command that would use the file (``fdd rules check`` for rule bases,
``fdd plant check`` for plants, ``fdd des run`` for automata, ``fdd diagnose``
for diagnosers, ``fdd detect`` for monitors) and collects every issue it
finds, so one call answers "would fdd accept this file, and if not, where".
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DataError, ExitCode, FddError, Issue, SpecError, Span
from ..files import sniff

#: the code of an issue found by a reader that reports data errors (.gen, .fsm)
DATA_CODE = "E900"


@dataclass(frozen=True)
class FileCheck:
    """The verdict on one file: its kind, whether fdd accepts it, and every issue found."""

    path: str
    kind: str | None
    issues: tuple[Issue, ...] = field(default_factory=tuple)
    summary: str = ""

    @property
    def valid(self) -> bool:
        """True when no issue is an error (warnings do not make a file invalid)."""
        return not any(i.severity == "error" for i in self.issues)

    def to_dict(self) -> dict:
        return {"path": self.path, "kind": self.kind, "valid": self.valid, "summary": self.summary,
                "issues": [i.as_dict() for i in self.issues]}


def _head(path: str) -> str:
    try:
        with open(path, "rb") as f:
            return f.read(4096).decode("utf-8", "replace")
    except OSError:
        return ""


def _summary_fuzzy(loaded, checked) -> str:
    parts = []
    for name, system in loaded.model.systems.items():
        n = len(checked[name].rules) if name in checked else 0
        parts.append(f"{name}: {len(system.inputs)} inputs, {len(system.outputs)} outputs, {n} rules")
    return "; ".join(parts)


def _check_fuzzy(path: str, fmt: str | None = None) -> str:
    from ..compile.check import check_fuzzy, load_fuzzy

    loaded = load_fuzzy(path, fmt=fmt)
    return _summary_fuzzy(loaded, check_fuzzy(loaded))


def _check_automaton(auto) -> str:
    return f"{auto.n_places} states, {auto.n_events} events"


def _check_yaml_kind(path: str, kind: str) -> str:
    if kind == "fuzzy":
        return _check_fuzzy(path)
    if kind == "plant":
        from ..plants import load_plant

        plant = load_plant(path)
        return (f"plant '{plant.name}': {len(plant.states)} states, {len(plant.inputs)} inputs, "
                f"{len(plant.outputs)} outputs, {len(plant.scenarios)} scenarios")
    if kind in ("des", "fdes", "fdeds"):
        from ..des.model import load_model

        auto = load_model(path)
        # the model's own 'name:'; a spec without one is named by its file (the loader's fallback)
        name = auto.name if auto.name != str(path) else Path(path).stem
        return f"{kind} '{name}': " + _check_automaton(auto)
    if kind == "diagnoser":
        from ..diagnose.build import build
        from ..spec.document import load_spec

        diag = build(load_spec(path, ("diagnoser",)))
        return f"diagnoser '{diag.name}'"
    if kind == "monitor":
        from ..spec.monitor import load_monitor

        mon = load_monitor(path)
        return f"monitor: {len(mon.columns)} columns, {mon.components} components"
    # observer files name the plant they belong to only through the command line: the schema is checked
    from ..spec.document import load_spec

    load_spec(path, (kind,))
    return kind


def _yaml_kind(path: str) -> str | None:
    """The ``kind`` of a YAML spec (None when the file has none; the loader then reports it)."""
    from ..spec.loader import load_file

    tree, _ = load_file(path)
    kind = tree.get("kind") if isinstance(tree, dict) else None
    return kind if isinstance(kind, str) else None


def _data_issue(exc: DataError, path: str) -> Issue:
    row = exc.row if exc.row is not None else 1
    col = getattr(exc, "col", None) or 1
    return Issue(DATA_CODE, exc.message, Span(exc.file or path, row, col))


def check_file(path: str) -> FileCheck:
    """Check one file as the command that reads it would; never raises for a bad file.

    Parameters
    ----------
    path : str
        A YAML spec of any kind, a MATLAB ``.fis``, a fuzzylite ``.fll``, a
        libFAUDES ``.gen`` or a UMDES ``.fsm`` file; the format is taken from
        the extension, else from the first line, else YAML.

    Returns
    -------
    FileCheck
        The kind recognised and every issue (spec issues with their codes and
        positions; reader errors of ``.gen``/``.fsm`` files as code E900).
    """
    from ..spec.document import KINDS

    kind = sniff(path, _head(path))
    try:
        if kind in ("fis", "fll"):
            summary = _check_fuzzy(path, kind)
        elif kind in ("gen", "fsm"):
            from ..des.formats import read_fsm, read_gen

            summary = _check_automaton((read_gen if kind == "gen" else read_fsm)(path))
        else:
            kind = _yaml_kind(path)
            if kind not in KINDS:
                from ..spec.document import load_spec

                load_spec(path)  # reports the missing or unknown kind at its position
            summary = _check_yaml_kind(path, kind)
    except SpecError as exc:
        return FileCheck(path, kind, tuple(exc.issues))
    except DataError as exc:
        return FileCheck(path, kind, (_data_issue(exc, path),))
    except FddError as exc:
        return FileCheck(path, kind, (Issue(DATA_CODE, re.sub(r"^error: ", "", exc.render()), Span(path, 1, 1)),))
    return FileCheck(path, kind, (), summary)


def check_files(paths) -> list:
    """One :class:`FileCheck` per path, in order; never raises for a bad file."""
    return [check_file(path) for path in paths]


def check_status(checks) -> ExitCode:
    """How ``fdd check`` exits on ``checks``: SPEC (3) when a spec has an error, DATA (4) when only a
    file read as data (.gen, .fsm) has one, OK (0) when every file is valid."""
    bad = [i for c in checks for i in c.issues if i.severity == "error"]
    if any(i.code != DATA_CODE for i in bad):
        return ExitCode.SPEC
    return ExitCode.DATA if bad else ExitCode.OK
