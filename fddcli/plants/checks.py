"""Checks of a plant spec shared by its two checks (:mod:`.build`, :mod:`.network_build`).

They only collect issues (E6xx) and build nothing, so both checks import
them from here instead of one importing the other's private checks.
"""
from __future__ import annotations

from ..errors import did_you_mean


def _sigma_ok(value, path, smap, issues, names_):
    if value is None:
        return
    items = value.items() if isinstance(value, dict) else [(None, value)]
    for key, s in items:
        p = path if key is None else path + (key,)
        if key is not None and key not in names_:
            issues.add("E623", f"noise on unknown name '{key}'{did_you_mean(key, names_)}", smap.key_span(p))
        if not s >= 0:
            issues.add("E623", f"noise σ must be ≥ 0, but found '{s}'", smap.span(p))


def check_scenarios(spec, smap, issues, inputs, outputs, states, plant_driven) -> None:
    """E621-E623: every scenario names known parameters, inputs, faults and noise targets, with valid values.

    Shared by the ODE/state-space check and the network check; ``plant_driven``
    are the inputs the plant's PI loops drive (they are not set).
    """
    if "nominal" not in spec.scenarios:
        issues.add("E621", "every plant needs a 'nominal' scenario", smap.span(("scenarios",)))
    for sname, sc in spec.scenarios.items():
        base = ("scenarios", sname)
        driven = plant_driven if sc.controllers is None else {c.input for c in sc.controllers}
        for key in sc.parameters:
            if key not in spec.parameters:
                issues.add("E621", f"scenario '{sname}' sets unknown parameter '{key}'"
                                   f"{did_you_mean(key, spec.parameters)}", smap.key_span(base + ("parameters", key)))
        for key in sc.nominal_inputs:
            if key not in inputs:
                issues.add("E621", f"scenario '{sname}' sets the nominal value of unknown input '{key}'"
                                   f"{did_you_mean(key, inputs)}", smap.key_span(base + ("nominal_inputs", key)))
        for fname, ev in sc.faults.items():
            p = base + ("faults", fname)
            if fname not in spec.faults:
                issues.add("E621", f"scenario '{sname}' names missing fault '{fname}'"
                                   f"{did_you_mean(fname, spec.faults)}", smap.key_span(p))
                continue
            if (ev.value is None) == (ev.percent is None):
                issues.add("E622", f"fault '{fname}' in scenario '{sname}' needs exactly one of 'value' or 'percent'",
                           smap.span(p))
            if ev.percent is not None and not spec.faults[fname].nominal:
                issues.add("E622", f"'percent' needs a 'nominal' on fault '{fname}'", smap.span(p + ("percent",)))
            bounds = spec.faults[fname].bounds
            if bounds is not None and bounds[0] <= bounds[1] and (ev.value is None) != (ev.percent is None):
                key = "value" if ev.value is not None else "percent"
                size = ev.value if ev.value is not None else ev.percent * (spec.faults[fname].nominal or 0.0) / 100.0
                if (key == "value" or spec.faults[fname].nominal) and not bounds[0] <= size <= bounds[1]:
                    unit = f" {spec.faults[fname].unit}" if spec.faults[fname].unit else ""
                    given = f"{size:g}{unit}" if key == "value" else f"{ev.percent:g} % (= {size:g}{unit})"
                    issues.add("E622", f"fault '{fname}' in scenario '{sname}' has size {given}, outside its "
                                       f"bounds [{bounds[0]:g}, {bounds[1]:g}]{unit}; expected a size within them",
                               smap.span(p + (key,)))
            if ev.profile == "incipient" and ev.end is None:
                issues.add("E622", f"incipient fault '{fname}' needs 'end' (the ramp ends there)", smap.span(p))
            if ev.end is not None and ev.end <= ev.start:
                issues.add("E622", f"time profile of '{fname}' ends at {ev.end} before it starts at {ev.start}",
                           smap.span(p + ("end",)))
            if ev.position is not None and (spec.faults[fname].kind != "leak" or not 0.0 < ev.position < 1.0):
                issues.add("E622", f"'position' of fault '{fname}' must be a number between 0 and 1 (exclusive) "
                                   f"on a leak fault, but found '{ev.position:g}' on a "
                                   f"'{spec.faults[fname].kind}' fault", smap.span(p + ("position",)))
            if ev.profile == "intermittent" and (ev.mean_on is None or ev.mean_off is None
                                                 or ev.mean_on <= 0 or ev.mean_off <= 0):
                issues.add("E622", f"intermittent fault '{fname}' needs positive 'mean_on' and 'mean_off'",
                           smap.span(p))
        for iname, sig in sc.inputs.items():
            p = base + ("inputs", iname)
            if iname not in inputs:
                issues.add("E621", f"scenario '{sname}' sets unknown input '{iname}'{did_you_mean(iname, inputs)}",
                           smap.key_span(p))
            elif iname in driven:
                issues.add("E621", f"input '{iname}' is driven by a controller; set its setpoint instead",
                           smap.key_span(p))
            if not isinstance(sig, (int, float)):
                if (sig.steps is None) == (sig.sine is None):
                    issues.add("E621", f"signal of '{iname}' needs exactly one of 'steps' or 'sine'", smap.span(p))
                elif sig.steps is not None and any(b[0] <= a[0] for a, b in zip(sig.steps, sig.steps[1:])):
                    issues.add("E622", f"steps of '{iname}' must have increasing times", smap.span(p + ("steps",)))
        for key in sc.setpoints:
            if key not in driven:
                issues.add("E621", f"scenario '{sname}' sets a setpoint for '{key}', which no controller drives",
                           smap.key_span(base + ("setpoints", key)))
        for key, s in sc.disturbances.items():
            if key not in inputs:
                issues.add("E621", f"disturbance on unknown input '{key}'{did_you_mean(key, inputs)}",
                           smap.key_span(base + ("disturbances", key)))
            if not s >= 0:
                issues.add("E623", f"disturbance σ must be ≥ 0, but found '{s}'", smap.span(base + ("disturbances", key)))
        if sc.noise is not None:
            _sigma_ok(sc.noise.inputs, base + ("noise", "inputs"), smap, issues, inputs)
            _sigma_ok(sc.noise.outputs, base + ("noise", "outputs"), smap, issues, outputs)
            _sigma_ok(sc.noise.states, base + ("noise", "states"), smap, issues, states)
        for key, v in (("duration", sc.duration), ("dt", sc.dt)):
            if v is not None and v <= 0:
                issues.add("E622", f"'{key}' must be positive, but found '{v}'", smap.span(base + (key,)))
