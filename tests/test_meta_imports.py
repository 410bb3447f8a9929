"""No import circles in fddcli: neither between modules nor between packages.

Every import counts, the ones inside functions too: a circle through a
function-level import still means two modules that cannot be understood (or
moved) one without the other.
"""
from __future__ import annotations

import pytest

from test_meta_project import PACKAGE, REPO, _imports, _modules

#: circles being removed on another branch (the des formats rewrite moves what model.py and formats.py share)
KNOWN: set[frozenset[str]] = {frozenset({"fddcli.des.formats", "fddcli.des.model"})}


def _name(path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _graph(level) -> dict[str, set[str]]:
    """``level(module name) -> node``; an edge for every import between two different nodes."""
    mods = {_name(p): p for p in _modules()}
    graph: dict[str, set[str]] = {level(m): set() for m in mods}
    for name, path in mods.items():
        for _, target in _imports(path):
            parts = target.split(".")
            while parts and ".".join(parts) not in mods:
                parts.pop()  # 'fddcli.errors.ExitCode' -> 'fddcli.errors'
            if parts and level(".".join(parts)) != level(name):
                graph[level(name)].add(level(".".join(parts)))
    return graph


def _circles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """Strongly connected components with more than one node (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = set()
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.add(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(frozenset(comp))
    return out


def _package(module: str) -> str:
    """The package a module belongs to: 'fddcli.spec.loader' -> 'fddcli.spec'; top-level modules stay."""
    parts = module.split(".")
    path = PACKAGE.joinpath(*parts[1:])
    return module if path.is_dir() or len(parts) <= 2 else ".".join(parts[:-1])


def test_no_module_imports_one_that_imports_it_back():
    found = set(_circles(_graph(lambda m: m)))
    assert found - KNOWN == set(), "import circles: " + "; ".join(" <-> ".join(sorted(c)) for c in found - KNOWN)


def test_no_package_imports_one_that_imports_it_back():
    # spec/ and rules/ once imported each other through SourceMap (now fddcli/source.py)
    found = _circles(_graph(_package))
    assert found == [], "package circles: " + "; ".join(" <-> ".join(sorted(c)) for c in found)


def test_the_circle_finder_finds_circles():
    assert _circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]
    assert _circles({"a": {"b"}, "b": set()}) == []


@pytest.mark.xfail(reason="des/model.py <-> des/formats.py: removed by the des formats rewrite (faudes branch)",
                   strict=False)
def test_the_des_formats_circle_is_gone():
    assert not set(_circles(_graph(lambda m: m))) & KNOWN
