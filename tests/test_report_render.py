"""fdd report / fdd plot: inputs of every kind, self-contained HTML, Markdown with images, bad input."""
from __future__ import annotations

import html.parser
import json
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from fddcli.cli.app import main
from fddcli.report import plots
from fddcli.report.inputs import kind_of_columns
from fddcli.data.sidecar import write_sidecar

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _run(*args) -> int:
    return main(["-q", *map(str, args)])


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """Short runs of the shipped scenarios through every command whose output fdd report reads."""
    d = tmp_path_factory.mktemp("outputs")
    motor, tanks = SPECS / "induction_motor.yaml", SPECS / "quadruple_tank.yaml"
    f = {k: d / v for k, v in dict(sim="motor.csv", res="res.csv", diag="diag.csv", diag_json="diag.json",
                                    normal="normal.csv", leak="leak.csv", mon="monitor.yaml", det="det.csv",
                                    det_json="det.json", show="show.json", states="states.csv", fo="fo.csv",
                                    tank="tank.csv").items()}
    assert _run("simulate", motor, "-s", "bearing_abrupt", "--duration", "2.2", "-o", f["sim"]) == 0
    assert _run("residuals", motor, f["sim"], "-o", f["res"]) == 0
    assert _run("diagnose", "--rules", SPECS / "motor_diagnoser.yaml", f["res"], "-o", f["diag"], "--exit-zero") == 0
    import contextlib
    import io

    for args, name in ((("diagnose", "--rules", SPECS / "motor_diagnoser.yaml", f["res"], "--json", "--exit-zero"),
                        "diag_json"),):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert _run(*args) == 0
        f[name].write_text(buf.getvalue())
    assert _run("simulate", tanks, "--duration", "300", "-o", f["normal"]) == 0
    assert _run("simulate", tanks, "-s", "leak_tank1", "--duration", "500", "-o", f["leak"]) == 0
    assert _run("pca", "fit", f["normal"], "--columns", "v1,v2,y1,y2", "-o", f["mon"]) == 0
    assert _run("detect", "-m", f["mon"], f["leak"], "-o", f["det"], "--exit-zero") == 0
    for args, name in ((("detect", "-m", f["mon"], f["leak"], "--json", "--exit-zero"), "det_json"),
                       (("pca", "show", f["mon"], "--json"), "show")):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert _run(*args) == 0
        f[name].write_text(buf.getvalue())
    f["states"].write_text("step,G,P\n0,0.9,0.1\n1,0.6,0.3\n2,0.6,0.3\n")
    f["fo"].write_text("time,fo\n0,0.5\n1,0.8\n")
    assert _run("simulate", SPECS / "two_tank.yaml", "-s", "crisp_events", "--duration", "10", "-o", f["tank"]) == 0
    return f


def _well_formed(text: str) -> ET.Element:
    """Parse the page as XML (every tag closed) and with html.parser; return the root."""
    class Strict(html.parser.HTMLParser):
        def __init__(self):
            super().__init__()
            self.stack: list[str] = []

        def handle_starttag(self, tag, attrs):
            if tag not in ("meta", "img", "br", "hr"):
                self.stack.append(tag)

        def handle_startendtag(self, tag, attrs):
            pass  # <meta/>, <img/>, <path/>: opened and closed at once

        def handle_endtag(self, tag):
            assert self.stack and self.stack.pop() == tag, f"unbalanced </{tag}>"

    p = Strict()
    p.feed(text)
    p.close()
    return ET.fromstring(text.split("\n", 1)[1])  # after <!DOCTYPE html>


def test_kind_of_columns():
    assert kind_of_columns(("time", "u1", "y1", "fault.leak")) == "simulation"
    assert kind_of_columns(("time", "r.y1", "r.y2")) == "residuals"
    assert kind_of_columns(("time", "t2", "t2_limit", "spe", "spe_limit", "alarm", "spe_scaled")) == "detect"
    assert kind_of_columns(("time", "zero", "bearing", "alarm.bearing")) == "diagnosis"
    assert kind_of_columns(("step", "G", "P")) == "des-run"
    assert kind_of_columns(("time", "fo")) == "observability"
    assert kind_of_columns(("a", "b")) is None


def test_report_of_every_kind_is_one_well_formed_page_without_warnings(cli, outputs, tmp_path):
    page = tmp_path / "report.html"
    inputs = [outputs[k] for k in ("sim", "res", "diag", "diag_json", "mon", "det", "det_json", "show", "states", "fo",
                                   "tank")]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = cli("report", *inputs, "--threshold", "0.05", "-o", page)
    assert (result.code, result.out) == (0, "")
    assert " ".join(result.err.split()) == f"wrote {page} (12 sections, figures embedded)"  # the verdict first, then one per input
    text = page.read_text()
    root = _well_formed(text)
    ns = ""
    titles = [h.text for h in root.iter(f"{ns}h2")]
    assert titles == ["verdict", f"simulation: {outputs['sim']}", f"residuals: {outputs['res']}", f"diagnosis: {outputs['diag']}",
                      f"diagnosis summary: {outputs['diag_json']}", f"PCA monitor: {outputs['mon']}",
                      f"PCA monitoring: {outputs['det']}", f"PCA detection summary: {outputs['det_json']}",
                      f"PCA monitor: {outputs['show']}", f"discrete-event state evolution: {outputs['states']}",
                      f"fuzzy observability: {outputs['fo']}", f"simulation: {outputs['tank']}"]
    images = [i.get("src") for i in root.iter("img")]
    assert len(images) >= 14 and all(s.startswith("data:image/png;base64,") for s in images)
    # self-contained: nothing to fetch, nothing to run
    assert "<script" not in text and "http://" not in text and 'src="http' not in text
    assert "first fault at t = 1.8." in text


def test_svg_figures_are_inline(cli, outputs, tmp_path):
    page = tmp_path / "r.html"
    assert cli("report", outputs["det"], "--format", "svg", "-o", page).code == 0
    root = _well_formed(page.read_text())
    assert not list(root.iter("img"))
    assert len(list(root.iter("{http://www.w3.org/2000/svg}svg"))) == 1


def test_markdown_writes_its_images_beside_it(cli, outputs, tmp_path):
    page = tmp_path / "r.md"
    result = cli("report", outputs["det_json"], outputs["mon"], "-o", page)
    assert result.code == 0
    text = page.read_text()
    refs = [line[line.index("](") + 2:-1] for line in text.splitlines() if line.startswith("![")]
    assert refs == ["r_files/det-contributions-spe.png", "r_files/det-contributions-t2.png",
                    "r_files/monitor-variance.png"]
    for ref in refs:
        data = (tmp_path / ref).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 5000
    assert "| PC | eigenvalue | variance % | cumulative % |" in text


def test_plot_writes_the_figures_alone(cli, outputs, tmp_path):
    result = cli("plot", outputs["diag"], "--format", "svg", "-o", tmp_path / "figs")
    assert result.code == 0
    paths = result.out.split()
    assert paths == [str(tmp_path / "figs" / "diag-places-1.svg")]
    assert Path(paths[0]).read_text().count("<svg") == 1


def test_images_differ_when_the_data_differ_and_repeat_when_not():
    t = np.linspace(0, 1, 50)
    a = plots.encode(plots.residuals(t, np.sin(6 * t)[:, None], ["r.y"], 0.5))
    b = plots.encode(plots.residuals(t, np.sin(6 * t)[:, None], ["r.y"], 0.5))
    c = plots.encode(plots.residuals(t, np.cos(6 * t)[:, None], ["r.y"], 0.5))
    assert len(a) > 5000 and a.startswith(b"\x89PNG")
    assert a == b and a != c
    s1 = plots.encode(plots.variance(np.array([3.0, 2.0, 1.0]), 2), "svg")
    s2 = plots.encode(plots.variance(np.array([3.0, 1.0, 1.0]), 2), "svg")
    assert s1 != s2 and s1 == plots.encode(plots.variance(np.array([3.0, 2.0, 1.0]), 2), "svg")


def test_every_plot_renders():
    t = np.arange(10.0)
    q = np.tile([0.2, 0.8], (10, 1))
    figs = [plots.signals(t, q, ["a", "b"], 3.0), plots.places(t, q, ["a", "b"], [0.5, None], q > 0.5, 2.0),
            plots.state_evolution(t, q, ["a", "b"], np.full(10, 0.75)),
            plots.level_trajectories([("crisp", t, q), ("fuzzy", t, q[::-1])], ["h1", "h2"], [3.0]),
            plots.fault_bars(["pipe1", "pipe2"], np.array([0.0, 10.0]), np.array([0.2, 9.5])),
            plots.contributions(["x", "y"], np.array([1.0, 0.1]), "SPE"),
            plots.pca_statistics(t, t + 1, 5.0, t + 2, 4.0, t > 6)]
    assert all(len(plots.encode(f)) > 3000 for f in figs)


def test_sidecar_names_the_kind_when_the_columns_do_not(cli, tmp_path):
    data = tmp_path / "custom.csv"
    data.write_text("time,a,b\n0,1,2\n1,2,3\n")
    assert cli("report", data, "-o", tmp_path / "r.html").code == 0
    assert "time series: " in (tmp_path / "r.html").read_text()  # any CSV: a generic section
    write_sidecar(data, "evaluation", command="eval", spec=SPECS / "motor_winding.yaml")
    result = cli("report", data, "-o", tmp_path / "r.html")
    assert result.code == 0
    text = (tmp_path / "r.html").read_text()
    assert "rule-base evaluation" in text and "spec sha256" in text


def test_unknown_kind_is_one_line_and_exit_4(cli, tmp_path):
    # any CSV gets a report (a generic time-series section); a JSON document fdd did not write does not
    data = tmp_path / "x.json"
    data.write_text('{"a": 1}')
    out = tmp_path / "r.html"
    result = cli("report", data, "-o", out)
    assert (result.code, result.out) == (4, "")
    assert result.err == (f"{data}: error: unknown kind of JSON document; expected an output of fdd simulate, "
                          "residuals, detect, diagnose, des run, observability, pca fit/show, eval, identify or "
                          "invert (--json)\n")
    assert not out.exists()
    csv = tmp_path / "x.csv"
    csv.write_text("a,b\n1,2\n")
    assert cli("report", csv, "-o", out).code == 0


def test_empty_csv_is_exit_4(cli, tmp_path):
    data = tmp_path / "empty.csv"
    data.write_text("")
    result = cli("report", data, "-o", tmp_path / "r.html")
    assert (result.code, result.err) == (4, f"{data}:1: error: the file is empty; expected a header row and data rows\n")


def test_unknown_json_and_yaml_are_exit_4(cli, tmp_path):
    doc = tmp_path / "x.json"
    doc.write_text(json.dumps({"hello": 1}))
    result = cli("report", doc)
    assert (result.code, result.err) == (4, f"{doc}: error: unknown kind of JSON document; expected an output of fdd "
                                            "simulate, residuals, detect, diagnose, des run, observability, pca "
                                            "fit/show, eval, identify or invert (--json)\n")
    spec = tmp_path / "x.yaml"
    spec.write_text("fdd: 1\nkind: scenario\n")
    result = cli("report", spec)
    assert (result.code, result.err) == (4, f"{spec}: error: unknown kind of YAML input 'scenario'; expected a PCA "
                                            "monitor (kind: monitor) written by 'fdd pca fit', a rule base (kind: "
                                            "fuzzy), a diagnoser (kind: diagnoser) or a plant (kind: plant)\n")


def test_sidecar_from_a_newer_fdd_is_exit_4(cli, outputs, tmp_path):
    data = tmp_path / "r.csv"
    data.write_text(outputs["res"].read_text())
    side = write_sidecar(data, "residuals")
    doc = json.loads(side.read_text())
    doc["fdd_version"] = "99.0.0"
    side.write_text(json.dumps(doc))
    out = tmp_path / "r.html"
    result = cli("report", data, "-o", out)
    assert (result.code, result.out) == (4, "")
    assert result.err == (f"{side}: error: written by fdd '99.0.0' (sidecar layout 1), newer than this fdd "
                          "'0.1.0'; upgrade fdd to read it\n")
    assert not out.exists()


def test_a_failing_report_leaves_no_file(cli, outputs, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,r.y\n0,1\n1,x\n")
    out = tmp_path / "r.md"
    result = cli("report", outputs["res"], bad, "-o", out)
    assert result.code == 4 and result.err == f"{bad}:3:2: error: non-numeric value 'x' in column 'r.y'\n"
    assert list(tmp_path.iterdir()) == [bad]


def test_bad_output_suffix_and_format(cli, outputs, tmp_path):
    result = cli("report", outputs["fo"], "-o", tmp_path / "r.pdf")
    assert (result.code, result.err) == (2, f"error: expected an output ending in '.html' or '.md', but found "
                                            f"'{tmp_path / 'r.pdf'}'\n")
    assert cli("report", outputs["fo"], "--format", "gif").code == 2
    assert cli("report", "-", "-").code == 2
