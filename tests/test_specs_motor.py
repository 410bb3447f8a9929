"""The thesis motor rule bases (Appendix B tables 1-4) as shipped specs.

Checks the transcription (rule counts, numbering, the elided rules of
table 4, the regular pattern the FDES tables were reconstructed from), the
output column meaning stated in the specs, and what the compiled FDES bases
report for zero and big residuals (issue 2, section 7).
"""
from __future__ import annotations

import csv
import functools
import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest

from fddcli.compile.check import check_fuzzy
from fddcli.cli.app import main
from fddcli.compile import reference
from fddcli.compile.program import compile_system
from fddcli.spec.document import load_spec

ROOT = Path(__file__).resolve().parents[1]
WINDING = ROOT / "specs" / "motor_winding.yaml"
BEARING = ROOT / "specs" / "motor_bearing.yaml"

#: table 4 rules the thesis elides with '...'
ELIDED = [36, 37, 38, 39, 40, 43, 44, 46, 48, 49, 59, 60, 61, 63, 64, 65, 67, 68, 69, 70]
#: table 4 rules printed but unreadable in the OCR
ILLEGIBLE = [22, 24, 50, 51, 52, 54]

#: table 2 consequents as printed, rules 1-54 (transcription golden copy)
WINDING_FDEDS_CONSEQUENTS = (
    "22 21 21 22 11 12 22 22 23 22 21 21 33 32 32 23 22 22 22 22 22 21 21 21 21 21 21 "
    "32 32 32 31 32 32 31 32 33 11 11 21 11 22 13 11 12 21 21 32 33 31 32 33 33 32 33"
)

NATIVE = re.compile(r"^(\d+)\[(\d) (\d) (\d) (\d), (\d) (\d) \((1)\) : (1)$")


def numbers_in(text):
    """Rule numbers named in prose: '36-40, 43 and 44' -> [36, 37, 38, 39, 40, 43, 44]."""
    out = []
    for a, b in re.findall(r"\b(\d+)(?:-(\d+))?\b", text):
        out += range(int(a), int(b or a) + 1)
    return sorted(set(out))


@functools.lru_cache(maxsize=None)
def loaded(path):
    return load_spec(path, ("fuzzy",))


def table(path, name):
    """{rule number: (antecedent, consequent)} read from the rule strings with a regex."""
    out = {}
    for text in loaded(path).model.systems[name].rules:
        m = NATIVE.match(text)
        assert m, text
        n, *d = (int(g) for g in m.groups())
        out[n] = (tuple(d[:4]), tuple(d[4:6]))
    return out


@functools.lru_cache(maxsize=None)
def checked(path):
    return check_fuzzy(loaded(path))


def compiled(path, name):
    return compile_system(checked(path)[name])


def winding_antecedents():
    return list(itertools.product((1, 2), (1, 2, 3), (1, 2, 3), (1, 2, 3)))


def bearing_antecedents():
    """Table 3's enumeration: equal place labels, without (3 1 3 3) and (4 1 4 4)."""
    return [(s, c, k, k) for s in range(1, 6) for c in (1, 2, 3) for k in range(1, 6)
            if (s, c, k) not in ((3, 1, 3), (4, 1, 4))]


# -- transcription ---------------------------------------------------------------


@pytest.mark.parametrize("path, name, numbers", [
    (WINDING, "fdes", list(range(1, 55))),
    (WINDING, "fdeds", list(range(1, 55))),
    (BEARING, "fdes", list(range(1, 74))),
    (BEARING, "fdeds", sorted(set(range(1, 74)) - set(ELIDED) - set(ILLEGIBLE))),
])
def test_rule_counts_and_numbering(path, name, numbers):
    system = loaded(path).model.systems[name]
    assert [r.number for r in checked(path)[name].rules] == numbers
    assert len(system.rules) == {"fdes": 54 if path == WINDING else 73,
                                 "fdeds": 54 if path == WINDING else 47}[name]
    assert sorted(table(path, name)) == numbers


def test_missing_rules_are_the_elided_and_the_unreadable_ones():
    systems = loaded(BEARING).model.systems
    assert systems["fdeds"].missing_rules == sorted(ELIDED + ILLEGIBLE)
    assert len(systems["fdeds"].rules) + len(systems["fdeds"].missing_rules) == 73
    notes = systems["fdeds"].notes
    elided = re.search(r"Elided by the thesis itself \('\.\.\.'\): rules ([-\d, ]+)\.", notes)
    unreadable = re.search(r"Printed but unreadable in the OCR: rules ([-\d, ]+)\.", notes)
    assert numbers_in(elided.group(1)) == ELIDED
    assert numbers_in(unreadable.group(1)) == ILLEGIBLE
    for path in (WINDING, BEARING):
        assert loaded(path).model.systems["fdes"].missing_rules == []
    assert loaded(WINDING).model.systems["fdeds"].missing_rules == []


@pytest.mark.parametrize("path, name", [(WINDING, "fdes"), (WINDING, "fdeds"),
                                        (BEARING, "fdes"), (BEARING, "fdeds")])
def test_every_rule_has_four_inputs_two_outputs_weight_one_and(path, name):
    for rule in checked(path)[name].rules:
        assert [p.variable.index for p in rule.antecedent] == [1, 2, 3, 4]
        assert [p.variable.index for p in rule.consequent] == [1, 2]
        assert all(p.hedges == () for p in rule.antecedent + rule.consequent)
        assert (rule.weight, rule.connection) == (1.0, "and")


@pytest.mark.parametrize("path, name", [(WINDING, "fdes"), (WINDING, "fdeds"),
                                        (BEARING, "fdes"), (BEARING, "fdeds")])
def test_parser_agrees_with_a_regex_reading(path, name):
    rules = checked(path)[name].rules
    got = {r.number: (tuple(p.term.index for p in r.antecedent), tuple(p.term.index for p in r.consequent))
           for r in rules}
    assert got == table(path, name)


def test_variable_order_and_names():
    w, b = loaded(WINDING).model.systems, loaded(BEARING).model.systems
    for system in w.values():
        assert [v.name for v in system.inputs] == ["speed_residual", "current_residual", "zero_winding", "winding"]
        assert all(v.term_names() == ["zero", "medium", "big"] for v in system.inputs)
    for system in b.values():
        assert [v.name for v in system.inputs] == ["speed_residual", "current_residual", "zero_bearing", "bearing"]
        assert all(v.term_names() == ["zero", "very_small", "small", "medium", "big"] for v in system.inputs)
    assert [v.name for v in w["fdes"].outputs] == ["winding_next", "zero_winding_next"]
    assert [v.name for v in w["fdeds"].outputs] == ["winding_change", "zero_winding_change"]
    assert [v.name for v in b["fdes"].outputs] == ["bearing_next", "zero_bearing_next"]
    assert [v.name for v in b["fdeds"].outputs] == ["bearing_change", "zero_bearing_change"]
    assert w["fdeds"].outputs[0].term_names() == ["negative_big", "zero", "positive_big"]
    assert b["fdeds"].outputs[0].term_names() == ["negative_big", "negative_medium", "zero",
                                                  "positive_medium", "positive_big"]
    for system in list(w.values()) + list(b.values()):
        assert (system.type, system.and_method, system.or_method, system.implication, system.aggregation,
                system.defuzzification, system.resolution) == ("mamdani", "min", "max", "min", "max",
                                                               "centroid", 101)
        assert "Appendix B, table" in system.description


def test_membership_functions_are_evenly_spaced_triangles():
    for path, n in ((WINDING, 3), (BEARING, 5)):
        for system in loaded(path).model.systems.values():
            for var in system.inputs + system.outputs:
                lo, hi = var.range
                assert (lo, hi) in ((0, 1), (-1, 1))
                step = (hi - lo) / (n - 1)
                peaks = lo + step * np.arange(n)
                assert [t.mf for t in var.terms] == ["trimf"] * n
                np.testing.assert_allclose([t.params for t in var.terms],
                                           np.c_[peaks - step, peaks, peaks + step], atol=1e-12)


def test_rules_check_accepts_both_specs(capsys):
    assert main(["rules", "check", "--json", str(WINDING), str(BEARING)]) == 0
    files = json.loads(capsys.readouterr().out)["files"]
    assert [(f["valid"], f["issues"], f["rules"]) for f in files] == [(True, [], 54 + 54), (True, [], 73 + 47)]


# -- the FDES patterns the garbled tables were reconstructed from ---------------------


def test_winding_fdes_pattern():
    rules = table(WINDING, "fdes")
    assert [rules[n][0] for n in range(1, 55)] == winding_antecedents()
    for (s, c, _, _), cons in rules.values():
        assert cons == ((c, 4 - c) if s == 1 else (1, 3))
    # zero residuals -> '1 3' (winding failure zero); big current with zero speed -> '3 1'
    assert {cons for (s, c, _, _), cons in rules.values() if (s, c) == (1, 1)} == {(1, 3)}
    assert {cons for (s, c, _, _), cons in rules.values() if (s, c) == (1, 3)} == {(3, 1)}
    # as printed (rules 46-54 are legible): big current with a medium speed residual gives '1 3'
    assert {rules[n][1] for n in range(46, 55)} == {(1, 3)}
    # the big speed label never appears
    assert all(a[0] != 3 for a, _ in rules.values())


def test_bearing_fdes_pattern():
    rules = table(BEARING, "fdes")
    assert [rules[n][0] for n in range(1, 74)] == bearing_antecedents()
    for (s, c, _, _), cons in rules.values():
        f = s if c >= 2 else max(s - 1, 1)
        assert cons == (f, 6 - f)
    assert {cons for (s, c, _, _), cons in rules.values() if (s, c) == (1, 1)} == {(1, 5)}
    assert {cons for (s, c, _, _), cons in rules.values() if s == 5 and c >= 2} == {(5, 1)}


def test_bearing_fdeds_antecedents_are_those_of_table_3():
    fdes, fdeds = table(BEARING, "fdes"), table(BEARING, "fdeds")
    for n, (ante, _) in fdeds.items():
        assert ante == fdes[n][0]


def test_winding_fdeds_transcription():
    rules = table(WINDING, "fdeds")
    assert [rules[n][0] for n in range(1, 55)] == winding_antecedents()
    assert " ".join(f"{c[0]}{c[1]}" for _, (_, c) in sorted(rules.items())) == WINDING_FDEDS_CONSEQUENTS


# -- compiled behaviour ------------------------------------------------------------


HEALTHY = (1.0, 0.0)  # zero-fault place 1, fault place 0


def test_winding_fdes_zero_residuals_low_big_current_high():
    prog = compiled(WINDING, "fdes")
    assert prog.output_names == ("winding_next", "zero_winding_next")
    X = np.array([[0, 0, *HEALTHY], [0, 1, *HEALTHY]], float)
    Y, missing = prog.evaluate_counted(X)
    assert missing == 0
    assert Y[0, 0] < 0.3 and Y[0, 1] > 0.7
    assert Y[1, 0] > 0.7 and Y[1, 1] < 0.3
    np.testing.assert_allclose(Y, [[49 / 300, 251 / 300], [251 / 300, 49 / 300]], rtol=0, atol=1e-12)


PLACE_GRID = np.array([(zp, fp) for zp in np.linspace(0, 1, 21) for fp in np.linspace(0, 1, 21)])


def evaluate_over_places(prog, residuals):
    X = np.c_[np.tile(residuals, (len(PLACE_GRID), 1)), PLACE_GRID]
    return prog.evaluate_counted(X)


def test_winding_fdes_low_and_high_for_every_place_value():
    # the consequents do not depend on the places, but the places cap the firing strength
    prog = compiled(WINDING, "fdes")
    Y0, m0 = evaluate_over_places(prog, (0, 0))
    Y1, m1 = evaluate_over_places(prog, (0, 1))
    assert m0 == m1 == 0
    assert Y0[:, 0].max() < 0.2 and Y1[:, 0].min() > 0.8
    at_peaks = np.isin(PLACE_GRID, (0, 0.5, 1)).all(axis=1)
    np.testing.assert_allclose(Y0[at_peaks, 0], 49 / 300, atol=1e-12)
    assert (Y0[~at_peaks, 0] > 49 / 300 + 1e-6).any()


def test_winding_fdes_has_no_rule_for_a_big_speed_residual():
    Y, missing = compiled(WINDING, "fdes").evaluate_counted(np.array([[1, 0, *HEALTHY]], float))
    assert missing == 1
    np.testing.assert_allclose(Y, [[0.5, 0.5]])


def test_bearing_fdes_fires_no_rule_at_the_healthy_places():
    # only equal place labels (k, k) appear in table 3, so (1, 0) reaches no rule
    prog = compiled(BEARING, "fdes")
    X = np.array([[0, 0, *HEALTHY], [1, 0, *HEALTHY], [1, 0.5, *HEALTHY], [0, 0, 0.8, 0.0]], float)
    Y, missing = prog.evaluate_counted(X)
    assert missing == len(X)
    np.testing.assert_allclose(Y, 0.5)


@pytest.mark.parametrize("place", [0.0, 0.25, 0.5, 0.75, 1.0])
def test_bearing_fdes_zero_residuals_low_big_speed_high(place):
    prog = compiled(BEARING, "fdes")
    X = np.array([[0, 0, place, place], [1, 0.25, place, place], [1, 0.5, place, place],
                  [1, 0, place, place]], float)
    Y, missing = prog.evaluate_counted(X)
    assert missing == 0
    assert Y[0, 0] < 0.3 and Y[0, 1] > 0.7
    assert (Y[1:3, 0] > 0.7).all() and (Y[1:3, 1] < 0.3).all()
    # big speed with zero current is one label lower ('4 2', medium): centroid 0.75
    np.testing.assert_allclose(Y[:, 0], [0.08, 0.92, 0.92, 0.75], atol=1e-12)


def shares_a_term(a, b, n=5):
    """Whether two place values have a common term with positive membership (evenly spaced triangles)."""
    peaks = np.linspace(0, 1, n)
    mu = lambda x: np.clip(1 - np.abs(x[:, None] - peaks) * (n - 1), 0, None)  # noqa: E731
    return (np.minimum(mu(a), mu(b)) > 0).any(axis=1)


def test_bearing_fdes_fires_only_where_the_places_share_a_term():
    prog = compiled(BEARING, "fdes")
    shared = shares_a_term(PLACE_GRID[:, 0], PLACE_GRID[:, 1])
    assert 0.3 < shared.mean() < 0.7
    Y0, m0 = evaluate_over_places(prog, (0, 0))
    Y1, m1 = evaluate_over_places(prog, (1, 0.25))
    assert m0 == m1 == int((~shared).sum())
    np.testing.assert_array_equal(Y0[~shared], 0.5)
    assert Y0[shared, 0].max() < 0.3 and Y1[shared, 0].min() > 0.7


def test_bearing_fdes_gap_at_small_speed_zero_current():
    # (3 1 3 3) is not in table 3
    Y, missing = compiled(BEARING, "fdes").evaluate_counted(np.array([[0.5, 0, 0.5, 0.5]], float))
    assert missing == 1


@pytest.mark.parametrize("path", [WINDING, BEARING])
@pytest.mark.parametrize("name", ["fdes", "fdeds"])
def test_compiled_agrees_with_reference_interpreter(path, name):
    ch = checked(path)[name]
    prog = compile_system(ch)
    rng = np.random.default_rng(7)
    X = np.r_[rng.uniform(0, 1, (40, 4)), [[0, 0, 1, 0], [0, 1, 1, 0], [1, 0.5, 0, 0]]]
    Y, missing = prog.evaluate_counted(X)
    ref = [reference.infer(ch.system, ch.rules, x) for x in X]
    np.testing.assert_allclose(Y, [r[0] for r in ref], rtol=0, atol=1e-9)
    assert missing == sum(r[1] > 0 for r in ref)


# -- the shipped sample data ---------------------------------------------------------


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], float)


@pytest.mark.parametrize("data, spec, place_cols", [
    ("motor_residuals.csv", WINDING, ["zero_winding", "winding"]),
    ("motor_bearing_residuals.csv", BEARING, ["zero_bearing", "bearing"]),
])
def test_sample_data_walks_from_healthy_into_the_fault(data, spec, place_cols):
    header, D = read_csv(ROOT / "data" / data)
    assert header == ["time", "speed_residual", "current_residual", *place_cols]
    assert 40 <= len(D) <= 60
    assert (np.diff(D[:, 0]) > 0).all()
    prog = compiled(spec, "fdes")
    X = D[:, [header.index(n) for n in prog.input_names]]
    Y, missing = prog.evaluate_counted(X)
    assert missing == 0
    assert (D[0, 1:3] == 0).all() and Y[0, 0] < 0.3
    assert Y[-1, 0] > 0.7
    assert (np.diff(Y[:, 0]) >= -1e-12).all()  # the fault degree never falls back
