r"""Gains from a step-response spec, verified by simulation on the nominal arm and the user's task.

:func:`pid_from_spec`, :func:`smc_from_spec` and :func:`ctc_from_spec` (and
:func:`gains_from_spec` for any kind of :data:`~pinarm.controllers.factory.KINDS`) search for gains
whose simulated step response meets a settling time and an overshoot:

- **The task** is the step the user will run: ``start`` (default the neutral pose) at rest, then a
  step of ``step`` on every joint (a number or one per joint; 0 holds that joint), on the nominal
  arm (the controller's model is the plant), under the given torque limit. Pass the task you will
  simulate: a design holds for the task it was verified on, and gravity and coupling make another
  task's figures differ, sometimes by far (:meth:`SpecDesign.verify` measures another one).
  :attr:`SpecDesign.task` says which task it was verified on.
- **Met** means the achieved 2 % settling time (:func:`pinarm.metrics.step_info`, the worst moving
  joint) is at most the spec, and the achieved overshoot (percent of the step, the worst moving
  joint) at most the one allowed, with no tolerance on either.
- **The rule's ω** is searched first (bracketed, then bisected in log ω) until the settling time
  falls in [(1 − :data:`SETTLING_TOLERANCE`) t_s, t_s], so that the gains ask no more of the
  actuators than the spec needs. For the PID this is repeated for each third-pole ratio α of
  :data:`PID_RATIOS` (:func:`~pinarm.controllers.gains.pid_pole_ratio`); the other rules have
  one knob, ω, and the overshoot their structure gives. The SMC's design rule reaches its boundary
  layer within a quarter of the settling time (``DesignSpec(reaching_time=settling_time / 4)``).
- **The PID's three gains** are then searched per joint, beyond the pole-placement rule, when no
  ratio meets the spec: an evolution strategy in log gains from the rule's closest design, each
  generation one :func:`pinarm.simulate_batch` (:meth:`~pinarm.tuning._spec_search.SpecSearch.pid_gains`).
- **A spec nothing meets** (too fast for the torque limit, or less overshoot than the structure
  allows) raises :class:`InfeasibleSpecError`, one line with the best reached and what to change.

Examples:
    >>> import pinarm
    >>> arm = pinarm.load_arm(gravity=9.8)
    >>> d = pinarm.design.ctc_from_spec(arm, settling_time=1.0, overshoot=5.0)
    >>> 0.95 <= d.settling_time <= 1.0, d.overshoot, d.gains["kp"] == [d.bandwidth**2] * 2
    (True, 0.0, True)
    >>> d.task
    'a step of 0.5 rad on every joint from the neutral pose, at rest'
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.factory import check_kind, make_controller
from pinarm.errors import ConfigurationError
from pinarm.references.step import Step
from pinarm.simulation.simulate import simulate
from pinarm.tuning._spec_search import RUN_LENGTH, Gains, Run, SpecSearch, measure

__all__ = [
    "PID_RATIOS",
    "SETTLING_TOLERANCE",
    "InfeasibleSpecError",
    "SpecCheck",
    "SpecDesign",
    "ctc_from_spec",
    "gains_from_spec",
    "pid_from_spec",
    "smc_from_spec",
]

SETTLING_TOLERANCE = 0.05
"""The rule's ω is searched until the settling time is in [(1 − this) t_s, t_s] [-]."""

PID_RATIOS = (1.0, 0.5, 0.3, 0.2, 0.1, 0.05)
"""The PID's third-pole ratios α tried in turn, from the triple pole to a slow integral."""


class InfeasibleSpecError(ConfigurationError):
    """No gains found meet the spec (on the nominal arm and the task, under the torque limit)."""


@dataclass(frozen=True)
class SpecCheck:
    """A set of gains measured on one task against a spec.

    Attributes:
        task: the task, in words (the step, where from).
        settling_time: the achieved 2 % settling time, worst moving joint [s]; ``inf`` when a
            joint never settles within the run.
        overshoot: the achieved overshoot, worst moving joint [%].
        peak_torque: the largest |τ| of the run per joint [N·m or N].
        spec_settling_time: the specified settling time [s].
        spec_overshoot: the largest overshoot allowed [%].
    """

    task: str
    settling_time: float
    overshoot: float
    peak_torque: tuple[float, ...]
    spec_settling_time: float
    spec_overshoot: float

    @property
    def met(self) -> bool:
        """Whether the spec is met: settling time and overshoot at most the spec's."""
        return (
            self.settling_time <= self.spec_settling_time and self.overshoot <= self.spec_overshoot
        )

    def __str__(self) -> str:
        verdict = "meets" if self.met else "misses"
        return (
            f"{verdict} the spec ({self.spec_settling_time:g} s, {self.spec_overshoot:g} %) on "
            f"{self.task}: settling {_seconds(self.settling_time)}, overshoot "
            f"{self.overshoot:.3g} %"
        )


@dataclass(frozen=True)
class SpecDesign:
    """Gains that meet a spec on a task, and what they achieve in simulation.

    Attributes:
        kind: the controller kind (``"pid"``, ``"smc"``, ...).
        gains: the controller's keyword arguments (:func:`~pinarm.controllers.factory.make_controller`).
        bandwidth: the rule's ω [rad/s] (for PID gains of the three-gain search, the ω of the
            rule's design the search started from).
        settling_time: the achieved 2 % settling time, worst moving joint [s].
        overshoot: the achieved overshoot, worst moving joint [%].
        peak_torque: the largest |τ| of the verifying run per joint [N·m or N].
        spec_settling_time: the specified settling time [s].
        spec_overshoot: the largest overshoot allowed [%].
        task: the task the design was verified on, in words.
        method: how the gains were found: ``"rule"`` (the rule's ω; for the PID, also its
            third-pole ratio) or ``"search"`` (the PID's three gains per joint).
    """

    kind: str
    gains: Gains
    bandwidth: float
    settling_time: float
    overshoot: float
    peak_torque: tuple[float, ...]
    spec_settling_time: float
    spec_overshoot: float
    task: str = ""
    method: str = "rule"

    def controller(self, model_arm: Arm) -> Controller:
        """A fresh controller with these gains on ``model_arm``."""
        return make_controller(self.kind, model_arm, **self.gains)

    def __str__(self) -> str:
        return (
            f"{self.kind} gains ({self.method}) meet the spec ({self.spec_settling_time:g} s, "
            f"{self.spec_overshoot:g} %) on {self.task}: settling {self.settling_time:.3g} s, "
            f"overshoot {self.overshoot:.3g} %; another task gives other figures "
            "(SpecDesign.verify measures it)"
        )

    def verify(
        self,
        arm: Arm,
        target: npt.ArrayLike,
        start: npt.ArrayLike | None = None,
        *,
        torque_limit: float | npt.ArrayLike | str | None = None,
        dt: float = 1e-3,
        control_dt: float | None = None,
    ) -> SpecCheck:
        """These gains on another step, from rest at ``start`` to ``target`` (joint positions,
        one per joint [rad or m]; ``start`` default neutral), on the nominal ``arm``, measured
        against the spec. ``step.initial`` and ``step.target`` of a :class:`pinarm.Step` fit.

        Examples:
            >>> import pinarm
            >>> arm = pinarm.load_arm(gravity=9.8)
            >>> d = pinarm.design.ctc_from_spec(arm, settling_time=1.0, overshoot=5.0)
            >>> print(d.verify(arm, [0.8, 0.4], [-1.5708, 0.0]))  # doctest: +ELLIPSIS
            meets the spec (1 s, 5 %) on a step of [2.371, 0.4] rad from [-1.571, 0] rad, ...
        """
        begin = np.zeros(arm.nv) if start is None else vector(start, arm.nv, "start")
        step = vector(target, arm.nv, "target") - begin
        result = simulate(
            arm,
            self.controller(arm),
            Step(begin + step, initial=begin),
            RUN_LENGTH * self.spec_settling_time,
            dt=dt,
            control_dt=control_dt,
            torque_limit=torque_limit,
        )
        r = measure(result.t, result.q, result.tau, result.success, begin, step)
        return SpecCheck(
            describe_task(arm, begin, step), r.settling_time, r.overshoot, r.peak_torque,
            self.spec_settling_time, self.spec_overshoot,
        )  # fmt: skip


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
    pid_search: bool = True,
) -> SpecDesign:
    """Gains of ``kind`` that meet the spec in simulation on the task (the module docstring).

    Args:
        arm: the arm (the plant and the controller's model).
        kind: one of :data:`~pinarm.controllers.factory.KINDS` except ``"none"``.
        settling_time: the 2 % settling time wanted, at most [s]; at least 50 integration steps.
        overshoot: the largest overshoot allowed [%], ≥ 0.
        step: the step on every joint [rad or m], one number or one per joint (0: that joint
            holds); give the task you will run.
        start: the joint positions the step starts from, at rest [rad or m]; default neutral.
        torque_limit: the actuators' limit, as :func:`pinarm.simulate` takes it.
        dt: the integration step [s].
        control_dt: the control period [s]; default ``dt``.
        pid_search: for the PID, search kp, ki and kd per joint when no pole ratio meets the
            spec (the module docstring; up to a few hundred rollouts); ``False`` stops at the
            rule.

    Returns:
        The :class:`SpecDesign`: the gains, ω, the achieved settling time and overshoot, and the
        task they were verified on.

    Raises:
        InfeasibleSpecError: no gains found meet the spec; the message gives the best reached.
        ConfigurationError: a bad spec, task or kind.
    """
    if check_kind(kind) == "none":
        raise ConfigurationError("kind: the zero-torque controller has no gains to design")
    if not (math.isfinite(settling_time) and settling_time >= 50 * dt):
        raise ConfigurationError(
            f"settling_time: must be a finite time >= 50 dt = {50 * dt:g} s, got {settling_time}"
        )
    if not (math.isfinite(overshoot) and overshoot >= 0):
        raise ConfigurationError(f"overshoot: must be a percentage >= 0, got {overshoot}")
    if not isinstance(pid_search, bool):
        raise ConfigurationError(f"pid_search: expected True or False, got {pid_search!r}")
    begin = np.zeros(arm.nv) if start is None else vector(start, arm.nv, "start")
    steps = np.asarray(step, dtype=float)
    move = vector(np.full(arm.nv, float(steps)) if steps.ndim == 0 else steps, arm.nv, "step")
    if not np.any(move != 0):
        raise ConfigurationError("step: every joint's step is zero; give a step to settle")
    task = describe_task(arm, begin, move, start is None)
    search = SpecSearch(
        arm, kind, settling_time, overshoot, SETTLING_TOLERANCE, begin, move, torque_limit, dt,
        control_dt,
    )  # fmt: skip
    ratios = PID_RATIOS if kind == "pid" else (1.0,)
    searched = zip(ratios, search.bandwidths(ratios), strict=True)
    found = [(w, ratio, run) for ratio, (w, run, _) in searched]
    for w, ratio, run in found:  # the first ratio, in order, that meets the spec
        if search.met(run):
            return _design(search, search.gains(w, ratio), w, run, task, "rule")
    closest = min(found, key=lambda f: (search.cost(f[2]), f[2].overshoot))
    if kind == "pid" and pid_search:
        gains, run, ok = search.pid_gains(search.gains(closest[0], closest[1]))
        if ok:
            return _design(search, gains, closest[0], run, task, "search")
        if search.cost(run) < search.cost(closest[2]):
            closest = (closest[0], closest[1], run)
    raise InfeasibleSpecError(
        _infeasible(search, task, closest[0], closest[2], kind == "pid" and pid_search)
    )


def _design(s: SpecSearch, gains: Gains, w: float, r: Run, task: str, method: str) -> SpecDesign:
    return SpecDesign(
        s.kind, dict(gains), w, r.settling_time, r.overshoot, r.peak_torque, s.ts, s.os, task,
        method,
    )  # fmt: skip


def _infeasible(s: SpecSearch, task: str, w: float, best: Run, searched: bool) -> str:
    """The one line of :class:`InfeasibleSpecError`: the spec, the best reached, what to change."""
    n = len(PID_RATIOS)
    tried = (
        f"the pid rule (ω, {n} pole ratio{'s' if n > 1 else ''})"
        + (" and a search of kp, ki, kd" if searched else "")
        if s.kind == "pid"
        else f"the {s.kind} rule (its ω)"
    )
    limit = "" if s.torque_limit is None else f" under the torque limit {_limit(s.torque_limit)}"
    late = best.settling_time > s.ts
    high = best.overshoot > s.os and math.isfinite(best.settling_time)  # of a run that settles
    missed, advice = [], []
    if late:
        missed.append(f"settling_time: {s.ts:g} s")
        advice.append("a slower settling time" + (" or a larger torque limit" if limit else ""))
    if high or not late:
        missed.append(f"overshoot <= {s.os:g} %" if late else f"overshoot: {s.os:g} %")
        advice.append("more overshoot")
    model_based = ", or a model-based controller (smc, ctc)" if s.kind == "pid" and high else ""
    return (
        f"{' with '.join(missed)} is out of reach for {tried} on the arm {s.arm.name!r}{limit}, "
        f"on {task}: the closest found {_settles(best.settling_time)} with {best.overshoot:.3g} % "
        f"overshoot (ω = {w:.4g} rad/s, {s.runs} runs); ask for {' and '.join(advice)}"
        f"{model_based}"
    )


def _seconds(t: float) -> str:
    return (
        f"{t:.3g} s"
        if math.isfinite(t)
        else f"never within the run (∞ s, {RUN_LENGTH:g} × the spec)"
    )


def _settles(t: float) -> str:
    return (
        f"settles in {t:.3g} s"
        if math.isfinite(t)
        else (f"never settles within the run ({RUN_LENGTH:g} × the spec's time)")
    )


def _limit(limit: float | npt.ArrayLike | str) -> str:
    if isinstance(limit, str):
        return repr(limit)
    values = np.atleast_1d(np.asarray(limit, dtype=float))
    return f"{values[0]:g}" if values.size == 1 else f"[{', '.join(f'{v:g}' for v in values)}]"


def describe_task(arm: Arm, start: np.ndarray, step: np.ndarray, neutral: bool = False) -> str:
    """The task in words, units from the joints: ``"a step of 0.5 rad on every joint from the
    neutral pose, at rest"`` or ``"a step of [0.8, 0.4] rad from [-1.571, 0] rad, at rest"``."""
    units = arm.position_units

    def pose(x: np.ndarray) -> str:
        if len(set(units)) == 1:
            return f"[{', '.join(f'{v:.4g}' for v in x)}] {units[0]}"
        return f"[{', '.join(f'{v:.4g} {u}' for v, u in zip(x, units, strict=True))}]"

    if np.all(step == step[0]) and len(set(units)) == 1:
        what = f"a step of {step[0]:.4g} {units[0]} on every joint"
    else:
        what = f"a step of {pose(step)}"
    if neutral or not np.any(start):
        return f"{what} from the neutral pose, at rest"
    return f"{what} from {pose(start)}, at rest"


def pid_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The PID's gains for the spec (:func:`gains_from_spec` with ``kind="pid"``)."""
    return gains_from_spec(arm, "pid", settling_time, overshoot, **options)


def smc_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The SMC's gains for the spec (:func:`gains_from_spec` with ``kind="smc"``)."""
    return gains_from_spec(arm, "smc", settling_time, overshoot, **options)


def ctc_from_spec(arm: Arm, settling_time: float, overshoot: float, **options: Any) -> SpecDesign:
    """The computed-torque PD's gains for the spec (:func:`gains_from_spec` with ``kind="ctc"``)."""
    return gains_from_spec(arm, "ctc", settling_time, overshoot, **options)
