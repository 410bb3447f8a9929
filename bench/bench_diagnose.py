"""Recurrent diagnoser throughput: the 73-rule bearing FDES run over one long series and a fleet.

Prints time steps/s of fdd's compiled recurrent loop (places fed back as rule
inputs) for one series of 1,000,000 steps and for 1,000 motors x 10,000
steps, and the ratio to the same diagnoser stepped with scikit-fuzzy's
``ControlSystemSimulation`` (one ``compute()`` per step), measured in this run.

    python bench/bench_diagnose.py [--steps N] [--fleet B T] [--skfuzzy-steps M]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import sys  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from skfuzzy_oracle import control_simulation  # noqa: E402

from fddcli.compile.check import check_fuzzy
from fddcli.diagnose.build import build
from fddcli.diagnose.engine import run_rule_program
from fddcli.spec.document import load_spec

SPEC = Path(__file__).resolve().parent.parent / "specs" / "motor_bearing.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--fleet", type=int, nargs=2, default=(1000, 10_000))
    ap.add_argument("--skfuzzy-steps", type=int, default=200)
    args = ap.parse_args()
    loaded = load_spec(SPEC)
    diag = build(loaded)
    form = diag.form("fdes")[1]
    prog = form.program
    rng = np.random.default_rng(0)
    print(f"bearing FDES: {form.rules} rules, {len(diag.source_names)} residual inputs, "
          f"{len(diag.place_names)} places fed back")

    def series(b, t):
        # a slowly drifting residual pair in [0, 1] (random walk, clipped)
        return np.clip(np.cumsum(rng.normal(0, 0.01, (b, t, 2)), axis=1) + 0.3, 0, 1)

    small = series(1, 1000)
    run_rule_program(prog, small[0], np.ones(1000, bool), np.ones(1000), diag.q0, False)  # compile
    data = series(1, args.steps)[0]
    t0 = time.perf_counter()
    hist = run_rule_program(prog, data, np.ones(args.steps, bool), np.ones(args.steps), diag.q0, False)
    one = args.steps / (time.perf_counter() - t0)
    print(f"fdd, one series of {args.steps} steps: {one:,.0f} steps/s")
    B, T = args.fleet
    fleet = series(B, T)
    t0 = time.perf_counter()
    run_rule_program(prog, fleet, np.ones((B, T), bool), np.ones((B, T)), diag.q0, False)
    many = B * T / (time.perf_counter() - t0)
    print(f"fdd, fleet of {B} x {T} steps: {many:,.0f} steps/s")

    checked = check_fuzzy(loaded)["fdes"]
    sim = control_simulation(checked)
    M = args.skfuzzy_steps
    q = {"zero_bearing": float(diag.q0[1]), "bearing": float(diag.q0[0])}
    ref = np.empty((M, 2))
    t0 = time.perf_counter()
    for k in range(M):
        sim.input["speed_residual"] = data[k, 0]
        sim.input["current_residual"] = data[k, 1]
        sim.input["zero_bearing"] = q["zero_bearing"]
        sim.input["bearing"] = q["bearing"]
        try:
            sim.compute()
            q = {"bearing": sim.output["bearing_next"], "zero_bearing": sim.output["zero_bearing_next"]}
        except (ValueError, KeyError):  # no rule fired: scikit-fuzzy raises, MATLAB/fdd take the midpoint
            q = {"bearing": 0.5, "zero_bearing": 0.5}
        ref[k] = q["bearing"], q["zero_bearing"]
    sk = M / (time.perf_counter() - t0)
    print(f"scikit-fuzzy ControlSystemSimulation, {M} steps: {sk:,.1f} steps/s")
    diff = np.abs(ref - hist[:M]).max()
    print(f"max |fdd - scikit-fuzzy| over those steps: {diff:.2e} (scikit-fuzzy integrates the output shape)")
    print(f"ratio fdd/scikit-fuzzy: one series {one / sk:,.0f}x, fleet {many / sk:,.0f}x")


if __name__ == "__main__":
    main()
