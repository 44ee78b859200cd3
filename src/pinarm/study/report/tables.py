"""The study's numbers as tables and as the metrics.json document."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinarm._version import __version__
from pinarm.controllers.factory import label
from pinarm.metrics import to_jsonable
from pinarm.study import paper
from pinarm.study.analysis.measure import StepFigures
from pinarm.study.report.identification import identification_table
from pinarm.study.report.real_plant import real_plant_table
from pinarm.study.report.table import UNDERSHOOT_SHOWN, Column, Table, cells, per_joint
from pinarm.study.runner import StudyResults

STEP_COLUMNS = (
    *per_joint("settling_time", "settling", "s"),
    *per_joint("overshoot", "overshoot", "%"),
)


def _undershoot_shown(figures: list[StepFigures]) -> bool:
    return any(
        float(np.nanmax(np.asarray(f.undershoot), initial=0.0)) > UNDERSHOOT_SHOWN for f in figures
    )


def _step_columns(undershoot: bool) -> tuple[Column, ...]:
    """Settling and overshoot columns, and undershoot columns when ``undershoot``."""
    extra = per_joint("undershoot", "undershoot (wrong way first)", "%") if undershoot else ()
    return (*STEP_COLUMNS, *extra)


def _step_cells(f: StepFigures, undershoot: bool) -> tuple[float, ...]:
    return cells(f.settling_time, f.overshoot, *((f.undershoot,) if undershoot else ()))


def table2(results: StudyResults) -> dict[str, Any]:
    """Table 2 for metrics.json: ours (the first move of B) and the paper's, in [s] and [%]."""
    steps = results.regulation.steps
    out: dict[str, Any] = {}
    for key in ("pid", "smc"):
        first = steps[key][0]
        out[key] = {
            "settling_time": to_jsonable(first.settling_time),
            "overshoot": to_jsonable(first.overshoot),
        }
    out["paper"] = paper.TABLE2
    return out


def build_tables(results: StudyResults) -> dict[str, Table]:
    """Every table of the report, by key."""
    tables = [
        _gains(results),
        _uncompensated(results),
        _table2(results),
        _regulation(results),
        _tracking(results),
        _chattering(results),
        _robustness(results),
        _fairness(results),
        real_plant_table(results),
        identification_table(results),
    ]
    return {t.key: t for t in tables if t is not None}


def metrics_document(results: StudyResults) -> dict[str, Any]:
    """The content of metrics.json: deterministic for a config (no timings)."""
    return {
        "pinarm_version": __version__,
        "units": {"table2": paper.TABLE2_UNITS},
        "table2": table2(results),
        "tables": {k: t.to_json() for k, t in build_tables(results).items()},
    }


def _gains(results: StudyResults) -> Table:
    g, d = results.gains, results.design
    rows: list[tuple[Any, ...]] = [
        ("PID Kp", "N·m/rad", *g.pid["kp"], *d.pid["kp"]),
        ("PID Ki", "N·m/(rad·s)", *g.pid["ki"], *d.pid["ki"]),
        ("PID Kd", "N·m·s/rad", *g.pid["kd"], *d.pid["kd"]),
        ("SMC Λ", "1/s", *g.smc["lam"], *d.smc["lam"]),
        ("SMC K", "rad/s²", *g.smc["k"], *d.smc["k"]),
        ("SMC Φ", "rad/s", *g.smc["phi"], *d.smc["phi"]),
        ("CTC-PD Kp", "1/s²", *g.ctc["kp"], *d.ctc["kp"]),
        ("CTC-PD Kd", "1/s", *g.ctc["kd"], *d.ctc["kd"]),
        ("torque limit (E2)", "N·m", *g.torque_limit, *d.torque_limit),
        ("J = max M_ii", "kg·m²", *d.inertia, *d.inertia),
        ("max |g_i|", "N·m", *d.max_gravity, *d.max_gravity),
        ("SMC model-error bound F", "rad/s²", *d.uncertainty, *d.uncertainty),
        ("SMC reaching margin η", "rad/s²", *d.margin, *d.margin),
    ]
    return Table(
        "gains",
        "Gains used and what the design rules give",
        (
            Column("unit", "unit"),
            Column("used_1", "used θ1"),
            Column("used_2", "used θ2"),
            Column("rule_1", "rule θ1"),
            Column("rule_2", "rule θ2"),
        ),
        tuple(rows),
        "Units per row (second column); 'used' is what the runs used: the config's value where "
        f"it sets one ({', '.join(g.set_by_config) or 'none here'}), the rule's elsewhere.",
    )


def _uncompensated(results: StudyResults) -> Table:
    a = results.uncompensated
    return Table(
        "uncompensated",
        "A. Uncompensated arm: energy conservation",
        (
            Column("initial_energy", "E(0)", "J"),
            Column("drift", "max |E(t) − E(0)|", "J"),
            Column("exchanged", "potential energy range", "J"),
            Column("relative_drift", "drift / range", ""),
        ),
        (
            (
                "zero torque",
                float(a.energy[0]),
                a.drift,
                a.exchanged,
                a.drift / max(a.exchanged, 1e-300),
            ),
        ),
    )


def _table2(results: StudyResults) -> Table:
    steps = results.regulation.steps
    p = paper.TABLE2
    rows = []
    for kind in steps:
        first = steps[kind][0]
        rows.append((f"{results.label(kind)} (ours)", *cells(first.settling_time, first.overshoot)))
        if kind in p:
            name = label(kind)
            rows.append((f"{name} (paper)", *cells(p[kind]["settling_time"], p[kind]["overshoot"])))
    pid_model, smc_model = results.predicted["pid"], results.predicted["smc"]
    rows.append(("PID, linear model (prediction)", *cells(*pid_model)))
    rows.append(("SMC, ideal sliding (prediction)", *cells(*smc_model)))
    band = 100 * results.config.metrics.settling_band
    return Table(
        "table2",
        "Table 2. Step response characteristics, ours (rest → pick) next to the paper's",
        STEP_COLUMNS,
        tuple(rows),
        f"Settling: {band:g} % band of the step size; overshoot in percent of the step size. "
        "Predictions: each PID joint as the double integrator J q̈ = τ of the design rule (no "
        "gravity, no coupling); the SMC's exact-model sliding dynamics ṡ = −K sat(s/Φ), "
        "ė = s − Λe (see pinarm.study.analysis.predictions).",
    )


def _regulation(results: StudyResults) -> Table:
    reg = results.regulation
    under = _undershoot_shown([s for per_move in reg.steps.values() for s in per_move])
    rows = []
    for kind, per_move in reg.steps.items():
        peak = np.max(np.abs(reg.runs[kind].tau), axis=0)
        for move, s in zip(reg.moves, per_move, strict=True):
            rows.append(
                (
                    f"{results.label(kind)}, {move.name}",
                    *_step_cells(s, under),
                    *cells(s.rise_time, peak),
                )
            )
    return Table(
        "regulation",
        "B. Pick-and-place regulation by steps: both moves",
        (
            *_step_columns(under),
            *per_joint("rise_time", "rise", "s"),
            *per_joint("peak_torque", "peak |τ|", "N·m"),
        ),
        tuple(rows),
        "Peak torque over the whole run (both moves).",
    )


def _tracking(results: StudyResults) -> Table:
    c = results.tracking
    after = results.config.tracking.transient
    rows = tuple((results.label(k), *cells(c.rms[k], c.max[k], c.rms_all[k])) for k in c.runs)
    return Table(
        "tracking",
        f"C. Sinusoidal tracking: errors after the {after:g} s transient, and over the whole run",
        (
            *per_joint("rms_error", "RMS e", "rad"),
            *per_joint("max_error", "max |e|", "rad"),
            *per_joint("rms_error_all", "RMS e (whole run)", "rad"),
        ),
        rows,
    )


def _chattering(results: StudyResults) -> Table:
    d = results.chattering
    c = results.config.chattering
    rows = tuple(
        (label("smc", n), *cells(d.variation[n], d.hf_share[n], d.rms[n], d.peak[n]))
        for n in d.runs
    )
    return Table(
        "chattering",
        f"D. Chattering index from t = {c.window_start:g} s, control period {1e3 * c.control_dt:g} ms",
        (
            *per_joint("total_variation", "TV(τ)/s", "N·m/s"),
            *per_joint("high_frequency_share", f"power > {c.cutoff:g} Hz", ""),
            *per_joint("rms_error", "RMS e", "rad"),
            *per_joint("peak_torque", "peak |τ|", "N·m"),
        ),
        rows,
        "TV(τ)/s: total variation of the torque per second; power share: fraction of the torque's "
        "power (mean removed) above the cut-off frequency.",
    )


def _robustness(results: StudyResults) -> Table:
    r = results.robustness
    c = results.config.robustness
    under = _undershoot_shown(list(r.steps.values()))
    rows = tuple(
        (results.label(k), *_step_cells(r.steps[k], under), *cells(r.max_after[k], r.final[k]))
        for k in r.runs
    )
    return Table(
        "robustness",
        f"E1. Unknown {c.payload:g} kg payload, disturbance {list(c.disturbance)} N·m from "
        f"t = {c.disturbance_time:g} s",
        (
            *_step_columns(under),
            *per_joint("max_error_after", "max |e| after d", "rad"),
            *per_joint("final_error", "final |e|", "rad"),
        ),
        rows,
        "Settling and overshoot measured before the disturbance starts.",
    )


def _fairness(results: StudyResults) -> Table:
    f = results.fairness
    lim = results.gains.torque_limit
    under = _undershoot_shown(list(f.steps.values()))
    rows = tuple(
        (results.label(k), *_step_cells(f.steps[k], under), *cells(f.peak[k], f.saturated[k]))
        for k in f.runs
    )
    return Table(
        "fairness",
        f"E2. Rest → pick under the same torque limit |τ| ≤ {lim[0]:.4g} / {lim[1]:.4g} N·m",
        (
            *_step_columns(under),
            *per_joint("peak_torque", "peak |τ|", "N·m"),
            *per_joint("saturated", "share of time at limit", "-"),
        ),
        rows,
        "Share of time at limit: the fraction of the run during which |τ| is at the limit [-]"
        + (
            "; undershoot: how far the joint first moves away from its target, in percent of "
            "the step."
            if under
            else "."
        ),
    )
