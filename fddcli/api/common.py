"""What every area of the front door shares: inputs as paths or loaded objects, tables, the load cache and output opening."""
from __future__ import annotations

import os

from ..data import Table


def is_loaded(obj) -> bool:
    """True for an already-loaded object, False for a path or a shipped spec's name."""
    return not isinstance(obj, (str, os.PathLike))


def input_name(obj, default: str) -> str:
    """How a document names an input: the path as given, else ``default`` for a loaded object."""
    return os.fspath(obj) if isinstance(obj, (str, os.PathLike)) else default


def as_table(data):
    """A :class:`fddcli.data.Table` from a path, '-', a Table, or (columns, array)."""
    from ..data import read_table

    if isinstance(data, Table):
        return data
    if isinstance(data, tuple) and len(data) == 2:
        import numpy as np

        cols, arr = data
        return Table(tuple(cols), np.asarray(arr, dtype=np.float64), "<array>")
    return read_table(str(data))


def read_table(path: str):
    """Read a CSV with a header row ('-' for stdin) into a :class:`fddcli.data.Table`."""
    return as_table(path)


#: loaded specs by (what, real path, mtime, size, option) while a fleet runs (None: no reuse)
_LOADED: dict[tuple, object] | None = None


def keep_loaded(on: bool) -> None:
    """Reuse loaded rule bases, diagnosers and monitors (``on``), or forget them and stop reusing.

    A fleet turns this on for the assets of one job, so each worker loads and
    compiles a spec once; single commands never reuse (a spec a diagnoser
    includes may change between two runs without its own file changing).
    """
    global _LOADED
    _LOADED = {} if on else None


def memo(what: str, path: str, option, build):
    """``build()``, or while :func:`keep_loaded` is on, the object built before from the same file version."""
    if _LOADED is None:
        return build()
    try:
        st = os.stat(path)
    except OSError:
        return build()  # the loader reports the missing file in its own words
    key = (what, os.path.realpath(path), st.st_mtime_ns, st.st_size, option)
    if key not in _LOADED:
        _LOADED[key] = build()
    return _LOADED[key]


def open_first_block(stack, output, fmt):
    """``write(columns, block)``: the output table is opened with the first block, so a table
    failing in its first chunk writes nothing."""
    from ..data import open_table

    out = []

    def write(columns, block):
        if not out:
            out.append(stack.enter_context(open_table(output, list(columns), fmt)))
        out[0].write(block)
    return write
