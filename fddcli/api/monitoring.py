"""PCA monitoring (``fdd pca fit/show``, ``fdd detect``), eqs 2-11 to 2-15."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

from ..errors import DataError, Named, OptionError, at_least_one
from ..resources import spec_path
from .common import LoadCache, as_table, cached, input_name, is_loaded, options_of, table_chunks
from ..detect.results import Detection, MonitorSummary


def monitor_text(model) -> str:
    """A fitted monitor as the text of its ``kind: monitor`` file (``fdd pca fit``); numbers round-trip exactly."""
    from ..detect.pca import monitor_yaml

    return monitor_yaml(model)


def contribution_leaders(rows) -> list[str]:
    """The variables sharing the largest reconstruction-based contribution of ``rows`` (a
    :class:`~fddcli.api.results.Detection`'s ``contributions``): one name, or every name tied with it."""
    from ..detect.pca import leaders

    return leaders(rows)


def fit_monitor(data, columns: Sequence[str] | None = None, lags: int = 1, components: int | None = None,
                variance: float | None = None, confidence: float = 0.99, spe_limit: str = "jackson-mudholkar"):
    """Fit a PCA monitor on normal operating data (``fdd pca fit``, section 2.4.3).

    Returns
    -------
    fddcli.detect.pca.PcaModel
        Its YAML text is :func:`fddcli.detect.pca.monitor_yaml`; ``spe_limit_method``
        says 'box' when the Jackson-Mudholkar limit was undefined.
    """
    from ..detect.pca import fit_monitor as _fit
    from ..spec.monitor import SPE_LIMIT_METHODS

    if components is not None and variance is not None:
        raise OptionError(Named("give either {components} or {variance}, not both", "components", "variance"),
                          "variance")
    if variance is not None and not 0.0 < variance <= 1.0:
        raise OptionError(f"expected a fraction in (0, 1], but found '{variance}'", "variance")
    if not 0.0 < confidence < 1.0:
        raise OptionError(f"expected a level in (0, 1), but found '{confidence}'", "confidence")
    if spe_limit not in SPE_LIMIT_METHODS:
        raise OptionError(f"expected 'jackson-mudholkar' or 'box', but found '{spe_limit}'", "spe_limit")
    table = as_table(data)
    names = list(columns) if columns is not None else None
    if names is None:
        names = [c for c in table.columns if c != "time"]
        if not names:
            raise DataError("the file has no column to monitor besides 'time'", table.file, 1)
    y = table.select(names)
    known = tuple(c for c in table.columns if c not in names)
    # neither given: the kernel's default (80 % of the variance, leaving SPE a residual subspace)
    return _fit(y, names, lags, components, variance, confidence, spe_limit, table.file, known)


def load_monitor(path, *, cache: LoadCache | None = None):
    """A PCA monitor written by ``fdd pca fit`` (or an already-loaded PcaModel); ``cache`` keeps loaded monitors."""
    from ..detect.pca import model_from_spec
    from ..spec.monitor import load_monitor as _load

    if is_loaded(path):
        return path
    path = spec_path(path)
    return cached(cache, "monitor", path, None, lambda: model_from_spec(_load(path)))


def monitor_summary(monitor) -> MonitorSummary:
    """A monitor's settings and variance table like the thesis' Table 3.1 (``fdd pca show``)."""
    from ..detect.pca import summary

    return summary(load_monitor(monitor), input_name(monitor, "<monitor>"))


def _check_monitor_columns(header: tuple[str, ...], model, file: str, ignored: list[str]) -> list[int]:
    """The monitored columns' indices in ``header``; columns the monitor does not know (an extra
    signal logged beside the monitored ones) are appended to ``ignored``, not refused."""
    missing = [c for c in model.columns if c not in header]
    if missing:
        raise DataError(f"missing column{'s' if len(missing) > 1 else ''} "
                        f"{', '.join(repr(c) for c in missing)} that the monitor needs", file, 1)
    known = set(model.columns) | set(model.known_columns) | {"time"}
    ignored.extend(c for c in header if c not in known)
    return [header.index(c) for c in model.columns]


@dataclass(frozen=True, kw_only=True)
class MonitorOptions:
    """How :func:`monitor` runs (``fdd detect``): the alarm ``statistic`` ('t2', 'spe', 'either' or
    'both' exceeding its limit) after ``persist`` consecutive exceedances, the output format ``fmt``
    and, for a streamed run, ``chunk_rows`` per chunk and ``follow`` (hand each row on as it
    arrives); a bad value raises OptionError or UsageError naming the parameter."""

    statistic: Literal["t2", "spe", "either", "both"] = "either"
    persist: int = 1
    fmt: str | None = None
    chunk_rows: int = 65536
    follow: bool = False

    def __post_init__(self):
        from ..data import check_format
        from ..detect.stream import STATISTICS

        check_format(self.fmt)
        if self.statistic not in STATISTICS:
            raise OptionError(f"expected 't2', 'spe', 'either' or 'both', but found '{self.statistic}'", "statistic")
        at_least_one(self, "persist", "chunk_rows")


def monitor(monitor, data, output=None, *, options: MonitorOptions | None = None, cache: LoadCache | None = None,
            **fields) -> Detection:
    """Run data through a PCA monitor (``fdd detect``, section 2.4.3.2): per-sample Hotelling T²,
    SPE, their limits and an alarm, summarised as a :class:`~fddcli.detect.results.Detection`.

    ``options`` is a :class:`MonitorOptions`, or its fields are given as keywords (``statistic``,
    ``persist``, ``fmt``, ``chunk_rows``, ``follow``). ``data`` is a path or '-', a Table or
    (columns, array). Without ``output`` the whole table is one block and nothing is written; with
    ``output`` (a path, '-' for stdout, ``False`` for nothing, or a text stream taking CSV) a path or
    '-' is read ``chunk_rows`` rows at a time and the per-sample rows written as they go.
    ``cache``: see :func:`load_monitor`.
    """
    from ..detect.stream import MonitorStream, detection, stream_detect

    opts = options_of(MonitorOptions, options, fields)
    name = input_name(monitor, "<monitor>")
    model = load_monitor(monitor, cache=cache)
    stream = MonitorStream(model, opts.statistic, opts.persist)
    whole, ignored = output is None, []

    def columns(header, file):
        return _check_monitor_columns(header, model, file, ignored)

    file = stream_detect(stream, table_chunks(data, whole, opts.chunk_rows, opts.follow), False if whole else output,
                         opts.fmt, opts.follow, columns)
    return detection(stream, file if file is not None else input_name(data, "<table>"), name, ignored)
