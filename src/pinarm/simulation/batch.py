""":func:`simulate_batch`: B closed-loop rollouts stepped together by the one loop; each rollout
is the :func:`~pinarm.simulate` of the same case (which is this function at B = 1)."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import positive_time
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.row_loop import OneRow, RowLoop, as_rows
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference
from pinarm.references.step import Step
from pinarm.simulation import plan as rows_plan
from pinarm.simulation.assemble import assemble
from pinarm.simulation.checks import (
    as_controller,
    as_reference,
    bad_output,
    check_rows_output,
    control_ratio,
    nonfinite_output,
    sampler,
    step_count,
)
from pinarm.simulation.loops import run_adaptive
from pinarm.simulation.plan import DisturbanceArg, FrictionArg, KeepSpec, TorqueLimitArg
from pinarm.simulation.plant import VELOCITY_BOUND, PlantRows, make_stepper
from pinarm.simulation.result import BatchResult
from pinarm.simulation.sensing import Measurement, Sensor
from pinarm.simulation.step import Failure, Outcome, Plan, Record, allocate, blank, run_fixed

INTEGRATORS = ("rk4", "euler", "adaptive")
"""The integrators' canonical names (the result's ``integrator`` is one of these)."""

INTEGRATOR_ALIASES = {"semi-implicit": "euler", "semi-implicit-euler": "euler"}
"""Other accepted names: the issue's "semi-implicit Euler" is ``"euler"``."""

BATCH_INTEGRATORS = INTEGRATORS
"""The integrators of :func:`simulate_batch` (``"adaptive"``: one rollout after the other)."""

ControllerArg = Controller | Callable[..., object]
"""A controller as given: a :class:`~pinarm.controllers.Controller` or ``f(t, q, v, ref) -> tau``."""
ReferenceArg = Reference | Callable[[float], object] | Sequence[object] | None
"""A reference as given: one for every rollout, a function ``t -> (q_d, qd_d, qdd_d)``, one per
rollout, or ``None`` (hold the start pose)."""


def simulate_batch(
    arm: Arm,
    controller: ControllerArg,
    reference: ReferenceArg,
    duration: float,
    *,
    dt: float = 1e-3,
    q0: npt.ArrayLike,
    v0: npt.ArrayLike | None = None,
    integrator: str = "rk4",
    control_dt: float | None = None,
    torque_limit: TorqueLimitArg = None,
    plants: Sequence[Arm] | None = None,
    gains: Mapping[str, npt.ArrayLike] | None = None,
    keep: KeepSpec = "all",
    num_threads: int | None = None,
    friction: FrictionArg = None,
    disturbance: DisturbanceArg = None,
    joint_limits: bool = False,
    sensor: Sensor | Sequence[Sensor] | None = None,
    seeds: Sequence[int] | npt.ArrayLike | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-9,
) -> BatchResult:
    """Run B closed loops at once: rollout b is ``simulate(plants[b], controller with gains[b],
    reference[b], duration, dt, q0[b], v0[b], ...)``, number for number.

    :func:`pinarm.simulate` is this function at B = 1: one loop steps every rollout, the
    controller on all rows at once (every built-in kind computes on rows; a controller that
    computes one row runs one copy per rollout, :class:`~pinarm.controllers.RowLoop`, slower),
    the plant through the stepper of
    :mod:`pinarm.simulation.plant` (rollouts that share a plant model in one
    ``abaInParallel`` call; arms with mimic joints, whose ``*InParallel`` Pinocchio 4.1 does
    not support, one rollout after the other in the same loop). A rollout that blows up is
    marked failed with its time and joint; the others go on.

    Args:
        arm: the plant of every rollout (unless ``plants`` is given), and the joints' names.
        controller: the template, as :func:`pinarm.simulate` takes it; bound to ``arm``.
        reference: one reference for every rollout, a sequence of B references, or ``None``
            (each rollout holds its start pose).
        duration: simulated time [s], as in :func:`simulate`.
        dt: integration step [s], > 0.
        q0: initial configurations, shape (B, nq), or joint angles (B, nv); B = ``len(q0)``.
        v0: initial velocities, shape (B, nv) [rad/s]; default zeros.
        integrator: ``"rk4"``, ``"euler"`` (and its aliases) or ``"adaptive"`` (scipy, one
            rollout after the other).
        control_dt: control period [s], a whole multiple of ``dt``; default ``dt``.
        torque_limit: as in :func:`simulate` (``"urdf"`` reads ``arm``'s effort limits), or
            one limit per rollout: shape (B, nv) (or (B, 1)).
        plants: ``None``, or B arms with ``arm``'s joints (payloads, scaled masses, ...).
        gains: per-rollout gains overriding the template's, name → (B,) or (B, nv): any gain
            the controller's class declares in its ``GAINS`` (e.g. ``ki`` of an IntegralSMC).
        keep: which trajectories to return: ``"all"``, ``"final"`` (none: only the final
            states and outcomes, no (B, N, nv) arrays) or a list of rollout indices.
        num_threads: threads of the plant's parallel calls; default
            :func:`default_threads` (1 unless ``PINARM_NUM_THREADS`` says otherwise).
        friction: as in :func:`simulate` (resolved on each rollout's plant), or a list of B
            of them (per-rollout friction and armature).
        disturbance: as in :func:`simulate`, or a list of B functions.
        joint_limits: as in :func:`simulate`; every rollout's events are in ``events``.
        sensor: as in :func:`simulate`, or a list of B sensors that differ only in noise,
            quantization and seed.
        seeds: B sensor seeds (rollout b's noise is ``simulate``'s with ``Sensor(seed=seeds[b])``);
            default: every rollout uses its sensor's seed.
        rtol: relative tolerance of ``"adaptive"``.
        atol: absolute tolerance of ``"adaptive"``.

    Returns:
        The :class:`BatchResult`; ``result[b]`` is rollout b's :class:`SimulationResult`.

    Raises:
        ConfigurationError: a bad option, an unknown gain name, a plant with other joints,
            a per-rollout list of the wrong length, or trajectories that would not fit in
            memory.
        ShapeError: an array of the wrong shape.

    Examples:
        >>> import numpy as np, pinarm
        >>> arm = pinarm.load_arm(gravity=9.8)
        >>> smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
        >>> step = pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0])
        >>> batch = pinarm.simulate_batch(
        ...     arm, smc, step, 3.0, q0=np.full((4, 2), [-1.5708, 0.0]),
        ...     gains={"k": [5.0, 10.0, 20.0, 40.0]},
        ... )
        >>> batch.q.shape, bool(batch.success.all()), batch.final_q.round(3).tolist()[2]
        ((4, 3001, 2), True, [0.8, 0.4])
    """
    if not isinstance(arm, Arm):
        raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
    q_start = rows_plan.initial_states(arm, q0)
    rows = len(q_start)
    v_start = rows_plan.velocities(arm, v0, rows)
    if (np.abs(v_start) >= VELOCITY_BOUND).any():
        b = int(np.argwhere(np.abs(v_start) >= VELOCITY_BOUND)[0, 0])
        raise ConfigurationError(
            f"v0: rollout {b}: every joint speed must be below {VELOCITY_BOUND:g} rad/s (the "
            f"simulator stops a run beyond it), got {v_start[b].tolist()}"
        )
    return run_batch(
        arm, controller, reference, duration, dt, q_start, v_start, integrator, control_dt,
        torque_limit, disturbance, rtol=rtol, atol=atol, friction=friction,
        joint_limits=joint_limits, sensor=sensor, plants=plants, gains=gains, keep=keep,
        num_threads=num_threads, seeds=seeds,
    )  # fmt: skip


THREADS_ENV = "PINARM_NUM_THREADS"
"""The environment variable that sets :func:`default_threads`."""


def default_threads() -> int:
    """The plant's default thread count: ``PINARM_NUM_THREADS`` if set, else 1.

    One thread by default: on a machine whose cores are busy (shared, CI), an OpenMP team of
    two spins at every one of the 4 ABA calls per RK4 step and collapses (8,900 against
    377,000 rollout-steps/s at B = 1024 with one thread, measured on 2 loaded cores); on a
    quiet multi-core machine, set ``PINARM_NUM_THREADS`` or ``num_threads`` for more.
    """
    value = os.environ.get(THREADS_ENV, "").strip()
    if not value:
        return 1
    try:
        n = int(value)
    except ValueError:
        n = 0
    if n < 1:
        raise ConfigurationError(
            f"{THREADS_ENV}: expected a thread count >= 1, got {value!r}; unset it for 1"
        )
    return min(n, int(pin.omp_get_max_threads()))


def _integrator(name: str) -> str:
    name = INTEGRATOR_ALIASES.get(name, name)
    if name not in INTEGRATORS:
        names = (*INTEGRATORS, *INTEGRATOR_ALIASES)
        raise ConfigurationError(
            f"integrator: expected one of {', '.join(map(repr, names))}, got {name!r}"
        )
    return name


def _references(
    arm: Arm, reference: ReferenceArg, q_start: np.ndarray, rows: int
) -> tuple[list[Reference], np.ndarray | None]:
    """The distinct references and each rollout's (``None``: one shared by all)."""
    if reference is None:
        if rows == 1:
            return [Step(arm.angles(q_start[0]))], None
        return [Step(arm.angles(q)) for q in q_start], np.arange(rows)
    if isinstance(reference, Reference) or callable(reference):
        return [as_reference(reference, arm.nv)], None
    if not isinstance(reference, Sequence) or isinstance(reference, str):
        raise ConfigurationError(
            f"reference: expected a pinarm Reference, a function t -> (q_d, qd_d, qdd_d) or a "
            f"sequence of B = {rows} of them, got {type(reference).__name__}"
        )
    if len(reference) != rows:
        raise ShapeError("reference (one per rollout)", (rows,), (len(reference),))
    distinct: dict[int, int] = {}
    refs: list[Reference] = []
    index = np.empty(rows, dtype=int)
    for b, r in enumerate(reference):
        if id(r) not in distinct:
            distinct[id(r)] = len(refs)
            refs.append(as_reference(r, arm.nv))
        index[b] = distinct[id(r)]
    return refs, (None if len(refs) == 1 else index)


def run_batch(
    arm: Arm, controller: ControllerArg, reference: ReferenceArg, duration: float, dt: float,
    q_start: np.ndarray, v_start: np.ndarray, integrator: str, control_dt: float | None,
    torque_limit: TorqueLimitArg, disturbance: DisturbanceArg, *, rtol: float, atol: float,
    friction: FrictionArg, joint_limits: bool, sensor: Sensor | Sequence[Sensor] | None,
    plants: Sequence[Arm] | None = None, gains: Mapping[str, npt.ArrayLike] | None = None,
    keep: KeepSpec = "all", num_threads: int | None = None,
    seeds: Sequence[int] | npt.ArrayLike | None = None,
) -> BatchResult:  # fmt: skip
    """Check the options of B rows whose start states are checked, plan, step, assemble."""
    controller = as_controller(controller)
    dt = positive_time(dt, "dt")
    duration = positive_time(duration, "duration")
    integrator = _integrator(integrator)
    ratio = control_ratio(control_dt, dt)
    n_steps = step_count(arm, duration, dt)
    rows = len(q_start)
    refs, ref_index = _references(arm, reference, q_start, rows)
    limit = rows_plan.torque_limits(arm, torque_limit, rows)
    models, group, fr_rows = rows_plan.plants(arm, plants, friction, rows)
    if not isinstance(joint_limits, bool):
        raise ConfigurationError(f"joint_limits: expected True or False, got {joint_limits!r}")
    stop_rows, vmax, names = (
        rows_plan.stops(arm, q_start, dt) if joint_limits else (None, np.full(arm.nv, np.inf), ())
    )
    sensing = rows_plan.sensors(sensor, seeds, rows)
    dist = rows_plan.disturbances(disturbance, rows, arm.nv)
    indices = rows_plan.kept(keep, rows)
    rows_plan.check_memory(arm, len(indices), n_steps + 1)
    threads = default_threads() if num_threads is None else num_threads
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ConfigurationError(f"num_threads: expected a count >= 1, got {num_threads!r}")
    threads = int(threads)
    row_ctl = as_rows(controller)
    row_ctl.bind(arm, limit, rows=rows, gains=gains, threads=threads)
    samplers = tuple(sampler(r) for r in refs)
    check_rows_output(row_ctl, samplers, ref_index, q_start, v_start)
    row_ctl.reset()
    updates = n_steps // ratio + 1
    measure = (
        None if sensing is None else Measurement(sensing[0], arm, dt * ratio, sensing[1], updates)
    )
    plant = PlantRows(models, group, "rk4" if integrator == "adaptive" else integrator, dt,
                      fr_rows, stop_rows, threads)  # fmt: skip
    record = np.full(rows, -1, dtype=np.intp)
    record[indices] = np.arange(len(indices))
    p = Plan(
        controller=row_ctl, references=samplers, ref_index=ref_index, n_steps=n_steps, dt=dt,
        ratio=ratio, q0=q_start, v0=v_start, limit=limit, disturbance=dist,
        stepper=make_stepper(plant), friction=fr_rows is not None, stops=stop_rows, vmax=vmax,
        names=names, sensor=measure, record=record,
    )  # fmt: skip
    rec = allocate(p, len(indices), arm.nq, arm.nv)
    out = Outcome(
        n_valid=np.full(rows, n_steps + 1), final_q=q_start.copy(), final_v=v_start.copy(),
        events=[[] for _ in range(rows)],
    )  # fmt: skip
    with np.errstate(all="ignore"):
        if integrator == "adaptive":
            _adaptive(arm, p, rec, out, row_ctl, rtol, atol)
        else:
            _fixed(p, rec, out, controller, arm.nv)
    _cut_nonfinite(p, rec, out)
    return assemble(arm, controller, p, rec, out, indices, integrator, row_ctl.row_gains, sensing)


def _fixed(p: Plan, rec: Record, out: Outcome, controller: Controller, nv: int) -> None:
    """The one loop, a callable's bad output after t = 0 turned into a failure naming it."""
    try:
        run_fixed(p, rec, out)
    except (TypeError, ValueError) as err:  # a callable's output went bad after t = 0
        _bad_output(err, p, rec, out, controller, nv, np.flatnonzero(out.n_valid > 0))


def _bad_output(
    err: Exception, p: Plan, rec: Record, out: Outcome, controller: Controller, nv: int,
    rows: np.ndarray,
) -> None:  # fmt: skip
    """The rollouts ``rows`` (not failed yet) stop where a callable failed, or ``err`` is a bug."""
    if (bad := bad_output(err, controller, nv)) is None:
        raise err
    t_bad, i, reason = bad
    for b in rows.tolist():
        if b not in out.failures:
            out.n_valid[b] = min(int(out.n_valid[b]), i)
            out.failures[b] = Failure(t_bad, p.v0[b], p.v0[b], reason)
            if p.record[b] >= 0:
                blank(rec, int(p.record[b]), int(out.n_valid[b]), p.ref_index is None)


def _adaptive(
    arm: Arm, p: Plan, rec: Record, out: Outcome, row_ctl: Controller, rtol: float, atol: float
) -> None:
    """``"adaptive"``: scipy's solve_ivp per sample interval, one rollout after the other, each
    with its own one-row controller (a RowLoop's copy, or a rows controller's row)."""
    rows = len(p.q0)
    for b in range(rows):
        if isinstance(row_ctl, RowLoop):
            one: Controller = row_ctl.copies[b]
        else:  # this rollout's gains on a controller of one row
            gains = {name: g[b] for name, g in row_ctl.row_gains.items()}
            ctl = row_ctl.with_gains(gains) if rows > 1 else row_ctl
            if ctl is not row_ctl:
                limit = None if p.limit is None else (p.limit if p.limit.ndim == 1 else p.limit[b])
                ctl.bind(arm, limit, threads=1)
            one = OneRow(ctl)
        one.reset()
        try:
            run_adaptive(arm, p, rec, out, b, one, rtol, atol)
        except (TypeError, ValueError) as err:  # a callable's output went bad after t = 0
            _bad_output(err, p, rec, out, one, arm.nv, np.array([b]))


def _cut_nonfinite(p: Plan, rec: Record, out: Outcome) -> None:
    """A kept rollout whose reference or disturbance became NaN stops where it did."""
    shared = p.ref_index is None
    for b in np.flatnonzero(p.record >= 0).tolist():
        k = int(p.record[b])
        n = int(out.n_valid[b])
        arrays = {
            "the reference": rec.q_ref if shared else rec.q_ref[:, k],
            "its velocity": rec.v_ref if shared else rec.v_ref[:, k],
            "its acceleration": rec.a_ref if shared else rec.a_ref[:, k],
            "the disturbance": None if rec.tau_ext is None else rec.tau_ext[:, k],
        }
        bad = nonfinite_output(arrays, n)
        if bad is not None:
            n_bad, t_bad = bad[0], bad[0] * p.dt
            out.n_valid[b] = n_bad
            out.failures[b] = Failure(t_bad, p.v0[b], p.v0[b], f"at t = {t_bad:g} s {bad[1]}")
            blank(rec, k, n_bad, shared)
