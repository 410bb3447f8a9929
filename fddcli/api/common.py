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


class LoadCache:
    """Rule bases, diagnosers and monitors loaded and compiled once, for a caller that runs many tasks.

    A fleet or a chained series holds one per job and passes it to every task
    (``cache=``), so each worker loads and compiles a spec once. Without one,
    every call loads afresh, as single commands do: a spec that a diagnoser
    includes may change between two runs without its own file changing. An
    entry is keyed by the file's real path, modification time and size, and by
    the option that shaped it (the rule set, the bindings).
    """

    def __init__(self) -> None:
        self._built: dict[tuple, object] = {}

    def get(self, what: str, path: str, option, build):
        """The object ``build()`` made before from the same version of ``path``, else ``build()`` kept."""
        try:
            st = os.stat(path)
        except OSError:
            return build()  # the loader reports the missing file in its own words
        key = (what, os.path.realpath(path), st.st_mtime_ns, st.st_size, option)
        if key not in self._built:
            self._built[key] = build()
        return self._built[key]


def cached(cache: LoadCache | None, what: str, path: str, option, build):
    """``build()``, or with a :class:`LoadCache`, the object it holds for this file version."""
    return build() if cache is None else cache.get(what, path, option, build)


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


def options_of(cls, options, fields: dict):
    """A command's option object: ``options`` (a ``cls``) or ``cls(**fields)``, not both."""
    if options is None:
        return cls(**fields)
    if fields:
        raise TypeError(f"give either options or the fields of {cls.__name__}, not both")
    return options


def table_chunks(data, whole: bool, chunk_rows: int = 65536, follow: bool = False):
    """The tables a stream runs over: ``data`` as one block (``whole``, or already in memory),
    else a path or '-' read ``chunk_rows`` rows at a time (with ``follow``, as lines arrive)."""
    from ..data import iter_table_chunks

    if whole or not isinstance(data, (str, os.PathLike)):
        return [as_table(data)]
    return iter_table_chunks(str(data), chunk_rows, follow=follow)
