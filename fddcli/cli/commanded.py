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


def residuals_note(path, what: str) -> None:
    """:func:`commanded_note` for residuals read back from ``path``: when its sidecar says ``fdd residuals``
    wrote it from a plant spec (the model driven by the commanded inputs), ``what`` is said to read
    residuals of those inputs; nothing for stdin, a file without such a sidecar or a spec gone missing."""
    import os

    from ..data.sidecar import read_sidecar
    from ..errors import FddError

    if str(path) == "-" or not os.path.isfile(str(path)):
        return
    try:
        doc = read_sidecar(path)
    except FddError:
        return  # the command itself reports a bad sidecar where it reads one
    spec = doc.get("spec") if doc and doc.get("kind") == "residuals" and doc.get("method") != "fdeds" else None
    if not spec or not os.path.isfile(str(spec)):
        return
    from ..api import load_plant
    from ..api.plants import commanded_inputs
    from .console import info

    try:
        plant = load_plant(str(spec))
    except FddError:
        return
    touched = commanded_inputs(plant) if getattr(plant, "type", None) != "network" else []
    if touched:
        s = "s" if len(touched) > 1 else ""
        info(f"note: {what} residuals came from the commanded input{s} {', '.join(repr(a) for a, _ in touched)} "
             f"(fdd residuals of '{spec}'), not the applied {', '.join(repr(b) for _, b in touched)}")
