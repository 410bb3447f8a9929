"""A trained or designed observer gain (``kind: observer``), written by ``fdd observer train``.

The gain ``L`` of the Luenberger observer (eqs 5-5, 5-7, 5-11) has one row per
plant state (FDEDS place) and one column per measured output (measured
place), in the model's order.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..errors import Issue
from .base import SpecModel
from .loader import SourceMap


class ObserverSpec(SpecModel):
    """A constant Luenberger observer gain for a named plant."""

    fdd: Literal[1]
    kind: Literal["observer"]
    fdd_version: str
    plant: str = Field(description="name of the plant the gain was made for")
    method: Literal["trained", "kalman", "place"]
    states: list[str] = Field(min_length=1)
    measured: list[str] = Field(min_length=1)
    gain: list[list[float]]
    losses: list[float] = Field(default_factory=list, description="training loss per epoch")
    learning_rate: float | None = None
    converged: bool | None = None


def check_observer(model: ObserverSpec, smap: SourceMap, plant) -> list[Issue]:
    """The gain fits ``plant`` (E707, E708), every issue collected."""
    out: list[Issue] = []
    if model.plant != plant.name:
        out.append(Issue("E707", f"the observer was made for plant '{model.plant}', but the spec is plant "
                                 f"'{plant.name}'", smap.span(("plant",))))
    if tuple(model.states) != plant.states:
        out.append(Issue("E707", f"observer states {', '.join(repr(s) for s in model.states)} differ from the "
                                 f"plant's {', '.join(repr(s) for s in plant.states)}", smap.span(("states",))))
    if tuple(model.measured) != plant.measured:
        out.append(Issue("E707", f"observer outputs {', '.join(repr(s) for s in model.measured)} differ from the "
                                 f"plant's measured outputs {', '.join(repr(s) for s in plant.measured)}",
                         smap.span(("measured",))))
    shape_ok = len(model.gain) == len(model.states) and all(len(r) == len(model.measured) for r in model.gain)
    if not shape_ok:
        out.append(Issue("E708", f"'gain' must have {len(model.states)} rows of {len(model.measured)} values "
                                 "(states x measured outputs)", smap.span(("gain",))))
    return out


def observer_yaml(plant, gain, method: str, losses=(), learning_rate=None, converged=None) -> str:
    """The observer file text; numbers round-trip exactly.

    ``plant`` needs ``name``, ``states`` and ``measured``: a plant, or for an
    FDEDS the model's name, its places and the measured places.
    """
    from .emit import document, exact, flow, header, quoted

    lines = header("observer", version=True) + [
        f"plant: {quoted(plant.name)}", f"method: {method}",
        f"states: {flow(plant.states, quoted)}", f"measured: {flow(plant.measured, quoted)}",
        "# one row per state, one column per measured output", "gain:"]
    lines += [f"  - {flow(row, exact)}" for row in gain]
    if losses:
        lines.append(f"losses: {flow(losses, exact)}")
    if learning_rate is not None:
        lines.append(f"learning_rate: {exact(learning_rate)}")
    if converged is not None:
        lines.append(f"converged: {'true' if converged else 'false'}")
    return document(lines)


def load_observer(path: str, plant):
    """Load an observer file and check it against ``plant`` (SpecError, exit 3, listing every issue).

    ``plant`` needs ``name``, ``states`` and ``measured`` (a plant, or an FDEDS
    model's name, places and measured places).
    """
    from ..errors import SpecError
    from .document import load_spec

    loaded = load_spec(path, expected=("observer",))
    issues = check_observer(loaded.model, loaded.smap, plant)
    if issues:
        raise SpecError(issues)
    return loaded.model
