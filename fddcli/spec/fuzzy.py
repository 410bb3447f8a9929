"""Schema of ``kind: fuzzy`` specs: fuzzy variables, membership functions, rule sets.

A spec holds one or more named rule sets (``systems``); each declares its
inference methods (MATLAB Fuzzy Logic Toolbox semantics by default), its
input and output variables with ordered, labelled terms (the order gives the
1-based index used by the native rule notation) and its rules as text in any
notation the rule parser reads.

``semantics: fuzzylite`` evaluates a system as fuzzylite 8 does (docs/engine.md
lists every difference): it admits fuzzylite's whole vocabulary — the terms
of :data:`FL_SHAPES` and term heights, every t-norm and s-norm of
:data:`FL_TNORMS`/:data:`FL_SNORMS`, the activation methods, per-output
aggregation, defuzzifier, default and lock flags, and several rule
``blocks`` in fuzzylite's rule language (:mod:`fddcli.rules.fltree`).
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
#: fuzzylite terms with no MATLAB shape (parameters in fuzzylite's order; ``discrete`` takes
#: ``x1 y1 x2 y2 ...``, ``function`` an ``expression`` in fdd's expression language)
FL_SHAPES = ("ramp", "rectangle", "cosine", "concave", "spike", "arc", "binary", "semiellipse",
             "discrete", "function")
MF_PARAMS.update({s: 2 for s in FL_SHAPES[:8]} | {"function": 0})
MfShape = Literal["trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
                  "psigmf", "zmf", "smf", "pimf", "constant", "linear", "ramp", "rectangle", "cosine",
                  "concave", "spike", "arc", "binary", "semiellipse", "discrete", "function"]
#: fuzzylite's t-norms and s-norms (``min``/``prod``/``max``/``probor``/``sum`` are MATLAB's names too)
FL_TNORMS = ("min", "prod", "bounded_difference", "drastic_product", "einstein_product", "hamacher_product",
             "nilpotent_minimum")
FL_SNORMS = ("max", "probor", "bounded_sum", "drastic_sum", "einstein_sum", "hamacher_sum", "nilpotent_maximum",
             "normalized_sum", "sum")
TNorm = Literal["min", "prod", "bounded_difference", "drastic_product", "einstein_product", "hamacher_product",
                "nilpotent_minimum", "none"]
SNorm = Literal["max", "probor", "bounded_sum", "drastic_sum", "einstein_sum", "hamacher_sum",
                "nilpotent_maximum", "normalized_sum", "sum", "none"]
Defuzz = Literal["centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum"]
#: fuzzylite activation methods and their parameters (``first 2 0.1``, ``threshold >= 0.5``)
ACTIVATION = re.compile(r"(general|proportional)$|(first|last) +([0-9]+)( +\S+)?$|(highest|lowest)( +[0-9]+)?$"
                        r"|threshold +(<|<=|==|!=|>=|>) +(\S+)$")


def _ident(v: str, what: str) -> str:
    if not IDENT.match(v):
        raise ValueError(f"{what} '{v}' is not a valid name; expected letters, digits and '_', "
                         "not starting with a digit")
    return v


#: what each shape's parameters must satisfy, and how a message says it
_SHAPE_RULES = {
    "trimf": (lambda p: p[0] <= p[1] <= p[2], "a <= b <= c"),
    "trapmf": (lambda p: p[0] <= p[1] <= p[2] <= p[3], "a <= b <= c <= d"),
    "pimf": (lambda p: p[0] <= p[1] and p[2] <= p[3] and p[0] < p[3], "a <= b, c <= d and a < d"),
    "gaussmf": (lambda p: p[0] > 0, "sigma > 0"),
    "gauss2mf": (lambda p: p[0] > 0 and p[2] > 0, "sigma1 > 0 and sigma2 > 0"),
    "gbellmf": (lambda p: p[0] != 0, "a != 0"),
    "zmf": (lambda p: p[0] < p[1], "a < b"),
    "smf": (lambda p: p[0] < p[1], "a < b"),
}


class Term(SpecModel):
    """A labelled term of a variable: its membership function and parameters."""

    name: str
    mf: MfShape
    params: list[float] = []
    height: float = 1.0
    expression: str | None = None

    @field_validator("name")
    @classmethod
    def _name(cls, v: str) -> str:
        return _ident(v, "term name")

    @model_validator(mode="after")
    def _check_params(self) -> Term:
        p = self.params
        if any(math.isnan(x) for x in p):
            raise ValueError(f"term '{self.name}': parameters must be finite numbers")
        n = MF_PARAMS.get(self.mf)
        if self.mf == "function" and not self.expression:
            raise ValueError(f"term '{self.name}': a function term needs an 'expression'")
        if self.expression is not None and self.mf != "function":
            raise ValueError(f"term '{self.name}': only a function term takes an 'expression'")
        if self.mf == "discrete" and (len(p) < 2 or len(p) % 2):
            raise ValueError(f"term '{self.name}': discrete takes pairs 'x1 y1 x2 y2 ...', but found "
                             f"{len(p)} number{'s' if len(p) != 1 else ''}")
        if not math.isfinite(self.height):
            raise ValueError(f"term '{self.name}': the height must be a finite number")
        if n is not None and len(p) != n:
            raise ValueError(f"term '{self.name}': {self.mf} takes {n} parameter{'s' if n > 1 else ''}, "
                             f"but found {len(p)}")
        if self.mf == "linear" and not p:
            raise ValueError(f"term '{self.name}': linear takes one coefficient per input and a constant")
        ok, needs = _SHAPE_RULES.get(self.mf, (None, ""))
        if ok is not None and not ok(p):
            raise ValueError(f"term '{self.name}': {self.mf} needs {needs}, but found {_fmt(p)}")
        return self


def _fmt(p: list[float]) -> str:
    return "'[" + ", ".join(f"{x:g}" for x in p) + "]'"


class Variable(SpecModel):
    """An input or output variable: a name, a range and ordered terms."""

    name: str
    range: tuple[float, float]
    terms: list[Term]
    description: str | None = None
    unit: str | None = None
    # fuzzylite semantics only (docs/engine.md): flags and the per-output inference settings
    enabled: bool = True
    lock_range: bool = Field(False, alias="lock-range")
    lock_previous: bool = Field(False, alias="lock-previous")
    default: float | None = None
    aggregation: SNorm | None = None
    defuzzification: Defuzz | None = None
    resolution: int | None = Field(None, ge=1, le=1_000_001)
    weighted: Literal["automatic", "takagi_sugeno", "tsukamoto"] | None = None

    model_config = SpecModel.model_config | {"populate_by_name": True}

    @field_validator("name")
    @classmethod
    def _name(cls, v: str) -> str:
        return _ident(v, "variable name")

    @model_validator(mode="after")
    def _check(self) -> Variable:
        lo, hi = self.range
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise ValueError(f"variable '{self.name}': range needs two finite numbers lo < hi, "
                             f"but found '[{lo:g}, {hi:g}]'")
        return self

    def term_names(self) -> list[str]:
        return [t.name for t in self.terms]


class System(SpecModel):
    """One rule set with its inference methods (defaults: MATLAB's Mamdani)."""

    semantics: Literal["matlab", "fuzzylite"] = "matlab"
    type: Literal["mamdani", "sugeno"] = "mamdani"
    and_method: TNorm = Field("min", alias="and")
    or_method: SNorm = Field("max", alias="or")
    implication: TNorm = "min"
    activation: str = "general"
    aggregation: SNorm = "max"
    defuzzification: Defuzz = "centroid"
    resolution: int = Field(101, ge=1, le=1_000_001)
    notation: Literal["auto", "native", "appendix_a", "readable"] = "auto"
    description: str | None = None
    inputs: list[Variable] = Field(min_length=1)
    outputs: list[Variable] = Field(min_length=1)
    rules: list[str] | str = []
    blocks: list[RuleBlock] = []
    missing_rules: list[int] = []
    notes: str | None = None

    model_config = SpecModel.model_config | {"populate_by_name": True}

    @model_validator(mode="after")
    def _check(self) -> System:
        names = [v.name for v in self.inputs + self.outputs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"variable '{dup[0]}' is declared twice")
        if self.semantics == "fuzzylite":
            return self._check_fuzzylite()
        return self._check_matlab()

    def fl_blocks(self) -> list[tuple[RuleBlock, tuple]]:
        """fuzzylite semantics: the rule blocks with the tree path of each one's rules.

        A system with ``rules`` and no ``blocks`` is one block with the
        system's operators and activation.
        """
        if self.blocks:
            return [(b, ("blocks", k, "rules")) for k, b in enumerate(self.blocks)]
        rules = [self.rules] if isinstance(self.rules, str) else list(self.rules)
        block = RuleBlock(**{"and": self.and_method, "or": self.or_method, "implication": self.implication,
                             "activation": self.activation, "rules": rules})
        return [(block, ("rules",))]

    def fl_output(self, var: Variable) -> tuple[str, str, int, str]:
        """fuzzylite semantics: an output's (aggregation, defuzzification, resolution, weighted type).

        A variable's own setting wins over the system's; the resolution
        defaults to fuzzylite's 1000 unless the system sets one.
        """
        agg = var.aggregation if var.aggregation is not None else self.aggregation
        defuzz = var.defuzzification if var.defuzzification is not None else self.defuzzification
        if var.resolution is not None:
            res = var.resolution
        else:
            res = self.resolution if "resolution" in self.model_fields_set else 1000
        return agg, defuzz, res, var.weighted or "automatic"

    def _check_fuzzylite(self) -> System:
        if self.blocks and self.rules:
            raise ValueError("give the rules either as 'rules' or as 'blocks', not both")
        if not ACTIVATION.match(self.activation):
            raise ValueError(_bad_activation(self.activation))
        for var in self.inputs:
            for key in ("aggregation", "defuzzification", "resolution", "weighted", "default"):
                if getattr(var, key) is not None:
                    raise ValueError(f"input '{var.name}': '{key}' is an output setting")
            if var.lock_previous:
                raise ValueError(f"input '{var.name}': 'lock-previous' is an output setting")
        for var in self.outputs:
            if var.default is not None and math.isinf(var.default):
                raise ValueError(f"output '{var.name}': the default must be a finite number or absent (nan)")
        return self

    def _check_matlab(self) -> System:
        if self.blocks:
            raise ValueError("rule 'blocks' need 'semantics: fuzzylite'; a MATLAB system has one rule list")
        for key, value, allowed in (("and", self.and_method, ("min", "prod")), ("or", self.or_method, ("max", "probor")),
                                    ("implication", self.implication, ("min", "prod")),
                                    ("aggregation", self.aggregation, ("max", "sum", "probor"))):
            if value not in allowed:
                raise ValueError(f"'{key}: {value}' is a fuzzylite operator; expected "
                                 f"{' or '.join(repr(a) for a in allowed)}, or set 'semantics: fuzzylite'")
        if self.activation != "general":
            raise ValueError(f"'activation: {self.activation}' needs 'semantics: fuzzylite'")
        if self.resolution < 2:
            raise ValueError(f"'resolution' must be at least 2 with MATLAB semantics, but found {self.resolution}")
        for var in self.inputs + self.outputs:
            lo, hi = var.range
            if not lo < hi:
                raise ValueError(f"variable '{var.name}': range needs two finite numbers lo < hi, "
                                 f"but found '[{lo:g}, {hi:g}]'")
            if not var.terms:
                raise ValueError(f"variable '{var.name}' has no terms; a MATLAB variable needs at least one")
            names = var.term_names()
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:  # fuzzylite allows it (rules then name the last term of that name)
                raise ValueError(f"variable '{var.name}': term '{dup[0]}' is declared twice")
            for t in var.terms:
                if any(math.isinf(x) for x in t.params):
                    raise ValueError(f"term '{t.name}': parameters must be finite numbers")
            extra = [k for k in ("aggregation", "defuzzification", "resolution", "weighted", "default")
                     if getattr(var, k) is not None]
            extra += [k for k in ("lock_range", "lock_previous") if getattr(var, k)]
            if extra or not var.enabled:
                key = extra[0].replace("_", "-") if extra else "enabled"
                raise ValueError(f"variable '{var.name}': '{key}' needs 'semantics: fuzzylite'")
            for t in var.terms:
                if t.mf in FL_SHAPES or t.height != 1.0:
                    what = f"'{t.mf}'" if t.mf in FL_SHAPES else "a height other than 1"
                    raise ValueError(f"term '{t.name}' of '{var.name}': {what} is fuzzylite's; set "
                                     "'semantics: fuzzylite'")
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


def _bad_activation(value: str) -> str:
    return (f"activation '{value}' is not one of fuzzylite's; expected 'general', 'proportional', "
            "'first N [THRESHOLD]', 'last N [THRESHOLD]', 'highest [N]', 'lowest [N]' or 'threshold OP VALUE'")


class RuleBlock(SpecModel):
    """A fuzzylite rule block: its operators, activation method and rules (``semantics: fuzzylite``)."""

    name: str = ""
    description: str | None = None
    enabled: bool = True
    and_method: TNorm = Field("none", alias="and")
    or_method: SNorm = Field("none", alias="or")
    implication: TNorm = "none"
    activation: str = "general"
    rules: list[str] = []

    model_config = SpecModel.model_config | {"populate_by_name": True}

    @field_validator("activation")
    @classmethod
    def _activation(cls, v: str) -> str:
        if not ACTIVATION.match(v):
            raise ValueError(_bad_activation(v))
        return v


System.model_rebuild()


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
