"""Plants: compiled models with ``rhs(t, x, u, p)`` / ``output(t, x, u, p)`` (python-control's convention).

Stable API for the other layers (detect/, estimate/, diagnose/):

``load_plant(path) -> Plant``
    Load, check (E6xx issues with positions) and compile a ``kind: plant`` spec.
``Plant``  (:mod:`fddcli.plants.core`)
    ``states``, ``inputs``, ``outputs`` (all), ``measured`` (the measured subset,
    in order), ``param_names``/``params`` (parameters, then the component and
    parameter faults, nominally 0), ``x0``, ``u0``, ``faults`` (name ->
    :class:`fddcli.plants.faults.Fault`), ``scenarios``, ``output_nominal`` (name ->
    nominal value for residual normalisation), ``dt`` (None: continuous),
    ``matrices`` (state-space A, B, C, D), ``network`` (static plants).
    ``rhs(t, x, u, p)`` -> dx/dt (x[k+1] when ``dt`` is set); ``output(t, x, u, p)``
    -> y over ``outputs``; x (n,) or (n, B), u (m,) or (m, B), p (n_p,) or
    (n_p, B) — a batch on the last axis. Faults of kind component/parameter
    enter through p: ``p = plant.params.copy(); p[plant.faults["a_leak1"].param_index] = 0.02``.
    ``linearize(x, u)`` -> (A, B, C, D); ``equilibrium(u)`` -> x* or None.
    For ode plants ``plant.rhs.bind(p)`` / ``plant.output.bind(p)`` return
    ``g(t, x, u)`` with the parameter-only subexpressions computed once (the
    fast path for repeated calls at fixed parameters).
``simulate(plant, scenario_or_faults, t_eval, *, x0, inputs, seed, noise, method, ...) -> Trajectory``
    (:mod:`fddcli.simulate.run`) — ``scenario_or_faults`` is a scenario name, a
    Scenario, or ``{fault: value}`` for constant faults from ``t_eval[0]``;
    ``inputs`` (m, T) replays measured inputs (controllers off). A
    ``Trajectory`` holds t (T,), u (m, T), y (measured, T), x (n, T), f (nf, T)
    and ``columns()`` for the CSV of ``fdd simulate``.
Network plants (:mod:`fddcli.plants.network`)
    ``Network.residual(P, q, d)`` and ``Network.jacobian(P, q, d)`` are the
    Weymouth flow laws and node balances (eqs 3-12, 3-13) with their analytic
    Jacobian; ``Network.with_leak_nodes()`` builds the fault model of Figure 3.39;
    ``Network.solve(fixed, demand)`` the forward problem;
    ``network_build.solve_leaks(plant, supply_pressure, demand, leak_percent)``
    the fault model at given leaks; ``plant.network_spec`` (NetworkInfo) holds
    the base network, mid-node indices, supplies, consumers and nominal flows.
"""
from __future__ import annotations

from pathlib import Path


def load_plant(path: str | Path, display: str | None = None):
    """Load, check and compile the plant spec at ``path`` (raises SpecError, exit 3)."""
    from ..spec.document import load_spec
    from .build import build

    loaded = load_spec(path, expected=("plant",), display=display)
    return build(loaded.model, loaded.smap)


def plant_from_text(text: str, name: str = "<text>"):
    """Compile a plant spec held in a string (tests)."""
    from ..spec.document import load_text
    from .build import build

    loaded = load_text(text, name, expected=("plant",))
    return build(loaded.model, loaded.smap)


__all__ = ["load_plant", "plant_from_text"]
