""":func:`simulate`: a closed-loop run of a controller on an arm, checked once, then integrated."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm._validate import positive_time
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.row_loop import OneRow
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference
from pinarm.references.step import Step
from pinarm.simulation.checks import (
    Disturbance,
    as_controller,
    as_reference,
    bad_output,
    check_controller_output,
    check_disturbance,
    control_ratio,
    initial_configuration,
    nonfinite_output,
    sampler,
    start_velocity,
    step_count,
    torque_limit_vector,
)
from pinarm.simulation.loops import VELOCITY_BOUND, Failure, Plan, Record, run_adaptive, run_fixed
from pinarm.simulation.plant import Friction, Stops, plant_model, resolve_friction
from pinarm.simulation.result import SimulationResult, SwitchingLaw
from pinarm.simulation.sensing import Measurement, Sensor

INTEGRATORS = ("rk4", "euler", "adaptive")
"""The integrators' canonical names (the result's ``integrator`` is one of these)."""

INTEGRATOR_ALIASES = {"semi-implicit": "euler", "semi-implicit-euler": "euler"}
"""Other accepted names: the issue's "semi-implicit Euler" is ``"euler"``."""


def simulate(
    arm: Arm,
    controller: Controller | Callable[..., Any],
    reference: Reference | Callable[[float], Any] | None,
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
    dt = positive_time(dt, "dt")
    duration = positive_time(duration, "duration")
    integrator = INTEGRATOR_ALIASES.get(integrator, integrator)
    if integrator not in INTEGRATORS:
        names = (*INTEGRATORS, *INTEGRATOR_ALIASES)
        raise ConfigurationError(
            f"integrator: expected one of {', '.join(map(repr, names))}, got {integrator!r}"
        )
    ratio = control_ratio(control_dt, dt)
    n_steps = step_count(arm, duration, dt)
    if reference is not None:
        reference = as_reference(reference, arm.nv)
    q_start = initial_configuration(arm, reference, q0)
    if reference is None:
        reference = Step(arm.angles(q_start))
    v_start = start_velocity(arm.nv, v0)
    limit = torque_limit_vector(arm, torque_limit)
    plant = resolve_friction(arm, friction)
    if not isinstance(joint_limits, bool):
        raise ConfigurationError(f"joint_limits: expected True or False, got {joint_limits!r}")
    stops = Stops(arm, q_start, dt) if joint_limits else None
    if sensor is not None and not isinstance(sensor, Sensor):
        raise ConfigurationError(
            f"sensor: expected None or a pinarm.Sensor(...), got {type(sensor).__name__}"
        )
    measure = None if sensor is None else Measurement(sensor, arm, dt * ratio)
    if disturbance is not None:
        check_disturbance(disturbance, arm.nv)
    controller.bind(arm, limit)
    law = OneRow(controller) if controller.ROWS else controller  # today's loop passes 1-D rows
    sample = sampler(reference)
    check_controller_output(law, sample, q_start, v_start)
    law.reset()
    plan = Plan(
        plant_model(arm.model, plant), law, sample, n_steps, dt, ratio, q_start, v_start,
        limit, disturbance, integrator, rtol, atol, None if plant is None else plant.law(), stops,
        measure,
    )  # fmt: skip
    record = _allocate(arm, plan)
    n, failure = _run(plan, record, arm.nv)
    return _result(arm, plan, record, n, failure)


def _run(plan: Plan, record: Record, nv: int) -> tuple[int, Failure | None]:
    """The loop, with numpy's floating-point warnings off (a blow-up is detected and reported in
    the result), a callable's bad output after t = 0 turned into a failure naming it, and a
    reference or disturbance that became NaN cut off where it did."""
    with np.errstate(all="ignore"):
        try:
            n, failure = (run_adaptive if plan.integrator == "adaptive" else run_fixed)(
                plan, record
            )
        except (TypeError, ValueError) as err:  # a callable's output went bad after t = 0
            if (bad := bad_output(err, plan.controller, nv)) is None:
                raise
            n, failure = bad[1], Failure(bad[0], plan.v0, plan.v0, bad[2])
    refs = {"the reference": record.q_ref, "its velocity": record.v_ref, "its acceleration":
            record.a_ref, "the disturbance": record.tau_ext}  # fmt: skip
    if (bad_ref := nonfinite_output(refs, n)) is not None:
        n, t_bad = bad_ref[0], bad_ref[0] * plan.dt
        failure = Failure(t_bad, plan.v0, plan.v0, f"at t = {t_bad:g} s {bad_ref[1]}")
    return n, failure


def _allocate(arm: Arm, plan: Plan) -> Record:
    n, nv = plan.n_steps + 1, arm.nv

    def rows(width: int = nv) -> np.ndarray:
        return np.empty((n, width))

    return Record(
        t=np.empty(n),
        q=rows(arm.nq),
        v=rows(),
        a=rows(),
        tau=rows(),
        q_ref=rows(),
        v_ref=rows(),
        a_ref=rows(),
        s=np.zeros((n, nv)),
        tau_cmd=rows() if plan.limit is not None else None,
        tau_ext=rows() if plan.disturbance is not None else None,
        tau_f=rows() if plan.friction is not None else None,
        q_meas=rows(arm.nq) if plan.sensor is not None else None,
        v_meas=rows() if plan.sensor is not None else None,
    )


def _result(arm: Arm, plan: Plan, r: Record, n: int, failure: Failure | None) -> SimulationResult:
    def cut(x: np.ndarray | None) -> Any:
        return None if x is None else x[:n].copy()

    configuration, q_ref = r.q[:n].copy(), r.q_ref[:n].copy()
    e = arm.joint_error(configuration, q_ref)
    # nq = nv: the positions are the configurations (one array, not a copy of it)
    q = configuration if arm.nq == arm.nv else arm.trajectory_angles(configuration)
    t_end = plan.n_steps * plan.dt
    message = (
        f"reached t = {t_end:g} s"
        if failure is None
        else _failure_message(arm, failure, n, plan.dt * max(n - 1, 0))
    )
    return SimulationResult(
        t=cut(r.t), q=q, v=cut(r.v), a=cut(r.a), tau=cut(r.tau), q_ref=q_ref,
        v_ref=cut(r.v_ref), a_ref=cut(r.a_ref), e=e,
        s=None if plan.controller.s is None else cut(r.s), success=failure is None,
        message=message, tau_cmd=cut(r.tau_cmd), tau_ext=cut(r.tau_ext),
        controller=plan.controller.name, integrator=plan.integrator, dt=plan.dt,
        control_dt=plan.dt * plan.ratio, joint_names=arm.joint_names,
        tau_friction=cut(r.tau_f), v_measured=cut(r.v_meas),
        q_measured=None if r.q_meas is None else arm.trajectory_angles(r.q_meas[:n]),
        events=() if plan.stops is None else tuple(plan.stops.events),
        switching_law=_switching_law(getattr(plan.controller, "inner", plan.controller)),
        delay=0 if plan.sensor is None else plan.sensor.delay,
        configuration=configuration, position_units=arm.position_units,
        velocity_units=arm.velocity_units, effort_units=arm.effort_units,
    )  # fmt: skip


def _switching_law(controller: Controller) -> SwitchingLaw | None:
    """The sliding-mode law of the paper's SMC (the verdict's sampled-stability check)."""
    if type(controller) is not SlidingMode:
        return None
    c = controller
    return SwitchingLaw(c.switching, c.lam.copy(), c.k.copy(), c.phi.copy())


def _failure_message(arm: Arm, f: Failure, n_valid: int, t_last: float) -> str:
    names = (
        arm.joint_names if len(arm.joint_names) == arm.nv else [f"v[{i}]" for i in range(arm.nv)]
    )
    tail = (
        f"; the arrays end at the last valid sample, t = {t_last:g} s"
        if n_valid
        else "; no sample is valid"
    )
    if f.reason:
        return f.reason + tail
    bad_tau = ~np.isfinite(f.tau)
    if bad_tau.any():
        j = int(np.argmax(bad_tau))
        return (
            f"the torque on joint {names[j]!r} became {f.tau[j]} (controller or disturbance) "
            f"before t = {f.t:g} s{tail}"
        )
    bad = ~np.isfinite(f.v)
    j = int(np.argmax(bad)) if bad.any() else int(np.argmax(np.abs(f.v)))
    what = f"{f.v[j]}" if bad.any() else f"{f.v[j]:.3g} (beyond ±{VELOCITY_BOUND:g})"
    return f"the state blew up at t = {f.t:g} s: joint {names[j]!r} velocity is {what}{tail}"
