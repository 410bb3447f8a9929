"""Pictures of a fuzzy rule base, as the Fuzzy Logic Toolbox draws them (plotmf, gensurf, ruleview).

* :func:`membership_figure` — every variable's terms over its range, each
  curve labelled with its term name, the axis with the variable's name,
  unit and range (``plotmf``);
* :func:`surface_figure` — one output over a grid of two inputs, the other
  inputs held at a point (``gensurf``);
* :func:`rule_view_figure` — for one input point, each rule's antecedent
  memberships and firing degree, its implied output set, the aggregate and
  the defuzzified value marked (``ruleview``).

The curves come from fdd's own evaluators (MATLAB or fuzzylite semantics, as
the system says): the membership functions, the compiled engine and the
reference interpreters; matplotlib is imported inside the functions and no
pyplot state is used.  :func:`rules_plot` writes SVG (text kept as text, so the
term names can be searched) or PNG bytes, deterministically.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_POINTS = 401


def _figure(rows: int, cols: int, width: float, height: float):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    return fig, fig.subplots(rows, cols, squeeze=False)


def _label(var) -> str:
    unit = f" [{var.unit}]" if getattr(var, "unit", None) else ""
    lo, hi = var.range
    return f"{var.name}{unit}   range [{lo:g}, {hi:g}]"


def _short_label(var) -> str:
    """A 3-D axis label: the variable and its unit (the ticks show the range)."""
    return f"{var.name} [{var.unit}]" if getattr(var, "unit", None) else var.name


class _Curves:
    """Membership curves and crisp inference of one checked system, in its own semantics."""

    def __init__(self, checked):
        self.checked = checked
        self.system = checked.system
        self.fl = self.system.semantics == "fuzzylite"
        if self.fl:
            from ..fl.reference import FlReference

            self.ref = FlReference(checked)

    def grid(self, var) -> np.ndarray:
        lo, hi = var.range
        return np.linspace(lo, hi, _POINTS) if hi > lo else np.array([lo])

    def curve(self, var, term, xs: np.ndarray) -> np.ndarray | None:
        """The term's membership over ``xs`` (None for a Sugeno output term, drawn as a line)."""
        if term.mf in ("constant", "linear") and not self.fl:
            return None
        if self.fl:
            t = self.ref.term(var.name, term.name)
            return np.array([self.ref.membership(t, float(x)) for x in xs])
        from ..compile.membership import evaluate

        return evaluate(term.mf, term.params, xs)


def membership_figure(checked, panels=None, title: str | None = None):
    """Every input's and output's terms, labelled, one panel per variable (plotmf).

    ``panels`` (optional) lists the panels to draw as ``(role, variable,
    axis label)``; by default every input, then every output, each labelled
    with its name, unit and range.  ``fdd report`` passes one panel per group
    of variables that share their terms.
    """
    c = _Curves(checked)
    if panels is None:
        panels = [(role, v, f"{role} {_label(v)}") for role, v in
                  [("input", v) for v in c.system.inputs] + [("output", v) for v in c.system.outputs]]
    fig, axes = _figure(len(panels), 1, 7.5, 0.5 + 1.9 * len(panels))
    for ax, (role, var, xlabel) in zip(axes[:, 0], panels):
        xs = c.grid(var)
        for k, term in enumerate(var.terms):
            color = f"C{k % 10}"
            ys = c.curve(var, term, xs)
            if ys is None or not np.isfinite(ys).any():
                x0 = term.params[-1] if term.mf == "constant" else float(np.mean(var.range))
                ax.axvline(x0, color=color, lw=1.5)
                ax.text(x0, 1.02, term.name, color=color, ha="center", va="bottom", fontsize=8)
                continue
            ax.plot(xs, ys, color=color, lw=1.5)
            k_peak = int(np.nanargmax(ys))
            ax.text(xs[k_peak], float(ys[k_peak]) + 0.03, term.name, color=color, ha="center", va="bottom",
                    fontsize=8)
        ax.set_xlim(*var.range) if var.range[1] > var.range[0] else None
        ax.set_ylim(-0.02, 1.18)
        ax.set_ylabel("membership")
        ax.set_xlabel(xlabel)
    fig.suptitle(title or f"{checked.name}: membership functions ({c.system.semantics} semantics)")
    return fig


def _point(system, at: dict[str, float]) -> np.ndarray:
    return np.array([at.get(v.name, (v.range[0] + v.range[1]) / 2) for v in system.inputs], dtype=float)


@dataclass(frozen=True)
class SurfaceGrid:
    """One output over a grid of two inputs (gensurf's data).

    ``Z[r, c]`` is the output at ``inputs[0] = a[c]``, ``inputs[1] = b[r]``
    and the other inputs at ``base``; ``no_rule`` counts the grid points
    where no rule fired (MATLAB semantics: the output there is the midpoint of
    its range; fuzzylite: NaN or the output's default) and ``mask`` (the
    shape of ``Z``) marks them.
    """

    inputs: tuple[str, str]
    output: str
    a: np.ndarray
    b: np.ndarray
    Z: np.ndarray
    base: np.ndarray
    no_rule: int
    mask: np.ndarray | None = None


def _evaluate(system, program, X: np.ndarray, o: int) -> tuple[np.ndarray, np.ndarray]:
    """Output ``o`` at every row of ``X`` and where no rule fired for it (or for any output: MATLAB's count)."""
    if system.semantics == "fuzzylite":  # every point from a fresh engine state (no lock-previous carry)
        y = np.vstack([program.evaluate(X[k:k + 1]) for k in range(X.shape[0])])[:, o]
        return y, np.isnan(y)
    Y, missing = program.evaluate_counted(X)
    mask = np.zeros(X.shape[0], dtype=bool)
    if missing:  # the kernel counts the rows; one row at a time says which (microseconds each)
        mask = np.array([program.evaluate_counted(X[k:k + 1])[1] > 0 for k in range(X.shape[0])])
    return Y[:, o], mask


def surface_grid(checked, program, inputs: tuple[str, str], output: str, at: dict[str, float] | None = None,
                 points: int = 41) -> SurfaceGrid:
    """``output`` over a ``points`` x ``points`` grid of two inputs, the others at ``at`` (default mid-range)."""
    system = checked.system
    names = [v.name for v in system.inputs]
    i, j = names.index(inputs[0]), names.index(inputs[1])
    o = [v.name for v in system.outputs].index(output)
    base = _point(system, at or {})
    a = np.linspace(*system.inputs[i].range, points)
    b = np.linspace(*system.inputs[j].range, points)
    A, B = np.meshgrid(a, b)
    X = np.tile(base, (A.size, 1))
    X[:, i], X[:, j] = A.ravel(), B.ravel()
    z, mask = _evaluate(system, program, X, o)
    return SurfaceGrid((inputs[0], inputs[1]), output, a, b, z.reshape(A.shape), base, int(mask.sum()),
                       mask.reshape(A.shape))


def surface_figure(checked, program, inputs: tuple[str, str], output: str, at: dict[str, float] | None = None,
                   points: int = 41, grid: SurfaceGrid | None = None, title: str | None = None):
    """``output`` over a ``points`` x ``points`` grid of two inputs, the others at ``at`` (gensurf).

    ``grid`` (optional) is the :func:`surface_grid` to draw, when the caller has it already;
    ``title`` replaces the default one (which lists every held input).
    """
    system = checked.system
    names = [v.name for v in system.inputs]
    g = grid if grid is not None else surface_grid(checked, program, inputs, output, at, points)
    i, j = names.index(g.inputs[0]), names.index(g.inputs[1])
    o = [v.name for v in system.outputs].index(g.output)
    A, B = np.meshgrid(g.a, g.b)
    from matplotlib.figure import Figure

    # no layout engine: constrained layout cannot place a 3-D axes' labels, so the axes is shrunk to leave room
    fig = Figure(figsize=(6.5, 5.0))
    ax = fig.add_axes((0.02, 0.02, 0.86, 0.86), projection="3d")
    ax.set_box_aspect(None, zoom=0.88)
    ax.plot_surface(A, B, g.Z, cmap="viridis", linewidth=0, antialiased=False)
    ax.set_xlabel(_short_label(system.inputs[i]))
    ax.set_ylabel(_short_label(system.inputs[j]))
    ax.set_zlabel(_short_label(system.outputs[o]))
    held = ", ".join(f"{n}={g.base[k]:g}" for k, n in enumerate(names) if k not in (i, j))
    fig.suptitle(title or f"{checked.name}: {g.output} over {g.inputs[0]}, {g.inputs[1]}"
                 + (f" ({held})" if held else ""), fontsize=10, wrap=True)
    return fig


def response_grid(checked, program, input_: str, output: str, points: int = 201) -> SurfaceGrid:
    """``output`` over ``points`` values of a one-input system's input (the curve a surface becomes)."""
    system = checked.system
    o = [v.name for v in system.outputs].index(output)
    a = np.linspace(*system.inputs[0].range, points)
    z, mask = _evaluate(system, program, a[:, None], o)
    return SurfaceGrid((input_, input_), output, a, a[:1], z[None, :], np.array([]), int(mask.sum()), mask[None, :])


def response_figure(checked, grid: SurfaceGrid):
    """A one-input system's output over its input, from :func:`response_grid`."""
    system = checked.system
    o = [v.name for v in system.outputs].index(grid.output)
    fig, axes = _figure(1, 1, 6.5, 3.2)
    ax = axes[0, 0]
    ax.plot(grid.a, grid.Z[0], color="C0", lw=1.5)
    ax.set_xlabel(_label(system.inputs[0]))
    ax.set_ylabel(_label(system.outputs[o]))
    ax.grid(True, alpha=0.3)
    fig.suptitle(f"{checked.name}: {grid.output} over {grid.inputs[0]}")
    return fig


def _matlab_view(checked, x: np.ndarray):
    """Per rule: (label, antecedent (var index, term, hedges, membership), firing, implied curves per output)."""
    from ..compile.membership import HEDGE_CODE, evaluate, hedge
    from ..compile.reference import _firing, infer
    from ..rules.format import format_readable

    system = checked.system
    rows = []
    for rule in checked.rules:
        w = _firing(system, rule, list(x))
        ants = []
        for p in rule.antecedent:
            k = p.variable.index - 1
            term = system.inputs[k].terms[p.term.index - 1]
            mu = float(evaluate(term.mf, term.params, np.array([x[k]]))[0])
            for h in reversed(p.hedges):
                mu = hedge(HEDGE_CODE[h], mu)
            ants.append((k, term, mu))
        implied = {}
        for q in rule.consequent:
            o = q.variable.index - 1
            var = system.outputs[o]
            term = var.terms[q.term.index - 1]
            if system.type == "sugeno":
                continue
            xs = np.linspace(*var.range, system.resolution)
            mu = evaluate(term.mf, term.params, xs)
            for h in reversed(q.hedges):
                mu = np.array([hedge(HEDGE_CODE[h], float(m)) for m in mu])
            implied[o] = (xs, np.minimum(w, mu) if system.implication == "min" else w * mu)
        rows.append((format_readable(rule), ants, w, implied))
    ys, _ = infer(system, checked.rules, list(x))
    return rows, ys


def _fl_view(checked, x: np.ndarray):
    """fuzzylite semantics: one row per activated term of each output (rule order), as the engine saw it."""
    from ..fl import ops
    from ..fl.reference import FlReference

    ref = FlReference(checked)
    ys = ref.process(list(x))
    rows = []
    for o, var in enumerate(checked.system.outputs):
        agg, method, res, _ = checked.system.fl_output(var)
        xs = np.linspace(*var.range, _POINTS) if var.range[1] > var.range[0] else np.array([var.range[0]])
        for t, d, imp in ref.fuzzy[var.name]:
            if method in ("wtaver", "wtsum") or imp == "none":
                implied = {}
            else:
                mu = np.array([ops.tnorm(ops.TNORM_CODE[imp], d, ref.membership(t, float(v))) for v in xs])
                implied = {o: (xs, mu)}
            rows.append((f"{var.name} is {t.name}", [], d, implied))
    return rows, ys


def rule_view_figure(checked, at: dict[str, float]):
    """The rule view at one input point (ruleview): memberships, firing, implication, aggregate, output."""
    system = checked.system
    x = _point(system, at)
    c = _Curves(checked)
    rows, ys = (_fl_view if c.fl else _matlab_view)(checked, x)
    n_in, n_out = len(system.inputs), len(system.outputs)
    cols = (0 if c.fl else n_in) + n_out
    fig, axes = _figure(len(rows) + 1, cols, 2.2 * cols + 1.5, 0.8 + 0.9 * (len(rows) + 1))
    for r, (label, ants, w, implied) in enumerate(rows):
        axes[r, 0].set_ylabel(f"{r + 1}", rotation=0, ha="right", va="center", fontsize=8)
        for k, term, mu in ants:
            ax = axes[r, k]
            xs = c.grid(system.inputs[k])
            ax.plot(xs, c.curve(system.inputs[k], term, xs), color="C0", lw=1)
            ax.axvline(x[k], color="C3", lw=1)
            ax.set_title(f"{term.name}: {mu:.3g}", fontsize=7, pad=2)
        for o in range(n_out):
            ax = axes[r, (0 if c.fl else n_in) + o]
            if o in implied:
                xs, mu = implied[o]
                ax.fill_between(xs, 0, mu, color="C1", alpha=0.6, lw=0)
            ax.set_title((f"{label} " if c.fl else "") + f"w={w:.3g}", fontsize=7, pad=2)
        for ax in axes[r]:
            ax.set_ylim(0, 1.05)
            ax.set_yticks([])
            ax.set_xticks([])
    last = axes[len(rows)]
    for k in range(0 if c.fl else n_in):
        last[k].set_xlabel(f"{system.inputs[k].name} = {x[k]:g}", fontsize=8)
        last[k].axis("off")
    for o, var in enumerate(system.outputs):
        ax = last[(0 if c.fl else n_in) + o]
        aggregate = None
        for _, _, _, implied in rows:
            if o in implied:
                xs, mu = implied[o]
                aggregate = mu if aggregate is None else _aggregate(system, var, aggregate, mu)
        if aggregate is not None:
            ax.fill_between(xs, 0, aggregate, color="C2", alpha=0.7, lw=0)
        y = ys[o]
        if math.isfinite(y):
            ax.axvline(y, color="C3", lw=2)
        ax.set_ylim(0, 1.05)
        ax.set_yticks([])
        ax.set_xlabel(f"{var.name} = {y:.4g}", fontsize=8)
    point = ", ".join(f"{v.name}={x[k]:g}" for k, v in enumerate(system.inputs))
    fig.suptitle(f"{checked.name}: rule view at {point}", fontsize=9)
    return fig


def _aggregate(system, var, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if system.semantics == "fuzzylite":
        from ..fl import ops

        code = ops.SNORM_CODE[system.fl_output(var)[0]]
        return np.array([ops.snorm(code, float(p), float(q)) for p, q in zip(a, b)])
    if system.aggregation == "sum":
        return a + b
    if system.aggregation == "probor":
        return a + b - a * b
    return np.maximum(a, b)


def rules_plot(checked, program=None, surface: tuple[str, str] | None = None, output: str | None = None,
               at: dict[str, float] | None = None, fmt: str = "svg") -> bytes:
    """The picture ``fdd rules plot`` draws, as bytes: memberships, a surface or the rule view.

    Parameters
    ----------
    checked : fddcli.compile.check.CheckedSystem
    program : compiled engine (``fddcli.fl.program.compile_any``), needed for a surface.
    surface : (IN1, IN2), optional — draw ``output`` over these two inputs.
    output : str, optional — the surface's output (default: the first).
    at : dict, optional — input values: the held inputs of a surface, or the rule-view point.
    fmt : 'svg' or 'png'.
    """
    if surface is not None:
        fig = surface_figure(checked, program, surface, output or checked.system.outputs[0].name, at)
    elif at is not None:
        fig = rule_view_figure(checked, at)
    else:
        fig = membership_figure(checked)
    from .plots import encode

    return encode(fig, fmt, svg_text="none")  # SVG text kept as text
