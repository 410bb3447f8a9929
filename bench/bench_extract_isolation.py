"""How often the diagnoser ``fdd extract kmeans`` writes with every default diagnoses correctly (issue 26).

Per plant (default: three_tank, dc_motor, cstr): the extraction with every default, then its
diagnosis (``fdd simulate | fdd residuals | fdd diagnose``, the faults it ranks) of

* healthy: the open- and closed-loop healthy scenarios, seeds 1-5 (a false alarm: the detector
  fired or a fault was isolated);
* shipped: every faulty scenario of the spec, seeds 1 and 2;
* resized: every faulty scenario with its fault at 10, 30, 60 and 90 % of its far bound, seed 1;
* negative: a fault whose bounds straddle 0 at the same fractions of its negative bound, seed 1.

A run is correct when exactly one place is isolated and it stands for the true fault alone, or for
a group that holds it and that ``fdd structure isolability`` proves not isolable (the grading rule
of docs/workflows/extract-rules.md). Each miss is listed. Accuracy, not time: the wall clock of the
whole plant is printed beside it, and the extraction's own time is bench_extract_new_plants.py's.

Run: python bench/bench_extract_isolation.py [--plants three_tank,dc_motor,cstr]
"""
from __future__ import annotations

import argparse
import contextlib
import io
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def residual_table(fdd, plant, scenario: str, seed: int):
    from fddcli.data import Table

    names, data = fdd.simulate(plant, scenario, seed=seed).columns()
    return fdd.residuals(plant, Table(tuple(names), np.asarray(data, float), f"{scenario}.csv"))


def measure(name: str) -> None:
    import fddcli.api as fdd
    from fddcli.api.structure import isolability
    from fddcli.cli.app import main

    t0 = time.perf_counter()
    spec = str(REPO / "specs" / f"{name}.yaml")
    plant = fdd.load_plant(spec)
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stderr(io.StringIO()):
        assert main(["-q", "extract", "kmeans", spec, "-o", f"{tmp}/rules.yaml"]) == 0
        diag = fdd.load_diagnoser(f"{tmp}/rules_diagnoser.yaml")
    groups = [set(g) for g in isolability(spec).ambiguity_groups if len(g) > 1]

    def correct(faults, fault: str) -> bool:
        if len(faults) != 1:
            return False
        stands = set(faults[0].to_dict().get("group", [faults[0].name]))
        return stands == {fault} or (fault in stands and stands in groups)

    alarms = 0
    for scenario in ("nominal", "nominal_pi"):
        for seed in range(1, 6):
            d = fdd.diagnose(diag, residual_table(fdd, plant, scenario, seed))
            alarms += d.detected_at is not None or bool(d.faults)
    counts = {"shipped": [0, 0], "resized": [0, 0], "negative": [0, 0]}
    misses = []

    def grade(kind: str, scenario: str, fault: str, seed: int) -> None:
        faults = fdd.diagnose(diag, residual_table(fdd, plant, scenario, seed)).faults
        ok = correct(faults, fault)
        counts[kind][0] += ok
        counts[kind][1] += 1
        if not ok:
            misses.append(f"{scenario}/{seed}: {', '.join(f.name for f in faults) or 'none'}")

    faulty = [s for s, sc in plant.scenarios.items() if sc.faults]
    added = []
    try:
        for scenario in faulty:
            sc = plant.scenarios[scenario]
            (fault, event), = sc.faults.items()
            for seed in (1, 2):
                grade("shipped", scenario, fault, seed)
            lo, hi = plant.faults[fault].bounds
            far = hi if abs(hi) >= abs(lo) else lo
            sizes = [("resized", f * far) for f in (0.1, 0.3, 0.6, 0.9)]
            sizes += [("negative", f * lo) for f in (0.1, 0.3, 0.6, 0.9) if lo < 0 < hi]
            for kind, value in sizes:
                key = f"{scenario}@{value:g}"
                plant.scenarios[key] = sc.model_copy(update={"faults": {fault: event.model_copy(
                    update={"value": value, "percent": None})}})
                added.append(key)
                grade(kind, key, fault, 1)
    finally:
        for key in added:
            plant.scenarios.pop(key, None)
    print(f"{name}: false alarms {alarms} of 10 healthy runs; "
          + "; ".join(f"{k} {a}/{n}" for k, (a, n) in counts.items() if n)
          + f" ({time.perf_counter() - t0:.0f} s wall)")
    for m in misses:
        print(f"  missed {m}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plants", default="three_tank,dc_motor,cstr", help="shipped plant specs, comma-separated")
    for name in ap.parse_args().plants.split(","):
        measure(name)


if __name__ == "__main__":
    main()
