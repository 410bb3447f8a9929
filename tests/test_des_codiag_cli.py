"""fdd diagnosability --site/--spec, fdd diagnoser build --site and fdd des diagnose: the command line contract."""
import json

import numpy as np
import pytest

from fddcli.api.model import schema_errors
from fddcli.api.results import SCHEMAS
from fddcli.cli.app import main

TANK = "specs/examples/tank_sensor_sites.yaml"

# libFAUDES' tutorial data/diag_system_4_decentralized1.gen and its specification, transcribed by hand
SYSTEM_1 = """<Generator>
"diag_system_4_decentralized1"
<Alphabet>
"a" +o+ "b" +o+ "c" +o+ "d" "e" "f" "h" "i"
</Alphabet>
<States>
"1" "2" "3" "4" "5" "6" "7" "8" "9"
</States>
<TransRel>
"1" "b" "2"
"1" "a" "3"
"1" "c" "4"
"2" "e" "5"
"3" "e" "6"
"4" "h" "7"
"5" "f" "2"
"5" "i" "8"
"6" "f" "3"
"6" "d" "9"
</TransRel>
<InitStates>
"1"
</InitStates>
<MarkedStates>
</MarkedStates>
</Generator>
"""
SPEC_1 = """<Generator>
"K"
<Alphabet>
"a" +o+ "b" +o+ "c" +o+ "d" "e" "f" "h" "i"
</Alphabet>
<States>
"1" "3" "6" "9"
</States>
<TransRel>
"1" "a" "3"
"3" "e" "6"
"6" "f" "3"
"6" "d" "9"
</TransRel>
<InitStates>
"1"
</InitStates>
<MarkedStates>
</MarkedStates>
</Generator>
"""


def _json(capsys, argv, code=0):
    assert main(argv) == code, capsys.readouterr().err
    doc = json.loads(capsys.readouterr().out)
    assert schema_errors(doc, SCHEMAS["diagnosability"]) == []
    return doc


def test_sites_from_the_spec_give_the_co_diagnosability_document(capsys):
    doc = _json(capsys, ["diagnosability", TANK, "--json"])
    assert (doc["verdict"], doc["diagnosable"]) == ("co-diagnosable", True)
    assert doc["faults"] == {"clog": "co-diagnosable", "leak": "co-diagnosable"}
    assert doc["sites"] == {"level": {"events": ["ok", "high"], "alone": "not-diagnosable"},
                            "pressure": {"events": ["ok", "drop"], "alone": "not-diagnosable"}}
    # a clog shows 'ok' as the normal tank does, then 'high': the level site knows 2 events after it
    assert doc["delay"] == 2
    assert doc["delay_witness"] == {"fault": "clog", "faulty": ["clog", "ok"], "after_fault": 1,
                                    "sites": {"level": {"normal": ["fill", "ok"], "observation": ["ok"]},
                                              "pressure": {"normal": ["fill", "ok"], "observation": ["ok"]}}}
    assert main(["diagnosability", TANK]) == 0
    out = capsys.readouterr()
    assert out.out == "co-diagnosable\n"
    assert "detection delay: some site is certain at most 2 events after every failure" in out.err


def test_site_options_replace_the_spec_sites_and_give_a_witness(capsys):
    doc = _json(capsys, ["diagnosability", TANK, "--site", "level=ok,high", "--json"])
    assert doc["verdict"] == "not-co-diagnosable" and "delay" not in doc
    assert doc["faults"] == {"clog": "co-diagnosable", "leak": "not-co-diagnosable"}
    w = doc["witness"]
    assert w["fault"] == "leak" and w["faulty"] == {"prefix": ["leak"], "cycle": ["ok", "drop"]}
    assert w["sites"]["level"]["observation"] == {"prefix": [], "cycle": ["ok"]}
    assert doc["sites"] == {"level": {"events": ["ok", "high"], "alone": "not-diagnosable"}}


def test_without_sites_the_document_keeps_its_keys(capsys, tmp_path):
    spec = tmp_path / "m.yaml"
    spec.write_text(open(TANK).read().split("sites:")[0])
    doc = _json(capsys, ["diagnosability", str(spec), "--json"])
    assert list(doc) == ["version", "verdict", "diagnosable", "witness", "reason", "faults", "verifier_states"]


def test_libfaudes_tutorial_system_against_its_specification(capsys, tmp_path):
    faudes = pytest.importorskip("faudes")
    g, k = tmp_path / "g.gen", tmp_path / "k.gen"
    g.write_text(SYSTEM_1)
    k.write_text(SPEC_1)
    doc = _json(capsys, ["diagnosability", str(g), "--spec", str(k), "--site", "1=d,e,f,i", "--site", "2=d,h",
                         "--json"])
    assert doc["verdict"] == "not-co-diagnosable" and doc["spec"] == "k"
    assert doc["witness"]["faulty"] == {"prefix": ["b", "e"], "cycle": ["f", "e"]}
    central = _json(capsys, ["diagnosability", str(g), "--spec", str(k), "--json"])
    assert central["verdict"] == "not-diagnosable" and set(central["witness"]) == {"fault", "faulty", "normal",
                                                                                   "observation"}
    assert bool(faudes.IsLanguageDiagnosable(faudes.System(str(g)), faudes.System(str(k)))) is False


@pytest.mark.parametrize("argv, message", [
    (["--site", "level"], "Error: Invalid value for --site: expected NAME=E1,E2, but found 'level'"),
    (["--site", "a=ok", "--site", "a=high"], "Error: Invalid value for --site: site 'a' is given twice"),
    (["--site", "a=clog"], "error: site 'a' lists event 'clog', which the model marks unobservable; a site "
                           "observes observable events only"),
])
def test_bad_sites_are_usage_errors(capsys, argv, message):
    assert main(["diagnosability", TANK, *argv]) == 2
    assert message in capsys.readouterr().err.splitlines()


def test_a_spec_site_with_an_unknown_or_unobservable_event_is_a_spec_error(capsys, tmp_path):
    spec = tmp_path / "m.yaml"
    spec.write_text(open(TANK).read().replace("pressure: [ok, drop]", "pressure: [ok, dorp, leak]"))
    assert main(["diagnosability", str(spec)]) == 3
    err = capsys.readouterr().err.splitlines()
    assert err[0].endswith("error[E502]: unknown event 'dorp' (did you mean 'drop'?)")
    assert err[1].endswith("error[E513]: site 'pressure' lists event 'leak', which is unobservable; a site "
                           "observes observable events only")


def test_a_verifier_beyond_its_bound_exits_4_with_the_bound(capsys, tmp_path):
    n = 12_000
    lines = ["<Generator>", '"ring"', "<Alphabet>", '"a" "f" +o+', "</Alphabet>", "<States>",
             " ".join(f'"{i}"' for i in range(n)), "</States>", "<TransRel>"]
    lines += [f'"{i}" "a" "{(i + 1) % n}"' for i in range(n)] + ['"0" "f" "5"']
    lines += ["</TransRel>", "<InitStates>", '"0"', "</InitStates>", "<MarkedStates>", "</MarkedStates>",
              "</Generator>"]
    g = tmp_path / "ring.gen"
    g.write_text("\n".join(lines) + "\n")
    assert main(["diagnosability", str(g), "--faults", "f", "--site", "A=a", "--site", "B=a"]) == 4
    assert capsys.readouterr().err == (
        "error: the co-diagnosability verifier of failure 'f' has up to 3,456,000,000,000 states "
        "(12,000^2 normal copies × 1 tracker × 12,000 plant states × 2), more than the 1,099,511,627,776 "
        "allowed; use fewer sites or a smaller model\n")


def test_diagnoser_build_for_a_site(capsys, tmp_path):
    assert main(["diagnoser", "build", TANK, "--site", "pressure"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["site"] == "pressure" and [d["failure"] for d in doc["diagnosers"]] == ["clog", "leak"]
    leak = doc["diagnosers"][1]
    faulty = [s for s in leak["states"] if s["status"] == "faulty"]
    assert faulty and all(e["failed"] for s in faulty for e in s["estimate"])
    assert {t["event"] for t in leak["transitions"]} == {"ok", "drop"}
    assert main(["diagnoser", "build", TANK, "--site", "x=ok"]) == 0
    assert json.loads(capsys.readouterr().out)["events"] == ["ok"]
    assert main(["diagnoser", "build", TANK, "--site", "presure"]) == 2
    assert ("Error: Invalid value for --site: unknown site 'presure' (did you mean 'pressure'?); the model "
            "declares 'level', 'pressure' (or give NAME=E1,E2)") in capsys.readouterr().err.splitlines()


def test_des_diagnose_fuses_the_sites_online(capsys, tmp_path):
    ev = tmp_path / "ev.csv"
    ev.write_text("event\nfill\nok\nclog\nok\nhigh\nok\n")
    assert main(["des", "diagnose", TANK, str(ev)]) == 1
    out = capsys.readouterr()
    rows = [r.split(",") for r in out.out.splitlines()]
    assert rows[0] == ["step", "event", "level", "pressure"]
    assert [r[2] for r in rows[1:]] == ["normal", "uncertain", "uncertain", "uncertain", "faulty", "faulty"]
    assert "site level is certain of failure 'clog' at step 5 (event 'high')" in out.err
    ev.write_text("event\nfill\nok\nfill\nok\n")
    assert main(["des", "diagnose", TANK, str(ev), "--exit-zero"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "4,ok,uncertain,uncertain"
    ev.write_text("event\nfill\nhigh\n")
    assert main(["des", "diagnose", TANK, str(ev)]) == 4
    assert capsys.readouterr().err == ("tank_sensor_sites: error: event 'high' at step 2 cannot occur in the model "
                                       "after the events before it\n")


def test_fusion_decides_within_the_delay_on_random_runs(tmp_path):
    # every failure is known to some site at most `delay` events after it (here 2), on random runs
    from fddcli.api import diagnosability, fuse_sites, load_model

    auto = load_model(TANK)
    delay = diagnosability(auto).delay
    rng = np.random.default_rng(3)
    src, ev, dst = auto.edges()
    for _ in range(30):
        x, word, fault_at = 0, [], None
        for step in range(12):
            out = np.flatnonzero(src == x)
            k = out[int(rng.integers(len(out)))]
            word.append(auto.events[ev[k]])
            x = int(dst[k])
            if fault_at is None and auto.fault_class[ev[k]] is not None:
                fault_at = step + 1
        path = tmp_path / "run.csv"
        path.write_text("event\n" + "\n".join(word) + "\n")
        f = fuse_sites(auto, str(path))
        if fault_at is None:
            assert f.decided is None
        elif fault_at + delay <= len(word):
            assert f.decided is not None and f.decided[0] <= fault_at + delay



def test_the_diagnosability_schema_names_the_site_fields(capsys):
    assert main(["schema", "diagnosability"]) == 0
    crisp = json.loads(capsys.readouterr().out)["oneOf"][0]
    props = crisp["properties"]
    assert {"spec", "sites", "delay", "delay_witness"} <= set(props)
    assert not {"spec", "sites", "delay", "delay_witness"} & set(crisp["required"])
    assert "co-diagnosable" in props["verdict"]["enum"]
