"""Rule extraction: k-means (eq 5-14), sub/super-event memberships (6.3.2.2), GA (eqs 5-12, 5-13), fdd extract."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fddcli.cli.app import main
from fddcli.diagnose.cluster import elbow, kmeans, sub_event_memberships, super_event_memberships

SPECS = Path(__file__).resolve().parent.parent / "specs"
SMALL = ["-s", "single:0.5", "--faults", "param3,param4,act1", "--start", "0.02", "-k", "6", "-n", "4", "-r", "2",
         "--seed", "3", "--stride", "5"]


def test_kmeans_cost_is_eq_5_14_and_restarts_keep_the_lowest():
    from scipy.cluster.vq import vq

    rng = np.random.default_rng(0)
    blobs = np.array([[0.0, 0.0], [5.0, 5.0], [0.0, 5.0]])
    x = np.concatenate([c + 0.1 * rng.standard_normal((50, 2)) for c in blobs])
    res = kmeans(x, 3, restarts=5, seed=1)
    codes, dist = vq(x, res.centres)  # scipy's nearest-centre assignment as the oracle
    assert np.array_equal(codes, res.labels)
    assert res.cost == pytest.approx(float((dist ** 2).sum()))
    assert res.cost == res.costs.min()
    found = sorted(map(tuple, np.round(res.centres)))
    assert found == sorted(map(tuple, blobs))


def test_kmeans_is_deterministic_with_its_seed_and_rejects_too_many_centres():
    x = np.random.default_rng(2).standard_normal((40, 3))
    a, b = kmeans(x, 4, 3, seed=9), kmeans(x, 4, 3, seed=9)
    assert np.array_equal(a.centres, b.centres) and a.cost == b.cost
    with pytest.raises(ValueError, match="k-means needs 1 <= k <= 40"):
        kmeans(x, 41)


def test_elbow_of_a_knee_shaped_curve():
    ks = [1, 2, 3, 4, 5, 6]
    assert elbow(ks, [100, 20, 12, 10, 9, 8.5]) == 2


def test_sub_event_memberships_inverse_square_distance_cut_and_normalise():
    c = np.array([[0.0], [1.0], [10.0]])
    mu = sub_event_memberships(np.array([[0.0], [0.25]]), c, cut=0.05)
    assert mu[0].tolist() == [1.0, 0.0, 0.0]  # on a centre
    # distances 0.25, 0.75, 9.75: weights 1, 1/9, 1/1521 -> the last is below 5 % and zeroed
    w = np.array([1.0, 1.0 / 9.0, 0.0])
    assert np.allclose(mu[1], w / w.sum())


def test_super_event_membership_is_the_product_over_the_sequence():
    sub = np.array([[0.8, 0.2], [0.6, 0.4], [0.1, 0.9]])
    seqs = np.array([[0, 0, 1], [0, 1, 1], [1, 1, 1]])  # oldest first
    mu = super_event_memberships(sub, seqs, cut=0.0)
    assert np.all(mu[:2] == 0)  # fewer than 3 samples of history
    raw = np.array([0.8 * 0.6 * 0.9, 0.8 * 0.4 * 0.9, 0.2 * 0.4 * 0.9])
    assert np.allclose(mu[2], raw / raw.sum())
    cut = super_event_memberships(sub, seqs, cut=0.3)
    assert cut[2, 2] == 0 and np.isclose(cut[2].sum(), 1.0)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    d = tmp_path_factory.mktemp("extract")
    main(["--quiet", "extract", "kmeans", str(SPECS / "helicopter.yaml"), *SMALL, "-o", str(d / "r.yaml"), "--json"])
    return d


def test_extract_kmeans_writes_loadable_appendix_a_rules_deterministically(small, tmp_path, capsys):
    capsys.readouterr()
    code = main(["--quiet", "extract", "kmeans", str(SPECS / "helicopter.yaml"), *SMALL, "-o", str(tmp_path / "r.yaml"),
                 "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0
    assert (tmp_path / "r.yaml").read_bytes() == (small / "r.yaml").read_bytes()
    assert (tmp_path / "r_diagnoser.yaml").read_bytes() == (small / "r_diagnoser.yaml").read_bytes()
    assert doc["types"] == 4 and doc["centres"] == 6 and doc["rules"] <= 4 and doc["places"] == ["param3", "param4", "act1"]
    from fddcli.compile.check import check_fuzzy
    from fddcli.spec.document import load_spec

    checked = check_fuzzy(load_spec(tmp_path / "r.yaml"))["fdes"]
    assert all(r.notation == "appendix_a" for r in checked.rules)
    assert len(checked.system.inputs) == doc["super_events"]


def test_extracted_diagnoser_isolates_its_training_fault(small, tmp_path, capsys):
    from fddcli.detect.residuals import normalise
    from fddcli.plants import load_plant
    from fddcli.simulate.run import simulate

    plant = load_plant(SPECS / "helicopter.yaml")
    h = simulate(plant, "nominal", noise=False)
    f = simulate(plant, {"param3": 0.5}, h.t, noise=False)
    r = normalise(f.y - h.y, plant)
    rows = ["time," + ",".join(f"r.{m}" for m in plant.measured)]
    rows += [",".join([f"{t:.6g}"] + [repr(float(v)) for v in r[:, k]]) for k, t in enumerate(h.t)]
    (tmp_path / "res.csv").write_text("\n".join(rows) + "\n")
    capsys.readouterr()
    code = main(["diagnose", "--rules", str(small / "r_diagnoser.yaml"), str(tmp_path / "res.csv"), "--json"])
    cap = capsys.readouterr()
    assert cap.out, cap.err
    out = json.loads(cap.out)
    assert code == 1 and out["faults"][0]["name"] == "param3" and out["faults"][0]["degree"] == pytest.approx(0.5, abs=1e-3)


def test_centres_auto_prints_and_reports_the_cost_curve(tmp_path, capsys):
    args = [a for a in SMALL if a not in ("-k", "6")]
    code = main(["extract", "kmeans", str(SPECS / "helicopter.yaml"), *args, "-k", "auto", "--sweep", "2,4,8",
                 "-o", str(tmp_path / "r.yaml"), "--json"])
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert code == 0
    curve = [c["cost"] for c in doc["cost_curve"]]
    assert [c["centres"] for c in doc["cost_curve"]] == [2, 4, 8] and curve == sorted(curve, reverse=True)
    # the knee (starred) is one of the sweep; the sub-events are its centres plus, since issue 26, a
    # centre at 0 and one at each fault's final residual that the knee's centres would call healthy
    (knee,) = [int(ln.split()[0]) for ln in cap.err.splitlines() if ln.strip().endswith("*") or " * " in ln]
    assert knee in (2, 4, 8) and knee <= doc["centres"] <= knee + 1 + 3 and "k-means cost J" in cap.err


def test_ga_fitness_is_worse_or_equal_than_the_known_consequents(tmp_path, capsys):
    code = main(["--quiet", "extract", "ga", str(SPECS / "helicopter.yaml"), *SMALL, "--population", "8",
                 "--generations", "6", "-o", str(tmp_path / "g.yaml"), "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["method"] == "ga"
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS

    assert schema_errors(doc, SCHEMAS["extract ga"]) == []
    hist = doc["history"]
    assert len(hist) == 6 and all(a >= b for a, b in zip(hist, hist[1:]))  # elitism: never worse
    assert doc["fitness"] == hist[-1] >= doc["kmeans_fitness"]


def test_error_more_centres_than_samples(tmp_path, capsys):
    args = [a for a in SMALL if a not in ("-k", "6")]
    code = main(["extract", "kmeans", str(SPECS / "helicopter.yaml"), *args, "-k", "100000", "-o", str(tmp_path / "r.yaml")])
    assert code == 2
    assert capsys.readouterr().err.strip().endswith("error: --centres 100000 is more than the 1474 training samples")


def test_error_sequence_longer_than_data_exit_4(small, tmp_path, capsys):
    data = tmp_path / "short.csv"
    data.write_text("time,r.y_u,r.y_v,r.y_w,r.y_p,r.y_q,r.y_r\n0,0,0,0,0,0,0\n0.002,0,0,0,0,0,0\n")
    assert main(["diagnose", "--rules", str(small / "r_diagnoser.yaml"), str(data)]) == 4
    assert capsys.readouterr().err == (f"{data}:3: error: the super events of 'helicopter_diagnoser' are sequences "
                                       "of 4 sub-events, but the data has only 2 rows\n")


def test_ramp_trains_each_faulty_type_also_ramped_in():
    # --ramp: every faulty type again as 'name~ramp' with an incipient profile over the ramp; the ramped run's
    # residuals grow from zero where the abrupt run's jump (6.3.3 Scenario 2 is incipient)
    from fddcli.diagnose.extract import parse_scenarios, training_set, with_ramps
    from fddcli.plants import load_plant

    plant = load_plant(SPECS / "helicopter.yaml")
    types = with_ramps(parse_scenarios(plant, ["single:0.5"], ["param3"]), 0.2)
    assert [(t.name, t.faults, t.ramp) for t in types] == [
        ("healthy", (), 0.0), ("param3=0.5", (("param3", 0.5),), 0.0), ("param3=0.5~ramp", (("param3", 0.5),), 0.2)]
    data = training_set(plant, types, start=0.02)
    abrupt, ramped = (np.abs(r).max(axis=1) for r in data.residuals[1:])
    k = data.onset + 5  # 0.01 s into the fault: the ramp has reached 5 % of its size
    assert 0 < ramped[k] < 0.2 * abrupt[k]
    assert ramped[-1] == pytest.approx(abrupt[-1], rel=0.5)  # both end at the full size's effect, order of magnitude
