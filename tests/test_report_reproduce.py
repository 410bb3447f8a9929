"""fdd reproduce: every experiment of issue 8 on the page, quick ones computed live, well-formed HTML."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from fddcli.report.reproduce import EXPERIMENTS

REPO = Path(__file__).resolve().parents[1]

#: the experiments the issue names, by the title words that identify each
NAMED = {
    "quadruple-tank-identification": "Quadruple tank: identification",
    "motor-pca": "Induction motor: PCA monitoring",
    "motor-identification": "Induction motor: identification",
    "pipeline-inversion": "Gas pipeline: inverse-model",
    "motor-diagnosis": "Induction motor: FDES/FDEDS diagnosis",
    "helicopter-fdes": "Helicopter: FDES",
    "examples-4": "Examples 4.1-4.5",
    "examples-5": "Examples 5.1 and 5.2",
    "two-tank": "Two-tank system",
}


def test_the_registry_holds_every_named_experiment():
    assert [e.name for e in EXPERIMENTS] == list(NAMED)
    for e in EXPERIMENTS:
        assert e.title.startswith(NAMED[e.name]) and e.thesis


def test_quick_reproduction_lists_every_experiment_with_a_verdict(cli, tmp_path):
    out, md = tmp_path / "repro", tmp_path / "repro.md"
    result = cli("reproduce", "--quick", "-o", out, "--markdown", md, "--only", "examples-4", "--only", "two-tank",
                 "--only", "motor-pca")
    assert result.code == 0, result.err
    assert " ".join(result.err.split()) == f"wrote {out / 'index.html'}: 1 reproduced, 1 differ, 1 not run"
    root = ET.fromstring((out / "index.html").read_text().split("\n", 1)[1])
    verdicts = [p.text for p in root.iter("p") if "verdict" in (p.get("class") or "")]
    # in the registry's order, whatever the order of --only
    assert verdicts[0] == "not run: long experiment, skipped by --quick; run 'fdd reproduce --only motor-pca'"
    assert verdicts[1] == ("reproduced: every state vector and FO value equals the thesis' (Example 4.5: "
                           "q = [0.6, 0.3], FO = 0.5)")
    assert verdicts[2].startswith("differs: the sign abstraction agrees with 32 of 36 Table 4.3 entries (5 of the "
                                  "thesis' 57 transitions missing, 2 extra), the simulated eq 4-22 with 18 of 36")
    assert sorted(p.name for p in out.iterdir()) == ["examples-4", "index.html", "motor-pca", "two-tank"]
    assert (out / "two-tank" / "two-tank-levels.png").stat().st_size > 10000
    text = md.read_text()
    assert "| 4.5 FO of [0.6, 0.3] | 0.5 | 0.5 |" in text


def test_list_and_unknown_experiment(cli):
    result = cli("reproduce", "--list")
    assert (result.code, result.out) == (0, "".join(f"{n}\n" for n in NAMED))
    result = cli("reproduce", "--only", "two-tanks")
    assert (result.code, result.err) == (2, "error: unknown experiment 'two-tanks' (did you mean 'two-tank'?); see "
                                            "'fdd reproduce --list'\n")


def test_committed_reproduction_page_has_every_experiment_and_a_verdict_each():
    text = (REPO / "docs" / "reproduction.md").read_text()
    sections = text.split("\n## ")[1:]
    assert [s.split("\n", 1)[0] for s in sections] == [e.title for e in EXPERIMENTS]
    for s in sections:
        verdict = s.split("\n")[2]
        assert verdict.startswith(("**reproduced**: ", "**differs**: ", "**not run**: ")), verdict


def test_reproduce_json_lists_every_item_with_a_verdict(cli, tmp_path):
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    result = cli("reproduce", "--quick", "-o", tmp_path / "r", "--only", "examples-4", "--only", "examples-5",
                 "--only", "motor-diagnosis", "--json")
    assert result.code == 0, result.err
    import json

    doc = json.loads(result.out)
    assert schema_errors(doc, SCHEMAS["reproduce"]) == []
    exps = {e["name"]: e for e in doc["experiments"]}
    assert [e["name"] for e in doc["experiments"]] == ["motor-diagnosis", "examples-4", "examples-5"]
    # Example 4.2 prints no state: it is not an item; the other four are reproduced
    assert [(i["name"][:3], i["verdict"]) for i in exps["examples-4"]["items"]] == [
        ("4.1", "reproduced"), ("4.4", "reproduced"), ("4.5", "reproduced"), ("4.5", "reproduced")]
    assert [(i["name"], i["verdict"]) for i in exps["examples-5"]["items"]] == [
        ("Example 5.1 observable", "reproduced"), ("Example 5.1 diagnosable", "reproduced"),
        ("Example 5.2 observable", "reproduced"), ("Example 5.2 diagnosable", "differs")]
    # a long experiment skipped by --quick still lists its items, as not run, with the thesis' values
    skipped = exps["motor-diagnosis"]
    assert skipped["status"] == "not-run" and len(skipped["items"]) == 6
    assert skipped["items"][0] == {"name": "Scenario I fdes: isolated faults", "thesis": "bearing", "fdd": None,
                                   "verdict": "not-run"}
    assert doc["items"] == {"reproduced": 7, "within-tolerance": 0, "differs": 1, "not-run": 6}
