"""What a sweep's figures mean, and its summary per controller, counting every rollout.

A sweep's summary (``sweep.html``, ``pinarm sweep``'s printed table, :meth:`SweepResult.summary
<pinarm.sweep.SweepResult.summary>`, notebook 04) says per controller how many rollouts there
were, how many *finished* (reached the end without blowing up) and how many *settled* (every
joint with a step inside the settling band by the end), and gives statistics that count the others:

- a rollout that never settled has settling time +inf, and so has one that failed (it never
  settled either); a median or percentile that falls among them reads
  ``"> 4 s (198 of 200 never settled)"``, the longest settling time the run could show;
- overshoot is undefined for a rollout that never rose to its target (never settled and never
  went beyond it; see :func:`pinarm.sweep.metrics.never_settled`) and for one that failed: the
  statistics are over the others, and say how many were left out and why;
- every other metric is over the finished rollouts, and says how many failed.

:data:`COLUMNS` labels every column with its unit and meaning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pinarm.sweep.metrics import METRICS, SETTLING_BAND

MEANINGS: dict[str, str] = {
    "settling_time": "settling time: from the step until every joint stays within the band",
    "overshoot": "overshoot: how far the response went beyond the target, % of the step",
    "tracking_rms": "RMS tracking error (root mean square of e = q - q_d over the run)",
    "max_error": "largest tracking error: max |e| over the run",
    "peak_torque": "peak torque: largest |tau| over the run",
    "rms_torque": "RMS torque (root mean square of tau over the run)",
    "chattering": "chattering: total variation of tau per second",
    "hf_share": "high-frequency share: part of the torque's variation above 10 Hz (0 to 1)",
    "success": "finished: the rollout reached the end without blowing up",
}
"""The meaning of every metric column, in words a user knows (the aggregate: worst joint)."""

UNITS_SHOWN = {"N*m": "N·m", "N*m/s": "N·m/s", "1": "-"}


def label(name: str, unit: str | None = None) -> str:
    """A column's heading: its meaning's first words and its unit, e.g. ``"peak torque [N·m]"``;
    ``name[j]`` is joint j's. A parameter (not a metric) is its own name."""
    base, _, rest = name.partition("[")
    joint = f", joint {rest.rstrip(']')}" if rest else ""
    if base not in METRICS:
        return name
    words = MEANINGS[base].split(":")[0].split(" (")[0]
    shown = UNITS_SHOWN.get(unit or METRICS[base], unit or METRICS[base])
    return f"{words}{joint} [{shown}]" if shown else f"{words}{joint}"


def describe(name: str) -> str:
    """One line on what a column holds, with its unit (for a table's hover text)."""
    base = name.partition("[")[0]
    if base not in MEANINGS:
        return f"{name}: a parameter of the sweep"
    unit = UNITS_SHOWN.get(METRICS[base], METRICS[base])
    text = MEANINGS[base] + (f" [{unit}]" if unit else "")
    if base == "settling_time":
        text += f"; the band is {100 * SETTLING_BAND:g} % of the step; +inf: never settled"
    if base == "overshoot":
        text += "; empty: never rose to the target"
    return text


@dataclass(frozen=True)
class Statistic:
    """The median and 95th percentile of one metric over one controller's rollouts.

    Attributes:
        name: the metric.
        median, p95: the values [unit of the metric], +inf when the rank falls among rollouts
            that never settled; NaN when no rollout counts.
        counted: the rollouts the statistic is over (never-settled ones included as +inf).
        left_out: how many rollouts are not counted, and ``why`` in words.
        infinite: how many counted rollouts are +inf (never settled).
        horizon: the longest value the run could show (settling: the time from the step to the
            end) [s], or ``None``.
        failed: of the ``infinite`` ones, how many failed (blew up) rather than ran on unsettled.
    """

    name: str
    median: float
    p95: float
    counted: int
    left_out: int = 0
    why: str = ""
    infinite: int = 0
    horizon: float | None = None
    failed: int = 0

    def text(self, value: float) -> str:
        """``value`` as the summary prints it: ``"> 4 s"`` for +inf, ``"—"`` for NaN."""
        unit = UNITS_SHOWN.get(METRICS.get(self.name, ""), METRICS.get(self.name, ""))
        unit = "" if unit in ("", "-") else (" %" if unit == "%" else f" {unit}")
        if math.isnan(value):
            return "—"
        if math.isinf(value):
            return f"> {self.horizon:.3g}{unit}" if self.horizon is not None else "∞ (never)"
        return f"{value:.3g}{unit}"

    def note(self) -> str:
        """What the figures leave out or count as never settled, e.g. ``"198 of 200 never
        settled"``; empty when every rollout counts with a finite value."""
        parts = []
        if self.infinite:
            failed = f", {self.failed} of them failed" if self.failed else ""
            parts.append(f"{self.infinite} of {self.counted} never settled{failed}")
        if self.left_out:
            parts.append(f"{self.left_out} left out: {self.why}")
        return "; ".join(parts)

    def cell(self) -> str:
        """``"median 1.2 s, p95 > 4 s (198 of 200 never settled)"``."""
        note = self.note()
        text = f"median {self.text(self.median)}, p95 {self.text(self.p95)}"
        return f"{text} ({note})" if note else text


@dataclass(frozen=True)
class GroupSummary:
    """One controller's rollouts, counted.

    Attributes:
        group: the controller (its label).
        rollouts: how many rollouts it ran.
        finished: how many reached the end without blowing up.
        settled: how many settled within the band (``None`` without a step reference).
        stats: per metric, its :class:`Statistic`.
    """

    group: str
    rollouts: int
    finished: int
    settled: int | None
    stats: tuple[Statistic, ...]

    def line(self) -> str:
        """The counts in one line: ``"200 rollouts: 200 finished, 2 settled (within 2 %)"``."""
        text = f"{self.rollouts} rollouts: {self.finished} finished"
        if self.settled is not None:
            text += f", {self.settled} settled within the {100 * SETTLING_BAND:g} % band"
        return text


def _quantile(sorted_values: np.ndarray, q: float) -> float:
    """The ``q``-quantile of sorted values with no interpolation (the smallest value with at
    least ``q`` of the values at or below it, numpy's ``inverted_cdf``), so +inf is a rank."""
    n = sorted_values.size
    if n == 0:
        return math.nan
    return float(sorted_values[max(0, math.ceil(q * n) - 1)])


def summarize(
    columns: Mapping[str, np.ndarray],
    *,
    group: str = "",
    horizon: float | None = None,
    metrics: Sequence[str] | None = None,
) -> GroupSummary:
    """Count one controller's rollouts and summarise every metric (see the module docstring).

    Args:
        columns: the sweep's columns (``success`` and the metric columns), one value per rollout.
        group: the controller's label.
        horizon: the time from the step to the end of the run [s]: what ``"> …"`` shows.
        metrics: the aggregate metrics to summarise; default every one of :data:`METRICS`
            present.
    """
    ok = np.asarray(columns["success"], dtype=bool)
    n = int(ok.size)
    names = [m for m in (metrics or METRICS) if m in columns and m != "success"]
    settled: int | None = None
    stats = []
    for name in names:
        values = np.asarray(columns[name], dtype=float)
        if name == "settling_time":
            values = np.where(ok, values, np.inf)  # a failed rollout never settled
            finite = np.isfinite(values)
            settled = int(np.count_nonzero(finite))
            counted = ~np.isnan(values)
            failed = int(np.count_nonzero(~ok))
            why = ""
            left = int(np.count_nonzero(~counted))
            if left:
                why = "no step on any joint"
            kept = np.sort(values[counted])
            stat = Statistic(
                name, _quantile(kept, 0.5), _quantile(kept, 0.95), int(kept.size), left, why,
                int(np.count_nonzero(np.isinf(kept))), horizon, failed,
            )  # fmt: skip
        else:
            counted = ok & ~np.isnan(values)
            never_rose = int(np.count_nonzero(ok & np.isnan(values)))
            failed = int(np.count_nonzero(~ok))
            reasons = []
            if never_rose and name == "overshoot":
                reasons.append(f"{never_rose} never rose to the target")
            elif never_rose:
                reasons.append(f"{never_rose} undefined")
            if failed:
                reasons.append(f"{failed} failed")
            kept = np.sort(values[counted])
            stat = Statistic(
                name, _quantile(kept, 0.5), _quantile(kept, 0.95), int(kept.size),
                n - int(kept.size), ", ".join(reasons), int(np.count_nonzero(np.isinf(kept))),
            )  # fmt: skip
        stats.append(stat)
    return GroupSummary(group, n, int(np.count_nonzero(ok)), settled, tuple(stats))


def summary_table(groups: Sequence[GroupSummary]) -> tuple[list[str], list[list[str]]]:
    """The summary as a table: the headings (with units) and one row of text per controller."""
    names = list(dict.fromkeys(s.name for g in groups for s in g.stats))
    has_step = any(g.settled is not None for g in groups)
    head = ["controller", "rollouts", "finished (reached the end)"]
    if has_step:
        head.append(f"settled (within {100 * SETTLING_BAND:g} % by the end)")
    head += [f"{label(m)}: median, p95" for m in names]
    rows = []
    for g in groups:
        row = [g.group, str(g.rollouts), f"{g.finished} of {g.rollouts}"]
        if has_step:
            row.append("—" if g.settled is None else f"{g.settled} of {g.rollouts}")
        by_name = {s.name: s for s in g.stats}
        row += [by_name[m].cell() if m in by_name else "—" for m in names]
        rows.append(row)
    return head, rows


def format_text(groups: Sequence[GroupSummary]) -> str:
    """The summary as plain text, one block per controller (what ``pinarm sweep`` prints)."""
    lines = []
    for g in groups:
        lines.append(f"{g.group}: {g.line()}")
        for s in g.stats:
            lines.append(f"  {label(s.name)}: {s.cell()}")
    return "\n".join(lines)
