"""The compiled MSO search (fddcli.structure.mso_kernel) against the Python search: the same sets, the same bound."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from fddcli.structure.mso import SearchLimit, mso_sets


@st.composite
def sparse_rows(draw):
    """Random sparse structures, up to 16 equations in up to 12 unknowns (some with high redundancy)."""
    nx = draw(st.integers(1, 12))
    ne = draw(st.integers(1, 16))
    return [sorted(draw(st.sets(st.integers(0, nx - 1), min_size=1, max_size=4))) for _ in range(ne)]


@settings(max_examples=150, deadline=None)
@given(sparse_rows())
def test_compiled_search_finds_the_python_sets(rows):
    assert outcome(rows, True) == outcome(rows, False)


def outcome(rows, compiled, max_sets=2000):
    """The sets found, or where the search stopped (one equation in one unknown 16 times: C(16, 2) sets, but
    2^16 sub-models)."""
    try:
        return mso_sets(rows, max_sets=max_sets, compiled=compiled)
    except SearchLimit as e:
        return ("limit", e.found, e.limit)


def ring(n, redundancy, seed):
    """The shape of bench/bench_structure.py's large model, small: a ring of pipes plus one random unknown each."""
    rng = np.random.default_rng(seed)
    k = n - redundancy
    return [sorted({i % k, (i + 1) % k, int(rng.integers(k))}) for i in range(n)]


@pytest.mark.parametrize("n, redundancy", [(40, 3), (24, 4), (70, 2)])
def test_compiled_search_on_rings_wider_than_one_word(n, redundancy):
    rows = ring(n, redundancy, 1)
    if n > 64:  # more than 64 unknowns and equations: bit sets of two words
        rows = [[c + 30 for c in r] for r in rows]
    got = mso_sets(rows, compiled=True)
    assert got == mso_sets(rows, compiled=False)
    assert len(got) > redundancy  # a real enumeration, not a trivial one
    # every set has redundancy 1 (one more equation than unknowns)
    assert all(len(s) - len({c for e in s for c in rows[e]}) == 1 for s in got)


@pytest.mark.parametrize("rows, max_sets", [
    (ring(40, 3, 1), 25),                                                     # more sets than the bound
    ([[i, i + 1] for i in range(11)] + [[i] for i in range(0, 12, 1)], 60),  # a chain measured everywhere
])
def test_compiled_search_stops_at_the_same_bound(rows, max_sets):
    errors = []
    for compiled in (True, False):
        with pytest.raises(SearchLimit) as e:
            mso_sets(rows, max_sets=max_sets, compiled=compiled)
        errors.append((e.value.found, e.value.limit, str(e.value)))
    assert errors[0] == errors[1]
    assert errors[0][1] == max_sets
