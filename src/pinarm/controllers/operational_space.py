"""Operational-space (task-space) computed torque: a frame's position error obeys a PD law."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.controllers.model_based import ModelBasedController
from pinarm.controllers.spec import GainSpec
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample
from pinarm.references.cartesian import CartesianPickAndPlace


class OperationalSpaceController(ModelBasedController):
    """Resolved-acceleration control of a frame's position (Luh, Walker & Paul 1980, "Resolved-
    acceleration control of mechanical manipulators", IEEE TAC 25(3)), the computed torque of
    task space.

    With the frame's position p(q), its linear Jacobian J (world-aligned) and the target
    ``task.task_sample(t) = (x_d, ẋ_d, ẍ_d)`` of a :class:`~pinarm.CartesianPickAndPlace`:

    .. math::

        e_x = p - x_d, \\quad \\dot e_x = J \\dot q - \\dot x_d, \\quad
        \\ddot q_c = J^{+} (\\ddot x_d - K_d \\dot e_x - K_p e_x - \\dot J \\dot q)
            + (I - J^{+} J)\\, \\ddot q_n,

        \\ddot q_n = \\ddot q_d - K_{d,n} \\dot e - K_{p,n} e, \\qquad
        \\tau = \\hat M(q)\\, \\ddot q_c + \\hat h(q, \\dot q),

    with :math:`\\dot J \\dot q` the frame's classical acceleration at zero joint acceleration, and
    the joint reference ``ref`` (the task's own IK solution, e = q ⊖ q_d) tracked in the null
    space of J (a redundant arm's posture). With an exact model and J of full row rank, every
    axis of the task error obeys :math:`\\ddot e_x + K_d \\dot e_x + K_p e_x = 0` (critically
    damped for K_d = 2 √K_p); directions J cannot move (the paper's arm out of its plane) are left
    alone. Near a singularity J⁺ (pseudo-inverse, relative cut-off 1e-6) grows large: keep the task
    away from the workspace's boundary.

    Args:
        model_arm: the arm model the controller believes.
        task: the task-space reference (its frame and ``task_sample``).
        kp: K_p, one number or one per axis (x, y, z) [1/s²], ≥ 0.
        kd: K_d [1/s], ≥ 0.
        null_kp: K_p,n of the null-space posture, scalar or per joint [1/s²]; default 0.
        null_kd: K_d,n [1/s]; default 2 √K_p,n (0 when K_p,n is 0).
    """

    name = "operational-space CTC"
    GAINS = (
        GainSpec("kp", True, unit="1/s²", label="task-space proportional gain K_p", width=3),
        GainSpec("kd", True, unit="1/s", label="task-space derivative gain K_d", width=3),
        GainSpec("null_kp", True, unit="1/s²", label="null-space proportional gain K_p,n"),
        GainSpec("null_kd", True, unit="1/s", label="null-space derivative gain K_d,n"),
    )
    ROWS = True

    def __init__(
        self,
        model_arm: Arm,
        task: CartesianPickAndPlace,
        kp: npt.ArrayLike,
        kd: npt.ArrayLike,
        *,
        null_kp: npt.ArrayLike = 0.0,
        null_kd: npt.ArrayLike | None = None,
    ) -> None:
        super().__init__(model_arm)
        if not isinstance(task, CartesianPickAndPlace):
            raise ConfigurationError(
                f"task: expected a pinarm.CartesianPickAndPlace, got {type(task).__name__}"
            )
        if task.n != model_arm.nv:
            raise ConfigurationError(
                f"task: written for {task.n} joints, but the model arm {model_arm.name!r} has "
                f"{model_arm.nv}; build the task on the same arm"
            )
        self.task = task
        self.frame_id = model_arm.frame_id(task.frame)
        n = model_arm.nv
        kp_spec, kd_spec, null_kp_spec, null_kd_spec = self.GAINS
        self.kp = kp_spec.nominal(kp, n)
        self.kd = kd_spec.nominal(kd, n)
        self.null_kp = null_kp_spec.nominal(null_kp, n)
        self.null_kd = (
            2.0 * np.sqrt(self.null_kp) if null_kd is None else null_kd_spec.nominal(null_kd, n)
        )

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = M̂ q̈_c + ĥ with the resolved acceleration q̈_c (above), on rows (the kinematics
        row by row, then one batch of RNEA)."""
        g = self.row_gains
        x_d, xd_d, xdd_d = self.task.task_sample(t)
        a_null = ref.a - g["null_kd"] * (v - ref.v) - g["null_kp"] * self.error(q, ref.q)
        a = np.empty_like(a_null)
        for b in range(q.shape[0]):
            a[b] = self._resolved(q[b], v[b], x_d, xd_d, xdd_d, g["kp"][b], g["kd"][b], a_null[b])
        return self._rnea(q, v, a)

    def _resolved(
        self, q: np.ndarray, v: np.ndarray, x_d: np.ndarray, xd_d: np.ndarray, xdd_d: np.ndarray,
        kp: np.ndarray, kd: np.ndarray, a_null: np.ndarray,
    ) -> np.ndarray:  # fmt: skip
        """q̈_c of one row."""
        model, data, fid = self.model, self.data, self.frame_id
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        p = pin.updateFramePlacement(model, data, fid).translation
        bias = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
        e_x = p - x_d
        ed_x = jac @ v - xd_d
        a_task = xdd_d - kd * ed_x - kp * e_x - bias
        j_pinv = np.linalg.pinv(jac, rcond=1e-6)
        return j_pinv @ a_task + a_null - j_pinv @ (jac @ a_null)

    def __repr__(self) -> str:
        return (
            f"OperationalSpaceController(model_arm={self.model_arm.name!r}, "
            f"frame={self.task.frame!r}, kp={self.kp.tolist()}, kd={self.kd.tolist()})"
        )
