"""``pinarm simulate``'s console summary of what happened, per joint: a step's settling time and
overshoot, a sine's tracking RMS after its transient, any task's peak torque; the tables are
aligned columns of numbers at the precision they are worth."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, SupportsFloat

from pinarm.cli._shared import default_of
from pinarm.metrics import step_info

ROUND_OFF = 5e-3
"""A percentage below this prints as 0: a zero overshoot computed in floating point
(9.6e-13 %) is zero."""


def number(
    value: SupportsFloat | None, digits: int = 4, *, zero_below: float = 0.0, missing: str = "-"
) -> str:
    """``value`` to ``digits`` significant digits; ``missing`` for None or NaN; 0 for
    ``|value| < zero_below`` (round-off)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return missing
    x = float(value)
    if abs(x) < zero_below or x == 0:
        return "0"
    return f"{x:.{digits}g}"


def print_table(names: Sequence[str], columns: Mapping[str, Sequence[str]]) -> None:
    """One row per joint under a header row, the columns right-aligned, indented by two spaces."""
    w = max(5, *(len(n) for n in names)) if names else 5
    widths = [max(11, len(head) + 2) for head in columns]
    rows = [("joint", list(columns))]
    for j, name in enumerate(names):
        rows.append((name, [c[j] for c in columns.values()]))
    for first, cells in rows:
        right = "".join(f"{x:>{c}}" for x, c in zip(cells, widths, strict=True))
        print(f"  {first:<{w}}{right}")


def outcome(metrics: Mapping[str, Any]) -> tuple[str, dict[str, list[str]]]:
    """What the run did, as a heading and columns of text per joint.

    A step (``step_info`` in ``metrics``): settling time (``never`` when it never settles) and
    overshoot; otherwise the tracking error's RMS and maximum after the transient (over the whole
    run when it is not longer); peak |τ| always.
    """
    names = metrics["joints"]
    n = len(names)
    none = [None] * n
    columns: dict[str, list[str]] = {}
    position, effort = joint_units(metrics, n)
    one = len(set(position)) <= 1 and len(set(effort)) <= 1  # else each row says its units
    e_unit, tau_unit = (f" [{position[0]}]", f" [{effort[0]}]") if one and n else ("", "")
    if not one:
        columns["units"] = [f"{p}, {f}" for p, f in zip(position, effort, strict=True)]
    infos = metrics.get("step_info")
    if infos is not None:
        band = 100 * default_of(step_info, "settling_band")
        heading = f"step response (settled: within {band:g} % of the step for good):"
        settling = [None if i is None else i["settling_time"] for i in infos]
        moved = [i is not None for i in infos]
        columns["settling [s]"] = [
            number(x, 3, missing="never" if m else "-")
            for x, m in zip(settling, moved, strict=True)
        ]
        overshoot = [None if i is None else i["overshoot"] for i in infos]
        columns["overshoot [%]"] = [number(x, 3, zero_below=ROUND_OFF) for x in overshoot]
    else:
        after = metrics.get("tracking_after_transient")
        track = after or metrics.get("tracking") or {}
        when = f"after the {after['after']:g} s transient" if after else "over the whole run"
        heading = f"tracking error {when}:"
        columns[f"RMS e{e_unit}"] = [number(x) for x in track.get("rms", none)]
        columns[f"max |e|{e_unit}"] = [number(x) for x in track.get("max", none)]
    columns[f"peak |τ|{tau_unit}"] = [number(x) for x in (metrics["torque"]["peak"] or none)]
    return heading, columns


def joint_units(metrics: Mapping[str, Any], n: int) -> tuple[list[str], list[str]]:
    """Each joint's position and effort unit from ``metrics.json``'s ``units`` (rad and N·m
    where it does not say)."""
    joints = (metrics.get("units") or {}).get("joints") or {}
    position = list(joints.get("position") or ["rad"] * n)
    effort = [u.replace("*", "·") for u in joints.get("effort") or ["N·m"] * n]
    return position, effort


def print_outcome(metrics: Mapping[str, Any]) -> None:
    """Print :func:`outcome`: its heading, then its table."""
    heading, columns = outcome(metrics)
    print(heading)
    print_table(metrics["joints"], columns)
