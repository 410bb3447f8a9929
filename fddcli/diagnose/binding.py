"""How a diagnoser's sources read residual columns (section 6.2.1).

One binding reads one column, or combines several (``rms``, ``mean``,
``max_abs``), divides the value by its nominal value, clips it to [-1, 1]
and may take its magnitude: the residuals are "normalized with respect to
the nominal motor variables and it takes any value between -1 and 1"
(6.2.1).  The same binding serves a ``kind: diagnoser`` spec's ``sources``,
a ``kind: fuzzy`` spec's ``sources`` (rule inputs bound to the columns that
``fdd residuals`` writes) and ``--bind INPUT=COLUMN[:SCALE]``.

A source may have several bindings tried in order: the first whose columns
are all in the table is used (a rule input reads a column named after it as
is, else its declared binding, else ``r.<name>``).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import DataError, Named, UsageError, did_you_mean

@dataclass(frozen=True)
class ColumnBinding:
    """Columns, their combination, the nominal value and the magnitude flag of one source."""

    columns: tuple[str, ...]
    combine: str | None = None  # None: the single column as is
    nominal: float = 1.0
    magnitude: bool = False

    def describe(self) -> str:
        """``rms(r.ia, r.ib, r.ic) / 0.17``-style text for messages."""
        body = self.columns[0] if self.combine is None else f"{self.combine}({', '.join(self.columns)})"
        if self.magnitude:
            body = f"|{body}|"
        return body if self.nominal == 1.0 else f"{body} / {self.nominal:g}"


def from_source(src) -> ColumnBinding:
    """The binding of a spec source (:class:`fddcli.spec.fuzzy.InputSource` or a subclass)."""
    if src.columns:
        return ColumnBinding(tuple(src.columns), src.combine, float(src.nominal), bool(src.magnitude))
    return ColumnBinding((src.column or src.name,), None, float(src.nominal), bool(src.magnitude))


_BIND = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^:]+?)\s*(?::\s*([^:]+?)\s*)?$")


def _named(text: str) -> Named:
    """A message naming the ``binds`` parameter (``--bind`` on the command line)."""
    return Named(text, "binds", flags={"binds": "--bind"})


def parse_bind(text: str) -> tuple[str, tuple[str, ...], float | None]:
    """Parse ``INPUT=COLUMN[:SCALE]`` (``COLUMN`` may be ``c1,c2,c3``, combined).

    Returns
    -------
    (input, columns, scale or None)

    Raises
    ------
    UsageError
        When the text does not have that shape or the scale is not a positive number.
    """
    m = _BIND.match(text)
    if not m:
        raise UsageError(_named(f"{{binds}} expects INPUT=COLUMN[:SCALE] (e.g. 'speed_residual=r.speed:0.2'), "
                                f"but found '{text}'"))
    name, cols, scale = m.group(1), tuple(c.strip() for c in m.group(2).split(",")), m.group(3)
    if not all(cols):
        raise UsageError(_named(f"{{binds}} '{text}': empty column name"))
    value = None
    if scale is not None:
        try:
            value = float(scale)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value > 0):
            raise UsageError(_named(f"{{binds}} '{text}': the scale must be a positive number, but found '{scale}'"))
    return name, cols, value


def apply_binds(names: tuple[str, ...], declared: list[ColumnBinding | None], binds: list[str] | None,
                magnitude_default=lambda name: False) -> dict[int, ColumnBinding]:
    """The ``--bind`` bindings by source index (each replaces every binding of its source).

    ``declared`` is each source's binding from the spec (None: none declared);
    a ``--bind`` keeps its combine and magnitude flag and replaces the columns
    (and the nominal value when a scale is given); without a declared binding, several columns
    combine by ``rms`` and ``magnitude_default(name)`` decides the magnitude flag.

    Raises
    ------
    UsageError
        For a malformed ``--bind`` or one naming no source.
    """
    out: dict[int, ColumnBinding] = {}
    for text in binds or ():
        name, cols, scale = parse_bind(text)
        if name not in names:
            raise UsageError(_named(f"{{binds}} '{text}': no input or source '{name}'{did_you_mean(name, names)}; "
                                    f"expected one of {', '.join(repr(n) for n in names)}"))
        k, base = names.index(name), declared[names.index(name)]
        out[k] = ColumnBinding(cols, None if len(cols) == 1 else (base.combine if base and base.combine else "rms"),
                               scale if scale is not None else (base.nominal if base else 1.0),
                               base.magnitude if base else magnitude_default(name))
    return out


def read_sources(names: tuple[str, ...], reads: tuple[tuple[ColumnBinding, ...], ...], table,
                 owner: str, hint=None) -> np.ndarray:
    """Normalised source values (T, S) from a table (section 6.2.1).

    Each source uses the first of its bindings whose columns are all in the
    table.  Exit 4 naming, once, every missing column and the columns found,
    followed by ``hint(sources)`` (a callable given the sources that found no
    column, returning what to do; called only then).
    """
    have = set(table.columns)
    chosen, missing, lacking = [], [], []
    for name, alts in zip(names, reads):
        b = next((b for b in alts if all(c in have for c in b.columns)), None)
        if b is None:
            want = next((a.columns for a in alts if any(c in have for c in a.columns)), alts[0].columns)
            missing += [c for c in want if c not in have and c not in missing]
            lacking.append(name)
        chosen.append(b)
    if missing:
        raise DataError(f"missing residual column{'s' if len(missing) > 1 else ''} "
                        f"{', '.join(repr(m) for m in missing)} that {owner} reads; "
                        f"the file has {', '.join(repr(c) for c in table.columns)}"
                        f"{hint(lacking) if hint else ''}", table.file, 1)
    out = np.empty((table.data.shape[0], len(chosen)))
    for k, b in enumerate(chosen):
        block = table.data[:, [table.columns.index(c) for c in b.columns]]
        if b.combine == "rms":
            v = np.sqrt(np.mean(block * block, axis=1))
        elif b.combine == "mean":
            v = block.mean(axis=1)
        elif b.combine == "max_abs":
            v = np.abs(block).max(axis=1)
        else:
            v = block[:, 0]
        out[:, k] = v
    from .events import normalise

    return normalise(out, np.asarray([b.nominal for b in chosen]), np.asarray([b.magnitude for b in chosen]))


def mapping_diagnosers(rule_file: str) -> list[str]:
    """Diagnoser specs beside ``rule_file`` whose rule bases name it (for a missing-column hint).

    Reads text only (no YAML parsing): a ``kind: diagnoser`` file that
    mentions the rule file's name.
    """
    path = Path(rule_file)
    if rule_file in ("-", "<stdin>") or not path.parent.is_dir():
        return []
    found = []
    for p in (p for p in sorted(path.parent.glob("*.y*ml")) if p.name != path.name):
        try:
            text = p.read_text(encoding="utf-8", errors="replace")[:200_000]
        except OSError:
            continue
        if re.search(r"^kind:\s*diagnoser\s*$", text, re.M) and re.search(
                rf"file:\s*['\"]?{re.escape(path.name)}\b", text):
            found.append(str(p))
    return found


def rule_hint(rule_file: str, inputs: list[str]) -> str:
    """What to do when a rule base's inputs find no column: bind them, or run a diagnoser that maps them."""
    example = f"--bind {inputs[0]}=COLUMN[:SCALE]" if inputs else "--bind INPUT=COLUMN[:SCALE]"
    text = f"; bind the inputs to columns in the spec's 'sources' section or with {example}"
    diags = mapping_diagnosers(rule_file)
    if diags:
        text += f", or run the diagnoser that maps them ('fdd diagnose --rules {diags[0]}')"
    return text


__all__ = ["ColumnBinding", "apply_binds", "from_source", "mapping_diagnosers", "parse_bind", "read_sources",
           "rule_hint"]
