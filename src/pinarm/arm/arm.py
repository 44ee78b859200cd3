"""The :class:`Arm`: one object that owns a Pinocchio model and exposes its dynamics terms.

Conventions: joint positions ``q`` [rad or m] are either the model's configuration (``nq``
entries, Pinocchio's: a continuous joint is its (cos θ, sin θ) pair) or the joint positions
(``nv`` entries: angles and displacements from the neutral pose); every method tells them apart by
their length. Velocities ``v`` [rad/s or m/s], accelerations ``a`` and torques ``tau`` [N·m or N]
have ``nv`` entries; :attr:`Arm.position_units` and friends give each entry's unit. The equation
of motion is

.. math::

    \\tau = M(q)\\,\\ddot q + C(q, \\dot q)\\,\\dot q + g(q).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import vector
from pinarm.arm import chart, units, variants
from pinarm.arm.dynamics import DynamicsTerms
from pinarm.arm.mimic import Mimic, forward_dynamics
from pinarm.errors import ConfigurationError, FrameNotFound, ShapeError

GeometryLoader = Callable[[pin.Model, pin.GeometryType], pin.GeometryModel]
"""Builds a model's visual or collision geometry (:func:`~pinarm.arm.load.arm_from_document`)."""


class Arm(DynamicsTerms):
    """A fixed-base robot arm: Pinocchio's model and data, and the dynamics terms as methods.

    Build one with :func:`pinarm.load_arm`. Every method checks its inputs (size and finiteness) and
    returns a fresh array that the caller may keep (Pinocchio's Python bindings copy their results
    out of ``data``; ``tests/test_arm_inputs.py`` checks it). The dynamics terms (M, h, g, C, the
    inverse and forward dynamics, the energies) and frame positions are written in
    :class:`~pinarm.arm.dynamics.DynamicsTerms`, its base class.

    Attributes:
        model: Pinocchio's ``Model``.
        data: Pinocchio's ``Data`` for ``model``, used as scratch space by the methods.
        name: the robot's name from the URDF.
        urdf_path: the URDF file the arm was loaded from, or ``None``.
        nq: size of a configuration vector.
        nv: size of a velocity, acceleration or torque vector (the degrees of freedom).
        joint_names: the names of the moving joints, in model order (one per velocity entry for
            1-dof joints; a mimic joint, which follows its leader, is not one of them).
        ee_frame: the name of the end-effector frame.
        joint_axes: every moving joint's URDF type and axis, by name.
        damping: each joint's viscous damping from the URDF's ``<dynamics damping>``, shape (nv,)
            [N·m·s/rad, or N·s/m for a prismatic joint]; 0 where the file gives none.
        friction: each joint's dry (Coulomb) friction from ``<dynamics friction>``, shape (nv,)
            [N·m or N].
        mimic_joints: each mimic joint that follows its leader, name → (leader, multiplier,
            offset): q_m = multiplier · q_leader + offset; it has no entry in q, v or τ.
        armature: each joint's reflected rotor inertia from ``<dynamics armature>`` (an
            extension some tools write), shape (nv,) [kg·m² or kg].

        The three are read and exposed, not applied: :meth:`mass_matrix`, the dynamics terms and
        :func:`pinarm.simulate`'s plant do not include them.
        link_masses: the mass of every URDF link [kg], as read from the file, scaled by
            :meth:`with_scaled_masses`, with an entry ``"payload at FRAME"`` per
            :meth:`with_payload`.
        joint_kinds: ``"rotation"`` (revolute, continuous) or ``"translation"`` (prismatic) per
            velocity entry, shape (nv,).
        position_units, velocity_units, acceleration_units, effort_units: the unit of each
            entry, shape (nv,): ``"rad"``, ``"rad/s"``, ``"rad/s²"``, ``"N·m"`` for a rotation,
            ``"m"``, ``"m/s"``, ``"m/s²"``, ``"N"`` for a translation.
    """

    def __init__(
        self,
        model: pin.Model,
        *,
        name: str | None = None,
        urdf_path: str | Path | None = None,
        ee_frame: str | None = None,
        geometry_loader: GeometryLoader | None = None,
        link_masses: dict[str, float] | None = None,
        joint_axes: dict[str, tuple[str, tuple[float, float, float]]] | None = None,
        armature: dict[str, float] | None = None,
        mimic: Mimic | None = None,
        mimic_joints: dict[str, tuple[str, float, float]] | None = None,
    ) -> None:
        self.model = model
        self.data = model.createData()
        self.name: str = name if name is not None else str(model.name)
        self.urdf_path = Path(urdf_path) if urdf_path is not None else None
        self.nq: int = int(model.nq)
        self.nv: int = int(model.nv)
        self.joint_names: tuple[str, ...] = tuple(
            name for name, joint in zip(model.names[1:], model.joints[1:], strict=True) if joint.nv
        )
        self._mimic = mimic
        self.mimic_joints = dict(mimic_joints or {}) if mimic is not None else {}
        self._aba = forward_dynamics(model)
        self._frame_ids = chart.frame_index(model)
        self._geometry_loader = geometry_loader
        self._geometry: dict[str, pin.GeometryModel] = {}
        self.link_masses: dict[str, float] = dict(link_masses or {})
        self.joint_axes = dict(joint_axes or {})
        self.damping = np.array(model.damping, dtype=float)
        self.friction = np.array(model.friction, dtype=float)
        self.armature = np.zeros(self.nv)
        for name, value in (armature or {}).items():
            if model.existJointName(name):
                joint = model.joints[model.getJointId(name)]
                self.armature[joint.idx_v : joint.idx_v + joint.nv] = value
        self.joint_kinds: tuple[str, ...] = units.joint_kinds(model)
        self.position_units = units.units(self.joint_kinds, "position")
        self.velocity_units = units.units(self.joint_kinds, "velocity")
        self.acceleration_units = units.units(self.joint_kinds, "acceleration")
        self.effort_units = units.units(self.joint_kinds, "effort")
        self.ee_frame: str = ee_frame if ee_frame is not None else chart.default_ee_frame(model)
        self._ee_id = self.frame_id(self.ee_frame)

    def __getstate__(self) -> dict[str, object]:
        """Pickle the model (payload and mass-scale variants included), not ``data`` or the
        geometry, which are rebuilt (the geometry on first use, from the URDF text)."""
        state = dict(self.__dict__)
        del state["data"], state["_aba"]
        state["_geometry"] = {}
        if self._mimic is not None:  # rebuilt from the full model (see Mimic.mimic_model)
            state["model"] = None
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        if self._mimic is not None:
            self.model = self._mimic.mimic_model(self.mimic_joints)
        self.data = self.model.createData()
        self._aba = forward_dynamics(self.model)

    def __repr__(self) -> str:
        return (
            f"Arm(name={self.name!r}, nq={self.nq}, nv={self.nv}, "
            f"joints={list(self.joint_names)}, gravity={self.gravity_magnitude:g} m/s²)"
        )

    # -- limits and constants -------------------------------------------------------------------

    @property
    def lower(self) -> np.ndarray:
        """Lower joint position limits, shape (nq,) [rad or m]; ``-inf`` where unbounded."""
        return np.array(self.model.lowerPositionLimit, dtype=float)

    @property
    def upper(self) -> np.ndarray:
        """Upper joint position limits, shape (nq,) [rad or m]; ``+inf`` where unbounded."""
        return np.array(self.model.upperPositionLimit, dtype=float)

    @property
    def effort_limit(self) -> np.ndarray:
        """Joint effort limits from the URDF, shape (nv,) [N·m or N]."""
        return np.array(self.model.effortLimit, dtype=float)

    @property
    def velocity_limit(self) -> np.ndarray:
        """Joint velocity limits from the URDF, shape (nv,) [rad/s or m/s]."""
        return np.array(self.model.velocityLimit, dtype=float)

    @property
    def gravity_magnitude(self) -> float:
        """The magnitude of the gravity vector [m/s²]; gravity points along −z."""
        return float(np.linalg.norm(self.model.gravity.linear))

    @property
    def moving_mass(self) -> float:
        """The mass carried by the joints [kg] (links fixed to the world excluded)."""
        return float(sum(inertia.mass for inertia in self.model.inertias[1:]))

    @property
    def total_mass(self) -> float:
        """The mass of every link of the robot, base included [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def frame_names(self) -> tuple[str, ...]:
        """The names of every frame of the model (links, joints, fixed frames)."""
        return tuple(frame.name for frame in self.model.frames)

    def frame_id(self, frame: str) -> int:
        """The index of a frame in ``model.frames``; raises :class:`FrameNotFound`."""
        if not isinstance(frame, str):
            raise ConfigurationError(
                f"frame: expected a frame name (str), got {type(frame).__name__} {frame!r}; "
                f"the arm's frames are: {', '.join(self.frame_names)}"
            )
        try:
            return self._frame_ids[frame]
        except KeyError:
            raise FrameNotFound(frame, self.frame_names) from None

    # -- configurations -------------------------------------------------------------------------

    def neutral(self) -> np.ndarray:
        """The neutral configuration, shape (nq,) (all joint angles zero)."""
        return np.array(pin.neutral(self.model))

    def angles(self, q: npt.ArrayLike) -> np.ndarray:
        """Joint coordinates of a configuration, measured from the neutral pose, shape (nv,).

        For an arm of revolute and prismatic joints (nq = nv) this is ``q`` itself; a continuous
        joint's (cos θ, sin θ) pair becomes its angle θ in (−π, π] [rad or m]. Joint positions
        (nv,) come back as they are.
        """
        x = np.asarray(q, dtype=np.float64)
        if self.nq != self.nv and x.shape == (self.nv,):
            return x.copy()
        return chart.angles(self.model, q)

    def configuration(self, angles: npt.ArrayLike) -> np.ndarray:
        """The configuration of joint coordinates from the neutral pose, shape (nq,); the inverse
        of :meth:`angles` (a continuous joint's angle becomes its (cos θ, sin θ) pair)."""
        return chart.configuration(self.model, angles)

    def trajectory_angles(self, configurations: npt.ArrayLike) -> np.ndarray:
        """The joint positions of a sampled trajectory, rows (N, nq) → (N, nv) [rad or m]: each
        row's :meth:`angles`, a continuous joint's angle unwrapped along the rows so that it
        turns past ±π without jumping."""
        return chart.trajectory_angles(self.model, configurations)

    def joint_error(self, q: npt.ArrayLike, q_d: npt.ArrayLike) -> np.ndarray:
        """The position error e = q ⊖ q_d, shape (nv,) [rad or m].

        ``q − q_d`` for an arm with nq = nv; for continuous joints Pinocchio's ``difference``
        (the angle wrapped to (−π, π]). ``q`` and ``q_d`` are each a configuration (nq,) or
        joint positions (nv,). Stacked rows (N, nq) or (N, nv) give one error per row, shape
        (N, nv).
        """
        x = np.asarray(q, dtype=np.float64)
        if self.nq != self.nv and x.shape[-1:] == (self.nv,):
            rows = x.reshape(-1, self.nv)
            x = np.array([self.configuration(r) for r in rows]).reshape(*x.shape[:-1], self.nq)
        return chart.joint_error(self.model, x, q_d)

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        """A configuration drawn uniformly within the joint limits, shape (nq,).

        Unbounded joints (continuous) are drawn in [−π, π]. Deterministic for a seeded ``rng``.
        """
        lo, hi = self.tangent_limits()
        return self.configuration(rng.uniform(lo, hi))

    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits of :meth:`angles`, shape (nv,) each [rad or m];
        ``∓inf`` for a joint without limits (continuous joints)."""
        return chart.joint_limits(self.model)

    def tangent_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of :meth:`angles`, shape (nv,) each: the joint limits clipped to
        [−π, π], and [−π, π] for a joint without limits (the range random poses are drawn from)."""
        return chart.tangent_limits(self.model)

    def as_configuration(self, q: npt.ArrayLike) -> np.ndarray:
        """``q`` as a configuration, shape (nq,): a configuration as it is, joint positions (nv,)
        through :meth:`configuration` (the two have different lengths when nq ≠ nv).

        Raises:
            ShapeError: ``q`` has neither nq nor nv entries.
            NonFiniteError: ``q`` holds NaN or infinity.
        """
        if self.nq == self.nv:
            return vector(q, self.nq, "q")
        try:
            shape = np.shape(q)
        except ValueError:  # ragged: let vector say what is wrong
            return vector(q, self.nq, "q")
        if shape == (self.nv,):
            return self.configuration(vector(q, self.nv, "q"))
        if shape != (self.nq,):
            raise ShapeError(
                f"q (a configuration (nq={self.nq},) or joint positions (nv={self.nv},))",
                (self.nq,),
                shape,
            )
        return vector(q, self.nq, "q")

    # -- geometry -------------------------------------------------------------------------------

    @property
    def visual_model(self) -> pin.GeometryModel:
        """Pinocchio's visual ``GeometryModel`` (built on first use; meshes that were not found
        are skipped)."""
        return self._geometry_model("visual")

    @property
    def collision_model(self) -> pin.GeometryModel:
        """Pinocchio's collision ``GeometryModel`` (built on first use)."""
        return self._geometry_model("collision")

    def _geometry_model(self, kind: str) -> pin.GeometryModel:
        if kind not in self._geometry:
            if self._geometry_loader is None:
                self._geometry[kind] = pin.GeometryModel()
            else:
                geom_type = (
                    pin.GeometryType.VISUAL if kind == "visual" else pin.GeometryType.COLLISION
                )
                self._geometry[kind] = self._geometry_loader(self.model, geom_type)
        return self._geometry[kind]

    # -- variants for model mismatch ------------------------------------------------------------

    def copy(self) -> Arm:
        """A deep copy of the arm with its own model and data."""
        return self._with_model(pin.Model(self.model), self.link_masses)

    def with_payload(self, mass: float, frame: str | None = None) -> Arm:
        """A copy of the arm carrying a point mass at a frame (default: the end effector).

        Args:
            mass: the payload [kg], ≥ 0.
            frame: the frame at whose origin the point mass sits; default ``ee_frame``.

        Returns:
            A new :class:`Arm`; this one is unchanged.
        """
        mass = variants.payload_mass(mass)
        fid = self.frame_id(frame if frame is not None else self.ee_frame)
        arm = self._with_model(*variants.add_payload(self.model, self.link_masses, fid, mass))
        arm.name = f"{self.name}+{mass:g}kg"
        return arm

    def with_scaled_masses(self, scale: float | Sequence[float] | np.ndarray) -> Arm:
        """A copy of the arm whose moving bodies' masses and inertias are multiplied by ``scale``.

        Args:
            scale: one factor for every body, or one per joint (shape (njoints,)), each ≥ 0.
        """
        return self._with_model(
            *variants.scale_masses(self.model, self.link_masses, self._frame_ids, scale)
        )

    def _with_model(self, model: pin.Model, link_masses: dict[str, float]) -> Arm:
        arm = Arm(
            model,
            name=self.name,
            urdf_path=self.urdf_path,
            ee_frame=self.ee_frame,
            geometry_loader=self._geometry_loader,
            link_masses=link_masses,
            joint_axes=self.joint_axes,
            armature=self._armature_by_joint(),
            mimic=None if self._mimic is None else self._mimic.with_inertias(model),
            mimic_joints=self.mimic_joints,
        )
        arm._geometry = self._geometry
        return arm

    def _armature_by_joint(self) -> dict[str, float]:
        return {
            name: float(self.armature[joint.idx_v])
            for name, joint in zip(self.model.names[1:], self.model.joints[1:], strict=True)
            if joint.nv == 1
        }
