"""Benchmark of fault estimation: fdd identify / fdd invert beside hand-written scipy solutions.

Quadruple tank, Scenario I data (sigma 0.1 noise), 4 unknowns, 100 s window [355, 455]:
  fdd          - RK4 over the samples with forward sensitivities (exact Jacobian), TRF
  fdd 2-point  - the same residual and solver with least_squares' 2-point differences
  hand-written - numpy rhs on the replayed inputs, TRF with differences, three integrators:
                 solve_ivp RK45 rtol 1e-6 (differences of an adaptive solver: too noisy),
                 solve_ivp RK45 rtol 1e-8 with diff_step 1e-3 (a fair chance: rtol 1e-10 takes ~40 s),
                 a fixed-step RK4 with fdd's step (smooth in the leaks)
Gas pipeline, Table 3.7 Scenario II (23 x 23):
  same solver - scipy.optimize.root hybr / lm on fdd's system from the same start, analytic Jacobian
                vs the solver's own finite differences
  end to end  - fdd's invert (checks, closed-form start, analytic Jacobian; 1 and 5 starts) vs a
                hand-written residual with root hybr and its finite-difference Jacobian
fdd draws its identification start uniformly in the bounds (seed 0); the hand-written fits start
at half the bounds. Run: python bench/bench_estimate.py
"""
from __future__ import annotations

import fnmatch
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares, root

from fddcli.estimate.identify import IdentifyOptions, identify
from fddcli.estimate.invert import InvertOptions, _row_values, _start_point, _System, invert, structure
from fddcli.estimate.sensitivity import build_model
from fddcli.data import Table
from fddcli.plants import load_plant
from fddcli.plants.build import build
from fddcli.simulate.run import simulate
from fddcli.spec.document import load_spec


def best_of(fn, n=3):
    out, best = None, np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def tank():
    loaded = load_spec("specs/quadruple_tank.yaml", ("plant",))
    plant = build(loaded.model, loaded.smap)
    traj = simulate(plant, "leak_tank1", np.arange(0.0, 456.0), seed=0)
    names, data = traj.columns()
    table = Table(tuple(names), data, "<sim>")
    model = build_model(plant, list(plant.faults), loaded.model)
    sel = traj.t >= 355
    t, U, X = traj.t[sel], traj.u[:, sel], traj.x[:, sel]
    P = dict(zip(plant.param_names, plant.params))
    A = np.array([P["A1"], P["A2"], P["A3"], P["A4"]])
    a = np.array([P["a1"], P["a2"], P["a3"], P["a4"]])
    g, k1, k2, g1, g2 = P["g"], P["k1"], P["k2"], P["gamma1"], P["gamma2"]

    def rhs(tt, h, leak):
        v1, v2 = np.interp(tt, t, U[0]), np.interp(tt, t, U[1])
        s = np.sqrt(2 * g * np.maximum(h, 0.0))
        return np.array([g1 * k1 / A[0] * v1 - (a[0] + leak[0]) / A[0] * s[0] + a[2] / A[0] * s[2],
                         g2 * k2 / A[1] * v2 - (a[1] + leak[1]) / A[1] * s[1] + a[3] / A[1] * s[3],
                         (1 - g2) * k2 / A[2] * v2 - (a[2] + leak[2]) / A[2] * s[2],
                         (1 - g1) * k1 / A[3] * v1 - (a[3] + leak[3]) / A[3] * s[3]])

    def resid_rk45(leak, rtol, atol):
        sol = solve_ivp(rhs, (t[0], t[-1]), X[:, 0], t_eval=t, args=(leak,), rtol=rtol, atol=atol)
        return (sol.y - X).ravel()

    def run_fdd(jacobian):
        return identify(plant, model, table, IdentifyOptions(window=(355, 455), starts=1, jacobian=jacobian))

    sub = run_fdd("sensitivity").substeps

    def resid_rk4(leak):
        """Classical RK4, ``sub`` steps per sample, inputs linear between samples (fdd's discretisation)."""
        x = X[:, 0].copy()
        out = np.empty_like(X)
        out[:, 0] = x
        for i in range(t.size - 1):
            h = (t[i + 1] - t[i]) / sub
            for j in range(sub):
                ta = t[i] + j * h
                k1_ = rhs(ta, x, leak)
                k2_ = rhs(ta + h / 2, x + h / 2 * k1_, leak)
                k3_ = rhs(ta + h / 2, x + h / 2 * k2_, leak)
                k4_ = rhs(ta + h, x + h * k3_, leak)
                x = x + h / 6 * (k1_ + 2 * k2_ + 2 * k3_ + k4_)
            out[:, i + 1] = x
        return (out - X).ravel()

    def fit(resid, **kw):
        return least_squares(resid, a / 2, bounds=(0, a), method="trf", x_scale=a, **kw)

    runs = {
        "fdd, sensitivities": (lambda: run_fdd("sensitivity"), 5),
        "fdd, 2-point on its own RK4": (lambda: run_fdd("2-point"), 5),
        "scipy RK45 rtol 1e-6, 2-point": (lambda: fit(lambda v: resid_rk45(v, 1e-6, 1e-8)), 1),
        "scipy RK45 rtol 1e-8, diff_step 1e-3": (lambda: fit(lambda v: resid_rk45(v, 1e-8, 1e-10),
                                                             diff_step=1e-3), 1),
        f"numpy RK4 ({sub} steps/sample), 2-point": (lambda: fit(resid_rk4), 1),
    }
    times = {}
    for name, (fn, n) in runs.items():
        dt, res = best_of(fn, n)
        times[name] = dt
        hand = not name.startswith("fdd")
        est = res.x if hand else res.values[:, 0]
        nfev = res.nfev if hand else res.starts[0].evaluations
        print(f"  {name:40s} {dt * 1e3:8.1f} ms  {nfev:3d} evaluations  a_leak % = {np.round(100 * est / a, 2)}")
    fdd = times["fdd, sensitivities"]
    print(f"  same solver and integrator, sensitivities vs 2-point: {times['fdd, 2-point on its own RK4'] / fdd:.1f}x")
    for name in list(runs)[2:]:
        print(f"  fdd (sensitivities) vs hand-written {name}: {times[name] / fdd:.1f}x")


def pipeline():
    plant = load_plant("specs/gas_pipeline.yaml")
    names, data = simulate(plant, "multiple_234").columns()
    table = Table(tuple(names), data, "<sim>")
    measure = ["P_*", "Q_*", "Ps_*", "Qs_*", "qin_p3"]
    net, info = plant.network, plant.network_spec
    row = dict(zip(names, data[0]))
    K = len(net.pipes)
    Pk = np.array([row[f"P_{n}"] for n in info.base.nodes])
    dk = np.array([-row["Qs_n1"]] + [row[f"Q_{n}"] for n in info.base.nodes[1:]])
    qflow = np.abs(info.nominal_flow) / 100.0
    k3 = 2 * info.base.pipes.index("p3")

    def fun(z):
        P = np.concatenate([Pk, z[:K // 2]])
        q = z[K // 2:K // 2 + K].copy()
        q[k3] = row["qin_p3"]
        d = np.concatenate([dk, z[K // 2 + K:] * qflow])
        return net.residual(P, q, d) / 1e6

    def fun_sq(z):
        # the measured qin_p3 is not an unknown: 23 unknowns for 23 equations
        zz = np.insert(z, K // 2 + k3, row["qin_p3"])
        return fun(zz)

    start = np.concatenate([(Pk[info.base.src] + Pk[info.base.dst]) / 2, np.delete(np.repeat(info.nominal_flow, 2), k3),
                            np.zeros(6)])

    def baseline():
        return root(fun_sq, start, method="hybr")

    # the same solver on fdd's system (same residual, same start), analytic Jacobian vs differences
    cols = [c for c in names if any(fnmatch.fnmatchcase(c, p) for p in measure)]
    leaks = tuple(plant.faults)
    st = structure(plant, cols, leaks)
    system = _System(plant, st)
    P, q, d = _row_values(table, st, 0, system.N, system.K)
    Pf, qf, df = _start_point(plant, system, P, d, np.zeros(len(leaks)), leaks)
    z0 = system.pack(Pf, qf, df, np.zeros(len(leaks)))
    solvers = {}
    for how in ("hybr", "lm"):
        for jac in ("analytic", "differences"):
            def solve(how=how, jac=jac):
                return root(system.residual, z0, args=(P, q, d), method=how,
                            jac=system.jacobian if jac == "analytic" else None,
                            options={"xtol": 1e-12} if how == "hybr" else {"xtol": 1e-12, "ftol": 1e-14})
            solvers[how, jac] = best_of(solve, 20)
    print("  the same Newton solver on fdd's 23 x 23 system from the same start:")
    for how in ("hybr", "lm"):
        (ta, sa), (tf, sf) = solvers[how, "analytic"], solvers[how, "differences"]
        print(f"    {how:4s}  analytic {ta * 1e3:6.2f} ms ({sa.nfev} residuals, {sa.get('njev', 0)} Jacobians)   "
              f"differences {tf * 1e3:6.2f} ms ({sf.nfev} residuals)   speed-up {tf / ta:.1f}x   "
              f"leaks {np.round(sa.x[system.slices[3]], 3)} / {np.round(sf.x[system.slices[3]], 3)}")
    t_fdd, res = best_of(lambda: invert(plant, table, InvertOptions(measure=measure, starts=1)), 20)
    t_fdd5, res5 = best_of(lambda: invert(plant, table, InvertOptions(measure=measure, starts=5)), 10)
    t_base, sol = best_of(baseline, 20)
    print("  end to end:")
    print(f"    fdd invert, 1 start (checks + analytic Jacobian)  {t_fdd * 1e3:6.2f} ms  leaks = "
          f"{np.round(res.values[0], 3)}")
    print(f"    fdd invert, 5 starts (the default; uniqueness)     {t_fdd5 * 1e3:6.2f} ms  unique = {res5.unique}")
    print(f"    hand-written root hybr (FD Jacobian)              {t_base * 1e3:6.2f} ms  leaks = "
          f"{np.round(sol.x[-6:], 3)} (success {sol.success}, {sol.nfev} evaluations)")
    print(f"    speed-up of fdd (1 start) over the hand-written baseline: {t_base / t_fdd:.1f}x; "
          f"with 5 starts: {t_base / t_fdd5:.2f}x")


if __name__ == "__main__":
    print("quadruple tank, Scenario I, 4 unknowns, 100 s window:")
    tank()
    print("gas pipeline, Table 3.7 Scenario II, 23 unknowns:")
    pipeline()
