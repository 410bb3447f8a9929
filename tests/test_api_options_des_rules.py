"""One function per command for eval, des run, observability, αβ and diagnosability (issue 30).

Without ``output`` the call returns the in-memory result; with it the same stream writes the rows
and returns the run summary. The frozen option objects check their values where they are made, name
the library's parameters, and the command line prints its flags from the same message.
"""
from dataclasses import replace

import numpy as np
import pytest

import fddcli.api as fdd
from fddcli.api.des import AlphaBetaOptions, DiagnosabilityOptions, EvolveOptions, ObservabilityOptions
from fddcli.api.rules import EvaluateOptions
from fddcli.errors import OptionError, UsageError, command_line_text

ACT = "specs/examples/actuator_fdes.yaml"
WINDING = "specs/motor_winding.yaml"
DATA = "data/motor_residuals.csv"


@pytest.mark.parametrize("make, param, text, flag_text", [
    (lambda: EvaluateOptions(fmt="xls"), "fmt", "fmt must be one of", "--format must be one of"),
    (lambda: EvolveOptions(integrator="rk4"), "integrator", "expected 'euler' or 'solve_ivp', but found 'rk4'", None),
    (lambda: EvolveOptions(dt=0.0), "dt", "expected a step length > 0, but found '0'", None),
    (lambda: ObservabilityOptions(empty="zero"), "empty", "expected 'error' or 'nan', but found 'zero'", None),
    (lambda: ObservabilityOptions(composition="max"), "composition",
     "expected 'max-min' or 'max-product', but found 'max'", None),
    (lambda: ObservabilityOptions(threshold=1.5), "threshold", "expected a level in [0, 1], but found '1.5'", None),
    (lambda: AlphaBetaOptions(alphas="0.5,x"), "alphas", "expected comma-separated numbers, but found '0.5,x'", None),
    (lambda: AlphaBetaOptions(alphas=(0.5, 2.0)), "alphas", "expected levels in [0, 1]", None),
    (lambda: AlphaBetaOptions(horizon=0), "horizon", "horizon must be at least 1, but found '0'",
     "--horizon must be at least 1"),
    (lambda: DiagnosabilityOptions(gammas=""), "gammas", "expected levels in [0, 1], but found ''", None),
    (lambda: DiagnosabilityOptions(samples=0), "samples", "samples must be at least 1", "--samples must be"),
])
def test_an_option_object_refuses_a_bad_value_naming_the_parameter(make, param, text, flag_text):
    with pytest.raises(UsageError) as err:
        make()
    assert text in str(err.value)
    if isinstance(err.value, OptionError):
        assert err.value.param == param and err.value.option == "--" + param.replace("_", "-")
    else:  # a Named message: the library names the parameter, the command line its flag
        assert "--" not in str(err.value) and flag_text in command_line_text(err.value.args[0])


def test_options_or_fields_not_both():
    with pytest.raises(TypeError, match="EvaluateOptions"):
        fdd.evaluate(WINDING, DATA, options=EvaluateOptions(system="fdes"), system="fdes")
    opts = AlphaBetaOptions(alphas=[0.9, "1"], composition="max-product")
    assert opts.alphas == (0.9, 1.0) and opts == AlphaBetaOptions(alphas="0.9,1", composition="max-product")


def test_eval_streamed_to_a_file_is_the_in_memory_evaluation(tmp_path):
    one = fdd.evaluate(WINDING, DATA, system="fdes")
    out = tmp_path / "out.csv"
    run = fdd.evaluate(WINDING, DATA, str(out), options=EvaluateOptions(system="fdes", chunk_rows=7))
    got = np.loadtxt(out, delimiter=",", skiprows=1)
    assert run.X is None and run.Y is None and run.samples == one.samples == 50
    np.testing.assert_array_equal(got, np.hstack([one.X, one.Y]))
    assert out.read_text().split("\n", 1)[0] == ",".join([*one.inputs, *one.output_names])
    for name, r in run.outputs.items():  # chunked sums: the mean to rounding, the extremes exactly
        assert (r.min, r.max) == (one.outputs[name].min, one.outputs[name].max)
        assert r.mean == pytest.approx(one.outputs[name].mean, rel=1e-14)


def test_des_run_streamed_in_chunks_is_the_in_memory_run(tmp_path):
    events = tmp_path / "ev.csv"
    rng = np.random.default_rng(3)
    mu = rng.dirichlet(np.ones(3), size=11)
    events.write_text("time,alpha,beta,sigma\n" + "".join(f"{k},{a},{b},{c}\n" for k, (a, b, c) in enumerate(mu)))
    whole = fdd.evolve(ACT, str(events))
    out = tmp_path / "st.csv"
    done = fdd.evolve(ACT, str(events), str(out), chunk_rows=3)
    auto = done.model
    assert whole.columns == ("step", "time", "G", "P") and whole.data.shape == (12, 4)
    np.testing.assert_array_equal(np.loadtxt(out, delimiter=",", skiprows=1), whole.data)
    assert auto.name == whole.model.name and done.dead is None and len(whole.dead) == 0
    # the state carried across chunks is eq 4-1's recurrence: row k + 1 = max-min of row k with F(e_k)
    from fddcli.des.evolve import step

    q = whole.data[:, 2:]
    np.testing.assert_array_equal(q[1:], step(q[:-1], auto.structure, mu, "max-min"))


def test_observability_streamed_is_the_in_memory_one_and_eq_4_31(tmp_path):
    rng = np.random.default_rng(4)
    q = rng.uniform(size=(30, 3))
    q[4] = 0.0
    states = tmp_path / "q.csv"
    states.write_text("time,a,b,c\n" + "".join(f"{i},{r[0]},{r[1]},{r[2]}\n" for i, r in enumerate(q)))
    opts = ObservabilityOptions(places=["a", "c"], composition="max-product", empty="nan", threshold=0.4)
    one = fdd.observability(str(states), options=opts)
    out = tmp_path / "fo.csv"
    streamed = fdd.observability(str(states), str(out), options=replace(opts, chunk_rows=4))
    sel = q[:, [0, 2]]
    top, second = sel.max(axis=1), sel.min(axis=1)
    want = np.where(top > 0, 1 - second, np.nan)                      # max-product: FO = 1 - q2 (eq 4-31)
    np.testing.assert_array_equal(one.fo, want)
    np.testing.assert_array_equal(np.genfromtxt(out, delimiter=",", skip_header=1)[:, 1], want)  # NaN: empty
    assert streamed.fo is None and streamed.undefined_rows == one.undefined_rows == [6]
    assert streamed.places == one.places == ["a", "c"] and streamed.rows_below == one.rows_below


def test_sampled_tables_take_their_option_objects():
    ab = fdd.alpha_beta(ACT, horizon=3, alphas="0.5,1", samples=150, seed=2)
    again = fdd.alpha_beta(ACT, options=AlphaBetaOptions(horizon=3, alphas=(0.5, 1), samples=150, seed=2))
    assert ab.to_dict() == again.to_dict() and [r.alpha for r in ab.table] == [0.5, 1.0] and ab.composition == "max-min"
    assert ab.table[0].pairs >= ab.table[1].pairs and ab.table[0].beta >= ab.table[1].beta
    gd = fdd.diagnosability("specs/examples/motor_places.yaml",
                            options=DiagnosabilityOptions(gammas="0.5,1", samples=100, horizon=2))
    assert [r.gamma for r in gd.table] == [0.5, 1.0] and gd.degree == 1.0 - gd.table[1].delta
    with pytest.raises(UsageError, match="indicator events need a crisp"):
        fdd.diagnosability("specs/examples/motor_places.yaml", indicators=["x"], samples=10)


def test_the_command_line_prints_the_flags_of_the_same_checks(cli, tmp_path):
    r = cli("observability", "--model", ACT, "--alphas", "0.5,x")
    assert r.code == 2 and "Invalid value for --alphas: expected comma-separated numbers, but found '0.5,x'" in r.err
    r = cli("des", "run", ACT, "data/actuator_events.csv", "--integrator", "rk4")
    assert r.code == 2 and "Invalid value for --integrator: expected 'euler' or 'solve_ivp', but found 'rk4'" in r.err
    r = cli("eval", "--rules", WINDING, "--system", "fdes", DATA, "--format", "xls")
    assert r.code == 2 and r.err.startswith("error: --format must be one of")
