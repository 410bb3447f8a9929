"""No function in fddcli/ is longer than 100 lines or takes 10 or more parameters (issue 30).

A function's length is its span from the ``def`` line to its last line (docstring, comments and the
functions nested in it included), as ``ast`` reports it; its parameters are every name in its
signature but ``self``/``cls``, ``*args`` and ``**kwargs`` counting one each. Values that travel
together belong in a frozen option or parameter object, and a long function splits into named
steps.

Typer command functions are exempt from the parameter count, not from the length: typer builds a
command's options from its signature, one parameter per command-line option (its default is the
``typer.Option`` that carries the flag, its help text and its range), so the signature *is* the
command's option declaration; the command then builds the API's frozen option object from it. A
typer command is a function in ``fddcli/cli/`` decorated with ``X.command(...)`` or registered as
``X.command(...)(function)`` in its module.

``PENDING`` lists the offenders not fixed yet, each with why; the test fails on an offender missing
from it and on an entry that no longer offends, so the table only shrinks.
"""
from __future__ import annotations

import ast

from test_meta_project import PACKAGE, REPO, _tree

MAX_LINES = 100
MAX_PARAMS = 9

NUMBA = "numba kernel: its arguments are the arrays and scalars it loops over (no objects in nopython mode)"
#: "path::qualified.name" -> why it still offends
PENDING: dict[str, str] = {
    # the API's keyword options, which move into the commands' option objects (#30 option objects)
    # engines of other streams
    "fddcli/compile/kernels.py::infer_one": "MATLAB-semantics kernel, 160 lines: split into inline='always' steps "
                                           "(literals, firing, Sugeno sum, aggregation, each unpacking its slice of "
                                           "rb) it ran 1.23x slower, as plain njit calls 1.6x (bearing, 50,000 rows)",
    # compiled loops whose split needs a benchmark on an idle machine (a helper per row or per state
    # passes every array it reads, a reference count each, per call)
    "fddcli/des/coverifier.py::search": "numba Tarjan search, one loop over levels, table and arena held in locals "
                                        "(a step per call would pass them all back and forth), 161 lines: split "
                                        "into growth/push/lift/close/result helpers (99 lines) it ran 1.10-1.25x "
                                        "slower on a 28,713-state search",
    "fddcli/fl/kernel.py::process_rows": "numba row loop binding every array once before the loop (its docstring: "
                                         "helpers taking arrays cost most of the time per row), 207 lines",
}


def _commands(tree: ast.Module) -> set[str]:
    """Names of the functions a module registers as typer commands."""
    names = set()
    for node in ast.walk(tree):
        # X.command("name")(function)
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Call)
                and isinstance(node.func.func, ast.Attribute) and node.func.func.attr == "command"
                and node.args and isinstance(node.args[0], ast.Name)):
            names.add(node.args[0].id)
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for d in node.decorator_list:
                if isinstance(d, ast.Call) and isinstance(d.func, ast.Attribute) and d.func.attr == "command":
                    names.add(node.name)
    return names


def _functions(tree: ast.Module):
    """(qualified name, node) for every function and method, nested ones included."""
    def walk(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield prefix + child.name, child
                yield from walk(child, prefix + child.name + ".")
            elif isinstance(child, ast.ClassDef):
                yield from walk(child, prefix + child.name + ".")
            else:
                yield from walk(child, prefix)
    yield from walk(tree, "")


def _params(node: ast.FunctionDef) -> int:
    a = node.args
    named = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs if p.arg not in ("self", "cls")]
    return len(named) + (a.vararg is not None) + (a.kwarg is not None)


def _offenders() -> dict[str, str]:
    """"path::name" -> what is over the limit, for every function of fddcli/."""
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        rel = str(path.relative_to(REPO))
        tree = _tree(path)
        commands = _commands(tree) if rel.startswith("fddcli/cli/") else set()
        for name, node in _functions(tree):
            over = []
            lines = node.end_lineno - node.lineno + 1
            if lines > MAX_LINES:
                over.append(f"{lines} lines")
            if _params(node) > MAX_PARAMS and node.name not in commands:
                over.append(f"{_params(node)} parameters")
            if over:
                found[f"{rel}::{name}"] = ", ".join(over)
    return found


def test_no_function_is_too_long_or_takes_too_many_parameters():
    new = {k: v for k, v in _offenders().items() if k not in PENDING}
    assert not new, ("functions over 100 lines or with 10 or more parameters (split them into named steps, "
                     f"group the parameters that travel together in a frozen option object): {new}")


def test_the_pending_table_only_shrinks():
    offenders = _offenders()
    fixed = sorted(k for k in PENDING if k not in offenders)
    assert not fixed, f"no longer over the limits: remove from PENDING: {fixed}"


def test_the_measure_counts_what_it_says():
    tree = ast.parse("def f(a, b, /, c, *d, e, **g):\n    pass\n\n\nclass K:\n    def m(self, x):\n"
                     "        def inner():\n            return 1\n        return inner\n")
    found = {name: (node.end_lineno - node.lineno + 1, _params(node)) for name, node in _functions(tree)}
    assert found == {"f": (2, 6), "K.m": (4, 1), "K.m.inner": (2, 0)}
    reg = ast.parse("def run(a):\n    pass\n\n\ndef register(app):\n    app.command('run')(run)\n"
                    "    @app.command('x')\n    def x(b):\n        pass\n")
    assert _commands(reg) == {"run", "x"}
