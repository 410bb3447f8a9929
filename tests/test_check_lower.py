"""Per spec kind a check that collects every issue before a lowering that cannot fail (issue 30).

The plant, DES/FDES/FDEDS and diagnoser builders run ``check_<kind>`` then
``lower_<kind>``: the check returns the issues the builder raises, in the same
order; the lowering holds no E-code and raises nothing of its own.
"""
from __future__ import annotations

import ast
import inspect
import re
from pathlib import Path

import pytest

from fddcli.errors import SpecError
from fddcli.spec.document import load_text

SPECS = Path(__file__).resolve().parent.parent / "specs"

SS = """\
fdd: 1
kind: plant
name: ss
type: state_space
states: {x1: {}, x2: {}}
inputs: {u1: {}}
outputs: {y1: {}}
matrices:
  A: [[0, 1], [-1, -1]]
  B: [[0], [1]]
  C: [[1, 0]]
faults:
  gain: {kind: parameter, entries: {A: [[1, 1]], B: [[1, 0]]}}
scenarios:
  nominal: {duration: 1, dt: 0.1}
"""

DES = """\
fdd: 1
kind: fdes
places: [a, b]
events: [go, back]
transitions:
  - {from: a, to: b, event: go, degree: 0.7}
  - {from: b, to: a, event: back}
initial: {a: 1.0}
"""


def test_a_parameter_fault_entry_outside_its_matrix_is_an_issue_not_a_crash():
    from fddcli.plants.build import build, check_plant

    loaded = load_text(SS.replace("[[1, 1]]", "[[1, 7]]"), "ss.yaml", ("plant",))
    issues = check_plant(loaded.model, loaded.smap)
    assert [i.render() for i in issues] == [
        "ss.yaml:13:41: error[E620]: fault 'gain': entry [1, 7] is outside matrix 'A' of shape 2×2 (0-based indices)"]
    with pytest.raises(SpecError) as exc:
        build(loaded.model, loaded.smap)
    assert exc.value.issues == issues


def test_the_plant_check_finds_what_the_build_raises_and_nothing_on_a_good_plant():
    from fddcli.plants.build import build, check_plant, lower_plant

    good = load_text(SS, "ss.yaml", ("plant",))
    assert check_plant(good.model, good.smap) == []
    plant = lower_plant(good.model)
    # the parameter fault scales A[1, 1] = -1 and B[1, 0] = 1: dA = -A on that entry (eq 1-10)
    assert plant.dmatrices["A"][0].tolist() == [[0.0, 0.0], [0.0, 1.0]]
    assert plant.dmatrices["B"][0].tolist() == [[0.0], [-1.0]]
    bad = load_text(SS.replace("B: [[0], [1]]", "B: [[0, 1], [1]]").replace("y1: {}", "y1: {}, y2: {}"),
                    "ss.yaml", ("plant",))
    issues = check_plant(bad.model, bad.smap)
    assert [i.code for i in issues] == ["E610", "E610"]
    with pytest.raises(SpecError) as exc:
        build(bad.model, bad.smap)
    assert exc.value.issues == issues


def test_the_des_check_collects_every_issue_and_the_lowering_builds_the_matrices():
    from fddcli.des.model import check_des, lower, lower_des

    good = load_text(DES, "m.yaml", ("fdes",))
    assert check_des(good) == []
    auto = lower_des(good)
    assert auto.structure[0].tolist() == [[0.0, 0.7], [0.0, 0.0]]
    assert auto.structure[1].tolist() == [[0.0, 0.0], [1.0, 0.0]]
    assert (auto.dt, auto.integrator, auto.sites, auto.rules, auto.abstraction) == (0.1, "euler", None, None, None)
    text = DES.replace("to: b, event: go, degree: 0.7", "to: c, event: gone, degree: 1.5").replace("{a: 1.0}", "{z: 1}")
    bad = load_text(text, "m.yaml", ("fdes",))
    issues = check_des(bad)
    assert [(i.code, i.span.line) for i in issues] == [("E501", 6), ("E502", 6), ("E504", 6), ("E501", 8)]
    with pytest.raises(SpecError) as exc:
        lower(bad)
    assert exc.value.issues == issues


def test_the_diagnoser_check_is_what_the_build_raises():
    from fddcli.diagnose.build import build, check_diagnoser
    from fddcli.spec.document import load_spec

    assert check_diagnoser(load_spec(SPECS / "motor_diagnoser.yaml", ("diagnoser",))) == []
    text = (SPECS / "motor_diagnoser.yaml").read_text()
    bad = load_text(text.replace("    current_residual: {threshold", "    nosuch: {threshold", 1),
                    str(SPECS / "motor_diagnoser.yaml"), ("diagnoser",))
    issues = check_diagnoser(bad)
    assert [i.code for i in issues][:1] == ["E808"] and "unknown source 'nosuch'" in issues[0].message
    with pytest.raises(SpecError) as exc:
        build(bad)
    assert exc.value.issues == issues


@pytest.mark.parametrize("module,names", [
    ("fddcli.plants.build", ("lower_plant", "_plant", "_lower_ode", "_lower_ss", "_lower_faults")),
    ("fddcli.plants.network_build", ("lower_network", "_base", "_columns")),
    ("fddcli.des.model", ("lower_des", "_initial")),
    ("fddcli.des.fdeds", ("bind_rules",)),
    ("fddcli.diagnose.build", ("lower_diagnoser", "_lower_rule_spec")),
    ("fddcli.compile.lower", ("lower",)),
])
def test_no_lowering_holds_an_e_code_or_raises(module, names):
    import importlib

    mod = importlib.import_module(module)
    for name in names:
        tree = ast.parse(inspect.getsource(getattr(mod, name)).lstrip())
        codes = [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)
                 and re.fullmatch(r"E\d{3}", n.value)]
        raises = [n for n in ast.walk(tree) if isinstance(n, ast.Raise)]
        assert not codes and not raises, f"{module}.{name}: {codes} {len(raises)} raise"
