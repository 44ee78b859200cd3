"""The identification model: τ = Y(q, q̇, q̈) θ, Pinocchio's joint-torque regressor with friction
and armature columns.

.. math::

    \\tau_i = \\sum_j Y_{ij}(q, \\dot q, \\ddot q)\\, \\pi_j
              + f_{v,i}\\, \\dot q_i + f_{c,i} \\tanh(\\dot q_i / v_s) + o_i + J_{a,i}\\, \\ddot q_i

Per moving body (Pinocchio's ``computeJointTorqueRegressor``, the body's inertia about its joint
frame): ``m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`` [kg, kg·m, kg·m²]. Per joint, as chosen:
viscous friction f_v, Coulomb friction f_c (smoothed as the plant's, :mod:`pinarm.simulation.plant`),
a torque offset o and the armature J_a (rotor inertia).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.simulation.plant import Friction, urdf_dynamics

INERTIAL = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
"""A body's ten parameters in Pinocchio's order (``Inertia.toDynamicParameters``)."""

FRICTION_TERMS = ("viscous", "coulomb", "offset")
"""The friction terms ``friction=`` may combine with ``+`` (or ``"none"``)."""

V_S = float(Friction.v_s)
"""The smoothing speed of the Coulomb column [rad/s], the plant's (one definition)."""


def friction_terms(friction: str | None) -> tuple[str, ...]:
    """``"viscous+coulomb"`` → ``("viscous", "coulomb")``; ``"none"``, ``""`` or ``None`` → ()."""
    if friction is None:
        return ()
    if not isinstance(friction, str):
        raise ConfigurationError(
            f"friction: expected terms joined by '+' from {', '.join(FRICTION_TERMS)} "
            f"(or 'none'), got {type(friction).__name__}"
        )
    text = friction.strip().lower()
    if text in ("", "none"):
        return ()
    terms = [t.strip() for t in text.split("+")]
    bad = [t for t in terms if t not in FRICTION_TERMS]
    if bad:
        raise ConfigurationError(
            f"friction: unknown term {bad[0]!r} in {friction!r}; use terms joined by '+' from "
            f"{', '.join(FRICTION_TERMS)}, or 'none'"
        )
    return tuple(t for t in FRICTION_TERMS if t in terms)


def body_links(arm: Arm) -> tuple[str, ...]:
    """The URDF link of each moving body (the child link of joint j, for j = 1 … njoints − 1)."""
    model = arm.model
    names: list[str] = []
    for j in range(1, model.njoints):
        frames = [
            f.name for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == j
        ]
        names.append(frames[0] if frames else model.names[j])
    return tuple(names)


@dataclass(frozen=True)
class Regressor:
    """The columns of the identification model for one arm.

    Attributes:
        arm: the arm whose structure (kinematics) is used; its inertias are not.
        friction: the friction terms, a subset of :data:`FRICTION_TERMS`.
        armature: whether the armature is a column.
        names: one name per column: ``LINK.PARAM`` for the bodies, ``JOINT.TERM`` for friction
            and armature.
    """

    arm: Arm
    friction: tuple[str, ...]
    armature: bool

    @property
    def n_inertial(self) -> int:
        """The number of body columns, 10 per moving body."""
        return 10 * (self.arm.model.njoints - 1)

    @property
    def joint_terms(self) -> tuple[str, ...]:
        """The per-joint terms, in column order (friction, then ``"armature"``)."""
        return (*self.friction, *(("armature",) if self.armature else ()))

    @property
    def names(self) -> tuple[str, ...]:
        """The column names."""
        inertial = [f"{link}.{p}" for link in body_links(self.arm) for p in INERTIAL]
        joints = [f"{j}.{t}" for t in self.joint_terms for j in self.arm.joint_names]
        return (*inertial, *joints)

    def matrix(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray, coulomb: np.ndarray | None = None
    ) -> np.ndarray:
        """The stacked regressor, rows (N·nv, p): sample k's torques are rows k·nv … k·nv + nv − 1.

        Args:
            q: joint positions, shape (N, nv) [rad or m] (angles from the neutral pose).
            v: joint velocities, shape (N, nv).
            a: joint accelerations, shape (N, nv).
            coulomb: the Coulomb column's signal, shape (N, nv), when it is not tanh(q̇ / v_s)
                itself (the data's low-passed one, :func:`pinarm.identify.data.prepare`).
        """
        arm, model = self.arm, self.arm.model
        n, nv = q.shape[0], arm.nv
        data = model.createData()
        conf = q if arm.nq == nv else np.array([arm.configuration(row) for row in q])
        body = np.empty((n, nv, self.n_inertial))
        regress = pin.computeJointTorqueRegressor
        for k in range(n):
            body[k] = regress(model, data, conf[k], v[k], a[k])
        extra = []
        eye = np.eye(nv)
        for term in self.joint_terms:
            signal = {
                "viscous": v,
                "coulomb": np.tanh(v / V_S) if coulomb is None else coulomb,
                "offset": np.ones_like(v),
                "armature": a,
            }[term]
            extra.append(signal[:, :, None] * eye[None, :, :])  # (N, nv, nv): diagonal per sample
        full = np.concatenate([body, *extra], axis=2) if extra else body
        return full.reshape(n * nv, -1)

    def prior(self) -> np.ndarray:
        """The arm's own parameters in column order (its URDF's inertias and ``<dynamics>``;
        offsets 0): the prior of the consistent estimate and the start of the search."""
        model = self.arm.model
        body = [
            np.asarray(model.inertias[j].toDynamicParameters()) for j in range(1, model.njoints)
        ]
        damping, coulomb, armature = urdf_dynamics(self.arm)
        values = {"viscous": damping, "coulomb": coulomb, "offset": np.zeros(self.arm.nv),
                  "armature": armature}  # fmt: skip
        return np.concatenate([*body, *(values[t] for t in self.joint_terms)])
