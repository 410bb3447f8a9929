"""The note a command prints when it reads commanded inputs that an actuator fault acts on."""
from __future__ import annotations


def commanded_note(plant, what: str) -> None:
    """On stderr (unless ``--quiet``): ``what`` reads the commanded inputs, the columns under the inputs'
    names, not ``applied.<input>`` (what ``fdd simulate`` records after an actuator or stuck fault);
    nothing for a plant without such faults. ``plant`` is a built plant or its spec's path."""
    from ..api.plants import commanded_inputs
    from .console import info

    if isinstance(plant, str):
        from ..api import load_plant

        plant = load_plant(plant)
    if getattr(plant, "type", None) == "network":
        return
    touched = commanded_inputs(plant)
    if touched:
        s = "s" if len(touched) > 1 else ""
        verb = "read" if what == "residuals" or what.endswith("residuals") else "reads"
        info(f"note: {what} {verb} the commanded input{s} "
             f"{', '.join(repr(a) for a, _ in touched)}, not the applied "
             f"{', '.join(repr(b) for _, b in touched)}")
