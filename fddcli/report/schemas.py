"""JSON Schemas of the documents commands print with ``--json`` (``fdd schema``).

:data:`SCHEMAS` maps a command path as typed after ``fdd`` (``"rules check"``)
to the JSON Schema (draft 2020-12) of its ``--json`` output. A command that
gains ``--json`` registers its schema here; the shared pieces (:data:`ISSUE`)
are reused by value rather than through ``$ref`` so each schema stands alone.
:func:`schema_errors` checks a document against a schema (the subset of JSON
Schema used here), so tests can validate real output without a dependency.
"""
from __future__ import annotations

DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: a spec issue as ``Issue.as_dict`` writes it
ISSUE: dict = {
    "type": "object",
    "required": ["code", "message", "severity"],
    "properties": {
        "code": {"type": "string", "pattern": "^E[0-9]{3}$"},
        "message": {"type": "string"},
        "severity": {"enum": ["error", "warning"]},
        "file": {"type": "string"},
        "line": {"type": "integer", "minimum": 1},
        "col": {"type": "integer", "minimum": 1},
    },
    "additionalProperties": False,
}

#: one rule set of a fuzzy spec, as ``fdd rules check`` summarises it
SYSTEM: dict = {
    "type": "object",
    "required": ["name", "inputs", "outputs", "rules"],
    "properties": {
        "name": {"type": "string"},
        "inputs": {"type": "array", "items": {"type": "string"}},
        "outputs": {"type": "array", "items": {"type": "string"}},
        "rules": {"type": "integer", "minimum": 0},
    },
}

#: one variable's contribution at the first alarm, as ``fdd detect --json`` writes it
CONTRIBUTION: dict = {
    "type": "object",
    "required": ["variable", "contribution", "rbc"],
    "properties": {"variable": {"type": "string"}, "contribution": {"type": "number"}, "rbc": {"type": "number"}},
}

#: a trace as a prefix followed by a cycle repeated forever (``fdd diagnosability``)
_LASSO: dict = {
    "type": "object", "required": ["prefix", "cycle"],
    "properties": {"prefix": {"type": "array", "items": {"type": "string"}},
                   "cycle": {"type": "array", "items": {"type": "string"}}},
    "additionalProperties": False,
}

#: a faulty and a normal trace with the same observation (``fdd diagnosability``)
WITNESS: dict = {
    "type": "object", "required": ["fault", "faulty", "normal", "observation"],
    "properties": {"fault": {"type": "string", "description": "the fault class"},
                   "faulty": _LASSO, "normal": _LASSO, "observation": _LASSO},
    "additionalProperties": False,
}

SCHEMAS: dict[str, dict] = {
    "rules check": {
        "$schema": DIALECT,
        "title": "fdd rules check --json",
        "description": "One entry per spec file checked, in command-line order.",
        "type": "object",
        "required": ["version", "files"],
        "properties": {
            "version": {"const": 1, "description": "version of this document's layout"},
            "files": {
                "type": "array",
                "items": {
                    "type": "object",
                    "required": ["path", "valid", "issues", "inputs", "outputs", "rules"],
                    "properties": {
                        "path": {"type": "string", "description": "the file as given on the command line"},
                        "valid": {"type": "boolean"},
                        "issues": {"type": "array", "items": ISSUE},
                        "inputs": {"type": "array", "items": {"type": "string"},
                                   "description": "input-variable names"},
                        "outputs": {"type": "array", "items": {"type": "string"},
                                    "description": "output-variable names"},
                        "rules": {"type": "integer", "minimum": 0, "description": "number of rules in all its rule sets"},
                        "systems": {"type": "array", "items": SYSTEM,
                                    "description": "the rule sets of the file (empty when invalid)"},
                    },
                },
            },
        },
    },
    "detect": {
        "$schema": DIALECT,
        "title": "fdd detect --json",
        "description": "Summary of a PCA monitoring run: alarm rate, limits and the first alarm with contributions.",
        "type": "object",
        "required": ["kind", "version", "data", "monitor", "statistic", "persist", "samples", "evaluated", "alarms",
                     "alarm_rate", "t2_limit", "spe_limit", "first_alarm"],
        "properties": {
            "kind": {"const": "detect"},
            "version": {"const": 1},
            "data": {"type": "string"}, "monitor": {"type": "string"},
            "statistic": {"enum": ["t2", "spe", "either", "both"]},
            "persist": {"type": "integer", "minimum": 1},
            "samples": {"type": "integer", "minimum": 0}, "evaluated": {"type": "integer", "minimum": 0},
            "alarms": {"type": "integer", "minimum": 0},
            "alarm_rate": {"type": "number", "minimum": 0, "maximum": 1},
            "t2_limit": {"type": "number"}, "spe_limit": {"type": "number"},
            "first_alarm": {"anyOf": [{"type": "null"}, {
                "type": "object",
                "required": ["sample", "time", "t2", "spe", "contributions"],
                "properties": {
                    "sample": {"type": "integer", "minimum": 0},
                    "time": {"type": ["number", "null"]},
                    "t2": {"type": "number"}, "spe": {"type": "number"},
                    "contributions": {"type": "object", "required": ["t2", "spe"],
                                      "additionalProperties": {"type": "array", "items": CONTRIBUTION}},
                },
            }]},
        },
    },
    "pca show": {
        "$schema": DIALECT,
        "title": "fdd pca show --json",
        "description": "A PCA monitor's settings and variance table (as the thesis' Table 3.1).",
        "type": "object",
        "required": ["kind", "version", "monitor", "columns", "lags", "samples", "components", "rank", "confidence",
                     "t2_limit", "spe_limit", "spe_limit_method", "table"],
        "properties": {
            "kind": {"const": "pca-show"},
            "version": {"const": 1},
            "monitor": {"type": "string"},
            "columns": {"type": "array", "items": {"type": "string"}},
            "lags": {"type": "integer", "minimum": 1}, "samples": {"type": "integer", "minimum": 1},
            "components": {"type": "integer", "minimum": 1}, "rank": {"type": "integer", "minimum": 1},
            "confidence": {"type": "number", "minimum": 0, "maximum": 1},
            "t2_limit": {"type": "number"}, "spe_limit": {"type": "number"},
            "spe_limit_method": {"enum": ["jackson-mudholkar", "box"]},
            "table": {"type": "array", "items": {
                "type": "object", "required": ["pc", "eigenvalue", "variance", "cumulative"],
                "properties": {"pc": {"type": "integer", "minimum": 1}, "eigenvalue": {"type": "number"},
                               "variance": {"type": "number"}, "cumulative": {"type": "number"}},
                "additionalProperties": False}},
        },
    },
    "diagnose": {
        "$schema": DIALECT,
        "title": "fdd diagnose --json",
        "description": "The isolated faults (ranked) and the final and peak degree of every place.",
        "type": "object",
        "required": ["version", "diagnoser", "kind", "form", "samples", "detected_at", "faults", "places"],
        "properties": {
            "version": {"const": 1},
            "diagnoser": {"type": "string"},
            "kind": {"enum": ["fdes", "fdeds"]},
            "form": {"enum": ["rules", "transitions"]},
            "samples": {"type": "integer", "minimum": 0},
            "detected_at": {"type": ["number", "null"], "description": "time the detector first opened"},
            "faults": {"type": "array", "items": {
                "type": "object", "required": ["name", "degree", "percent", "peak", "first_time", "rank"],
                "properties": {"name": {"type": "string"}, "degree": {"type": "number", "minimum": 0, "maximum": 1},
                               "percent": {"type": "number"}, "peak": {"type": "number"},
                               "first_time": {"type": ["number", "null"]},
                               "rank": {"type": "integer", "minimum": 1}}}},
            "places": {"type": "array", "items": {
                "type": "object", "required": ["name", "threshold", "final", "peak"],
                "properties": {"name": {"type": "string"}, "threshold": {"type": ["number", "null"]},
                               "final": {"type": "number"}, "peak": {"type": "number"}},
                "additionalProperties": False}},
        },
    },
    "eval": {
        "$schema": DIALECT,
        "title": "fdd eval --json",
        "description": "Range of every output variable over the evaluated rows.",
        "type": "object",
        "required": ["version", "rules", "kind", "samples", "inputs", "outputs", "no_rule_fired"],
        "properties": {
            "version": {"const": 1},
            "rules": {"type": "string"}, "kind": {"type": "string"},
            "samples": {"type": "integer", "minimum": 0},
            "inputs": {"type": "array", "items": {"type": "string"}},
            "outputs": {"type": "object", "additionalProperties": {
                "type": "object", "required": ["min", "mean", "max"],
                "properties": {"min": {"type": "number"}, "mean": {"type": "number"}, "max": {"type": "number"}}}},
            "no_rule_fired": {"type": "integer", "minimum": 0},
        },
    },
    "reproduce": {
        "$schema": DIALECT,
        "title": "fdd reproduce --json",
        "description": "Every thesis experiment rerun, with its compared items and a verdict for each.",
        "type": "object",
        "required": ["version", "experiments", "items"],
        "properties": {
            "version": {"const": 1},
            "experiments": {"type": "array", "items": {
                "type": "object", "required": ["name", "title", "status", "line", "items"],
                "properties": {
                    "name": {"type": "string"}, "title": {"type": "string"},
                    "status": {"enum": ["reproduced", "differs", "not-run"]},
                    "line": {"type": "string", "description": "the one-line verdict of docs/reproduction.md"},
                    "items": {"type": "array", "items": {
                        "type": "object", "required": ["name", "thesis", "fdd", "verdict"],
                        "properties": {
                            "name": {"type": "string"},
                            "thesis": {"type": ["number", "string"], "description": "the thesis' value"},
                            "fdd": {"type": ["number", "string", "null"], "description": "null when not run"},
                            "verdict": {"enum": ["reproduced", "within-tolerance", "differs", "not-run"]}},
                        "additionalProperties": False}}},
                "additionalProperties": False}},
            "items": {"type": "object", "description": "how many items have each verdict",
                      "required": ["reproduced", "within-tolerance", "differs", "not-run"],
                      "additionalProperties": {"type": "integer", "minimum": 0}},
        },
        "additionalProperties": False,
    },
    "des abstract": {
        "$schema": DIALECT,
        "title": "fdd des abstract --json",
        "description": "The abstraction's transitions compared entry by entry with the thesis' Table 4.3.",
        "type": "object",
        "required": ["version", "model", "composition", "source", "key", "transitions", "agree", "differ",
                     "self_loops"],
        "properties": {
            "version": {"const": 1},
            "model": {"type": "string"},
            "composition": {"enum": ["max-min", "max-product"]},
            "source": {"enum": ["stored", "simulated", "qualitative"],
                       "description": "read from the spec's abstraction.computed block, simulated now, or the sign "
                                      "abstraction (--method qualitative)"},
            "key": {"type": "string", "pattern": "^[0-9a-f]{16}$",
                    "description": "fingerprint of the abstraction settings"},
            "transitions": {"type": "array", "items": {
                "type": "object", "required": ["from", "to", "fdd", "thesis", "agree"],
                "properties": {"from": {"type": "string"}, "to": {"type": "string"},
                               "fdd": {"type": "array", "items": {"type": "string"}},
                               "thesis": {"type": "array", "items": {"type": "string"}},
                               "agree": {"type": "boolean"}},
                "additionalProperties": False}},
            "agree": {"type": "integer", "minimum": 0}, "differ": {"type": "integer", "minimum": 0},
            "self_loops": {"type": "array", "items": {
                "type": "object", "required": ["place", "events"],
                "properties": {"place": {"type": "string"}, "events": {"type": "array", "items": {"type": "string"}}},
                "additionalProperties": False}},
        },
        "additionalProperties": False,
    },
    "observability": {
        "$schema": DIALECT,
        "title": "fdd observability --json",
        "description": "Either the FO summary of a state CSV (eq 4-31) or, with --model, the sampled alpha-beta "
                       "table (Definition 4.7).",
        "type": "object",
        "oneOf": [
            {"required": ["version", "composition", "rows", "places", "min", "mean", "max", "threshold",
                          "below_threshold", "rows_below", "undefined_rows"],
             "properties": {"version": {"const": 1},
                            "composition": {"enum": ["max-min", "max-product"]},
                            "rows": {"type": "integer", "minimum": 0},
                            "places": {"type": "array", "items": {"type": "string"}},
                            "min": {"type": ["number", "null"], "minimum": 0, "maximum": 1,
                                    "description": "null when every row is undefined (--empty nan)"},
                            "mean": {"type": ["number", "null"], "minimum": 0, "maximum": 1},
                            "max": {"type": ["number", "null"], "minimum": 0, "maximum": 1},
                            "threshold": {"type": "number", "minimum": 0, "maximum": 1},
                            "below_threshold": {"type": "integer", "minimum": 0},
                            "rows_below": {"type": "array", "items": {"type": "integer", "minimum": 2},
                                           "description": "file rows (header = 1) with FO below the threshold; "
                                                          "the first 1000"},
                            "undefined_rows": {"type": "array", "items": {"type": "integer", "minimum": 2},
                                               "description": "file rows whose places are all 0; the first 1000"}},
             "additionalProperties": False},
            {"required": ["version", "model", "composition", "horizon", "samples", "seed", "table"],
             "properties": {"version": {"const": 1}, "model": {"type": "string"},
                            "composition": {"enum": ["max-min", "max-product"]},
                            "horizon": {"type": "integer", "minimum": 1}, "samples": {"type": "integer", "minimum": 1},
                            "seed": {"type": "integer"},
                            "table": {"type": "array", "items": {
                                "type": "object", "required": ["alpha", "beta", "pairs"],
                                "properties": {"alpha": {"type": "number", "minimum": 0, "maximum": 1},
                                               "beta": {"type": "number", "minimum": 0, "maximum": 1},
                                               "pairs": {"type": "integer", "minimum": 0}},
                                "additionalProperties": False}}},
             "additionalProperties": False},
        ],
    },
    "diagnosability": {
        "$schema": DIALECT,
        "title": "fdd diagnosability --json",
        "description": "A crisp model's verifier verdict (with a witness), or a fuzzy model's sampled gamma-delta "
                       "table (Definition 5.5). The exit code is 0 for every verdict.",
        "type": "object",
        "oneOf": [
            {"required": ["version", "verdict", "diagnosable", "witness", "reason", "faults", "verifier_states"],
             "properties": {"version": {"const": 1},
                            "verdict": {"enum": ["diagnosable", "not-diagnosable", "assumption-violated"]},
                            "diagnosable": {"type": ["boolean", "null"],
                                            "description": "null when an assumption is violated"},
                            "witness": {"anyOf": [{"type": "null"}, WITNESS]},
                            "reason": {"type": "string"},
                            "faults": {"type": "object", "additionalProperties": {
                                "enum": ["diagnosable", "not-diagnosable"]},
                                "description": "verdict per fault class (empty when an assumption is violated)"},
                            "verifier_states": {"type": "integer", "minimum": 0}},
             "additionalProperties": False},
            {"required": ["version", "model", "composition", "horizon", "samples", "seed", "fault_places", "table",
                          "degree"],
             "properties": {"version": {"const": 1}, "model": {"type": "string"},
                            "composition": {"enum": ["max-min", "max-product"]},
                            "horizon": {"type": "integer", "minimum": 1},
                            "samples": {"type": "integer", "minimum": 1}, "seed": {"type": "integer"},
                            "fault_places": {"type": "array", "items": {"type": "string"}},
                            "table": {"type": "array", "items": {
                                "type": "object", "required": ["gamma", "delta", "pairs"],
                                "properties": {"gamma": {"type": "number", "minimum": 0, "maximum": 1},
                                               "delta": {"type": "number", "minimum": 0, "maximum": 1},
                                               "pairs": {"type": "integer", "minimum": 0}},
                                "additionalProperties": False}},
                            "degree": {"type": ["number", "null"], "minimum": 0, "maximum": 1,
                                       "description": "fuzzy diagnosability degree 1 - delta(gamma = 1)"}},
             "additionalProperties": False},
        ],
    },
    "plant check": {
        "$schema": DIALECT,
        "title": "fdd plant check --json",
        "description": "A plant's states, inputs, outputs, parameters, faults, scenarios, equilibrium and ranks.",
        "type": "object",
        "required": ["name", "type", "states", "inputs", "outputs", "parameters", "faults", "scenarios"],
        "properties": {
            "name": {"type": "string"}, "type": {"type": "string"},
            "description": {"type": ["string", "null"]}, "source": {"type": ["string", "null"]},
            "states": {"type": "array", "items": {"type": "object", "required": ["name"]}},
            "inputs": {"type": "array", "items": {"type": "object", "required": ["name"]}},
            "outputs": {"type": "array", "items": {"type": "object", "required": ["name", "measured"]}},
            "parameters": {"type": "array", "items": {"type": "object", "required": ["name", "value"]}},
            "faults": {"type": "array", "items": {"type": "object", "required": ["name", "kind"], "properties": {
                "relative_degree": {"type": ["integer", "null"],
                                    "description": "smallest k with C A^(k-1) E != 0 (linearised; null: the fault "
                                                   "never reaches the measured outputs, or no direction)"},
                "diagnosable": {"type": ["boolean", "null"],
                                "description": "reconstructable from u, y and their derivatives (Definition 5.2, "
                                               "linearised); null for faults without a state direction"}}}},
            "scenarios": {"type": "array", "items": {"type": "string"}},
            "equilibrium": {"type": ["object", "null"], "additionalProperties": {"type": "number"}},
            "linearization": {"type": ["object", "null"]},
            "controllability_rank": {"type": ["integer", "null"]},
            "observability_rank": {"type": ["integer", "null"]},
            "order": {"type": ["integer", "null"]},
        },
    },
}

#: one estimated fault of ``fdd identify --json`` / ``fdd invert --json``, sorted by rank
ESTIMATED_FAULT: dict = {
    "type": "object",
    "required": ["name", "estimate", "percent", "rank", "interval"],
    "properties": {
        "name": {"type": "string", "description": "fault name declared in the spec"},
        "estimate": {"type": "number", "description": "estimated value in the fault's unit"},
        "unit": {"type": "string"},
        "percent": {"type": "number", "description": "estimate in % of the fault's nominal scale"},
        "degree": {"type": "number", "description": "estimate / nominal scale"},
        "rank": {"type": "integer", "minimum": 1, "description": "priority, 1 = largest"},
        "interval": {"type": "array", "items": {"type": "number"},
                     "description": "[lo, hi] in the fault's unit: 95 % from the Jacobian (identify), "
                                    "min/max over the rows (invert)"},
        "spread": {"type": "array", "items": {"type": "number"},
                   "description": "[lo, hi] over the converged starts (identify)"},
        "segments": {"type": "array", "items": {"type": "number"},
                     "description": "estimate per piecewise-constant segment (identify)"},
    },
}

SCHEMAS["identify"] = {
    "$schema": DIALECT,
    "title": "fdd identify --json",
    "description": "System-identification fault estimation (eqs 2-17, 2-18) with priority and degree.",
    "type": "object",
    "required": ["version", "method", "plant", "window", "converged", "cost", "faults", "starts"],
    "properties": {
        "version": {"const": 1},
        "method": {"const": "identification"},
        "plant": {"type": "string"},
        "fit": {"enum": ["states", "outputs"]},
        "signals": {"type": "array", "items": {"type": "string"}},
        "window": {"type": "array", "items": {"type": "number"}},
        "trigger": {"anyOf": [{"type": "null"}, {"type": "object", "required": ["threshold", "time"],
                                                 "properties": {"threshold": {"type": "number"},
                                                                "time": {"type": "number"}}}]},
        "segments": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}},
        "converged": {"type": "boolean"},
        "cost": {"type": "number", "minimum": 0},
        "substeps": {"type": "integer", "minimum": 1},
        "starts": {"type": "array", "items": {
            "type": "object", "required": ["start", "estimate", "cost", "converged", "evaluations"],
            "properties": {"start": {"type": "array", "items": {"type": "number"}},
                           "estimate": {"type": "array", "items": {"type": "number"}},
                           "cost": {"type": "number"}, "converged": {"type": "boolean"},
                           "evaluations": {"type": "integer", "minimum": 0}}}},
        "faults": {"type": "array", "items": ESTIMATED_FAULT},
    },
}

SCHEMAS["invert"] = {
    "$schema": DIALECT,
    "title": "fdd invert --json",
    "description": "Inverse-model leak estimation of a network plant (eqs 2-19 ... 2-21, section 3.6).",
    "type": "object",
    "required": ["version", "method", "plant", "rows", "unknowns", "equations", "rank", "converged", "cost",
                 "unique", "faults"],
    "properties": {
        "version": {"const": 1},
        "method": {"const": "inverse-model"},
        "plant": {"type": "string"},
        "rows": {"type": "integer", "minimum": 1},
        "unknowns": {"type": "integer", "minimum": 0},
        "equations": {"type": "integer", "minimum": 0},
        "rank": {"type": "integer", "minimum": 0},
        "solver": {"enum": ["hybr", "lm"]},
        "measured": {"type": "array", "items": {"type": "string"}},
        "converged": {"type": "boolean"},
        "cost": {"type": "number", "minimum": 0},
        "starts": {"type": "integer", "minimum": 1, "description": "Newton starting points per row"},
        "unique": {"type": "boolean",
                   "description": "false when converged starts reached different leaks (several roots)"},
        "rank_leak_free": {"type": "integer", "minimum": 0,
                           "description": "Jacobian rank at the leak-free start; below 'unknowns': small leaks "
                                          "are not determined"},
        "suggested_measurement": {"type": ["string", "null"],
                                  "description": "a column that would make the leaks unique (or null)"},
        "roots": {"type": "array", "description": "the distinct roots of every row that has several",
                  "items": {"type": "object", "required": ["row", "leaks", "cost", "chosen"],
                            "properties": {"row": {"type": "integer", "minimum": 1,
                                                   "description": "data row, 1 = the first after the header"},
                                           "leaks": {"type": "object",
                                                     "additionalProperties": {"type": "number"}},
                                           "cost": {"type": "number", "minimum": 0},
                                           "chosen": {"type": "boolean",
                                                      "description": "the least-norm root, reported in faults"}}}},
        "faults": {"type": "array", "items": ESTIMATED_FAULT},
    },
}

#: ``fdd extract kmeans|ga --json`` (thesis 5.2.4.3, 6.3.2.1)
_EXTRACT: dict = {
    "type": "object",
    "required": ["version", "method", "plant", "types", "samples", "centres", "sequence", "super_events", "rules",
                 "places", "cost", "cost_curve", "fitness", "rules_file", "diagnoser_file"],
    "properties": {
        "version": {"const": 1},
        "method": {"enum": ["kmeans", "ga"]},
        "plant": {"type": "string"},
        "types": {"type": "integer", "minimum": 1, "description": "fault types simulated (the healthy one included)"},
        "samples": {"type": "integer", "minimum": 1, "description": "residual vectors clustered"},
        "centres": {"type": "integer", "minimum": 1, "description": "sub-events (k-means centres)"},
        "sequence": {"type": "integer", "minimum": 1, "description": "super-event length N"},
        "super_events": {"type": "integer", "minimum": 0},
        "rules": {"type": "integer", "minimum": 0, "description": "one per fault type owning a super event"},
        "places": {"type": "array", "items": {"type": "string"}},
        "cost": {"type": "number", "minimum": 0, "description": "lowest J of eq 5-14"},
        "cost_curve": {"type": "array", "items": {"type": "object", "required": ["centres", "cost"], "properties": {
            "centres": {"type": "integer"}, "cost": {"type": "number"}}},
            "description": "J per centre count when --centres auto swept it"},
        "fitness": {"type": "number", "minimum": 0, "description": "eq 5-13 on the training runs"},
        "rules_file": {"type": "string"},
        "diagnoser_file": {"type": "string"},
        "history": {"type": "array", "items": {"type": "number"}, "description": "ga: best fitness per generation"},
        "kmeans_fitness": {"type": "number", "description": "ga: eq 5-13 of the known (k-means) consequents"},
    },
}
SCHEMAS["extract kmeans"] = {"$schema": DIALECT, "title": "fdd extract kmeans --json", **_EXTRACT}
SCHEMAS["extract ga"] = {"$schema": DIALECT, "title": "fdd extract ga --json", **_EXTRACT}

_TYPES: dict[str, tuple[type, ...]] = {
    "object": (dict,), "array": (list,), "string": (str,), "boolean": (bool,),
    "integer": (int,), "number": (int, float), "null": (type(None),),
}


def _is(value, name: str) -> bool:
    if name in ("integer", "number") and isinstance(value, bool):
        return False
    return isinstance(value, _TYPES[name])


def schema_errors(document, schema: dict, where: str = "$") -> list[str]:
    """Where ``document`` breaks ``schema``, one message per violation (empty if valid).

    Understands ``type``, ``enum``, ``const``, ``properties``, ``required``,
    ``additionalProperties``, ``items``, ``minimum``, ``maximum``, ``pattern``,
    ``anyOf`` and ``oneOf``: what the schemas in :data:`SCHEMAS` use.

    Parameters
    ----------
    document : object
        A parsed JSON document.
    schema : dict
        A JSON Schema.
    where : str
        The JSON path of ``document`` used in the messages.
    """
    import re

    errs: list[str] = []
    types = schema.get("type")
    if types is not None:
        names = [types] if isinstance(types, str) else list(types)
        if not any(_is(document, t) for t in names):
            return [f"{where}: expected {' or '.join(names)}, but found {type(document).__name__}"]
    if "enum" in schema and document not in schema["enum"]:
        errs.append(f"{where}: expected one of {schema['enum']}, but found {document!r}")
    if "const" in schema and document != schema["const"]:
        errs.append(f"{where}: expected {schema['const']!r}, but found {document!r}")
    if isinstance(document, (int, float)) and not isinstance(document, bool):
        if "minimum" in schema and document < schema["minimum"]:
            errs.append(f"{where}: expected at least {schema['minimum']}, but found {document}")
        if "maximum" in schema and document > schema["maximum"]:
            errs.append(f"{where}: expected at most {schema['maximum']}, but found {document}")
    if isinstance(document, str) and "pattern" in schema and not re.search(schema["pattern"], document):
        errs.append(f"{where}: {document!r} does not match {schema['pattern']!r}")
    if isinstance(document, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", []):
            if key not in document:
                errs.append(f"{where}: missing key '{key}'")
        extra = schema.get("additionalProperties", True)
        for key, value in document.items():
            if key in props:
                errs.extend(schema_errors(value, props[key], f"{where}.{key}"))
            elif extra is False:
                errs.append(f"{where}: unexpected key '{key}'")
            elif isinstance(extra, dict):
                errs.extend(schema_errors(value, extra, f"{where}.{key}"))
    if isinstance(document, list) and "items" in schema:
        for i, item in enumerate(document):
            errs.extend(schema_errors(item, schema["items"], f"{where}[{i}]"))
    if "anyOf" in schema and all(schema_errors(document, s, where) for s in schema["anyOf"]):
        errs.append(f"{where}: matches none of the alternatives")
    if "oneOf" in schema:
        matches = sum(not schema_errors(document, s, where) for s in schema["oneOf"])
        if matches != 1:
            errs.append(f"{where}: expected exactly one alternative to match, but {matches} do")
    return errs

#: ``fdd extract kmeans|ga --json``: what the extraction found and where it wrote the specs
_EXTRACT_PROPERTIES: dict = {
    "version": {"const": 1},
    "plant": {"type": "string"},
    "types": {"type": "integer", "minimum": 1, "description": "fault types trained on"},
    "samples": {"type": "integer", "minimum": 0},
    "centres": {"type": "integer", "minimum": 1, "description": "k-means centres (sub-events)"},
    "sequence": {"type": "integer", "minimum": 1, "description": "super-event length N"},
    "super_events": {"type": "integer", "minimum": 0},
    "rules": {"type": "integer", "minimum": 0},
    "places": {"type": "array", "items": {"type": "string"}},
    "cost": {"type": "number", "minimum": 0, "description": "k-means cost J (eq 5-14)"},
    "cost_curve": {"type": "array", "items": {
        "type": "object", "required": ["centres", "cost"],
        "properties": {"centres": {"type": "integer", "minimum": 1}, "cost": {"type": "number"}}}},
    "fitness": {"type": "number"},
    "rules_file": {"type": "string"},
    "diagnoser_file": {"type": "string"},
}
for _method in ("kmeans", "ga"):
    if f"extract {_method}" not in SCHEMAS:
        SCHEMAS[f"extract {_method}"] = {
            "$schema": DIALECT,
            "title": f"fdd extract {_method} --json",
            "description": "Summary of a rule extraction: counts, the k-means cost curve, the fitness and the files "
                           "written." + (" 'history' holds the best fitness per generation." if _method == "ga" else ""),
            "type": "object",
            "required": ["version", "method", "plant", "types", "samples", "centres", "sequence", "super_events",
                         "rules", "places", "cost", "cost_curve", "fitness", "rules_file", "diagnoser_file"],
            "properties": {**_EXTRACT_PROPERTIES, "method": {"const": _method},
                           **({"history": {"type": "array", "items": {"type": "number"}},
                               "kmeans_fitness": {"type": "number"}} if _method == "ga" else {})},
        }
