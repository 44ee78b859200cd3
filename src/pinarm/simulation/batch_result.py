""":class:`BatchResult`: B closed-loop rollouts of :func:`~pinarm.simulation.batch.simulate_batch`."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True)
class BatchResult:
    """The trajectories of the kept rollouts and the outcome of every rollout.

    Rollout b's trajectory, ``result.q[k]`` with ``result.indices[k] == b``, is what
    :func:`pinarm.simulate` returns for the same case, sample for sample; a failed rollout's rows
    are NaN after its last valid sample. Every array is read-only.

    Attributes:
        t: sample times, (N,) [s].
        q: joint positions, (B_kept, N, nv) [rad or m], as :attr:`pinarm.SimulationResult.q`
            (Pinocchio's nq configurations in ``configuration``).
        v: joint velocities, (B_kept, N, nv) [rad/s].
        tau: applied (clipped, held) joint torques, (B_kept, N, nv) [N·m].
        q_ref: desired positions, (B_kept, N, nv).
        v_ref: desired velocities, (B_kept, N, nv).
        e: position errors q ⊖ q_d, (B_kept, N, nv).
        s: the sliding variable, (B_kept, N, nv), or ``None`` for controllers without one.
        success: whether each rollout reached the end, (B,) bool.
        message: one line per rollout, as :attr:`pinarm.SimulationResult.message`.
        failure_time: when each rollout blew up, (B,) [s], NaN for those that did not.
        indices: the rollouts whose trajectories are kept, (B_kept,) int.
        final_q: every rollout's last valid joint positions, (B, nv).
        final_v: every rollout's last valid velocity, (B, nv).
        n_valid: every rollout's number of valid samples, (B,) int (N for a success).
        controller: the controller's name.
        integrator: ``"rk4"`` or ``"euler"``.
        dt: integration step [s].
        control_dt: control period [s].
        joint_names: the arm's moving joints.
        configuration: Pinocchio's configurations, (B_kept, N, nq); ``q`` itself when
            nq = nv.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    e: np.ndarray
    s: np.ndarray | None
    success: np.ndarray
    message: tuple[str, ...]
    failure_time: np.ndarray
    indices: np.ndarray
    final_q: np.ndarray
    final_v: np.ndarray
    n_valid: np.ndarray
    controller: str = ""
    integrator: str = "rk4"
    dt: float = 1e-3
    control_dt: float = 1e-3
    joint_names: tuple[str, ...] = ()
    configuration: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.configuration is None:
            object.__setattr__(self, "configuration", self.q)
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    @property
    def n_rollouts(self) -> int:
        """B, the number of rollouts."""
        return len(self.success)

    def __len__(self) -> int:
        return self.n_rollouts

    def __repr__(self) -> str:
        ok = int(np.count_nonzero(self.success))
        return (
            f"BatchResult(rollouts={self.n_rollouts}, kept={len(self.indices)}, "
            f"samples={len(self.t)}, succeeded={ok}/{self.n_rollouts}, "
            f"controller={self.controller!r}, integrator={self.integrator!r}, dt={self.dt:g})"
        )
