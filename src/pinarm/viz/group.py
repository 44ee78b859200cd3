"""What a batch page (:mod:`pinarm.viz.batch`) shows of its rollouts: the one reader of a
:class:`~pinarm.simulation.BatchResult` (:func:`rollouts_of`), groups of rollouts, and the list."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    from pinarm.simulation.result import BatchResult


@dataclass(frozen=True)
class Rollout:
    """One rollout of a batch, as the page reads it.

    Attributes:
        index: its rollout number in the batch (``BatchResult.indices``).
        t: sample times (N,) [s].
        q, q_ref, e, tau: joint positions, desired positions, errors, torques (N, nv); NaN
            after ``n_valid`` samples for a rollout that failed.
        s: the sliding variable (N, nv), or ``None``.
        success: whether it reached the end.
        n_valid: how many samples are valid.
    """

    index: int
    t: np.ndarray
    q: np.ndarray
    q_ref: np.ndarray
    e: np.ndarray
    tau: np.ndarray
    s: np.ndarray | None
    success: bool
    n_valid: int


def rollouts_of(result: BatchResult) -> list[Rollout]:
    """Every kept rollout of a :class:`~pinarm.simulation.BatchResult`: the one place that reads
    it (``t``, ``q``, ``q_ref``, ``e``, ``tau``, ``s``, ``success``, ``indices``, ``n_valid``)."""
    for name in ("t", "q", "q_ref", "e", "tau", "success", "indices", "n_valid"):
        if not hasattr(result, name):
            raise ConfigurationError(
                f"batch_result: expected a pinarm BatchResult (pinarm.simulate_batch), got "
                f"{type(result).__name__} without .{name}"
            )
    s = getattr(result, "s", None)
    out = []
    for k, b in enumerate(np.asarray(result.indices, dtype=int)):

        def row(name: str, k: int = k) -> np.ndarray:
            return np.asarray(getattr(result, name)[k], dtype=float)

        sk = None if s is None else np.asarray(s[k], dtype=float)
        t = np.asarray(result.t, dtype=float)
        ok, n = bool(result.success[b]), int(result.n_valid[b])
        out.append(Rollout(int(b), t, row("q"), row("q_ref"), row("e"), row("tau"), sk, ok, n))
    return out


@dataclass(frozen=True)
class Group:
    """Rollouts of one controller (or one batch), drawn in one color.

    Attributes:
        label: its name in the legend and the list.
        color: RGB in [0, 1] of its ghosts.
        rollouts: every rollout of the group (the envelopes are over all of them).
        shown: which of them get a ghost (positions in ``rollouts``).
        plants: the plant of each rollout (for its payload), or ``None``.
        rows: what the list shows of each rollout, by column (parameters, metrics).
    """

    label: str
    color: tuple[float, float, float]
    rollouts: Sequence[Rollout]
    shown: Sequence[int]
    plants: Sequence[Arm | None] | None = None
    rows: Sequence[Mapping[str, Any]] | None = None
    units: Mapping[str, str] = field(default_factory=dict)


def rollout_table(groups: Sequence[Group]) -> dict[str, Any]:
    """The rollout list: its columns and, per ghost, its values as text."""
    columns: list[str] = []
    for group in groups:
        for pos in group.shown:
            for k in (group.rows or [{}] * len(group.rollouts))[pos]:
                if k not in columns:
                    columns.append(str(k))
    rows = []
    for group in groups:
        for pos in group.shown:
            row = (group.rows or [{}] * len(group.rollouts))[pos]
            rows.append([group.label, str(group.rollouts[pos].index),
                         *[_text(row.get(c)) for c in columns]])  # fmt: skip
    return {"columns": ["group", "rollout", *columns], "rows": rows}


def _text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, float | np.floating):
        v = float(value)
        return "∞" if np.isinf(v) and v > 0 else ("—" if np.isnan(v) else f"{v:.4g}")
    return str(value)
