"""The load cache is an object the caller passes (issue 30): reuse within a job, never between single runs."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np

from fddcli import api
from fddcli.runtime.fleet import Asset, Job, run_asset
from fddcli.runtime.tasks import EvalOptions
from fddcli.runtime.workers import cool, warm

REPO = Path(__file__).resolve().parents[1]
RULES = REPO / "specs" / "motor_winding.yaml"
DATA = REPO / "data" / "motor_residuals.csv"


def _counting(monkeypatch) -> list:
    import fddcli.fl.program as program

    calls = []
    real = program.compile_any

    def counted(*a, **k):
        calls.append(1)
        return real(*a, **k)
    monkeypatch.setattr(program, "compile_any", counted)
    return calls


def test_without_a_cache_every_load_compiles_afresh(monkeypatch):
    calls = _counting(monkeypatch)
    a, b = api.load_rules(RULES), api.load_rules(RULES)
    assert a is not b and len(calls) == 2


def test_a_cache_compiles_each_file_version_once(tmp_path, monkeypatch):
    calls = _counting(monkeypatch)
    spec = tmp_path / "rules.yaml"
    shutil.copy(RULES, spec)
    cache = api.LoadCache()
    first = api.load_rules(spec, cache=cache)
    assert api.load_rules(spec, cache=cache) is first and len(calls) == 1
    # another cache, or another rule set option, is another entry
    assert api.load_rules(spec, cache=api.LoadCache()) is not first
    # an edited file (new size and time) is compiled again
    spec.write_text(spec.read_text() + "\n# edited\n")
    st = spec.stat()
    os.utime(spec, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    assert api.load_rules(spec, cache=cache) is not first and len(calls) == 3
    x = np.array([[0.05, 0.02, 1.0, 0.0]])
    assert np.array_equal(api.load_rules(spec, cache=cache).evaluate(x), first.evaluate(x))


def test_a_fleet_job_compiles_once_for_all_its_assets_and_forgets_it_after(tmp_path, monkeypatch):
    calls = _counting(monkeypatch)
    job = Job(EvalOptions(rules=str(RULES)), str(tmp_path), run="one")
    try:
        results = [run_asset(job, Asset(f"a{k}", str(DATA))) for k in range(3)]
        assert [r.status for r in results] == ["ok"] * 3 and len(calls) == 1
        assert warm(job) is warm(job)
        other = Job(EvalOptions(rules=str(RULES)), str(tmp_path), run="two")
        run_asset(other, Asset("b", str(DATA)))
        assert len(calls) == 2  # a new job loads afresh
    finally:
        cool()
    api.load_rules(RULES)
    assert len(calls) == 3  # a single run after the fleet does not reuse the fleet's specs
    assert (tmp_path / "a0.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
