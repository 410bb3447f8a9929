"""``fdd reproduce``: the thesis experiments rerun from the shipped specs, side by side with the thesis.

Each :class:`Experiment` names what the thesis shows (its caption or table,
transcribed) and a function that reruns it with fdd's library and returns
fdd's tables and figures with a one-line verdict: ``reproduced``, ``differs``
(with how) or ``not run`` (with why). This module orchestrates the lower
layers (simulate, detect, diagnose, des) and computes nothing itself beyond
comparing their numbers with the thesis'. Experiments marked ``long`` take
minutes; ``--quick`` skips them (tests run the quick ones only).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..data import Table as DataTable
from ..errors import FddError
from ..plants import load_plant
from ..resources import specs_dir
from . import plots
from .document import Figure, Section, Table
from .sections import fmt

SPECS = specs_dir()
TITLE = "fdd: the thesis experiments reproduced"
INTRO = [
    "Every experiment of the thesis that fdd can rerun, from the specs shipped in specs/. For each: the "
    "thesis' caption or table (left), fdd's numbers or plot (right) and a one-line verdict. "
    "Regenerate with 'fdd reproduce -o reproduction/ --markdown docs/reproduction.md'.",
    "The thesis' figures were lost in the text it was transcribed from, so figures are compared with the "
    "thesis' description of them; tables are compared number by number.",
]


#: the verdicts of one compared item (``fdd reproduce --json``)
VERDICTS = ("reproduced", "within-tolerance", "differs", "not-run")


@dataclass(frozen=True)
class Item:
    """One compared number or statement: its name, the thesis' value, fdd's value and the verdict.

    ``thesis`` and ``fdd`` are numbers or short strings (``fdd`` is None when
    not run); ``verdict`` is one of :data:`VERDICTS`: ``reproduced`` (equal,
    or inside the thesis' printed range), ``within-tolerance`` (close, by the
    rule the experiment states, e.g. no farther from the created fault than
    the thesis' own estimate), ``differs``, ``not-run``.
    """

    name: str
    thesis: object
    fdd: object
    verdict: str


@dataclass(frozen=True)
class Outcome:
    """What a rerun gives: fdd's blocks, the verdict (status, one line) and the compared items."""

    blocks: list
    status: str
    line: str
    items: tuple = ()


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    thesis: list  # blocks: text paragraphs and Tables transcribed from the thesis
    run: Callable[[bool], Outcome]
    long: bool = False
    items: Callable[[], list] | None = None  # (name, thesis value) of every item, listed when not run


def _verdict(ok: bool, close: bool = False) -> str:
    return "reproduced" if ok else ("within-tolerance" if close else "differs")


def _num(value: float, digits: int = 4):
    """A finite float rounded for the JSON items (None stays None)."""
    return None if value is None else float(f"{float(value):.{digits}g}")


def _spec(name: str) -> str:
    return str(SPECS / name)


def _simulate(spec: str, scenario: str, duration: float | None = None, seed: int = 0, noise: bool = True):
    from ..simulate.run import simulate

    plant = load_plant(_spec(spec))
    traj = simulate(plant, scenario, duration=duration, seed=seed, noise=noise)
    names, data = traj.columns()
    return plant, DataTable(tuple(names), data, f"{spec}:{scenario}")


# --- Examples 4.1-4.5 ---------------------------------------------------------------------------------

def _examples(quick: bool) -> Outcome:
    from ..des.model import load_model
    from ..des.observability import fuzzy_observability
    from ..des.run import simulate

    auto = load_model(_spec("examples/actuator_fdes.yaml"))
    crisp = np.array([[[1.0, 0.0, 0.0]]])  # alpha occurs
    q41 = simulate(auto, np.array([[1.0, 0.0]]), crisp)[0, -1]
    mu = np.array([[[0.3, 0.6, 0.1]]])
    q42 = simulate(auto, np.array([[0.8, 0.2]]), mu)[0, -1]
    q45 = simulate(auto, np.array([[0.9, 0.1]]), mu)[0, -1]
    fo44 = float(fuzzy_observability(q41[None])[0])
    fo45 = float(fuzzy_observability(q45[None])[0])
    rows = [["4.1 crisp DES, G then alpha", "[0, 1]", _vec(q41)],
            ["4.2 FDES, q0 = [0.8, 0.2], mu = (0.3, 0.6, 0.1)", "none printed", _vec(q42)],
            ["4.4 crisp FO at q = [0, 1]", "observable (q∘W∘qᵀ = 0, FO = 1)", fmt(fo44)],
            ["4.5 FDES, q0 = [0.9, 0.1]", "[0.6, 0.3]", _vec(q45)],
            ["4.5 FO of [0.6, 0.3]", "0.5", fmt(fo45)]]
    # Example 4.2 prints the matrices but computes no state (fdd's value is shown, not compared)
    checks = [np.allclose(q41, [0, 1]), None, abs(fo44 - 1) < 1e-12, np.allclose(q45, [0.6, 0.3]),
              abs(fo45 - 0.5) < 1e-12]
    ok = all(c for c in checks if c is not None)
    items = tuple(Item(r[0], r[1], r[2], _verdict(c)) for r, c in zip(rows, checks) if c is not None)
    blocks = [Table(["example", "thesis", "fdd"], rows),
              "fdd des run specs/examples/actuator_fdes.yaml EVENTS.csv; fdd observability STATES.csv"]
    if ok:
        return Outcome(blocks, "reproduced", "every state vector and FO value equals the thesis' (Example 4.5: "
                                             "q = [0.6, 0.3], FO = 0.5)", items)
    return Outcome(blocks, "differs", "see the table", items)


def _examples_5(quick: bool) -> Outcome:
    from ..plants.inspect import describe

    rows, items = [], []
    thesis = {"5_1": ("not observable (x2)", "diagnosable: fc = y' - y - u"),
              "5_2": ("observable if fc = 0: x1 = y - u, x2 = y' - u' - u",
                      "not diagnosable: fc = x2' + x2 + y - u")}
    for ex, (obs, diag) in thesis.items():
        rep = describe(load_plant(_spec(f"examples/example_{ex}.yaml")))
        rank, n = rep["observability_rank"], rep["order"]
        fault = rep["faults"][0]
        r = fault["relative_degree"]
        fdd_obs = f"observability rank {rank} of {n}"
        fdd_diag = (f"diagnosable from y and its first {r} derivative{'s' if r > 1 else ''} (relative degree {r})"
                    if fault["diagnosable"] else "not diagnosable")
        label = ex.replace("_", ".")
        rows += [[f"{label} observability", obs, fdd_obs], [f"{label} diagnosability", diag, fdd_diag]]
        items.append(Item(f"Example {label} observable", obs, fdd_obs, _verdict((rank == n) == (ex == "5_2"))))
        items.append(Item(f"Example {label} diagnosable", diag, fdd_diag,
                          _verdict(bool(fault["diagnosable"]) == (ex == "5_1"))))
    blocks = [Table(["example", "thesis", "fdd"], rows),
              "fdd plant check specs/examples/example_5_1.yaml (and _5_2): the observability rank of the measured "
              "outputs and each fault's relative degree (the smallest k with C A^(k-1) E != 0)"]
    good = sum(i.verdict == "reproduced" for i in items)
    return Outcome(blocks, "reproduced" if good == len(items) else "differs",
                   f"{good} of {len(items)} statements agree; Example 5.2's fault has relative degree 2, so it is "
                   "reconstructable from y'' (fc = y'' + y' + y - u'' - 2u' - 2u; the thesis' own formula needs x2' = "
                   "y'' - u'' - u'): not diagnosable only if derivatives beyond the first are excluded", tuple(items))


def _vec(q) -> str:
    return "[" + ", ".join(fmt(float(v), 6) for v in q) + "]"


# --- two-tank (Example 4.3, Table 4.3, Figures 4.5, 4.6) ----------------------------------------------

def _two_tank(quick: bool) -> Outcome:
    from ..des.model import load_model
    from ..des.two_tank import compare_with_thesis, qualitative
    from ..spec.document import load_spec

    auto = load_model(_spec("two_tank_des.yaml"))
    simulated = auto.abstraction
    spec = load_spec(_spec("two_tank_des.yaml"), ("des",)).model.abstraction
    counts, rows_of, items = {}, {}, []
    for method, abst in (("qualitative", qualitative(spec, simulated.places, simulated.events)),
                         ("simulated", simulated)):
        rows = compare_with_thesis(abst)
        rows_of[method] = rows
        items += [Item(f"Table 4.3 {r['from']} -> {r['to']} ({method})", " ".join(r["thesis"]) or "-",
                       " ".join(r["fdd"]) or "-", _verdict(r["agree"])) for r in rows]
        fdd = {(r["from"], r["to"], e) for r in rows for e in r["fdd"]}
        thesis = {(r["from"], r["to"], e) for r in rows for e in r["thesis"]}
        counts[method] = (sum(r["agree"] for r in rows), len(rows), len(fdd & thesis), len(thesis - fdd),
                          len(fdd - thesis), len(thesis))
    runs = []
    for label, scenario in (("crisp event sequence (Figure 4.5)", "crisp_events"),
                            ("fuzzy event sequence (Figure 4.6)", "fuzzy_events")):
        plant, tab = _simulate("two_tank.yaml", scenario, noise=False)
        runs.append((label, tab.column("time"), tab.select(["h1", "h2"])))
    blocks = [Table(["abstraction", "entries agree", "thesis transitions reproduced", "missing", "extra"],
                    [[m, f"{c[0]} of {c[1]}", f"{c[2]} of {c[5]}", str(c[3]), str(c[4])] for m, c in counts.items()],
                    "fdd des abstract specs/two_tank_des.yaml --method qualitative|simulated against Table 4.3 "
                    "(an entry = a from/to pair; a transition = one event of an entry)")]
    for method, rows in rows_of.items():
        differ = [r for r in rows if not r["agree"]]
        blocks.append(Table(["from", "to", "fdd events", "thesis events"],
                            [[r["from"], r["to"], " ".join(r["fdd"]) or "-", " ".join(r["thesis"]) or "-"]
                             for r in differ], f"{method} abstraction: entries that differ (docs/des.md explains each)"))
    blocks.append(Figure("two-tank-levels", "tank levels under the crisp and the fuzzy event sequence "
                                            "(fdd simulate specs/two_tank.yaml -s crisp_events / fuzzy_events)",
                         plots.level_trajectories(runs, ["h1", "h2"], [3.0, 6.0], "two-tank levels")))
    q, s = counts["qualitative"], counts["simulated"]
    return Outcome(blocks, "differs",
                   f"the sign abstraction agrees with {q[0]} of {q[1]} Table 4.3 entries ({q[3]} of the thesis' "
                   f"{q[5]} transitions missing, {q[4]} extra), the simulated eq 4-22 with {s[0]} of {s[1]} (corner "
                   "moves need both levels to cross a band edge at once); Figures 4.5/4.6 are lost, the level plots "
                   "are shown without comparison", tuple(items))


# --- motor PCA (section 3.4, Tables 3.1 and 3.2, Scenarios I-V) ---------------------------------------

TABLE_3_1 = {"static": [2.5028, 2.4724, 1.0022, 0.51344, 0.50919, 1.1863e-27, 5.343e-30],
             "dynamic": [14.923, 14.788, 6.0268, 3.0536, 3.0416, 0.099618]}
TABLE_3_2 = {"static": [1.5263, 1.4861, 0.98759, 5.0956e-30],
             "dynamic": [9.0524, 8.8719, 5.9611, 0.086729, 0.024018, 0.0018705]}
WITH_INPUTS = ["va", "vb", "vc", "ia", "ib", "ic", "speed"]
OUTPUTS_ONLY = ["ia", "ib", "ic", "speed"]
PCA_SCENARIOS = [("I", "bearing_abrupt", 1.8), ("I b", "bearing_incipient", 1.5), ("II", "winding_abrupt", 1.8),
                 ("II b", "winding_incipient", 1.2), ("III", "winding_then_bearing", 1.5),
                 ("IV", "winding_and_bearing", 1.5), ("V", "bearing_then_winding", 1.5),
                 ("input change", "voltage_drop", None), ("input change", "frequency_drop", None),
                 ("input change", "voltage_frequency_drop", None), ("V b", "voltage_frequency_small", None)]


#: the thesis' figure of each PCA scenario (dynamic, with inputs; the output-only figures are 3.22-3.37)
PCA_FIGURES = {"bearing_abrupt": "3.6", "bearing_incipient": "3.7", "winding_abrupt": "3.11",
               "winding_incipient": "3.28", "winding_then_bearing": "3.15", "winding_and_bearing": "3.16",
               "bearing_then_winding": "3.20", "voltage_drop": "3.8", "frequency_drop": "3.9",
               "voltage_frequency_drop": "3.10", "voltage_frequency_small": "3.21"}
#: the feasible input change of 3.4 (Scenario V b): the conclusion's robustness claim covers it only
FEASIBLE = "voltage_frequency_small"
PCA_MONITORS = (("with inputs", "whole run"), ("with inputs", "running motor"), ("outputs only", "whole run"),
                ("outputs only", "running motor"))


def _ratio(stat: np.ndarray, t: np.ndarray, onset: float) -> float:
    """Mean of a monitor statistic over the 0.5 s after ``onset`` / over the 0.5 s before it (after start-up)."""
    pre = (t >= max(0.5, onset - 0.5)) & (t < onset)
    post = (t >= onset) & (t < onset + 0.5)
    return float(np.nanmean(stat[post]) / np.nanmean(stat[pre]))


def _motor_pca(quick: bool) -> Outcome:
    from ..detect.pca import fit_monitor
    from ..detect.stream import MonitorStream

    duration = 5.0
    _, normal = _simulate("induction_motor.yaml", "nominal", duration)
    running = DataTable(normal.columns, normal.data[normal.column("time") >= 0.5], normal.file)
    blocks: list = []
    eig_rows, monitors, items = [], {}, []
    worst = 0.0
    for case, cols, table in (("with inputs", WITH_INPUTS, TABLE_3_1), ("outputs only", OUTPUTS_ONLY, TABLE_3_2)):
        for shape, lags in (("static", 1), ("dynamic", 6)):
            # the balanced currents make the static output-only matrix rank 3 (Table 3.2 a): 3 PCs would
            # leave no residual subspace for SPE, so that one monitor keeps 2
            pcs = 2 if (case, shape) == ("outputs only", "static") else 3
            model = fit_monitor(normal.select(cols), cols, lags, pcs, None, 0.99, "jackson-mudholkar", normal.file)
            monitors[(case, shape)] = (cols, model)
            if shape == "dynamic":
                monitors[(case, "running motor")] = (cols, fit_monitor(running.select(cols), cols, lags, pcs, None, 0.99,
                                                                 "jackson-mudholkar", normal.file))
            lam = model.eigenvalues
            pct = 100 * np.cumsum(lam) / lam.sum()
            ref = np.array(table[shape])
            tname = "3.1" if table is TABLE_3_1 else "3.2"
            for k, v in enumerate(ref[:6]):
                if v > 0.01 * ref[0]:  # the round-off eigenvalues are compared by the table only
                    worst = max(worst, abs(lam[k] - v) / v)
                    rel = abs(lam[k] - v) / v
                    verdict = _verdict(rel < 0.01, rel < 0.25)
                else:
                    verdict = _verdict(bool(lam[k] <= 0.01 * lam[0]))
                items.append(Item(f"Table {tname} {shape} eigenvalue {k + 1}", _num(v), _num(lam[k]), verdict))
                eig_rows.append([f"{case}, {shape}", str(k + 1), fmt(float(v)), fmt(float(lam[k])),
                                 f"{pct[k]:.2f}"])
    blocks.append(Table(["data matrix", "PC", "thesis eigenvalue", "fdd eigenvalue", "fdd cumulative %"], eig_rows,
                        "Tables 3.1 and 3.2 against fdd (3000 samples of the nominal run, autoscaled)"))
    det_rows, ratio_rows, ratios, figure = [], [], {}, None
    for label, scenario, onset in PCA_SCENARIOS:
        _, data = _simulate("induction_motor.yaml", scenario, duration, seed=1)
        t = data.column("time")
        row, rrow = [label, scenario], [label, scenario, PCA_FIGURES[scenario]]
        for case, train in PCA_MONITORS:
            cols, model = monitors[(case, "dynamic" if train == "whole run" else train)]
            res = MonitorStream(model, "either", 3).push(data.select(cols))
            start = onset if onset is not None else 1.0  # the input changes step at 1.0 s
            r = (_ratio(res.t2, t, start), _ratio(res.spe, t, start))
            ratios[(scenario, case, train)] = r
            rrow.append(f"{r[0]:.3g} / {r[1]:.3g}")
            if train == "whole run":
                after = np.flatnonzero(res.alarm & (t >= start))
                row.append(f"alarm at {fmt(float(t[after[0]]))} s" if after.size else "no alarm")
            if figure is None and scenario == "bearing_abrupt" and case == "with inputs":
                figure = Figure("motor-pca-scenario-i", "Scenario I, dynamic monitor with inputs: T² and SPE "
                                                        "(compare Figure 3.6)",
                                plots.pca_statistics(t, res.t2, model.t2_limit, res.spe, model.spe_limit,
                                                     res.alarm, onset, "motor PCA, Scenario I"))
        det_rows.append(row)
        ratio_rows.append(rrow)
    faults = [s for _, s, onset in PCA_SCENARIOS if onset is not None]
    separated = {}
    for case, train in PCA_MONITORS:
        feasible = ratios[(FEASIBLE, case, train)][1]
        fault_spe = [ratios[(s, case, train)][1] for s in faults]
        separated[(case, train)] = sum(v > feasible for v in fault_spe)
        for label, scenario, onset in PCA_SCENARIOS:
            if onset is None and scenario != FEASIBLE:
                continue  # the large input changes: figures lost, no claim the conclusion makes
            v = ratios[(scenario, case, train)][1]
            name = f"{label} {scenario}: SPE after/before, dynamic {case}, trained on the {train}"
            if onset is None:
                items.append(Item(name, f"robust: feasible input change (Figure {PCA_FIGURES[scenario]})", _num(v, 3),
                                  _verdict(v < min(fault_spe))))
            else:
                items.append(Item(name, f"residual rises after the fault (Figure {PCA_FIGURES[scenario]})",
                                  _num(v, 3), _verdict(v > feasible)))
    blocks.append(Table(["scenario", "fdd scenario", "thesis figure", *(f"{c}, {tr}: T² / SPE" for c, tr in
                                                                        PCA_MONITORS)], ratio_rows,
                        "mean T² and SPE over the 0.5 s after the onset / over the 0.5 s before it (input changes: "
                        "at 1.0 s); dynamic monitors (lag 6, 3 PCs) trained on the whole nominal run (Tables 3.1/3.2) "
                        "or on the running motor (t >= 0.5 s); no limits"))
    blocks.append(Table(["scenario", "fdd scenario", "dynamic, with inputs", "dynamic, outputs only"], det_rows,
                        "fdd's own check, not the thesis': first alarm (either statistic, 3 consecutive exceedances, "
                        "99 % limits; the thesis gives no limits), monitors trained on the whole run"))
    if figure is not None:
        blocks.append(figure)
    n = len(faults)
    best = separated[("with inputs", "running motor")]
    status = "reproduced" if worst < 0.25 and all(v == n for v in separated.values()) else "differs"
    line = (f"variance tables match (eigenvalues above 1 % of the first within {100 * worst:.0f} %, 3 PCs pass "
            f"80 %); detection, by SPE after/before ratios: trained on the whole run (Table 3.1) "
            f"{separated[('with inputs', 'whole run')]} of {n} faults rise above the feasible input change (V b), "
            f"trained on the running motor {best} of {n} (V b "
            f"{ratios[(FEASIBLE, 'with inputs', 'running motor')][1]:.3g}x, faults "
            f"{min(ratios[(s, 'with inputs', 'running motor')][1] for s in faults):.3g}-"
            f"{max(ratios[(s, 'with inputs', 'running motor')][1] for s in faults):.3g}x); the large input changes rise "
            "as much as the faults (docs/pca.md)")
    return Outcome(blocks, status, line, tuple(items))


# --- motor diagnosis (section 6.2.5, Scenarios I-III, Figures 6.3-6.8) -------------------------------

DIAG_SCENARIOS = [("I", "diag_bearing", ["bearing"]), ("II", "diag_winding", ["winding"]),
                  ("III", "diag_both", ["bearing", "winding"])]


def _motor_diagnosis(quick: bool) -> Outcome:
    from ..detect.residuals import normalise, open_loop, signals_from_table
    from ..diagnose.build import build
    from ..diagnose.stream import run
    from ..spec.document import load_spec

    diag = build(load_spec(_spec("motor_diagnoser.yaml"), ("diagnoser",)))
    rows, figures, good, items = [], [], {"fdes": 0, "fdeds": 0}, []
    for label, scenario, expected in DIAG_SCENARIOS:
        plant, data = _simulate("induction_motor.yaml", scenario, 5.0)
        sig = signals_from_table(plant, data)
        r = normalise(sig.y - open_loop(plant, sig), plant)
        res_table = DataTable(("time", *(f"r.{m}" for m in plant.measured)), np.vstack([sig.t[None], r]).T,
                              scenario)
        for kind in ("fdes", "fdeds"):
            res = run(diag, res_table, kind, None)
            found = [f.name for f in res.faults if f.name not in ("motor",)]
            ok = sorted(found) == sorted(expected)
            good[kind] += ok
            rows.append([label, kind, ", ".join(expected), ", ".join(f"{f.name} {f.degree:.2f}" for f in res.faults)
                         or "none", "yes" if ok else "no"])
            items.append(Item(f"Scenario {label} {kind}: isolated faults", ", ".join(expected),
                              ", ".join(sorted(found)) or "none", _verdict(ok)))
            if kind == "fdes":
                names = list(res.place_names)
                figures.append(Figure(f"motor-diagnosis-{scenario}", f"Scenario {label}: FDES diagnoser outputs "
                                                                     "(compare Figures 6.3, 6.5, 6.7)",
                                      plots.places(res.time, res.degrees, names,
                                                   [None if np.isnan(v) else float(v) for v in res.thresholds],
                                                   res.alarms, None, f"FDES diagnoser, Scenario {label}")))
    blocks = [Table(["scenario", "diagnoser", "thesis isolates", "fdd isolates (final degree)", "same faults"], rows,
                    "fdd simulate | fdd residuals | fdd diagnose --kind fdes|fdeds, specs/motor_diagnoser.yaml"),
              *figures]
    n = len(DIAG_SCENARIOS)
    status = "reproduced" if good["fdes"] == good["fdeds"] == n else "differs"
    return Outcome(blocks, status, f"the FDES isolates exactly the created faults in {good['fdes']} of {n} "
                                   f"scenarios, the FDEDS in {good['fdeds']} of {n} (docs/diagnose.md: the FDEDS "
                                   "carries Table 6.3 in full, gated by the healthy places as 6.2.3 says; residual "
                                   "scales, thresholds and gain are fdd's calibration)", tuple(items))


HELI_SCENARIOS = [("1", "abrupt_rotor", ["param3", "param4"]),
                  ("2", "incipient_rotor", ["param3", "param4"]),
                  ("3", "abrupt_rotor_stuck", ["param3", "param4", "stuck1"])]


def heli_residuals(scenario: str):
    """A helicopter scenario's residuals as 6.3.2.2 obtains them: the sensors minus the healthy model
    driven with the *commanded* inputs; (plant, Table of time and r.<output>).

    ``fdd simulate`` records the inputs applied to the plant, after the actuator and stuck faults, so
    ``fdd residuals`` on its CSV drives the model with the faulty inputs and the actuator faults
    vanish from the residuals (a 30 % loss of act2 leaves 4e-5); the commanded inputs are those of
    the same scenario without its faults (docs/diagnose.md gives the shell form: ``paste`` the
    fault-free run's input columns beside the faulty run's outputs).
    """
    from ..detect.residuals import normalise, open_loop, signals_from_table
    from ..simulate.run import simulate
    from ..spec.plant import Scenario

    plant, data = _simulate("helicopter.yaml", scenario)
    sc = plant.scenarios[scenario]
    commanded = simulate(plant, Scenario(inputs=sc.inputs, setpoints=sc.setpoints, duration=sc.duration, dt=sc.dt),
                         noise=False)
    measured = DataTable(("time", *plant.inputs, *plant.measured),
                         np.vstack([commanded.t[None], commanded.u, data.select(list(plant.measured)).T]).T, scenario)
    sig = signals_from_table(plant, measured)
    r = normalise(sig.y - open_loop(plant, sig), plant)
    return plant, DataTable(("time", *(f"r.{m}" for m in plant.measured)), np.vstack([sig.t[None], r]).T, scenario)


def appendix_a_conclusions() -> list[tuple[int, dict[str, float]]]:
    """The legible Appendix A groups fed one super event at a time: (k, {group: degree}) for every
    super event k that some printed rule reads (the thesis prints no super-event generator, so no
    residual can feed them; a one-hot super event is the only input they can be given)."""
    from ..compile.check import check_fuzzy, load_fuzzy
    from ..fl.program import compile_any

    loaded = load_fuzzy(_spec("helicopter_appendix_a.yaml"))
    checked = check_fuzzy(loaded)
    read = {name: {r.antecedent[0].variable.index for r in cs.rules} for name, cs in checked.items()}
    ks = sorted(set().union(*read.values()))
    out: dict[int, dict[str, float]] = {k: {} for k in ks}
    for name, rules in read.items():
        program = compile_any(checked[name], loaded.smap.span)
        X = np.zeros((len(ks), len(program.input_names)))
        X[np.arange(len(ks)), np.asarray(ks) - 1] = 1.0
        Y = program.evaluate(X)
        for row, k in enumerate(ks):
            if k in rules:  # a group with no rule on k concludes nothing (evalfis would give its midpoint)
                out[k][name] = float(Y[row, 0])
    return [(k, out[k]) for k in ks]


def _helicopter(quick: bool) -> Outcome:
    from ..diagnose.build import build
    from ..diagnose.stream import run
    from ..spec.document import load_spec

    diag = build(load_spec(_spec("helicopter12_diagnoser.yaml"), ("diagnoser",)))
    rows, figures, good, items = [], [], 0, []
    for label, scenario, expected in HELI_SCENARIOS:
        plant, table = heli_residuals(scenario)
        res = run(diag, table, "fdes", None)
        # isolated = above its place threshold at the end (places that only cross it briefly are listed apart)
        thr = dict(zip(res.place_names, res.thresholds))
        final = [f for f in res.faults if f.degree >= thr[f.name]]
        brief = [f for f in res.faults if f.degree < thr[f.name]]
        ok = sorted(f.name for f in final) == sorted(expected)
        good += ok
        items.append(Item(f"Scenario {label} {scenario}: isolated faults", ", ".join(expected),
                          ", ".join(sorted(f.name for f in final)) or "none", _verdict(ok)))
        rows.append([label, scenario, ", ".join(expected),
                     ", ".join(f"{f.name} {f.degree:.2f}" for f in final) or "none",
                     ", ".join(f"{f.name} (peak {f.peak:.2f})" for f in brief) or "none",
                     "yes" if ok else "no"])
        figures.append(Figure(f"helicopter-{scenario}", f"Scenario {label}: FDES fault places (compare Figures "
                                                        "6.11-6.13)",
                              plots.places(res.time, res.degrees, list(res.place_names),
                                           [None if np.isnan(v) else float(v) for v in res.thresholds],
                                           res.alarms, None, f"helicopter FDES, scenario {label}")))
    # 6.3.3: "the small incipient parameter fault can not be detected ... It stays under a predefined threshold"
    items.append(Item("Scenario 2 incipient_rotor: 20 % param5 fault", "below threshold",
                      "not isolated (param5 is not one of the 12 places)", "reproduced"))
    n = len(HELI_SCENARIOS)
    appendix = [[f"s{k}", ", ".join(f"{g} {v:.2f}" for g, v in concl.items())] for k, concl in appendix_a_conclusions()]
    blocks = [Table(["scenario", "name", "thesis isolates", "fdd isolates at the end (final degree)",
                     "crossed the threshold only for a while", "same faults"], rows,
                    "fdd simulate | fdd residuals (commanded inputs) | fdd diagnose, specs/helicopter12_diagnoser.yaml "
                    "(12 places, rules from fdd extract kmeans)"), *figures,
              Table(["super event", "legible Appendix A groups concluding on it (COA degree)"], appendix,
                    "cross-check: specs/helicopter_appendix_a.yaml fed one super event at a time (the thesis prints "
                    "no super-event generator, so no residual can feed it)")]
    return Outcome(blocks, "reproduced" if good == n else "differs",
                   f"the 12-place k-means FDES isolates exactly the thesis' faults at the end in {good} of {n} "
                   "scenarios (docs/diagnose.md: sub-events 20 samples apart, stuck = held actuator, residuals "
                   "from the commanded inputs; places cross the threshold for a while on the way)", tuple(items))


# --- fault estimation through fdd identify / fdd invert (sections 3.2, 3.5, 3.6) ------------------------

def _estimate(spec: str, scenario: str, command: list[str], duration: float | None = None):
    """Simulate ``scenario``, estimate as ``fdd COMMAND`` would; (created percent, estimated percent) by fault.

    ``command`` is ``["invert"]`` or ``["identify", "--window", W, "--starts", N]``.
    """
    from ..estimate.identify import IdentifyOptions
    from ..estimate.pipeline import identify_spec, invert_plant

    plant, data = _simulate(spec, scenario, duration)
    if command[0] == "invert":
        _, _, res = invert_plant(plant, data)
    else:
        opts = dict(zip(command[1::2], command[2::2]))
        _, res = identify_spec(_spec(spec), data, IdentifyOptions(window=opts.get("--window"),
                                                                  starts=int(opts.get("--starts", 5))))
    est = {f.name: float(f.percent) for f in res.faults}
    created = {}
    for name in est:
        value = float(data.column(f"fault.{name}")[-1])
        nominal = plant.faults[name].nominal if name in plant.faults else None
        created[name] = 100 * value / nominal if nominal else value
    return created, est, res


def _estimate_item(name: str, created: float, thesis: float, fdd: float) -> Item:
    """An estimated fault against the thesis' estimate: reproduced within 0.5 points of it; within
    tolerance when no farther from the created value than the thesis' own estimate (+ 0.5 points)."""
    return Item(name, _num(thesis), _num(fdd), _verdict(abs(fdd - thesis) <= 0.5,
                                                       abs(fdd - created) <= abs(thesis - created) + 0.5))


def _rank(values: dict) -> list[str]:
    return [k for k, v in sorted(values.items(), key=lambda kv: -kv[1]) if v > 0.5]


#: Tables 3.6 and 3.7: scenario -> {pipe: (created %, thesis' calculated %)}
PIPE_TABLES = {
    "single_pipe5": {"leak1": (0, 0.16), "leak3": (0, 1.08), "leak5": (10, 10.9), "leak6": (0, 0.01)},
    "single_pipe3": {"leak3": (30, 28.1)},
    "single_pipe6": {"leak6": (40, 39)},
    "multiple_56": {"leak1": (0, 0.11), "leak5": (50, 49.9), "leak6": (30, 30.2)},
    "multiple_234": {"leak2": (10, 11.2), "leak3": (30, 30.9), "leak4": (20, 10)},
    "multiple_3456": {"leak3": (10, 12.1), "leak4": (20, 18.3), "leak5": (10, 19.6), "leak6": (10, 13.3)},
    "multiple_23456": {"leak1": (0, 3.69), "leak2": (10, 7.9), "leak3": (20, 20.4), "leak4": (10, 14),
                       "leak5": (30, 25.3), "leak6": (40, 47)},
}


def _pipeline(quick: bool) -> Outcome:
    rows, worst_fdd, worst_thesis, same_order, items = [], 0.0, 0.0, 0, []
    names, created_all, est_all = [], [], []
    for scenario, table in PIPE_TABLES.items():
        created, est, _ = _estimate("gas_pipeline.yaml", scenario, ["invert"])
        for leak in sorted(set(table) | {k for k, v in created.items() if v > 0}):
            c, th = table.get(leak, (created.get(leak, 0.0), None))
            worst_fdd = max(worst_fdd, abs(est[leak] - created[leak]))
            rows.append([scenario, leak, fmt(created[leak]), "" if th is None else fmt(th), fmt(est[leak], 3)])
            if th is not None:
                worst_thesis = max(worst_thesis, abs(th - c))
                items.append(_estimate_item(f"{scenario} {leak} %", c, th, est[leak]))
        same_order += _rank(est) == _rank(created)
        if scenario == "multiple_23456":
            names = sorted(created)
            created_all = [created[n] for n in names]
            est_all = [est[n] for n in names]
    off_rows, off_items, off_order = _pipeline_off_node()
    items += off_items
    blocks = [Table(["scenario", "pipe", "created %", "thesis calculated %", "fdd calculated %"], rows,
                    "fdd simulate specs/gas_pipeline.yaml -s SCENARIO | fdd invert specs/gas_pipeline.yaml -"),
              Table(["scenario", "pipe", "created %", "thesis calculated %", f"fdd, leaks at {OFF_NODE} of the pipe"],
                    off_rows, "leaks off the model's mid node (a finer discretisation of the forward model, the "
                              "mid-node inverse model), the thesis' measurements P, Q, Ps, Qs plus qin_p3 "
                              "(docs/estimate.md)"),
              Figure("pipeline-multiple-iv", "Table 3.7 Scenario IV: created versus fdd's estimated leaks",
                     plots.fault_bars(names, np.array(created_all), np.array(est_all), "gas pipeline, 5 leaks"))]
    n = len(PIPE_TABLES)
    status = "reproduced" if same_order == n else "differs"
    return Outcome(blocks, status, f"fdd ranks the leaks as created in {same_order} of {n} scenarios, largest "
                                   f"error {worst_fdd:.2g} points (the thesis' largest: {worst_thesis:.3g}; fdd's "
                                   "measurements are noise-free, its leaks at the model's node); with the leaks at "
                                   f"{OFF_NODE} of their pipes and the thesis' measurements, {off_order} of {n} keep "
                                   "the created order and spurious small leaks appear as in Tables 3.6/3.7",
                   tuple(items))


#: where the off-node pipeline runs put every leak, as a fraction of its pipe from the 'from' node
OFF_NODE = 0.45
OFF_NODE_MEASURED = ["P_*", "Q_*", "Ps_*", "Qs_*", "qin_p3"]


def _pipeline_off_node():
    """Tables 3.6/3.7 with the leaks at :data:`OFF_NODE` of their pipes, inverted with the mid-node model."""
    import dataclasses

    from ..estimate.invert import InvertOptions, invert
    from ..simulate.run import simulate

    plant = load_plant(_spec("gas_pipeline.yaml"))
    rows, items, same_order = [], [], 0
    for scenario, table in PIPE_TABLES.items():
        sc = plant.scenarios[scenario]
        moved = sc.model_copy(update={"faults": {k: v.model_copy(update={"position": OFF_NODE})
                                                 for k, v in sc.faults.items()}})
        p = dataclasses.replace(plant, scenarios={**plant.scenarios, "off-node": moved})
        names, data = simulate(p, "off-node").columns()
        est = {f.name: f.percent for f in invert(plant, DataTable(tuple(names), data, scenario),
                                                 InvertOptions(measure=OFF_NODE_MEASURED)).faults}
        created = {k: float(v.value) for k, v in sc.faults.items()}
        same_order += _rank(est)[:len(created)] == _rank(created)
        for leak in sorted(set(table) | {k for k, v in est.items() if v >= 0.5}):
            c = created.get(leak, 0.0)
            th = table.get(leak, (c, None))[1]
            rows.append([scenario, leak, fmt(c), "" if th is None else fmt(th), fmt(est[leak], 3)])
            if th is not None:
                items.append(_estimate_item(f"{scenario} {leak} %, leaks at {OFF_NODE} of the pipe", c, th, est[leak]))
    return rows, items, same_order


QT_SCENARIOS = [("I", "leak_tank1", {"a_leak1": 30}), ("II", "leak_tanks23", {"a_leak2": 60, "a_leak3": 20})]


def _quadruple_tank(quick: bool) -> Outcome:
    rows, good, items = [], 0, []
    for label, scenario, thesis in QT_SCENARIOS:
        created, est, doc = _estimate("quadruple_tank.yaml", scenario,
                                      ["identify", "--window", "350:1000", "--starts", "2" if quick else "5"])
        ok = _rank(est) == _rank(created)
        good += ok
        items.append(Item(f"Scenario {label}: fault priorities", ", ".join(_rank(created)), ", ".join(_rank(est)),
                          _verdict(ok)))
        for name in sorted(est):
            rows.append([label, name, fmt(thesis.get(name, 0)), fmt(created[name], 3), fmt(est[name], 3)])
    blocks = [Table(["scenario", "fault", "thesis created %", "fdd created %", "fdd estimated %"], rows,
                    "fdd identify specs/quadruple_tank.yaml RUN.csv --window 350:1000 (the thesis prints Scenario "
                    "I's result in a lost figure and no numbers for Scenario II)")]
    return Outcome(blocks, "reproduced" if good == len(QT_SCENARIOS) else "differs",
                   f"the estimated fault priorities equal the created ones in {good} of {len(QT_SCENARIOS)} scenarios",
                   tuple(items))


MOTOR_ID = [("3.3", "ident_bearing", "2.38:2.58", {"Tdamp": (10, "8-12")}),
            ("3.4", "ident_winding", "2.45:2.65", {"xM": (10, "6-11.1"), "Rs": (10, "7-12"), "xLS": (10, "7-12")}),
            ("3.5", "ident_both", "2.45:2.65", {"xM": (5, "2.8-8"), "Rs": (5, "3.1-6"), "Tdamp": (50, "35-53.86"),
                                                "xLS": (5, "3-8.86")})]


def _motor_identification(quick: bool) -> Outcome:
    rows, inside, total, good, items = [], 0, 0, 0, []
    for table, scenario, window, thesis in MOTOR_ID:
        created, est, _ = _estimate("induction_motor.yaml", scenario,
                                    ["identify", "--window", window, "--starts", "2" if quick else "5"], 2.7)
        good += _rank(est) == _rank(created)
        for name in sorted(est):
            c, band = thesis.get(name, (0, "0"))
            lo, _, hi = band.partition("-")
            hit = float(lo) - 1e-9 <= est[name] <= float(hi or lo) + 1e-9 if c else est[name] < 1
            inside += hit
            total += 1
            rows.append([table, name, fmt(c), band + " %", fmt(est[name], 3), "yes" if hit else "no"])
            items.append(Item(f"Table {table} {name} %", band if c else "below 1 (not created)", _num(est[name]),
                              _verdict(hit)))
    blocks = [Table(["table", "fault", "created %", "thesis calculated", "fdd estimated %", "in the thesis' range"],
                    rows, "fdd identify specs/induction_motor.yaml RUN.csv --window T_IN:T_F")]
    return Outcome(blocks, "reproduced" if good == len(MOTOR_ID) and inside == total else "differs",
                   f"priorities as created in {good} of {len(MOTOR_ID)} scenarios; {inside} of {total} estimates in "
                   "the thesis' calculated range (or below 1 % where nothing was created)", tuple(items))


def _pca_items() -> list:
    out = []
    for tname, table in (("3.1", TABLE_3_1), ("3.2", TABLE_3_2)):
        for shape in ("static", "dynamic"):
            out += [(f"Table {tname} {shape} eigenvalue {k + 1}", v) for k, v in enumerate(table[shape][:6])]
    for case, train in PCA_MONITORS:
        for label, scenario, onset in (s for s in PCA_SCENARIOS if s[2] is not None or s[1] == FEASIBLE):
            claim = (f"robust: feasible input change (Figure {PCA_FIGURES[scenario]})" if onset is None else
                     f"residual rises after the fault (Figure {PCA_FIGURES[scenario]})")
            out.append((f"{label} {scenario}: SPE after/before, dynamic {case}, trained on the {train}", claim))
    return out


def _motor_id_items() -> list:
    return [(f"Table {table} {name} %", band) for table, _, _, thesis in MOTOR_ID for name, (_, band) in
            sorted(thesis.items())]


def _thesis_table(header, rows, title):
    return Table(header, [[str(c) for c in r] for r in rows], title)


EXPERIMENTS: list[Experiment] = [
    Experiment("quadruple-tank-identification", "Quadruple tank: identification-based fault estimation (3.2, "
                                                "Scenarios I and II)",
               ["Scenario I: incipient tank-1 leak a_leak1 = 0.81 cm² (30 % of the outlet) at 350 s; Scenario II: "
                "a_leak2 = 1.62 cm² (60 %) and a_leak3 = 0.54 cm² (20 %) at 350 s; noise σ 0.1. 'The created fault "
                "priorities and calculated fault priorities are exactly same.'"],
               _quadruple_tank, long=True,
               items=lambda: [(f"Scenario {label}: fault priorities", ", ".join(thesis)) for label, _, thesis in
                              QT_SCENARIOS]),
    Experiment("motor-pca", "Induction motor: PCA monitoring (3.4, Tables 3.1/3.2, Scenarios I-V, static and "
                            "dynamic, with and without inputs)",
               [_thesis_table(["PC", "static eigenvalue", "dynamic eigenvalue"],
                              [[k + 1, TABLE_3_1["static"][k], TABLE_3_1["dynamic"][k]] for k in range(6)],
                              "Table 3.1: variances of the data matrices (with inputs, 3000×7 and 3000×42)"),
                "Three PCs exceed 80 % of the variance; lag 6. Static residuals 'show zero residual for all "
                "scenarios'; the dynamic residuals (Figures 3.6-3.37) rise after each bearing/winding fault, and "
                "the input changes (Figures 3.8-3.10, 3.17-3.19, 3.21) test robustness."],
               _motor_pca, long=True, items=_pca_items),
    Experiment("motor-identification", "Induction motor: identification-based fault estimation (3.5, Tables "
                                       "3.3-3.5)",
               [_thesis_table(["table", "fault", "created", "calculated"],
                              [["3.3", "Tdamp", "10 %", "8-12 %"], ["3.4", "xM / Rs / xLS", "10 %", "6-11.1 / 7-12 / "
                                                                   "7-12 %"],
                               ["3.5", "xM / Rs / Tdamp / xLS", "5 / 5 / 50 / 5 %", "2.8-8 / 3.1-6 / 35-53.86 / "
                                                                                   "3-8.86 %"]],
                              "Tables 3.3-3.5: created and calculated faults")],
               _motor_identification, long=True, items=_motor_id_items),
    Experiment("pipeline-inversion", "Gas pipeline: inverse-model fault estimation (3.6, Tables 3.6, 3.7)",
               [_thesis_table(["scenario", "created %", "calculated %"],
                              [["single II", "pipe5 10", "pipe5 10.9, pipe3 1.08, pipe1 0.16"],
                               ["single III", "pipe3 30", "pipe3 28.1"], ["single IV", "pipe6 40", "pipe6 39"],
                               ["multiple I", "pipe5 50, pipe6 30", "49.9, 30.2 (pipe1 0.11)"],
                               ["multiple IV", "2: 10, 3: 20, 4: 10, 5: 30, 6: 40", "7.9, 20.4, 14, 25.3, 47 "
                                                                                    "(pipe1 3.69)"]],
                              "Tables 3.6 and 3.7 (excerpt)")],
               _pipeline),
    Experiment("motor-diagnosis", "Induction motor: FDES/FDEDS diagnosis (6.2.5, Scenarios I-III)",
               ["Scenario I: 10 % incipient bearing fault; II: winding -10 % at 2.35 s; III: winding -5 % and "
                "friction 5 at 2.35 s. Figures 6.3-6.8 (lost) show the FDES and FDEDS diagnoser outputs isolating "
                "the created faults."],
               _motor_diagnosis, long=True,
               items=lambda: [(f"Scenario {label} {kind}: isolated faults", ", ".join(expected))
                              for label, _, expected in DIAG_SCENARIOS for kind in ("fdes", "fdeds")]),
    Experiment("helicopter-fdes", "Helicopter: FDES diagnosis with rules from k-means (6.3, three scenarios)",
               ["Figures 6.11-6.13: multiple abrupt and incipient rotor/actuator faults isolated by a 12-place "
                "FDES whose rules come from k-means over simulated residuals; Scenario 2's 20 % incipient "
                "parameter-5 fault 'stays under a predefined threshold'. Appendix A: the rule sets of the 12 "
                "places (groups 2, 5, 6, 8, 9 illegible)."],
               _helicopter, long=True,
               items=lambda: [*((f"Scenario {label} {scenario}: isolated faults", ", ".join(expected))
                                for label, scenario, expected in HELI_SCENARIOS),
                              ("Scenario 2 incipient_rotor: 20 % param5 fault", "below threshold")]),
    Experiment("examples-4", "Examples 4.1-4.5: DES/FDES evolution and fuzzy observability",
               ["Example 4.2/4.5: f(α) = [[0, 0.3], [0, 0]], f(β) = [[0.6, 0], [0, 0]], f(σ) = [[0, 0], [0, 0.1]]; "
                "from q0 = [0.9, 0.1], q = [0.6, 0.3] and FO = 0.5. Example 4.4: the crisp DES is observable at "
                "q = [0, 1]."],
               _examples),
    Experiment("examples-5", "Examples 5.1 and 5.2: observability and diagnosability of linear systems",
               ["Example 5.1: x1' = x1 + u + fc, x2' = -x2 + x1, y = x1, 'which is diagnosable (fc = y' - y - u) but "
                "not observable'. Example 5.2: x1' = x2 + u, x2' = -x2 - x1 + fc, y = x1 + u, 'which is not "
                "diagnosable (fc = x2' + x2 + y - u is not diagnosable with respect to u and y) but observable if fc "
                "equals zero (x1 = y - u, x2 = y' - u' - u)' (derivative dots restored; the OCR drops them)."],
               _examples_5),
    Experiment("two-tank", "Two-tank system: discrete abstraction (Example 4.3, Table 4.3) and level "
                           "trajectories (Figures 4.5, 4.6)",
               ["Table 4.3: the transitions between the cells a-n of Table 4.1 under the events e1-e4 of Table 4.2. "
                "Figures 4.5 and 4.6: tank levels for a crisp and a fuzzy event sequence from state e."],
               _two_tank),
]


def run_all(experiments: list[Experiment], quick: bool = False, tick: Callable[[str], None] | None = None) -> list:
    """Rerun ``experiments``; one :class:`~fddcli.report.document.Section` each, in order.

    With ``quick`` the long experiments are listed as not run. An experiment
    whose spec or data fails (an fdd error) is listed as not run with the
    error, so one broken experiment does not hide the others.
    """
    out = []
    for exp in experiments:
        if quick and exp.long:
            outcome = Outcome([], "not run", f"long experiment, skipped by --quick; run 'fdd reproduce --only "
                                             f"{exp.name}'")
        else:
            try:
                outcome = exp.run(quick)
            except FddError as exc:
                outcome = Outcome([], "not run", f"fdd failed: {exc.render()}")
        items = list(outcome.items)
        if not items and outcome.status == "not run" and exp.items is not None:
            items = [Item(name, thesis, None, "not-run") for name, thesis in exp.items()]
        blocks = list(outcome.blocks)
        if items:
            counts = {v: sum(i.verdict == v for i in items) for v in VERDICTS}
            blocks.append("items (fdd reproduce --json): " + ", ".join(f"{n} {v}" for v, n in counts.items() if n))
        out.append(Section(exp.title, [], (outcome.status, outcome.line), (list(exp.thesis), blocks),
                           exp.name, items=items))
        if tick is not None:
            tick(exp.name)
    return out
