"""fdd as an installed wheel: built from a copy of the repository, installed into a new venv, run from an empty folder.

No network: the wheel is built without build isolation (the running
environment's setuptools and wheel) and installed with ``--no-deps
--no-index``; the new venv sees this environment's packages (numpy, typer,
...) through a .pth file, but not this checkout (PYTHONPATH is cleared).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHIPPED = ("pyproject.toml", "setup.py", "README.md", "fddcli", "specs", "data", "man")

pytestmark = pytest.mark.skipif(shutil.which("true") is None, reason="needs a POSIX shell environment")


def _run(args, cwd, env, timeout=600):
    return subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(bin folder of a venv with fdd's wheel installed, an empty working folder, the environment)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in SHIPPED:
        path = REPO / name
        if path.is_dir():
            shutil.copytree(path, src / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(path, src / name)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["NO_COLOR"] = "1"
    built = _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-build-isolation", "--no-deps", "--no-index",
                  "-w", tmp / "dist", src], tmp, env)
    assert built.returncode == 0, built.stderr
    wheel = next((tmp / "dist").glob("fdd-*.whl"))
    target = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(target)
    py = target / "bin" / "python"
    site = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], tmp, env).stdout.strip())
    # this environment's packages (the dependencies) after the venv's own
    here = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (site / "zz_dependencies.pth").write_text("".join(f"{p}\n" for p in sorted(here)))
    inst = _run([sys.executable, "-m", "pip", "--python", py, "install", "-q", "--no-deps", "--no-index", wheel],
                tmp, env)
    assert inst.returncode == 0, inst.stderr
    empty = tmp / "empty"
    empty.mkdir()
    return target / "bin", empty, env


def test_the_wheel_holds_the_package_the_specs_the_data_and_the_man_pages(installed):
    bindir, empty, env = installed
    where = _run([bindir / "python", "-c", "import fddcli, fddcli.resources as r; print(fddcli.__file__); "
                                           "print(r.specs_dir()); print(r.man_dir())"], empty, env)
    assert where.returncode == 0, where.stderr
    package, specs, man = where.stdout.split()
    assert not package.startswith(str(REPO)) and "site-packages" in package
    assert Path(specs).name == "_specs" and (Path(specs) / "examples" / "actuator_fdes.yaml").is_file()
    assert (Path(specs).parent / "_data" / "motor_residuals.csv").is_file()
    assert (Path(man) / "man1" / "fdd-simulate.1").read_bytes() == (REPO / "man" / "man1" / "fdd-simulate.1").read_bytes()
    assert (Path(man) / "man5" / "fdd-spec.5").is_file() and (Path(man) / "man7" / "fdd-rules.7").is_file()


def test_fdd_runs_shipped_specs_by_name_from_an_empty_folder(installed):
    bindir, empty, env = installed
    fdd = bindir / "fdd"
    sim = _run([fdd, "-q", "simulate", "quadruple_tank", "--scenario", "leak_tank1", "--duration", "20"], empty, env)
    assert sim.returncode == 0, sim.stderr
    lines = sim.stdout.splitlines()
    assert lines[0].startswith("time,v1,v2,y1,y2,") and len(lines) == 22
    (empty / "data.csv").write_text("speed_residual,current_residual,zero_winding,winding\n0.03,1,1,0\n")
    ev = _run([fdd, "-q", "eval", "--rules", "motor_winding", "--kind", "fdes", "data.csv"], empty, env)
    assert ev.returncode == 0, ev.stderr
    header, row = ev.stdout.splitlines()
    assert header == "speed_residual,current_residual,zero_winding,winding,winding_next,zero_winding_next"
    assert [round(float(v), 6) for v in row.split(",")] == [0.03, 1, 1, 0, 0.774068, 0.225932]
    (empty / "data.csv").write_text((REPO / "data" / "motor_residuals.csv").read_text())
    diag = _run([fdd, "-q", "diagnose", "--rules", "motor_winding", "--json", "data.csv"], empty, env)
    assert diag.returncode == 1, diag.stderr  # a fault found, by the shipped spec named by its name
    assert '"name": "winding"' in diag.stdout
    rep = _run([fdd, "-q", "reproduce", "--quick", "--only", "examples-4", "-o", "out"], empty, env)
    assert rep.returncode == 0, rep.stderr
    assert "reproduced" in (empty / "out" / "index.html").read_text()
    (empty / "data.csv").unlink()
    shutil.rmtree(empty / "out")
