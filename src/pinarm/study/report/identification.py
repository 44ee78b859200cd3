"""Experiment G in the report: its table and its paragraph (nothing when G is disabled)."""

from __future__ import annotations

from pinarm.study.identification import CONTROLLERS, LABELS
from pinarm.study.report.blocks import Block, Heading, Paragraph, TableBlock
from pinarm.study.report.table import Table, cells, format_value, per_joint
from pinarm.study.runner import StudyResults


def identification_table(results: StudyResults) -> Table | None:
    """G's table: per controller, RMS error, RMS and peak torque on the true plant."""
    g, c = results.identification, results.config.identification
    if g is None:
        return None
    rows = tuple((LABELS[k], *cells(g.rms[k], g.rms_torque[k], g.peak[k])) for k in CONTROLLERS)
    return Table(
        "identification",
        f"G. Sinusoidal tracking on the true plant after identification, from "
        f"t = {c.window_start:g} s",
        (
            *per_joint("rms_error", "RMS e", "rad"),
            *per_joint("rms_torque", "RMS τ", "N·m"),
            *per_joint("peak_torque", "peak |τ|", "N·m"),
        ),
        rows,
        f"Wrong URDF: masses and inertias ×(1 ± {c.mass_error:g}); true plant: a "
        f"{c.payload:g} kg payload, friction {c.viscous:g} N·m·s/rad and {c.coulomb:g} N·m, "
        f"position noise σ = {c.noise:g} rad; identified from a {c.excitation_duration:g} s "
        "excitation (pinarm.Excitation, pinarm.identify).",
    )


def _g_text(r: StudyResults) -> str:
    g = r.identification
    assert g is not None
    ident = g.identification
    worst = {k: float(max(g.rms[k])) for k in CONTROLLERS}
    return (
        "The controllers' model is a wrong URDF and the plant carries an unknown payload and "
        "friction. An optimised excitation run on the plant, recorded with sensor noise, "
        f"identifies {len(ident.base_parameters)} base parameters ({ident.method}); the "
        "identified model's torque at random states is within "
        f"{100 * g.prediction_error:.2g} % (relative RMS) of the true plant's, the wrong "
        f"URDF's within {100 * g.wrong_error:.2g} %. On the tracking task the worst joint's RMS "
        f"error is {format_value(worst['ctc-wrong'], 'rad')} rad for CTC with the wrong model, "
        f"{format_value(worst['ctc-identified'], 'rad')} rad with the identified model and "
        f"{format_value(worst['smc-wrong'], 'rad')} rad for the SMC on the wrong model; what "
        "is left for the identified CTC is mostly the friction, which CTC does not compensate."
    )


def identification_blocks(r: StudyResults, tables: dict[str, Table]) -> list[Block]:
    """G's section: heading, paragraph and table (empty when G was not run)."""
    if r.identification is None or "identification" not in tables:
        return []
    return [
        Heading(3, "G. Beyond the paper: the model identified, the loop closed"),
        Paragraph(_g_text(r)),
        TableBlock(tables["identification"]),
    ]
