"""CLI contract of the discrete-event commands, spec errors, FDEDS and the two-tank abstraction."""
import io
import json
import sys

import numpy as np
import pytest

from fddcli.cli.app import main
from fddcli.des.model import lower
from fddcli.spec.document import load_text

ACT = "specs/examples/actuator_fdes.yaml"


def stdin(monkeypatch, text):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text.encode())))


def test_des_run_fuzzy_events(monkeypatch, capsys):
    stdin(monkeypatch, "alpha,beta,sigma\n0.3,0.6,0.1\n")
    assert main(["des", "run", ACT, "-"]) == 0
    out = capsys.readouterr()
    assert out.out == "step,G,P\n0,0.9,0.1\n1,0.6,0.3\n"
    assert "composition: max-min" in out.err


def test_des_run_crisp_event_column(monkeypatch, capsys):
    stdin(monkeypatch, "event\nalpha\nsigma\n")
    assert main(["des", "run", ACT, "-"]) == 0
    assert capsys.readouterr().out == "step,G,P\n0,0.9,0.1\n1,0,0.9\n2,0,0.9\n"


def test_des_run_unknown_event_exits_4(monkeypatch, capsys):
    stdin(monkeypatch, "event\nalpha\nsigmaa\n")
    assert main(["des", "run", ACT, "-"]) == 4
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err == ("<stdin>:3:1: error: unknown event 'sigmaa' (did you mean 'sigma'?); the model declares "
                       "'alpha', 'beta', 'sigma'\n")


def test_des_run_membership_outside_unit_interval_exits_4(monkeypatch, capsys):
    stdin(monkeypatch, "alpha,beta,sigma\n0.3,1.5,0\n")
    assert main(["des", "run", ACT, "-"]) == 4
    assert capsys.readouterr().err == "<stdin>:2:2: error: membership '1.5' of event 'beta' is outside [0, 1]\n"


def test_observability_csv_summary_and_empty_rows(monkeypatch, capsys):
    stdin(monkeypatch, "time,G,P\n0,0.6,0.3\n1,0,1\n2,0.5,0.5\n")
    assert main(["observability", "-"]) == 0
    assert capsys.readouterr().out == "time,fo\n0,0.5\n1,1\n2,0\n"
    stdin(monkeypatch, "G,P\n0.6,0.3\n0,0\n")
    assert main(["observability", "-", "--json", "--empty", "nan", "--threshold", "0.6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["composition"] == "max-min" and doc["rows_below"] == [2] and doc["undefined_rows"] == [3]
    stdin(monkeypatch, "G,P\n0.6,0.3\n0,0\n")
    assert main(["observability", "-"]) == 4
    assert capsys.readouterr().err == ("<stdin>:3: error: every place has membership 0, so FO is undefined "
                                       "(eq 4-31 divides by q∘qᵀ = 0); pass '--empty nan' to write NaN\n")


def test_observability_max_product_and_bad_composition(monkeypatch, capsys):
    stdin(monkeypatch, "G,P\n0.6,0.3\n")
    assert main(["observability", "-", "--composition", "max-product"]) == 0
    assert capsys.readouterr().out == "fo\n0.7\n"
    stdin(monkeypatch, "G,P\n0.6,0.3\n")
    assert main(["observability", "-", "--composition", "min-max"]) == 2


def test_observability_alpha_beta_table(capsys):
    assert main(["observability", "--model", ACT, "--horizon", "3", "--alphas", "0.5,0.9,1",
                 "--samples", "300", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    betas = [r["beta"] for r in doc["table"]]
    assert betas == sorted(betas, reverse=True) and doc["composition"] == "max-min"


def test_diagnosability_json_and_gen_with_flags(tmp_path, capsys):
    spec = tmp_path / "m.yaml"
    spec.write_text("""fdd: 1
kind: des
places: ['0', '1', '2', '3']
events: [a, b, {name: f, observable: false, fault: true}]
initial: '0'
transitions:
  - {from: '0', to: '1', event: a}
  - {from: '0', to: '2', event: f}
  - {from: '1', to: '1', event: b}
  - {from: '2', to: '3', event: a}
  - {from: '3', to: '3', event: b}
""")
    assert main(["diagnosability", str(spec), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["verdict"] == "not-diagnosable" and doc["diagnosable"] is False
    assert doc["witness"]["observation"] == {"prefix": ["a"], "cycle": ["b"]}
    assert main(["diagnosability", str(spec), "--unobservable", "", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "diagnosable"
    gen = tmp_path / "m.gen"
    assert main(["des", "convert", str(spec), "-o", str(gen)]) == 0
    assert '"f" +o+' in gen.read_text()
    assert main(["diagnosability", str(gen), "--faults", "f"]) == 0
    assert capsys.readouterr().out == "not-diagnosable\n"
    assert main(["diagnosability", str(gen)]) == 2
    assert capsys.readouterr().err == ("error: the model marks no fault event; mark events with 'fault: true' "
                                       "or pass --faults\n")
    assert main(["diagnoser", "build", str(spec), "--format", "dot"]) == 0
    assert capsys.readouterr().out.startswith("digraph")


def test_fuzzy_diagnosability_of_motor_places(capsys):
    assert main(["diagnosability", "specs/examples/motor_places.yaml", "--samples", "400", "--horizon", "2",
                 "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["fault_places"] == ["motor", "bearing", "winding"]
    deltas = [r["delta"] for r in doc["table"]]
    assert deltas == sorted(deltas, reverse=True) and 0 <= doc["degree"] <= 1


SPEC_ERRORS = """fdd: 1
kind: des
places: [G, P]
events: [alpha, beta]
initial: [1, 0, 0]
transitions:
  - {from: G, to: Q, event: alpha}
  - {from: G, to: P, event: gamma, degree: 0.5}
matrices:
  beta: [[1, 0]]
"""


def test_spec_errors_are_all_reported_with_positions(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text(SPEC_ERRORS)
    assert main(["des", "run", str(p), "-"]) == 3
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"{p}:7:19: error[E501]: unknown place 'Q'",
        f"{p}:8:29: error[E502]: unknown event 'gamma'",
        f"{p}:8:44: error[E505]: transition degree of a crisp 'des' model must be 0 or 1, but found '0.5'; "
        "use 'kind: fdes' for fuzzy degrees",
        f"{p}:10:9: error[E503]: transition matrix of event 'beta' must be 2x2 (one row and column per place), "
        "but found 1x2",
        f"{p}:5:10: error[E507]: the initial state vector must have 2 entries (one per place), but found 3",
    ]


def test_unknown_composition_is_a_schema_error(tmp_path, capsys):
    p = tmp_path / "c.yaml"
    p.write_text("fdd: 1\nkind: fdes\ncomposition: max-avg\nplaces: [G]\nevents: [a]\n")
    assert main(["des", "run", str(p), "-"]) == 3
    assert capsys.readouterr().err == (f"{p}:3:14: error[E203]: 'composition' must be one of 'max-min' or "
                                       "'max-product', but found 'max-avg'\n")


RULES = """fdd: 1
kind: fuzzy
systems:
  mirror:
    type: sugeno
    defuzzification: wtaver
    inputs:
      - {name: alpha, range: [0, 1], terms: [{name: any, mf: trapmf, params: [-1, 0, 1, 2]}]}
      - {name: beta, range: [0, 1], terms: [{name: any, mf: trapmf, params: [-1, 0, 1, 2]}]}
      - {name: G, range: [0, 1], terms: [{name: any, mf: trapmf, params: [-1, 0, 1, 2]}]}
      - {name: P, range: [0, 1], terms: [{name: any, mf: trapmf, params: [-1, 0, 1, 2]}]}
    outputs:
      - {name: dG, range: [-1, 1], terms: [{name: toward, mf: linear, params: [0, 1, -1, 0, 0]}]}
      - {name: dP, range: [-1, 1], terms: [{name: toward, mf: linear, params: [1, 0, 0, -1, 0]}]}
    rules:
      - "if alpha is any then dG is toward"
      - "if alpha is any then dP is toward"
"""

FDEDS = """fdd: 1
kind: fdeds
places: [G, P]
events: [alpha, beta, sigma]
initial: [0.9, 0.1]
dt: 0.1
rules:
  file: rules.yaml
  events: [alpha, beta]
  places: [G, P]
  changes: {dG: G, dP: P}
"""


@pytest.mark.parametrize("integrator", ["euler", "solve_ivp"])
def test_fdeds_mirroring_the_fdes_converges_to_its_places(tmp_path, integrator):
    # thesis 4.3: an FDEDS 'will produce the same results' as the FDES. Rules Δq_G = β - q_G and
    # Δq_P = α - q_P mirror the actuator FDES for q_G >= β >= α (its fixed point is [β, α]).
    (tmp_path / "rules.yaml").write_text(RULES)
    (tmp_path / "m.yaml").write_text(FDEDS)
    from fddcli.des.model import load_model
    from fddcli.des.run import simulate

    m = load_model(str(tmp_path / "m.yaml"))
    mu = np.tile([0.3, 0.6, 0.1], (1, 400, 1))
    traj = simulate(m, m.initial[None], mu, integrator)[0]
    fdes = simulate(lower(load_text(open(ACT).read(), ACT)), np.array([[0.9, 0.1]]), mu[:, :5])[0]
    np.testing.assert_allclose(traj[-1], fdes[-1], atol=1e-6)
    assert np.all((traj >= 0) & (traj <= 1))


def test_fdeds_binding_errors(tmp_path, capsys):
    (tmp_path / "rules.yaml").write_text(RULES)
    (tmp_path / "m.yaml").write_text(FDEDS.replace("places: [G, P]\n  changes", "places: [G]\n  changes")
                                     .replace("{dG: G, dP: P}", "{dG: G, dP: Q}"))
    assert main(["des", "run", str(tmp_path / "m.yaml"), "-"]) == 3
    err = capsys.readouterr().err
    assert "error[E509]: rule input 'P' is bound to neither an event nor a place" in err
    assert "error[E501]: unknown place 'Q'" in err


def test_two_tank_abstraction_matches_most_of_table_4_3(capsys):
    text = open("specs/two_tank_des.yaml").read().replace("samples: 4", "samples: 2")
    m = lower(load_text(text, "two_tank_des.yaml"))
    from fddcli.des.two_tank import compare_with_thesis

    rows = compare_with_thesis(m.abstraction)
    agree = {(r["from"], r["to"]) for r in rows if r["agree"]}
    # draining tank 2 and filling tank 1 agree with the printed table
    assert {("c", "b"), ("a", "d"), ("d", "g"), ("e", "d"), ("h", "g"), ("n", "h")} <= agree
    # the printed corner moves (both levels change band at once) are never produced
    assert ("a", "e") not in agree and ("e", "n") not in agree


TWO_TANK = "specs/two_tank_des.yaml"


def test_qualitative_two_tank_abstraction_agrees_with_32_of_36_table_4_3_entries(capsys):
    # the sign abstraction (e1: h1 =, h2 -; e2: h1 -, h2 +; e3: h1 +, h2 -; e4: both +) with neighbouring
    # and diagonal moves; docs/des.md explains the four entries that differ
    assert main(["des", "abstract", TWO_TANK, "--method", "qualitative", "--json"]) == 0
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["des abstract"]) == [] and doc["source"] == "qualitative"
    assert (doc["agree"], doc["differ"]) == (32, 4)
    assert [(r["from"], r["to"], r["fdd"], r["thesis"]) for r in doc["transitions"] if not r["agree"]] == [
        ("b", "a", ["e1", "e3"], ["e1", "e2", "e3", "e4"]),
        ("b", "d", ["e3"], ["e2"]),
        ("b", "e", ["e3", "e4"], ["e3"]),
        ("c", "b", ["e1", "e3"], ["e1", "e2", "e3", "e4"]),
    ]
    triples = lambda key: {(r["from"], r["to"], e) for r in doc["transitions"] for e in r[key]}  # noqa: E731
    fdd, thesis = triples("fdd"), triples("thesis")
    # 57 event-labelled transitions in Table 4.3: 52 reproduced, 5 missing, 2 extra
    assert (len(thesis), len(fdd & thesis), len(thesis - fdd), len(fdd - thesis)) == (57, 52, 5, 2)
    assert doc["self_loops"] == [{"place": p, "events": ["e1"]} for p in ("a", "d", "g")]


def test_qualitative_abstraction_refuses_write_and_the_method_is_checked(capsys):
    assert main(["des", "abstract", TWO_TANK, "--method", "qualitative", "--write"]) == 2
    assert capsys.readouterr().err.strip() == ("error: '--write' concerns the simulated abstraction; drop it or "
                                               "use '--method simulated'")
    assert main(["des", "abstract", TWO_TANK, "--method", "sign"]) == 2
    assert "expected 'simulated' or 'qualitative', but found 'sign'" in capsys.readouterr().err


def test_shipped_two_tank_abstraction_equals_a_fresh_simulation():
    from fddcli.des.model import load_model

    stored = load_model(TWO_TANK).abstraction
    fresh = load_model(TWO_TANK, rebuild=True).abstraction
    assert (stored.source, stored.stale, fresh.source) == ("stored", False, "simulated")
    assert stored.key == fresh.key
    np.testing.assert_array_equal(stored.structure, fresh.structure)
    np.testing.assert_array_equal(stored.stays, fresh.stays)
    np.testing.assert_array_equal(stored.leaves_domain, fresh.leaves_domain)


def coarse_two_tank(tmp_path, samples=1):
    """The shipped two-tank spec without its stored result, at a coarse sampling (fast to simulate)."""
    text = open(TWO_TANK).read()
    text = text[: text.index("  computed:")].replace("samples: 4", f"samples: {samples}")
    p = tmp_path / "tt.yaml"
    p.write_text(text)
    return p, text


def test_abstract_write_stores_the_result_changing_nothing_else(tmp_path, capsys):
    p, text = coarse_two_tank(tmp_path)
    from fddcli.des.model import load_model

    assert load_model(str(p)).abstraction.source == "simulated"
    assert main(["des", "abstract", str(p), "--write", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    written = p.read_text()
    assert written.startswith(text) and written[len(text):].startswith("  computed:  # written by")
    assert f"    key: '{doc['key']}'\n" in written
    abst = load_model(str(p)).abstraction
    assert (abst.source, abst.key) == ("stored", doc["key"])
    fresh = load_model(str(p), rebuild=True).abstraction
    np.testing.assert_array_equal(abst.structure, fresh.structure)
    assert main(["-q", "des", "abstract", str(p), "--write"]) == 0
    assert p.read_text() == written  # idempotent: the block is replaced, not appended


def test_stale_stored_abstraction_is_simulated_again_with_a_warning(tmp_path, monkeypatch, capsys):
    p, _ = coarse_two_tank(tmp_path)
    assert main(["-q", "des", "abstract", str(p), "--write"]) == 0
    p.write_text(p.read_text().replace("horizon: 40", "horizon: 30"))
    stdin(monkeypatch, "event\ne4\n")
    capsys.readouterr()
    assert main(["-q", "des", "run", str(p), "-"]) == 0
    out = capsys.readouterr()
    assert out.out.startswith("step,a,b,c,d,e,f,g,h,n\n0,0,0,0,0,1,0,0,0,0\n")
    assert out.err == (f"warning: the abstraction stored in '{p}' was computed for other settings, so it was "
                       f"simulated again; run 'fdd des abstract --write {p}' to store the new result\n")


def test_unknown_names_in_a_stored_abstraction_are_spec_errors(tmp_path, capsys):
    p, text = coarse_two_tank(tmp_path)
    p.write_text(text + "  computed:\n    key: '0'\n    transitions:\n      - {from: a, to: zz, event: [e9]}\n"
                 "    stays: {a: [e1]}\n")
    assert main(["des", "run", str(p), "-"]) == 3
    assert capsys.readouterr().err.splitlines() == [
        f"{p}:{text.count(chr(10)) + 4}:23: error[E501]: unknown place 'zz' in the stored abstraction; "
        "run 'fdd des abstract --write' to rebuild it",
        f"{p}:{text.count(chr(10)) + 4}:35: error[E502]: unknown event 'e9' in the stored abstraction; "
        "run 'fdd des abstract --write' to rebuild it",
    ]


NOT_LIVE = """fdd: 1
kind: des
places: ['0', '1']
events: [a, {name: f, observable: false, fault: true}]
initial: '0'
transitions:
  - {from: '0', to: '0', event: a}
  - {from: '0', to: '1', event: f}
"""


def test_diagnosability_json_follows_its_schema_and_exits_0_for_every_verdict(tmp_path, capsys):
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    spec = tmp_path / "m.yaml"
    spec.write_text(NOT_LIVE)
    seen = {}
    for extra in ([], ["--unobservable", ""]):
        assert main(["diagnosability", str(spec), "--json", *extra]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
        seen[doc["verdict"]] = doc
    # state '1' has no way out: the language is not live, a verdict of its own with diagnosable = null
    assert seen["assumption-violated"]["diagnosable"] is None and seen["assumption-violated"]["witness"] is None
    spec.write_text(NOT_LIVE + "  - {from: '1', to: '1', event: a}\n")
    assert main(["diagnosability", str(spec), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
    assert (doc["verdict"], doc["diagnosable"], doc["faults"]) == ("not-diagnosable", False, {"f": "not-diagnosable"})
    assert doc["witness"] == {"fault": "f", "faulty": {"prefix": ["f"], "cycle": ["a"]},
                              "normal": {"prefix": [], "cycle": ["a"]}, "observation": {"prefix": [], "cycle": ["a"]}}
    assert list(doc)[:5] == ["version", "verdict", "diagnosable", "witness", "reason"]
    assert main(["diagnosability", "specs/examples/motor_places.yaml", "--samples", "50", "--horizon", "2",
                 "--json"]) == 0
    assert schema_errors(json.loads(capsys.readouterr().out), SCHEMAS["diagnosability"]) == []


def test_observability_and_abstract_json_follow_their_schemas(monkeypatch, capsys):
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    stdin(monkeypatch, "time,G,P\n0,0.6,0.3\n1,0,0\n")
    assert main(["observability", "-", "--json", "--empty", "nan"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["observability"]) == [] and doc["places"] == ["G", "P"]
    assert main(["observability", "--model", ACT, "--samples", "30", "--horizon", "2", "--json"]) == 0
    assert schema_errors(json.loads(capsys.readouterr().out), SCHEMAS["observability"]) == []
    assert main(["des", "abstract", TWO_TANK, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["des abstract"]) == [] and doc["source"] == "stored"
    assert (doc["agree"], doc["differ"]) == (18, 18)


def test_des_run_time_column_first_row_is_the_initial_state_at_the_first_event_time(monkeypatch, capsys):
    stdin(monkeypatch, "time,alpha,beta,sigma\n0.5,0.3,0.6,0.1\n1.5,0,0,1\n")
    assert main(["des", "run", ACT, "-"]) == 0
    out = capsys.readouterr().out
    assert out == "step,time,G,P\n0,0.5,0.9,0.1\n1,0.5,0.6,0.3\n2,1.5,0,0.3\n"
    stdin(monkeypatch, out)
    assert main(["observability", "-"]) == 0       # the run's output is valid observability input
    assert capsys.readouterr().out == "time,fo\n0.5,0.8888888888888888\n0.5,0.5\n1.5,1\n"


BAD_SPECS = {
    "size": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\nmatrices:\n  a: [[0, 1], [0, 0], [1, 0]]\n",
             "6:6: error[E503]: transition matrix of event 'a' must be 2x2 (one row and column per place), "
             "but found 3x2"),
    "row": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\nmatrices:\n  a: [[0, 1], [0]]\n",
            "6:15: error[E503]: transition matrix of event 'a' must be 2x2 (one row and column per place), "
            "but found 1 entry in row 2"),
    "degree": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\nmatrices:\n  a: [[0, 1.5], [0, 0]]\n",
               "6:11: error[E504]: entry (1, 2) of the matrix of 'a' must be a membership in [0, 1], but found '1.5'"),
    "edge degree": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\n"
                    "transitions:\n  - {from: G, to: P, event: a, degree: -0.2}\n",
                    "6:40: error[E504]: transition degree must be a membership in [0, 1], but found '-0.2'"),
    "initial value": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\ninitial: {G: 2}\n",
                      "5:14: error[E504]: initial membership of 'G' must be a membership in [0, 1], but found '2'"),
    "initial length": ("fdd: 1\nkind: fdes\nplaces: [G, P]\nevents: [a]\ninitial: [0.5]\n",
                       "5:10: error[E507]: the initial state vector must have 2 entries (one per place), "
                       "but found 1"),
    "composition": ("fdd: 1\nkind: fdes\ncomposition: min-max\nplaces: [G, P]\nevents: [a]\n",
                    "3:14: error[E203]: 'composition' must be one of 'max-min' or 'max-product', but found "
                    "'min-max'"),
}


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_is_one_positioned_line_exit_3_and_nothing_written(case, tmp_path, monkeypatch, capsys):
    text, message = BAD_SPECS[case]
    spec, out = tmp_path / "m.yaml", tmp_path / "out.csv"
    spec.write_text(text)
    stdin(monkeypatch, "a\n1\n")
    assert main(["des", "run", str(spec), "-", "-o", str(out)]) == 3
    got = capsys.readouterr()
    assert (got.out, got.err) == ("", f"{spec}:{message}\n")
    assert not out.exists()


BAD_DATA = {
    "event outside": ("des", "alpha,beta,sigma\n0.3,0.6,-0.1\n",
                      "<stdin>:2:3: error: membership '-0.1' of event 'sigma' is outside [0, 1]"),
    "event name": ("des", "event\nalpha\ngama\n",
                   "<stdin>:3:1: error: unknown event 'gama' (did you mean 'sigma'?); the model declares 'alpha', 'beta', 'sigma'"),
    "event column": ("des", "alpha,beta,gamma\n0.3,0.6,0.1\n",
                     "<stdin>:1:3: error: unknown event column 'gamma' (did you mean 'sigma'?); the model declares "
                     "'alpha', 'beta', 'sigma'"),
    "cells": ("des", "alpha,beta,sigma\n0.3,0.6\n", "<stdin>:2: error: expected 3 cells as in the header, but found 2"),
    "number": ("des", "alpha,beta,sigma\n0.3,x,0.1\n", "<stdin>:2:2: error: non-numeric value 'x' in column 'beta'"),
    "place outside": ("fo", "G,P\n0.6,0.3\n0.2,1.3\n", "<stdin>:3:2: error: membership '1.3' of place 'P' is outside [0, 1]"),
    "place column": ("fo --places G,Q", "G,P\n0.6,0.3\n", "<stdin>:1: error: missing column 'Q'; the file has 'G', 'P'"),
    "all zero": ("fo", "G,P\n0.6,0.3\n0,0\n", "<stdin>:3: error: every place has membership 0, so FO is undefined "
                 "(eq 4-31 divides by q∘qᵀ = 0); pass '--empty nan' to write NaN"),
}


@pytest.mark.parametrize("case", sorted(BAD_DATA))
def test_bad_data_is_one_line_with_the_row_exit_4_and_nothing_written(case, tmp_path, monkeypatch, capsys):
    command, data, message = BAD_DATA[case]
    out = tmp_path / "out.csv"
    argv = ["des", "run", ACT, "-"] if command == "des" else ["observability", "-", *command.split()[1:]]
    stdin(monkeypatch, data)
    assert main([*argv, "-o", str(out)]) == 4
    got = capsys.readouterr()
    assert (got.out, got.err) == ("", message + "\n")
    assert not out.exists()


def test_unknown_composition_option_is_a_command_line_error(monkeypatch, capsys):
    stdin(monkeypatch, "G,P\n0.6,0.3\n")
    assert main(["observability", "-", "--composition", "min-max"]) == 2
    got = capsys.readouterr()
    assert got.out == ""
    assert got.err.splitlines()[-1] == ("Error: Invalid value for --composition: expected 'max-min' or "
                                        "'max-product', but found 'min-max'")


def test_des_run_dt_must_be_positive(monkeypatch, capsys):
    stdin(monkeypatch, "alpha\n1\n")
    assert main(["des", "run", ACT, "-", "--dt", "0"]) == 2
    got = capsys.readouterr()
    assert got.out == "" and got.err.splitlines()[-1] == ("Error: Invalid value for --dt: expected a step length "
                                                          "> 0, but found '0'")


def test_qualitative_signs_are_those_of_eq_4_22_where_tank_1_is_the_higher():
    # tank 1: sign(dh1/dt) is the qualitative sign everywhere in [0, 9) (F = 5 exceeds the largest outflow
    # 0.3 * sqrt(2 * 9.8 * 9) = 3.98); tank 2 under e2/e4: wherever h1 > h2 > 0 (it drains otherwise)
    from fddcli.des.two_tank import DEFAULTS, level_signs, rhs

    grid = np.linspace(0.05, 8.95, 30)
    for u in ((0, 0), (0, 1), (1, 0), (1, 1)):
        s1, s2 = level_signs(u)
        for h1 in grid:
            for h2 in grid:
                d = rhs(np.array([h1, h2]), u, DEFAULTS)
                assert np.sign(round(d[0], 12)) == s1
                if h1 > h2 or not u[1]:
                    assert np.sign(d[1]) == s2


@pytest.mark.parametrize("suffix, what", [(".gen", "a libFAUDES .gen file"), (".fsm", "a UMDES .fsm file")])
def test_converting_a_fuzzy_model_to_a_crisp_format_names_the_model_file(tmp_path, capsys, suffix, what):
    """A FILE: prefix (the model's path), not the model's name: the error is that file's content."""
    from pathlib import Path

    spec = Path(__file__).resolve().parents[1] / "specs" / "examples" / "actuator_fdes.yaml"
    code = main(["des", "convert", str(spec), "-o", str(tmp_path / f"out{suffix}")])
    assert code == 4
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        f"{spec}: error: {what} holds crisp automata only, but the model has fuzzy transition degrees")
    assert not (tmp_path / f"out{suffix}").exists()
