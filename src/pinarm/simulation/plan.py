"""The rows of a batch, checked once: start states, plants, friction, limits, sensors,
disturbances, keep and memory (the shared checks are in :mod:`pinarm.simulation.checks`)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.simulation.checks import (
    Disturbance,
    check_disturbance,
    float_array,
    format_bytes,
    rollout_count,
    torque_limit_vector,
)
from pinarm.simulation.plant import (
    Friction,
    FrictionRows,
    PlantFriction,
    StopRows,
    Stops,
    plant_model,
    resolve_friction,
)
from pinarm.simulation.sensing import Sensor

KeepSpec = str | Sequence[int] | npt.ArrayLike
"""Which rollouts' trajectories a batch keeps: ``"all"``, ``"final"`` or their indices."""
FrictionArg = Friction | str | Sequence[object] | None
"""The friction option as given: one for every rollout, or a sequence of B."""
DisturbanceArg = Disturbance | Sequence[Disturbance] | None
"""The disturbance as given: one ``f(t) -> tau_ext`` for every rollout, or a sequence of B."""
TorqueLimitArg = float | npt.ArrayLike | str | None
"""The torque limit as given: a number, one per joint, ``"urdf"``, or one row per rollout."""

MAX_BATCH_BYTES = 8 * 2**30
"""The most memory the kept trajectories of one batch may take; more is refused up front."""


def per_rollout(value: Any, rows: int, name: str) -> list[Any] | None:
    """``value`` as a list of B = ``rows`` entries when it is a per-rollout sequence (a list or
    tuple), else ``None`` (one value shared by every rollout).

    Raises:
        ShapeError: a sequence of another length, naming ``name`` and B.
    """
    if isinstance(value, (list, tuple)):
        if len(value) != rows:
            raise ShapeError(f"{name} (one per rollout)", (rows,), (len(value),))
        return list(value)
    return None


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


def torque_limits(arm: Arm, value: TorqueLimitArg, rows: int) -> np.ndarray | None:
    """The torque limit: (nv,) shared by every rollout (a number, one per joint, ``"urdf"``),
    or (B, nv) per rollout (a 2-D array of shape (B, nv), or (B, 1) for one number each)."""
    if value is None or isinstance(value, str) or np.ndim(value) < 2:
        return torque_limit_vector(arm, value)
    arr = np.array(value, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] != rows or arr.shape[1] not in (1, arm.nv):
        raise ShapeError("torque_limit (one row per rollout)", (rows, arm.nv), arr.shape)
    arr = np.broadcast_to(arr, (rows, arm.nv))
    bad = np.isnan(arr) | (arr <= 0)
    if bad.any():
        b = int(np.argwhere(bad)[0, 0])
        raise ConfigurationError(
            f"torque_limit: rollout {b}: every entry must be > 0 N·m (inf for none), got "
            f"{arr[b].tolist()}"
        )
    if np.isinf(arr).all():
        return None
    return np.minimum(arr, 1e300)


def fingerprint(model: pin.Model) -> bytes:
    """A cheap key of the parameters ABA reads beyond the joints (equal models, equal keys)."""
    params = [i.toDynamicParameters() for i in model.inertias]
    extra = [np.asarray(model.gravity.linear), np.asarray(model.armature)]
    return np.concatenate([*params, *extra]).tobytes()


def plants(
    arm: Arm, given: Sequence[Arm] | None, friction: FrictionArg, rows: int
) -> tuple[tuple[pin.Model, ...], np.ndarray, FrictionRows | None]:
    """The distinct plant models (armature added), each row's, (B,) intp, and the friction rows.

    ``friction`` is one option for every rollout (``None``, ``"urdf"``, a :class:`Friction`),
    resolved on each rollout's plant, or a list of B of them. Rows whose models are equal
    (the same arm, equal payloads, the same armature) share one model, so that a stepper can
    step them together.
    """
    if given is None:
        arms = [arm] * rows
    else:
        if isinstance(given, Arm) or not isinstance(given, Sequence):
            raise ConfigurationError(
                f"plants: expected None or a sequence of B = {rows} arms, got "
                f"{type(given).__name__}"
            )
        if len(given) != rows:
            raise ShapeError("plants (one arm per rollout)", (rows,), (len(given),))
        arms = list(given)
        for b, plant in enumerate(arms):
            if not isinstance(plant, Arm):
                raise ConfigurationError(
                    f"plants[{b}]: expected a pinarm.Arm, got {type(plant).__name__}"
                )
            if plant.joint_names != arm.joint_names or (plant.nq, plant.nv) != (arm.nq, arm.nv):
                raise ConfigurationError(
                    f"plants[{b}]: {plant.name!r} has joints {list(plant.joint_names)}, but the "
                    f"batch is of {arm.name!r} with joints {list(arm.joint_names)}; every plant "
                    "needs the same joints"
                )
    options = per_rollout(friction, rows, "friction")
    resolved: dict[tuple[int, int], PlantFriction | None] = {}
    fr_rows: list[PlantFriction | None] = []
    for b, plant in enumerate(arms):
        option = friction if options is None else options[b]
        key = (id(plant), id(option))
        if key not in resolved:
            try:
                resolved[key] = resolve_friction(plant, option)
            except (ConfigurationError, ShapeError) as err:
                if options is None:
                    raise
                raise ConfigurationError(f"friction: rollout {b}: {err}") from err
        fr_rows.append(resolved[key])
    models: list[pin.Model] = []
    keys: dict[bytes, list[int]] = {}
    seen: dict[tuple[int, int], int] = {}
    group = np.empty(rows, dtype=np.intp)
    for b, (plant, fr) in enumerate(zip(arms, fr_rows, strict=True)):
        key = (id(plant), id(fr))
        if key not in seen:
            model = plant_model(plant.model, fr)
            candidates = keys.setdefault(fingerprint(model), [])
            match = next((g for g in candidates if models[g] == model), None)
            if match is None:
                match = len(models)
                models.append(model)
                candidates.append(match)
            seen[key] = match
        group[b] = seen[key]
    return tuple(models), group, _friction_rows(fr_rows, arm.nv)


def _friction_rows(rows: list[PlantFriction | None], nv: int) -> FrictionRows | None:
    if all(fr is None or fr.law() is None for fr in rows):
        return None
    zero = np.zeros(nv)
    return FrictionRows(
        viscous=np.array([zero if fr is None else fr.viscous for fr in rows]),
        coulomb=np.array([zero if fr is None else fr.coulomb for fr in rows]),
        v_s=np.array([np.full(nv, Friction.v_s if fr is None else fr.v_s) for fr in rows]),
    )


def stops(arm: Arm, q0: np.ndarray, dt: float) -> tuple[StopRows, np.ndarray, tuple[str, ...]]:
    """The joint stops, the velocity limits (nv,) and the joints' names, with every start
    pose checked to be inside the stops (the message names the rollout in a batch)."""
    for b, q in enumerate(q0):
        try:
            ref = Stops(arm, q, dt)
        except ConfigurationError as err:
            if len(q0) == 1:
                raise
            raise ConfigurationError(f"q0: rollout {b}: {err}") from err
    limits = StopRows(ref.lo, ref.hi, ref.v_of_q.astype(np.intp))
    return limits, ref.vmax, tuple(ref.names)


def sensors(sensor: Any, seeds: Any, rows: int) -> tuple[list[Sensor], list[Any] | None] | None:
    """The rows' sensors (one shared or B of them) and per-rollout seeds, checked."""
    if sensor is None:
        if seeds is not None:
            raise ConfigurationError(
                "seeds: given without a sensor; give sensor=pinarm.Sensor(...)"
            )
        return None
    listed = per_rollout(sensor, rows, "sensor")
    out = [sensor] * rows if listed is None else listed
    for b, s in enumerate(out):
        if not isinstance(s, Sensor):
            where = "sensor" if listed is None else f"sensor[{b}]"
            raise ConfigurationError(
                f"{where}: expected None or a pinarm.Sensor(...), got {type(s).__name__}"
            )
    if seeds is None:
        return out, None
    seed_list = list(np.atleast_1d(np.asarray(seeds, dtype=object)))
    if len(seed_list) != rows:
        raise ShapeError("seeds (one sensor seed per rollout)", (rows,), (len(seed_list),))
    for b, seed in enumerate(seed_list):
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise ConfigurationError(f"seeds: rollout {b}: expected an int seed, got {seed!r}")
    return out, [int(s) for s in seed_list]


def disturbances(disturbance: Any, rows: int, nv: int) -> Any:
    """One disturbance for every rollout, or a list of B (each checked once)."""
    if disturbance is None:
        return None
    listed = per_rollout(disturbance, rows, "disturbance")
    if listed is None:
        check_disturbance(disturbance, nv)
        return disturbance
    for b, d in enumerate(listed):
        try:
            check_disturbance(d, nv)
        except (ConfigurationError, ShapeError) as err:
            raise ConfigurationError(f"disturbance: rollout {b}: {err}") from err
    return tuple(listed)


def kept(keep: KeepSpec, rows: int) -> np.ndarray:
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


def check_memory(arm: Arm, n_kept: int, n_samples: int, arrays: int = 8) -> None:
    """Refuse trajectories that would take more than :data:`MAX_BATCH_BYTES`."""
    size = 8.0 * n_kept * n_samples * (arm.nq + arrays * arm.nv)
    if size > MAX_BATCH_BYTES:
        raise ConfigurationError(
            f"keep: {n_kept} trajectories of {n_samples} samples would take {format_bytes(size)} "
            f"(more than {format_bytes(MAX_BATCH_BYTES)}); keep fewer (keep='final' or a list "
            "of indices), or run the batch in chunks"
        )


Sampler = Callable[[float], Any]
