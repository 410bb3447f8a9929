"""Spec documents: the ``fdd: 1`` header, the ``kind`` dispatch and ``load_spec``.

Each spec kind names the pydantic model that validates it; models are
imported lazily so that ``fdd --help`` stays fast.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from ..errors import Issue, SpecError, did_you_mean
from .base import SpecModel, validate
from .loader import SourceMap, load_file, load_yaml

FORMAT_VERSION = 1

#: spec kind -> "module:Model" (module relative to ``fddcli.spec``)
KINDS: dict[str, str] = {
    "fuzzy": "fuzzy:FuzzySpec",
    "des": "des:DesSpec",
    "fdes": "des:DesSpec",
    "fdeds": "des:DesSpec",
    "plant": "plant:PlantSpec",
    "monitor": "monitor:MonitorSpec",
    "observer": "observer:ObserverSpec",
    "diagnoser": "diagnoser:DiagnoserSpec",
}


#: files in other tools' formats: suffix -> (what the file is, the spec kind it can stand for)
FOREIGN: dict[str, tuple[str, str]] = {
    ".fis": ("a MATLAB Fuzzy Logic Toolbox rule base (.fis)", "fuzzy"),
    ".fll": ("a fuzzylite rule base (.fll)", "fuzzy"),
    ".gen": ("a libFAUDES automaton (.gen)", "des"),
    ".fsm": ("a UMDES automaton (.fsm)", "des"),
}
#: spec kind -> what a command that wants it asks for
WANTS: dict[str, str] = {
    "fuzzy": "a rule base (kind: fuzzy, .fis or .fll)",
    "des": "a DES spec (kind: des)", "fdes": "an FDES spec (kind: fdes)", "fdeds": "an FDEDS spec (kind: fdeds)",
    "plant": "a plant spec (kind: plant)", "monitor": "a PCA monitor (kind: monitor, from 'fdd pca fit')",
    "observer": "an observer (kind: observer, from 'fdd observer train')",
    "diagnoser": "a diagnoser spec (kind: diagnoser)",
}


def foreign_suffix(path: str | Path, text: str | None = None) -> str | None:
    """The foreign format of a file (``.fis``, ``.fll``, ``.gen``, ``.fsm``) by suffix, else by content."""
    suffix = Path(str(path)).suffix.lower()
    if suffix in FOREIGN:
        return suffix
    if text is None:
        return None
    head = text.lstrip("\ufeff \t\r\n")[:200]
    if head.startswith("[System]"):
        return ".fis"
    if head.startswith("Engine:"):
        return ".fll"
    if head.startswith("<Generator"):
        return ".gen"
    return None


def _wanted(allowed: tuple[str, ...]) -> str:
    parts = list(dict.fromkeys(WANTS.get(k, f"a {k} spec") for k in allowed))
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " or " + parts[-1]


def _foreign(path, name: str, text: str, suffix: str, expected: tuple[str, ...] | None) -> "Loaded":
    """Load a ``.fis``/``.fll`` rule base, or say what the file is and what the command wanted."""
    from ..errors import Span

    what, kind = FOREIGN[suffix]
    allowed = expected or tuple(sorted(KINDS))
    if kind == "fuzzy" and "fuzzy" in allowed:
        from ..rules.fis import read_fis
        from ..rules.fll import read_fll

        tree, smap = (read_fis if suffix == ".fis" else read_fll)(text, name)
        return load_tree(tree, smap, ("fuzzy",), text)
    if kind in allowed:
        msg = (f"'{name}' is {what}, which this command reads only as YAML; convert it first "
               f"('fdd des convert {name} -o {Path(name).stem}.yaml')")
    else:
        msg = f"'{name}' is {what}, but this command wants {_wanted(allowed)}"
    raise SpecError(Issue("E113", msg, Span(name, 1, 1)))


@dataclass(frozen=True)
class Loaded:
    """A validated spec with the source map needed to place later issues."""

    model: SpecModel
    smap: SourceMap
    file: str
    kind: str
    text: str = ""


def model_for(kind: str) -> type[SpecModel]:
    """The pydantic model class registered for ``kind``."""
    module, cls = KINDS[kind].split(":")
    return getattr(importlib.import_module(f"fddcli.spec.{module}"), cls)


def _header(tree, smap: SourceMap, expected: tuple[str, ...] | None) -> str:
    if not isinstance(tree, dict):
        raise SpecError(Issue("E110", "a spec must be a mapping starting with 'fdd: 1'", smap.span(())))
    if "fdd" not in tree:
        raise SpecError(Issue("E110", "missing format version: add 'fdd: 1' as the first key", smap.span(())))
    if tree["fdd"] != FORMAT_VERSION:
        raise SpecError(Issue(
            "E111", f"unsupported format version '{tree['fdd']}'; this fdd reads 'fdd: {FORMAT_VERSION}'",
            smap.span(("fdd",))))
    kind = tree.get("kind")
    if kind is None:
        exp = "', '".join(expected or sorted(KINDS))
        raise SpecError(Issue("E112", f"missing key 'kind'; expected one of '{exp}'", smap.span(())))
    allowed = expected or tuple(sorted(KINDS))
    if kind not in allowed:
        hint = did_you_mean(str(kind), allowed)
        exp = "' or '".join(allowed) if len(allowed) <= 2 else "', '".join(allowed)
        raise SpecError(Issue(
            "E112", f"spec kind '{kind}' is not accepted here{hint}; expected '{exp}'",
            smap.span(("kind",))))
    return kind


def load_tree(tree, smap: SourceMap, expected: tuple[str, ...] | None = None, text: str = "") -> Loaded:
    """Validate an already parsed document."""
    kind = _header(tree, smap, expected)
    model = validate(model_for(kind), tree, smap)
    return Loaded(model, smap, smap.file, kind, text)


def load_spec(path: str | Path, expected: tuple[str, ...] | None = None, display: str | None = None) -> Loaded:
    """Load, parse and validate a spec file; ``expected`` restricts its kind.

    A MATLAB ``.fis`` or fuzzylite ``.fll`` file (by suffix or content) is read
    as a ``kind: fuzzy`` spec wherever that kind is expected; given where
    another kind is expected, it (like a ``.gen``/``.fsm`` automaton) gets an
    error saying what the file is and what the command wanted (E113).
    """
    name = display or str(path)
    from .loader import read_text

    text = read_text(path, name)
    suffix = foreign_suffix(path, text)
    if suffix is not None:
        return _foreign(path, name, text, suffix, expected)
    tree, smap = load_yaml(text, name)
    return load_tree(tree, smap, expected, text)


def load_text(text: str, name: str, expected: tuple[str, ...] | None = None) -> Loaded:
    """Load a spec held in a string (tests, stdin)."""
    tree, smap = load_yaml(text, name)
    return load_tree(tree, smap, expected, text)


__all__ = ["FOREIGN", "FORMAT_VERSION", "KINDS", "WANTS", "foreign_suffix", "Loaded", "load_file", "load_spec", "load_text", "load_tree", "model_for"]
