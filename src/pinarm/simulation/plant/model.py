"""The plant beyond the ideal arm: joint friction, rotor inertia (armature) and joint stops.

Friction, per joint i (smooth Coulomb, so that RK4 sees a differentiable right-hand side):

.. math::

    \\tau_{f,i}(\\dot q_i) = -b_i\\,\\dot q_i - F_{c,i}\\,\\tanh(\\dot q_i / v_s)

with viscous damping b [N·m·s/rad], Coulomb friction F_c [N·m] and the smoothing speed v_s
[rad/s] (default 0.01 rad/s: at |q̇| = 3 v_s the Coulomb term is 99.5 % of F_c). Near q̇ = 0 the
Coulomb term acts like a damper of F_c / v_s; RK4 stays stable for
dt < 2.78 v_s m / F_c, with m the smallest diagonal entry of M(q) (0.32 kg·m² on the paper's
arm: dt < 18 ms at F_c = 0.5 N·m).

Joint limits are enforced by an exact clamp and velocity reset (a perfectly inelastic stop)
after every integration step, not by stiff spring-damper stops: a stiff stop's penetration and
its stability both depend on a stiffness chosen against dt and the link inertia, while the clamp
never lets a recorded q pass the limit (tolerance 0) and needs no parameter.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import broadcast, gain
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError

FrictionLaw = Callable[[np.ndarray], np.ndarray]
"""τ_f(q̇): the friction torque at a joint velocity, shape (nv,) [N·m]."""


@dataclass(frozen=True)
class Friction:
    """Joint friction (and rotor inertia) of the plant, for :func:`pinarm.simulate`'s ``friction``.

    τ_f = −b q̇ − F_c tanh(q̇ / v_s) per joint (see :mod:`pinarm.simulation.plant`); the
    controller does not know it.

    Args:
        viscous: b, viscous damping, a number or one per joint [N·m·s/rad], ≥ 0.
        coulomb: F_c, Coulomb friction, a number or one per joint [N·m], ≥ 0.
        v_s: the smoothing speed of the Coulomb term [rad/s], > 0.
        armature: rotor inertia added to the diagonal of M(q) (Pinocchio's ``model.armature``,
            which ABA honours), a number or one per joint [kg·m²], ≥ 0.

    Examples:
        >>> import pinarm
        >>> pinarm.Friction(viscous=0.1, coulomb=0.5)
        Friction(viscous=0.1, coulomb=0.5, v_s=0.01, armature=0.0)
    """

    viscous: npt.ArrayLike = 0.0
    coulomb: npt.ArrayLike = 0.0
    v_s: float = 0.01
    armature: npt.ArrayLike = 0.0

    def __post_init__(self) -> None:
        for name in ("viscous", "coulomb", "armature"):
            gain(getattr(self, name), f"Friction {name}")
        gain(self.v_s, "Friction v_s", positive=True)


@dataclass(frozen=True)
class PlantFriction:
    """Friction resolved for one arm: arrays of shape (nv,)."""

    viscous: np.ndarray
    coulomb: np.ndarray
    v_s: float
    armature: np.ndarray

    def law(self) -> FrictionLaw | None:
        """The fastest τ_f(q̇) for these parameters, or ``None`` when both terms are zero."""
        nb, nfc, inv = -self.viscous, -self.coulomb, 1.0 / self.v_s
        if not nfc.any():
            return None if not nb.any() else (lambda v: nb * v)
        if not nb.any():
            return lambda v: nfc * np.tanh(v * inv)
        return lambda v: nb * v + nfc * np.tanh(v * inv)


def urdf_dynamics(arm: Arm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(damping, friction, armature) of the URDF's ``<dynamics>``, shape (nv,) each.

    The one place that reads them: ``Arm.damping`` / ``Arm.friction`` / ``Arm.armature`` where
    the arm has them, else Pinocchio's ``model.damping`` / ``model.friction`` /
    ``model.armature`` (its URDF parser fills the first two from ``<dynamics>``).
    """
    model = arm.model
    return tuple(  # type: ignore[return-value]
        np.array(getattr(arm, name, getattr(model, name)), dtype=float)
        for name in ("damping", "friction", "armature")
    )


def resolve_friction(arm: Arm, friction: Any) -> PlantFriction | None:
    """``friction`` of :func:`pinarm.simulate` (``None``, ``"urdf"`` or a :class:`Friction`)."""
    if friction is None:
        return None
    nv = arm.nv
    if isinstance(friction, str):
        if friction != "urdf":
            raise ConfigurationError(
                f"friction: expected None, 'urdf' or a pinarm.Friction(...), got {friction!r}"
            )
        damping, coulomb, armature = urdf_dynamics(arm)
        extra = armature - np.array(arm.model.armature, dtype=float)
        return PlantFriction(damping, coulomb, Friction.v_s, np.maximum(extra, 0.0))
    if not isinstance(friction, Friction):
        raise ConfigurationError(
            f"friction: expected None, 'urdf' or a pinarm.Friction(...), "
            f"got {type(friction).__name__}"
        )

    def arr(name: str) -> np.ndarray:
        return broadcast(gain(getattr(friction, name), f"Friction {name}"), nv, f"Friction {name}")

    return PlantFriction(arr("viscous"), arr("coulomb"), float(friction.v_s), arr("armature"))


def plant_model(model: pin.Model, friction: PlantFriction | None) -> pin.Model:
    """``model``, or a copy with the friction's armature added to ``model.armature``."""
    if friction is None or not friction.armature.any():
        return model
    plant = pin.Model(model)
    plant.armature = np.array(model.armature, dtype=float) + friction.armature
    return plant


class Event(NamedTuple):
    """A limit hit at time ``t`` [s]: ``kind`` is ``"lower"`` or ``"upper"`` (a position stop
    reached) or ``"velocity"`` (|q̇| rose above the URDF's velocity limit); ``value`` is the
    joint's velocity then [rad/s] (at a stop: the impact speed, before the reset)."""

    t: float
    joint: str
    kind: str
    value: float


class Stops:
    """Joint limits for the loops: clamp q to [lower, upper] after a step, zero the velocity that
    points out of the range, and record each hit (and each velocity-limit excess) once, when it
    starts.

    Joints with one configuration coordinate and lower < upper are limited (a URDF joint whose
    lower and upper limits are equal is read as having no limit); continuous joints are not.
    """

    def __init__(self, arm: Arm, q0: np.ndarray, dt: float) -> None:
        model = arm.model
        nq = arm.nq
        self.lo, self.hi = np.full(nq, -np.inf), np.full(nq, np.inf)
        self.v_of_q = np.full(nq, -1)
        for j in range(1, model.njoints):
            iq, iv = model.joints[j].idx_q, model.joints[j].idx_v
            lo, hi = model.lowerPositionLimit[iq], model.upperPositionLimit[iq]
            if model.joints[j].nq == 1 and lo < hi:
                self.lo[iq], self.hi[iq], self.v_of_q[iq] = lo, hi, iv
        bad = np.flatnonzero((q0 < self.lo) | (q0 > self.hi))
        if bad.size:
            iq = int(bad[0])
            name = self._name(arm, int(self.v_of_q[iq]))
            raise ConfigurationError(
                f"joint_limits=True: the start pose has joint {name!r} at {q0[iq]:.6g}, outside "
                f"its limits [{self.lo[iq]:.6g}, {self.hi[iq]:.6g}]; start inside them"
            )
        vel = np.array(arm.velocity_limit, dtype=float)
        self.vmax = np.where((vel > 0) & np.isfinite(vel), vel, np.inf)
        self.names = [self._name(arm, i) for i in range(arm.nv)]
        self.dt = dt
        self.pressed = np.zeros(nq, dtype=bool)
        self.fast = np.zeros(arm.nv, dtype=bool)
        self.any_pressed = self.any_fast = False
        slowest = float(self.vmax.min()) if arm.nv else np.inf
        self.vmin2 = slowest * slowest  # |v_j| > vmax_j implies v·v > min(vmax)²
        self.events: list[Event] = []

    @staticmethod
    def _name(arm: Arm, iv: int) -> str:
        return arm.joint_names[iv] if len(arm.joint_names) == arm.nv else f"v[{iv}]"

    def __call__(self, i: int, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The state after step ``i`` (time i · dt), clamped; records the events of that time."""
        if self.any_pressed or (q > self.hi).any() or (q < self.lo).any():
            q, v = self._clamp(i * self.dt, q, v)
        if self.any_fast or v.dot(v) > self.vmin2:
            fast = np.abs(v) > self.vmax
            for iv in np.flatnonzero(fast & ~self.fast):
                ev = Event(i * self.dt, self.names[iv], "velocity", float(v[iv]))
                self.events.append(ev)
            self.fast, self.any_fast = fast, bool(fast.any())
        return q, v

    def _clamp(self, t: float, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        up, down = q > self.hi, q < self.lo
        hit = up | down
        v = v.copy()
        for iq in np.flatnonzero(hit):
            iv = int(self.v_of_q[iq])
            kind = "upper" if up[iq] else "lower"
            if not self.pressed[iq]:
                self.events.append(Event(t, self.names[iv], kind, float(v[iv])))
            if (v[iv] > 0.0) if up[iq] else (v[iv] < 0.0):
                v[iv] = 0.0
        self.pressed, self.any_pressed = hit, bool(hit.any())
        return np.minimum(np.maximum(q, self.lo), self.hi), v
