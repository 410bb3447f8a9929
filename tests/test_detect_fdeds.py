"""The event-based (FDEDS) Luenberger observer of eq 5-11 and ``fdd residuals --method fdeds``."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

from fddcli import api
from fddcli.des.model import load_model
from fddcli.des.run import simulate
from fddcli.detect.fdeds_observer import (
    design_fdeds_gain,
    fdeds_data,
    fdeds_loss_and_gradient,
    known_events,
    linearize,
    run_fdeds_observer,
    train_fdeds_gain,
)
from fddcli.errors import DataError, NumericalError
from fddcli.data import read_table

MODEL = "specs/examples/actuator_fdeds.yaml"
WEAR = "specs/examples/actuator_fdeds_wear.csv"
# the shipped rule base: dG/dt = beta - alpha - G, dP/dt = 1 - G - P
A = np.array([[-1.0, 0.0], [-1.0, -1.0]])
B_ALPHA = np.array([-1.0, 0.0])
C_P = np.array([[0.0, 1.0]])


@pytest.fixture(scope="module")
def model():
    return load_model(MODEL)


def _data(model, tmp_path, t_fault=None, q0=(0.5, 0.5), wear=0.4, n=301):
    t = np.round(np.arange(n) * 0.05, 10)
    alpha = np.where(t >= (np.inf if t_fault is None else t_fault), wear, 0.0)
    mu = np.column_stack([alpha, np.ones(n)])
    q = simulate(model, np.array([q0]), mu[None])[0][:n]
    path = tmp_path / "d.csv"
    rows = np.column_stack([t, mu, q])
    path.write_text("time,alpha,beta,G,P\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows) + "\n")
    return str(path), q


def test_linearisation_and_kalman_gain_of_the_rule_base(model):
    mu0 = np.array([0.0, 1.0])
    np.testing.assert_allclose(linearize(model, model.initial, mu0), A, atol=1e-8)
    L = design_fdeds_gain(model, np.array([1]), mu0)
    p = solve_continuous_are(A.T, C_P.T, np.eye(2), np.eye(1))   # independent: L = P Cᵀ R⁻¹
    np.testing.assert_allclose(L, p @ C_P.T, atol=1e-9)
    assert np.all(np.linalg.eigvals(A - L @ C_P).real < 0)
    assert known_events(model).tolist() == [False, True]          # alpha is an unobservable fault event


def test_observer_state_converges_to_the_places_on_fault_free_data(model, tmp_path):
    path, truth = _data(model, tmp_path)
    data = fdeds_data(model, read_table(path), ["P"])
    L = design_fdeds_gain(model, data.measured, data.mu[0])
    q_hat, y_hat = run_fdeds_observer(model, data, L)
    # without clipping the Euler error obeys e[k+1] = (I + dt (A - L C)) e[k] exactly
    step = np.eye(2) + 0.05 * (A - L @ C_P)
    e = [truth[0] - q_hat[0]]
    for _ in range(300):
        e.append(step @ e[-1])
    np.testing.assert_allclose(truth - q_hat, np.array(e), atol=1e-12)
    np.testing.assert_allclose(e[0], [-0.5, 0.5])
    # the unmeasured place G is reconstructed from P alone
    assert np.abs(truth[200:] - q_hat[200:]).max() < 1e-4
    np.testing.assert_allclose(y_hat[:, 0], q_hat[:, 1])


@pytest.mark.parametrize("integrator", ["euler", "solve_ivp"])
def test_a_fault_event_drives_the_residual_to_its_predicted_value(model, tmp_path, integrator):
    path, _ = _data(model, tmp_path, t_fault=5.0)
    data = fdeds_data(model, read_table(path), ["P"])
    L = design_fdeds_gain(model, data.measured, data.mu[0])
    _, y_hat = run_fdeds_observer(model, data, L, integrator=integrator)
    r = data.y[:, 0] - y_hat[:, 0]
    # the observer gives the unknown wear membership 0: e' = (A - LC) e + B_alpha 0.4, r = C e
    r_inf = float(-(C_P @ np.linalg.solve(A - L @ C_P, B_ALPHA * 0.4))[0])
    assert r_inf == pytest.approx(0.23094, abs=1e-5)
    assert abs(r[-1] - r_inf) < 1e-4
    assert abs(r[99]) < 2e-3 and r[-1] > 100 * abs(r[99])   # t = 4.95: converged, no fault yet
    assert np.abs(r[:100]).max() == pytest.approx(0.5)   # the initial error only


def test_shipped_example_data_is_the_model_run(model, tmp_path):
    path, q = _data(model, tmp_path, t_fault=5.0)
    np.testing.assert_allclose(read_table(WEAR).data, read_table(path).data, rtol=0, atol=1e-12)


def test_cli_fdeds_residuals_and_states(cli, model):
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P", "--states")
    assert res.code == 0
    lines = res.out.splitlines()
    assert lines[0] == "time,r.P,q.G,q.P"
    assert len(lines) == 302
    first = [float(v) for v in lines[1].split(",")]
    assert first == [0.0, 0.5, 1.0, 0.0]            # q̃(0) is the model's initial state
    last = [float(v) for v in lines[-1].split(",")]
    assert last[0] == 15.0 and last[1] == pytest.approx(0.23094, abs=1e-4)
    assert "fdeds observer of 'actuator_fdeds' over 301 samples (dt 0.05), measured P" in res.err


def test_cli_default_measures_every_place_in_the_data_and_reads_stdin(cli):
    text = open(WEAR).read()
    res = cli("residuals", MODEL, "-", "--method", "fdeds", stdin=text)
    assert res.code == 0 and res.out.splitlines()[0] == "time,r.G,r.P"


def test_cli_observer_file_gain(cli, tmp_path, model):
    obs = tmp_path / "o.yaml"
    obs.write_text("fdd: 1\nkind: observer\nfdd_version: '0.1.0'\nplant: actuator_fdeds\nmethod: place\n"
                   "states: [G, P]\nmeasured: [P]\ngain:\n  - [0.5]\n  - [1.0]\n")
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P", "--observer", obs)
    assert res.code == 0
    data = fdeds_data(model, read_table(WEAR), ["P"])
    _, y_hat = run_fdeds_observer(model, data, np.array([[0.5], [1.0]]))
    got = np.array([[float(v) for v in ln.split(",")] for ln in res.out.splitlines()[1:]])
    np.testing.assert_allclose(got[:, 1], data.y[:, 0] - y_hat[:, 0], atol=1e-15)
    obs.write_text(obs.read_text().replace("measured: [P]", "measured: [G]"))
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P", "--observer", obs)
    assert res.code == 3
    assert res.err.strip() == (f"{obs}:7:11: error[E707]: observer outputs 'G' differ from the plant's "
                               "measured outputs 'P'")


def test_cli_pole_placement(cli, model):
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P", "--gain", "place",
              "--poles", "-3,-4")
    assert res.code == 0
    from fddcli.detect.observers import place_gain

    L = place_gain(A, C_P, [-3, -4])
    data = fdeds_data(model, read_table(WEAR), ["P"])
    _, y_hat = run_fdeds_observer(model, data, L)
    assert float(res.out.splitlines()[-1].split(",")[1]) == pytest.approx(data.y[-1, 0] - y_hat[-1, 0], abs=1e-12)


def _bad(tmp_path, text):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("text,message", [
    ("time,alpha,G\n0,0,1\n0.1,0,1\n",
     ":1: error: missing column 'beta' that the observer of model 'actuator_fdeds' needs (time, its "
     "observable events and the measured places)"),
    ("time,beta\n0,1\n0.1,1\n",
     ":1: error: no measured place: the data has no column named after a place of model 'actuator_fdeds' "
     "('G', 'P')"),
    ("time,beta,P\n0,1,0\n0.1,1,0\n0.3,1,0\n",
     ":4: error: the fdeds observer needs 'time' to increase by a constant step (its integration step), "
     "but the step changes here"),
    ("time,beta,P\n0,1,0\n0.1,1.5,0\n",
     ":3: error: membership '1.5' of event 'beta' is outside [0, 1]"),
    ("time,beta,P\n0,1,0\n0.1,1,-0.2\n",
     ":3: error: membership '-0.2' of place 'P' is outside [0, 1]"),
    ("time,beta,P\n0,1,0\n",
     ":2: error: expected at least 2 rows of data"),
])
def test_cli_bad_data(cli, tmp_path, text, message):
    path = _bad(tmp_path, text)
    res = cli("residuals", MODEL, path, "--method", "fdeds")
    assert res.code == 4
    assert res.err.strip() == path + message


def test_cli_bad_command_line_and_spec(cli, tmp_path):
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "Q")
    assert res.code == 2
    assert "unknown place 'Q'; the model declares 'G', 'P'" in res.err
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--gain", "place", "--poles", "-1")
    assert res.code == 2
    assert "--gain place needs --poles with 2 values, one per place" in res.err
    res = cli("residuals", "specs/two_tank.yaml", WEAR, "--method", "fdeds")
    assert res.code == 3
    assert res.err.strip() == ("specs/two_tank.yaml:2:7: error[E112]: spec kind 'plant' is not accepted here; "
                               "expected 'fdeds'")


def test_cli_observer_file_of_another_kind(cli):
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--observer", MODEL)
    assert res.code == 3
    assert res.err.strip() == (f"{MODEL}:2:7: error[E112]: spec kind 'fdeds' is not accepted here; "
                               "expected 'observer'")


# not L = 0 and not L_G > 0: from q0 = [1, 0], L_G >= 0 keeps G clipped at 1, where dJ/dL_G = 0 (a kink at 0);
# solve_ivp (about 3 s a run of five integrations) at one gain only
@pytest.mark.parametrize("integrator,rel,gain", [
    ("euler", 1e-6, [[-0.19], [0.54]]), ("euler", 1e-6, [[-0.3], [0.2]]), ("euler", 1e-6, [[-2.0], [5.0]]),
    ("solve_ivp", 1e-3, [[-2.0], [5.0]])])
def test_fdeds_sensitivity_gradient_matches_finite_differences(model, tmp_path, integrator, rel, gain):
    path, _ = _data(model, tmp_path)
    data = fdeds_data(model, read_table(path), ["P"])
    gain = np.array(gain)
    loss, grad = fdeds_loss_and_gradient(model, data, gain, integrator)
    _, y_hat = run_fdeds_observer(model, data, gain, integrator=integrator)
    # J is the observer's own error (solve_ivp: the augmented system takes its own adaptive steps)
    assert loss == pytest.approx(np.mean((data.y - y_hat) ** 2), rel=1e-12 if integrator == "euler" else 1e-6)
    for i in range(2):
        step = np.zeros_like(gain)
        step[i, 0] = 1e-5
        jp, _ = fdeds_loss_and_gradient(model, data, gain + step, integrator)
        jm, _ = fdeds_loss_and_gradient(model, data, gain - step, integrator)
        assert grad[i, 0] == pytest.approx((jp - jm) / 2e-5, rel=rel)
    assert np.abs(grad).min() > 1e-5   # a gradient that is really there


def test_fdeds_training_lowers_the_loss_over_epochs(model, tmp_path):
    path, _ = _data(model, tmp_path)
    data = fdeds_data(model, read_table(path), ["P"])
    seen = []
    res = train_fdeds_gain(model, data, np.zeros((2, 1)), 300.0, 8, 1e-6, report=lambda k, j: seen.append((k, j)))
    assert res.losses[0] == pytest.approx(0.0210809, abs=1e-7)   # L = 0: the model run open loop
    assert all(b < a for a, b in zip(res.losses, res.losses[1:]))
    assert res.losses[-1] < 0.07 * res.losses[0]
    assert seen == list(enumerate(res.losses, start=1)) and not res.converged
    # the returned gain is the one whose loss was measured last
    assert fdeds_loss_and_gradient(model, data, res.gain)[0] == pytest.approx(res.losses[-1], rel=1e-12)
    # and it beats the Kalman gain on the training data
    kalman = design_fdeds_gain(model, data.measured, data.mu[0])
    assert res.losses[-1] < 0.2 * fdeds_loss_and_gradient(model, data, kalman)[0]


def test_fdeds_training_stops_on_convergence(model, tmp_path):
    path, _ = _data(model, tmp_path)
    data = fdeds_data(model, read_table(path), ["P"])
    res = train_fdeds_gain(model, data, np.zeros((2, 1)), 300.0, 50, 5e-3)
    assert res.converged and len(res.losses) < 50
    assert abs(res.losses[-2] - res.losses[-1]) <= 5e-3 * res.losses[-1]


def test_cli_trained_fdeds_observer_residual_rises_after_wear(cli, model, tmp_path):
    path, _ = _data(model, tmp_path)
    obs = tmp_path / "observer.yaml"
    res = cli("observer", "train", MODEL, path, "--measured", "P", "--learning-rate", "300", "--epochs", "6",
              "-o", obs)
    assert res.code == 0 and res.out == ""
    assert "epoch 1: loss 0.0210809" in res.err and "epoch 6: loss" in res.err
    assert "did not converge after 6 epochs: loss 0.0210809 -> " in res.err
    text = obs.read_text()
    assert ('plant: "actuator_fdeds"\nmethod: trained\nstates: ["G", "P"]\nmeasured: ["P"]\n' in text)
    from fddcli.spec.document import load_spec

    spec = load_spec(str(obs), expected=("observer",)).model
    L = np.array(spec.gain)
    assert len(spec.losses) == 6 and spec.learning_rate == 300.0 and spec.converged is False
    res = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P", "--observer", obs)
    assert res.code == 0
    r = np.array([float(ln.split(",")[1]) for ln in res.out.splitlines()[1:]])
    kal = cli("residuals", MODEL, WEAR, "--method", "fdeds", "--measured", "P")
    r_kal = np.array([float(ln.split(",")[1]) for ln in kal.out.splitlines()[1:]])
    # as with the Kalman gain, r.P settles at -C (A - LC)^-1 B_alpha 0.4 after the wear event at t = 5 ...
    r_inf = float(-(C_P @ np.linalg.solve(A - L @ C_P, B_ALPHA * 0.4))[0])
    assert r[-1] == pytest.approx(r_inf, abs=1e-6) and r_inf == pytest.approx(0.0281, abs=1e-3)
    assert r_kal[-1] == pytest.approx(0.23094, abs=1e-5)
    # ... far above its value just before the fault; the trained gain forgets q0 faster (smaller r at 4.95 s)
    assert r[99] < 1e-5 < abs(r_kal[99]) and r[-1] > 1000 * r[99]
    assert np.all(np.linalg.eigvals(np.eye(2) + 0.05 * (A - L @ C_P)).__abs__() < 1)   # a stable Euler observer


def test_cli_fdeds_training_divergence_is_exit_5(cli, model, tmp_path):
    path, _ = _data(model, tmp_path)
    res = cli("observer", "train", MODEL, path, "--measured", "P", "--learning-rate", "1e5", "--epochs", "5")
    assert res.code == 5 and res.out == ""
    assert res.err.endswith("error: observer training diverged at epoch 2: loss '0.17735' (best '0.0210809'); "
                            "lower --learning-rate\n")
    data = fdeds_data(model, read_table(path), ["P"])
    with pytest.raises(NumericalError, match=r"^observer training diverged at epoch 2: loss '0.17735'"):
        train_fdeds_gain(model, data, np.zeros((2, 1)), 1e5, 5, 1e-4)


def test_cli_fdeds_training_bad_command_line_and_spec(cli, tmp_path, model):
    path, _ = _data(model, tmp_path)
    res = cli("observer", "train", MODEL, path, "--measured", "Q")
    assert res.code == 2 and "unknown place 'Q'; the model declares 'G', 'P'" in res.err
    res = cli("observer", "train", "specs/two_tank.yaml", path, "--measured", "P")
    assert res.code == 2
    assert "--measured applies to an fdeds model only; a plant declares its measured outputs" in res.err
    rules = "specs/examples/actuator_fdeds_rules.yaml"
    res = cli("observer", "train", rules, path)
    assert res.code == 3
    assert res.err.strip() == (f"{rules}:2:7: error[E112]: spec kind 'fuzzy' is not accepted here; "
                               "expected 'plant' or 'fdeds'")
    res = cli("observer", "train", MODEL, _bad(tmp_path, "time,beta,P\n0,1,0\n0.1,1.5,0\n"))
    assert res.code == 4 and res.err.strip().endswith(":3: error: membership '1.5' of event 'beta' is outside [0, 1]")


def test_cli_fdeds_training_from_the_kalman_gain_to_stdout(cli, model, tmp_path):
    path, _ = _data(model, tmp_path)
    res = cli("observer", "train", MODEL, path, "--measured", "P", "--init", "kalman", "--epochs", "1")
    assert res.code == 0
    data = fdeds_data(model, read_table(path), ["P"])
    kalman = design_fdeds_gain(model, data.measured, data.mu[0])
    assert f"epoch 1: loss {fdeds_loss_and_gradient(model, data, kalman)[0]:.6g}" in res.err
    assert "epoch 1: loss 0.011066" in res.err
    rows = [ln for ln in res.out.splitlines() if ln.startswith("  - [")]
    np.testing.assert_array_equal([[float(ln[5:-1])] for ln in rows], kalman)   # one epoch: the start gain


@pytest.mark.parametrize("integrator", ["euler", "solve_ivp"])
def test_the_streamed_observer_gives_the_one_pass_bytes_in_any_chunking(tmp_path, cli, integrator):
    from fddcli.data import write_table

    spec = tmp_path / "model.yaml"
    text = Path(MODEL).read_text()
    spec.write_text(text.replace("\ndt: 0.05", f"\ndt: 0.05\nintegrator: {integrator}") if integrator != "euler"
                    else text)
    for folder in ("actuator_fdeds_rules.yaml",):
        (tmp_path / folder).write_text((Path(MODEL).parent / folder).read_text())
    for kw, flags in (({"measured": ["P"], "states": True}, ["--measured", "P", "--states"]), ({}, [])):
        table = api.residuals(str(spec), WEAR, method="fdeds", **kw)
        write_table(list(table.columns), table.data, str(tmp_path / "one.csv"))
        want = (tmp_path / "one.csv").read_text()
        for n in ("1", "7", "65536"):
            res = cli("residuals", str(spec), WEAR, "--method", "fdeds", "--chunk-rows", n, *flags)
            assert res.code == 0 and res.out == want, n
        res = cli("residuals", str(spec), "-", "--method", "fdeds", "--chunk-rows", "7", *flags,
                  stdin=Path(WEAR).read_text())
        assert res.code == 0 and res.out == want


@pytest.mark.parametrize("row,edit,message", [
    (50, lambda c: [str(float(c[0]) + 0.01)] + c[1:], "the fdeds observer needs 'time' to increase by a constant "
                                                     "step (its integration step), but the step changes here"),
    (40, lambda c: c[:2] + ["1.5"] + c[3:], "membership '1.5' of event 'beta' is outside [0, 1]"),
    (9, lambda c: c[:4] + ["-0.25"], "membership '-0.25' of place 'P' is outside [0, 1]"),
])
def test_the_streamed_observer_finds_a_bad_row_in_a_later_chunk(cli, tmp_path, row, edit, message):
    lines = Path(WEAR).read_text().splitlines()
    lines[row - 1] = ",".join(edit(lines[row - 1].split(",")))
    path = _bad(tmp_path, "\n".join(lines) + "\n")
    with pytest.raises(DataError) as one_pass:
        api.residuals(MODEL, path, method="fdeds")
    assert one_pass.value.render() == f"{path}:{row}: error: {message}"
    res = cli("residuals", MODEL, path, "--method", "fdeds", "--chunk-rows", "7", "-o", str(tmp_path / "out.csv"))
    assert res.code == 4 and res.err.strip() == one_pass.value.render()
    assert not (tmp_path / "out.csv").exists()
