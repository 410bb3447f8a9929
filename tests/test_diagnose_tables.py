"""Diagnoser rule-form details of section 6.2.3: gated event tables (``when``), the reversed reading
of a rule base's labels (``reverse_labels``) and FDES outputs of several rule bases on one place."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from fddcli.cli.app import main

SPECS = Path(__file__).resolve().parent.parent / "specs"

HEAD = """fdd: 1
kind: diagnoser
sources:
  - name: s
    column: s
    labels:
      - {name: LO, mf: trimf, params: [-1, 0, 1]}
      - {name: HI, mf: trimf, params: [0, 1, 2]}
events:
  names: [a, b]
places:
  - {name: z1, initial: %s}
  - {name: z2, initial: %s}
  - {name: p, initial: 0, threshold: 0.5}
"""
TERMS = """      terms:
        - {name: ZC, mf: trimf, params: [-0.2, 0, 0.2]}
        - {name: SC, mf: trimf, params: [0.2, 0.4, 0.6]}
        - {name: BC, mf: trimf, params: [0.6, 0.8, 1.0]}
"""


def _run(capsys, tmp_path: Path, text: str, s: np.ndarray, *args) -> dict:
    spec, data = tmp_path / "d.yaml", tmp_path / "r.csv"
    spec.write_text(text)
    data.write_text("time,s\n" + "".join(f"{k * 0.01:.2f},{v}\n" for k, v in enumerate(s)))
    capsys.readouterr()
    main(["diagnose", "--rules", str(spec), str(data), "--json", "--exit-zero", *args])
    return {p["name"]: p["final"] for p in json.loads(capsys.readouterr().out)["places"]}


@pytest.mark.parametrize("z1, z2, moves", [("0", "0", False), ("0", "0.3", True), ("0.3", "0", True)])
def test_when_gates_an_event_table_by_the_or_of_its_places(capsys, tmp_path, z1, z2, moves):
    # IF a AND (z1 OR z2) THEN p changes 'BC' (centroid 0.8): no change while both places are 0
    text = HEAD % (z1, z2) + "fdeds:\n  tables:\n    - place: p\n      range: [-1, 1]\n      when: [z1, z2]\n" \
        + TERMS + "      rules: {a: BC, b: ZC}\n"
    final = _run(capsys, tmp_path, text, np.zeros(11), "--kind", "fdeds")
    # eleven steps of 0.01 s (the first sample counts one sample time) at rate 0.8 (event a fully)
    assert final["p"] == pytest.approx(0.088 if moves else 0.0, abs=1e-9)


def test_when_takes_the_minimum_with_the_event(capsys, tmp_path):
    # FDES rules 'a -> BC' gated by z2 = 0.3 and 'b -> SC' ungated, at s = 0.5 (both events 0.5): the
    # BC rule fires at min(0.5, 0.3) = 0.3, the SC rule at 0.5; scikit-fuzzy is the oracle
    import skfuzzy as fuzz

    text = HEAD % ("0", "0.3") + "fdes:\n  tables:\n    - place: p\n      when: [z2]\n" + TERMS \
        + "      rules: {a: BC}\n    - place: p\n" + TERMS + "      rules: {b: SC}\n"
    final = _run(capsys, tmp_path, text, np.full(3, 0.5))
    x = np.linspace(0, 1, 101)
    agg = np.maximum(np.minimum(fuzz.trimf(x, [0.6, 0.8, 1.0]), 0.3), np.minimum(fuzz.trimf(x, [0.2, 0.4, 0.6]), 0.5))
    assert final["p"] == pytest.approx(fuzz.defuzz(x, agg, "centroid"), abs=1e-9)
    assert 0.4 < final["p"] < 0.6


def test_fdes_outputs_on_one_place_are_aggregated_not_overwritten(capsys, tmp_path):
    # two tables writing p give the same next value as one table with both rules (one Mamdani rule base)
    one = HEAD % ("1", "1") + "fdes:\n  tables:\n    - place: p\n" + TERMS + "      rules: {a: ZC, b: BC}\n"
    two = HEAD % ("1", "1") + "fdes:\n  tables:\n    - place: p\n" + TERMS + "      rules: {a: ZC}\n" \
        "    - place: p\n" + TERMS + "      rules: {b: BC}\n"
    s = np.linspace(0, 1, 21)
    a, b = _run(capsys, tmp_path, one, s), _run(capsys, tmp_path, two, s)
    assert a["p"] == pytest.approx(b["p"], abs=1e-12)
    assert 0.4 < a["p"] < 0.9  # s = 1: only 'b -> BC' fires, 0.8


def test_reverse_labels_reads_label_k_of_n_as_n_plus_1_minus_k(capsys, tmp_path):
    # the winding FDES base with its speed input's labels reversed, fed s, equals the printed base fed
    # 1 - s: its zero/medium/big triangles on [0, 1] are mirror images
    shutil.copy(SPECS / "motor_winding.yaml", tmp_path / "motor_winding.yaml")
    text = """fdd: 1
kind: diagnoser
sources:
  - {name: speed_residual, column: s}
  - {name: current_residual, column: c}
places:
  - {name: zero_winding, initial: 1}
  - {name: winding, initial: 0, threshold: 0.5}
fdes:
  rules:
    - {file: motor_winding.yaml, system: fdes%s}
"""
    rng = np.random.default_rng(5)
    s, c = rng.uniform(0, 1, 40), rng.uniform(0, 1, 40)
    rows = lambda sv: "time,s,c\n" + "".join(f"{k * 0.01:.2f},{a},{b}\n" for k, (a, b) in enumerate(zip(sv, c)))  # noqa: E731
    out = {}
    for name, rev, sv in (("rev", ", reverse_labels: [speed_residual]", s), ("mirror", "", 1 - s)):
        (tmp_path / f"{name}.yaml").write_text(text % rev)
        (tmp_path / f"{name}.csv").write_text(rows(sv))
        capsys.readouterr()
        main(["diagnose", "--rules", str(tmp_path / f"{name}.yaml"), str(tmp_path / f"{name}.csv"), "--exit-zero"])
        lines = capsys.readouterr().out.splitlines()[1:]
        out[name] = np.array([[float(v) for v in line.split(",")[1:3]] for line in lines])
    assert np.allclose(out["rev"], out["mirror"], atol=1e-12)
    assert out["rev"][:, 1].std() > 0.05  # the places move


def test_unknown_when_place_and_reverse_labels_variable_are_spec_errors(tmp_path, capsys):
    for f in ("motor_winding.yaml", "motor_bearing.yaml"):
        shutil.copy(SPECS / f, tmp_path / f)
    text = (SPECS / "motor_diagnoser.yaml").read_text()
    text = text.replace("when: [zero_motor, zero_bearing, zero_winding]", "when: [zero_motr, zero_bearing, zero_winding]", 1)
    text = text.replace("system: fdeds, inputs", "system: fdeds, reverse_labels: [zero_bearin], inputs", 1)
    spec = tmp_path / "d.yaml"
    spec.write_text(text)
    data = tmp_path / "r.csv"
    data.write_text("time,r.speed,r.ia,r.ib,r.ic\n0,0,0,0,0\n")
    assert main(["diagnose", "--rules", str(spec), str(data)]) == 3
    err = capsys.readouterr().err
    assert "error[E801]: rule base 'fdeds' of 'motor_winding.yaml' has no variable 'zero_bearin' to reverse the " \
           "labels of (did you mean 'zero_winding'?)" in err
    assert "error[E802]: event table holds in 'zero_motr', which is not a place of the diagnoser " \
           "(did you mean 'zero_motor'?)" in err
