""":func:`simulate`: a closed-loop run of a controller on an arm, checked once, then integrated."""

from __future__ import annotations

from collections.abc import Callable

import numpy.typing as npt

from pinarm._validate import positive_time
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference
from pinarm.simulation.batch import INTEGRATOR_ALIASES, INTEGRATORS, ControllerArg, run_batch
from pinarm.simulation.checks import (
    Disturbance,
    as_controller,
    as_reference,
    initial_configuration,
    start_velocity,
)
from pinarm.simulation.plant import Friction
from pinarm.simulation.result import SimulationResult
from pinarm.simulation.sensing import Sensor

__all__ = ["INTEGRATORS", "INTEGRATOR_ALIASES", "simulate"]


def simulate(
    arm: Arm,
    controller: ControllerArg,
    reference: Reference | Callable[[float], object] | None,
    duration: float,
    dt: float = 1e-3,
    q0: npt.ArrayLike | None = None,
    v0: npt.ArrayLike | None = None,
    integrator: str = "rk4",
    control_dt: float | None = None,
    torque_limit: float | npt.ArrayLike | str | None = None,
    disturbance: Disturbance | None = None,
    *,
    rtol: float = 1e-9,
    atol: float = 1e-9,
    friction: Friction | str | None = None,
    joint_limits: bool = False,
    sensor: Sensor | None = None,
) -> SimulationResult:
    """Run ``controller`` on ``arm`` (Pinocchio's ABA as the plant) tracking ``reference``.

    .. math::

        \\ddot q = \\mathrm{ABA}\\big(q, \\dot q,\\ \\mathrm{clip}(\\tau_c) + \\tau_{ext}(t)\\big)

    Every control period the controller gets ``(t, q, v, reference(t))``; its torque is clipped
    to the torque limit and held until the next update (zero-order hold). The disturbance is
    sampled at every integration step and held over it; it is not clipped.

    Args:
        arm: the plant.
        controller: a :class:`~pinarm.controllers.Controller`; :func:`simulate` calls its
            ``bind(arm, limit)`` and ``reset()`` first. Or any function
            ``f(t, q, v, ref) -> tau`` with ``ref = (q_d, qd_d, qdd_d)``, or an object with such a
            ``__call__`` and a ``reset()``: it is wrapped in a
            :class:`~pinarm.controllers.FunctionController`.
        reference: the desired trajectory, with ``n == arm.nv``; ``None`` holds the start pose.
            Any function ``ref(t) -> (q_d, qd_d, qdd_d)`` is wrapped in a
            :class:`~pinarm.references.FunctionReference`.
        duration: simulated time [s], ≥ dt; the run has ⌊duration / dt⌋ steps (up to a
            rounding of 1e-9 steps), so it ends at the last multiple of dt that is ≤ duration.
        dt: integration and sampling step [s], > 0.
        q0: initial configuration, shape (nq,), or joint angles, shape (nv,); default: the
            reference's :attr:`~pinarm.references.Reference.start` (where it is just before
            t = 0: a Step's ``initial`` pose, a Quintic's ``start``, a PickAndPlace's home).
        v0: initial joint velocity, shape (nv,) [rad/s]; default zeros.
        integrator: ``"rk4"`` (fixed step, default), ``"euler"`` (semi-implicit Euler; also
            accepted as ``"semi-implicit"`` or ``"semi-implicit-euler"``) or ``"adaptive"`` (scipy's RK45 with ``rtol``/``atol`` over every sample interval, a
            cross-check).
        control_dt: control period [s], a whole multiple of ``dt``; default ``dt``.
        torque_limit: |τ_i| ≤ limit_i: a number, one per joint (``inf`` for none), or
            ``"urdf"`` for the URDF's effort limits; ``None`` for unlimited actuators.
        disturbance: ``disturbance(t) -> tau_ext``, shape (nv,) [N·m], added to the plant.
        rtol: relative tolerance of ``"adaptive"``.
        atol: absolute tolerance of ``"adaptive"``.
        friction: joint friction of the plant, unknown to the controller: a
            :class:`~pinarm.Friction` (viscous, smooth Coulomb, armature), ``"urdf"`` for the
            URDF's ``<dynamics damping friction>`` (and armature where the arm has one), or
            ``None`` (see :mod:`pinarm.simulation.plant` for the model).
        joint_limits: enforce the position limits by an exact clamp and velocity reset after
            every step, and record each stop hit and velocity-limit excess in ``events``.
        sensor: what the controller measures: a :class:`~pinarm.Sensor` (noise,
            quantisation, a delay of whole control periods, filtered velocity), or ``None`` for
            the exact state (see :mod:`pinarm.simulation.sensing`).

    Returns:
        The :class:`SimulationResult`. If the state becomes non-finite or a joint speed exceeds
        1e6 rad/s, the run stops: ``success`` is ``False``, ``message`` names the time and the
        joint, and the arrays end at the last valid sample.

    Raises:
        ConfigurationError: a bad option (step, integrator, limit, ...), or more than
            :data:`~pinarm.simulation.checks.MAX_SAMPLES` samples.
        ShapeError: a vector of the wrong size.

    Examples:
        A sliding-mode controller takes the paper's arm from hanging at rest to a pick pose:

        >>> import pinarm
        >>> arm = pinarm.load_arm(gravity=9.8)
        >>> smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat")
        >>> step = pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0])
        >>> result = pinarm.simulate(arm, smc, step, duration=3.0)
        >>> result.message, result.q.shape, result.q[-1].round(3).tolist()
        ('reached t = 3 s', (3001, 2), [0.8, 0.4])
    """
    if not isinstance(arm, Arm):
        raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
    controller = as_controller(controller)
    positive_time(dt, "dt")
    positive_time(duration, "duration")
    if reference is not None:
        reference = as_reference(reference, arm.nv)
    q_start = initial_configuration(arm, reference, q0)
    v_start = start_velocity(arm.nv, v0)
    if sensor is not None and not isinstance(sensor, Sensor):
        raise ConfigurationError(
            f"sensor: expected None or a pinarm.Sensor(...), got {type(sensor).__name__}"
        )
    batch = run_batch(
        arm, controller, reference, duration, dt, q_start[None], v_start[None], integrator,
        control_dt, torque_limit, disturbance, rtol=rtol, atol=atol, friction=friction,
        joint_limits=joint_limits, sensor=sensor,
    )  # fmt: skip
    return batch.rollout(0)
