"""Rule-spec bindings (sources/places), --bind, and rule bases in every format wherever one is read."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from fddcli.cli.app import main
from fddcli.diagnose.binding import ColumnBinding, parse_bind, read_sources
from fddcli.errors import DataError, UsageError
from fddcli.data import Table

SPECS = Path(__file__).resolve().parent.parent / "specs"
DATA = Path(__file__).resolve().parent.parent / "data"


def test_parse_bind_forms():
    assert parse_bind("speed_residual=r.speed") == ("speed_residual", ("r.speed",), None)
    assert parse_bind("c = r.ia, r.ib ,r.ic : 0.17") == ("c", ("r.ia", "r.ib", "r.ic"), 0.17)


@pytest.mark.parametrize("text, message", [
    ("speed", "--bind expects INPUT=COLUMN[:SCALE] (e.g. 'speed_residual=r.speed:0.2'), but found 'speed'"),
    ("s=r.speed:0", "--bind 's=r.speed:0': the scale must be a positive number, but found '0'"),
    ("s=r.speed:abc", "--bind 's=r.speed:abc': the scale must be a positive number, but found 'abc'"),
    ("s=a,,b", "--bind 's=a,,b': empty column name"),
])
def test_parse_bind_errors(text, message):
    """The library names its parameter ('binds'), the command line prints the option ('--bind')."""
    from fddcli.errors import command_line_text

    with pytest.raises(UsageError) as exc:
        parse_bind(text)
    assert command_line_text(exc.value.args[0]) == message
    assert str(exc.value) == message.replace("--bind", "binds", 1)


def test_read_sources_combines_normalises_and_clips():
    t = Table(("a", "b", "c"), np.array([[3.0, 4.0, -0.5], [0.0, 0.0, 2.0]]), "x.csv")
    reads = ((ColumnBinding(("a", "b"), "rms", 10.0),), (ColumnBinding(("c",), None, 1.0, True),),
             (ColumnBinding(("a", "b"), "max_abs", 2.0),), (ColumnBinding(("a", "b"), "mean", 7.0),))
    r = read_sources(("s", "m", "x", "y"), reads, t, "d")
    assert r[:, 0] == pytest.approx([np.sqrt(12.5) / 10, 0.0])
    assert r[:, 1] == pytest.approx([0.5, 1.0])  # |c|, clipped to 1
    assert r[:, 2] == pytest.approx([1.0, 0.0])  # 4 / 2 clipped
    assert r[:, 3] == pytest.approx([0.5, 0.0])


def test_read_sources_takes_the_first_binding_found_and_names_missing_columns_once():
    t = Table(("time", "v"), np.zeros((1, 2)), "x.csv")
    r = read_sources(("s",), ((ColumnBinding(("w",)), ColumnBinding(("v",), None, 2.0)),), t, "d")
    assert r.shape == (1, 1)
    with pytest.raises(DataError) as exc:
        read_sources(("s", "u"), ((ColumnBinding(("w", "v"), "rms"),), (ColumnBinding(("w",)),)), t, "the thing",
                     lambda missing: f"; {missing}")
    assert exc.value.render() == ("x.csv:1: error: missing residual column 'w' that the thing reads; "
                                  "the file has 'time', 'v'; ['s', 'u']")


def _residual_csv(path: Path, speed: float, currents: tuple[float, float, float]) -> Path:
    rows = ["time,r.speed,r.ia,r.ib,r.ic"] + [f"{k * 0.01:.2f},{speed if k >= 10 else 0},"
                                              + ",".join(str(c if k >= 10 else 0) for c in currents)
                                              for k in range(60)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_binding_gives_the_same_places_as_the_normalised_columns(tmp_path, capsys):
    # |r.speed| / 0.2 = 0.02 (zero), rms(0.17, 0.17, 0.17) / 0.17 = 1 (big): the same run as a table
    # holding those rule inputs directly
    raw = _residual_csv(tmp_path / "raw.csv", -0.004, (0.17, -0.17, 0.17))
    pre = tmp_path / "pre.csv"
    pre.write_text("time,speed_residual,current_residual\n" + "".join(
        f"{k * 0.01:.2f},{0.02 if k >= 10 else 0},{1 if k >= 10 else 0}\n" for k in range(60)))
    outs = []
    for data in (raw, pre):
        assert main(["diagnose", "--rules", str(SPECS / "motor_winding.yaml"), str(data), "--exit-zero"]) == 0
        outs.append(capsys.readouterr().out)
    assert outs[0] == outs[1]
    assert outs[0].splitlines()[0] == "time,winding,zero_winding,alarm.winding"
    last = [float(x) for x in outs[0].splitlines()[-1].split(",")]
    assert last[1] > 0.55 and last[3] == 1.0  # the place threshold of the spec's 'places'


def test_bind_names_unknown_input(capsys):
    code = main(["diagnose", "--rules", str(SPECS / "motor_winding.yaml"), str(DATA / "motor_residuals.csv"),
                 "--bind", "speed_resid=r.speed"])
    assert code == 2
    assert capsys.readouterr().err.strip() == (
        "error: --bind 'speed_resid=r.speed': no input or source 'speed_resid' (did you mean 'speed_residual'?); "
        "expected one of 'speed_residual', 'current_residual'")


def test_bind_on_a_rule_base_without_sources_reads_the_magnitude_on_a_nonnegative_range(tmp_path, capsys):
    # winding.fis has no 'sources'; its inputs are on [0, 1], so --bind takes |value| / scale
    fis = tmp_path / "winding.fis"
    assert main(["rules", "convert", str(SPECS / "motor_winding.yaml"), "--system", "fdes", "--to", "fis",
                 "-o", str(fis)]) == 0
    raw = _residual_csv(tmp_path / "raw.csv", -0.004, (0.17, -0.17, 0.17))
    capsys.readouterr()
    assert main(["diagnose", "--rules", str(fis), str(raw), "--exit-zero"]) == 4
    err = capsys.readouterr().err
    assert "missing residual columns 'speed_residual', 'current_residual' that the rule base" in err
    assert err.rstrip().endswith("bind the inputs to columns in the spec's 'sources' section or with "
                                 "--bind speed_residual=COLUMN[:SCALE]")
    assert main(["diagnose", "--rules", str(fis), str(raw), "--exit-zero", "--bind", "speed_residual=r.speed:0.2",
                 "--bind", "current_residual=r.ia,r.ib,r.ic:0.17"]) == 0
    via_fis = capsys.readouterr().out
    assert main(["diagnose", "--rules", str(SPECS / "motor_winding.yaml"), str(raw), "--exit-zero"]) == 0
    yaml_rows = capsys.readouterr().out.splitlines()
    # same places; the YAML spec's places section sets the threshold 0.55, the .fis gets the default 0.5
    assert [r.split(",")[:3] for r in via_fis.splitlines()[1:]] == [r.split(",")[:3] for r in yaml_rows[1:]]


def test_fis_rule_base_runs_as_diagnoser_like_its_yaml(tmp_path, capsys):
    fis = tmp_path / "winding.fis"
    assert main(["rules", "convert", str(SPECS / "motor_winding.yaml"), "--system", "fdes", "--to", "fis",
                 "-o", str(fis)]) == 0
    outs = []
    for rules in (fis, SPECS / "motor_winding.yaml"):
        capsys.readouterr()
        assert main(["diagnose", "--rules", str(rules), str(DATA / "motor_residuals.csv"), "--json"]) == 1
        outs.append(json.loads(capsys.readouterr().out))
    assert [f["name"] for f in outs[0]["faults"]] == ["winding"]
    assert {p["name"]: p["final"] for p in outs[0]["places"]} == \
        pytest.approx({p["name"]: p["final"] for p in outs[1]["places"]})


def test_fis_rule_base_in_a_diagnoser_spec(tmp_path, capsys):
    fis = tmp_path / "motor_winding.fis"
    assert main(["rules", "convert", str(SPECS / "motor_winding.yaml"), "--system", "fdes", "--to", "fis",
                 "-o", str(fis)]) == 0
    for f in ("motor_bearing.yaml", "motor_winding.yaml"):  # the FDEDS section still reads the YAML
        shutil.copy(SPECS / f, tmp_path)
    text = (SPECS / "motor_diagnoser.yaml").read_text()
    old = "{file: motor_winding.yaml, system: fdes,"
    assert old in text
    spec = tmp_path / "d.yaml"
    spec.write_text(text.replace(old, "{file: motor_winding.fis, system: fdes,"))
    data = tmp_path / "r.csv"
    data.write_text("time,r.speed,r.ia,r.ib,r.ic\n" + "".join(
        f"{k * 1e-3:.3f},0,{0.17 if k > 30 else 0},{0.17 if k > 30 else 0},{0.17 if k > 30 else 0}\n"
        for k in range(80)))
    capsys.readouterr()
    assert main(["diagnose", "--rules", str(spec), str(data), "--json", "--exit-zero"]) == 0
    assert "winding" in [f["name"] for f in json.loads(capsys.readouterr().out)["faults"]]


@pytest.mark.parametrize("argv, message", [
    (["simulate", "{fis}"], "'{fis}' is a MATLAB Fuzzy Logic Toolbox rule base (.fis), but this command wants a "
                            "plant spec (kind: plant)"),
    (["pca", "show", "{fis}"], "'{fis}' is a MATLAB Fuzzy Logic Toolbox rule base (.fis), but this command wants a "
                               "PCA monitor (kind: monitor, from 'fdd pca fit')"),
    (["eval", "--rules", "{gen}", "x.csv"], "'{gen}' is a libFAUDES automaton (.gen), but this command wants a rule "
                                            "base (kind: fuzzy, .fis or .fll)"),
    (["diagnose", "--rules", "{fll}", "x.csv"], None),
])
def test_foreign_file_where_another_kind_is_wanted(tmp_path, capsys, argv, message):
    fis, fll, gen = tmp_path / "w.fis", tmp_path / "w.fll", tmp_path / "m.gen"
    for target, fmt in ((fis, "fis"), (fll, "fll")):
        assert main(["rules", "convert", str(SPECS / "motor_winding.yaml"), "--system", "fdes", "--to", fmt,
                     "-o", str(target)]) == 0
    gen.write_text('<Generator>\n"m"\n<Alphabet> "a" </Alphabet>\n<States> "s" </States>\n'
                   '<TransRel> </TransRel>\n<InitStates> "s" </InitStates>\n<MarkedStates> </MarkedStates>\n'
                   '</Generator>\n')
    capsys.readouterr()
    args = [a.format(fis=fis, fll=fll, gen=gen) for a in argv]
    code = main(args)
    err = capsys.readouterr().err.strip()
    if message is None:  # a .fll is a rule base: diagnose reads it and only the data file is missing
        assert code == 4 and "x.csv" in err
    else:
        path = fis if "{fis}" in argv[-1] or "{fis}" in argv[1] else gen
        assert code == 3
        assert err == f"{path}:1:1: error[E113]: " + message.format(fis=fis, gen=gen)


def test_fis_content_with_a_yaml_suffix_is_recognised(tmp_path, capsys):
    fis = tmp_path / "w.fis"
    assert main(["rules", "convert", str(SPECS / "motor_winding.yaml"), "--system", "fdes", "--to", "fis",
                 "-o", str(fis)]) == 0
    odd = tmp_path / "w.yaml"
    odd.write_text(fis.read_text())
    capsys.readouterr()
    assert main(["plant", "check", str(odd)]) == 3
    assert "'%s' is a MATLAB Fuzzy Logic Toolbox rule base (.fis)" % odd in capsys.readouterr().err
    assert main(["rules", "check", str(odd)]) == 0


@pytest.mark.parametrize("section, message", [
    ("sources:\n  - {name: speed_residul, column: r.speed}\n",
     "error[E430]: source 'speed_residul' binds no input variable of 'fdes', 'fdeds' "
     "(did you mean 'speed_residual'?)"),
    ("sources:\n  - {name: speed_residual, column: r.speed, systems: [fdez]}\n",
     "error[E430]: source 'speed_residual' names unknown system 'fdez' (did you mean 'fdes'?); "
     "expected one of 'fdes', 'fdeds'"),
    ("sources:\n  - {name: speed_residual, column: r.speed}\n  - {name: speed_residual, column: r.w, "
     "systems: [fdeds]}\n",
     "error[E430]: input 'speed_residual' of system 'fdeds' is bound twice (first in source 1); "
     "give each binding its 'systems'"),
    ("sources:\n  - {name: speed_residual, column: r.speed, columns: [a], nominal: -1}\n",
     "error[E803]: source 'speed_residual': give 'column' or 'columns', not both"),
    ("places:\n  - {name: windings, threshold: 0.5}\n",
     "error[E430]: place 'windings' is written by no system (did you mean 'winding'?); "
     "expected one of 'winding', 'zero_winding'"),
    ("places:\n  - {name: winding, threshold: 1.5}\n",
     "error[E803]: place 'winding': threshold must be in [0, 1], but found '1.5'"),
])
def test_rule_spec_binding_errors(tmp_path, capsys, section, message):
    text = (SPECS / "motor_winding.yaml").read_text()
    cut = text.index("\nsources:\n")
    spec = tmp_path / "w.yaml"
    spec.write_text(text[:cut + 1] + section)
    assert main(["rules", "check", str(spec)]) == 3
    err = capsys.readouterr().err
    assert message in err
