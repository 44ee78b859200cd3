"""The input checks of :func:`~pinarm.simulation.batch.simulate_batch`: start states, plants,
``keep`` and memory; and the assembly of a batch from per-rollout :func:`simulate` runs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.simulation.batch_result import BatchResult
from pinarm.simulation.checks import float_array, format_bytes, rollout_count
from pinarm.simulation.result import SimulationResult

MAX_BATCH_BYTES = 8 * 2**30
"""The most memory the kept trajectories of one batch may take; more is refused up front."""


def initial_states(arm: Arm, q0: npt.ArrayLike) -> np.ndarray:
    """``q0`` as configurations (B, nq): rows of nq entries, or of nv joint angles."""
    q = float_array(q0, "q0")
    if q.ndim != 2 or q.shape[1] not in (arm.nq, arm.nv) or len(q) == 0:
        rows = q.shape[0] if q.ndim == 2 and len(q) else 1
        raise ShapeError("q0 (one row of nq entries per rollout)", (rows, arm.nq), q.shape)
    rollout_count(len(q))
    if not np.isfinite(q).all():
        row = int(np.argwhere(~np.isfinite(q))[0, 0])
        raise ConfigurationError(f"q0: rollout {row} has non-finite entries {q[row].tolist()}")
    if q.shape[1] == arm.nq:
        return q.copy()
    return np.array([arm.configuration(row) for row in q]).reshape(len(q), arm.nq)


def velocities(arm: Arm, v0: npt.ArrayLike | None, rows: int) -> np.ndarray:
    """``v0`` as (B, nv), zeros by default."""
    if v0 is None:
        return np.zeros((rows, arm.nv))
    v = np.array(float_array(v0, "v0"))
    if v.shape != (rows, arm.nv):
        raise ShapeError("v0 (one row per rollout)", (rows, arm.nv), v.shape)
    if not np.isfinite(v).all():
        row = int(np.argwhere(~np.isfinite(v))[0, 0])
        raise ConfigurationError(f"v0: rollout {row} has non-finite entries {v[row].tolist()}")
    return v


def _fingerprint(model: pin.Model) -> bytes:
    """A cheap key of the parameters ABA reads beyond the joints (equal models, equal keys)."""
    params = [i.toDynamicParameters() for i in model.inertias]
    extra = [np.asarray(model.gravity.linear), np.asarray(model.armature)]
    return np.concatenate([*params, *extra]).tobytes()


def plant_groups(
    arm: Arm, plants: Sequence[Arm] | None, rows: int
) -> tuple[tuple[pin.Model, ...], np.ndarray]:
    """The distinct plant models and each rollout's, (B,) int: arms whose models are equal
    share one group, so that their rollouts go in one ``abaInParallel`` call."""
    if plants is None:
        return (arm.model,), np.zeros(rows, dtype=int)
    if isinstance(plants, Arm) or not isinstance(plants, Sequence):
        raise ConfigurationError(
            f"plants: expected None or a sequence of B = {rows} arms, got {type(plants).__name__}"
        )
    if len(plants) != rows:
        raise ShapeError("plants (one arm per rollout)", (rows,), (len(plants),))
    models: list[pin.Model] = []
    keys: dict[bytes, list[int]] = {}
    seen: dict[int, int] = {}
    group = np.empty(rows, dtype=int)
    for b, plant in enumerate(plants):
        if not isinstance(plant, Arm):
            raise ConfigurationError(
                f"plants[{b}]: expected a pinarm.Arm, got {type(plant).__name__}"
            )
        if plant.joint_names != arm.joint_names or (plant.nq, plant.nv) != (arm.nq, arm.nv):
            raise ConfigurationError(
                f"plants[{b}]: {plant.name!r} has joints {list(plant.joint_names)}, but the batch "
                f"is of {arm.name!r} with joints {list(arm.joint_names)}; every plant needs the "
                "same joints"
            )
        model = plant.model
        if id(model) not in seen:
            candidates = keys.setdefault(_fingerprint(model), [])
            match = next((g for g in candidates if models[g] == model), None)
            if match is None:
                match = len(models)
                models.append(model)
                candidates.append(match)
            seen[id(model)] = match
        group[b] = seen[id(model)]
    return tuple(models), group


def kept(keep: Any, rows: int) -> np.ndarray:
    """The indices of the rollouts whose trajectories are kept, sorted."""
    if isinstance(keep, str):
        if keep == "all":
            return np.arange(rows)
        if keep == "final":
            return np.arange(0)
        raise ConfigurationError(f"keep: expected 'all', 'final' or rollout indices, got {keep!r}")
    idx = np.asarray(keep)
    if idx.ndim != 1 or (idx.size and idx.dtype.kind not in "iu"):
        raise ConfigurationError(
            f"keep: expected 'all', 'final' or a list of rollout indices, got {keep!r}"
        )
    if idx.size and (idx.min() < 0 or idx.max() >= rows):
        raise ConfigurationError(
            f"keep: rollout indices must be in 0..{rows - 1}, got {idx.tolist()}"
        )
    return np.unique(idx.astype(int))


def check_memory(arm: Arm, n_kept: int, n_samples: int) -> None:
    """Refuse trajectories that would take more than :data:`MAX_BATCH_BYTES`."""
    size = 8.0 * n_kept * n_samples * (arm.nq + 6 * arm.nv)
    if size > MAX_BATCH_BYTES:
        raise ConfigurationError(
            f"keep: {n_kept} trajectories of {n_samples} samples would take {format_bytes(size)} "
            f"(more than {format_bytes(MAX_BATCH_BYTES)}); keep fewer (keep='final' or a list "
            "of indices), or run the batch in chunks"
        )


def stack(
    arm: Arm, runs: Sequence[SimulationResult], indices: np.ndarray, q0: np.ndarray,
    v0: np.ndarray, n_steps: int, dt: float,
) -> BatchResult:  # fmt: skip
    """A :class:`BatchResult` of per-rollout runs (NaN after a failed run's last sample)."""
    first = runs[0]
    n = n_steps + 1
    n_valid = np.array([len(r.t) for r in runs])

    def traj(name: str, width: int) -> np.ndarray:
        out = np.full((len(indices), n, width), np.nan)
        for k, b in enumerate(indices):
            x = getattr(runs[b], name)
            out[k, : len(x)] = x
        return out

    times = np.full(len(runs), np.nan)
    for b, r in enumerate(runs):
        if not r.success:  # the torque check fails one sample before the state check would
            times[b] = dt * (n_valid[b] + (1 if "torque on joint" in r.message else 0))
    final_q = np.array([r.q[-1] if len(r.q) else arm.angles(q0[b]) for b, r in enumerate(runs)])
    final_v = np.array([r.v[-1] if len(r.v) else v0[b] for b, r in enumerate(runs)])
    return BatchResult(
        t=np.multiply(np.arange(n), dt), q=traj("q", arm.nv), v=traj("v", arm.nv),
        tau=traj("tau", arm.nv), q_ref=traj("q_ref", arm.nv), v_ref=traj("v_ref", arm.nv),
        e=traj("e", arm.nv), s=traj("s", arm.nv) if first.s is not None else None,
        success=np.array([r.success for r in runs]), message=tuple(r.message for r in runs),
        failure_time=times, indices=indices, final_q=final_q, final_v=final_v,
        n_valid=n_valid, controller=first.controller, integrator=first.integrator,
        dt=first.dt, control_dt=first.control_dt, joint_names=arm.joint_names,
        configuration=traj("configuration", arm.nq) if arm.nq != arm.nv else None,
    )  # fmt: skip
