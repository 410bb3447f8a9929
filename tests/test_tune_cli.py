"""``fdd rules tune``: the command-line contract."""
from __future__ import annotations

import json

import numpy as np
import pytest

from fddcli.data import read_table
from mackey_glass import COLUMNS, pairs

TRAIN_CSV, CHECK_CSV = "data/mackey_glass_train.csv", "data/mackey_glass_check.csv"


@pytest.fixture(autouse=True)
def _at_repo(repo, monkeypatch):
    monkeypatch.chdir(repo)


def test_the_shipped_mackey_glass_files_are_the_generated_pairs():
    for path, rows in zip((TRAIN_CSV, CHECK_CSV), pairs()):
        table = read_table(path)
        assert table.columns == COLUMNS
        np.testing.assert_array_equal(table.data, rows)


def test_anfis_from_a_grid_writes_a_fis_and_prints_each_epoch(cli, tmp_path):
    out = tmp_path / "mg.fis"
    res = cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "y", "--validation", CHECK_CSV,
              "--epochs", "3", "-o", str(out), "--json")
    assert res.code == 0, res.err
    doc = json.loads(res.out)
    assert (doc["method"], doc["chosen_epoch"], doc["validation_samples"], doc["output"]) == ("anfis", 3, 500, str(out))
    assert [e["epoch"] for e in doc["epochs"]] == [1, 2, 3]
    lines = res.err.splitlines()
    assert lines[0].startswith("epoch 1: training 0.0028125, validation 0.00361627")
    assert lines[-1].startswith("anfis: training RMSE ")
    assert out.read_text().startswith("[System]\nName='tuned'\nType='sugeno'")
    again = cli("rules", "tune", str(out), TRAIN_CSV, "--target", "y", "--method", "lse", "--tune", "consequents",
                "--to", "fll")
    assert again.code == 0 and again.out.startswith("Engine: tuned\n")


def test_a_grid_too_large_is_refused_with_what_to_do(cli):
    res = cli("rules", "tune", "--init", "grid:6", TRAIN_CSV, "--target", "y")
    assert res.code == 2 and res.out == ""
    assert res.err == ("error: --init grid:6: a grid of 6 membership functions over 4 inputs makes 1296 rules, more "
                       "than the 1024 fdd tunes; give fewer per input (grid:5), fewer --inputs, or --init clusters:K "
                       "(K rules)\n")


def test_anfis_on_a_mamdani_rule_base_is_a_usage_error(cli):
    res = cli("rules", "tune", "specs/motor_winding.yaml", "data/motor_residuals.csv", "--target", "x",
              "--system", "fdes")
    assert res.code == 2
    assert "--method anfis tunes Sugeno rule bases" in res.err and "use --method de, anneal or powell" in res.err


def test_a_missing_target_column_is_a_data_error(cli):
    res = cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "z", "--inputs", "x1,x2")
    assert res.code == 4
    assert res.err.startswith(f"{TRAIN_CSV}:1: error: ")


def test_clusters_make_k_rules(cli, tmp_path):
    out = tmp_path / "c.yaml"
    res = cli("rules", "tune", "--init", "clusters:3", TRAIN_CSV, "--target", "y", "--method", "lse",
              "--tune", "consequents", "-o", str(out), "--json", "--seed", "2")
    assert res.code == 0, res.err
    doc = json.loads(res.out)
    assert doc["rules"] == "--init clusters:3"
    # three local linear models beat the one global linear model (lstsq on [x, 1]: RMSE 0.095) fourfold
    table = read_table(TRAIN_CSV).data
    A = np.column_stack([table[:, :4], np.ones(len(table))])
    linear = np.sqrt(np.mean((A @ np.linalg.lstsq(A, table[:, 4], rcond=None)[0] - table[:, 4]) ** 2))
    assert doc["training_error"] < linear / 4
    from fddcli.compile.check import check_fuzzy, load_fuzzy

    checked = check_fuzzy(load_fuzzy(str(out)))["tuned"]
    assert len(checked.rules) == 3 and all(len(v.terms) == 3 for v in checked.system.inputs)


def test_kfold_chooses_the_epoch_count(cli, tmp_path):
    res = cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "y", "--kfold", "2", "--epochs", "3",
              "-o", str(tmp_path / "k.yaml"), "--json")
    assert res.code == 0, res.err
    doc = json.loads(res.out)
    assert len(doc["cross_validation"]) == 3 and doc["kfold"] == 2
    assert len(doc["epochs"]) == int(np.argmin(doc["cross_validation"])) + 1


def test_the_json_is_the_api_result_and_fits_its_schema(cli, tmp_path):
    import dataclasses

    from fddcli import api
    from fddcli.api.model import schema_errors
    from fddcli.api.results import SCHEMAS
    from fddcli.cli.output import json_text

    out = str(tmp_path / "mg.yaml")
    res = cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "y", "--epochs", "2", "-o", out, "--json")
    assert res.code == 0, res.err
    doc = api.tune(None, TRAIN_CSV, ["y"], init="grid:2", epochs=2)
    assert res.out == json_text(dataclasses.replace(doc, output=out))
    assert schema_errors(json.loads(res.out), SCHEMAS["rules tune"]) == []
    assert open(out).read() == doc.text("yaml")


def test_a_fuzzylite_rule_base_and_a_bad_init_are_refused(cli, tmp_path):
    fll = tmp_path / "mg.fll"
    assert cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "y", "--epochs", "1", "-o", str(fll)).code == 0
    res = cli("rules", "tune", str(fll), TRAIN_CSV, "--target", "y")
    assert res.code == 2
    assert res.err == ("error: rule set 'tuned' has fuzzylite semantics; fdd tunes MATLAB-semantics rule bases "
                       "(YAML or .fis), and writes the result as .fll if you want one\n")
    res = cli("rules", "tune", "--init", "grid:two", TRAIN_CSV, "--target", "y")
    assert res.code == 2 and res.err == "error: --init: expected 'grid:N[,SHAPE]' or 'clusters:K', but found 'grid:two'\n"


def test_training_rows_from_stdin(cli, repo):
    text = (repo / TRAIN_CSV).read_text()
    res = cli("rules", "tune", "--init", "grid:2,gaussmf", "-", "--target", "y", "--method", "lse", "--tune",
              "consequents", "--to", "fis", stdin=text)
    assert res.code == 0, res.err
    assert "MF1='mf1':'gaussmf'," in res.out and res.err.startswith("epoch 1: training ")


def test_json_needs_an_output_file(cli):
    res = cli("rules", "tune", "--init", "grid:2", TRAIN_CSV, "--target", "y", "--json")
    assert res.code == 2 and "give -o" in res.err
