"""Pick and place in task space: straight moves of a frame between points, turned into joint
references by closed-loop inverse kinematics."""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference, RefSample, frozen
from pinarm.references.ik import PositionIK, Solution

KNOTS = 64
"""IK solutions per move to start with, evenly spaced along the path (the spline's knots)."""

PATH_TOLERANCE = 1e-6
"""Knots are added halfway where the spline between two leaves the straight line by more [m]."""

REFINEMENTS = 8
"""Rounds of adding knots, at most."""


class CartesianPickAndPlace(Reference):
    """Move a frame's origin along straight lines through points in the world, and back to the
    first, as joint references.

    Leg k runs from point k to point k + 1 (the last leg back to point 0), starts at
    ``t0 + k (move_time + dwell_time)``, lasts ``move_time`` and is followed by a dwell of
    ``dwell_time``; as :class:`~pinarm.PickAndPlace`, but in task space. Along a leg from a to b
    the frame's target is :math:`x(t) = a + \\sigma(\\tau) (b - a)` with the quintic time scaling
    :math:`\\sigma(\\tau) = 10\\tau^3 - 15\\tau^4 + 6\\tau^5`, τ = (t − t_start)/move_time, so the
    frame starts and stops with zero velocity and acceleration. Only the position is prescribed;
    the orientation is free.

    **From task to joints.** Each leg's path is solved by closed-loop IK
    (:class:`~pinarm.references.ik.PositionIK`: damped least squares on Pinocchio's
    ``computeFrameJacobian``, joint limits enforced) at :data:`KNOTS` + 1 evenly spaced values
    of σ, each solve starting from the previous one, and the solutions are joined by a cubic
    spline Q(σ); where the frame on the spline halfway between two knots is more than
    :data:`PATH_TOLERANCE` off the line (near a singularity), a knot is added there. The
    reference is :math:`q_d = Q(\\sigma(t))`, with the exact chain-rule derivatives
    :math:`\\dot q_d = Q'(\\sigma)\\dot\\sigma`,
    :math:`\\ddot q_d = Q''(\\sigma)\\dot\\sigma^2 + Q'(\\sigma)\\ddot\\sigma` — continuous
    in time, zero at both ends of every move. At the points (the knots σ = 0 and 1) the frame is
    within 1e-10 m of them. The joints stay within their limits at the knots; between knots the
    spline could cross a limit that a knot touches by its interpolation error.

    Args:
        arm: the arm whose joints the reference drives.
        frame: the frame whose origin visits the points (``None``: the arm's end effector).
        points: the points, shape (k, 3) with k ≥ 2 [m], or a mapping from names (e.g.
            ``{"home": …, "pick": …, "place": …}``) to points, visited in insertion order.
        move_time: the duration of every move [s], > 0.
        dwell_time: the time held at each reached point before the next move [s], ≥ 0.
        t0: when the first move begins [s]; the reference holds the first point before.
        seed: the joint coordinates the IK of the first point starts from, shape (nv,) [rad or
            m]; default the neutral pose. Every later solve starts from the one before, so a
            redundant arm's joints follow the path continuously (and may come back to the
            first point in another posture: see :attr:`joint_poses`).

    Attributes:
        points: the points, shape (k, 3), read-only.
        names: the points' names (``"point0"``, … when ``points`` is not a mapping).
        joint_poses: the joint coordinates at each point as the route reaches it, shape (k + 1,
            nv): the first and the last are both at point 0.
        arrival_times: when each leg reaches its goal [s], shape (k,).
        duration: when the last move ends, back at the first point [s].

    Raises:
        ConfigurationError: a point is not finite, or the frame cannot reach it (or the straight
            line to it): the message names the point and the closest distance the IK reached.

    Examples:
        >>> import numpy as np, pinarm
        >>> arm = pinarm.load_arm()
        >>> task = pinarm.CartesianPickAndPlace(
        ...     arm, "ee", {"home": [1.2, 0, 0.6], "pick": [1.0, 0, -0.8]}, 1.0, 0.5)
        >>> q = task(task.arrival_times[0]).q
        >>> arm.frame_position(q, "ee").round(9).tolist()
        [1.0, 0.0, -0.8]
    """

    def __init__(
        self,
        arm: Arm,
        frame: str | None,
        points: npt.ArrayLike | Mapping[str, npt.ArrayLike],
        move_time: float,
        dwell_time: float,
        *,
        t0: float = 0.0,
        seed: npt.ArrayLike | None = None,
    ) -> None:
        if not isinstance(arm, Arm):
            raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
        self.frame = arm.ee_frame if frame is None else frame
        self.names, self.points = _points(points)
        if not (math.isfinite(move_time) and move_time > 0):
            raise ConfigurationError(f"move_time: must be a finite time > 0 s, got {move_time}")
        if not (math.isfinite(dwell_time) and dwell_time >= 0):
            raise ConfigurationError(f"dwell_time: must be a finite time >= 0 s, got {dwell_time}")
        self.n = arm.nv
        self.arm_name = arm.name
        self.move_time, self.dwell_time, self.t0 = float(move_time), float(dwell_time), float(t0)
        self._period = self.move_time + self.dwell_time
        start = np.zeros(arm.nv) if seed is None else vector(seed, arm.nv, "seed")
        self._ik = PositionIK(arm, self.frame)
        for index, point in enumerate(self.points):
            sol = self._anywhere(point, start)
            if not sol.converged:
                raise self._unreachable(f"point {self._label(index)} = {_fmt(point)} m", sol)
            if index == 0:
                home = sol
        route = [*range(len(self.points)), 0]
        self._route = route
        poses, self._splines = [home.angles], []  # type: list[np.ndarray], list[CubicSpline]
        for a, b in itertools.pairwise(route):
            sigmas, knots = self._leg(a, b, poses[-1])
            poses.append(knots[-1])
            self._splines.append(self._refined(a, b, sigmas, knots))
        self._breaks = [spline.x.tolist() for spline in self._splines]
        self._coefficients = [np.ascontiguousarray(sp.c.transpose(1, 0, 2)) for sp in self._splines]
        self.joint_poses = frozen(np.array(poses))
        starts = self.t0 + self._period * np.arange(len(self._splines))
        self.arrival_times = starts + self.move_time
        self.duration = float(self.arrival_times[-1])

    def _leg(self, a: int, b: int, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The knots σ_j of the straight leg from point a to point b and the IK solutions there,
        each solve starting from the one before."""
        sigmas = np.linspace(0.0, 1.0, KNOTS + 1)
        knots = [start]
        for sigma in sigmas[1:]:
            knots.append(self._follow(a, b, sigma, knots[-1]))
        return sigmas, np.array(knots)

    def _follow(self, a: int, b: int, sigma: float, start: np.ndarray) -> np.ndarray:
        """The IK solution at σ of the leg a → b from the neighbouring knot ``start``."""
        pa, pb = self.points[a], self.points[b]
        target = pa + sigma * (pb - pa)
        sol = self._ik.solve(target, start)
        if sol.converged:
            return sol.angles
        where = (
            f"the straight move from {self._label(a)} to {self._label(b)}, at "
            f"{100 * sigma:.0f} % of the way ({_fmt(target)} m),"
        )
        anywhere = self._anywhere(target, start)
        if not anywhere.converged:
            raise self._unreachable(where, anywhere)
        raise ConfigurationError(
            f"points: {where} cannot be followed within the joint limits from the posture the "
            f"move starts in: the IK gets {sol.distance:.4g} m close (the point is reachable in "
            f"another posture); add a point on the way, or give another seed"
        )

    def _refined(self, a: int, b: int, sigmas: np.ndarray, knots: np.ndarray) -> CubicSpline:
        """The spline Q(σ) through the knots, with knots added halfway wherever the frame on the
        spline leaves the straight line by more than :data:`PATH_TOLERANCE`."""
        pa, pb = self.points[a], self.points[b]
        for _ in range(REFINEMENTS):
            spline = CubicSpline(sigmas, knots, axis=0)
            mids = 0.5 * (sigmas[1:] + sigmas[:-1])
            off = [
                np.linalg.norm(self._ik.position(spline(m)) - (pa + m * (pb - pa))) for m in mids
            ]
            bad = np.flatnonzero(np.array(off) > PATH_TOLERANCE)
            if bad.size == 0:
                break
            new = [self._follow(a, b, mids[j], knots[j]) for j in bad]
            sigmas = np.insert(sigmas, bad + 1, mids[bad])
            knots = np.insert(knots, bad + 1, np.array(new), axis=0)
        return CubicSpline(sigmas, knots, axis=0)

    def _anywhere(self, target: np.ndarray, start: np.ndarray) -> Solution:
        """A solve from ``start``, then from 8 random poses (seed 0) if that fails: the first
        that converges, or the closest."""
        sol = self._ik.solve(target, start)
        rng = np.random.default_rng(0)
        lo, hi = np.maximum(self._ik.lo, -np.pi), np.minimum(self._ik.hi, np.pi)
        for _ in range(0 if sol.converged else 8):
            other = self._ik.solve(target, rng.uniform(lo, hi))
            if other.converged:
                return other
            sol = other if other.distance < sol.distance else sol
        return sol

    def _unreachable(self, where: str, sol: Solution) -> ConfigurationError:
        return ConfigurationError(
            f"points: {where} is out of reach of frame {self.frame!r} of the arm "
            f"{self.arm_name!r}: the closest the IK reached is {sol.distance:.4g} m away, at "
            f"{_fmt(sol.position)} m; move the point within reach"
        )

    def _label(self, index: int) -> str:
        return repr(self.names[index])

    def __call__(self, t: float) -> RefSample:
        """``(q_d, qd_d, qdd_d)`` at time ``t`` [s]."""
        k = int((t - self.t0) // self._period)
        k = 0 if k < 0 else min(k, len(self._splines) - 1)
        tau = float(t - self.t0 - k * self._period) / self.move_time
        if tau <= 0.0 or tau >= 1.0:
            hold = self.joint_poses[k if tau <= 0.0 else k + 1]
            zero = np.zeros(self.n)
            return RefSample(hold.copy(), zero, zero.copy())
        sigma, sigma_d, sigma_dd = _time_scaling(tau, self.move_time)
        breaks = self._breaks[k]
        i = min(bisect.bisect_right(breaks, sigma) - 1, len(breaks) - 2)
        x = sigma - breaks[i]
        # q = Σ c_m x^(3−m); q̇ = Q' σ̇; q̈ = Q'' σ̇² + Q' σ̈: one product with the basis rows
        x2, sd2 = x * x, sigma_d * sigma_d
        basis = np.array(
            [
                [x2 * x, x2, x, 1.0],
                [3.0 * x2 * sigma_d, 2.0 * x * sigma_d, sigma_d, 0.0],
                [
                    6.0 * x * sd2 + 3.0 * x2 * sigma_dd,
                    2.0 * sd2 + 2.0 * x * sigma_dd,
                    sigma_dd,
                    0.0,
                ],
            ]
        )
        q, v, a = basis @ self._coefficients[k][i]
        return RefSample(q, v, a)

    def task_sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The frame's target in task space at time ``t`` [s]: position [m], velocity [m/s] and
        acceleration [m/s²], shape (3,) each, exact (the straight line and its time scaling)."""
        k = int((t - self.t0) // self._period)
        k = 0 if k < 0 else min(k, len(self._splines) - 1)
        tau = float(t - self.t0 - k * self._period) / self.move_time
        pa, pb = self.points[self._route[k]], self.points[self._route[k + 1]]
        if tau <= 0.0 or tau >= 1.0:
            return (pa if tau <= 0.0 else pb).copy(), np.zeros(3), np.zeros(3)
        sigma, sigma_d, sigma_dd = _time_scaling(tau, self.move_time)
        d = pb - pa
        return pa + sigma * d, sigma_d * d, sigma_dd * d

    @property
    def start(self) -> np.ndarray:
        """The joint coordinates at the first point, shape (nv,)."""
        return self.joint_poses[0].copy()

    def __repr__(self) -> str:
        pts = dict(zip(self.names, self.points.tolist(), strict=True))
        return (
            f"CartesianPickAndPlace(arm={self.arm_name!r}, frame={self.frame!r}, points={pts}, "
            f"move_time={self.move_time:g}, dwell_time={self.dwell_time:g}, t0={self.t0:g})"
        )


def _points(points: Any) -> tuple[tuple[str, ...], np.ndarray]:
    """The points' names and values (k, 3), checked: k ≥ 2, every coordinate finite."""
    if isinstance(points, Mapping):
        names = [str(k) for k in points]
        values: Any = list(points.values())
    else:
        values = points
        names = [f"point{i}" for i in range(len(values))] if hasattr(values, "__len__") else []
    try:
        arr = np.array(values, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError("points: expected k >= 2 points of 3 coordinates [m]") from err
    if arr.ndim != 2 or arr.shape[0] < 2 or arr.shape[1] != 3:
        raise ConfigurationError(
            f"points: expected k >= 2 points of 3 coordinates (x, y, z) [m], got shape {arr.shape}"
        )
    for name, p in zip(names, arr, strict=True):
        if not np.isfinite(p).all():
            raise ConfigurationError(
                f"points: point {name!r} = {p.tolist()} is not finite; give 3 finite numbers [m]"
            )
    return tuple(names), frozen(arr)


def _time_scaling(tau: float, duration: float) -> tuple[float, float, float]:
    """σ, σ̇, σ̈ of the quintic time scaling 10τ³ − 15τ⁴ + 6τ⁵ at τ = t / duration."""
    sigma = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
    sigma_d = tau * tau * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration
    sigma_dd = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (duration * duration)
    return sigma, sigma_d, sigma_dd


def _fmt(p: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in p) + ")"
