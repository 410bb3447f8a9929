"""Schema of ``kind: fuzzy`` specs: fuzzy variables, membership functions, rule sets.

A spec holds one or more named rule sets (``systems``); each declares its
inference methods (MATLAB Fuzzy Logic Toolbox semantics by default), its
input and output variables with ordered, labelled terms (the order gives the
1-based index used by the native rule notation) and its rules as text in any
notation the rule parser reads.
"""
from __future__ import annotations

import math
import re
from typing import Literal

from pydantic import Field, field_validator, model_validator

from .base import SpecModel

IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")

#: number of parameters of each membership-function shape (MATLAB's order)
MF_PARAMS: dict[str, int] = {
    "trimf": 3, "trapmf": 4, "gaussmf": 2, "gauss2mf": 4, "gbellmf": 3, "sigmf": 2,
    "dsigmf": 4, "psigmf": 4, "zmf": 2, "smf": 2, "pimf": 4, "constant": 1,
}
#: Sugeno output shapes (``linear`` takes one coefficient per input plus a constant)
SUGENO_SHAPES = ("constant", "linear")
MfShape = Literal["trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
                  "psigmf", "zmf", "smf", "pimf", "constant", "linear"]


def _ident(v: str, what: str) -> str:
    if not IDENT.match(v):
        raise ValueError(f"{what} '{v}' is not a valid name; expected letters, digits and '_', "
                         "not starting with a digit")
    return v


def _nondecreasing(p: list[float], names: str) -> bool:
    return all(a <= b for a, b in zip(p, p[1:]))


class Term(SpecModel):
    """A labelled term of a variable: its membership function and parameters."""

    name: str
    mf: MfShape
    params: list[float]

    @field_validator("name")
    @classmethod
    def _name(cls, v: str) -> str:
        return _ident(v, "term name")

    @model_validator(mode="after")
    def _check_params(self) -> Term:
        p = self.params
        if any(not math.isfinite(x) for x in p):
            raise ValueError(f"term '{self.name}': parameters must be finite numbers")
        n = MF_PARAMS.get(self.mf)
        if n is not None and len(p) != n:
            raise ValueError(f"term '{self.name}': {self.mf} takes {n} parameter{'s' if n > 1 else ''}, "
                             f"but found {len(p)}")
        if self.mf == "linear" and not p:
            raise ValueError(f"term '{self.name}': linear takes one coefficient per input and a constant")
        shape, name = self.mf, self.name
        if shape == "trimf" and not _nondecreasing(p, "a b c"):
            raise ValueError(f"term '{name}': trimf needs a <= b <= c, but found {_fmt(p)}")
        if shape == "trapmf" and not _nondecreasing(p, "a b c d"):
            raise ValueError(f"term '{name}': trapmf needs a <= b <= c <= d, but found {_fmt(p)}")
        if shape == "pimf" and not (p[0] <= p[1] and p[2] <= p[3] and p[0] < p[3]):
            raise ValueError(f"term '{name}': pimf needs a <= b, c <= d and a < d, but found {_fmt(p)}")
        if shape == "gaussmf" and not p[0] > 0:
            raise ValueError(f"term '{name}': gaussmf needs sigma > 0, but found {_fmt(p)}")
        if shape == "gauss2mf" and not (p[0] > 0 and p[2] > 0):
            raise ValueError(f"term '{name}': gauss2mf needs sigma1 > 0 and sigma2 > 0, but found {_fmt(p)}")
        if shape == "gbellmf" and p[0] == 0:
            raise ValueError(f"term '{name}': gbellmf needs a != 0, but found {_fmt(p)}")
        if shape in ("zmf", "smf") and not p[0] < p[1]:
            raise ValueError(f"term '{name}': {shape} needs a < b, but found {_fmt(p)}")
        return self


def _fmt(p: list[float]) -> str:
    return "'[" + ", ".join(f"{x:g}" for x in p) + "]'"


class Variable(SpecModel):
    """An input or output variable: a name, a range and ordered terms."""

    name: str
    range: tuple[float, float]
    terms: list[Term] = Field(min_length=1)
    description: str | None = None

    @field_validator("name")
    @classmethod
    def _name(cls, v: str) -> str:
        return _ident(v, "variable name")

    @model_validator(mode="after")
    def _check(self) -> Variable:
        lo, hi = self.range
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"variable '{self.name}': range needs two finite numbers lo < hi, "
                             f"but found '[{lo:g}, {hi:g}]'")
        names = [t.name for t in self.terms]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"variable '{self.name}': term '{dup[0]}' is declared twice")
        return self

    def term_names(self) -> list[str]:
        return [t.name for t in self.terms]


class System(SpecModel):
    """One rule set with its inference methods (defaults: MATLAB's Mamdani)."""

    type: Literal["mamdani", "sugeno"] = "mamdani"
    and_method: Literal["min", "prod"] = Field("min", alias="and")
    or_method: Literal["max", "probor"] = Field("max", alias="or")
    implication: Literal["min", "prod"] = "min"
    aggregation: Literal["max", "sum", "probor"] = "max"
    defuzzification: Literal["centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum"] = "centroid"
    resolution: int = Field(101, ge=2, le=1_000_001)
    notation: Literal["auto", "native", "appendix_a", "readable"] = "auto"
    description: str | None = None
    inputs: list[Variable] = Field(min_length=1)
    outputs: list[Variable] = Field(min_length=1)
    rules: list[str] | str
    missing_rules: list[int] = []
    notes: str | None = None

    model_config = SpecModel.model_config | {"populate_by_name": True}

    @model_validator(mode="after")
    def _check(self) -> System:
        names = [v.name for v in self.inputs + self.outputs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"variable '{dup[0]}' is declared twice")
        if self.type == "mamdani" and self.defuzzification in ("wtaver", "wtsum"):
            raise ValueError(f"defuzzification '{self.defuzzification}' is for sugeno systems; "
                             "expected centroid, bisector, mom, som or lom")
        if self.type == "sugeno" and self.defuzzification not in ("wtaver", "wtsum"):
            raise ValueError(f"a sugeno system needs defuzzification 'wtaver' or 'wtsum', "
                             f"but found '{self.defuzzification}'")
        for var in self.outputs:
            for t in var.terms:
                sugeno_shape = t.mf in SUGENO_SHAPES
                if self.type == "sugeno" and not sugeno_shape:
                    raise ValueError(f"output '{var.name}' term '{t.name}': a sugeno output term must be "
                                     f"constant or linear, but found '{t.mf}'")
                if self.type == "mamdani" and sugeno_shape:
                    raise ValueError(f"output '{var.name}' term '{t.name}': '{t.mf}' is a sugeno output "
                                     "shape; set 'type: sugeno' or use a membership function")
                if t.mf == "linear" and len(t.params) != len(self.inputs) + 1:
                    raise ValueError(f"output '{var.name}' term '{t.name}': linear needs "
                                     f"{len(self.inputs) + 1} coefficients (one per input and a constant), "
                                     f"but found {len(t.params)}")
        for var in self.inputs:
            for t in var.terms:
                if t.mf in SUGENO_SHAPES:
                    raise ValueError(f"input '{var.name}' term '{t.name}': '{t.mf}' is only allowed "
                                     "for sugeno outputs")
        return self


class InputSource(SpecModel):
    """Where a rule input (or a diagnoser's event source) reads its value from a residual table.

    ``column`` reads one column; ``columns`` with ``combine`` builds the value
    from several (e.g. the stator-current residual as the RMS of the three
    phase residuals).  The value is divided by ``nominal`` and clipped to
    [-1, 1] (section 6.2.1: residuals 'normalized with respect to the nominal
    motor variables'); ``magnitude`` takes its absolute value.
    """

    name: str
    column: str | None = None
    columns: list[str] | None = Field(None, min_length=1)
    combine: Literal["rms", "mean", "max_abs"] = "rms"
    nominal: float = 1.0
    magnitude: bool = False
    description: str | None = None


class RuleSource(InputSource):
    """A rule-spec binding: an input variable (``name``) of the ``systems`` listed (default: all)."""

    systems: list[str] | None = Field(None, min_length=1)


class Place(SpecModel):
    """A diagnoser place (Table 6.4) with its initial degree and alarm threshold."""

    name: str
    initial: float = 0.0
    threshold: float | None = None
    description: str | None = None
    #: the plant faults this place stands for, so a report can compare a diagnosis with a simulation
    faults: list[str] = []


class FuzzySpec(SpecModel):
    """A ``kind: fuzzy`` spec: named rule sets (``--system`` picks one).

    ``sources`` and ``places`` (optional) say how the rule base runs as a
    diagnoser (``fdd diagnose --rules``), in the syntax of a diagnoser spec:
    which residual columns each input variable reads, with what nominal value
    (so that it runs directly on the output of ``fdd residuals``), and each
    place's initial degree and alarm threshold.
    """

    fdd: Literal[1]
    kind: Literal["fuzzy"]
    name: str | None = None
    description: str | None = None
    source: str | None = None
    systems: dict[str, System] = Field(min_length=1)
    sources: list[RuleSource] = []
    places: list[Place] = []
