"""Reports in a real browser (issue 17): headless Chromium lays out each page at 1400 × 900.

The report itself has no script; the test renders a copy with a measuring
script appended (it opens every folded table first), reads the measurements
from the DOM Chromium dumps, and keeps a screenshot of the first viewport
under the test's temporary folder.  Every page is also laid out 1,000 px
wide, where nothing may overflow either.
CI installs Debian's chromium (.ci/run); elsewhere the test is skipped when
no chromium is on the PATH.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 1400, 900

#: appended to a copy of the page: where the verdict lies, and every element wider than the page
MEASURE = """<script>
(function () {
  document.querySelectorAll('details').forEach(function (d) { d.open = true; });
  var v = document.getElementById('verdict').getBoundingClientRect();
  var page = document.documentElement.clientWidth, wide = [];
  document.querySelectorAll('body *').forEach(function (e) {
    var r = e.getBoundingClientRect();
    if (r.width > 0 && r.right > page + 1 && !e.closest('pre')) wide.push(e.tagName + ':' + Math.round(r.right));
  });
  var out = document.createElement('pre');
  out.id = 'fdd-measure';
  out.textContent = JSON.stringify({top: v.top, bottom: v.bottom, page: page,
                                    scroll: document.documentElement.scrollWidth, wide: wide.slice(0, 10)});
  document.body.appendChild(out);
})();
</script>"""


def _chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is missing: .ci/run installs Debian's chromium for this test")
        pytest.skip("no chromium on this machine (CI installs it)")
    return found


#: the narrow width every page must fit too (issue 17: readable at 1,000 px)
NARROW = 1000


def _run(chromium: str, tmp: Path, *args: str, width: int = WIDTH) -> subprocess.CompletedProcess:
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--hide-scrollbars", f"--user-data-dir={tmp / 'profile'}", f"--window-size={width},{HEIGHT}"]
    return subprocess.run([chromium, *flags, *args], capture_output=True, text=True, timeout=120)


def _measure(chromium: str, page: Path, tmp: Path, width: int = WIDTH) -> dict:
    probe = tmp / f"{page.stem}-measured.html"
    probe.write_text(page.read_text().replace("</body>", MEASURE + "</body>"))
    run = _run(chromium, tmp, "--dump-dom", probe.as_uri(), width=width)
    found = re.search(r'<pre id="fdd-measure">(.*?)</pre>', run.stdout, re.S)
    assert found, run.stderr[-2000:]
    return json.loads(found.group(1).replace("&quot;", '"'))


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """Reports a user makes: the tank leak estimate, the motor diagnosis, a CSV fdd did not write, a rule
    base alone, and the rule bases of the motor diagnoser beside its diagnosis."""
    from fddcli.cli.app import main

    d = tmp_path_factory.mktemp("pages")
    tank, motor = str(REPO / "specs/quadruple_tank.yaml"), str(REPO / "specs/induction_motor.yaml")
    steps = [
        ["simulate", tank, "--scenario", "leak_tank1", "--seed", "1", "-o", str(d / "tank.csv")],
        ["residuals", tank, str(d / "tank.csv"), "-o", str(d / "tank_res.csv")],
        ["simulate", motor, "--scenario", "diag_winding", "--duration", "3", "-o", str(d / "motor.csv")],
        ["residuals", motor, str(d / "motor.csv"), "-o", str(d / "motor_res.csv")],
        ["diagnose", "--rules", str(REPO / "specs/motor_diagnoser.yaml"), str(d / "motor_res.csv"),
         "-o", str(d / "motor_diag.csv"), "--exit-zero"],
        ["report", str(d / "tank.csv"), str(d / "tank_res.csv"), "-o", str(d / "tank.html")],
        ["report", str(d / "motor.csv"), str(d / "motor_res.csv"), str(d / "motor_diag.csv"),
         "-o", str(d / "motor.html")],
        ["report", str(REPO / "data/motor_residuals.csv"), "-o", str(d / "any_csv.html")],
        ["report", str(REPO / "specs/motor_winding.yaml"), "-o", str(d / "rules.html")],
        ["report", str(d / "motor_diag.csv"), str(REPO / "specs/motor_diagnoser.yaml"), "-o",
         str(d / "diagnoser_rules.html")],
    ]
    for argv in steps:
        assert main(["-q", *argv]) == 0, argv
    return {name: d / f"{name}.html" for name in PAGES}


PAGES = ["tank", "motor", "any_csv", "rules", "diagnoser_rules"]


@pytest.mark.parametrize("name", PAGES)
def test_verdict_is_in_the_first_viewport_and_nothing_overflows(pages, name, tmp_path):
    chromium = _chromium()
    m = _measure(chromium, pages[name], tmp_path)
    assert 0 <= m["top"] < HEIGHT and m["bottom"] <= HEIGHT, m
    assert m["scroll"] <= m["page"] and m["wide"] == [], m
    narrow = _measure(chromium, pages[name], tmp_path, NARROW)
    assert narrow["page"] <= NARROW and narrow["scroll"] <= narrow["page"] and narrow["wide"] == [], narrow
    shot = tmp_path / f"{name}.png"
    _run(chromium, tmp_path, f"--screenshot={shot}", pages[name].as_uri())
    assert shot.stat().st_size > 10_000  # the artefact, kept under the test's temporary folder
