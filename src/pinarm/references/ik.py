"""Closed-loop inverse kinematics of a frame's position: damped least squares on Pinocchio's
``computeFrameJacobian``, within the joint limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm

TOLERANCE = 1e-10
"""A position counts as reached when the frame is this close to it [m]."""

DAMPING = 1e-3
"""λ of the damped least squares step J^T (J J^T + λ² I)^-1 e [m]."""

MAX_ITERATIONS = 200
"""Iterations of one solve before it gives up."""


def joint_bounds(arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    """The joint limits in joint coordinates, shape (nv,) each; ±inf where a joint has none
    (:meth:`pinarm.Arm.joint_limits`)."""
    return arm.joint_limits()


@dataclass
class Solution:
    """One solve: the joint coordinates found, and how far the frame is from the target there.

    Attributes:
        angles: joint coordinates from the neutral pose, shape (nv,) [rad or m].
        position: where the frame is at ``angles`` [m], shape (3,).
        distance: |target − position| [m].
        converged: ``distance`` ≤ :data:`TOLERANCE`.
    """

    angles: np.ndarray
    position: np.ndarray
    distance: float
    converged: bool


class PositionIK:
    """Place one frame's origin at a point, by closed-loop IK on the joint coordinates θ.

    Every iteration, with e = target − p(θ) and J the frame's linear Jacobian (world-aligned),

    .. math::

        \\theta \\leftarrow \\mathrm{clip}\\big(\\theta + J^T (J J^T + \\lambda^2 I)^{-1} e,\\
            \\theta_{lo},\\ \\theta_{hi}\\big),

    damped least squares (λ = :data:`DAMPING`: the minimum-norm step away from singularities, a
    bounded one near them), with the joint limits enforced by the clip. A solve stops when
    |e| ≤ :data:`TOLERANCE` or after :data:`MAX_ITERATIONS`. A redundant arm's answer depends on
    where the solve starts (the step is the smallest that reaches the target).

    Args:
        arm: the arm.
        frame: the frame whose origin is placed.
    """

    def __init__(self, arm: Arm, frame: str) -> None:
        self.arm = arm
        self.frame = frame
        self.frame_id = arm.frame_id(frame)
        self.model = arm.model
        self.data = self.model.createData()
        self.lo, self.hi = joint_bounds(arm)

    def __getstate__(self) -> dict[str, object]:
        """Pickle without the scratch ``data`` (rebuilt on unpickling) or the model, which the arm
        pickles (also with mimic joints, see :func:`pinarm.arm.mimic.model_state`)."""
        state = dict(self.__dict__)
        del state["data"], state["model"]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self.model = self.arm.model
        self.data = self.model.createData()

    def position(self, angles: np.ndarray) -> np.ndarray:
        """The frame's origin in the world at the joint coordinates ``angles`` [m], shape (3,)."""
        pin.forwardKinematics(self.model, self.data, self.arm.configuration(angles))
        return np.array(pin.updateFramePlacement(self.model, self.data, self.frame_id).translation)

    def solve(self, target: np.ndarray, start: np.ndarray) -> Solution:
        """Iterate from the joint coordinates ``start`` toward ``target`` [m]; the closest point
        found is returned whether or not it converged."""
        model, data, fid = self.model, self.data, self.frame_id
        theta = np.clip(np.asarray(start, dtype=float), self.lo, self.hi)
        best: Solution | None = None
        damping = np.eye(3) * DAMPING**2
        for _ in range(MAX_ITERATIONS):
            q = self.arm.configuration(theta)
            pin.forwardKinematics(model, data, q)
            p = np.array(pin.updateFramePlacement(model, data, fid).translation)
            err = target - p
            dist = float(np.linalg.norm(err))
            if best is None or dist < best.distance:
                best = Solution(theta.copy(), p, dist, dist <= TOLERANCE)
            if dist <= TOLERANCE:
                break
            jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            step = jac.T @ np.linalg.solve(jac @ jac.T + damping, err)
            theta = np.clip(theta + step, self.lo, self.hi)
        assert best is not None
        return best
