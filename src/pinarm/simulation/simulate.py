""":func:`simulate`: a closed-loop run of a controller on an arm, checked once, then integrated."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._checks import vector
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.function import FunctionController
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference
from pinarm.references.function import FunctionReference
from pinarm.references.step import Step
from pinarm.simulation.loops import VELOCITY_BOUND, Failure, Plan, Record, run_adaptive, run_fixed
from pinarm.simulation.result import SimulationResult

INTEGRATORS = ("rk4", "euler", "adaptive")
"""The integrators' canonical names (the result's ``integrator`` is one of these)."""

INTEGRATOR_ALIASES = {"semi-implicit": "euler", "semi-implicit-euler": "euler"}
"""Other accepted names: the issue's "semi-implicit Euler" is ``"euler"``."""

MAX_SAMPLES = 50_000_000
"""The most samples a run may record (⌊duration / dt⌋ + 1); more is refused before allocating."""

Disturbance = Callable[[float], npt.ArrayLike]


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

    Returns:
        The :class:`SimulationResult`. If the state becomes non-finite or a joint speed exceeds
        1e6 rad/s, the run stops: ``success`` is ``False``, ``message`` names the time and the
        joint, and the arrays end at the last valid sample.

    Raises:
        ConfigurationError: a bad option (step, integrator, limit, ...), or more than
            :data:`MAX_SAMPLES` samples.
        ShapeError: a vector of the wrong size.
    """
    if not isinstance(arm, Arm):
        raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
    if not isinstance(controller, Controller):
        if not callable(controller):
            raise ConfigurationError(
                f"controller: expected a pinarm Controller (PID, SlidingMode, ...) or a function "
                f"(t, q, v, ref) -> tau, got {type(controller).__name__}"
            )
        controller = FunctionController(controller)
    dt = _positive(dt, "dt")
    duration = _positive(duration, "duration")
    integrator = INTEGRATOR_ALIASES.get(integrator, integrator)
    if integrator not in INTEGRATORS:
        names = (*INTEGRATORS, *INTEGRATOR_ALIASES)
        raise ConfigurationError(
            f"integrator: expected one of {', '.join(map(repr, names))}, got {integrator!r}"
        )
    ratio = _ratio(control_dt, dt)
    n_steps = _step_count(arm, duration, dt)
    if reference is not None:
        if not isinstance(reference, Reference):
            if not callable(reference):
                raise ConfigurationError(
                    f"reference: expected a pinarm Reference (Step, Sinusoid, ...) or a function "
                    f"t -> (q_d, qd_d, qdd_d), got {type(reference).__name__}"
                )
            reference = FunctionReference(reference, arm.nv)
        if reference.n != arm.nv:
            raise ShapeError("reference (its n, one entry per joint)", (arm.nv,), (reference.n,))
    q_start = _initial_configuration(arm, reference, q0)
    if reference is None:
        reference = Step(_angles(arm, q_start))
    v_start = np.zeros(arm.nv) if v0 is None else vector(v0, arm.nv, "v0").copy()
    limit = _torque_limit(arm, torque_limit)
    if disturbance is not None:
        _check_disturbance(disturbance, arm.nv)
    controller.bind(arm, limit)
    _check_controller_output(controller, reference, q_start, v_start)
    controller.reset()
    plan = Plan(
        arm.model, controller, reference, n_steps, dt, ratio, q_start, v_start, limit,
        disturbance, integrator, rtol, atol,
    )  # fmt: skip
    record = _allocate(arm, plan)
    n, failure = (run_adaptive if integrator == "adaptive" else run_fixed)(plan, record)
    return _result(arm, plan, record, n, failure)


def _positive(x: float, name: str) -> float:
    try:
        value = float(x)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(f"{name}: expected a number of seconds, got {x!r}") from err
    if not (math.isfinite(value) and value > 0):
        raise ConfigurationError(f"{name}: must be a finite time > 0 s, got {value}")
    return value


def _step_count(arm: Arm, duration: float, dt: float) -> int:
    """⌊duration / dt⌋ (within 1e-9 steps), at least 1, and at most MAX_SAMPLES − 1."""
    steps = math.floor(duration / dt + 1e-9)
    if steps < 1:
        raise ConfigurationError(
            f"duration: {duration:g} s is shorter than one step dt = {dt:g} s; give duration >= dt"
        )
    if steps + 1 > MAX_SAMPLES:
        columns = 1 + arm.nq + 9 * arm.nv  # t, q, and (at most) nine (N, nv) arrays
        size = 8.0 * (steps + 1) * columns
        raise ConfigurationError(
            f"duration / dt = {duration:g} s / {dt:g} s gives {steps + 1:.3g} samples, more than "
            f"the {MAX_SAMPLES:.0e} a run may record (they would take {_bytes(size)} of memory); "
            "use a larger dt or a shorter duration"
        )
    return int(steps)


def _bytes(size: float) -> str:
    """A byte count with a binary prefix, e.g. ``"6.94 EiB"``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if size < 1024.0 or unit == "EiB":
            return f"{size:.3g} {unit}"
        size /= 1024.0
    raise AssertionError("unreachable")


def _ratio(control_dt: float | None, dt: float) -> int:
    if control_dt is None:
        return 1
    cdt = _positive(control_dt, "control_dt")
    ratio = cdt / dt
    whole = round(ratio)
    if whole < 1 or abs(ratio - whole) > 1e-9 * max(ratio, 1.0):
        raise ConfigurationError(
            f"control_dt: must be a whole multiple of dt = {dt:g} s, got {cdt:g} s "
            f"(= {ratio:.6g} dt); choose dt that divides the control period"
        )
    return int(whole)


def _angles(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Joint angles of a configuration, measured from the neutral pose."""
    if arm.nq == arm.nv:
        return q.copy()
    return np.array(pin.difference(arm.model, pin.neutral(arm.model), q))


def _initial_configuration(
    arm: Arm, reference: Reference | None, q0: npt.ArrayLike | None
) -> np.ndarray:
    if q0 is None:
        if reference is None:
            return arm.neutral()
        q = vector(reference.start, arm.nv, "reference.start")
    else:
        q = np.asarray(q0, dtype=np.float64)
        if q.shape != (arm.nq,) and q.shape != (arm.nv,):
            raise ShapeError("q0", (arm.nq,), q.shape)
        q = vector(q, q.shape[0], "q0")
        if q.shape == (arm.nq,):
            return q.copy()
    if arm.nq == arm.nv:
        return q.copy()
    return np.array(pin.integrate(arm.model, pin.neutral(arm.model), q))


def _torque_limit(arm: Arm, value: float | npt.ArrayLike | str | None) -> np.ndarray | None:
    if value is None:
        return None
    if isinstance(value, str):
        if value != "urdf":
            raise ConfigurationError(
                f"torque_limit: expected a number, one number per joint or 'urdf', got {value!r}"
            )
        limit = arm.effort_limit
        bad = [n for n, x in zip(arm.joint_names, limit, strict=False) if not x > 0]
        if bad:
            raise ConfigurationError(
                f"torque_limit='urdf': the URDF gives no positive effort limit for joint(s) "
                f"{', '.join(bad)}; pass the limits as numbers instead"
            )
        return limit
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError("torque_limit: expected numbers [N·m]") from err
    if arr.ndim == 0:
        arr = np.full(arm.nv, float(arr))
    if arr.shape != (arm.nv,):
        raise ShapeError("torque_limit", (arm.nv,), arr.shape)
    if np.isnan(arr).any() or (arr <= 0).any():
        raise ConfigurationError(
            f"torque_limit: every entry must be > 0 N·m (inf for none), got {arr.tolist()}"
        )
    return arr


def _check_disturbance(disturbance: Disturbance, nv: int) -> None:
    if not callable(disturbance):
        raise ConfigurationError(
            f"disturbance: expected a function t -> tau_ext, got {type(disturbance).__name__}"
        )
    vector(disturbance(0.0), nv, "disturbance(0)")


def _check_controller_output(
    controller: Controller, reference: Reference, q: np.ndarray, v: np.ndarray
) -> None:
    """One probe call of the fast path at the start state (the caller resets afterwards)."""
    controller.reset()
    tau = controller.compute(0.0, q.copy(), v.copy(), *reference(0.0))
    where = (
        f"torque returned by the controller function {controller.name!r}"
        if isinstance(controller, FunctionController)
        else f"torque returned by {type(controller).__name__}.compute()"
    )
    if np.shape(tau) != v.shape:
        raise ShapeError(where, v.shape, np.shape(tau))
    if not isinstance(tau, np.ndarray) or tau.dtype != np.float64:
        kind = type(tau).__name__
        kind += f" of {tau.dtype}" if isinstance(tau, np.ndarray) else ""
        raise ConfigurationError(
            f"{where}: must be a float64 numpy array of shape {v.shape}, got a {kind}; return "
            "np.asarray(tau, dtype=float), or implement __call__(t, q, v, ref) instead, which "
            "may return any array-like"
        )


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
    )


def _result(arm: Arm, plan: Plan, r: Record, n: int, failure: Failure | None) -> SimulationResult:
    def cut(x: np.ndarray | None) -> Any:
        return None if x is None else x[:n].copy()

    q, q_ref = r.q[:n].copy(), r.q_ref[:n].copy()
    if arm.nq == arm.nv:
        e = q - q_ref
    else:
        model, neutral = arm.model, pin.neutral(arm.model)
        e = np.array(
            [
                pin.difference(model, pin.integrate(model, neutral, qr), qi)
                for qi, qr in zip(q, q_ref, strict=True)
            ]
        ).reshape(n, arm.nv)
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
    )  # fmt: skip


def _failure_message(arm: Arm, f: Failure, n_valid: int, t_last: float) -> str:
    names = (
        arm.joint_names if len(arm.joint_names) == arm.nv else [f"v[{i}]" for i in range(arm.nv)]
    )
    tail = (
        f"; the arrays end at the last valid sample, t = {t_last:g} s"
        if n_valid
        else "; no sample is valid"
    )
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
