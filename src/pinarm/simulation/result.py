"""The :class:`SimulationResult` of :func:`pinarm.simulate`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from pinarm.simulation.plant import Event


class SwitchingLaw(NamedTuple):
    """A sliding-mode controller's law: ``switching`` (``"sign"``, ``"sat"``, ``"tanh"``), Λ
    [1/s], K [rad/s²] and Φ [rad/s], per joint (read by :func:`pinarm.metrics.verdict`)."""

    switching: str
    lam: np.ndarray
    k: np.ndarray
    phi: np.ndarray


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A closed-loop run, sampled every integration step ``dt`` (arrays are read-only).

    Row i belongs to time ``t[i]``: the state there, the torque applied from there to the next
    sample (zero-order hold), and the acceleration that torque produces at the state.

    Attributes:
        t: sample times, shape (N,) [s], ``t[i] = i · dt``.
        q: joint positions, shape (N, nv) [rad or m]: angles and displacements from the
            neutral pose, a continuous joint's angle unwrapped over time (see ``configuration``
            for Pinocchio's vectors).
        v: joint velocities, shape (N, nv) [rad/s or m/s].
        a: joint accelerations, shape (N, nv) [rad/s²], from ABA at (q, v, τ + τ_ext + τ_f)
            (τ_f: the plant's friction, if any); at a stop (``joint_limits``) the unconstrained
            acceleration, which the clamp then cancels.
        tau: the controller's torque after the torque limit, shape (N, nv) [N·m]; held between
            control updates.
        q_ref: desired positions, shape (N, nv) [rad or m] (angles from the neutral pose).
        v_ref: desired velocities, shape (N, nv) [rad/s].
        a_ref: desired accelerations, shape (N, nv) [rad/s²].
        e: the tracking error e = q ⊖ q_ref, shape (N, nv) [rad] (``q − q_ref`` when
            ``nq == nv``; Pinocchio's ``difference``, angles wrapped to (−π, π], otherwise).
        s: the controller's sliding variable at the last control update, shape (N, nv)
            [rad/s], or ``None`` for a controller without one.
        success: ``False`` if the run stopped early because the state blew up.
        message: what happened, with the time and the joint when the run failed.
        tau_cmd: the controller's torque before the limit, shape (N, nv) [N·m], or ``None``
            when no torque limit was given (then it equals ``tau``).
        tau_ext: the external disturbance torque, shape (N, nv) [N·m], or ``None``.
        controller: the controller's name.
        integrator: ``"rk4"``, ``"euler"`` or ``"adaptive"``.
        dt: the integration (and sampling) step [s].
        control_dt: the control period [s], a multiple of ``dt``.
        joint_names: the names of the moving joints.
        tau_friction: the plant's friction torque τ_f at each sample, shape (N, nv) [N·m], or
            ``None`` without ``friction`` (``a`` includes it).
        q_measured: the positions the controller saw (noisy, quantised, delayed), as joint
            positions like ``q``, shape (N, nv), held between control updates, or ``None``
            without a ``sensor``.
        v_measured: the velocities the controller saw, shape (N, nv) [rad/s], or ``None``.
        events: the joint-limit hits (:class:`~pinarm.simulation.plant.Event`: time, joint,
            kind, velocity), in time order; empty without ``joint_limits``.
        switching_law: the sliding-mode controller's law (Λ, K, Φ) for the verdict's sampled
            stability check, or ``None`` for other controllers.
        delay: the sensor's delay [control periods].
        configuration: Pinocchio's configurations, shape (N, nq) (``nq == nv`` unless the arm
            has continuous joints, whose configuration is (cos θ, sin θ)); what
            :func:`pinarm.viz.record` and the arm's methods take. Defaults to ``q``.
        position_units, velocity_units, effort_units: each joint's unit, shape (nv,)
            (``"rad"``/``"m"``, ``"rad/s"``/``"m/s"``, ``"N·m"``/``"N"``; see
            :attr:`pinarm.Arm.position_units`); empty when not known.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray
    e: np.ndarray
    s: np.ndarray | None
    success: bool
    message: str
    tau_cmd: np.ndarray | None = None
    tau_ext: np.ndarray | None = None
    controller: str = ""
    integrator: str = "rk4"
    dt: float = 0.0
    control_dt: float = 0.0
    joint_names: tuple[str, ...] = ()
    tau_friction: np.ndarray | None = None
    q_measured: np.ndarray | None = None
    v_measured: np.ndarray | None = None
    events: tuple[Event, ...] = ()
    switching_law: SwitchingLaw | None = field(default=None, repr=False)
    delay: int = 0

    configuration: np.ndarray | None = None
    position_units: tuple[str, ...] = ()
    velocity_units: tuple[str, ...] = ()
    effort_units: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.configuration is None:
            object.__setattr__(self, "configuration", self.q)
        for value in list(self.__dict__.values()):
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    @property
    def n_samples(self) -> int:
        """The number of samples N."""
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        t_end = self.t[-1] if self.t.size else float("nan")
        return (
            f"SimulationResult({self.controller!r}, {self.integrator}, N={self.n_samples}, "
            f"t_end={t_end:g} s, success={self.success}, message={self.message!r})"
        )
