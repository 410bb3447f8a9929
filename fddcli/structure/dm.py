"""Bipartite matching, the Dulmage–Mendelsohn decomposition and the over-determined part under a causality.

A structure is given row-wise: ``rows[e]`` maps each unknown ``x`` of equation
``e`` to its edge code (1 an ordinary edge; in a differential constraint
``ẋ = d/dt x``, 3 on ``ẋ``, the *derivative* edge, matched when ``ẋ`` is
computed by differentiating ``x``, and 2 on ``x``, the *integral* edge, matched
when ``x`` is computed by integrating ``ẋ``). The codes are those of
faultdiagnosistoolbox's incidence matrices, so the two can be compared cell by
cell.

Dulmage–Mendelsohn (Dulmage and Mendelsohn 1958; Krysander, Åslund and Nyberg
2008, section II): with a maximum matching, the over-determined part M⁺ is
what alternating paths reach from the unmatched equations, the
under-determined part M⁻ what they reach from the unmatched unknowns, and the
rest, M⁰, splits into Hall blocks, the strongly connected components of the
matched pairs (found with Tarjan's algorithm).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

Rows = Sequence[Mapping[int, int]]


@dataclass(frozen=True)
class DMParts:
    """The Dulmage–Mendelsohn parts of a structure, as sorted tuples of equation and unknown indices.

    ``blocks`` are the Hall blocks of M⁰ in computation order: a block uses
    unknowns of earlier blocks only.
    """

    under_eqs: tuple[int, ...]
    under_vars: tuple[int, ...]
    blocks: tuple[tuple[tuple[int, ...], tuple[int, ...]], ...]
    over_eqs: tuple[int, ...]
    over_vars: tuple[int, ...]

    @property
    def just_eqs(self) -> tuple[int, ...]:
        return tuple(sorted(e for b in self.blocks for e in b[0]))

    @property
    def just_vars(self) -> tuple[int, ...]:
        return tuple(sorted(x for b in self.blocks for x in b[1]))

    @property
    def redundancy(self) -> int:
        """Structural redundancy φ(M) = |M⁺| − |X(M⁺)| (Krysander et al. 2008, Definition 2)."""
        return len(self.over_eqs) - len(self.over_vars)


def matching(adj: Sequence[Sequence[int]]) -> tuple[list[int], dict[int, int]]:
    """A maximum matching of equations to unknowns (augmenting paths, Kuhn 1955; iterative).

    Parameters
    ----------
    adj : for each equation (row) the unknowns it contains.

    Returns
    -------
    (row_match, col_match): ``row_match[e]`` the unknown matched to equation
    ``e`` or -1; ``col_match[x]`` the equation matched to unknown ``x``.
    """
    n = len(adj)
    row_match = [-1] * n
    col_match: dict[int, int] = {}
    for r in range(n):  # greedy start: most equations match at once
        for c in adj[r]:
            if c not in col_match:
                col_match[c] = r
                row_match[r] = c
                break
    for r0 in range(n):
        if row_match[r0] != -1 or not adj[r0]:
            continue
        # depth-first search for an augmenting path from r0 (explicit stack)
        parent: dict[int, int] = {}  # column -> the row it was reached from
        seen_rows = {r0}
        stack = [(r0, iter(adj[r0]))]
        end = -1
        while stack and end < 0:
            r, it = stack[-1]
            for c in it:
                if c in parent:
                    continue
                parent[c] = r
                m = col_match.get(c)
                if m is None:
                    end = c
                    break
                if m not in seen_rows:
                    seen_rows.add(m)
                    stack.append((m, iter(adj[m])))
                    break
            else:
                stack.pop()
        c = end
        while c >= 0:  # flip the path
            r = parent[c]
            prev = row_match[r]
            row_match[r] = c
            col_match[c] = r
            c = prev
    return row_match, col_match


def _tarjan(nodes: list[int], succ: Mapping[int, list[int]]) -> list[list[int]]:
    """Strongly connected components, each emitted after every component it reaches (iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for v0 in nodes:
        if v0 in index:
            continue
        index[v0] = low[v0] = counter
        counter += 1
        stack.append(v0)
        on.add(v0)
        work = [(v0, iter(succ.get(v0, ())))]
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(succ.get(w, ()))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def alternating(start: Iterable[int], neighbours, match) -> tuple[set[int], set[int]]:
    """What alternating paths reach from the unmatched nodes ``start`` of one side of the graph: (the nodes of
    that side, those of the other); ``neighbours(a)`` are the other side's nodes next to a, ``match(b)`` the
    node b is matched to."""
    same, other = set(start), set()
    todo = list(same)
    while todo:
        for b in neighbours(todo.pop()):
            if b not in other:
                other.add(b)
                m = match(b)
                if m not in same:
                    same.add(m)
                    todo.append(m)
    return same, other


def dm_parts(adj: Sequence[Sequence[int]], cols: Iterable[int] | None = None) -> DMParts:
    """The Dulmage–Mendelsohn decomposition of a structure given row-wise (indices are the caller's).

    ``cols`` lists every unknown of the structure, also those in no
    equation (they are under-determined); by default the unknowns that occur.
    """
    row_match, col_match = matching(adj)
    col_rows: dict[int, list[int]] = {}
    for r, cs in enumerate(adj):
        for c in cs:
            col_rows.setdefault(c, []).append(r)
    all_cols = set(col_rows) if cols is None else set(cols) | set(col_rows)
    # M+: alternating paths from unmatched rows (row -> its columns -> their matched rows; a maximum matching
    # has no augmenting path, so every column reached is matched)
    over_r, over_c = alternating([r for r in range(len(adj)) if row_match[r] == -1], adj.__getitem__,
                                 col_match.__getitem__)
    # M-: alternating paths from unmatched columns (column -> its rows -> their matched columns)
    under_c, under_r = alternating([c for c in all_cols if c not in col_match], lambda c: col_rows.get(c, ()),
                                   row_match.__getitem__)
    just = [r for r in range(len(adj)) if r not in over_r and r not in under_r]
    just_set = set(just)
    succ = {r: [col_match[c] for c in adj[r] if c != row_match[r] and col_match.get(c) in just_set] for r in just}
    blocks = tuple((tuple(sorted(comp)), tuple(sorted(row_match[r] for r in comp)))
                   for comp in _tarjan(just, succ))
    return DMParts(tuple(sorted(under_r)), tuple(sorted(under_c)), blocks, tuple(sorted(over_r)),
                   tuple(sorted(over_c)))


def _sub(rows: Rows, eqs: Iterable[int], drop_codes: frozenset = frozenset(), drop_vars=frozenset()):
    eqs = list(eqs)
    adj = [[x for x, k in rows[e].items() if k not in drop_codes and x not in drop_vars] for e in eqs]
    return eqs, adj


def over_determined(rows: Rows, eqs: Iterable[int], causality: str = "mixed") -> tuple[int, ...]:
    """The equations of the over-determined part M⁺ of ``eqs`` under a causality.

    ``mixed``: M⁺ itself. ``int`` (integral causality) and ``der`` (derivative
    causality): the equations of M⁺ that a residual can use when unknowns may
    only be computed by integrating (respectively differentiating) along the
    differential constraints — the fixed points of Frisk, Bregon, Åslund,
    Krysander, Pulido and Biswas (2012), "Diagnosability analysis considering
    causal interpretations for differential constraints", Algorithms 1 and 2.
    """
    eqs = list(eqs)
    if causality == "mixed":
        idx, adj = _sub(rows, eqs)
        return tuple(sorted(idx[r] for r in dm_parts(adj).over_eqs))
    if causality == "int":
        g = eqs
        while True:
            idx, adj = _sub(rows, g)
            g = [idx[r] for r in dm_parts(adj).over_eqs]          # G := G+
            idx, adj = _sub(rows, g, frozenset({3}))                # G1 := G - derivative edges
            cols = {x for e in g for x in rows[e]}
            parts = dm_parts(adj, cols)
            if not (parts.under_eqs and parts.under_vars):
                return tuple(sorted(g))
            bad = set(parts.under_vars)
            g = [e for e in g if not bad.intersection(rows[e])]     # G := G - C(G, X(G1-))
    if causality == "der":
        known: set[int] = set()
        while True:
            # equations with an integral edge on a not yet computable unknown are left out
            gni = [e for e in eqs if not any(k == 2 and x not in known for x, k in rows[e].items())]
            idx, adj = _sub(rows, gni, drop_vars=known)
            parts = dm_parts(adj)
            new = set(parts.over_vars) | set(parts.just_vars)
            if not new:
                break
            known |= new
        keep = [e for e in eqs if not (set(rows[e]) - known)]
        idx, adj = _sub(rows, keep)
        return tuple(sorted(idx[r] for r in dm_parts(adj).over_eqs))
    raise ValueError(f"unknown causality '{causality}'; expected 'mixed', 'int' or 'der'")
