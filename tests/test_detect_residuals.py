"""Residual generators: parity space, Luenberger observers, gain training, ``fdd residuals``."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from fddcli.cli.app import main
from fddcli.detect.observers import (
    _loss_and_gradient,
    design_gain,
    kalman_gain,
    place_gain,
    run_observer,
    train_gain,
)
from fddcli.detect.residuals import Signals, extended_observability, input_toeplitz, parity_matrices
from fddcli.errors import NumericalError
from fddcli.plants import plant_from_text
from fddcli.simulate.run import simulate

LIN = """fdd: 1
kind: plant
name: lin2
type: state_space
states:
  x1: {initial: 0}
  x2: {initial: 0}
inputs:
  u: {nominal: 1}
outputs:
  y1: {nominal: 2}
matrices:
  A: [[-1.0, 0.5], [0.0, -2.0]]
  B: [[0.0], [1.0]]
  C: [[1.0, 0.0]]
  D: [[0.0]]
faults:
  sens: {kind: sensor, output: y1, description: sensor gain fault}
duration: 10
dt: 0.05
scenarios:
  nominal:
    inputs: {u: {steps: [[0, 1], [3, -1], [6, 2]]}}
  bias:
    inputs: {u: {steps: [[0, 1], [3, -1], [6, 2]]}}
    faults: {sens: {value: 0.3, start: 5}}
"""

NONLIN = """fdd: 1
kind: plant
name: tank
type: ode
parameters: {k: 0.8}
states:
  h: {initial: 1.0}
  v: {initial: 0.0}
inputs:
  q: {nominal: 1.0}
equations:
  h: q - k*sqrt(h) + 0.2*v
  v: -v + h - 1
outputs:
  y: {expr: h, nominal: 2}
solver: {method: RK45, rtol: 1.0e-8, atol: 1.0e-10, max_step: 0.05}
duration: 6
dt: 0.05
scenarios:
  nominal:
    inputs: {q: {sine: {amplitude: 0.3, frequency: 0.3, offset: 1.0}}}
"""


def _csv(path, traj):
    names, data = traj.columns()
    path.write_text(",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in data) + "\n")
    return str(path)


def test_parity_relations_annihilate_the_state_and_match_a_simulation():
    a = np.array([[0.9, 0.1, 0.0], [0.0, 0.8, 0.2], [0.0, 0.0, 0.7]])
    b = np.array([[0.0], [0.5], [1.0]])
    c = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    d = np.array([[0.0], [0.1]])
    s = 3
    w, h = parity_matrices(a, b, c, d, s)
    gamma = extended_observability(a, c, s)
    assert w.shape == (6, 6 - np.linalg.matrix_rank(gamma))
    np.testing.assert_allclose(w.T @ gamma, 0, atol=1e-12)
    # eq 2-2 checked against scipy's simulation: Y_k = Γ x_(k-s+1) + H U_k
    rng = np.random.default_rng(0)
    u = rng.standard_normal((40, 1))
    _, y, x = signal.dlsim((a, b, c, d, 1.0), u, x0=rng.standard_normal(3))
    k = 20
    yk = y[k - s + 1:k + 1].ravel()
    uk = u[k - s + 1:k + 1].ravel()
    np.testing.assert_allclose(yk, gamma @ x[k - s + 1] + h @ uk, atol=1e-12)
    assert np.abs(w.T @ (yk - h @ uk)).max() < 1e-12
    assert input_toeplitz(a, b, c, d, s)[2:4, 0:1].tolist() == (c @ b).tolist()


def test_place_and_kalman_gains():
    a = np.array([[0.0, 1.0], [-2.0, -0.3]])
    c = np.array([[1.0, 0.0]])
    gain = place_gain(a, c, [-4.0, -5.0])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(a - gain @ c).real), [-5.0, -4.0], atol=1e-9)
    q, r = np.eye(2), np.array([[0.5]])
    lc = kalman_gain(a, c, q, r, discrete=False)
    from scipy.linalg import solve_continuous_are

    p = solve_continuous_are(a.T, c.T, q, r)
    np.testing.assert_allclose(lc, p @ c.T / 0.5)
    assert np.all(np.linalg.eigvals(a - lc @ c).real < 0)
    ad = np.array([[1.0, 0.1], [-0.2, 0.97]])
    ld = kalman_gain(ad, c, q, r, discrete=True)
    # the Riccati difference equation iterated to its fixed point gives the same predictor gain
    pk = np.eye(2)
    for _ in range(5000):
        kk = ad @ pk @ c.T @ np.linalg.inv(c @ pk @ c.T + r)
        pk = ad @ pk @ ad.T + q - kk @ (c @ pk @ ad.T)
    np.testing.assert_allclose(ld, kk, rtol=1e-8)


def test_luenberger_observer_forgets_a_wrong_initial_state():
    plant = plant_from_text(LIN)
    traj = simulate(plant, "nominal", noise=False)
    sig = Signals(traj.t, traj.u, traj.y)
    gain = design_gain(plant, "place", [-6.0, -7.0])
    x_hat, y_hat = run_observer(plant, sig, gain, x0=np.array([2.0, -1.0]))
    assert np.abs(x_hat[:, 0] - traj.x[:, 0]).max() > 1.0
    np.testing.assert_allclose(x_hat[:, -40:], traj.x[:, -40:], atol=1e-4)
    np.testing.assert_allclose(y_hat[:, -40:], traj.y[:, -40:], atol=1e-4)


def test_sensitivity_gradient_matches_finite_differences():
    plant = plant_from_text(NONLIN)
    traj = simulate(plant, "nominal", x0=np.array([1.6, 0.3]), noise=False)
    sig = Signals(traj.t, traj.u, traj.y)
    gain = np.array([[0.4], [0.1]])
    _, grad = _loss_and_gradient(plant, sig, gain)
    for i in range(2):
        step = np.zeros_like(gain)
        step[i, 0] = 1e-3  # smaller steps drown in the adaptive solver's noise
        jp, _ = _loss_and_gradient(plant, sig, gain + step)
        jm, _ = _loss_and_gradient(plant, sig, gain - step)
        assert grad[i, 0] == pytest.approx((jp - jm) / 2e-3, rel=2e-2)


def test_training_lowers_the_output_error_and_divergence_is_exit_5(tmp_path, capsys, monkeypatch):
    plant = plant_from_text(NONLIN)
    traj = simulate(plant, "nominal", x0=np.array([1.6, 0.3]), noise=False)
    sig = Signals(traj.t, traj.u, traj.y)
    res = train_gain(plant, sig, np.zeros((2, 1)), learning_rate=2.0, epochs=15, tol=1e-3)
    assert res.losses[-1] < 0.3 * res.losses[0]
    assert all(b <= a * 1.0001 for a, b in zip(res.losses, res.losses[1:]))
    spec = tmp_path / "tank.yaml"
    spec.write_text(NONLIN)
    data = _csv(tmp_path / "train.csv", traj)
    obs = tmp_path / "obs.yaml"
    code = main(["observer", "train", str(spec), data, "--epochs", "4", "--learning-rate", "2", "-o", str(obs)])
    err = capsys.readouterr().err
    assert code == 0 and "epoch 1: loss" in err and "epoch 4: loss" in err
    text = obs.read_text()
    assert "kind: observer" in text and "method: trained" in text
    code = main(["residuals", str(spec), data, "--method", "luenberger", "--observer", str(obs)])
    out, _ = capsys.readouterr()
    assert code == 0 and out.splitlines()[0] == "time,r.y"
    # a loss that grows 10x per step (too large a learning rate) stops the training at epoch 4
    import fddcli.detect.observers as obs_mod

    losses = iter([1.0, 10.0, 100.0, 1000.0, 1e4])
    monkeypatch.setattr(obs_mod, "_loss_and_gradient", lambda p, s, g: (next(losses), np.ones_like(g)))
    code = main(["observer", "train", str(spec), data, "--learning-rate", "1e4", "--epochs", "10"])
    _, err = capsys.readouterr()
    assert code == 5
    assert err.endswith("error: observer training diverged at epoch 4: loss '1000' (best '1'); "
                        "lower --learning-rate\n")
    monkeypatch.setattr(obs_mod, "_loss_and_gradient", lambda p, s, g: (float("nan"), np.ones_like(g)))
    with pytest.raises(NumericalError, match=r"^observer training diverged at epoch 1: loss 'nan' \(best 'inf'\)"):
        train_gain(plant, sig, np.zeros((2, 1)), 1.0, 3, 1e-6)


def test_residuals_cli_model_parity_luenberger(tmp_path, capsys):
    plant = plant_from_text(LIN)
    spec = tmp_path / "lin.yaml"
    spec.write_text(LIN)
    data = _csv(tmp_path / "bias.csv", simulate(plant, "bias", noise=False))
    outs = {}
    for method, extra in (("model", []), ("parity", ["--order", "3"]),
                          ("luenberger", ["--gain", "place", "--poles", "-4,-5"])):
        code = main(["residuals", str(spec), data, "--method", method, *extra])
        out, _ = capsys.readouterr()
        assert code == 0
        lines = out.splitlines()
        outs[method] = np.array([[float(c) if c else np.nan for c in ln.split(",")] for ln in lines[1:]])
        assert lines[0] == ("time,r.parity1" if method == "parity" else "time,r.y1")
    for method, r in outs.items():
        t, res = r[:, 0], r[:, 1]
        before, after = np.nanmax(np.abs(res[(t > 0.5) & (t < 4.9)])), np.nanmax(np.abs(res[t > 5.2]))
        assert after > 5 * before, method
    # model residuals are normalised by the nominal value 2 and stay in [-1, 1]
    assert np.nanmax(np.abs(outs["model"][:, 1])) <= 1.0


def test_residuals_errors(tmp_path, capsys):
    spec = tmp_path / "lin.yaml"
    spec.write_text(LIN)
    f = tmp_path / "d.csv"
    f.write_text("time,u\n0,1\n0.1,1\n")
    assert main(["residuals", str(spec), str(f)]) == 4
    assert capsys.readouterr().err == (f"{f}:1: error: missing column 'y1' that plant 'lin2' needs (time, its "
                                       "inputs and its measured outputs)\n")
    f.write_text("time,u,y1\n0,1,0\n0,1,0\n")
    assert main(["residuals", str(spec), str(f)]) == 4
    assert capsys.readouterr().err == f"{f}:3: error: 'time' must increase from row to row\n"
    f.write_text("time,u,y1\n0,1,0\n0.05,1,0\n")
    assert main(["residuals", str(spec), str(f), "--method", "luenberger", "--gain", "place"]) == 2
    assert "--gain place needs --poles with 2 values, one per state" in capsys.readouterr().err
    nl = tmp_path / "tank.yaml"
    nl.write_text(NONLIN)
    f.write_text("time,q,y\n0,1,1\n0.05,1,1\n")
    # the method does not fit the plant: a bad command line (exit 2), not bad data (issue 26)
    assert main(["residuals", str(nl), str(f), "--method", "parity"]) == 2
    assert ("Error: Invalid value for --method: the parity space method needs a state_space plant, but "
            "'tank' is 'ode'; use --method model or luenberger") in capsys.readouterr().err.splitlines()


def test_sampled_inputs_from_a_table_view_are_held_contiguous_and_give_the_same_run():
    """A CSV table's columns are strided views; np.interp copies a strided array on every call,
    which made ``fdd residuals`` quadratic in the number of samples (20,000 rows: 28.5 s, now 8.7 s).
    Held contiguous, the run is the one of contiguous copies, bit for bit."""
    from fddcli.simulate.run import Samples, resolve

    plant = plant_from_text(NONLIN)
    table = np.empty((121, 3))
    table[:, 0] = np.arange(121) * 0.05
    table[:, 1] = 1.0 + 0.3 * np.sin(table[:, 0])
    t, u = table[:, 0], table[:, 1][None, :]  # views with a stride of 3 floats, like Table.column
    assert not t.flags["C_CONTIGUOUS"]
    run = resolve(plant, None, t, inputs=u)[0]
    held = [s for s in run.inputs if isinstance(s, Samples)]
    assert held and all(s.t.flags["C_CONTIGUOUS"] and s.values.flags["C_CONTIGUOUS"] for s in held)
    assert run.t_eval.flags["C_CONTIGUOUS"]
    strided = simulate(plant, None, t, inputs=u, noise=False).y
    copied = simulate(plant, None, t.copy(), inputs=u.copy(), noise=False).y
    assert strided.tobytes() == copied.tobytes()
    # one step of dh/dt = q - k sqrt(h) + 0.2 v from h = 1, v = 0, q = 1: h(0.05) is about 1 + 0.05 * 0.2
    assert strided[0, 0] == 1.0 and abs(strided[0, 1] - 1.01) < 1e-3
