"""One report section per input: the tables and figures each kind of fdd output calls for."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import plots
from .document import Caveat, Figure, Links, Section, Table
from .inputs import Input
from .structure_section import structure as plant_structure


def fmt(v, digits: int = 4) -> str:
    """A number as a table cell ('' for None/NaN)."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, float) and v != v:
        return ""
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.{digits}g}"
    return str(v)


def _chunks(names: list[str], size: int = plots.MAX_PANELS):
    for k in range(0, len(names), size):
        yield k // size, names[k:k + size]


def _time(inp: Input) -> np.ndarray:
    t = inp.table
    if "time" in t.columns:
        return t.column("time")
    if "step" in t.columns:
        return t.column("step")
    return np.arange(t.data.shape[0], dtype=np.float64)


def fault_onset(t: np.ndarray, faults: np.ndarray) -> float | None:
    """Time of the first sample where any fault column leaves its initial value."""
    if faults.size == 0:
        return None
    moved = np.any(faults != faults[:1], axis=1)
    idx = np.flatnonzero(moved)
    return float(t[idx[0]]) if idx.size else None


def _stem(inp: Input) -> str:
    return Path(inp.file).stem if inp.file not in ("-", "<stdin>") else "stdin"


def _about(inp: Input) -> str:
    meta = inp.sidecar or {}
    bits = [f"{inp.kind} from '{inp.file}'"]
    for key in ("command", "spec", "scenario", "seed", "fdd_version"):
        if key in meta:
            bits.append(f"{key.replace('_', ' ')} {meta[key]}")
    if meta.get("spec_sha256"):
        bits.append(f"spec sha256 {meta['spec_sha256'][:12]}")
    return "; ".join(bits) + "."


def _caption(what: str, inp: Input, names: list[str], onset: float | None, t: np.ndarray) -> str:
    """A figure caption (and alt text) naming every signal with its unit, the onset and the zoom."""
    listing = ", ".join(plots.label(n, inp.units.get(n)) for n in names)
    text = f"{what} of '{inp.file}': {listing} over {plots.label('time', inp.units.get('time'))}"
    if onset is not None:
        text += f"; dashed line: fault onset at t = {fmt(onset)}"
        if plots.zoom_window(t, onset):
            text += "; right: the fault window enlarged"
    osc = [n for n in names if plots.oscillates(inp.table.column(n))]
    if osc:
        text += f"; {', '.join(osc)} oscillate fast and are drawn as envelope and RMS (raw trace in the zoom)"
    return text


def simulation(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    faults = [c for c in tab.columns if c.startswith("fault.")]
    shown = [c for c in tab.columns if c != "time" and c not in faults]
    onset = fault_onset(t, tab.select(faults))
    sec = Section(f"simulation: {inp.file}", [_about(inp)])
    rows = [[c, inp.units.get(c, ""), fmt(float(np.min(tab.column(c)))), fmt(float(np.max(tab.column(c)))),
             fmt(float(tab.column(c)[-1]))] for c in faults]
    sec.blocks.append(f"{t.size} samples from t = {fmt(float(t[0]))} to {fmt(float(t[-1]))}; "
                      + (f"first fault at t = {fmt(onset)}." if onset is not None else "no fault is active."))
    if rows:
        sec.blocks.append(Table(["fault", "unit", "min", "max", "final"], rows, "true fault values"))
    for k, names in _chunks(shown):
        sec.blocks.append(Figure(f"{_stem(inp)}-signals-{k + 1}", _caption("signals", inp, names, onset, t),
                                 plots.signals(t, tab.select(names), names, onset, "signals", inp.units)))
    if faults:
        sec.blocks.append(Figure(f"{_stem(inp)}-faults", _caption("true fault values", inp, faults, onset, t),
                                 plots.signals(t, tab.select(faults), faults, onset, "faults", inp.units)))
    return sec


def residuals(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    names = [c for c in tab.columns if c != "time"]
    thr = options.get("threshold")
    onset = options.get("onset")
    r = tab.select(names)
    sec = Section(f"residuals: {inp.file}", [_about(inp)])
    rows = []
    for j, n in enumerate(names):
        col = np.nan_to_num(r[:, j])
        row = [n, inp.units.get(n, ""), fmt(float(np.abs(col).max())), fmt(float(np.sqrt(np.mean(col ** 2))))]
        if thr is not None:
            over = np.flatnonzero(np.abs(col) > thr)
            row.append(fmt(float(t[over[0]])) if over.size else "never")
        rows.append(row)
    header = ["residual", "unit", "max |r|", "RMS"] + (["first |r| > threshold"] if thr is not None else [])
    sec.blocks.append(Table(header, rows))
    for k, chunk in _chunks(names):
        what = "residuals" + (f" with threshold ±{fmt(thr)} and alarm spans" if thr else "")
        sec.blocks.append(Figure(f"{_stem(inp)}-residuals-{k + 1}", _caption(what, inp, chunk, onset, t),
                                 plots.residuals(t, tab.select(chunk), chunk, thr, onset, units=inp.units)))
    return sec


def table(inp: Input, options: dict) -> Section:
    """Any CSV fdd did not write: a generic time-series section, saying what fdd could not know."""
    t, tab = _time(inp), inp.table
    names = [c for c in tab.columns if c not in ("time", "step")]
    sec = Section(f"time series: {inp.file}", [
        f"'{inp.file}' has no fdd sidecar and its columns are not those of an fdd output, so it is shown as a "
        "generic time series: fdd could not know the signals' units, a fault onset, thresholds or which "
        "columns are residuals. Give the simulation or the spec's outputs in the same report for those."])
    data = tab.select(names)
    rows = [[c, fmt(float(np.nanmin(data[:, j]))), fmt(float(np.nanmean(data[:, j]))),
             fmt(float(np.nanmax(data[:, j]))), str(int(np.isnan(data[:, j]).sum()))]
            for j, c in enumerate(names)]
    axis = "time" if "time" in tab.columns else ("step" if "step" in tab.columns else "row")
    sec.blocks.append(Table(["column", "min", "mean", "max", "empty"], rows,
                            f"{t.size} rows over {axis} {fmt(float(t[0]))} … {fmt(float(t[-1]))}"))
    for k, chunk in _chunks(names):
        sec.blocks.append(Figure(f"{_stem(inp)}-columns-{k + 1}", _caption("columns", inp, chunk, None, t),
                                 plots.signals(t, tab.select(chunk), chunk, None, "columns", inp.units)))
    return sec


def detect(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    t2, spe = tab.column("t2"), tab.column("spe")
    alarm = tab.column("alarm") > 0.5
    t2_lim = float(np.nanmax(tab.column("t2_limit")))
    spe_lim = float(np.nanmax(tab.column("spe_limit")))
    first = np.flatnonzero(alarm)
    evaluated = int(np.isfinite(t2).sum())
    sec = Section(f"PCA monitoring: {inp.file}", [_about(inp)])
    sec.blocks.append(Table(["samples", "evaluated", "alarms", "alarm rate", "first alarm", "T² limit", "SPE limit"],
                            [[str(t.size), str(evaluated), str(int(alarm.sum())),
                              f"{100 * alarm.sum() / max(evaluated, 1):.2f} %",
                              fmt(float(t[first[0]])) if first.size else "none", fmt(t2_lim), fmt(spe_lim)]]))
    sec.blocks.append(Figure(f"{_stem(inp)}-t2-spe", "Hotelling T² and SPE with their control limits (log axis) "
                                                     "and the alarm spans",
                             plots.pca_statistics(t, t2, t2_lim, spe, spe_lim, alarm)))
    return sec


def detect_summary(inp: Input, options: dict) -> Section:
    d = inp.document
    sec = Section(f"PCA detection summary: {inp.file}", [_about(inp)])
    fa = d.get("first_alarm")
    sec.blocks.append(Table(["data", "samples", "alarms", "alarm rate", "T² limit", "SPE limit", "first alarm"],
                            [[str(d.get("data")), fmt(d.get("samples")), fmt(d.get("alarms")),
                              f"{100 * d.get('alarm_rate', 0):.2f} %", fmt(d.get("t2_limit")),
                              fmt(d.get("spe_limit")),
                              "none" if not fa else (f"t = {fmt(fa['time'])}" if fa.get("time") is not None
                                                     else f"sample {fa['sample']}")]]))
    onset = options.get("onset")
    false_alarm = bool(fa) and onset is not None and fa.get("time") is not None and fa["time"] < onset
    if false_alarm:
        sec.blocks.append(f"The first alarm (t = {fmt(fa['time'])}) comes before the known fault onset at "
                          f"t = {fmt(onset)}: it is a false alarm, and the contributions below describe that "
                          "alarm, not the fault.")
    if fa:
        for key, label in (("spe", "SPE"), ("t2", "T²")):
            items = fa["contributions"][key]
            names = [c["variable"] for c in items]
            sec.blocks.append(Table(["variable", "contribution", "RBC"],
                                    [[c["variable"], fmt(c["contribution"]), fmt(c["rbc"])] for c in items],
                                    f"contributions to {label} at the first alarm"
                                    + (" (a false alarm)" if false_alarm else "")))
            sec.blocks.append(Figure(f"{_stem(inp)}-contributions-{key}",
                                     f"reconstruction-based contributions to {label} at the first alarm"
                                     + (", a false alarm before the fault onset" if false_alarm else ""),
                                     plots.contributions(names, np.array([c["rbc"] for c in items]), label)))
    return sec


def _variance_section(title: str, inp: Input, eigenvalues: np.ndarray, components: int, extra: list[list[str]]):
    lam = np.asarray(eigenvalues, dtype=np.float64)
    pct = 100 * lam / lam.sum()
    rows = [[f"{k + 1}{' *' if k < components else ''}", f"{lam[k]:.5g}", f"{pct[k]:.4g}", f"{np.cumsum(pct)[k]:.4f}"]
            for k in range(lam.size)]
    sec = Section(title, [_about(inp)])
    sec.blocks.append(Table(["setting", "value"], extra))
    sec.blocks.append(Table(["PC", "eigenvalue", "variance %", "cumulative %"], rows,
                            "variance per principal component (* retained), as Table 3.1"))
    sec.blocks.append(Figure(f"{_stem(inp)}-variance", "variance per principal component and cumulative variance",
                             plots.variance(lam, components)))
    return sec


def monitor(inp: Input, options: dict) -> Section:
    d = inp.document
    extra = [["columns", ", ".join(d["columns"])], ["lags", str(d["lags"])], ["training rows", str(d["samples"])],
             ["retained components", str(d["components"])], ["confidence", fmt(d["confidence"])],
             ["T² limit", fmt(d["t2_limit"])], ["SPE limit", f"{fmt(d['spe_limit'])} ({d['spe_limit_method']})"]]
    return _variance_section(f"PCA monitor: {inp.file}", inp, np.array(d["eigenvalues"]), d["components"], extra)


def pca_show(inp: Input, options: dict) -> Section:
    d = inp.document
    extra = [["monitor", str(d.get("monitor"))], ["columns", ", ".join(d.get("columns", []))],
             ["lags", fmt(d.get("lags"))], ["retained components", fmt(d.get("components"))],
             ["T² limit", fmt(d.get("t2_limit"))], ["SPE limit", fmt(d.get("spe_limit"))]]
    lam = np.array([r["eigenvalue"] for r in d["table"]])
    return _variance_section(f"PCA monitor: {inp.file}", inp, lam, int(d.get("components", 0)), extra)


def diagnosis(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    names = [c for c in tab.columns if c != "time" and not c.startswith("alarm.")]
    q = tab.select(names)
    alarms = np.zeros(q.shape, dtype=bool)
    for j, n in enumerate(names):
        if f"alarm.{n}" in tab.columns:
            alarms[:, j] = tab.column(f"alarm.{n}") > 0.5
    thresholds = _thresholds(names, options.get("summaries", []), inp.sidecar)
    rows = []
    for j, n in enumerate(names):
        on = np.flatnonzero(alarms[:, j])
        rows.append([n, fmt(thresholds[j]), fmt(float(q[-1, j]), 3), fmt(float(q[:, j].max()), 3),
                     fmt(float(t[on[0]])) if on.size else ""])
    sec = Section(f"diagnosis: {inp.file}", [_about(inp)])
    sec.blocks.append(Table(["place", "threshold", "final", "peak", "first alarm"], rows))
    for k, chunk in _chunks(names):
        idx = [names.index(c) for c in chunk]
        sec.blocks.append(Figure(f"{_stem(inp)}-places-{k + 1}",
                                 "fault degree of each place with its threshold; shaded: alarm",
                                 plots.places(t, q[:, idx], chunk, [thresholds[i] for i in idx], alarms[:, idx])))
    return sec


def _thresholds(names, summaries, meta) -> list[float | None]:
    known: dict[str, float | None] = {}
    for doc in summaries:
        for p in doc.get("places", []):
            known[p["name"]] = p.get("threshold")
    for name, thr in ((meta or {}).get("thresholds") or {}).items():
        known[name] = thr
    return [known.get(n) for n in names]


def diagnosis_summary(inp: Input, options: dict) -> Section:
    d = inp.document
    sec = Section(f"diagnosis summary: {inp.file}", [_about(inp)])
    sec.blocks.append(f"diagnoser '{d.get('diagnoser')}' ({d.get('kind')}, {d.get('form')} form), "
                      f"{d.get('samples')} samples; detector "
                      + (f"fired at t = {fmt(d['detected_at'])}." if d.get("detected_at") is not None
                         else "did not fire."))
    rows = [[str(f["rank"]), f["name"], fmt(f["degree"], 3), fmt(f["peak"], 3), fmt(f["first_time"])]
            for f in d.get("faults", [])]
    sec.blocks.append(Table(["rank", "fault", "degree", "peak", "first isolated"],
                            rows or [["-", "no fault isolated", "", "", ""]], "isolated faults"))
    if not options.get("diagnosis_tables"):  # a diagnosis CSV in the same report has the places table
        sec.blocks.append(Table(["place", "threshold", "final", "peak"],
                                [[p["name"], fmt(p.get("threshold")), fmt(p["final"], 3), fmt(p["peak"], 3)]
                                 for p in d.get("places", [])], "places"))
    return sec


def des_run(inp: Input, options: dict) -> Section:
    from ..des.observability import fuzzy_observability

    tab = inp.table
    step = tab.column("step") if "step" in tab.columns else np.arange(tab.data.shape[0], dtype=np.float64)
    names = [c for c in tab.columns if c not in ("step", "time")]
    q = tab.select(names)
    fo = None
    if len(names) >= 2 and np.all((q >= 0) & (q <= 1)):
        fo = fuzzy_observability(q, options.get("composition", "max-min"))
    sec = Section(f"discrete-event state evolution: {inp.file}", [_about(inp)])
    shown = range(q.shape[0]) if q.shape[0] <= 9 else [*range(6), *range(q.shape[0] - 3, q.shape[0])]  # first, last
    sec.blocks.append(Table(["step", *names, *(["FO"] if fo is not None else [])],
                            [[fmt(step[k]), *(fmt(v, 3) for v in q[k]), *([fmt(fo[k], 3)] if fo is not None else [])]
                             for k in shown], "states (first and last steps)"))
    sec.blocks.append(Figure(f"{_stem(inp)}-states", "membership of every place per step"
                             + (" and the fuzzy observability (eq. 4-31)" if fo is not None else ""),
                             plots.state_evolution(step, q, names, fo)))
    return sec


def observability(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    fo = tab.column("fo")
    ok = np.isfinite(fo)
    sec = Section(f"fuzzy observability: {inp.file}", [_about(inp)])
    sec.blocks.append(Table(["rows", "min", "mean", "max", "undefined"],
                            [[str(fo.size), *(fmt(float(f(fo[ok])) if ok.any() else None)
                                              for f in (np.min, np.mean, np.max)), str(int((~ok).sum()))]]))
    sec.blocks.append(Figure(f"{_stem(inp)}-fo", "fuzzy observability degree over time (eq. 4-31)",
                             plots.signals(t, fo[:, None], ["FO"], None, "fuzzy observability")))
    return sec


def evaluation(inp: Input, options: dict) -> Section:
    t, tab = _time(inp), inp.table
    names = [c for c in tab.columns if c != "time"]
    sec = Section(f"rule-base evaluation: {inp.file}", [_about(inp)])
    sec.blocks.append(Table(["column", "min", "mean", "max"],
                            [[c, fmt(float(tab.column(c).min())), fmt(float(tab.column(c).mean())),
                              fmt(float(tab.column(c).max()))] for c in names]))
    for k, chunk in _chunks(names):
        sec.blocks.append(Figure(f"{_stem(inp)}-columns-{k + 1}", "input and output variables per row",
                                 plots.signals(t, tab.select(chunk), chunk, None, "evaluation")))
    return sec


def estimation(inp: Input, options: dict) -> Section:
    d = inp.document
    items = sorted(d.get("faults", []), key=lambda f: f["name"])
    truth = options.get("created", {})
    names = [f["name"] for f in items]
    estimated = np.array([float(f["estimate"]) for f in items])
    created = np.array([truth.get(n, np.nan) for n in names], dtype=np.float64)
    sec = Section(f"fault estimation ({d.get('method')}): {inp.file}", [_about(inp)])
    sec.blocks.append(f"plant '{d.get('plant')}'; the optimiser "
                      + ("converged" if d.get("converged") else "did not converge") + f" (cost {fmt(d.get('cost'))}).")
    rows = [[n, fmt(c), fmt(e), f.get("unit", ""), str(f.get("rank", "")),
             "" if f.get("interval") is None else f"{fmt(f['interval'][0])} … {fmt(f['interval'][1])}"]
            for n, c, e, f in zip(names, created, estimated, items)]
    sec.blocks.append(Table(["fault", "created", "estimated", "unit", "rank", "interval"], rows,
                            "created values from a simulation given in the same report" if truth else ""))
    if items:
        sec.blocks.append(Figure(f"{_stem(inp)}-estimates", "created versus estimated fault values",
                                 plots.fault_bars(names, np.nan_to_num(created), estimated)))
    return sec


BUILDERS = {
    "simulation": simulation, "residuals": residuals, "detect": detect, "detect-summary": detect_summary,
    "monitor": monitor, "pca-show": pca_show, "diagnosis": diagnosis, "diagnosis-summary": diagnosis_summary,
    "des-run": des_run, "observability": observability, "evaluation": evaluation, "estimation": estimation,
    "table": table, "plant": plant_structure,
}


def verdict_section(v) -> Section:
    """The report's first section: the answer (faults, when, how sure, against the truth) and its warnings."""
    sec = Section("verdict", [v.headline], anchor="verdict", lead=True)
    if v.findings:
        judged = any(f.truth is not None for f in v.findings)
        header = ["fault", "fdd", "evidence"] + (["against the simulation", "simulated"] if judged else [])
        rows = []
        for f in v.findings:
            row = [f.fault, f.what, f.detail]
            if judged:
                row += [{"matches": "matches the simulated fault", "missed": "missed",
                         "false": "false: not simulated"}.get(f.truth or "", "not compared"), f.truth_detail]
            rows.append(row)
        sec.blocks.append(Table(header, rows))
    if v.rule_bases:
        same = len({(r.type, r.semantics) for r in v.rule_bases}) == 1  # then the headline says it
        rows, last = [], None
        for r in v.rule_bases:
            rows.append([r.file if r.file != last else "", r.system, *([] if same else [f"{r.type}, {r.semantics}"]),
                         _short(r.input_names), _short(r.output_names),
                         "do not resolve" if r.rules is None else str(r.rules)])
            last = r.file
        sec.blocks.append(Table(["rule base", "system", *([] if same else ["type, semantics"]), "inputs", "outputs",
                                 "rules"], rows, "rule bases (units and ranges in their sections)"))
    sec.blocks += [Caveat(w) for w in v.warnings] + v.notes + [Links(text + ":", to) for text, to in v.links]
    if v.rule_bases and not v.links:
        sec.blocks.append(Links("their sections:", [(f"{r.system} ({Path(r.file).name})", r.anchor)
                                                    for r in v.rule_bases]))
    return sec


def _short(names: list[str], most: int = 6) -> str:
    """Variable names as one cell; a long list as its first and last names and the count."""
    if len(names) <= most:
        return ", ".join(names)
    return f"{names[0]} … {names[-1]} ({len(names)})"


def _place_faults(inputs: list[Input]) -> tuple[dict[str, list[str]], dict[str, str]]:
    """Diagnoser place -> the plant faults it stands for, and place -> the verdict of a place that answers
    with an ambiguity group (:func:`fddcli.diagnose.build.group_reading`), from the diagnoser spec a
    diagnosis sidecar names."""
    from ..diagnose.build import group_reading
    from ..errors import FddError
    from ..spec.document import load_spec

    out: dict[str, list[str]] = {}
    readings: dict[str, str] = {}
    for inp in inputs:
        spec = (inp.sidecar or {}).get("spec") if inp.kind == "diagnosis" else None
        if not spec or not Path(spec).is_file():
            continue
        try:
            loaded = load_spec(spec, ("diagnoser",))
        except FddError:
            continue  # a rule spec run as a diagnoser declares no places
        out.update({p.name: list(p.faults) for p in loaded.model.places if p.faults})
        readings.update({p.name: group_reading(p.name, p.faults, p.description) for p in loaded.model.places
                         if group_reading(p.name, p.faults, p.description)})
    return out, readings


def build_report(inputs: list[Input], options: dict, title: str = "fdd report"):
    """A :class:`~fddcli.report.document.Report`: the verdict first, then one section per input, in order."""
    from .document import Report
    from .verdict import assess

    opts = dict(options)
    opts["summaries"] = [i.document for i in inputs if i.kind == "diagnosis-summary"]
    opts["diagnosis_tables"] = any(i.kind == "diagnosis" for i in inputs)
    opts["created"] = {c[len("fault."):]: float(i.table.column(c)[-1]) for i in inputs if i.kind == "simulation"
                       for c in i.table.columns if c.startswith("fault.")}
    onsets = [fault_onset(_time(i), i.table.select([c for c in i.table.columns if c.startswith("fault.")]))
              for i in inputs if i.kind == "simulation"]
    opts["onset"] = min((o for o in onsets if o is not None), default=None)
    from .rule_sections import rule_sections

    shown = {id(i): rule_sections(i) for i in inputs if i.kind == "rules"}  # before the verdict: it has their warnings
    views = [view for pairs in shown.values() for _, view in pairs]
    place_faults, readings = _place_faults(inputs)
    sections = [verdict_section(assess(inputs, place_faults, views, readings))]
    for i in inputs:
        sections += [sec for sec, _ in shown[id(i)]] if i.kind == "rules" else [BUILDERS[i.kind](i, opts)]
    return Report(title, [f"{len(inputs)} input{'s' if len(inputs) != 1 else ''}: "
                          + ", ".join(f"'{i.file}' ({i.kind})" for i in inputs)], sections)
