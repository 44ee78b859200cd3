r"""Gain search: CMA-ES over a box of gains, each generation evaluated as one sweep (one batch).

The search runs in the unit cube: each gain ``name`` with bounds (low, high) is
:math:`low\,(high/low)^x` for low > 0 (gains span decades) and :math:`low + x (high - low)`
otherwise, x ∈ [0, 1]. The cost of a rollout is

.. math:: J = f + 10^3 \sum_c \max(0, m_c / b_c - 1),

with f the objective (a metric to minimise, or :math:`\sum_i ((m_i - r_i) / \max(|r_i|, 1))^2` for
target values r_i) and b_c the upper bound of constraint c (``"urdf"``: the URDF's effort limit,
per joint, for ``peak_torque``). A rollout that fails or whose objective is NaN (never settles)
costs :data:`FAILED_COST`. CMA-ES comes from the ``cma`` package (``pinarm[sweep]``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.errors import ConfigurationError
from pinarm.simulation.batch import ReferenceArg
from pinarm.sweep.gains import nominal_gains, with_gains
from pinarm.sweep.metrics import METRICS
from pinarm.sweep.result import SweepResult, require
from pinarm.sweep.run import sweep
from pinarm.sweep.space import split_name

FAILED_COST = 1e9
"""The cost of a rollout that failed or whose objective is NaN."""

PENALTY = 1e3
"""The weight of a relative constraint violation."""

FRONT = ("peak_torque", "chattering")
"""Metrics every search also measures (besides its objective and constraints), for the Pareto
front of the objective against them."""


@dataclass(frozen=True, eq=False)
class SearchResult:
    """What a gain search found.

    Attributes:
        gains: the best rollout's gains, per joint, by name (the controller's keyword arguments).
        metrics: the best rollout's row (parameters and metrics).
        cost: its cost J.
        feasible: whether it meets every constraint.
        history: every rollout evaluated, as one :class:`SweepResult` (``generation`` and
            ``cost`` columns added), e.g. for :meth:`SweepResult.pareto`.
        evaluations: rollouts simulated.
    """

    gains: dict[str, np.ndarray]
    metrics: dict[str, Any]
    cost: float
    feasible: bool
    history: SweepResult
    evaluations: int


def _metric_base(name: str) -> str:
    base, _ = split_name(name)
    if base not in METRICS:
        raise ConfigurationError(f"unknown metric {name!r}; valid metrics: {', '.join(METRICS)}")
    return base


def costs(
    columns: Mapping[str, np.ndarray],
    objective: str | Mapping[str, float],
    constraints: Mapping[str, Any],
    arm: Arm,
) -> tuple[np.ndarray, np.ndarray]:
    """The cost J of every rollout and whether it is feasible (see the module docstring)."""
    if isinstance(objective, str):
        f = np.asarray(columns[objective], dtype=float).copy()
    else:
        f = np.zeros(len(columns["index"]))
        for name, target in objective.items():
            f += ((np.asarray(columns[name], dtype=float) - target) / max(abs(target), 1.0)) ** 2
    violation = np.zeros_like(f)
    for name, bound in constraints.items():
        if isinstance(bound, str):
            if bound != "urdf" or _metric_base(name) != "peak_torque":
                raise ConfigurationError(
                    f"constraints: {name!r} = {bound!r}; only peak_torque may be bounded by "
                    "'urdf' (the URDF's effort limits)"
                )
            limits = arm.effort_limit
            for j in range(arm.nv):
                ratio = np.asarray(columns[f"{name}[{j}]"], dtype=float) / limits[j]
                violation += np.maximum(ratio - 1.0, 0.0)
        else:
            ratio = np.asarray(columns[name], dtype=float) / float(bound)
            violation += np.maximum(ratio - 1.0, 0.0)
    ok = np.asarray(columns["success"], dtype=bool) & np.isfinite(f) & np.isfinite(violation)
    cost = np.where(ok, f + PENALTY * violation, FAILED_COST)
    return cost, ok & (violation == 0.0)


class _Box:
    """The unit cube ↔ gains map of the bounds (log scale where low > 0)."""

    def __init__(self, bounds: Mapping[str, tuple[float, float]]) -> None:
        if not bounds:
            raise ConfigurationError(
                "bounds: give at least one gain to search, e.g. {'k': (1, 100)}"
            )
        self.names = tuple(bounds)
        lo, hi = (np.array([float(bounds[n][i]) for n in self.names]) for i in (0, 1))
        if not (np.isfinite(lo).all() and np.isfinite(hi).all() and (lo < hi).all()):
            bad = next(n for n, a, b in zip(self.names, lo, hi, strict=True) if not a < b)
            raise ConfigurationError(
                f"bounds: {bad!r} has the range {bounds[bad]!r}, empty or inverted; need low < high"
            )
        self.lo, self.hi, self.log = lo, hi, lo > 0

    def value(self, x: np.ndarray) -> np.ndarray:
        """Gains from unit-cube points, shape (B, d)."""
        x = np.clip(x, 0.0, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            logged = self.lo * (self.hi / self.lo) ** x
        return np.where(self.log, logged, self.lo + x * (self.hi - self.lo))

    def unit(self, values: np.ndarray) -> np.ndarray:
        """Unit-cube point of gains, shape (d,)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            logged = np.log(values / self.lo) / np.log(self.hi / self.lo)
        return np.clip(np.where(self.log, logged, (values - self.lo) / (self.hi - self.lo)), 0, 1)


def search_gains(
    arm: Arm,
    controller: Controller,
    reference: ReferenceArg,
    duration: float,
    *,
    q0: npt.ArrayLike,
    bounds: Mapping[str, tuple[float, float]],
    objective: str | Mapping[str, float] = "settling_time",
    constraints: Mapping[str, Any] | None = None,
    population: int = 16,
    generations: int = 20,
    sigma: float = 0.25,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    **options: Any,
) -> SearchResult:
    """Search the gains in ``bounds`` that minimise ``objective`` under ``constraints`` (CMA-ES).

    Args:
        arm, controller, reference, duration, q0: as for :func:`~pinarm.sweep.sweep`; the
            controller's own gains start the search (clipped into the bounds) and fill the
            gains not searched.
        bounds: gain name (``"k"``, or ``"k[0]"`` for one joint) → (low, high).
        objective: a metric column to minimise (``"settling_time"``), or target values by column
            (``{"settling_time[0]": 5.0, "overshoot[0]": 71.0}``) to match.
        constraints: metric column → upper bound, or ``"urdf"`` for ``peak_torque``.
        population: rollouts per generation (one batch).
        generations: CMA-ES iterations.
        sigma: CMA-ES's initial step in the unit cube.
        seed: the search's seed (the same seed gives the same search).
        progress: called with (rollouts evaluated, population × generations) after each chunk.
        options: passed to :func:`~pinarm.sweep.sweep` (``dt``, ``torque_limit``, ``client``, …).

    Returns:
        The :class:`SearchResult`.
    """
    cma = require("cma")
    constraints = dict(constraints or {})
    box = _Box(bounds)
    known = nominal_gains(controller, arm.nv)
    for name in box.names:
        if split_name(name)[0] not in known:
            raise ConfigurationError(
                f"bounds: {name!r} is not a gain of {controller.name}; its gains: "
                f"{', '.join(known)}"
            )
    wanted = [objective] if isinstance(objective, str) else list(objective)
    # peak torque and chattering too: the sweep page draws a search's Pareto front of them
    metric_names = sorted({_metric_base(m) for m in [*wanted, *constraints]} | set(FRONT))
    start = np.array([_start(known, n) for n in box.names])
    es = cma.CMAEvolutionStrategy(
        box.unit(start), sigma,
        {"bounds": [0.0, 1.0], "popsize": int(population), "seed": int(seed) + 1, "verbose": -9},
    )  # fmt: skip
    q_start = np.asarray(q0, dtype=float)
    history: list[dict[str, np.ndarray]] = []
    results: list[SweepResult] = []
    total = int(population) * int(generations)

    def report(done: int, _: int) -> None:
        if progress is not None:
            progress(generation * int(population) + done, total)

    for generation in range(int(generations)):
        x = np.array(es.ask())
        values = box.value(x)
        gains = _gains(known, box.names, values)
        result = sweep(
            arm, controller, reference, duration, q0=np.tile(q_start, (len(x), 1)), gains=gains,
            metrics=metric_names, progress=report, **options,
        )  # fmt: skip
        cost, feasible = costs(result.columns, objective, constraints, arm)
        es.tell(list(x), cost.tolist())
        history.append(
            {"generation": np.full(len(x), generation), "cost": cost, "feasible": feasible}
        )
        results.append(result)
    merged = _merge(results, history)
    cost = np.asarray(merged.columns["cost"])
    best = int(np.argmin(cost))
    row = {k: v[best] for k, v in merged.columns.items()}
    best_gains = {
        name: np.array([row[f"{name}[{j}]"] for j in range(len(value))])
        for name, value in known.items()
    }
    return SearchResult(
        gains=best_gains, metrics=row, cost=float(cost[best]), feasible=bool(row["feasible"]),
        history=merged, evaluations=len(cost),
    )  # fmt: skip


def _start(known: Mapping[str, np.ndarray], name: str) -> float:
    base, joint = split_name(name)
    return float(known[base][0 if joint is None else joint])


def _gains(
    known: Mapping[str, np.ndarray], names: Sequence[str], values: np.ndarray
) -> dict[str, np.ndarray]:
    """Per-rollout gains (B, nv) of every known gain: nominal, with the searched ones set."""
    b = values.shape[0]
    out = {k: np.tile(v, (b, 1)) for k, v in known.items()}
    for i, name in enumerate(names):
        base, joint = split_name(name)
        if joint is None:
            out[base][:] = values[:, i : i + 1]
        else:
            out[base][:, joint] = values[:, i]
    return out


def _merge(
    results: Sequence[SweepResult], extra: Sequence[Mapping[str, np.ndarray]]
) -> SweepResult:
    """The generations' sweeps as one result, rollouts numbered across generations."""
    first = results[0]
    names = [k for k in first.columns if k != "index"]
    columns: dict[str, np.ndarray] = {}
    columns["index"] = np.arange(sum(len(r) for r in results))
    for k in names:
        columns[k] = np.concatenate([np.asarray(r.columns[k]) for r in results])
    for k in extra[0]:
        columns[k] = np.concatenate([e[k] for e in extra])
    return SweepResult(
        columns=columns, params=first.params, metric_names=(*first.metric_names, "cost"),
        elapsed=sum(r.elapsed for r in results), case=first.case,
    )  # fmt: skip


def tuned(controller: Controller, result: SearchResult) -> Controller:
    """``controller`` rebuilt with the gains ``result`` found."""
    return with_gains(controller, result.gains)
