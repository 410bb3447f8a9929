"""Fault models (section 1.4) and their time profiles (Figure 1.1).

A fault has a *value* f(t) whose meaning depends on its kind:

* ``component`` — a symbol of the plant's equations (a leak area, a damping
  coefficient, a winding loss), i.e. the component fault of eq 1-10 written
  directly into the model; it sits in the parameter vector ``p``.
* ``parameter`` — entries of the state-space matrices scaled by (1 − f)
  (eq 1-10: A(f) = A + f·ΔA with ΔA = −A on the listed entries); also in ``p``.
* ``additive`` — x' = … + F f and y = … + E f (eq 1-9).
* ``actuator`` — u_f = u + f (ū − u), i.e. Σ = 1 − f (eq 1-2): f = 0 healthy,
  f = 1 total failure, f = 0.3 with ū = 0 a 30 % loss of actuation.
* ``sensor`` — y_f = y + f (ȳ − y), Σ_S = 1 − f (eq 1-5).
* ``stuck`` — u_f = u + f (u(t₀) − u): with f = 1 the actuator holds the value
  it had at the fault time t₀; 0 < f < 1 blends it with the command.
* ``leak`` — (networks) a consumption at a hypothetical node in the middle of a
  pipe, in % of the pipe's nominal flow (section 3.6.1).

Profiles give f(t) = magnitude × shape(t): ``abrupt`` (a step at ``start``),
``incipient`` (a ramp from ``start`` to ``end``), ``intermittent`` (on/off with
exponentially distributed durations of declared means, drawn from the run's
seeded generator, between ``start`` and ``end``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: how every fdd output names a fault's column: ``fault.<name>`` (simulate's CSV, the estimate JSON)
FAULT_PREFIX = "fault."


def fault_column(name: str) -> str:
    """The column of fault ``name`` in fdd's outputs (``fault.a_leak1``)."""
    return FAULT_PREFIX + name


@dataclass(frozen=True)
class Fault:
    """A declared fault model resolved to indices into the plant's vectors."""

    name: str
    kind: str
    nominal: float | None = None
    bounds: tuple[float, float] | None = None
    unit: str = ""
    description: str = ""
    param_index: int | None = None   # component / parameter faults: row of p
    input_index: int | None = None   # actuator / stuck
    output_index: int | None = None  # sensor
    pipe_index: int | None = None    # leak
    offset: float = 0.0              # ū or ȳ
    F: np.ndarray | None = None      # additive: (n_states,)
    E: np.ndarray | None = None      # additive: (n_outputs,)

    def percent(self, value: float) -> float | None:
        """``value`` in % of the fault's nominal scale (None without one)."""
        if not self.nominal:
            return None
        return 100.0 * value / self.nominal

    def reference(self) -> tuple[float, str] | None:
        """What 100 % of this fault is, and its name: the declared ``nominal`` (the scale a scenario's
        ``percent:`` uses), else the width of the declared ``bounds``; None without either."""
        if self.nominal:
            return float(self.nominal), "its nominal value"
        if self.bounds is not None and self.bounds[1] > self.bounds[0]:
            return float(self.bounds[1] - self.bounds[0]), "the width of its bounds"
        return None

    def size(self, text: str, where: str) -> float:
        """A size given on the command line: a number in the fault's unit, or ``P%`` of
        :meth:`reference`; checked against the declared ``bounds``. UsageError (exit 2) naming the
        fault, the size and the bounds, before anything is simulated; ``where`` names the option."""
        from ..errors import UsageError

        raw = text.strip()
        percent = raw.endswith("%")
        ref = self.reference()
        if percent and ref is None:
            raise UsageError(f"fault '{self.name}' declares neither a nominal value nor bounds, so "
                             f"'{raw}' in {where} has no reference; give the size in the fault's unit")
        try:
            value = float(raw[:-1]) / 100.0 * ref[0] if percent else float(raw)
        except ValueError:
            raise UsageError(f"expected a fault size after '{self.name}=' in {where} (a number in the fault's "
                             f"unit, or a percentage such as '30%'), but found '{text}'") from None
        if not np.isfinite(value):
            raise UsageError(f"the size '{text}' of fault '{self.name}' in {where} is not finite")
        if self.bounds is not None and not (self.bounds[0] <= value <= self.bounds[1]):
            unit = f" {self.unit}" if self.unit else ""
            shown = f"'{raw}' (= {value:g}{unit})" if raw.endswith("%") else f"'{raw}'{unit}"
            raise UsageError(f"the size {shown} of fault '{self.name}' in {where} lies outside its bounds "
                             f"[{self.bounds[0]:g}, {self.bounds[1]:g}]{unit}; give a size within them, in the "
                             "fault's unit or as a percentage of " + (self.reference() or (0, "its reference"))[1])
        return value


@dataclass(frozen=True)
class Profile:
    """The time profile of one fault in a run: f(t) = ``magnitude`` × shape(t).

    ``switches`` (intermittent only) holds the on/off switching times,
    starting with an "on" at ``start``.
    """

    kind: str
    magnitude: float
    start: float = 0.0
    end: float | None = None
    switches: np.ndarray = field(default_factory=lambda: np.empty(0))

    def value(self, t):
        """f(t) for an array of times ``t`` (shape preserved)."""
        t = np.asarray(t, dtype=float)
        if self.kind == "abrupt":
            return np.where(t >= self.start, self.magnitude, 0.0)
        if self.kind == "incipient":
            span = self.end - self.start
            return self.magnitude * np.clip((t - self.start) / span, 0.0, 1.0)
        k = np.searchsorted(self.switches, t, side="right")
        return np.where(k % 2 == 1, self.magnitude, 0.0)

    def breakpoints(self) -> list[float]:
        """Times where f(t) or its slope jumps (the integrator restarts there)."""
        if self.kind == "abrupt":
            return [self.start]
        if self.kind == "incipient":
            return [self.start, self.end]
        return [float(s) for s in self.switches]

    def affine(self, t0: float, t1: float) -> tuple[float, float]:
        """(a, b) with f(t) = a + b·t on [t0, t1], a segment without breakpoints inside."""
        mid = 0.5 * (t0 + t1)
        if self.kind == "incipient" and self.start <= mid < self.end:
            b = self.magnitude / (self.end - self.start)
            return -b * self.start, b
        return float(self.value(mid)), 0.0


def intermittent_switches(start: float, end: float, mean_on: float, mean_off: float,
                          rng: np.random.Generator) -> np.ndarray:
    """On/off switching times in [start, end): on at ``start``, exponential durations.

    Returns an increasing array; odd counts of switches passed mean "on".
    """
    out = [start]
    t, on = start, True
    while True:
        t += rng.exponential(mean_on if on else mean_off)
        if t >= end:
            break
        out.append(t)
        on = not on
    if len(out) % 2 == 1:  # close the last "on" at the end of the window
        out.append(end)
    return np.asarray(out, dtype=float)


def fault_matrix(profiles: dict[int, Profile], n_faults: int, t) -> np.ndarray:
    """True fault values, shape (n_faults, len(t)); faults without a profile are 0."""
    t = np.asarray(t, dtype=float)
    out = np.zeros((n_faults, t.size))
    for i, prof in profiles.items():
        out[i] = prof.value(t)
    return out


@dataclass(frozen=True)
class FaultInjection:
    """Where each fault of a plant acts, built once from its fault models (section 1.2).

    Every function that applies faults, the closed-loop right-hand side, the
    recorded inputs and outputs and the discrete-time update, reads these
    index lists, always in the order of the plant's faults ``k``:

    * ``params`` (row, k): component faults write f_k into the parameter vector p;
    * ``actuators`` (input, k, ū): u ← u + f_k (ū − u) (eq 1-5 on the input);
    * ``stuck`` (input, k): u ← u + f_k (u(t_f) − u), the input held at the fault start;
    * ``sensors`` (output, k, ȳ): y ← y + f_k (ȳ − y) (eq 1-5);
    * ``additive`` k with ``F`` (n_states, len) and ``E``: ẋ += F f, y += E f (eq 1-9).
    """

    n: int
    params: tuple[tuple[int, int], ...]
    actuators: tuple[tuple[int, int, float], ...]
    stuck: tuple[tuple[int, int], ...]
    sensors: tuple[tuple[int, int, float], ...]
    additive: tuple[int, ...]
    F: np.ndarray | None  # (n_states, len(additive)): the additive faults' state directions
    E: tuple[tuple[int, np.ndarray], ...]  # (k, E_k) of the additive faults with an output direction

    @classmethod
    def of(cls, faults) -> "FaultInjection":
        """From the plant's ``faults`` (name -> :class:`Fault`, in declaration order)."""
        fl = list(faults.values()) if hasattr(faults, "values") else list(faults)
        add = tuple(k for k, f in enumerate(fl) if f.kind == "additive")
        return cls(
            n=len(fl),
            params=tuple((f.param_index, k) for k, f in enumerate(fl) if f.param_index is not None),
            actuators=tuple((f.input_index, k, f.offset) for k, f in enumerate(fl) if f.kind == "actuator"),
            stuck=tuple((f.input_index, k) for k, f in enumerate(fl) if f.kind == "stuck"),
            sensors=tuple((f.output_index, k, f.offset) for k, f in enumerate(fl) if f.kind == "sensor"),
            additive=add,
            F=np.array([fl[k].F for k in add]).T if add else None,
            E=tuple((k, fl[k].E) for k in add if fl[k].E is not None and fl[k].E.any()),
        )

    def parameters(self, params: np.ndarray, F: np.ndarray) -> np.ndarray:
        """Parameter vectors over time (n_params, T) for fault values F (n_faults, T)."""
        P = np.repeat(params[:, None], F.shape[1], axis=1)
        for row, k in self.params:
            P[row] = F[k]
        return P

    def sense(self, y: np.ndarray, F: np.ndarray, output: int) -> np.ndarray:
        """The signal the sensor of ``output`` reports: y with its additive faults (eq 1-9), then through its
        sensor faults (eq 1-5), as :meth:`outputs` records it; a controller reads this, not the true y."""
        for k, E in self.E:
            if E[output] != 0:
                y = y + E[output] * F[k]
        for oi, k, off in self.sensors:
            if oi == output:
                y = y + F[k] * (off - y)
        return y

    def actuate(self, U: np.ndarray, F: np.ndarray, held: dict[int, float]) -> np.ndarray:
        """Inputs U (m, T) through the actuator faults, then the stuck ones (held values), in place."""
        for ii, k, off in self.actuators:
            U[ii] = U[ii] + F[k] * (off - U[ii])
        for ii, k in self.stuck:
            if ii in held:
                U[ii] = U[ii] + F[k] * (held[ii] - U[ii])
        return U

    def outputs(self, Y: np.ndarray, F: np.ndarray) -> np.ndarray:
        """Outputs Y (q, T) with the additive output faults (y = Cx + Du + Ef), then the sensors, in place."""
        for k, E in self.E:
            Y += E[:, None] * F[k]
        for oi, k, off in self.sensors:
            Y[oi] = Y[oi] + F[k] * (off - Y[oi])
        return Y
