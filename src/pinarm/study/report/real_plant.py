"""Experiment F in the report: its table, its paragraph and the friction claim's bullet."""

from __future__ import annotations

import numpy as np

from pinarm.study.real_plant import (
    CONTROLLERS,
    condition_label,
    conditions,
    controller_label,
)
from pinarm.study.report.blocks import Block, Heading, Paragraph, TableBlock
from pinarm.study.report.table import Table, cells, format_value, per_joint
from pinarm.study.runner import StudyResults


def real_plant_table(results: StudyResults) -> Table:
    """F's table: per condition and controller, RMS error, chattering index and peak torque."""
    f, c = results.real_plant, results.config.real_plant
    rows = tuple(
        (
            f"{controller_label(k)}, {condition_label(cond, c.control_dt)}",
            *cells(f.rms[cond][k], f.variation[cond][k], f.hf_share[cond][k], f.peak[cond][k]),
        )
        for cond in conditions(results.config)
        for k in CONTROLLERS
    )
    return Table(
        "real_plant",
        f"F. Sinusoidal tracking with joint friction and measurement delay, from "
        f"t = {c.window_start:g} s, control period {1e3 * c.control_dt:g} ms",
        (
            *per_joint("rms_error", "RMS e", "rad"),
            *per_joint("total_variation", "TV(τ)/s", "N·m/s"),
            *per_joint("high_frequency_share", f"power > {c.cutoff:g} Hz", ""),
            *per_joint("peak_torque", "peak |τ|", "N·m"),
        ),
        rows,
        f"Friction τ_f = −b q̇ − F_c tanh(q̇ / v_s), b = {list(c.viscous)} N·m·s/rad, "
        f"F_c = {list(c.coulomb)} N·m, v_s = {c.v_s:g} rad/s, unknown to every controller; "
        "the delay is on the measured q and q̇ (pinarm.Sensor(delay=d)).",
    )


def _f_text(r: StudyResults) -> str:
    f, c = r.real_plant, r.config.real_plant
    worst = {
        cond: max(float(np.max(f.rms[cond][k])) for k in CONTROLLERS if k != "pid")
        for cond in conditions(r.config)
    }
    text = (
        "Experiment C's sinusoid again, now on a plant with joint friction that no controller "
        "models, and with the controller measuring the state one or more control periods late. "
        "With friction the sliding-mode controllers' worst RMS error is "
        f"{format_value(worst['friction'], 'rad')} rad (ideal plant: "
        f"{format_value(worst['ideal'], 'rad')} rad)"
    )
    if c.delays:
        d = max(c.delays)
        ideal = f.runs["ideal"]["smc-sat"]
        speed = np.sqrt(np.mean(ideal.v[ideal.t >= c.window_start] ** 2, axis=0))
        floor = float(np.max(speed)) * d * c.control_dt
        text += (
            f"; with a delay of {d} period(s) {format_value(worst[f'delay {d}'], 'rad')} rad, "
            "next to what reading the state d·T late alone costs on this motion, "
            f"RMS(q̇)·d·T = {format_value(floor, 'rad')} rad"
        )
    sign_tv = float(np.max(f.variation["friction"]["smc-sign"]))
    bad = [
        f"{controller_label(k)} ({condition_label(cond, c.control_dt)})"
        for cond in conditions(r.config)
        for k in CONTROLLERS
        if (f.verdicts[cond][k].radius or 0.0) >= 1.0
    ]
    return (
        text + ". The sign law's torque total variation under friction reaches "
        f"{format_value(sign_tv, 'N·m/s')} N·m/s; sat and tanh stay smooth, and super-twisting "
        "keeps a continuous torque without a boundary layer. "
        + (
            "The sampled boundary-layer loop stays inside its stability bound (K·T/Φ < "
            "2 sin(π / (2(2d + 1))), see pinarm.metrics.verdict) in every run."
            if not bad
            else f"The sampled loop exceeds its stability bound in: {', '.join(bad)}."
        )
    )


def real_plant_blocks(r: StudyResults, tables: dict[str, Table]) -> list[Block]:
    """F's section: heading, paragraph and table."""
    return [
        Heading(3, "F. Beyond the paper: friction and measurement delay"),
        Paragraph(_f_text(r)),
        TableBlock(tables["real_plant"]),
    ]
