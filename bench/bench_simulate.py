"""Benchmark: ``fddcli.simulate.run.simulate`` against hand-written ``solve_ivp`` of the same equations.

Two runs, each timed in the same process beside its baseline (best of N):

* a 5 s induction-motor start-up at rated load (LSODA, the spec's tolerances);
* a 1,000 s quadruple-tank run with both PI loops and anti-windup and the
  Scenario I leak at 350 s (RK45, integrated in two segments as fdd does).

Target: fdd within 1.5x of the baseline. Run: ``python bench/bench_simulate.py``.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fddcli.plants import load_plant  # noqa: E402
from fddcli.simulate.run import simulate  # noqa: E402


def pair(fdd, hand, repeat: int):
    """Best-of-``repeat`` wall times of two callables, run alternately so that load on the machine
    hits both alike; returns (fdd seconds, hand seconds, fdd result, hand result)."""
    tf, th, rf, rh = [], [], None, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        rf = fdd()
        tf.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        rh = hand()
        th.append(time.perf_counter() - t0)
    return min(tf), min(th), rf, rh


def motor_baseline(t_eval):
    rs, rr, Lls, Llr, Lm, J, npp = 0.435, 0.816, 0.002, 0.002, 0.06931, 0.089, 2.0
    V, f, TL = 200.0, 60.0, 11.9
    Ls, Lr = Lls + Lm, Llr + Lm
    M = Lm
    sg = 1 - M * M / (Ls * Lr)
    c1 = M * rr / (sg * Ls * Lr * Lr)
    c2 = npp * M / (sg * Ls * Lr)
    c3 = (M * M * rr + Lr * Lr * rs) / (sg * Ls * Lr * Lr)
    c4 = 1 / (sg * Ls)

    def rhs(t, x):
        w, pa, pb, ia, ib, th = x.tolist()
        Te = npp * M / Lr * (pa * ib - pb * ia)
        return np.array([
            (Te - TL) / J,
            -rr / Lr * pa - npp * w * pb + rr / Lr * M * ia,
            -rr / Lr * pb + npp * w * pa + rr / Lr * M * ib,
            c1 * pa + c2 * w * pb - c3 * ia + c4 * V * math.cos(th),
            c1 * pb - c2 * w * pa - c3 * ib + c4 * V * math.sin(th),
            2 * math.pi * f])

    return solve_ivp(rhs, (0, t_eval[-1]), np.zeros(6), method="LSODA", t_eval=t_eval,
                     rtol=1e-6, atol=1e-6, max_step=0.002)


def quad_baseline(t_eval, x0):
    A1, A2, A3, A4 = 28.0, 32.0, 28.0, 32.0
    a1, a2, a3, a4 = 0.071, 0.057, 0.071, 0.057
    kc, g, k1, k2, g1, g2 = 0.5, 981.0, 3.33, 3.35, 0.70, 0.60
    r1, r2 = kc * x0[0], kc * x0[1]
    K1, K2, T1, T2 = 3.0, 2.7, 30.0, 40.0

    def make(leak1):
        def rhs(t, z):
            h1, h2, h3, h4, I1, I2 = z.tolist()
            h1, h2, h3, h4 = (min(max(h, 0.0), 20.0) for h in (h1, h2, h3, h4))
            e1, e2 = r1 - kc * h1, r2 - kc * h2
            v1u, v2u = K1 * e1 + I1, K2 * e2 + I2
            v1, v2 = min(max(v1u, 0.0), 10.0), min(max(v2u, 0.0), 10.0)
            s1, s2, s3, s4 = (math.sqrt(2 * g * h) for h in (h1, h2, h3, h4))
            return np.array([
                g1 * k1 / A1 * v1 - (a1 + leak1) / A1 * s1 + a3 / A1 * s3,
                g2 * k2 / A2 * v2 - a2 / A2 * s2 + a4 / A2 * s4,
                (1 - g2) * k2 / A3 * v2 - a3 / A3 * s3,
                (1 - g1) * k1 / A4 * v1 - a4 / A4 * s4,
                K1 / T1 * e1 + (v1 - v1u) / T1,
                K2 / T2 * e2 + (v2 - v2u) / T2])
        return rhs

    z0 = np.concatenate([x0, [3.0, 3.0]])
    first = t_eval[t_eval < 350]
    s1 = solve_ivp(make(0.0), (0, 350), z0, t_eval=np.append(first, 350), rtol=1e-6, atol=1e-8)
    s2 = solve_ivp(make(0.3 * 0.071), (350, t_eval[-1]), s1.y[:, -1], t_eval=t_eval[t_eval >= 350],
                   rtol=1e-6, atol=1e-8)
    return np.hstack([s1.y[:, :-1], s2.y])


def main() -> int:
    motor = load_plant(ROOT / "specs" / "induction_motor.yaml")
    quad = load_plant(ROOT / "specs" / "quadruple_tank.yaml")
    rows = []

    t_motor = np.arange(3001) / 600.0
    fdd_t, base_t, tr, sol = pair(lambda: simulate(motor, "nominal", t_motor, noise=False),
                                  lambda: motor_baseline(t_motor), 5)
    err = np.abs(tr.x[0] - sol.y[0]).max()
    rows.append(("motor 5 s, LSODA", fdd_t, base_t, err))

    t_quad = np.arange(1001.0)
    fdd_q, base_q, trq, zq = pair(lambda: simulate(quad, "leak_tank1_noiseless", t_quad, noise=False),
                                  lambda: quad_baseline(t_quad, quad.x0), 40)
    errq = np.abs(trq.x - zq[:4]).max()
    rows.append(("quadruple tank 1000 s, 2 PI loops", fdd_q, base_q, errq))

    print(f"{'run':36s} {'fdd s':>8s} {'hand s':>8s} {'ratio':>6s} {'sim s/wall s':>13s} {'max |dx|':>10s}")
    worst = 0.0
    for (name, a, b, e), span in zip(rows, (5.0, 1000.0)):
        ratio = a / b
        worst = max(worst, ratio)
        print(f"{name:36s} {a:8.3f} {b:8.3f} {ratio:6.2f} {span / a:13.1f} {e:10.2e}")
    print(f"target: within 1.5x of the hand-written baseline -> {'met' if worst <= 1.5 else 'NOT met'} "
          f"(worst {worst:.2f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
