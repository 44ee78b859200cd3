"""The :class:`SweepResult`: one row per rollout (parameters + metrics), kept trajectories, files."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.errors import ConfigurationError
from pinarm.simulation import SimulationResult, simulate
from pinarm.sweep.case import Case, Trajectory
from pinarm.sweep.gains import with_gains
from pinarm.sweep.pareto import pareto_mask
from pinarm.sweep.summary import GroupSummary, summarize

if TYPE_CHECKING:
    import pandas as pd

EXTRA = "pip install 'pinarm[sweep]'"
"""What installs the table's and the files' dependencies (pandas, pyarrow)."""


def require(module: str) -> Any:
    """Import an optional dependency of the sweeps, or say which extra installs it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as err:
        raise ConfigurationError(
            f"{module} is needed for sweep tables and files; install it with {EXTRA}"
        ) from err


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The rollouts of a sweep: their parameters and metrics, by column.

    Attributes:
        columns: column name → values, one per rollout in index order: ``index``, the
            parameters (:attr:`params`), the metrics (:attr:`metric_names`), ``message``.
        params: the parameter columns.
        metric_names: the metric columns (aggregates and ``name[j]`` per joint).
        trajectories: the kept rollouts' trajectories, by index.
        elapsed: wall-clock time of the sweep [s].
        complete: ``False`` if the sweep was interrupted or chunks were lost; the rows of the
            rollouts that did not run are absent.
        lost: one line per chunk that could not be run (e.g. its worker died twice).
        case: the shared setting, for :meth:`rerun` (``None`` once loaded from files).
    """

    columns: Mapping[str, np.ndarray]
    params: tuple[str, ...]
    metric_names: tuple[str, ...]
    trajectories: Mapping[int, Trajectory] = field(default_factory=dict)
    elapsed: float = 0.0
    complete: bool = True
    lost: tuple[str, ...] = ()
    case: Case | None = None

    def __len__(self) -> int:
        return len(self.columns["index"])

    def __repr__(self) -> str:
        return (
            f"SweepResult({self.summary().line()}; {len(self.params)} parameters, "
            f"{self.elapsed:.1f} s{'' if self.complete else ', incomplete'})"
        )

    @property
    def horizon(self) -> float | None:
        """The time from the step to the end of each rollout [s]: the longest settling time a
        rollout can show (``None`` without a step reference, or once read from files)."""
        from pinarm.references.step import Step

        if self.case is None or not isinstance(self.case.reference, Step):
            return None
        return float(self.case.duration - self.case.reference.t0)

    def summary(self, label: str | None = None) -> GroupSummary:
        """Counted: rollouts, how many finished, how many settled, and each metric's median and
        95th percentile counting the rest (never settled = +inf; see :mod:`pinarm.sweep.summary`).
        ``str(result.summary())``-like text: :func:`pinarm.sweep.summary.format_text`.

        Args:
            label: the controller's name in the summary (default the case's controller's).
        """
        name = label if label is not None else (self.case.controller.name if self.case else "")
        return summarize(self.columns, group=name, horizon=self.horizon)

    @property
    def table(self) -> pd.DataFrame:
        """One row per rollout, indexed by rollout: the parameters, the metrics, ``message``."""
        pandas = require("pandas")
        frame = pandas.DataFrame({k: v for k, v in self.columns.items() if k != "index"})
        frame.index = pandas.Index(self.columns["index"], name="rollout")
        return frame

    @property
    def success_rate(self) -> float:
        """The share of rollouts that reached the end (finished) [-]; not that they settled:
        :meth:`summary` counts those."""
        ok = np.asarray(self.columns.get("success", []), dtype=bool)
        return float(ok.mean()) if ok.size else float("nan")

    def best(self, metric: str, *, maximize: bool = False) -> int:
        """The index of the successful rollout with the smallest (or largest) finite ``metric``."""
        values = self._metric(metric)
        ok = np.isfinite(values)
        if not ok.any():
            raise ConfigurationError(f"best: no rollout has a finite {metric!r}")
        pick = np.nanargmax if maximize else np.nanargmin
        return int(self.columns["index"][int(pick(np.where(ok, values, np.nan)))])

    def pareto(self, metrics: Sequence[str]) -> np.ndarray:
        """The indices of the rollouts on the Pareto front of ``metrics`` (all minimised)."""
        values = np.column_stack([self._metric(m) for m in metrics])
        return np.asarray(self.columns["index"])[pareto_mask(values)]

    def row(self, index: int) -> dict[str, Any]:
        """The parameters and metrics of one rollout, by column."""
        where = np.flatnonzero(np.asarray(self.columns["index"]) == index)
        if where.size == 0:
            raise ConfigurationError(f"rollout {index} is not in this sweep (0 to {len(self) - 1})")
        return {k: v[int(where[0])] for k, v in self.columns.items()}

    def rerun(self, index: int) -> SimulationResult:
        """Rollout ``index`` again as one :func:`pinarm.simulate` run (e.g. to plot or animate)."""
        if self.case is None:
            raise ConfigurationError("rerun: this result has no case (it was read from files)")
        c = self.case
        row = self.row(index)
        cols = {k: np.array([row[k]]) for k in self.params}
        gains = {k: c.per_joint(cols, k, v)[0] for k, v in c.nominal_gains.items()}
        plants = c.plants_of(cols)
        return simulate(
            c.arm if plants is None else plants[0], with_gains(c.controller, gains), c.reference,
            c.duration, dt=c.dt, q0=c.arm.configuration(c.per_joint(cols, "q0", c.q0)[0]),
            v0=c.per_joint(cols, "v0", c.v0)[0], integrator=c.integrator,
            control_dt=c.control_dt, torque_limit=c.torque_limit,
        )  # fmt: skip

    def record(
        self,
        rollouts: Sequence[int] | None = None,
        *,
        n: int = 3,
        metric: str | None = None,
        fps: float = 30.0,
        speed: float = 1.0,
        title: str | None = None,
    ) -> Any:
        """Rerun rollouts as one batch and draw them in one page (:func:`pinarm.viz.record_batch`'s
        ghosts, envelopes and list, with each rollout's parameters and metrics).

        Args:
            rollouts: the rollout indices to draw; default ``n`` picked by rank of ``metric``:
                the best, the median and the worst first (:func:`pinarm.sweep.record.notable`).
            n: how many to pick without ``rollouts``.
            metric: the metric that ranks them (default the headline one: settling time, else
                tracking RMS, else peak torque).
            fps, speed, title: as for :func:`pinarm.viz.record_batch`.

        Returns:
            The :class:`pinarm.viz.Recording`; ``.save("rollouts.html")`` writes the page.
        """
        from pinarm.sweep.record import record

        return record(self, rollouts, n=n, metric=metric, fps=fps, speed=speed, title=title)

    def save(self, folder: str | Path) -> dict[str, Path]:
        """Write ``results.parquet`` and ``results.csv`` (and ``trajectories.npz`` if any kept).

        Returns:
            The path of each file written, by name.
        """
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        require("pyarrow")
        table = self.table
        paths = {"results.parquet": out / "results.parquet", "results.csv": out / "results.csv"}
        table.to_parquet(paths["results.parquet"])
        table.to_csv(paths["results.csv"])
        if self.trajectories:
            arrays = {
                f"{i}/{name}": getattr(tr, name)
                for i, tr in self.trajectories.items()
                for name in ("t", "q", "v", "tau", "q_ref", "e")
            }
            paths["trajectories.npz"] = out / "trajectories.npz"
            np.savez_compressed(paths["trajectories.npz"], **arrays)
        return paths

    def _metric(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise ConfigurationError(
                f"unknown column {name!r}; this sweep has {', '.join(self.metric_names)}"
            )
        return np.asarray(self.columns[name], dtype=float)
