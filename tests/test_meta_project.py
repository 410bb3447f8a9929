"""Meta tests of the project: README and CI agree, layering, imports, exit codes."""
from __future__ import annotations

import ast
import functools
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

import fddcli
from fddcli.errors import EXIT_CODE_MEANINGS, ExitCode

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "fddcli"
README = REPO / "README.md"

#: STYLE.md's layers, lowest first; a module may import its own package and lower levels only
LAYERS: dict[str, float] = {
    "fddcli": 0, "errors": 0,
    "data": 0,  # the data layer (formats, chunked columnar read/write)
    "source": 0,  # SourceMap: value paths -> spans, shared by spec/ and the .fis/.fll readers in rules/
    "priority": 0,  # the fault degree/priority result shared by diagnose and estimate (stdlib only)
    "files": 0,  # what an input path is (directory, device, FIFO, size) and which format it holds (stdlib)
    "resources": 0,  # where the shipped specs, data and man pages are (checkout or wheel; stdlib)
    "result": 0,  # the frozen result model (to_dict, JSON Schema) every layer defines its results with (stdlib)
    "spec": 1, "rules": 1,
    "expr": 1,  # the safe expression language every spec expression goes through (stdlib and errors only)
    "compile": 3,
    "tune": 3.5,  # tuning rule bases from data (fdd rules tune): over compile, whose engine scores candidates
    # fuzzylite-semantics engine: it compiles Function terms through the expression language and sits
    # over compile, whose compile_any dispatches to compile (MATLAB) or to it
    "fl": 3.5,
    "des": 4, "plants": 4,
    "simulate": 5,
    "detect": 6, "estimate": 6,
    "structure": 6.5,  # structural analysis from the spec: over estimate, whose symbolic derivatives prune edges
    "diagnose": 7,
    "report": 8,
    # the library API: one function per command with typed results; reproduce() sits over report
    "api": 8.5,
    # where the API's commands run: fleets of assets (local workers, dask) and chained series; it calls the API
    "runtime": 8.75,
    "cli": 9,
    "__main__": 10,
}
#: exec of code fdd generates itself (never of spec text), with the reason
EXEC_ALLOWED: dict[str, str] = {
    "fddcli/expr/codegen.py": "compiles a function from an ast.Module built from a checked expression tree",
}
HEAVY = ("numpy", "scipy", "numba", "skfuzzy", "matplotlib")


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _component(path: Path) -> str:
    """The top-level part of fddcli a file belongs to (``spec``, ``errors``, ``fddcli`` for __init__)."""
    rel = path.relative_to(PACKAGE)
    if len(rel.parts) > 1:
        return rel.parts[0]
    return "fddcli" if rel.stem == "__init__" else rel.stem


@functools.cache
def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), str(path))


def _imports(path: Path, module_level_only: bool = False):
    """(line, absolute module name) for every import in ``path``; relative imports resolved."""
    tree = _tree(path)
    package = list(path.relative_to(REPO).parts[:-1])

    def visit(node, top: bool):
        for child in ast.iter_child_nodes(node):
            nested = isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import) and (top or not module_level_only):
                for alias in child.names:
                    yield child.lineno, alias.name
            elif isinstance(child, ast.ImportFrom) and (top or not module_level_only):
                if child.level:
                    base = package[: len(package) - child.level + 1]
                    name = ".".join(base + ([child.module] if child.module else []))
                    if child.module is None:  # "from . import x": x may be a submodule
                        for alias in child.names:
                            sub = REPO.joinpath(*name.split("."), alias.name)
                            is_module = sub.is_dir() or sub.with_suffix(".py").is_file()
                            yield child.lineno, f"{name}.{alias.name}" if is_module else name
                        continue
                else:
                    name = child.module
                yield child.lineno, name
            yield from visit(child, top and not nested)

    return list(visit(tree, True))


def _first_sh_block() -> list[str]:
    text = (REPO / "README.md").read_text()
    m = re.search(r"^```sh\n(.*?)^```", text, re.S | re.M)
    assert m, "README.md has no ```sh block"
    return [ln for ln in m.group(1).splitlines() if ln.strip()]


def test_readme_test_command_is_what_ci_runs():
    setup, tests = _first_sh_block()[:2]
    assert "pip install" in setup and " fdd " in f" {setup.split('&&')[-1]}", setup
    assert "pip install" in tests and "pytest" in tests, tests
    ci_lines = [ln.strip() for ln in (REPO / ".ci" / "run").read_text().splitlines()
                if ln.strip() and not ln.lstrip().startswith("#")]
    ci = [piece.strip() for ln in ci_lines for piece in ln.split("&&")]
    readme = [piece.strip() for piece in tests.split("&&")]
    assert ci[-len(readme):] == readme, (
        f"the README's second command must be what .ci/run runs last:\n{tests}\nvs .ci/run:\n"
        + "\n".join(ci_lines))


def test_readme_first_command_runs_a_shipped_default(cli, monkeypatch):
    setup = _first_sh_block()[0]
    command = shlex.split(setup.split("&&")[-1])
    assert command[0] == "fdd", setup
    missing = [a for a in command[1:] if "/" in a and not (REPO / a).is_file()]
    assert not missing, f"the README's first command names files that are not shipped: {missing}"
    monkeypatch.chdir(REPO)
    result = cli(*command[1:])
    assert result.code == 0, result.err
    assert result.out.strip(), "the README's first command printed nothing"


def test_lower_layers_never_import_higher_ones():
    unknown, bad = set(), []
    for path in _modules():
        own = _component(path)
        if own not in LAYERS:
            unknown.add(own)
            continue
        for line, name in _imports(path):
            parts = name.split(".")
            if parts[0] != "fddcli":
                continue
            target = parts[1] if len(parts) > 1 else "fddcli"
            if target not in LAYERS:
                unknown.add(target)
            elif target != own and LAYERS[target] > LAYERS[own]:
                bad.append(f"{path.relative_to(REPO)}:{line}: '{own}' imports higher layer '{name}'")
    assert not unknown, f"place {sorted(unknown)} in LAYERS of tests/test_meta_project.py (the layer table)"
    assert not bad, "\n".join(bad)


def test_architecture_page_names_every_layer():
    """docs/architecture.md's layer table is LAYERS, row for row, and every component has its paragraph."""
    page = (REPO / "docs" / "architecture.md").read_text()
    table = {}
    for layer, names in re.findall(r"^\| ([0-9.]+) \| (.+) \|$", page, re.M):
        for name in re.findall(r"`([a-z_]+)`", names):
            table[name] = float(layer)
    expected = {k: float(v) for k, v in LAYERS.items() if k != "fddcli"}
    assert table == expected, "docs/architecture.md's layer table differs from LAYERS in tests/test_meta_project.py"
    paragraphs = set(re.findall(r"^\*\*(.+?)\*\*", page, re.M))
    named = {n for p in paragraphs for n in re.findall(r"`([a-z_]+)`", p)}
    missing = sorted(set(expected) - named - {"__main__"})
    assert not missing, f"docs/architecture.md has no paragraph for {missing}"


def test_nothing_outside_cli_imports_cli():
    bad = [f"{p.relative_to(REPO)}:{line}: imports '{name}'" for p in _modules()
           if _component(p) not in ("cli", "__main__")
           for line, name in _imports(p) if name == "fddcli.cli" or name.startswith("fddcli.cli.")]
    assert not bad, "\n".join(bad)


#: what the command line may import besides itself (issue 30): the front door, the error types, the data
#: layer (tables, atomic output, sidecars), the report renderers; the package root (its version) and
#: ``resources`` (where the man pages are, for the man-page generator)
CLI_MAY_IMPORT = ("fddcli.api", "fddcli.errors", "fddcli.data", "fddcli.report", "fddcli.cli", "fddcli.resources",
                  "fddcli.runtime")  # runtime: fleets and chained series over the API (their option objects)
#: cli modules that still hold domain logic, with the domain modules they import, while it moves behind the API
CLI_DOMAIN_PENDING: dict[str, set[str]] = {}


def test_cli_imports_only_the_front_door():
    found = {}
    for path in sorted((PACKAGE / "cli").glob("*.py")):
        for line, name in _imports(path):
            if not name.startswith("fddcli") or name == "fddcli" or name.startswith(CLI_MAY_IMPORT):
                continue
            if name in CLI_DOMAIN_PENDING.get(path.name, ()):
                continue
            found.setdefault(f"{path.relative_to(REPO)}:{line}", name)
    assert not found, f"cli/ imports domain modules instead of fddcli.api: {found}"


def test_cli_and_spec_import_no_heavy_module_at_module_level():
    bad = []
    for path in _modules():
        if _component(path) not in ("cli", "spec"):
            continue
        for line, name in _imports(path, module_level_only=True):
            if name.split(".")[0] in HEAVY:
                bad.append(f"{path.relative_to(REPO)}:{line}: module-level import of '{name}' "
                           "(import it inside the function that needs it)")
    assert not bad, "\n".join(bad)


def test_importing_the_cli_loads_no_heavy_module():
    code = ("import sys, fddcli.cli.app; "
            f"print(' '.join(sorted(m for m in {HEAVY!r} if m in sys.modules)))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "", f"'import fddcli.cli.app' loads {run.stdout.strip()}: fdd --help gets slow"


def test_no_eval_exec_assert_or_bare_except_in_the_package():
    bad = []
    for path in _modules():
        for node in ast.walk(_tree(path)):
            where = f"{path.relative_to(REPO)}:{getattr(node, 'lineno', 0)}"
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("eval", "exec"):
                if node.func.id == "exec" and str(path.relative_to(REPO)) in EXEC_ALLOWED:
                    continue
                bad.append(f"{where}: {node.func.id}()")
            elif isinstance(node, ast.Assert):
                bad.append(f"{where}: assert (vanishes under python -O; raise an FddError)")
            elif isinstance(node, ast.ExceptHandler) and node.type is None:
                bad.append(f"{where}: bare except")
    assert not bad, "\n".join(bad)


def test_the_readme_exit_code_table_is_the_exit_code_enum():
    # the table lives in the repository (a clone has nothing beside it), and equals ExitCode exactly
    table = {int(c): meaning.strip() for c, meaning in
             re.findall(r"^\| (\d+) \|(.*)\|\s*$", README.read_text(), re.M)}
    assert table == {int(c): m for c, m in EXIT_CODE_MEANINGS.items()}
    assert set(EXIT_CODE_MEANINGS) == set(ExitCode)


def test_no_test_reads_outside_the_repository():
    # CI has the shared folder beside the clone; a user's clone does not
    offenders = [p.name for p in (REPO / "tests").glob("*.py")
                 if re.search(r"parents?\[?\d*\]?\s*/\s*['\"]shared['\"]|\.\./shared|"
                              r"\.parent\s*/\s*['\"]shared['\"]", p.read_text())]
    assert offenders == []


def test_an_unexpected_exception_exits_70(cli, monkeypatch):
    from fddcli.cli import schema_cmd

    def boom(words):
        raise RuntimeError("boom")

    monkeypatch.setattr(schema_cmd, "render", boom)
    result = cli("schema")
    assert result.code == 70
    assert result.out == ""
    assert result.err == "internal error: RuntimeError: boom (run with --debug for the traceback)\n"
    result = cli("--debug", "schema")
    assert result.code == 70
    assert "Traceback (most recent call last)" in result.err and "RuntimeError: boom" in result.err


def test_a_bad_option_exits_2(cli):
    result = cli("--no-such-option")
    assert result.code == 2
    assert result.out == ""
    assert "No such option: --no-such-option" in result.err


@pytest.mark.parametrize("argv", [["schema", "--no-such-option"], ["--color", "sometimes", "schema"]])
def test_bad_command_lines_exit_2(cli, argv):
    result = cli(*argv)
    assert result.code == 2, result.err
    assert result.out == ""


def test_python_m_fddcli_version():
    run = subprocess.run([sys.executable, "-m", "fddcli", "--version"], capture_output=True, text=True,
                         cwd=REPO, timeout=120)
    assert (run.returncode, run.stderr) == (0, "")
    lines = run.stdout.splitlines()
    assert lines[0] == f"fdd {fddcli.__version__}"
    assert [ln.split()[0] for ln in lines[1:]] == ["numpy", "scipy", "numba", "scikit-fuzzy", "pydantic",
                                                   "PyYAML", "typer", "rich"]
