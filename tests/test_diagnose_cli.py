"""`fdd diagnose`: contract, the shipped motor diagnoser spec, and one test per error message."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from fddcli.cli.app import main

SPECS = Path(__file__).resolve().parent.parent / "specs"


def _residuals(path: Path, speed: float, current: float, n: int = 400, start: int = 200) -> Path:
    t = np.arange(n) * 1e-3
    s = np.where(np.arange(n) >= start, speed, 0.0)
    c = np.where(np.arange(n) >= start, current, 0.0)
    rows = ["time,speed_residual,current_residual"] + [f"{a:.4f},{b},{d}" for a, b, d in zip(t, s, c)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_fuzzy_spec_runs_as_diagnoser_big_speed_residual_isolates_bearing(tmp_path, capsys):
    data = _residuals(tmp_path / "r.csv", 0.9, 0.3)
    code = main(["diagnose", "--rules", str(SPECS / "motor_bearing.yaml"), str(data), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1
    assert out["kind"] == "fdes" and [f["name"] for f in out["faults"]] == ["bearing"]
    assert out["faults"][0]["rank"] == 1 and out["faults"][0]["degree"] > 0.7
    assert set(out["faults"][0]) >= {"name", "degree", "peak", "first_time", "rank"}
    assert [p["name"] for p in out["places"]] == ["bearing", "zero_bearing"]


def test_csv_has_time_places_and_alarm_columns_and_exit_zero(tmp_path, capsys):
    data = _residuals(tmp_path / "r.csv", 0.9, 0.3)
    code = main(["diagnose", "--rules", str(SPECS / "motor_bearing.yaml"), str(data), "--exit-zero"])
    lines = capsys.readouterr().out.splitlines()
    assert code == 0
    assert lines[0] == "time,bearing,zero_bearing,alarm.bearing"
    assert len(lines) == 401 and lines[-1].endswith(",1")


def _motor_diagnoser(tmp_path: Path, text: str | None = None) -> Path:
    for f in ("motor_winding.yaml", "motor_bearing.yaml"):
        shutil.copy(SPECS / f, tmp_path / f)
    p = tmp_path / "diag.yaml"
    p.write_text(text if text is not None else (SPECS / "motor_diagnoser.yaml").read_text())
    return p


def _motor_csv(path: Path, speed: float, current: float) -> Path:
    n, start = 600, 100
    k = np.arange(n)
    s = np.where(k >= start, speed, 0.0)
    c = np.where(k >= start, current, 0.0)
    rows = ["time,r.speed,r.ia,r.ib,r.ic"] + [f"{i * 1e-4:.4f},{a},{b},{b},{b}" for i, a, b in zip(k, s, c)]
    path.write_text("\n".join(rows) + "\n")
    return path


def _motor_run(tmp_path, capsys, spec, speed, current, *args) -> dict:
    data = _motor_csv(tmp_path / "d.csv", speed, current)
    main(["diagnose", "--rules", str(spec), str(data), "--json", "--exit-zero", *args])
    out = json.loads(capsys.readouterr().out)
    assert out["detected_at"] == pytest.approx(0.0119)  # 20 samples of persistence after t = 0.01
    return out


@pytest.mark.parametrize("form", ["rules", "transitions"])
def test_motor_fdes_orders_bearing_and_winding(tmp_path, capsys, form):
    spec = _motor_diagnoser(tmp_path)
    bearing = _motor_run(tmp_path, capsys, spec, -0.0095, 0.034, "--form", form)
    winding = _motor_run(tmp_path, capsys, spec, 0.0, 0.17, "--form", form)
    peak = lambda out: {p["name"]: p["peak"] for p in out["places"]}  # noqa: E731
    # the bearing FDES base (Appendix B table 3) only fires on equal place labels, so its place
    # alternates between two values: compare peaks, and check which faults are isolated
    assert peak(bearing)["bearing"] > peak(bearing)["winding"]
    assert peak(winding)["winding"] > peak(winding)["bearing"]
    assert "bearing" in [f["name"] for f in bearing["faults"]]
    assert "winding" not in [f["name"] for f in bearing["faults"]]
    assert "winding" in [f["name"] for f in winding["faults"]]
    assert "bearing" not in [f["name"] for f in winding["faults"]]


def test_motor_fdes_rule_form_step_values(tmp_path, capsys):
    # docs/diagnose.md: under a big speed step the bearing place alternates 0.76 / 0.5 (no rule fires
    # on unequal place labels: MATLAB's midpoint) and the winding place holds 0.41; under a big current
    # step the bearing place alternates 0.08 / 0.5 and the winding place ends at 0.82
    spec = _motor_diagnoser(tmp_path)
    data = _motor_csv(tmp_path / "b.csv", -0.0095, 0.034)
    main(["diagnose", "--rules", str(spec), str(data), "--exit-zero"])
    rows = [line.split(",") for line in capsys.readouterr().out.splitlines()]
    col = {n: i for i, n in enumerate(rows[0])}
    last = [[float(r[col[p]]) for r in rows[-2:]] for p in ("bearing", "winding")]
    assert sorted(last[0]) == pytest.approx([0.5, 0.76], abs=0.01)
    assert last[1] == pytest.approx([0.41, 0.41], abs=0.01)
    data = _motor_csv(tmp_path / "w.csv", 0.0, 0.17)
    main(["diagnose", "--rules", str(spec), str(data), "--exit-zero"])
    rows = [line.split(",") for line in capsys.readouterr().out.splitlines()]
    last = [[float(r[col[p]]) for r in rows[-2:]] for p in ("bearing", "winding")]
    assert sorted(last[0]) == pytest.approx([0.08, 0.5], abs=0.01)
    assert last[1] == pytest.approx([0.82, 0.82], abs=0.01)


@pytest.mark.parametrize("speed, current, changes", [
    # event h (big speed, zero current): Table 6.3 bearing MCF (centroid 0.6), winding ZCF, motor SCF
    (-0.0095, 0.0, {"bearing": 0.6, "zero_bearing": -0.6, "winding": 0.0, "motor": 0.4}),
    # event r (zero speed, big current): winding BCF (0.8), bearing ZCF, motor BCF; Appendix B table 2
    # rule 25 ('1 3 3 1, 2 1') lowers the zero-winding place by a further 0.6733 ('negative big')
    (0.0, 0.17, {"bearing": 0.0, "winding": 0.8, "zero_winding": -0.8 - 0.6733, "motor": 0.8}),
])
def test_motor_fdeds_table_6_3_raises_the_fault_places_from_healthy(tmp_path, capsys, speed, current, changes):
    # section 6.2.3: in the healthy places the FDEDS rules are Table 6.3's; the printed Appendix B bases
    # add nothing else here (table 4 fires only on equal place labels). q += gain * dq * dt over the
    # 481 gated steps (0.0119 to 0.0599 s) of 1e-4 s, gain 0.45
    spec = _motor_diagnoser(tmp_path)
    out = _motor_run(tmp_path, capsys, spec, speed, current, "--kind", "fdeds")
    final = {p["name"]: p["final"] for p in out["places"]}
    for place, dq in changes.items():
        start = 1.0 if place.startswith("zero_") else 0.0
        assert final[place] == pytest.approx(start + 0.45 * dq * 481e-4, abs=1e-4), place


def test_motor_diagnoser_healthy_data_no_fault_exit_0(tmp_path, capsys):
    spec = _motor_diagnoser(tmp_path)
    data = _motor_csv(tmp_path / "h.csv", 0.0, 0.0)
    assert main(["diagnose", "--rules", str(spec), str(data)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == ("time,zero_motor,zero_bearing,zero_winding,motor,bearing,winding,"
                      "alarm.motor,alarm.bearing,alarm.winding")
    assert out[-1] == "0.0599,1,1,1,0,0,0,0,0,0"


def test_missing_residual_column_exit_4_names_columns_once_and_suggests_binding(tmp_path, capsys):
    # speed_residual is read as is (a column of its name); current_residual's binding wants the phases
    data = tmp_path / "r.csv"
    data.write_text("time,speed_residual\n0,0\n")
    assert main(["diagnose", "--rules", str(SPECS / "motor_bearing.yaml"), str(data)]) == 4
    assert capsys.readouterr().err == (
        f"{data}:1: error: missing residual columns 'r.ia', 'r.ib', 'r.ic' that the rule base 'motor_bearing' "
        "reads; the file has 'time', 'speed_residual'; bind the inputs to columns in the spec's 'sources' "
        "section or with --bind current_residual=COLUMN[:SCALE], or run the diagnoser that maps them "
        f"('fdd diagnose --rules {SPECS / 'motor_diagnoser.yaml'}')\n")


def test_missing_column_of_a_diagnoser_spec_has_no_binding_hint(tmp_path, capsys):
    spec = _motor_diagnoser(tmp_path)
    data = tmp_path / "r.csv"
    data.write_text("time,r.speed\n0,0\n")
    assert main(["diagnose", "--rules", str(spec), str(data)]) == 4
    assert capsys.readouterr().err == (
        f"{data}:1: error: missing residual columns 'r.ia', 'r.ib', 'r.ic' that the diagnoser 'motor_diagnoser' "
        "reads; the file has 'time', 'r.speed'\n")


#: the winding FDES rule base as motor_diagnoser.yaml binds it (its own speed scaling)
WINDING_FDES = "{file: motor_winding.yaml, system: fdes, inputs: {speed_residual: speed_residual_w}}"


def _error(tmp_path, capsys, old: str, new: str) -> str:
    text = (SPECS / "motor_diagnoser.yaml").read_text()
    assert old in text
    spec = _motor_diagnoser(tmp_path, text.replace(old, new, 1))
    data = _motor_csv(tmp_path / "d.csv", 0.0, 0.0)
    assert main(["diagnose", "--rules", str(spec), str(data)]) == 3
    return capsys.readouterr().err.strip()


def test_error_rule_base_input_reads_unknown_name(tmp_path, capsys):
    err = _error(tmp_path, capsys, WINDING_FDES,
                 "{file: motor_winding.yaml, system: fdes, inputs: {speed_residual: speed_resid}}")
    assert err.endswith("error[E801]: rule base input 'speed_residual' reads 'speed_resid', which is no source, "
                        "event or place of the diagnoser (did you mean 'speed_residual'?)")


def test_error_rule_base_writes_undeclared_place(tmp_path, capsys):
    err = _error(tmp_path, capsys, WINDING_FDES,
                 WINDING_FDES.replace("}}", "}, outputs: {winding_next: windings}}"))
    assert err.endswith("error[E802]: rule base output 'winding_next' writes 'windings', which is not a place "
                        "of the diagnoser (did you mean 'winding'?)")


def test_error_threshold_outside_unit_interval(tmp_path, capsys):
    err = _error(tmp_path, capsys, "threshold: 0.55, description: 'place 5",
                 "threshold: 1.5, description: 'place 5")
    assert err.endswith("error[E803]: place 'bearing': threshold must be in [0, 1], but found '1.5'")
    assert ":64:" in err.split("error")[0] or err.split(":")[1].isdigit()


def test_error_event_table_unknown_event(tmp_path, capsys):
    err = _error(tmp_path, capsys, "rules: {e: ZF, f: ZF,", "rules: {e: ZF, q: ZF,")
    assert err.endswith("error[E805]: event table names unknown event 'q'")


def test_error_unknown_rule_system(tmp_path, capsys):
    err = _error(tmp_path, capsys, WINDING_FDES,
                 WINDING_FDES.replace("fdes", "fdez"))
    assert "error[E804]: rule spec '" in err and err.endswith(
        "motor_winding.yaml' has no system 'fdez' (did you mean 'fdes'?); expected one of 'fdes', 'fdeds'")


def test_error_bad_transition_matrix_shape(tmp_path, capsys):
    err = _error(tmp_path, capsys, "      e: [[1, 1, 1, 0, 0, 0], ", "      e: [")
    assert err.endswith("error[E806]: transition matrix of event 'e' must be 6x6 (one row and column per place), "
                        "but found 5x6")


def test_error_event_names_count(tmp_path, capsys):
    err = _error(tmp_path, capsys, "names: [e, f, ", "names: [f, ")
    assert err.splitlines()[0].endswith("error[E807]: events list 15 names, but the product alphabet of 'speed_residual', "
                        "'current_residual' has 16 events")


def test_error_detector_unknown_source(tmp_path, capsys):
    err = _error(tmp_path, capsys, "    current_residual: {threshold", "    current: {threshold")
    assert err.endswith("error[E808]: detector names unknown source 'current' (did you mean 'current_residual'?)")


def test_bad_kind_is_usage_error(tmp_path, capsys):
    data = _residuals(tmp_path / "r.csv", 0.0, 0.0)
    assert main(["diagnose", "--rules", str(SPECS / "motor_bearing.yaml"), str(data), "--kind", "des"]) == 2
    assert capsys.readouterr().err.strip() == "error: --kind must be 'fdes' or 'fdeds', but found 'des'"


def test_the_options_name_their_parameter_in_the_library_and_their_flag_on_the_command_line(cli):
    import dataclasses

    import fddcli.api as fdd
    from fddcli.api.diagnosers import DiagnoseOptions, ExtractOptions, GAOptions
    from fddcli.errors import UsageError

    data = str(SPECS.parent / "data" / "motor_residuals.csv")
    with pytest.raises(UsageError) as e:
        fdd.diagnose("motor_winding", data, kind="fdis")
    assert str(e.value) == "kind must be 'fdes' or 'fdeds', but found 'fdis'"
    r = cli("diagnose", "--rules", str(SPECS / "motor_winding.yaml"), data, "--kind", "fdis")
    assert r.code == 2 and r.err.strip() == "error: --kind must be 'fdes' or 'fdeds', but found 'fdis'"
    with pytest.raises(TypeError):
        fdd.diagnose("motor_winding", data, options=DiagnoseOptions(), kind="fdes")
    opts = DiagnoseOptions(form="transitions", bind=["r1=r.i_sa"], fail_on="winding")
    assert opts.bind == ("r1=r.i_sa",) and opts.gate(("winding",)).faults == {"winding"}
    with pytest.raises(dataclasses.FrozenInstanceError):
        opts.kind = "fdeds"
    # the extraction's options normalise what the command line gives as text, and check it where made
    x = ExtractOptions(centres="4", sweep="2,8")
    assert x.centres == 4 and x.sweep == (2, 8) and ExtractOptions(sweep="").sweep is None
    for bad, text in (({"sweep": "2,x"}, "sweep expects whole numbers separated by commas, but found '2,x'"),
                      ({"centres": "0"}, "centres must be a positive whole number or 'auto', but found '0'"),
                      ({"threshold": 1.5}, "threshold must be in [0, 1], but found '1.5'")):
        with pytest.raises(UsageError) as e:
            ExtractOptions(**bad)
        assert str(e.value) == text
    with pytest.raises(UsageError) as e:
        GAOptions(population=4, elite=4)
    assert str(e.value) == "elite must be smaller than population (4), but found '4'"
