"""The task of ``pinarm simulate``, ``pinarm animate`` and a sweep's ``[task]``: what to track,
from where, for how long (:func:`build_task`), and its flags (:func:`add_task_flags`)."""

from __future__ import annotations

import argparse
import inspect
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from pinarm.errors import ConfigurationError
from pinarm.references import PickAndPlace, Sinusoid, Step

if TYPE_CHECKING:
    from pinarm.arm import Arm


def add_task_flags(p: argparse.ArgumentParser, *, reference: str) -> None:
    """``--reference`` (default ``reference``) and ``--duration`` (:func:`build_task`'s rule)."""
    p.add_argument(
        "--reference", choices=REFERENCES, default=reference, help="the task (default %(default)s)"
    )
    p.add_argument(
        "--duration",
        type=float,
        default=inspect.signature(build_task).parameters["duration"].default,
        help=f"[s] (default {DEFAULT_DURATION:g}; pick-place: its length + {SETTLE_TIME:g}); the "
        "run ends at the last multiple of dt that is <= duration",
    )


REFERENCES = ("step", "sine", "pick-place")
"""The tasks (``--reference``)."""

DEFAULT_DURATION = 5.0
"""The run's length [s] when none is given, except for pick-and-place."""

SETTLE_TIME = 1.0
"""Pick-and-place runs this long [s] after the task ends when no duration is given."""

SWING = 0.5
"""The default step [rad, or m for a prismatic joint]: + on even joints, − on odd ones (then
kept inside the limits)."""


class Task(NamedTuple):
    """An experiment's task: what to track, from where, for how long, and its largest step.

    Attributes:
        reference: the desired trajectory.
        start: the angles the arm starts from at rest [rad], shape (nv,).
        duration: the run's length [s].
        largest_step: the largest step per joint the controller must make [rad], shape (nv,):
            step: target − start; sine: its amplitude; pick-and-place: its largest leg.
    """

    reference: Step | Sinusoid | PickAndPlace
    start: np.ndarray
    duration: float
    largest_step: np.ndarray


def build_task(
    arm: Arm,
    reference_kind: str,
    *,
    start: float | list[float] | None = None,
    target: float | list[float] | None = None,
    place: float | list[float] | None = None,
    amplitude: float | list[float] = 0.3,
    frequency: float | list[float] = 0.5,
    move_time: float = 2.0,
    dwell_time: float = 1.0,
    duration: float | None = None,
) -> Task:
    """The task of ``pinarm simulate`` and ``pinarm animate`` (the defaults of their flags).

    The arm starts at rest at ``start`` (default neutral, a joint whose neutral position is
    outside its limits moved 10 % of its range inside them; a ``start`` outside the limits is
    refused, naming the joint, and so is a ``target`` or ``place`` given outside them); the step
    target (and the pick pose) is ``start`` + :data:`SWING`
    on even joints and − :data:`SWING` on odd ones, kept 10 % of the range inside the limits
    (:meth:`~pinarm.Arm.joint_limits`); the place pose mirrors it. Poses are joint positions
    [rad or m per joint].

    Args:
        arm: the arm.
        reference_kind: one of :data:`REFERENCES`.
        start, target, place: poses [rad], one number or one per joint (``--start`` …).
        amplitude, frequency: the sine's [rad] and [Hz], one number or one per joint.
        move_time, dwell_time: pick-and-place's move and dwell [s].
        duration: the run's length [s]; default :data:`DEFAULT_DURATION`, or for pick-and-place
            the task's length + :data:`SETTLE_TIME`.
    """
    if reference_kind not in REFERENCES:
        raise ConfigurationError(
            f"--reference: expected one of {', '.join(REFERENCES)}, got {reference_kind!r}"
        )
    home = _check_inside_limits(arm, _pose(arm, start, _default_start(arm), "start"), "start")
    swing = SWING * np.where(np.arange(arm.nv) % 2 == 0, 1.0, -1.0)
    pick = _pose(arm, target, _inside_limits(arm, home + swing), "target")
    if target is not None:  # a target the user gave must be reachable (the default is inside)
        _check_inside_limits(arm, pick, "target")
    reference: Step | Sinusoid | PickAndPlace
    if reference_kind == "step":
        reference, steps = Step(pick, initial=home), [pick - home]
    elif reference_kind == "sine":
        amp = _pose(arm, amplitude, home, "amplitude")
        reference, steps = Sinusoid(amp, frequency, offset=home), [amp]
    else:
        drop = _pose(arm, place, _inside_limits(arm, home - swing), "place")
        if place is not None:
            _check_inside_limits(arm, drop, "place")
        poses = {"home": home, "pick": pick, "place": drop}
        reference = PickAndPlace(poses, move_time, dwell_time)
        steps = [pick - home, drop - pick, home - drop]
        if duration is None:
            duration = reference.duration + SETTLE_TIME
    if duration is None:
        duration = DEFAULT_DURATION
    return Task(reference, home, float(duration), np.max(np.abs(steps), axis=0))


def _pose(arm: Arm, value: Any, default: np.ndarray, name: str) -> np.ndarray:
    if value is None:
        return default
    arr = np.asarray(value, dtype=float)
    arr = np.broadcast_to(arr, (arm.nv,)) if arr.ndim == 0 else arr
    if arr.shape != (arm.nv,):
        raise ConfigurationError(
            f"--{name}: expected 1 or {arm.nv} numbers (one per joint), got {arr.size}"
        )
    if not (np.abs(arr) <= MAX_POSE).all():
        raise ConfigurationError(
            f"--{name}: every entry must be a finite number within ±{MAX_POSE:g} [rad or m], "
            f"got {arr.tolist()}"
        )
    return np.array(arr)


MAX_POSE = 1e6
"""The largest magnitude of a pose, amplitude or step given on the command line [rad or m]: the
gain rules, the metrics and the plots stay finite well beyond any real joint's range."""


def _inside_limits(arm: Arm, pose: np.ndarray) -> np.ndarray:
    """``pose`` clipped to 10 % of each joint's range inside its limits (joints without limits
    are left as they are)."""
    lo, hi = arm.joint_limits()
    span = hi - lo
    margin = np.where(np.isfinite(span), 0.1 * span, 0.0)
    return np.clip(pose, lo + margin, hi - margin)


def _default_start(arm: Arm) -> np.ndarray:
    """The neutral pose, with each joint whose neutral position lies outside its limits moved
    10 % of its range inside them (Kinova's neutral pose is outside the limits of 3 joints)."""
    lo, hi = arm.joint_limits()
    neutral = np.zeros(arm.nv)
    outside = (neutral < lo) | (neutral > hi)
    return np.where(outside, _inside_limits(arm, neutral), neutral)


def _check_inside_limits(arm: Arm, pose: np.ndarray, name: str) -> np.ndarray:
    """Refuse a pose the user gave that lies outside a joint's limits, naming the joint."""
    lo, hi = arm.joint_limits()
    for j in np.flatnonzero((pose < lo) | (pose > hi)):
        unit = arm.position_units[j]
        raise ConfigurationError(
            f"--{name}: joint {arm.joint_names[j]!r} at {pose[j]:g} {unit} is outside its limits "
            f"[{lo[j]:g}, {hi[j]:g}] {unit}; give a position inside them"
        )
    return pose
