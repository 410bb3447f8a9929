"""Issue 26 part 5: the frictions a sixth plant (the three-tank benchmark) hit, one test each."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fddcli import expr as E

REPO = Path(__file__).resolve().parents[1]


# --- sign() in the expression language ------------------------------------------------------------

@pytest.mark.parametrize("x,value", [(-2.5, -1.0), (-1e-300, -1.0), (0.0, 0.0), (-0.0, 0.0), (3.0, 1.0),
                                     (math.inf, 1.0), (-math.inf, -1.0)])
def test_sign_float_and_numpy_forms_agree_with_numpy_sign(x, value):
    f = E.FUNCTIONS["sign"]
    assert f.scalar(x) == value == float(np.sign(x))
    assert float(f.vector(np)(np.array([x]))[0]) == value
    assert E.evaluate(E.parse("sign(x)"), {"x": x}) == value


def test_sign_of_nan_is_nan_in_both_forms():
    assert math.isnan(E.FUNCTIONS["sign"].scalar(math.nan))
    assert math.isnan(float(E.FUNCTIONS["sign"].vector(np)(np.array([math.nan]))[0]))


def test_sign_derivative_is_zero_almost_everywhere():
    from fddcli.estimate.symbolic import diff

    d = diff(E.parse("sign(h1 - h2)*sqrt(abs(h1 - h2))"), "h1", {})
    # d/dh1 [sign(u) sqrt|u|] = sign(u) * sign(u) / (2 sqrt|u|) = 1 / (2 sqrt|u|) away from 0
    for h1, h2 in [(0.5, 0.2), (0.2, 0.5)]:
        got = E.evaluate(d, {"h1": h1, "h2": h2})
        assert got == pytest.approx(1.0 / (2.0 * math.sqrt(abs(h1 - h2))), rel=1e-12)
    assert E.evaluate(diff(E.parse("sign(h1)"), "h1", {}), {"h1": 0.3}) == 0.0


def test_sign_is_suggested_for_close_misspellings():
    for wrong in ("sgn", "signum"):
        with pytest.raises(E.ExprError) as exc:
            E.parse(f"{wrong}(x)")
        assert f"unknown function '{wrong}' (did you mean 'sign'?)" in exc.value.message


def test_sign_in_a_fuzzylite_function_formula_runs_in_the_kernel():
    from fddcli.fl.kernel import fn_value
    from fddcli.fl.lower import _bytecode, parse_function

    tree = parse_function("sign(x - 1) + 2*sign(v)", ["v"], None)
    ops, args = [], []
    _bytecode(tree, {"v": 0}, ops, args)
    stack = np.zeros(16)
    for x, v in [(0.5, 2.0), (1.0, -3.0), (4.0, 0.0)]:
        got = fn_value(np.asarray(ops, np.int64), np.asarray(args, float), 0, len(ops), x, np.array([v]), stack)
        assert got == np.sign(x - 1) + 2 * np.sign(v)


TORRICELLI = """\
fdd: 1
kind: plant
name: pipe
type: ode
parameters: {k: 0.5}
states:
  h1: {initial: 0.2, unit: m}
  h2: {initial: 0.6, unit: m}
inputs:
  q: {nominal: 0.0}
equations:
  h1: q + {flow}
  h2: -({flow})
outputs:
  y1: {expr: h1, nominal: 0.4}
  y2: {expr: h2, nominal: 0.4}
duration: 20
dt: 1
scenarios:
  nominal: {}
"""


def test_a_torricelli_pipe_written_with_sign_simulates_like_the_where_form(tmp_path):
    from fddcli.plants import load_plant
    from fddcli.simulate.run import simulate

    runs = []
    for flow in ("k*sign(h2 - h1)*sqrt(abs(h2 - h1))", "k*where(h2 >= h1, 1, -1)*sqrt(abs(h2 - h1))"):
        p = tmp_path / f"p{len(runs)}.yaml"
        p.write_text(TORRICELLI.replace("{flow}", flow))
        runs.append(simulate(load_plant(str(p)), "nominal", noise=False).y)
    np.testing.assert_allclose(runs[0], runs[1], rtol=1e-9, atol=1e-12)
    assert runs[0][0, -1] == pytest.approx(0.4, abs=2e-3)  # the levels meet: the flow stops at 0


# --- residuals --method parity on an ODE plant is a command-line error ------------------------------

def test_parity_on_an_ode_plant_exits_2_naming_the_option(cli, tmp_path):
    data = tmp_path / "d.csv"
    assert cli("-q", "simulate", REPO / "specs/two_tank.yaml", "-o", data).code == 0
    res = cli("residuals", REPO / "specs/two_tank.yaml", data, "--method", "parity")
    assert res.code == 2 and res.out == ""
    assert ("Error: Invalid value for --method: the parity space method needs a state_space plant, but "
            "'two_tank' is 'ode'; use --method model or luenberger") in res.err.splitlines()


# --- normalised residuals carry no unit ------------------------------------------------------------

def test_normalised_residuals_have_no_unit_and_raw_ones_keep_the_outputs(cli, tmp_path):
    from fddcli.report.inputs import load

    spec = REPO / "specs/quadruple_tank.yaml"
    sim, norm, raw = tmp_path / "sim.csv", tmp_path / "norm.csv", tmp_path / "raw.csv"
    assert cli("-q", "simulate", spec, "--scenario", "leak_tank1_noiseless", "-o", sim).code == 0
    assert cli("-q", "residuals", spec, sim, "-o", norm).code == 0
    assert cli("-q", "residuals", spec, sim, "--raw", "-o", raw).code == 0
    units = load(str(norm)).units
    assert "r.y1" not in units and "r.y2" not in units and units["time"] == "s"
    assert load(str(raw)).units["r.y1"] == "V"


# --- fdd check names a DES model by its name: -------------------------------------------------------

def test_check_prints_a_des_model_by_its_name(cli, tmp_path):
    text = (REPO / "specs/examples/valve_des.yaml").read_text()
    assert "name: valve" in text
    copy = tmp_path / "some_file.yaml"
    copy.write_text(text)
    res = cli("check", copy)
    assert res.code == 0
    assert res.out.startswith(f"{copy}: ok (des): des 'valve': ")
    unnamed = tmp_path / "unnamed_model.yaml"
    unnamed.write_text(text.replace("name: valve\n", ""))
    assert cli("check", unnamed).out.startswith(f"{unnamed}: ok (des): des 'unnamed_model': ")


# --- detect reads a CSV with a column the monitor does not know --------------------------------------

def test_detect_accepts_a_csv_with_an_extra_column(cli, tmp_path):
    sim, mon = tmp_path / "sim.csv", tmp_path / "m.yaml"
    assert cli("-q", "simulate", REPO / "specs/quadruple_tank.yaml", "--seed", "1", "-o", sim).code == 0
    assert cli("-q", "pca", "fit", sim, "--columns", "v1,v2,y1,y2", "-o", mon).code == 0
    lines = sim.read_text().splitlines()
    extra = tmp_path / "extra.csv"
    extra.write_text("\n".join([lines[0] + ",operator_note"] + [ln + ",7" for ln in lines[1:]]) + "\n")
    plain = cli("detect", "-m", mon, sim, "--exit-zero")
    more = cli("detect", "-m", mon, extra, "--exit-zero")
    assert more.code == plain.code == 0
    assert more.out == plain.out  # the same per-sample statistics: the extra column is not read
    assert more.err.splitlines()[0] == "warning: ignored 1 column the monitor was not fitted on: 'operator_note'"
    assert more.err.splitlines()[1:] == plain.err.splitlines()


# --- des abstract from a kind: plant spec -----------------------------------------------------------

def _plant_des(tmp_path, **change):
    """The two-tank DES spec with its abstraction built from the shipped plant spec instead."""
    import shutil

    shutil.copy(REPO / "specs/two_tank.yaml", tmp_path / "two_tank.yaml")
    text = (REPO / "specs/two_tank_des.yaml").read_text()
    text = text[:text.index("  computed:")]
    text = text.replace("  model: two_tank\n", "  model: two_tank.yaml\n")
    text = text.replace("  parameters: {F: 5, A: 2, s: 0.3, g: 9.8}\n", "")
    for old, new in change.items():
        assert old in text
        text = text.replace(old, new)
    p = tmp_path / "plant_des.yaml"
    p.write_text(text)
    return p


def test_des_abstract_from_a_plant_spec_gives_the_builtin_two_tank_abstraction(cli, tmp_path):
    from fddcli import api

    builtin = api.abstract(str(REPO / "specs/two_tank_des.yaml"))
    plant = api.abstract(str(_plant_des(tmp_path)))
    b, p = builtin, plant
    assert p.source == "simulated" and b.places == p.places and b.events == p.events
    np.testing.assert_array_equal(p.structure, b.structure)  # eq 4-22 from the plant spec's equations
    np.testing.assert_array_equal(p.stays, b.stays)
    # the built-in keeps its Table 4.3 agreement; the plant's transitions are the same pairs
    assert {(r.from_, r.to, tuple(r.fdd)) for r in plant.transitions} == \
        {(r.from_, r.to, tuple(r.fdd)) for r in builtin.transitions if r.fdd}
    res = cli("des", "abstract", _plant_des(tmp_path))
    assert res.code == 0 and res.out.startswith("from,to,fdd,thesis,agree\n")
    assert "transition entries between 9 cells of plant spec 'two_tank.yaml'" in res.err


def test_des_abstract_plant_errors_are_positioned(cli, tmp_path):
    res = cli("check", _plant_des(tmp_path, **{"model: two_tank.yaml": "model: nothing.yaml"}))
    assert res.code == 3
    assert ":23:10: error[E510]: 'abstraction.model' must be 'two_tank' or a plant spec file, but " \
           "'nothing.yaml' is neither" in res.err
    res = cli("check", _plant_des(tmp_path, **{"e3: [1, 0]": "e3: [1, 0, 1]"}))
    assert res.code == 3
    assert "error[E510]: the inputs of 'e3' must be 2 values (u1, u2), but found '[1.0, 0.0, 1.0]'" in res.err
    res = cli("check", _plant_des(tmp_path, **{"  samples: 4\n": "  samples: 4\n  states: [h1, hh2]\n"}))
    assert res.code == 3 and "unknown state 'hh2' of plant 'two_tank' (did you mean 'h2'?)" in res.err
