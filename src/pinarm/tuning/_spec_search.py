"""The search behind :func:`pinarm.tuning.design.gains_from_spec`: the rule's ω, and the PID's gains.

:class:`SpecSearch` holds one spec on one arm and one task (a step from rest), runs candidate gains
on the nominal arm and measures them as :mod:`pinarm.tuning.design` says; :meth:`~SpecSearch.bandwidth`
finds the rule's ω whose settling time falls in the window, and :meth:`~SpecSearch.pid_gains`
searches the PID's three gains per joint (an evolution strategy in log gains, each generation one
:func:`pinarm.simulate_batch`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.controllers.factory import default_gains, gain_specs, make_controller
from pinarm.metrics.step import StepInfo, step_info
from pinarm.references.step import Step
from pinarm.simulation.batch import simulate_batch
from pinarm.simulation.simulate import simulate

Gains = rules.Gains

MAX_RUNS = 24
"""Simulations per ω search, at most."""

RUN_LENGTH = 3.0
"""Each run lasts this many times the specified settling time."""

GENERATIONS = 12
"""Generations of the PID's three-gain search, at most."""

STALL = 3
"""The three-gain search stops after this many generations without a better candidate."""

SPREAD = 0.6
"""The three-gain search's first step, in natural-log units of each gain (a factor e^0.6 ≈ 1.8)."""


@dataclass(frozen=True)
class Run:
    """What one run achieved: the worst moving joint's 2 % settling time (inf when the run fails
    or never settles) and overshoot [%], and |τ|'s peak per joint."""

    settling_time: float
    overshoot: float
    peak_torque: tuple[float, ...]


def measure(
    t: np.ndarray, q: np.ndarray, tau: np.ndarray, ok: bool, start: np.ndarray, step: np.ndarray
) -> Run:
    """The :class:`Run` of one trajectory, q (N, nv) and τ (N, nv), on the step from ``start``."""
    peak = tuple(float(x) for x in np.abs(tau).max(axis=0))
    if not ok:
        return Run(math.inf, math.inf, peak)
    cols = np.flatnonzero(step != 0)
    found = step_info(t, q[:, cols], start[cols], (start + step)[cols])  # its 2 % band
    infos: tuple[StepInfo, ...] = found if isinstance(found, tuple) else (found,)
    ts = max(i.settling_time for i in infos)
    return Run(math.inf if math.isnan(ts) else ts, max(i.overshoot for i in infos), peak)


class SpecSearch:
    """One spec on one arm and one task: the runs, and the gains of the rule for (ω, α)."""

    def __init__(
        self,
        arm: Arm,
        kind: str,
        settling_time: float,
        overshoot: float,
        tolerance: float,
        start: np.ndarray,
        step: np.ndarray,
        torque_limit: float | npt.ArrayLike | str | None,
        dt: float,
        control_dt: float | None,
    ) -> None:
        self.arm, self.kind, self.ts, self.os, self.tol = (
            arm, kind, settling_time, overshoot, tolerance,
        )  # fmt: skip
        self.start, self.step = start, step
        self.torque_limit, self.dt, self.control_dt = torque_limit, dt, control_dt
        self.inertia = rules.largest_inertia(arm) if kind == "pid" else None
        self.spec = rules.DesignSpec(reaching_time=settling_time / 4)
        self.runs = 0

    # -- one run ----------------------------------------------------------------------------------

    def gains(self, w: float, ratio: float) -> Gains:
        """The rule's gains at ω (and, for the PID, the third pole's ratio α)."""
        if self.kind == "pid":
            return rules.pid_pole_ratio(self.arm, w, ratio, inertia=self.inertia)
        period = self.dt if self.control_dt is None else self.control_dt
        found: Gains = default_gains(
            self.arm, self.kind, w, largest_step=np.abs(self.step), control_period=period,
            spec=self.spec,
        )  # fmt: skip
        return found

    def run(self, gains: Gains) -> Run:
        """Simulate ``gains`` on the task and measure the step."""
        self.runs += 1
        result = simulate(
            self.arm,
            make_controller(self.kind, self.arm, **gains),
            Step(self.start + self.step, initial=self.start),
            RUN_LENGTH * self.ts,
            dt=self.dt,
            control_dt=self.control_dt,
            torque_limit=self.torque_limit,
        )
        return measure(result.t, result.q, result.tau, result.success, self.start, self.step)

    def met(self, r: Run) -> bool:
        """Whether a run meets the spec: settles within the time and overshoots no more."""
        return r.settling_time <= self.ts and r.overshoot <= self.os

    def gap(self, r: Run) -> float:
        """How far the settling time is from the window [(1 − tolerance) t_s, t_s] [s]."""
        return max(r.settling_time - self.ts, (1 - self.tol) * self.ts - r.settling_time, 0.0)

    # -- the rule's ω -----------------------------------------------------------------------------

    def bandwidth(self, ratio: float) -> tuple[float, Run, bool]:
        """The ω whose settling time is in the window (or the closest found), its run, and
        whether it is in the window."""
        return self.bandwidths((ratio,))[0]

    def bandwidths(self, ratios: tuple[float, ...]) -> list[tuple[float, Run, bool]]:
        """:meth:`bandwidth` of each ratio, the searches run side by side: each step simulates
        every search still going as one batch (one row per ratio)."""
        searches = [_Bisection(6.0 / self.ts, self.ts, self.tol, self.gap) for _ in ratios]
        for _ in range(MAX_RUNS):
            going = [k for k, b in enumerate(searches) if not b.done]
            if not going:
                break
            runs = self._rows([self.gains(searches[k].w, ratios[k]) for k in going])
            for k, r in zip(going, runs, strict=True):
                searches[k].update(r)
        return [b.result() for b in searches]

    # -- the PID's three gains --------------------------------------------------------------------

    def cost(self, r: Run) -> float:
        """How far a run is from meeting the spec (> 0), or for a run that meets it, how much
        sooner than needed it settles (in (−1, 0]: −1 for one that settles at t_s exactly); a run
        that never settles costs more than any that does."""
        if math.isinf(r.settling_time):
            return 1e6 if math.isinf(r.overshoot) else 1e3 + max(r.overshoot - self.os, 0.0)
        if self.met(r):
            return -r.settling_time / self.ts
        late = max(r.settling_time / self.ts - 1.0, 0.0)
        return late + max(r.overshoot - self.os, 0.0) / max(self.os, 5.0) + 1e-9

    def pid_gains(self, first: Gains, seed: int = 0) -> tuple[Gains, Run, bool]:
        """Search kp, ki and kd per joint from ``first`` for gains that meet the spec.

        An evolution strategy in the logarithms of the 3·nv gains: each generation draws
        candidates around the mean (mirrored pairs), simulates them as one batch, moves the mean
        to the weighted best quarter by :meth:`cost` and widens the step after a generation that
        improved on the best (narrows it otherwise). Among gains that meet the spec it prefers
        those that settle latest (they ask least of the actuators); it stops once one settles in
        the window [(1 − tolerance) t_s, t_s], after :data:`STALL` generations without a better
        one, or after :data:`GENERATIONS`. Returns the best gains, their run and whether they
        meet the spec. At most 16 (24 beyond six gains) × :data:`GENERATIONS` rollouts: seconds
        on an arm whose batch is vectorised, minutes on one simulated rollout by rollout
        (continuous or mimic joints).
        """
        names = tuple(spec.name for spec in gain_specs("pid"))
        nv = self.arm.nv
        mean = np.log(np.concatenate([np.asarray(first[n], dtype=float) for n in names]))
        dim = mean.size
        size = 16 if dim <= 6 else 24  # rollouts per generation (one batch)
        weights = np.log(size / 4 + 0.5) - np.log(np.arange(1, size // 4 + 1))
        weights /= weights.sum()
        rng = np.random.default_rng(seed)
        sigma = SPREAD
        best: tuple[float, np.ndarray, Run] | None = None
        stalled = 0
        for generation in range(GENERATIONS):
            noise = rng.standard_normal((size // 2, dim))
            x = mean + sigma * np.concatenate([noise, -noise])
            if generation == 0:
                x[0] = mean
            runs = self._rows([self._named(v, names, nv) for v in np.exp(x)])
            costs = np.array([self.cost(r) for r in runs])
            order = np.argsort(costs, kind="stable")
            improved = best is None or costs[order[0]] < best[0]
            if improved:
                best = (float(costs[order[0]]), x[order[0]].copy(), runs[order[0]])
            assert best is not None
            stalled = 0 if improved else stalled + 1
            if (self.met(best[2]) and self.gap(best[2]) == 0.0) or stalled >= STALL:
                break
            mean = weights @ x[order[: size // 4]]
            sigma *= 1.25 if improved else 0.7
        assert best is not None  # GENERATIONS > 0
        return self._named(np.exp(best[1]), names, nv), best[2], self.met(best[2])

    def _rows(self, rows: list[Gains]) -> list[Run]:
        """Simulate each row's gains on the task: one :meth:`run`, or several as one batch."""
        if len(rows) == 1:
            return [self.run(rows[0])]
        self.runs += len(rows)
        per_gain = {n: np.array([g[n] for g in rows], dtype=float) for n in rows[0]}
        result = simulate_batch(
            self.arm,
            make_controller(self.kind, self.arm, **rows[0]),
            Step(self.start + self.step, initial=self.start),
            RUN_LENGTH * self.ts,
            dt=self.dt,
            q0=np.tile(self.start, (len(rows), 1)),
            control_dt=self.control_dt,
            torque_limit=self.torque_limit,
            gains=per_gain,
        )
        return [
            measure(
                result.t, result.q[k], result.tau[k], bool(result.success[k]), self.start, self.step
            )
            for k in range(len(rows))
        ]

    @staticmethod
    def _named(row: np.ndarray, names: tuple[str, ...], nv: int) -> Gains:
        return {n: [float(g) for g in row[i * nv : (i + 1) * nv]] for i, n in enumerate(names)}


class _Bisection:
    """One ω search (:meth:`SpecSearch.bandwidth`): bracket the window by scaling ω, then bisect
    in log ω; stop in the window, after 4 runs without the gap shrinking by 1 %, or when the
    caller runs out of runs."""

    def __init__(self, w: float, ts: float, tol: float, gap: Callable[[Run], float]) -> None:
        self.w, self.lo, self.hi = w, 0.0, math.inf
        self.ts, self.goal, self.gap = ts, (1 - tol / 2) * ts, gap
        self.best: tuple[float, Run] | None = None
        self.stalled = 0  # runs since the best gap to the window last shrank by 1 %
        self.done = False

    def update(self, r: Run) -> None:
        """Take the run at the current ω and choose the next ω (or stop)."""
        gap = self.gap(r)
        best_gap = math.inf if self.best is None else self.gap(self.best[1])
        self.stalled = 0 if gap < 0.99 * best_gap else self.stalled + 1
        if (
            self.best is None
            or gap < best_gap
            or (gap == best_gap and r.overshoot < self.best[1].overshoot)
        ):
            self.best = (self.w, r)
        if gap == 0.0 or self.stalled >= 4:
            self.done = True
            return
        if r.settling_time > self.ts:
            self.lo = self.w
        else:
            self.hi = self.w
        if self.lo > 0 and math.isfinite(self.hi):
            self.w = math.sqrt(self.lo * self.hi)  # bracketed: bisect in log ω
        elif math.isinf(r.settling_time):
            self.w *= 2.0  # never settles within the run: faster
        else:  # settling time ∝ 1/ω for a loop that scales with ω
            self.w *= min(max(r.settling_time / self.goal, 0.25), 4.0)

    def result(self) -> tuple[float, Run, bool]:
        """The best ω, its run, and whether its settling time is in the window."""
        assert self.best is not None  # at least one run (MAX_RUNS > 0)
        return self.best[0], self.best[1], self.gap(self.best[1]) == 0.0
