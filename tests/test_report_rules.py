"""fdd report of a rule base (issue 17, item 4): terms, membership functions, rule table and surfaces.

The numbers a rule-base section shows are checked against independent
sources: the parameters against the YAML file read by PyYAML (not fdd's
loader), the surfaces against ``fdd eval`` run on the same points, the
"no rule fires" region against the reference interpreter's firing degrees.
"""
from __future__ import annotations

import csv
import io
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from test_rules_files import TIPPER_FIS, TIPPER_FLL

from fddcli.report.document import Caveat, Figure, Links, Table, to_html, to_markdown
from fddcli.report.inputs import load
from fddcli.report.rule_sections import RULES_SHOWN, SURFACE_POINTS, anchor
from fddcli.report.sections import build_report

REPO = Path(__file__).resolve().parents[1]
WINDING, BEARING = str(REPO / "specs/motor_winding.yaml"), str(REPO / "specs/motor_bearing.yaml")


def _section(report, system: str, file: str):
    return next(s for s in report.sections if s.anchor == anchor(file, system))


def _blocks(section, kind):
    return [b for b in section.blocks if isinstance(b, kind)]


@pytest.fixture(scope="module")
def winding():
    return build_report([load(WINDING)], {})


def _group_names(cell: str, all_names: list[str]) -> list[str]:
    """The variables one row of the terms table stands for ('a, b' or 'first … last (n variables …)')."""
    m = re.fullmatch(r"(\S+) … (\S+) \((\d+) variables with the same terms\)", cell)
    if m:
        i, j = all_names.index(m.group(1)), all_names.index(m.group(2))
        assert j - i + 1 == int(m.group(3))
        return all_names[i:j + 1]
    return cell.split(", ")


@pytest.mark.parametrize("spec", [WINDING, BEARING, str(REPO / "specs/helicopter_diagnoser_rules.yaml")])
def test_membership_parameters_shown_are_the_files(spec):
    # the file as PyYAML reads it, not through fdd's loader; every scalar a string ('on' stays 'on', not True)
    raw = yaml.load(Path(spec).read_text(), Loader=yaml.BaseLoader)
    report = build_report([load(spec)], {})
    for name, system in raw["systems"].items():
        sec = _section(report, name, spec)
        table = next(t for t in _blocks(sec, Table) if t.title.startswith("variables and their terms"))
        variables = {v["name"]: (role, v) for role in ("input", "output") for v in system[f"{role}s"]}
        seen, names = set(), []
        for row in table.rows:
            if row[0]:
                names = _group_names(row[0], [v["name"] for v in system[f"{row[1]}s"]])
                seen |= set(names)
                k, shown_role = 0, row[1]
                lo, hi = (float(x) for x in row[3].strip("[]").split(","))
            for n in names:
                role, var = variables[n]
                assert role == shown_role and [lo, hi] == [float(x) for x in var["range"]]
                term = var["terms"][k]
                assert (row[4], row[5]) == (term["name"], term["mf"])
                assert [float(x) for x in row[6].split()] == [float(p) for p in term["params"]]
            k += 1
        assert seen == set(variables), name  # every variable is in the table
        assert sum(len(v["terms"]) for _, v in variables.values()) >= len(table.rows)


def test_surfaces_equal_fdd_eval_at_grid_points(winding, cli, tmp_path):
    sec = _section(winding, "fdes", WINDING)
    grids = [f.data for f in _blocks(sec, Figure) if f.data is not None]
    # inputs paired in order (1-2, 3-4), each pair for both outputs
    assert [(g.inputs, g.output) for g in grids] == [
        (("speed_residual", "current_residual"), "winding_next"),
        (("speed_residual", "current_residual"), "zero_winding_next"),
        (("zero_winding", "winding"), "winding_next"), (("zero_winding", "winding"), "zero_winding_next")]
    names = ["speed_residual", "current_residual", "zero_winding", "winding"]
    rng = np.random.default_rng(3)
    for g in grids:
        assert g.Z.shape == (SURFACE_POINTS, SURFACE_POINTS)
        picks = [(int(r), int(c)) for r, c in rng.integers(0, SURFACE_POINTS, size=(6, 2))] + [(0, 0), (40, 40)]
        rows = []
        for r, c in picks:
            x = dict(zip(names, g.base))
            x[g.inputs[0]], x[g.inputs[1]] = g.a[c], g.b[r]
            rows.append([repr(float(x[n])) for n in names])
        data = tmp_path / "points.csv"
        data.write_text(",".join(names) + "\n" + "".join(",".join(r) + "\n" for r in rows))
        res = cli("eval", "--rules", WINDING, "--system", "fdes", data)
        assert res.code == 0, res.err
        out = list(csv.DictReader(io.StringIO(res.out)))
        got = np.array([float(o[g.output]) for o in out])
        want = np.array([g.Z[r, c] for r, c in picks])
        np.testing.assert_allclose(want, got, rtol=0, atol=1e-12)
    # the others held at mid-range, and the caption says which and at what value
    cap = next(f.caption for f in _blocks(sec, Figure) if f.data is grids[0])
    assert "held at mid-range: zero_winding = 0.5, winding = 0.5" in cap
    assert np.array_equal(grids[0].base, [0.5, 0.5, 0.5, 0.5])


@pytest.mark.parametrize("name,text", [("tipper.fis", TIPPER_FIS), ("tipper.fll", TIPPER_FLL)])
def test_fis_and_fll_surfaces_equal_fdd_eval(cli, tmp_path, name, text):
    rules = tmp_path / name
    rules.write_text(text)
    report = build_report([load(str(rules))], {})
    sec = report.sections[1]
    (grid,) = [f.data for f in _blocks(sec, Figure) if f.data is not None]
    assert grid.inputs == ("service", "food") and grid.output == "tip" and grid.base.size == 2
    picks = [(0, 0), (5, 17), (20, 20), (33, 2), (40, 40)]
    data = tmp_path / "p.csv"
    data.write_text("service,food\n" + "".join(f"{float(grid.a[c])!r},{float(grid.b[r])!r}\n" for r, c in picks))
    res = cli("eval", "--rules", rules, data)
    assert res.code == 0, res.err
    got = [float(o["tip"]) for o in csv.DictReader(io.StringIO(res.out))]
    np.testing.assert_allclose([grid.Z[r, c] for r, c in picks], got, rtol=0, atol=1e-12)
    # the verdict says what the rule base is
    head = report.sections[0].blocks[0]
    semantics = "fuzzylite" if name.endswith(".fll") else "matlab"
    assert head.startswith(f"rule base 'tipper' ('{rules}'), system '") and f"mamdani, {semantics} semantics, " \
           "2 inputs, 1 output, 3 rules" in head
    assert sec.blocks[0].startswith(f"'{rules}' ({'MATLAB .fis' if name.endswith('.fis') else 'fuzzylite .fll'} ")


def test_no_rule_region_is_where_the_reference_interpreter_fires_nothing(winding):
    from fddcli.compile.check import check_fuzzy, load_fuzzy
    from fddcli.compile.reference import _firing

    checked = check_fuzzy(load_fuzzy(WINDING))["fdes"]
    sec = _section(winding, "fdes", WINDING)
    grid = next(f.data for f in _blocks(sec, Figure) if f.data is not None)
    for r in range(0, SURFACE_POINTS, 4):
        for c in (0, 13, 39, 40):
            x = [grid.a[c], grid.b[r], 0.5, 0.5]
            fired = max(_firing(checked.system, rule, x) for rule in checked.rules)
            assert (fired == 0) == bool(grid.mask[r, c]), (r, c, fired)
    # the motor spec documents it: 'with a big speed residual no rule fires'
    assert grid.no_rule == SURFACE_POINTS and grid.mask[:, -1].all()
    warning = next(c.text for c in _blocks(winding.sections[0], Caveat) if "'fdes'" in c.text)
    assert "no rule fires for any output on 2 % of the speed_residual × current_residual surface " \
           "(speed_residual = 1)" in warning


def test_rule_table_is_compact_and_long_tables_fold(winding, tmp_path):
    from fddcli.compile.check import check_fuzzy, load_fuzzy
    from fddcli.rules.format import format_native

    sec = _section(winding, "fdes", WINDING)
    table = next(t for t in _blocks(sec, Table) if t.title.startswith("54 rules"))
    assert table.header == ["#", "if speed_residual", "if current_residual", "if zero_winding", "if winding",
                            "then winding_next", "then zero_winding_next"]
    checked = check_fuzzy(load_fuzzy(WINDING))["fdes"]
    system = checked.system
    terms = [[t.name for t in v.terms] for v in system.inputs + system.outputs]
    for row, rule in zip(table.rows, checked.rules):
        # the MATLAB rule-list line of the same rule, indices turned back into term names
        ins, outs = format_native(rule, 4, 2).split("(")[0].split(",")
        line = ins.split() + outs.split()
        assert row[1:] == [terms[k][int(i) - 1] if int(i) else "" for k, i in enumerate(line)]
    page = to_html(winding)
    assert f"<summary>{54 - RULES_SHOWN} more rows (54 in all)</summary>" in page
    md, _ = to_markdown(winding, None)
    assert "| 54 | medium | big | big | big | zero | big |" in md  # Markdown shows every row


def test_diagnoser_spec_shows_the_rule_bases_it_runs():
    spec = str(REPO / "specs/motor_diagnoser.yaml")
    report = build_report([load(spec)], {})
    shown = [s.anchor for s in report.sections[1:]]
    assert shown == [anchor(str(REPO / "specs/motor_winding.yaml"), "fdes"),
                     anchor(str(REPO / "specs/motor_winding.yaml"), "fdeds"),
                     anchor(str(REPO / "specs/motor_bearing.yaml"), "fdes"),
                     anchor(str(REPO / "specs/motor_bearing.yaml"), "fdeds")]
    wiring = report.sections[1].blocks[1]
    assert wiring == (f"used by the diagnoser 'motor_diagnoser' ('{spec}') as fdes rule base 1; speed_residual "
                      "reads 'speed_residual_w'.")
    head = report.sections[0].blocks[0]
    assert head.endswith("run by the diagnoser 'motor_diagnoser': 4 systems (mamdani, matlab semantics), 228 rules")


def test_a_diagnosis_links_to_the_rule_base_it_ran(cli, tmp_path):
    diag = tmp_path / "diag.csv"
    assert cli("diagnose", "--rules", WINDING, REPO / "data/motor_residuals.csv", "-o", diag, "--exit-zero").code == 0
    summary = tmp_path / "diag.json"
    res = cli("diagnose", "--rules", WINDING, REPO / "data/motor_residuals.csv", "--json", "--exit-zero")
    summary.write_text(res.out)
    for given in (diag, summary):
        report = build_report([load(str(given)), load(WINDING)], {})
        verdict = report.sections[0]
        assert verdict.blocks[0].startswith("fault: winding degree 0.74")  # the diagnosis still answers first
        (links,) = _blocks(verdict, Links)
        assert links.targets == [("fdes (motor_winding.yaml)", anchor(WINDING, "fdes"))]  # not fdeds: not run
    page = to_html(report)
    assert f'<a href="#{anchor(WINDING, "fdes")}">' in page and f'<section id="{anchor(WINDING, "fdes")}">' in page
    md, _ = to_markdown(report, None)
    assert f'<a id="{anchor(WINDING, "fdes")}"></a>' in md and f"(#{anchor(WINDING, 'fdes')})" in md


def test_rules_that_do_not_resolve_are_warnings_not_a_refusal(cli, tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text("fdd: 1\nkind: fuzzy\nsystems:\n  s:\n    notation: readable\n    inputs:\n"
                    "      - {name: x, range: [0, 1], unit: m, terms: [{name: low, mf: trimf, params: [0, 0, 1]}]}\n"
                    "    outputs:\n      - {name: y, range: [0, 1], terms: [{name: hi, mf: trimf, params: [0, 1, 1]}]}\n"
                    "    rules:\n      - if x is lwo then y is hi\n")
    out = tmp_path / "r.html"
    res = cli("report", spec, "-o", out)
    assert res.code == 0, res.err
    check = cli("rules", "check", spec)
    assert check.code == 3
    finding = check.err.splitlines()[0]  # the same finding 'fdd rules check' prints
    page = out.read_text()
    assert "error[E402]" in finding and "fdd rules check: " + finding.replace("'", "&#x27;") in page
    assert "rules that do not resolve" in page and "the rules as written" in page and "No surfaces" in page
    assert "x [m]" in page  # its terms are still drawn, with the unit


def test_rule_spec_with_data_and_any_format_on_the_command_line(cli, tmp_path):
    out = tmp_path / "r.html"
    res = cli("report", REPO / "data/motor_residuals.csv", WINDING, "-o", out)
    assert res.code == 0, res.err
    assert "wrote" in res.err and "(4 sections" in res.err
    page = out.read_text()
    assert page.index('id="verdict"') < page.index("time series:") < page.index("rule base &#x27;fdes&#x27;")
    fll = tmp_path / "tipper"  # no suffix: recognised by its first line
    fll.write_text(TIPPER_FLL)
    assert cli("report", fll, "-o", tmp_path / "t.html").code == 0
