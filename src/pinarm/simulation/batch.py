""":func:`simulate_batch`: B closed-loop rollouts stepped together, each equal to a :func:`simulate`."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import positive_time
from pinarm.arm import Arm
from pinarm.arm.mimic import has_mimic
from pinarm.controllers.base import Controller
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference
from pinarm.references.step import Step
from pinarm.simulation import batch_plan
from pinarm.simulation._backend import BatchOutput, BatchPlan, run_numpy
from pinarm.simulation.batch_laws import GAIN_NAMES, batch_gains, make_law, with_gains
from pinarm.simulation.batch_result import BatchResult
from pinarm.simulation.checks import (
    as_controller,
    as_reference,
    control_ratio,
    sampler,
    step_count,
    torque_limit_vector,
)
from pinarm.simulation.loops import Failure
from pinarm.simulation.plant import Friction, PlantFriction, plant_model, resolve_friction
from pinarm.simulation.simulate import INTEGRATOR_ALIASES, _failure_message, simulate

BATCH_INTEGRATORS = ("rk4", "euler")
"""The integrators of :func:`simulate_batch` (``"adaptive"`` is for :func:`simulate` only)."""

KeepSpec = str | Sequence[int] | npt.ArrayLike


def simulate_batch(
    arm: Arm,
    controller: Controller | Callable[..., Any],
    reference: Reference | Callable[[float], Any] | Sequence[Any] | None,
    duration: float,
    *,
    dt: float = 1e-3,
    q0: npt.ArrayLike,
    v0: npt.ArrayLike | None = None,
    integrator: str = "rk4",
    control_dt: float | None = None,
    torque_limit: float | npt.ArrayLike | str | None = None,
    plants: Sequence[Arm] | None = None,
    gains: Mapping[str, npt.ArrayLike] | None = None,
    keep: KeepSpec = "all",
    num_threads: int | None = None,
    friction: Friction | str | None = None,
) -> BatchResult:
    """Run B closed loops at once: rollout b is ``simulate(plants[b], controller with gains[b],
    reference[b], duration, dt, q0[b], v0[b], ...)``, to rounding.

    The plant is Pinocchio's ABA through ``abaInParallel`` (OpenMP over the batch), one call per
    distinct plant: rollouts that share a plant (the same arm, or arms whose models are equal)
    are stepped in one call, so a grid over a few payloads batches well, while B plants that all
    differ cost B small calls per stage. The PID, sliding-mode, computed-torque and zero-torque
    laws are vectorised in numpy (the model-based ones' M̂ q̈_cmd + ĥ through
    ``rneaInParallel``); any other controller, arms with continuous joints (nq ≠ nv) or mimic
    joints (the full Panda: Pinocchio 4.1's ``*InParallel`` do not take them) and a batch of
    one rollout run as one :func:`simulate` per rollout. A rollout that blows up is marked failed with its time
    and joint; the others go on.

    Args:
        arm: the plant of every rollout (unless ``plants`` is given), and the joints' names.
        controller: the template: a :class:`~pinarm.PID`, :class:`~pinarm.SlidingMode`,
            :class:`~pinarm.ComputedTorquePD` or :class:`~pinarm.ZeroTorque` (vectorised), or
            any controller :func:`simulate` takes. It is bound to ``arm`` as by :func:`simulate`.
        reference: one reference for every rollout, a sequence of B references, or ``None``
            (each rollout holds its start pose).
        duration: simulated time [s], as in :func:`simulate`.
        dt: integration step [s], > 0.
        q0: initial configurations, shape (B, nq), or joint angles (B, nv); B = ``len(q0)``.
        v0: initial velocities, shape (B, nv) [rad/s]; default zeros.
        integrator: ``"rk4"`` or ``"euler"`` (and its aliases); ``"adaptive"`` is not supported
            in a batch.
        control_dt: control period [s], a whole multiple of ``dt``; default ``dt``.
        torque_limit: as in :func:`simulate` (``"urdf"`` reads ``arm``'s effort limits).
        plants: ``None``, or B arms with ``arm``'s joints (payloads, scaled masses, ...).
        gains: per-rollout gains overriding the template's, name → (B,) or (B, nv): any gain
            the controller's class declares in its ``GAINS`` (e.g. ``ki`` of an IntegralSMC).
        keep: which trajectories to return: ``"all"``, ``"final"`` (none: only the final
            states and outcomes, no (B, N, nv) arrays) or a list of rollout indices.
        friction: the plant's joint friction and armature, as in :func:`simulate` (a
            :class:`~pinarm.Friction` or ``"urdf"``, read from ``arm``), the same in every
            rollout.
        num_threads: OpenMP threads of the parallel calls; default one per 128 rollouts, at
            most Pinocchio's ``omp_get_max_threads()`` (``OMP_NUM_THREADS``). On a machine
            whose cores are busy with other work, fewer threads (or ``OMP_WAIT_POLICY=passive``,
            set before Pinocchio is first imported) can be much faster.

    Returns:
        The :class:`BatchResult`.

    Raises:
        ConfigurationError: a bad option, an unknown gain name, a plant with other joints,
            ``integrator="adaptive"``, or trajectories that would not fit in memory.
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
    controller = as_controller(controller)
    dt = positive_time(dt, "dt")
    duration = positive_time(duration, "duration")
    integrator = _integrator(integrator)
    ratio = control_ratio(control_dt, dt)
    n_steps = step_count(arm, duration, dt)
    q_start = batch_plan.initial_states(arm, q0)
    rows = len(q_start)
    v_start = batch_plan.velocities(arm, v0, rows)
    refs, ref_index = _references(arm, reference, q_start, rows)
    limit = torque_limit_vector(arm, torque_limit)
    models, group = batch_plan.plant_groups(arm, plants, rows)
    plant = resolve_friction(arm, friction)
    models = tuple(plant_model(m, plant) for m in models)
    indices = batch_plan.kept(keep, rows)
    batch_plan.check_memory(arm, len(indices), n_steps + 1)
    controller.bind(arm, limit)
    threads = _threads(num_threads, rows)
    if threads < 1:
        raise ConfigurationError(f"num_threads: expected a count >= 1, got {num_threads}")
    # Pinocchio 4.1's *InParallel crash on mimic joints: such arms run one simulate per rollout
    vectorised = type(controller) in GAIN_NAMES and arm.nq == arm.nv and not has_mimic(arm.model)
    if not vectorised or (rows == 1 and len(indices) == 1):  # one kept rollout: simulate is faster
        return _sequential(
            arm, controller, refs, ref_index, duration, dt, q_start, v_start, integrator,
            control_dt, limit, plants, gains, indices, n_steps, plant,
        )  # fmt: skip
    table = batch_gains(controller, gains, rows)
    order = np.argsort(group, kind="stable")
    record = np.full(rows, -1)
    record[indices] = np.arange(len(indices))
    law = make_law(controller, {k: g[order] for k, g in table.items()}, limit, threads)
    plan = BatchPlan(
        models=models, group=group[order], law=law, references=tuple(sampler(r) for r in refs),
        ref_index=None if ref_index is None else ref_index[order], q0=q_start[order],
        v0=v_start[order], n_steps=n_steps, dt=dt, ratio=ratio, integrator=integrator,
        limit=limit, record=record[order], n_record=len(indices), threads=threads,
        friction=None if plant is None else plant.law(),
    )  # fmt: skip
    with np.errstate(all="ignore"):
        out = run_numpy(plan)
    return _result(arm, controller, plan, out, order, indices)


ROLLOUTS_PER_THREAD = 128
"""The default thread count is one per this many rollouts (at most OpenMP's maximum): a small
batch costs less on one thread than an OpenMP team's fork and join at every call."""


def _threads(num_threads: int | None, rows: int) -> int:
    if num_threads is not None:
        return int(num_threads)
    return max(1, min(int(pin.omp_get_max_threads()), rows // ROLLOUTS_PER_THREAD))


def _integrator(name: str) -> str:
    name = INTEGRATOR_ALIASES.get(name, name)
    if name == "adaptive":
        raise ConfigurationError(
            "integrator: 'adaptive' is not supported by simulate_batch (each rollout would need "
            "its own step sizes); use 'rk4' or 'euler', or pinarm.simulate for the cross-check"
        )
    if name not in BATCH_INTEGRATORS:
        names = (*BATCH_INTEGRATORS, *INTEGRATOR_ALIASES)
        raise ConfigurationError(
            f"integrator: expected one of {', '.join(map(repr, names))}, got {name!r}"
        )
    return name


def _references(
    arm: Arm, reference: Any, q_start: np.ndarray, rows: int
) -> tuple[list[Reference], np.ndarray | None]:
    """The distinct references and each rollout's (``None``: one shared by all)."""
    if reference is None:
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


def _result(
    arm: Arm, controller: Controller, plan: BatchPlan, out: BatchOutput, order: np.ndarray,
    indices: np.ndarray,
) -> BatchResult:  # fmt: skip
    rows = len(order)
    n_valid = np.empty(rows, dtype=int)
    n_valid[order] = out.n_valid
    final_q, final_v = np.empty_like(out.final_q), np.empty_like(out.final_v)
    final_q[order], final_v[order] = out.final_q, out.final_v
    failures = {int(order[r]): f for r, f in out.failures.items()}
    shape = (len(indices), len(out.t), arm.nv)

    def traj(x: np.ndarray | None, width: int = arm.nv) -> np.ndarray:
        if x is None:
            return np.empty((0, len(out.t), width))
        if x.ndim == 2:  # a shared reference: one row for all
            return np.broadcast_to(x, shape)
        return x.transpose(1, 0, 2)

    q, q_ref = traj(out.q, arm.nq), traj(out.q_ref)
    return BatchResult(
        t=out.t, q=q, v=traj(out.v), tau=traj(out.tau), q_ref=q_ref, v_ref=traj(out.v_ref),
        e=q - q_ref, s=traj(out.s) if plan.law.has_s else None,
        success=np.array([b not in failures for b in range(rows)]),
        message=_messages(arm, plan, failures, n_valid), failure_time=_times(failures, rows),
        indices=indices, final_q=final_q, final_v=final_v, n_valid=n_valid,
        controller=controller.name, integrator=plan.integrator, dt=plan.dt,
        control_dt=plan.dt * plan.ratio, joint_names=arm.joint_names,
    )  # fmt: skip


def _messages(
    arm: Arm, plan: BatchPlan, failures: Mapping[int, Failure], n_valid: np.ndarray
) -> tuple[str, ...]:
    done = f"reached t = {plan.n_steps * plan.dt:g} s"
    return tuple(
        done
        if b not in failures
        else _failure_message(arm, failures[b], int(n), plan.dt * max(int(n) - 1, 0))
        for b, n in enumerate(n_valid)
    )


def _times(failures: Mapping[int, Failure], rows: int) -> np.ndarray:
    times = np.full(rows, np.nan)
    for b, f in failures.items():
        times[b] = f.t
    return times


def _sequential(
    arm: Arm, controller: Controller, refs: list[Reference], ref_index: np.ndarray | None,
    duration: float, dt: float, q0: np.ndarray, v0: np.ndarray, integrator: str,
    control_dt: float | None, limit: np.ndarray | None, plants: Sequence[Arm] | None,
    gains: Mapping[str, npt.ArrayLike] | None, indices: np.ndarray, n_steps: int,
    friction: PlantFriction | None,
) -> BatchResult:  # fmt: skip
    """One :func:`simulate` per rollout: the path of controllers simulate_batch cannot
    vectorise, of arms with continuous joints, and of a batch of one kept rollout."""
    rows = len(q0)
    table = batch_gains(controller, gains, rows) if gains else {}
    fr = (
        None
        if friction is None  # resolved on ``arm``, as the vectorised path does
        else Friction(friction.viscous, friction.coulomb, friction.v_s, friction.armature)
    )
    runs = []
    for b in range(rows):
        ctl = with_gains(controller, {k: g[b] for k, g in table.items()}) if table else controller
        ref = refs[0 if ref_index is None else int(ref_index[b])]
        plant = arm if plants is None else plants[b]
        run = simulate(
            plant, ctl, ref, duration, dt, q0[b], v0[b], integrator, control_dt, limit, friction=fr
        )
        runs.append(run)
    return batch_plan.stack(arm, runs, indices, q0, v0, n_steps, dt)
