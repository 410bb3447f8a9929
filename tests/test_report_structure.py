"""fdd report of a plant spec: the incidence in Dulmage–Mendelsohn order and the isolability matrix as pictures."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fddcli.report.document import Figure, to_html
from fddcli.report.inputs import load
from fddcli.report.sections import build_report
from fddcli.structure import isolability as iso
from fddcli.structure import load_structure
from fddcli.structure.dm import dm_parts

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _figures(path):
    rep = build_report([load(str(path))], {})
    (sec,) = [s for s in rep.sections if s.title.startswith("structure of")]
    return rep, {b.name: b for b in sec.blocks if isinstance(b, Figure)}


@pytest.mark.parametrize("plant", ["dc_motor", "gas_pipeline", "helicopter"])
def test_the_incidence_picture_is_in_dm_order(plant):
    s = load_structure(SPECS / f"{plant}.yaml")
    parts = dm_parts([list(r) for r in s.rows], range(len(s.unknowns)))
    _, figs = _figures(SPECS / f"{plant}.yaml")
    fig = figs[f"structure_{s.name}_dm"]
    rows, cols, X = fig.data["rows"], fig.data["cols"], fig.data["X"]
    # the DM order: M-, the Hall blocks in computation order, M+; every equation and unknown once
    assert rows == [*parts.under_eqs, *(e for b in parts.blocks for e in b[0]), *parts.over_eqs]
    assert cols == [*parts.under_vars, *(x for b in parts.blocks for x in b[1]), *parts.over_vars]
    assert sorted(rows) == list(range(len(s.equations))) and sorted(cols) == list(range(len(s.unknowns)))
    np.testing.assert_array_equal(X, s.X[np.ix_(rows, cols)])
    # what makes it the DM form: the permuted incidence is block triangular
    nu, nj = len(parts.under_eqs), len(parts.just_eqs)
    cu, cj = len(parts.under_vars), len(parts.just_vars)
    assert not X[nu:, :cu].any()                # no later equation uses an under-determined unknown
    assert not X[nu + nj:, cu:cu + cj].any()    # M+ equations contain only M+ unknowns
    r = c = 0
    for eqs, xs in parts.blocks:                # each Hall block is square and uses earlier blocks only
        assert len(eqs) == len(xs)
        assert not X[nu + r:nu + r + len(eqs), cu + c + len(xs):cu + cj].any()
        r, c = r + len(eqs), c + len(xs)
    # the axes name the equations and unknowns in that order
    ax = fig.figure.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == [s.equations[e] for e in rows]
    assert [t.get_text() for t in ax.get_xticklabels()] == [s.unknowns[x] for x in cols]


def test_the_isolability_picture_is_the_analysis(cli):
    path = SPECS / "helicopter.yaml"
    s = load_structure(path)
    _, figs = _figures(path)
    fig = figs[f"structure_{s.name}_isolability"]
    np.testing.assert_array_equal(fig.data["isolable"], iso.isolability(s, "mixed"))
    assert fig.data["faults"] == list(s.faults)
    # the same matrix as 'fdd structure isolability --json', fault names on both axes
    import json

    doc = json.loads(cli("structure", "isolability", path, "--json").out)
    assert doc["faults"] == list(s.faults)
    np.testing.assert_array_equal(fig.data["isolable"], np.array(doc["isolable"]))
    ax = fig.figure.axes[0]
    shown = [t.get_text().split(" ")[0] for t in ax.get_yticklabels()]
    assert shown == list(s.faults) == [t.get_text().split(" ")[0] for t in ax.get_xticklabels()]
    # the helicopter's stuck and actuator faults of one input cannot be told apart: a visible block in the picture
    i, j = s.faults.index("act1"), s.faults.index("stuck1")
    assert not fig.data["isolable"][i, j] and not fig.data["isolable"][j, i]
    assert fig.data["isolable"][s.faults.index("param1"), i]


def test_the_report_page_has_both_pictures(cli, tmp_path):
    out = tmp_path / "r.html"
    result = cli("report", SPECS / "cstr.yaml", "-o", out)
    assert result.code == 0, result.err
    page = out.read_text()
    assert "<h2>structure of &#x27;cstr&#x27;</h2>" in page
    assert page.count("data:image/png;base64,") == 2
    assert "incidence of &#x27;cstr&#x27;" in page and "isolability of &#x27;cstr&#x27;" in page
