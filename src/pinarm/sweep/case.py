"""One sweep's fixed setting (:class:`Case`) and the task that runs a chunk of its rollouts.

A chunk is a slice of the parameter table. :func:`run_chunk` turns its rows into the per-rollout
arguments of :func:`pinarm.simulate_batch` (initial states, gains, plants built from payload and
mass scale), runs them as one batch and reduces the trajectories to metric columns at once, so a
chunk's trajectories are the only ones in memory. It is a plain function of picklable values: the
same call runs in-process or on a Dask worker, and gives the same numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference
from pinarm.references.step import Step
from pinarm.simulation import simulate_batch
from pinarm.sweep.metrics import batch_metrics
from pinarm.sweep.space import PLANT_PARAMETERS, STATE_PARAMETERS, split_name


@dataclass(frozen=True, eq=False)
class Case:
    """What every rollout of a sweep shares.

    Attributes:
        arm: the nominal plant (and, for SMC and CTC, the controller's model).
        controller: the controller, with its nominal gains, bound to ``arm``.
        reference: the desired trajectory.
        duration, dt: simulated time and step [s].
        integrator, control_dt, torque_limit: as for :func:`pinarm.simulate`.
        q0, v0: the nominal initial angles [rad] and velocities [rad/s], shape (nv,).
        nominal_gains: the controller's gains, per joint, by name.
        plants: explicit plants, picked by a ``plant`` column (index), or ``None``.
        metrics: the metric names to compute.
        num_threads: OpenMP threads of each batch, or ``None`` for Pinocchio's default.
    """

    arm: Arm
    controller: Controller
    reference: Reference
    duration: float
    dt: float
    integrator: str
    control_dt: float | None
    torque_limit: Any
    q0: np.ndarray
    v0: np.ndarray
    nominal_gains: Mapping[str, np.ndarray]
    plants: tuple[Arm, ...] | None
    metrics: tuple[str, ...]
    num_threads: int | None = None

    def check_columns(self, names: list[str]) -> None:
        """Refuse a parameter name the case cannot vary, with the valid names."""
        valid = (*PLANT_PARAMETERS, *STATE_PARAMETERS, *self.nominal_gains, "plant")
        for name in names:
            base, joint = split_name(name)
            if base not in valid or (base == "payload" and joint is not None):
                raise ConfigurationError(
                    f"space: unknown parameter {name!r} for {self.controller.name} on "
                    f"{self.arm.name}; valid names: {', '.join(valid[:-1])} (with [j] per joint)"
                )
            size = len(self.nominal_gains[base]) if base in self.nominal_gains else self.arm.nv
            if joint is not None and joint >= size:
                raise ConfigurationError(
                    f"space: {name!r} names joint {joint}, but the arm has joints 0 to {size - 1}"
                    if size == self.arm.nv
                    else f"space: {name!r} names entry {joint}, but {base} has {size} (0 to "
                    f"{size - 1})"
                )

    def per_joint(self, columns: Mapping[str, np.ndarray], base: str, nominal: np.ndarray) -> Any:
        """(b, nv) values of ``base`` (e.g. ``"kp"``): nominal, overridden by the columns."""
        b = len(next(iter(columns.values()))) if columns else 1
        out = np.tile(np.asarray(nominal, dtype=float), (b, 1))
        if base in columns:
            out[:] = np.asarray(columns[base], dtype=float)[:, None]
        for j in range(out.shape[1]):
            key = f"{base}[{j}]"
            if key in columns:
                out[:, j] = columns[key]
        return out

    def plants_of(self, columns: Mapping[str, np.ndarray]) -> list[Arm] | None:
        """One plant per row: explicit plants and payload / mass-scale variants (cached)."""
        names = [k for k in columns if split_name(k)[0] in (*PLANT_PARAMETERS, "plant")]
        if not names:
            return None
        b = len(columns[names[0]])
        scale = self.per_joint(columns, "mass_scale", np.ones(self.arm.nv))
        payload = np.asarray(columns.get("payload", np.zeros(b)), dtype=float)
        which = np.asarray(columns.get("plant", np.full(b, -1)), dtype=int)
        cache: dict[tuple[float, ...], Arm] = {}
        plants = []
        for i in range(b):
            key = (float(which[i]), float(payload[i]), *scale[i].tolist())
            if key not in cache:
                plant = self.arm if which[i] < 0 or self.plants is None else self.plants[which[i]]
                if np.any(scale[i] != 1.0):
                    plant = plant.with_scaled_masses(scale[i])
                if payload[i] != 0.0:
                    plant = plant.with_payload(payload[i])
                cache[key] = plant
            plants.append(cache[key])
        return plants


@dataclass(frozen=True)
class Trajectory:
    """One kept rollout: t (N,) [s], q (N, nq), v, tau, q_ref, e (N, nv)."""

    index: int
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    q_ref: np.ndarray
    e: np.ndarray
    success: bool
    message: str


@dataclass(frozen=True)
class ChunkOutput:
    """What a chunk sends back: metric columns, messages and the kept trajectories."""

    indices: np.ndarray
    metrics: dict[str, np.ndarray]
    messages: tuple[str, ...]
    trajectories: tuple[Trajectory, ...]


def run_chunk(
    case: Case,
    indices: np.ndarray,
    columns: Mapping[str, np.ndarray],
    keep: tuple[int, ...] = (),
) -> ChunkOutput:
    """Run the rollouts ``indices`` (rows ``columns``) as one batch and reduce them to metrics.

    Args:
        case: the shared setting.
        indices: the rollouts' global indices, shape (b,).
        columns: their parameter values, by name, each shape (b,).
        keep: global indices whose trajectories to send back.
    """
    arm = case.arm
    angles0 = case.per_joint(columns, "q0", case.q0)
    v0 = case.per_joint(columns, "v0", case.v0)
    gains = {
        name: case.per_joint(columns, name, value)
        for name, value in case.nominal_gains.items()
        if any(split_name(k)[0] == name for k in columns)
    }
    q0 = np.array([arm.configuration(a) for a in angles0])
    result = simulate_batch(
        arm, case.controller, case.reference, case.duration, dt=case.dt, q0=q0, v0=v0,
        integrator=case.integrator, control_dt=case.control_dt,
        torque_limit=case.torque_limit, plants=case.plants_of(columns),
        gains=gains or None, keep="all", num_threads=case.num_threads,
    )  # fmt: skip
    step = case.reference if isinstance(case.reference, Step) else None
    metrics = batch_metrics(
        case.metrics, result.t, result.e, result.tau, result.success, dt=case.dt,
        angles=None if step is None else result.q_ref + result.e,
        y0=angles0, y_final=None if step is None else np.tile(step.target, (len(q0), 1)),
        t0=0.0 if step is None else step.t0,
    )  # fmt: skip
    wanted = set(keep)
    kept = tuple(
        Trajectory(
            int(g),
            result.t.copy(),
            result.q[i].copy(),
            result.v[i].copy(),
            result.tau[i].copy(),
            result.q_ref[i].copy(),
            result.e[i].copy(),
            bool(result.success[i]),
            str(result.message[i]),
        )
        for i, g in enumerate(indices)
        if int(g) in wanted
    )
    return ChunkOutput(np.asarray(indices), metrics, tuple(str(m) for m in result.message), kept)
