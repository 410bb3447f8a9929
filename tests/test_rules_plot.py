"""``fdd rules plot``: membership functions (every term name in the SVG), surface and rule view."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from test_rules_files import TIPPER_FIS, TIPPER_FLL

from fddcli.compile.check import check_fuzzy, load_fuzzy
from fddcli.report.rule_plots import rule_view_figure

REPO = Path(__file__).resolve().parent.parent


def _texts(svg: str) -> set[str]:
    return {m.strip() for m in re.findall(r"<text[^>]*>([^<]*)</text>", svg)}


@pytest.mark.parametrize("spec", ["specs/motor_bearing.yaml", "tipper.fis", "tipper.fll"])
def test_membership_svg_names_every_term_and_range(cli, tmp_path, spec):
    if spec.startswith("tipper"):
        path = tmp_path / spec
        path.write_text(TIPPER_FIS if spec.endswith(".fis") else TIPPER_FLL)
    else:
        path = REPO / spec
    out = tmp_path / "mf.svg"
    res = cli("rules", "plot", str(path), "-o", str(out))
    assert res.code == 0, res.err
    texts = _texts(out.read_text())
    system = next(iter(check_fuzzy(load_fuzzy(str(path))).values())).system
    for var in system.inputs + system.outputs:
        assert {t.name for t in var.terms} <= texts, var.name
        lo, hi = var.range
        assert any(f" {var.name} " in t and f"[{lo:g}, {hi:g}]" in t for t in texts), var.name


def test_surface_and_rule_view_render(cli, tmp_path):
    fis = tmp_path / "tipper.fis"
    fis.write_text(TIPPER_FIS)
    surf = tmp_path / "s.png"
    assert cli("rules", "plot", str(fis), "-o", str(surf), "--surface", "service,food", "--output", "tip",
               "--at", "service=3").code == 0
    assert surf.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    view = tmp_path / "v.svg"
    assert cli("rules", "plot", str(fis), "-o", str(view), "--at", "service=2,food=1").code == 0
    texts = _texts(view.read_text())
    # MATLAB's documented tipper output at [2 1] is 7.0169 (docs/engine.md): the rule view marks it
    assert "tip = 7.017" in texts


def test_rule_view_firing_degrees_are_the_engines():
    checked = check_fuzzy(load_fuzzy(str(REPO / "specs/motor_bearing.yaml")))["fdes"]
    fig = rule_view_figure(checked, {"speed_residual": 0.3, "current_residual": 0.1})
    titles = [ax.get_title() for ax in fig.axes]
    from fddcli.compile.reference import _firing

    x = [0.3, 0.1] + [float(np.mean(v.range)) for v in checked.system.inputs[2:]]
    fired = [_firing(checked.system, r, x) for r in checked.rules]
    n_out = len(checked.system.outputs)
    assert sum(t.startswith("w=") and float(t[2:]) > 0 for t in titles) == n_out * sum(w > 0 for w in fired) > 0


def test_bad_plot_arguments_exit_2(cli, tmp_path):
    fis = tmp_path / "tipper.fis"
    fis.write_text(TIPPER_FIS)
    res = cli("rules", "plot", str(fis), "-o", str(tmp_path / "x.pdf"))
    assert res.code == 2 and "ending in .svg or .png" in res.err
    res = cli("rules", "plot", str(fis), "-o", str(tmp_path / "x.svg"), "--at", "servise=3")
    assert res.code == 2 and "did you mean 'service'" in res.err
    assert not (tmp_path / "x.svg").exists()
