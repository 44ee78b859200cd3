r"""Gains from a step-response spec, verified by simulation on the nominal arm.

:func:`pid_from_spec`, :func:`smc_from_spec` and :func:`ctc_from_spec` (and
:func:`gains_from_spec` for any kind of :data:`~pinarm.controllers.factory.KINDS`) search the
rules of :mod:`pinarm.controllers.gains` for gains whose simulated step response meets a settling
time and an overshoot:

- The response is the nominal arm's (the controller's model is the plant) to a step of ``step``
  rad on every joint from ``start`` (default the neutral pose), at rest, under the given torque
  limit. Settling time is the 2 % band's (:func:`pinarm.metrics.step_info`), overshoot is in
  percent of the step; both are the worst over the joints.
- The search is over the rule's bandwidth ω (bracketed, then bisected in log ω) until the settling
  time is within :data:`SETTLING_TOLERANCE` (relative) of the spec. For the PID it is repeated for
  each third-pole ratio α of :data:`PID_RATIOS`
  (:func:`~pinarm.controllers.gains.pid_pole_ratio`) until the overshoot is at most the spec +
  :data:`OVERSHOOT_TOLERANCE` percentage points; the other rules have one knob, ω, and the
  overshoot their structure gives. The SMC's design rule reaches its boundary layer within a
  quarter of the settling time (``DesignSpec(reaching_time=settling_time / 4)``).
- A spec no gain of the rule meets (too fast for the torque limit, or less overshoot than the
  structure allows) raises :class:`InfeasibleSpecError`, which says what was reached.

Examples:
    >>> import pinarm
    >>> arm = pinarm.load_arm(gravity=9.8)
    >>> d = pinarm.design.ctc_from_spec(arm, settling_time=1.0, overshoot=5.0)
    >>> abs(d.settling_time - 1.0) <= 0.05, d.overshoot, d.gains["kp"] == [d.bandwidth**2] * 2
    (True, 0.0, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.controllers.base import Controller
from pinarm.controllers.factory import check_kind, default_gains, make_controller
from pinarm.errors import ConfigurationError
from pinarm.metrics.step import SETTLING_BAND, step_info
from pinarm.references.step import Step
from pinarm.simulation.simulate import simulate

__all__ = [
    "OVERSHOOT_TOLERANCE",
    "PID_RATIOS",
    "SETTLING_TOLERANCE",
    "InfeasibleSpecError",
    "SpecDesign",
    "ctc_from_spec",
    "gains_from_spec",
    "pid_from_spec",
    "smc_from_spec",
]

SETTLING_TOLERANCE = 0.05
"""The achieved settling time is within this fraction of the spec [-]."""

OVERSHOOT_TOLERANCE = 1.0
"""The achieved overshoot is at most the spec plus this [percentage points]."""

PID_RATIOS = (1.0, 0.5, 0.3, 0.2, 0.1, 0.05)
"""The PID's third-pole ratios α tried in turn, from the triple pole to a slow integral."""

MAX_RUNS = 24
"""Simulations per ω search, at most."""

RUN_LENGTH = 3.0
"""Each run lasts this many times the specified settling time."""


class InfeasibleSpecError(ConfigurationError):
    """No gains of the rule meet the spec (on the nominal arm, under the torque limit)."""


@dataclass(frozen=True)
class SpecDesign:
    """Gains that meet a spec, and what they achieve in simulation.

    Attributes:
        kind: the controller kind (``"pid"``, ``"smc"``, ...).
        gains: the controller's keyword arguments (:func:`~pinarm.controllers.factory.make_controller`).
        bandwidth: the rule's ω [rad/s].
        settling_time: the achieved 2 % settling time, worst joint [s].
        overshoot: the achieved overshoot, worst joint [%].
        peak_torque: the largest |τ| of the verifying run per joint [N·m].
        spec_settling_time: the specified settling time [s].
        spec_overshoot: the largest overshoot allowed [%].
    """

    kind: str
    gains: dict[str, Any]
    bandwidth: float
    settling_time: float
    overshoot: float
    peak_torque: tuple[float, ...]
    spec_settling_time: float
    spec_overshoot: float

    def controller(self, model_arm: Arm) -> Controller:
        """A fresh controller with these gains on ``model_arm``."""
        return make_controller(self.kind, model_arm, **self.gains)


@dataclass(frozen=True)
class _Run:
    settling_time: float  # inf when the run fails or never settles
    overshoot: float
    peak_torque: tuple[float, ...]


class _Search:
    """One spec on one arm: the step, the runs, and the gains of the rule for (ω, α)."""

    def __init__(
        self,
        arm: Arm,
        kind: str,
        settling_time: float,
        overshoot: float,
        step: npt.ArrayLike,
        start: npt.ArrayLike | None,
        torque_limit: Any,
        dt: float,
        control_dt: float | None,
    ) -> None:
        self.arm, self.kind, self.ts, self.os = arm, kind, settling_time, overshoot
        self.start = np.zeros(arm.nv) if start is None else vector(start, arm.nv, "start")
        steps = np.asarray(step, dtype=float)
        self.step = vector(
            np.full(arm.nv, float(steps)) if steps.ndim == 0 else steps, arm.nv, "step"
        )
        if not np.any(self.step != 0):
            raise ConfigurationError("step: every joint's step is zero; give a step to settle")
        self.moving = self.step != 0
        self.torque_limit, self.dt, self.control_dt = torque_limit, dt, control_dt
        self.inertia = rules.largest_inertia(arm) if kind == "pid" else None
        self.spec = rules.DesignSpec(reaching_time=settling_time / 4)

    def gains(self, w: float, ratio: float) -> dict[str, Any]:
        if self.kind == "pid":
            return rules.pid_pole_ratio(self.arm, w, ratio, inertia=self.inertia)
        period = self.dt if self.control_dt is None else self.control_dt
        return default_gains(
            self.arm,
            self.kind,
            w,
            largest_step=np.abs(self.step),
            control_period=period,
            spec=self.spec,
        )

    def run(self, gains: dict[str, Any]) -> _Run:
        target = self.start + self.step
        result = simulate(
            self.arm,
            make_controller(self.kind, self.arm, **gains),
            Step(target, initial=self.start),
            RUN_LENGTH * self.ts,
            dt=self.dt,
            control_dt=self.control_dt,
            torque_limit=self.torque_limit,
        )
        peak = tuple(float(x) for x in np.abs(result.tau).max(axis=0))
        if not result.success:
            return _Run(math.inf, math.inf, peak)
        cols = np.flatnonzero(self.moving)
        infos = step_info(
            result.t, result.q[:, cols], self.start[cols], target[cols], SETTLING_BAND
        )
        infos = infos if isinstance(infos, tuple) else (infos,)
        ts = max(i.settling_time for i in infos)
        return _Run(math.inf if math.isnan(ts) else ts, max(i.overshoot for i in infos), peak)

    def bandwidth(self, ratio: float) -> tuple[float, _Run]:
        """The ω whose settling time is within tolerance of the spec, and its run."""
        w, lo, hi = 6.0 / self.ts, 0.0, math.inf
        best: tuple[float, _Run] | None = None
        stalled = 0  # runs since the best gap to the spec last shrank by 1 %
        for _ in range(MAX_RUNS):
            r = self.run(self.gains(w, ratio))
            gap = abs(r.settling_time - self.ts)
            best_gap = math.inf if best is None else abs(best[1].settling_time - self.ts)
            stalled = 0 if gap < 0.99 * best_gap else stalled + 1
            if gap < best_gap:
                best = (w, r)
            if abs(r.settling_time / self.ts - 1) <= 0.8 * SETTLING_TOLERANCE or stalled >= 4:
                break
            if r.settling_time > self.ts:
                lo = w
            else:
                hi = w
            if lo > 0 and math.isfinite(hi):
                w = math.sqrt(lo * hi)  # bracketed: bisect in log ω
            else:  # settling time ∝ 1/ω for a loop that scales with ω
                w *= min(max(r.settling_time / self.ts, 0.25), 4.0)
        assert best is not None
        if abs(best[1].settling_time / self.ts - 1) <= SETTLING_TOLERANCE:
            return best
        raise InfeasibleSpecError(
            f"settling_time: {self.ts:g} s is out of reach for the {self.kind} rule on the arm "
            f"{self.arm.name!r}{self._limit()}: the closest found is "
            f"{best[1].settling_time:.4g} s (ω = {best[0]:.4g} rad/s); {self._advice(best[1])}"
        )

    def _advice(self, closest: _Run) -> str:
        if closest.settling_time < self.ts:
            return "ask for a faster settling time"
        more = " or a larger torque limit" if self.torque_limit is not None else ""
        return f"ask for a slower settling time{more}"

    def _limit(self) -> str:
        return "" if self.torque_limit is None else f" under the torque limit {self.torque_limit}"


def gains_from_spec(
    arm: Arm,
    kind: str,
    settling_time: float,
    overshoot: float,
    *,
    step: npt.ArrayLike = 0.5,
    start: npt.ArrayLike | None = None,
    torque_limit: float | npt.ArrayLike | str | None = None,
    dt: float = 1e-3,
    control_dt: float | None = None,
) -> SpecDesign:
    """Gains of ``kind`` by its rule that meet the spec in simulation (the module docstring).

    Args:
        arm: the arm (the plant and the controller's model).
        kind: one of :data:`~pinarm.controllers.factory.KINDS` except ``"none"``.
        settling_time: the 2 % settling time wanted [s], at least 50 integration steps.
        overshoot: the largest overshoot allowed [%], ≥ 0.
        step: the step on every joint [rad], one number or one per joint (0: that joint holds).
        start: the joint angles the step starts from [rad]; default neutral.
        torque_limit: the actuators' limit, as :func:`pinarm.simulate` takes it.
        dt: the integration step [s].
        control_dt: the control period [s]; default ``dt``.

    Returns:
        The :class:`SpecDesign`: the gains, ω, and the achieved settling time and overshoot.

    Raises:
        InfeasibleSpecError: no gains of the rule meet the spec.
        ConfigurationError: a bad spec or kind.
    """
    if check_kind(kind) == "none":
        raise ConfigurationError("kind: the zero-torque controller has no gains to design")
    if not (math.isfinite(settling_time) and settling_time >= 50 * dt):
        raise ConfigurationError(
            f"settling_time: must be a finite time >= 50 dt = {50 * dt:g} s, got {settling_time}"
        )
    if not (math.isfinite(overshoot) and overshoot >= 0):
        raise ConfigurationError(f"overshoot: must be a percentage >= 0, got {overshoot}")
    search = _Search(arm, kind, settling_time, overshoot, step, start, torque_limit, dt, control_dt)
    tried = []
    failure: InfeasibleSpecError | None = None
    for ratio in PID_RATIOS if kind == "pid" else (1.0,):
        try:
            w, run = search.bandwidth(ratio)
        except InfeasibleSpecError as err:  # this α cannot settle in time; try the next
            failure = failure or err
            continue
        if run.overshoot <= overshoot + OVERSHOOT_TOLERANCE:
            return SpecDesign(
                kind,
                search.gains(w, ratio),
                w,
                run.settling_time,
                run.overshoot,
                run.peak_torque,
                settling_time,
                overshoot,
            )
        tried.append(run.overshoot)
    if not tried:
        assert failure is not None
        raise failure
    raise InfeasibleSpecError(
        f"overshoot: {overshoot:g} % is out of reach for the {kind} rule on the arm {arm.name!r} "
        f"at a settling time of {settling_time:g} s: the least found is {min(tried):.3g} %; "
        f"allow more overshoot, or choose a model-based controller (smc, ctc)"
    )


def pid_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The PID's gains for the spec (:func:`gains_from_spec` with ``kind="pid"``)."""
    return gains_from_spec(arm, "pid", settling_time, overshoot, **options)


def smc_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The SMC's gains for the spec (:func:`gains_from_spec` with ``kind="smc"``)."""
    return gains_from_spec(arm, "smc", settling_time, overshoot, **options)


def ctc_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The computed-torque PD's gains for the spec (:func:`gains_from_spec` with ``kind="ctc"``)."""
    return gains_from_spec(arm, "ctc", settling_time, overshoot, **options)
