""":func:`sweep`: many closed-loop rollouts in chunks of one batch each, reduced to a table."""

from __future__ import annotations

import contextlib
import copy
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from types import FrameType
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm._validate import number, positive_time
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.step import Step
from pinarm.simulation.batch import ReferenceArg
from pinarm.simulation.checks import as_reference, torque_limit_vector
from pinarm.simulation.plan import TorqueLimitArg
from pinarm.sweep.case import Case, ChunkOutput, run_chunk
from pinarm.sweep.chunks import CHUNK_SECONDS, FIRST_CHUNK, OVERHEAD, Plan, Sizer
from pinarm.sweep.distributed import Task, connect, run_on_dask
from pinarm.sweep.gains import nominal_gains
from pinarm.sweep.metrics import check_metrics
from pinarm.sweep.result import SweepResult
from pinarm.sweep.space import Space

CHUNK_BYTES = 256 * 2**20
"""The trajectory memory one chunk may hold by default (its rollouts are reduced, then dropped)."""

MAX_CHUNK = 1024
"""The largest default chunk (rollouts per batch)."""

__all__ = [
    "CHUNK_SECONDS",
    "FIRST_CHUNK",
    "OVERHEAD",
    "SweepInterrupted",
    "chunk_size",
    "chunks",
    "sweep",
]


Progress = Callable[[int, int], None]
"""Called with (rollouts done, rollouts in all) after every chunk."""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM) during a sweep; :attr:`partial` holds the chunks that finished and
    :attr:`signal` names the signal (``"SIGINT"`` or ``"SIGTERM"``)."""

    def __init__(self, partial: SweepResult, signal: str = "SIGINT") -> None:
        super().__init__(f"sweep interrupted ({signal}) after {len(partial)} rollouts")
        self.partial = partial
        self.signal = signal


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread while a sweep runs (a batch system's time limit)."""


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` (a KeyboardInterrupt) in the main
    thread, so that it keeps the finished work as Ctrl-C does; outside the main thread, or when
    someone else handles SIGTERM, nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGTERM)
    if previous not in (signal.SIG_DFL, None):
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:
        raise Terminated()

    signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def sweep(
    arm: Arm,
    controller: Controller,
    reference: ReferenceArg,
    duration: float,
    *,
    q0: npt.ArrayLike,
    v0: npt.ArrayLike | None = None,
    plants: Sequence[Arm] | None = None,
    gains: Mapping[str, npt.ArrayLike] | None = None,
    space: Space | None = None,
    metrics: Sequence[str] | None = None,
    client: Any = None,
    scheduler: str | None = None,
    chunk: int | None = None,
    seed: int | None = None,
    dt: float = 1e-3,
    integrator: str = "rk4",
    control_dt: float | None = None,
    torque_limit: float | npt.ArrayLike | str | None = None,
    keep: Sequence[int] = (),
    workers: int | None = None,
    num_threads: int | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """Run many rollouts of ``controller`` on ``arm`` and measure each (one table row per rollout).

    The rollouts are given either per rollout (``q0`` of shape (B, nv), ``v0``, ``gains``,
    ``plants``, as for :func:`pinarm.simulate_batch`), or as a parameter ``space``
    (:class:`~pinarm.sweep.Space`: grids and seeded random / Latin-hypercube draws over payload,
    mass scale, initial state and gains) around the nominal ``q0`` (nv,), ``v0`` and gains. They
    run in chunks of one batch each, whose trajectories are reduced to the metrics and dropped,
    so memory stays bounded whatever the number of rollouts; rollouts that share a plant are put
    in the same chunks.

    Args:
        arm: the nominal plant, and the model of SMC and CTC.
        controller: a :class:`~pinarm.controllers.Controller` with the nominal gains.
        reference: the desired trajectory (a :class:`pinarm.Step` adds settling time and
            overshoot).
        duration: simulated time per rollout [s].
        q0: initial joint angles, (nv,) [rad], or (B, nv) for B rollouts without ``space``.
        v0: initial velocities [rad/s], like ``q0``; default zeros.
        plants: B arms with the arm's joints (one per rollout), without ``space``.
        gains: per-rollout gains by name, each (B,) or (B, nv), without ``space``.
        space: the parameters to vary; see :mod:`pinarm.sweep.space`.
        metrics: the metrics of :data:`~pinarm.sweep.METRICS` to compute; default all that apply.
        client: a ``dask.distributed.Client`` to run the chunks on.
        scheduler: ``"local"`` (a LocalCluster on 127.0.0.1, torn down afterwards) or a Dask
            scheduler address (``"tcp://host:8786"``); default in-process, no Dask.
        chunk: rollouts per batch; default sized from the chunks measured as the sweep runs
            (:class:`Sizer`: about :data:`CHUNK_SECONDS`, or :data:`OVERHEAD` times the fixed
            cost), at most what fits :data:`CHUNK_BYTES` and 1024.
        seed: the seed of the space's draws (overrides ``space.seed``).
        dt, integrator, control_dt, torque_limit: as for :func:`pinarm.simulate`.
        keep: rollout indices whose trajectories the result keeps.
        workers: the LocalCluster's worker processes (``scheduler="local"``), default 2.
        num_threads: threads of each batch's plant (:func:`pinarm.simulate_batch`); default
            :func:`pinarm.simulation.batch.default_threads` (1, or ``PINARM_NUM_THREADS``): on a
            busy machine more can be many times slower (idle OpenMP threads spin).
        progress: called with (rollouts done, total) after every chunk.

    Ctrl-C and SIGTERM (while no other SIGTERM handler is set) stop the sweep after the chunk
    running, keeping every finished chunk (:class:`SweepInterrupted`).

    Returns:
        The :class:`~pinarm.sweep.SweepResult`, in rollout order. The same inputs and seed give
        the same numbers in-process and on Dask.

    Raises:
        ConfigurationError: an unknown parameter or metric, a bad range, draws without a seed,
            an unreachable scheduler.
        SweepInterrupted: on Ctrl-C or SIGTERM; its ``partial`` result holds the finished
            chunks (``complete=False``).
    """
    start = time.perf_counter()
    case, columns = _case(
        arm, controller, reference, duration, q0=q0, v0=v0, plants=plants, gains=gains,
        space=space, metrics=metrics, seed=seed, dt=dt, integrator=integrator,
        control_dt=control_dt, torque_limit=torque_limit, num_threads=num_threads,
    )  # fmt: skip
    total = len(columns["index"])
    cap = chunk_size(chunk, arm, duration, dt)
    plan = Plan(columns, tuple(int(k) for k in keep))
    outputs: list[ChunkOutput] = []

    def done(out: ChunkOutput) -> None:
        outputs.append(out)
        if progress is not None:
            progress(sum(len(o.indices) for o in outputs), total)

    lost: list[str] = []
    remote = client is not None or scheduler is not None
    with terminate_as_interrupt():
        try:
            with connect(client, scheduler, workers) if remote else _nothing() as dask_client:
                pos, sizer = 0, Sizer(cap)
                size = cap if chunk is not None else sizer.first()
                probes = 2 if chunk is None else 0  # chunks run here before going remote
                while pos < total and (not remote or len(sizer.samples) < probes):
                    tick = time.perf_counter()
                    done(run_chunk(case, *plan.task(pos, pos + size)))
                    n = min(size, total - pos)
                    pos += n
                    sizer.add(n, time.perf_counter() - tick)
                    if chunk is None:
                        size = sizer.next()
                if pos < total:
                    tasks = [plan.task(lo, lo + size) for lo in range(pos, total, size)]
                    seconds = sizer.chunk_seconds if sizer.samples else None
                    lost = run_on_dask(dask_client, case, tasks, done, seconds)
        except KeyboardInterrupt as err:
            name = "SIGTERM" if isinstance(err, Terminated) else "SIGINT"
            partial = _assemble(case, columns, outputs, start, [f"interrupted ({name})"])
            raise SweepInterrupted(partial, name) from None
    return _assemble(case, columns, outputs, start, lost)


@contextlib.contextmanager
def _nothing() -> Iterator[None]:
    yield None


def chunk_size(chunk: int | None, arm: Arm, duration: float, dt: float) -> int:
    """``chunk`` checked, or the largest that keeps a chunk's trajectories in :data:`CHUNK_BYTES`."""
    if chunk is not None:
        if number(chunk, "chunk") != int(chunk) or int(chunk) < 1:
            raise ConfigurationError(f"chunk: need at least 1 rollout per chunk, got {chunk!r}")
        return int(chunk)
    samples = math.floor(duration / dt + 1e-9) + 1
    per_rollout = 8 * samples * (arm.nq + 6 * arm.nv)  # q, v, tau, q_ref, v_ref, e, s
    return int(max(1, min(MAX_CHUNK, CHUNK_BYTES // per_rollout)))


def chunks(columns: Mapping[str, np.ndarray], size: int, keep: tuple[int, ...]) -> list[Task]:
    """The chunks of ``size`` rollouts, rollouts that share a plant together (see :class:`Plan`)."""
    plan = Plan(columns, keep)
    return [plan.task(lo, lo + size) for lo in range(0, len(plan.order), size)]


def _case(
    arm: Arm,
    controller: Controller,
    reference: ReferenceArg,
    duration: float,
    *,
    q0: npt.ArrayLike,
    v0: npt.ArrayLike | None,
    plants: Sequence[Arm] | None,
    gains: Mapping[str, npt.ArrayLike] | None,
    space: Space | None,
    metrics: Sequence[str] | None,
    seed: int | None,
    dt: float,
    integrator: str,
    control_dt: float | None,
    torque_limit: TorqueLimitArg,
    num_threads: int | None,
) -> tuple[Case, dict[str, np.ndarray]]:
    """The shared setting and the parameter columns (``index`` first) of a sweep."""
    if not isinstance(arm, Arm):
        raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
    if not isinstance(controller, Controller):
        raise ConfigurationError(
            f"controller: expected a pinarm Controller (PID, SlidingMode, ...), got "
            f"{type(controller).__name__}"
        )
    reference = as_reference(reference, arm.nv)
    limit = torque_limit_vector(arm, torque_limit)
    nominal = copy.deepcopy(controller)
    nominal.bind(arm, limit)
    q = np.asarray(q0, dtype=float)
    v = np.zeros_like(q) if v0 is None else np.asarray(v0, dtype=float)
    columns: dict[str, np.ndarray] = {}
    if space is not None:
        if q.ndim != 1 or plants is not None or gains is not None or v.ndim != 1:
            raise ConfigurationError(
                "sweep: give either a space (around one q0 of shape (nv,)) or per-rollout q0, "
                "v0, plants and gains, not both"
            )
        columns = space.expand(seed)
    else:
        if q.ndim == 1:  # one rollout
            q, v = q[None, :], v.reshape(1, -1)
        columns = _explicit_columns(arm, q, v, plants, gains)
        q, v = q.reshape(-1, arm.nv)[0], v.reshape(-1, arm.nv)[0]
    if q.shape != (arm.nv,) or v.shape != (arm.nv,):
        raise ShapeError(
            "q0 and v0 (joint angles)", (arm.nv,), q.shape if q.shape != (arm.nv,) else v.shape
        )
    case = Case(
        arm=arm, controller=nominal, reference=reference,
        duration=positive_time(duration, "duration"), dt=positive_time(dt, "dt"),
        integrator=integrator, control_dt=control_dt, torque_limit=torque_limit,
        q0=q, v0=v, nominal_gains=nominal_gains(nominal, arm.nv),
        plants=None if plants is None else tuple(plants),
        metrics=check_metrics(metrics, isinstance(reference, Step)), num_threads=num_threads,
    )  # fmt: skip
    case.check_columns([k for k in columns if k != "plant"])
    b = len(next(iter(columns.values()))) if columns else 1
    return case, {"index": np.arange(b), **columns}


def prepare(
    arm: Arm,
    controller: Controller,
    reference: ReferenceArg,
    duration: float,
    *,
    q0: npt.ArrayLike,
    dt: float = 1e-3,
    integrator: str = "rk4",
    control_dt: float | None = None,
    torque_limit: float | npt.ArrayLike | str | None = None,
    metrics: Sequence[str] | None = None,
) -> Case:
    """The shared setting :func:`sweep` would run these arguments in, checked the same way: to
    rerun rows of a saved sweep's table (:meth:`SweepResult.record`)."""
    case, _ = _case(
        arm, controller, reference, duration, q0=q0, v0=None, plants=None, gains=None,
        space=None, metrics=metrics, seed=None, dt=dt, integrator=integrator,
        control_dt=control_dt, torque_limit=torque_limit, num_threads=None,
    )  # fmt: skip
    return case


def _explicit_columns(
    arm: Arm,
    q: np.ndarray,
    v: np.ndarray,
    plants: Sequence[Arm] | None,
    gains: Mapping[str, npt.ArrayLike] | None,
) -> dict[str, np.ndarray]:
    """Per-rollout arrays as parameter columns (``q0[j]``, ``v0[j]``, gains, ``plant``)."""
    nv = arm.nv
    if q.ndim != 2 or q.shape[1] != nv:
        raise ShapeError("q0 (one row of joint angles per rollout)", (len(q), nv), q.shape)
    b = q.shape[0]
    if v.shape != (b, nv):
        raise ShapeError("v0", (b, nv), v.shape)
    columns = {f"q0[{j}]": q[:, j] for j in range(nv)}
    columns |= {f"v0[{j}]": v[:, j] for j in range(nv) if np.any(v[:, j] != 0)}
    for name, value in (gains or {}).items():
        arr = np.asarray(value, dtype=float)
        if arr.shape == (b,):
            columns[name] = arr
        elif arr.shape == (b, nv):
            columns |= {f"{name}[{j}]": arr[:, j] for j in range(nv)}
        else:
            raise ShapeError(f"gains[{name!r}]", (b, nv), arr.shape)
    if plants is not None:
        if len(plants) != b:
            raise ShapeError("plants (one arm per rollout)", (b,), (len(plants),))
        for p in plants:
            if not isinstance(p, Arm) or p.joint_names != arm.joint_names:
                raise ConfigurationError(
                    f"plants: every plant must be a pinarm.Arm with the joints "
                    f"{list(arm.joint_names)}"
                )
        columns["plant"] = np.arange(b)
    return columns


def _assemble(
    case: Case,
    columns: Mapping[str, np.ndarray],
    outputs: Sequence[ChunkOutput],
    start: float,
    lost: Sequence[str],
) -> SweepResult:
    """The finished chunks' rows, in rollout order."""
    if outputs:
        idx = np.concatenate([o.indices for o in outputs])
        order = np.argsort(idx, kind="stable")
        idx = idx[order]
        names = list(outputs[0].metrics)
        metric = {k: np.concatenate([o.metrics[k] for o in outputs])[order] for k in names}
        messages = np.concatenate([np.asarray(o.messages, dtype=object) for o in outputs])[order]
    else:  # nothing finished: the columns still exist, empty
        idx, messages = np.arange(0), np.array([], dtype=object)
        names = [
            k
            for m in case.metrics
            for k in ([m] if m == "success" else [m, *(f"{m}[{j}]" for j in range(case.arm.nv))])
        ]
        metric = {k: np.zeros(0, dtype=bool if k == "success" else float) for k in names}
    params = tuple(k for k in columns if k != "index")
    table = {"index": idx, **{k: np.asarray(columns[k])[idx] for k in params}, **metric}
    table["message"] = messages
    trajectories = {t.index: t for o in outputs for t in o.trajectories}
    return SweepResult(
        columns=table, params=params, metric_names=tuple(names),
        trajectories=dict(sorted(trajectories.items())), elapsed=time.perf_counter() - start,
        complete=not lost and len(idx) == len(columns["index"]), lost=tuple(lost), case=case,
    )  # fmt: skip
