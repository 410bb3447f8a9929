"""``fdd identify`` and ``fdd invert``: fault estimation with priority and degree."""
from __future__ import annotations

from typing import List, Optional

import typer

from ..data.sidecar import write_sidecar
from .console import tracked, warn
from .dataopts import comma_list
from .output import emit_json, emit_table


def register(app: typer.Typer) -> None:
    app.command("identify", help="Estimate the size of each fault from measured data by system identification "
                                 "(thesis eqs 2-17, 2-18): bounded least squares on the simulated fault model, "
                                 "from several seeded starts; prints the faults ranked by size.")(identify_cmd)
    app.command("invert", help="Estimate the leaks of a static network plant from measurements with its inverse "
                               "model (thesis eqs 2-19 to 2-21, section 3.6), after checking that the unknowns "
                               "are determined.")(invert_cmd)


def identify_cmd(
    spec: str = typer.Argument(..., help="Plant spec file (kind: plant) with the fault models."),
    data: str = typer.Argument(..., help="Measurements CSV ('-' reads stdin): 'time', every input, and every "
                                         "state (or every measured output), e.g. the output of 'fdd simulate'."),
    faults: Optional[str] = typer.Option(None, "--faults", help="Comma-separated faults to estimate "
                                                                "(default: every fault of the spec)."),
    window: Optional[str] = typer.Option(None, "--window", help="Estimation window T_IN:T_F in seconds."),
    trigger: Optional[float] = typer.Option(None, "--trigger", help="Without --window, open the window where "
                                            "the residual against a fault-free simulation, in noise levels of the "
                                            "baseline, exceeds this threshold for --persistence samples "
                                            "(default: 5)."),
    baseline: Optional[str] = typer.Option(None, "--baseline", help="Fault-free part T0:T1 of the record that "
                                           "gives the noise level (default: its first 20 %)."),
    persistence: int = typer.Option(3, "--persistence", help="Consecutive samples above --trigger that open "
                                                             "the window."),
    length: Optional[float] = typer.Option(None, "--length", help="Window length in seconds after the trigger "
                                                                  "(default: to the end of the data)."),
    fit_onset: bool = typer.Option(False, "--fit-onset", help="Estimate the fault's onset time inside the window "
                                                              "with its size (abrupt fault), with an interval."),
    segments: int = typer.Option(1, "--segments", help="Piecewise-constant segments of the fault vector over "
                                                       "the window (more than 1 follows incipient faults)."),
    starts: int = typer.Option(5, "--starts", help="Number of random starting points of the optimiser."),
    seed: int = typer.Option(0, "--seed", help="Seed of the random starting points."),
    bounds: Optional[List[str]] = typer.Option(None, "--bounds", help="Override a fault's bounds: "
                                                                      "FAULT=LO:HI (repeatable)."),
    normalize: bool = typer.Option(False, "--normalize", help="Divide each signal's residual by its RMS over "
                                                              "the window (signals in different units)."),
    max_nfev: int = typer.Option(100, "--max-nfev", help="Largest number of model evaluations per start."),
    output: Optional[str] = typer.Option(None, "--output", "-o", help="Write the per-segment estimates as CSV "
                                                                      "here."),
    json_: bool = typer.Option(False, "--json", help="Print the result as one JSON document on stdout."),
) -> None:
    from .. import api
    from ..api.estimate import not_estimated
    from ..errors import NumericalError
    from .commanded import commanded_note
    from .console import info

    plant, names = api.load_plant(spec), comma_list(faults) or []
    commanded_note(plant, "identification")
    if not names:
        for line in not_estimated(plant):
            info(f"note: {line}")
    with tracked(f"identifying {', '.join(names) or 'the faults'} from {starts} starts") as advance:
        def each(done, total, detail=""):  # a line as the optimisation begins, then one per start
            if done == 0:
                info(f"identify: estimating {', '.join(names) or 'the faults'} of '{plant.name}' over "
                     f"the {detail} from {total} start{'s' if total != 1 else ''}")
            else:
                info(f"  start {done}/{total}: {detail}")
            advance(done, total)

        doc = api.identify(spec, data, names, window=window, trigger=trigger, length=length,
                           segments=segments, starts=starts, seed=seed, bounds=bounds or [], normalize=normalize,
                           max_nfev=max_nfev, progress=each, baseline=baseline, persistence=persistence,
                           fit_onset=fit_onset)
    if not doc.fault_found:
        if json_:
            emit_json(doc)
        else:
            info(f"{doc.plant}: {doc.message}")
        return
    if output is not None:
        _segments_csv(doc, output)
        write_sidecar(output, "estimation", command="identify", spec=spec, seed=seed, method="identification")
    if json_:
        emit_json(doc)
    else:
        _table(doc, f"{doc.plant}: identification over [{doc.window[0]:g}, {doc.window[1]:g}] s, "
                    f"{sum(s.converged for s in doc.starts)} of {len(doc.starts)} starts converged, "
                    f"cost {doc.cost:.4g}")
    if doc.converged and doc.adequacy is not None and not doc.adequacy.adequate:
        warn(f"the fault model does not explain the data: {doc.adequacy.explain()}; the estimates and their "
             "intervals assume it does (try --fit-onset, --segments, other --faults or another window)")
    if doc.onset is not None and doc.onset.at_window_start:
        warn(f"the fitted onset is the window's first sample ({doc.onset.time:g}): the fault may have started "
             "before the window")
    for name in doc.undetermined:
        warn(f"fault '{name}' does not change the fitted signals ({', '.join(doc.signals)}) over the window: the "
             "data do not determine it, and its interval is the range searched (its bounds)")
    for (a, b), rho in ((c.faults, c.correlation) for c in doc.collinear):
        warn(f"faults '{a}' and '{b}' are nearly collinear (correlation of their estimates {rho:+.3f}): the data "
             "hardly tell them apart and their sizes trade off; estimate one of them (--faults) or use a window "
             "with more excitation")
    n_ok = sum(s.converged for s in doc.starts)
    if n_ok and n_ok < len(doc.starts):
        warn(f"{len(doc.starts) - n_ok} of {len(doc.starts)} starts did not converge")
    if not doc.converged:
        raise NumericalError(f"the optimiser did not converge from any of {len(doc.starts)} starts "
                             f"({doc.message.rstrip('.').lower()}); best cost so far {doc.cost:.6g}; the "
                             "estimates printed are unconverged")


def _segments_csv(res, output: str) -> None:
    import numpy as np

    from ..data import write_table

    cols = ["t_start", "t_end", *res.names]
    write_table(cols, np.column_stack([np.array(res.segments, dtype=float), res.values.T]), output)


def invert_cmd(
    spec: str = typer.Argument(..., help="Network plant spec file (kind: plant, type: network)."),
    data: str = typer.Argument(..., help="Measurements CSV ('-' reads stdin), one operating point per row: "
                                         "Ps_/P_ pressures, Q_ demands, Qs_ supply flows, qin_/qout_ pipe flows."),
    faults: Optional[str] = typer.Option(None, "--faults", help="Comma-separated candidate leaks "
                                                                "(default: every leak of the spec)."),
    measure: Optional[str] = typer.Option(None, "--measure", help="Comma-separated columns or shell patterns "
                                                                  "to use as measurements (default: all known "
                                                                  "columns), e.g. 'P_*,Q_*,Ps_*,Qs_*'."),
    method: Optional[str] = typer.Option(None, "--method", help="Newton variant: hybr or lm (default: hybr when "
                                                                "unknowns equal equations, lm otherwise)."),
    starts: int = typer.Option(5, "--starts", help="Newton starting points per row: the leak-free point, then "
                                                   "random leaks inside the bounds; when they converge to different "
                                                   "leaks the result is flagged as not unique."),
    seed: int = typer.Option(0, "--seed", help="Seed of the random starting points."),
    output: Optional[str] = typer.Option(None, "--output", "-o", help="Write the per-row leak estimates as CSV "
                                                                      "here."),
    json_: bool = typer.Option(False, "--json", help="Print the result as one JSON document on stdout."),
) -> None:
    from .. import api
    from ..errors import NumericalError

    doc = api.invert(spec, data, comma_list(faults) or [], measure=comma_list(measure) or [], method=method, starts=starts, seed=seed)
    if output is not None:
        import numpy as np

        from ..data import write_table

        table = doc.table
        t = table.column("time") if "time" in table.columns else np.arange(doc.values.shape[0], dtype=float)
        write_table(["time", *doc.names], np.column_stack([t, doc.values]), output)
        write_sidecar(output, "estimation", command="invert", spec=spec, seed=seed, method="inverse-model")
    if json_:
        emit_json(doc)
    else:
        _table(doc, f"{doc.plant}: inverse model, {doc.unknowns} unknowns, {doc.equations} equations "
                    f"(rank {doc.rank}), {doc.solver}, {doc.rows} row(s), {doc.starts} start(s)")
    _invert_warnings(doc)
    if doc.converged and doc.adequacy is not None and not doc.adequacy.adequate:
        warn(f"the fault model does not explain the data: {doc.adequacy.explain()}; the measurements need "
             "leaks elsewhere or other faults than the candidates")
    if not doc.converged:
        raise NumericalError(f"Newton's method did not converge ({doc.message}); largest cost {doc.cost:.6g}; "
                             "the estimates printed are unconverged")


def _invert_warnings(res) -> None:
    """Warn on stderr when the leaks are not determined uniquely, naming the measurement that helps."""
    fix = f"; measure '{res.suggested_measurement}' too" if res.suggested_measurement else ""
    if not res.unique:
        rows = sorted({r.row for r in res.roots})
        n = max(sum(r.row == row for r in res.roots) for row in rows)
        where = f"row {rows[0]}" if len(rows) == 1 else f"{len(rows)} rows"
        warn(f"the measurements fit {n} different leak vectors ({where}); fdd reports the one with the smallest "
             f"leaks (least-norm root) and lists the others under 'roots' in --json{fix} to make the leaks unique")
    elif res.rank_leak_free < res.unknowns:
        warn(f"at the leak-free point the Jacobian has rank {res.rank_leak_free} for {res.unknowns} unknowns: small "
             f"leaks are not determined and other roots may exist{fix}")


def _table(doc, title: str) -> None:
    emit_table(title, ("rank", "fault", "estimate", "unit", "%", "interval"),
               [(str(f.rank), f.name, f"{f.estimate:.4g}", f.unit, f"{f.percent:.2f}",
                 f"[{f.interval[0]:.4g}, {f.interval[1]:.4g}]") for f in doc.faults])
