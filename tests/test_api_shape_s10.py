"""The API shape of issue 30 for the last three commands that lacked it.

``extract_kmeans``/``extract_ga`` take the plant and the output like every other command (options as
an object or keywords), a streamed ``evolve`` returns a typed :class:`~fddcli.des.run.EvolveRun`, and
every option object holding ``chunk_rows`` refuses a value below 1 where it is made, naming the
parameter (the command line's ``--chunk-rows`` is refused by the parser first, as before).
"""
import json

import numpy as np
import pytest

import fddcli.api as fdd
from fddcli.api.des import EvolveOptions, ObservabilityOptions
from fddcli.api.diagnosers import (DiagnoseOptions, ExtractOptions, GAOptions, extract_ga, extract_kmeans,
                                   extraction_training)
from fddcli.api.monitoring import MonitorOptions
from fddcli.api.rules import EvaluateOptions
from fddcli.compile.stream import StreamOptions
from fddcli.des.run import EvolveRun
from fddcli.errors import UsageError, command_line_text
from fddcli.runtime.tasks import ResidualsOptions

ACT = "specs/examples/actuator_fdes.yaml"
MOTOR = "specs/dc_motor.yaml"  # not a thesis plant


@pytest.mark.parametrize("make", [
    lambda: StreamOptions(chunk_rows=0), lambda: EvaluateOptions(chunk_rows=0), lambda: EvolveOptions(chunk_rows=-3),
    lambda: ObservabilityOptions(chunk_rows=0), lambda: DiagnoseOptions(chunk_rows=0),
    lambda: MonitorOptions(chunk_rows=0), lambda: ResidualsOptions("specs/dc_motor.yaml", chunk_rows=0)])
def test_every_option_object_with_chunk_rows_refuses_less_than_one_naming_the_parameter(make):
    with pytest.raises(UsageError) as info:
        make()
    found = str(info.value).rsplit("'", 2)[1]
    assert str(info.value) == f"chunk_rows must be at least 1, but found '{found}'" and int(found) < 1
    assert command_line_text(info.value.args[0]) == f"--chunk-rows must be at least 1, but found '{found}'"


def test_the_api_refuses_chunk_rows_0_before_reading_and_the_command_line_keeps_its_parser_message(cli, tmp_path):
    events = tmp_path / "ev.csv"
    events.write_text("event\nalpha\n")
    with pytest.raises(UsageError, match="^chunk_rows must be at least 1, but found '0'$"):
        fdd.evolve(ACT, str(events), str(tmp_path / "o.csv"), chunk_rows=0)
    assert not (tmp_path / "o.csv").exists()
    r = cli("des", "run", ACT, events, "--chunk-rows", "0")
    assert r.code == 2 and "Invalid value for '--chunk-rows'" in r.err and r.out == ""


def test_a_streamed_evolve_returns_the_model_and_the_first_all_zero_step(tmp_path):
    rng = np.random.default_rng(7)
    mu = rng.dirichlet(np.ones(3), size=9)
    mu[5] = 0.0  # no event at step 6: max-min composition with F(0) = 0 empties every place (eq 4-1)
    events = tmp_path / "ev.csv"
    events.write_text("alpha,beta,sigma\n" + "".join(",".join(map(str, r)) + "\n" for r in mu))
    whole = fdd.evolve(ACT, str(events))
    done = fdd.evolve(ACT, str(events), str(tmp_path / "st.csv"), chunk_rows=2)
    assert isinstance(done, EvolveRun) and done.model.name == whole.model.name
    assert done.dead == 6 == int(whole.dead[0]) + 1
    assert np.all(whole.data[6:, 1:] == 0) and np.all(whole.data[5, 1:].max() > 0)
    with pytest.raises(AttributeError):
        done.dead = 1  # frozen


def test_extraction_takes_the_plant_output_and_options_like_every_command(cli, tmp_path):
    small = dict(centres="4", restarts=1, sequence=5, scenarios=("i_bias=1",))
    calls = []
    out = extract_ga(MOTOR, str(tmp_path / "g.yaml"), population=6, generations=3, fitness_stride=5,
                     progress=lambda *a: calls.append(a), **small)
    r = cli("--quiet", "extract", "ga", MOTOR, "-k", "4", "-r", "1", "-n", "5", "-s", "i_bias=1", "--population", "6",
            "--generations", "3", "-o", tmp_path / "c.yaml", "--json")
    assert r.code == 0, r.err
    doc, mine = json.loads(r.out), out.to_dict()
    for key in ("rules_file", "diagnoser_file"):
        doc.pop(key), mine.pop(key)
    assert mine == doc and mine["method"] == "ga" and len(mine["history"]) == 3
    # the training runs (healthy first, by name), then one call per generation with its best fitness
    training = [c for c in calls if isinstance(c[2], str)]
    assert [c[:2] for c in training] == [(0, 2), (1, 2)] and training[0][2] == "healthy"
    assert [c[:2] for c in calls[2:]] == [(g, 3) for g in range(3)] and calls[-1][2] == out.fitness
    assert (tmp_path / "g.yaml").read_text() == (tmp_path / "c.yaml").read_text()
    with pytest.raises(TypeError, match="not both"):
        extract_ga(MOTOR, str(tmp_path / "x.yaml"), ga=GAOptions(), population=4)
    with pytest.raises(TypeError, match="not both"):
        extract_kmeans(MOTOR, str(tmp_path / "x.yaml"), options=ExtractOptions(), centres="4")
    assert extraction_training(MOTOR, ExtractOptions(**small)).types[0].name == "healthy"
