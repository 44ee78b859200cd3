"""A sweep's rollouts watched: which ones to embed, rerun as one batch, drawn by ``record_batch``.

:func:`notable` picks rollouts by rank of a metric (best, median, worst first); :func:`group_of`
reruns them as one :func:`pinarm.simulate_batch` of the sweep's own case (the same numbers as the
sweep's rows) and makes them a :class:`pinarm.viz.group.Group`: ghosts, envelopes and a list
showing each rollout's parameters and metrics.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from pinarm.errors import ConfigurationError
from pinarm.sweep.case import simulate_rows
from pinarm.sweep.summary import label

if TYPE_CHECKING:
    from pinarm.sweep.case import Case
    from pinarm.viz.group import Group


class SweepResult(Protocol):
    """What these functions read of a :class:`pinarm.sweep.SweepResult` (a protocol: the
    result module calls them)."""

    @property
    def columns(self) -> Mapping[str, np.ndarray]: ...

    @property
    def params(self) -> tuple[str, ...]: ...

    @property
    def metric_names(self) -> tuple[str, ...]: ...

    @property
    def case(self) -> Case | None: ...

    def __len__(self) -> int: ...

    def row(self, index: int) -> dict[str, Any]: ...


PRIMARY = ("settling_time", "tracking_rms", "peak_torque")
"""The headline metric of a sweep: the first of these it has."""


def primary_metric(columns: Sequence[str]) -> str:
    """The first of :data:`PRIMARY` among ``columns`` (the sweep's headline metric)."""
    return next((m for m in PRIMARY if m in columns), "peak_torque")


def ranked(result: SweepResult, metric: str) -> np.ndarray:
    """The rollout indices from best to worst by ``metric`` (smaller is better): finite values,
    then +inf (never settled), then the rollouts that failed or have no value."""
    values = np.asarray(result.columns[metric], dtype=float)
    ok = np.asarray(result.columns["success"], dtype=bool)
    key = np.where(ok & ~np.isnan(values), values, np.inf)
    tier = np.where(ok & np.isfinite(values), 0, np.where(ok & ~np.isnan(values), 1, 2))
    order = np.lexsort((key, tier))
    return np.asarray(result.columns["index"])[order]


def notable(result: SweepResult, metric: str | None = None, n: int = 3) -> list[int]:
    """``n`` rollouts spread over the ranks of ``metric``: the best, the median and the worst
    first, then evenly between (default metric: the headline one)."""
    if len(result) == 0 or n <= 0:
        return []
    order = ranked(result, metric or primary_metric(list(result.columns)))
    last = len(order) - 1
    ranks = [0, last // 2, last]
    ranks += [int(r) for r in np.linspace(0, last, max(n, 2)).round()]
    chosen = [int(order[r]) for r in dict.fromkeys(ranks)]
    return list(dict.fromkeys(chosen))[:n]


def rows_of(result: SweepResult, indices: Sequence[int]) -> list[dict[str, Any]]:
    """What a rollout list shows: each rollout's parameters and aggregate metrics, headed with
    their units."""
    names = [*result.params, *(m for m in result.metric_names if "[" not in m)]
    return [{label(k): result.row(i)[k] for k in names if k != "plant"} for i in indices]


def group_of(
    result: SweepResult,
    indices: Sequence[int],
    name: str,
    color: tuple[float, float, float],
) -> Group:
    """Rollouts ``indices`` of ``result`` rerun as one batch, as a ``record_groups`` group."""
    from pinarm.viz.group import Group, rollouts_of

    if result.case is None:
        raise ConfigurationError("record: this result has no case (it was read from files)")
    wanted = [int(i) for i in indices]
    where = {int(k): i for i, k in enumerate(np.asarray(result.columns["index"]))}
    missing = [i for i in wanted if i not in where]
    if missing or not wanted:
        raise ConfigurationError(
            f"record: rollouts {missing[:5] or wanted} are not in this sweep "
            f"({len(result)} rollouts)"
        )
    rows = np.array([where[i] for i in wanted])
    columns = {k: np.asarray(result.columns[k])[rows] for k in result.params}
    batch, _ = simulate_rows(result.case, columns)
    plants = result.case.plants_of(columns)
    every = _renumbered(rollouts_of(batch), wanted)
    return Group(name, color, every, list(range(len(every))), plants, rows_of(result, wanted))


def _renumbered(rollouts: Sequence[Any], numbers: Sequence[int]) -> list[Any]:
    """The rollouts of a rerun batch (numbered 0…b−1) with their numbers in the sweep."""
    return [replace(r, index=int(n)) for r, n in zip(rollouts, numbers, strict=True)]


def record(
    result: SweepResult,
    rollouts: Sequence[int] | None = None,
    *,
    n: int = 3,
    metric: str | None = None,
    fps: float = 30.0,
    speed: float = 1.0,
    title: str | None = None,
) -> Any:
    """The page of :meth:`SweepResult.record <pinarm.sweep.SweepResult.record>`."""
    from pinarm.style import RUN_TINTS
    from pinarm.viz.batch import record_groups

    if result.case is None:
        raise ConfigurationError("record: this result has no case (it was read from files)")
    chosen = list(rollouts) if rollouts is not None else notable(result, metric, n)
    name = result.case.controller.name
    group = group_of(result, chosen, name, RUN_TINTS[0])
    text = title or f"pinarm sweep: {result.case.arm.name}, {name}, {len(chosen)} rollouts"
    return record_groups(result.case.arm, [group], fps=fps, speed=speed, title=text)
