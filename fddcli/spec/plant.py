"""Schema of ``kind: plant`` specs: a plant, its fault models and its scenarios.

A plant is one of three types (``type``):

* ``ode`` — state equations and outputs as expressions over declared states,
  inputs, parameters and component faults (the safe language of
  :mod:`fddcli.expr`);
* ``state_space`` — matrices A, B, C, D (continuous, or discrete with ``dt``);
* ``network`` — a static gas network: nodes, pipes with the Weymouth flow law,
  consumers (section 3.6).

Only the shape of the document is checked here; names, expressions, matrix
shapes and cross references are checked by :func:`fddcli.plants.build.build`,
which reports E6xx issues at their positions.
"""
from __future__ import annotations

import math
from typing import Literal, Union

from pydantic import Field, field_validator

from .base import SpecModel

class StateDecl(SpecModel):
    """A state: its initial value, unit and optional limits (levels clamped at a tank's height)."""

    initial: float = 0.0
    unit: str = ""
    min: float | None = None
    max: float | None = None
    description: str = ""


class InputDecl(SpecModel):
    """An input: its nominal (default) value and unit."""

    nominal: float = 0.0
    unit: str = ""
    min: float | None = None
    max: float | None = None
    description: str = ""


class OutputDecl(SpecModel):
    """An output: its expression (ode) and the nominal value residuals are normalised by."""

    expr: str | None = None
    unit: str = ""
    nominal: float | None = None
    measured: bool = True
    description: str = ""


class Matrices(SpecModel):
    """State-space matrices (rows of numbers); ``dt`` makes the model discrete."""

    A: list[list[float]]
    B: list[list[float]]
    C: list[list[float]] | None = None
    D: list[list[float]] | None = None
    dt: float | None = None


class NodeDecl(SpecModel):
    """A network node: a supply with fixed ``pressure`` or a consumer with ``demand``."""

    pressure: float | None = None
    demand: float = 0.0
    description: str = ""


class PipeDecl(SpecModel):
    """A pipe from node ``from`` to node ``to`` with its length and diameter."""

    from_: str = Field(alias="from")
    to: str
    length: float
    diameter: float
    friction: float | None = None


class NetworkDecl(SpecModel):
    """A static gas network with the Weymouth law q = a·sqrt((Pi² − Pj²)/L) (eq 3-12)."""

    base_temperature: float
    base_pressure: float
    gas_gravity: float
    temperature: float
    compressibility: float
    friction: float
    coefficient: float = 3.22
    units: str = ""
    nodes: dict[str, NodeDecl]
    pipes: dict[str, PipeDecl]


class FaultDecl(SpecModel):
    """A fault model (section 1.4).

    ``component``: the fault is a symbol used in the plant's expressions (eq 1-10);
    ``additive``: columns of F on states and E on outputs (eq 1-9);
    ``actuator``/``sensor``: multiplicative with σ = 1 − value and offset ū/ȳ (eqs 1-2, 1-5);
    ``stuck``: the input holds its value from the fault time (weighted by the value);
    ``parameter``: entries of the state-space matrices scaled by (1 − value) (eq 1-10);
    ``leak``: (networks) a leak at the middle of a pipe, in % of its nominal flow.
    """

    kind: Literal["component", "additive", "actuator", "sensor", "stuck", "parameter", "leak"]
    description: str = ""
    unit: str = ""
    nominal: float | None = None
    bounds: tuple[float, float] | None = None
    input: str | None = None
    output: str | None = None
    pipe: str | None = None
    offset: float = 0.0
    states: dict[str, float] | None = None
    outputs: dict[str, float] | None = None
    entries: dict[str, list[tuple[int, int]]] | None = None


class FaultEvent(SpecModel):
    """A fault's time profile in a scenario (Figure 1.1)."""

    value: float | None = None
    percent: float | None = None
    profile: Literal["abrupt", "incipient", "intermittent"] = "abrupt"
    start: float = 0.0
    end: float | None = None
    mean_on: float | None = None
    mean_off: float | None = None
    #: leak faults: where the leak sits along its pipe, 0 < position < 1 from the pipe's 'from' node
    #: (default: the fault model's mid node, 0.5); section 3.6.2: real leaks need not sit there
    position: float | None = None


class Sine(SpecModel):
    amplitude: float
    frequency: float
    phase: float = 0.0
    offset: float = 0.0


class Signal(SpecModel):
    """An input signal: piecewise-constant ``steps`` [[t, value], ...] or a ``sine`` (plus a constant)."""

    steps: list[tuple[float, float]] | None = None
    sine: Sine | None = None


SignalValue = Union[float, Signal]


class NoiseDecl(SpecModel):
    """Gaussian noise σ on recorded inputs, outputs or states (one σ for all, or per name)."""

    inputs: float | dict[str, float] | None = None
    outputs: float | dict[str, float] | None = None
    states: float | dict[str, float] | None = None


class Controller(SpecModel):
    """A decentralised PI(D) loop with input saturation and back-calculation anti-windup."""

    input: str
    measurement: str
    setpoint: float | Literal["initial"] = "initial"
    K: float
    Ti: float
    Td: float = 0.0
    Tt: float | None = None
    min: float | None = None
    max: float | None = None


class Scenario(SpecModel):
    """A named run: duration, sampling, input signals, faults, noise.

    ``parameters``, ``nominal_inputs`` and ``controllers`` override the plant's
    for this run (another operating point); a plant started at its equilibrium
    then starts at the equilibrium of the overridden model.
    """

    description: str = ""
    duration: float | None = None
    dt: float | None = None
    inputs: dict[str, SignalValue] = {}
    setpoints: dict[str, SignalValue] = {}
    faults: dict[str, FaultEvent] = {}
    noise: NoiseDecl | None = None
    disturbances: dict[str, float] = {}
    parameters: dict[str, float] = {}
    nominal_inputs: dict[str, float] = {}
    controllers: list[Controller] | None = None


class Solver(SpecModel):
    """Integration options handed to ``scipy.integrate.solve_ivp``."""

    method: Literal["RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA"] = "RK45"
    rtol: float = 1e-6
    atol: float = 1e-8
    max_step: float | None = None


class PlantSpec(SpecModel):
    """A ``kind: plant`` document."""

    fdd: int
    kind: Literal["plant"]
    name: str
    type: Literal["ode", "state_space", "network"]
    description: str = ""
    source: str = ""
    parameters: dict[str, float] = {}
    definitions: dict[str, str] = {}
    states: dict[str, StateDecl] = {}
    inputs: dict[str, InputDecl] = {}
    equations: dict[str, str] = {}
    outputs: dict[str, OutputDecl] = {}
    matrices: Matrices | None = None
    network: NetworkDecl | None = None
    initial: Literal["declared", "equilibrium"] = "declared"
    controllers: list[Controller] = []
    faults: dict[str, FaultDecl] = {}
    solver: Solver = Solver()
    duration: float = 10.0
    dt: float = 0.01
    scenarios: dict[str, Scenario] = {}

    @field_validator("parameters")
    @classmethod
    def _finite_params(cls, v):
        for k, x in v.items():
            if not math.isfinite(x):
                raise ValueError(f"parameter '{k}' must be a finite number, but found '{x}'")
        return v

    @field_validator("outputs", mode="before")
    @classmethod
    def _output_shorthand(cls, v):
        # "y1: kc*h1" is shorthand for "y1: {expr: kc*h1}"
        if isinstance(v, dict):
            return {k: ({"expr": x} if isinstance(x, str) else x) for k, x in v.items()}
        return v
