"""Figures of fdd's results (matplotlib, headless; imported only inside these functions).

Every function takes arrays (time on the first axis of a column-per-signal
matrix, as the CSVs hold them) and returns a :class:`matplotlib.figure.Figure`
built without pyplot, so no GUI backend is ever touched; :func:`encode` turns
it into PNG bytes or SVG text with the run-dependent metadata removed, so the
same data give the same bytes.
"""
from __future__ import annotations

import numpy as np

#: panels per figure before signals are spread over several figures
MAX_PANELS = 8


def _figure(rows: int = 1, cols: int = 1, height: float = 2.2, width: float = 7.5, sharex: bool = True):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, 0.6 + height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=sharex, squeeze=False)
    return fig, axes


def _spans(ax, t: np.ndarray, on: np.ndarray, color: str = "tab:red", label: str | None = None) -> None:
    """Shade the time intervals where the boolean ``on`` is true."""
    on = np.asarray(on, dtype=bool)
    if not on.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[False], on, [False]]).astype(np.int8)))
    starts, ends = edges[::2], edges[1::2] - 1
    for k, (a, b) in enumerate(zip(starts, ends)):
        right = t[b + 1] if b + 1 < t.size else t[b]
        ax.axvspan(t[a], right, color=color, alpha=0.15, lw=0, label=label if k == 0 else None)


def _onset(ax, onset: float | None) -> None:
    if onset is not None:
        ax.axvline(onset, color="k", ls="--", lw=1, label="fault onset")


def label(name: str, unit: str | None) -> str:
    """An axis label: the signal and its unit, ``h1 [cm]``."""
    return f"{name} [{unit}]" if unit else name


def dominant_period(x: np.ndarray, dt: float = 1.0) -> float | None:
    """The period of a fast oscillation in ``x`` (an AC current or voltage), or None when there is none.

    After removing the slow trend (a moving mean over 1/50 of the record),
    the signal oscillates when what is left crosses zero at least 40 times and
    one spectral peak (five bins wide, at 20 cycles per record or more) holds
    more than a third of its power: a
    sinusoid, even with a start-up transient, concentrates its power at the
    supply frequency, while noise spreads it over every bin.
    """
    x = np.asarray(x, dtype=np.float64)
    x = x[np.isfinite(x)]
    if x.size < 400 or np.ptp(x) == 0:
        return None
    w = max(3, x.size // 50)
    trend = np.convolve(x, np.ones(w) / w, mode="same")
    fast = (x - trend)[w:-w]
    if int(np.count_nonzero(np.diff(np.signbit(fast)))) < 40:
        return None
    power = np.abs(np.fft.rfft(fast)) ** 2
    power[0] = 0.0
    total = power.sum()
    if total == 0:
        return None
    band = np.convolve(power, np.ones(5), mode="same")
    k = int(np.argmax(band))
    if band[k] < total / 3 or k < 20:  # fewer than 20 cycles in the record is a trend, not an oscillation
        return None
    return fast.size * dt / k


def oscillates(x: np.ndarray) -> bool:
    """True for a fast oscillating signal that a full-record plot would fill solid (:func:`dominant_period`)."""
    return dominant_period(x) is not None


def _envelope(ax, t: np.ndarray, x: np.ndarray, bins: int = 300) -> None:
    """Draw ``x`` as its min-max envelope and RMS per time bin (for oscillating signals)."""
    n = t.size
    edges = np.linspace(0, n, min(bins, n) + 1).astype(int)
    tc, lo, hi, rms = [], [], [], []
    for a, b in zip(edges[:-1], edges[1:]):  # never empty: at most one bin per sample
        seg = x[a:b]
        seg = seg[np.isfinite(seg)]
        if not seg.size:
            continue
        tc.append(0.5 * (t[a] + t[b - 1]))
        lo.append(seg.min())
        hi.append(seg.max())
        rms.append(np.sqrt(np.mean(seg ** 2)))
    ax.fill_between(tc, lo, hi, color="tab:blue", alpha=0.25, lw=0, label="envelope (min-max)")
    ax.plot(tc, rms, color="tab:blue", lw=1, label="RMS")


def _outside_legend(fig, axes) -> None:
    """One legend for the figure, above the panels (never on the data)."""
    handles, labels = {}, []
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    if labels:
        fig.legend([handles[lab] for lab in labels], labels, loc="outside upper right", ncols=min(4, len(labels)),
                   fontsize="small", frameon=False)


def zoom_window(t: np.ndarray, onset: float | None) -> tuple[float, float] | None:
    """The fault window: from 10 % of its length before the onset to the end of the record."""
    if onset is None or t.size < 2 or not t[0] < onset < t[-1]:
        return None
    return onset - 0.1 * (t[-1] - onset), float(t[-1])


def time_series(t: np.ndarray, values: np.ndarray, names: list[str], units: dict[str, str] | None = None,
                onset: float | None = None, threshold: float | None = None, title: str = "signals",
                zoom: bool = True):
    """Signals (or residuals) over time, one row each, with the fault window zoomed beside the full record.

    Parameters
    ----------
    t : ndarray, shape (T,)
    values : ndarray, shape (T, n)
    names : list of str, length n
    units : dict, optional
        Unit per name (and ``time``), written on the axes as ``name [unit]``.
    onset : float, optional
        Time of the first fault: a dashed line, and the zoom panel's window
        (onset − 10 % of the fault window … end).
    threshold : float, optional
        Residual threshold ±X with the alarm spans |r| > X shaded.
    zoom : bool
        Draw the zoom panel when the onset lies inside the record.

    Fast oscillating signals (:func:`oscillates`) are drawn as their envelope
    and RMS in the full record, and as the raw trace in the zoom panel.
    """
    units = units or {}
    n = len(names)
    window = zoom_window(t, onset) if zoom else None
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    periods = [p for p in (dominant_period(values[:, k], dt) for k in range(n)) if p is not None]
    if window and periods:
        # raw oscillations stay readable only over a few periods: 5 before the onset to 15 after it
        window = (max(window[0], onset - 5 * max(periods)), min(window[1], onset + 15 * max(periods)))
    cols = 2 if window else 1
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0 if cols == 2 else 7.5, 0.9 + 1.35 * n), layout="constrained")
    axes = fig.subplots(n, cols, sharex="col", squeeze=False,
                        gridspec_kw={"width_ratios": [2, 1]} if cols == 2 else None)
    for k in range(n):
        x = values[:, k]
        full = axes[k, 0]
        if dominant_period(x, dt) is not None:
            _envelope(full, t, x)
        else:
            full.plot(t, x, lw=1, label="signal" if threshold is None else "residual")
        panels = [full]
        if window:
            zax = axes[k, 1]
            sel = (t >= window[0]) & (t <= window[1])
            zax.plot(t[sel], x[sel], lw=0.8, color="tab:blue")
            zax.set_xlim(*window)
            panels.append(zax)
        for ax in panels:
            if threshold is not None:
                ax.axhline(threshold, color="tab:red", lw=0.8, ls=":")
                ax.axhline(-threshold, color="tab:red", lw=0.8, ls=":", label="threshold")
                _spans(ax, t, np.abs(np.nan_to_num(x)) > threshold, label="alarm")
            _onset(ax, onset)
            ax.grid(alpha=0.3)
        full.set_ylabel(label(names[k], units.get(names[k])), fontsize="small")
    time_label = label("time", units.get("time"))
    axes[-1, 0].set_xlabel(time_label)
    if window:
        axes[0, 1].set_title(f"fault window {window[0]:.4g} … {window[1]:.4g}", fontsize="small")
        axes[-1, 1].set_xlabel(time_label)
    _outside_legend(fig, axes)
    fig.suptitle(title)
    return fig


def signals(t: np.ndarray, values: np.ndarray, names: list[str], onset: float | None = None,
            title: str = "signals", units: dict[str, str] | None = None):
    """Signals over time, one panel each, with the fault onset marked (see :func:`time_series`)."""
    return time_series(t, values, names, units, onset, None, title)


def residuals(t: np.ndarray, r: np.ndarray, names: list[str], threshold: float | None = None,
              onset: float | None = None, title: str = "residuals", units: dict[str, str] | None = None):
    """Residuals with the threshold ±``threshold`` and the alarm spans |r| > threshold (Figures 3.4–3.37)."""
    return time_series(t, r, names, units, onset, threshold, title)


def pca_statistics(t: np.ndarray, t2: np.ndarray, t2_limit: float, spe: np.ndarray, spe_limit: float,
                   alarm: np.ndarray | None = None, onset: float | None = None, title: str = "PCA monitor"):
    """Hotelling T² and SPE on a log axis with their control limits and the alarm spans.

    Parameters
    ----------
    t, t2, spe : ndarray, shape (T,)
        NaN entries (the first l−1 rows of a lagged monitor) are left out.
    t2_limit, spe_limit : float
    alarm : ndarray of bool, shape (T,), optional
    """
    fig, axes = _figure(2, height=2.0)
    for ax, y, lim, name in ((axes[0, 0], t2, t2_limit, "T²"), (axes[1, 0], spe, spe_limit, "SPE")):
        ok = np.isfinite(y) & (y > 0)
        ax.semilogy(t[ok], y[ok], lw=1, label=name)
        ax.axhline(lim, color="tab:red", lw=1, ls="--", label=f"limit {lim:.4g}")
        if alarm is not None:
            _spans(ax, t, alarm, label="alarm")
        _onset(ax, onset)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3, which="both")
    axes[1, 0].set_xlabel("time [s]")
    _outside_legend(fig, axes)
    fig.suptitle(title)
    return fig


def variance(eigenvalues: np.ndarray, retained: int | None = None, title: str = "explained variance"):
    """Variance per principal component (bars) with the cumulative variance (line), as Table 3.1.

    Parameters
    ----------
    eigenvalues : ndarray, shape (m,)
        In decreasing order.
    retained : int, optional
        Number of retained components (their bars are dark).
    """
    lam = np.asarray(eigenvalues, dtype=np.float64)
    pct = 100 * lam / lam.sum()
    pcs = np.arange(1, lam.size + 1)
    fig, axes = _figure(1, height=2.8, sharex=False)
    ax = axes[0, 0]
    colors = ["tab:blue" if retained is None or k <= retained else "tab:gray" for k in pcs]
    ax.bar(pcs, pct, color=colors, label="variance %")
    ax.set_xlabel("principal component")
    ax.set_ylabel("variance %")
    ax.set_xticks(pcs if pcs.size <= 30 else pcs[:: max(1, pcs.size // 15)])
    ax2 = ax.twinx()
    ax2.plot(pcs, np.cumsum(pct), color="tab:orange", marker="o", ms=3, label="cumulative %")
    ax2.set_ylim(0, 105)
    ax2.set_ylabel("cumulative %")
    ax.set_title(title)
    return fig


def contributions(variables: list[str], values: np.ndarray, statistic: str, title: str | None = None):
    """Bar chart of per-variable contributions to a statistic at the first alarm.

    Parameters
    ----------
    variables : list of str, length m
    values : ndarray, shape (m,)
    statistic : str
        'T²' or 'SPE' (the axis label).
    """
    fig, axes = _figure(1, height=max(1.6, 0.28 * len(variables)), sharex=False)
    ax = axes[0, 0]
    y = np.arange(len(variables))
    ax.barh(y, values, color="tab:purple")
    ax.set_yticks(y, variables)
    ax.invert_yaxis()
    ax.set_xlabel(f"contribution to {statistic}")
    ax.grid(alpha=0.3, axis="x")
    ax.set_title(title or f"contributions to {statistic} at the first alarm")
    return fig


def places(t: np.ndarray, q: np.ndarray, names: list[str], thresholds: list[float | None] | None = None,
           alarms: np.ndarray | None = None, onset: float | None = None, title: str = "fault degrees"):
    """Fault-degree / place-membership traces with per-place thresholds (Figures 6.3–6.13).

    Parameters
    ----------
    t : ndarray, shape (T,)
    q : ndarray, shape (T, n)
        Memberships in [0, 1].
    names : list of str, length n
    thresholds : list of (float or None), length n, optional
    alarms : ndarray of bool, shape (T, n), optional
        Shaded where true.
    """
    n = len(names)
    fig, axes = _figure(n, height=1.1)
    for k in range(n):
        ax = axes[k, 0]
        ax.plot(t, q[:, k], lw=1.2, drawstyle="steps-post")
        thr = thresholds[k] if thresholds else None
        if thr is not None:
            ax.axhline(thr, color="tab:red", lw=0.8, ls=":", label="threshold")
        if alarms is not None:
            _spans(ax, t, alarms[:, k], label="alarm")
        _onset(ax, onset)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel(f"{names[k]} [degree]", fontsize="small")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    _outside_legend(fig, axes)
    fig.suptitle(title)
    return fig


def state_evolution(step: np.ndarray, q: np.ndarray, names: list[str], fo: np.ndarray | None = None,
                    title: str = "state evolution"):
    """FDES state evolution (memberships per place as a heat map) and the fuzzy observability over time.

    Parameters
    ----------
    step : ndarray, shape (T,)
    q : ndarray, shape (T, n)
    names : list of str, length n
    fo : ndarray, shape (T,), optional
        FO per step (eq. 4-31); NaN where undefined.
    """
    rows = 2 if fo is not None else 1
    fig, axes = _figure(rows, height=max(1.6, 0.3 * len(names)) if rows == 1 else 2.0)
    ax = axes[0, 0]
    lo = step[0] - 0.5 if step.size else 0
    hi = step[-1] + 0.5 if step.size else 1
    img = ax.imshow(q.T, aspect="auto", origin="upper", vmin=0, vmax=1, cmap="viridis",
                    extent=(lo, hi, len(names) - 0.5, -0.5), interpolation="nearest")
    ax.set_yticks(range(len(names)), names)
    ax.set_ylabel("place")
    fig.colorbar(img, ax=ax, label="membership")
    if fo is not None:
        ax2 = axes[1, 0]
        ax2.plot(step, fo, drawstyle="steps-post", color="tab:green")
        ax2.set_ylim(-0.05, 1.05)
        ax2.set_ylabel("FO")
        ax2.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("step")
    fig.suptitle(title)
    return fig


def level_trajectories(runs: list[tuple[str, np.ndarray, np.ndarray]], names: list[str],
                       bands: list[float] | None = None, title: str = "levels"):
    """Tank-level trajectories of several runs side by side (Figures 4.5, 4.6).

    Parameters
    ----------
    runs : list of (label, t, levels)
        ``t`` shape (T,), ``levels`` shape (T, n).
    names : list of str, length n
    bands : list of float, optional
        Level band edges (the cells of Table 4.1), drawn as dotted lines.
    """
    fig, axes = _figure(1, len(runs), height=2.8, width=4.0 * len(runs), sharex=False)
    for k, (label, t, h) in enumerate(runs):
        ax = axes[0, k]
        for j, name in enumerate(names):
            ax.plot(t, h[:, j], lw=1.2, label=name)
        for b in bands or ():
            ax.axhline(b, color="gray", lw=0.6, ls=":")
        ax.set_title(label)
        ax.set_xlabel("time")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    axes[0, 0].set_ylabel("level")
    fig.suptitle(title)
    return fig


def fault_bars(names: list[str], created: np.ndarray, estimated: np.ndarray, title: str = "fault estimates"):
    """Created versus estimated fault values, grouped bars (Tables 3.3–3.7).

    Parameters
    ----------
    names : list of str, length n
    created, estimated : ndarray, shape (n,)
    """
    x = np.arange(len(names))
    fig, axes = _figure(1, height=2.6, width=max(5.0, 0.8 * len(names) + 2), sharex=False)
    ax = axes[0, 0]
    ax.bar(x - 0.2, created, width=0.4, label="created")
    ax.bar(x + 0.2, estimated, width=0.4, label="estimated")
    ax.set_xticks(x, names, rotation=30 if len(names) > 4 else 0, ha="right" if len(names) > 4 else "center")
    ax.grid(alpha=0.3, axis="y")
    _outside_legend(fig, axes)
    ax.set_title(title)
    return fig


def encode(fig, fmt: str = "png", svg_text: str = "path") -> bytes:
    """Render ``fig`` as PNG or SVG bytes (deterministic: no date or software metadata).

    ``svg_text`` is matplotlib's ``svg.fonttype``: ``path`` draws text as outlines, ``none``
    keeps it as text.
    """
    import io

    from matplotlib import rc_context
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    if fmt == "svg":
        with rc_context({"svg.hashsalt": "fdd", "svg.fonttype": svg_text}):
            fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    else:
        fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    return buf.getvalue()

