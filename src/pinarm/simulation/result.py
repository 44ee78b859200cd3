"""The results: :class:`SimulationResult` of one run, :class:`BatchResult` of B rollouts (a
rollout axis; ``batch[b]`` is rollout b's :class:`SimulationResult`, views of its arrays)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import NamedTuple

import numpy as np

from pinarm.simulation.plant import Event


class SwitchingLaw(NamedTuple):
    """A sliding-mode controller's law: ``switching`` (``"sign"``, ``"sat"``, ``"tanh"``), Λ
    [1/s], K [rad/s²] and Φ [rad/s], per joint (read by :func:`pinarm.metrics.verdict`)."""

    switching: str
    lam: np.ndarray
    k: np.ndarray
    phi: np.ndarray


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A closed-loop run, sampled every integration step ``dt`` (arrays are read-only).

    Row i belongs to time ``t[i]``: the state there, the torque applied from there to the next
    sample (zero-order hold), and the acceleration that torque produces at the state.

    Attributes:
        t: sample times, shape (N,) [s], ``t[i] = i · dt``.
        q: joint positions, shape (N, nv) [rad or m]: angles and displacements from the
            neutral pose, a continuous joint's angle unwrapped over time (see ``configuration``
            for Pinocchio's vectors).
        v: joint velocities, shape (N, nv) [rad/s or m/s].
        a: joint accelerations, shape (N, nv) [rad/s²], from ABA at (q, v, τ + τ_ext + τ_f)
            (τ_f: the plant's friction, if any); at a stop (``joint_limits``) the unconstrained
            acceleration, which the clamp then cancels.
        tau: the controller's torque after the torque limit, shape (N, nv) [N·m]; held between
            control updates.
        q_ref: desired positions, shape (N, nv) [rad or m] (angles from the neutral pose).
        v_ref: desired velocities, shape (N, nv) [rad/s].
        a_ref: desired accelerations, shape (N, nv) [rad/s²].
        e: the tracking error e = q ⊖ q_ref, shape (N, nv) [rad] (``q − q_ref`` when
            ``nq == nv``; Pinocchio's ``difference``, angles wrapped to (−π, π], otherwise).
        s: the controller's sliding variable at the last control update, shape (N, nv)
            [rad/s], or ``None`` for a controller without one.
        success: ``False`` if the run stopped early because the state blew up.
        message: what happened, with the time and the joint when the run failed.
        tau_cmd: the controller's torque before the limit, shape (N, nv) [N·m], or ``None``
            when no torque limit was given (then it equals ``tau``).
        tau_ext: the external disturbance torque, shape (N, nv) [N·m], or ``None``.
        controller: the controller's name.
        integrator: ``"rk4"``, ``"euler"`` or ``"adaptive"``.
        dt: the integration (and sampling) step [s].
        control_dt: the control period [s], a multiple of ``dt``.
        joint_names: the names of the moving joints.
        tau_friction: the plant's friction torque τ_f at each sample, shape (N, nv) [N·m], or
            ``None`` without ``friction`` (``a`` includes it).
        q_measured: the joint positions the controller saw (noisy, quantised, delayed), shape
            (N, nv) like ``q``, held between control updates, or ``None`` without a
            ``sensor``.
        v_measured: the velocities the controller saw, shape (N, nv) [rad/s], or ``None``.
        events: the joint-limit hits (:class:`~pinarm.simulation.plant.Event`: time, joint,
            kind, velocity), in time order; empty without ``joint_limits``.
        switching_law: the sliding-mode controller's law (Λ, K, Φ) for the verdict's sampled
            stability check, or ``None`` for other controllers.
        delay: the sensor's delay [control periods].
        configuration: Pinocchio's configurations, shape (N, nq) (``nq == nv`` unless the arm
            has continuous joints, whose configuration is (cos θ, sin θ)); what
            :func:`pinarm.viz.record` and the arm's methods take. Defaults to ``q``.
        position_units, velocity_units, effort_units: each joint's unit, shape (nv,)
            (``"rad"``/``"m"``, ``"rad/s"``/``"m/s"``, ``"N·m"``/``"N"``; see
            :attr:`pinarm.Arm.position_units`); empty when not known.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray
    e: np.ndarray
    s: np.ndarray | None
    success: bool
    message: str
    tau_cmd: np.ndarray | None = None
    tau_ext: np.ndarray | None = None
    controller: str = ""
    integrator: str = "rk4"
    dt: float = 0.0
    control_dt: float = 0.0
    joint_names: tuple[str, ...] = ()
    tau_friction: np.ndarray | None = None
    q_measured: np.ndarray | None = None
    v_measured: np.ndarray | None = None
    events: tuple[Event, ...] = ()
    switching_law: SwitchingLaw | None = field(default=None, repr=False)
    delay: int = 0

    configuration: np.ndarray | None = None
    position_units: tuple[str, ...] = ()
    velocity_units: tuple[str, ...] = ()
    effort_units: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.configuration is None:
            object.__setattr__(self, "configuration", self.q)
        for value in list(self.__dict__.values()):
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    @property
    def n_samples(self) -> int:
        """The number of samples N."""
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        t_end = self.t[-1] if self.t.size else float("nan")
        return (
            f"SimulationResult({self.controller!r}, {self.integrator}, N={self.n_samples}, "
            f"t_end={t_end:g} s, success={self.success}, message={self.message!r})"
        )


@dataclass(frozen=True, eq=False)
class BatchResult:
    """The trajectories of the kept rollouts and the outcome of every rollout.

    Rollout b's trajectory, ``result.q[k]`` with ``result.indices[k] == b``, is what
    :func:`pinarm.simulate` returns for the same case, sample for sample; a failed rollout's rows
    are NaN after its last valid sample (its ``q_ref`` and ``v_ref`` too, unless the reference
    is shared: that one is stored once for all rollouts). ``result[b]`` (or
    :meth:`rollout`) is rollout b's :class:`SimulationResult`, whose arrays are views of these.
    Every array is read-only.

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
        final_q: every rollout's last valid joint positions, (B, nv) (a continuous joint of a
            rollout whose trajectory is not kept: its angle in (−π, π]).
        final_v: every rollout's last valid velocity, (B, nv).
        n_valid: every rollout's number of valid samples, (B,) int (N for a success).
        controller: the controller's name.
        integrator: ``"rk4"``, ``"euler"`` or ``"adaptive"``.
        dt: integration step [s].
        control_dt: control period [s].
        joint_names: the arm's moving joints.
        configuration: Pinocchio's configurations, (B_kept, N, nq); ``q`` itself when
            nq = nv.
        a, a_ref, tau_cmd, tau_ext, tau_friction, q_measured, v_measured: (B_kept, N, nv), as
            the :class:`SimulationResult` attributes of the same names (``None`` where those
            are).
        events: every rollout's joint-limit events, (B,) tuples.
        switching_law: the sliding-mode law, its arrays (B, nv), or ``None``.
        delay: the sensor's delay [control periods].
        position_units, velocity_units, effort_units: each joint's unit, (nv,).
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
    a: np.ndarray | None = None
    a_ref: np.ndarray | None = None
    tau_cmd: np.ndarray | None = None
    tau_ext: np.ndarray | None = None
    tau_friction: np.ndarray | None = None
    q_measured: np.ndarray | None = None
    v_measured: np.ndarray | None = None
    events: tuple[tuple[Event, ...], ...] = ()
    switching_law: SwitchingLaw | None = field(default=None, repr=False)
    delay: int = 0
    position_units: tuple[str, ...] = ()
    velocity_units: tuple[str, ...] = ()
    effort_units: tuple[str, ...] = ()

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

    def __getitem__(self, b: int) -> SimulationResult:
        return self.rollout(b)

    def rollout(self, b: int) -> SimulationResult:
        """Rollout b's :class:`SimulationResult`; its arrays are views of this batch's.

        Raises:
            IndexError: no rollout b, or its trajectory was not kept (``keep``).
        """
        rows = self.n_rollouts
        if not isinstance(b, (int, np.integer)) or not -rows <= b < rows:
            raise IndexError(f"rollout: expected an index in 0..{rows - 1}, got {b!r}")
        b = int(b) % rows
        where = np.flatnonzero(self.indices == b)
        if not where.size:
            raise IndexError(
                f"rollout {b}: its trajectory was not kept (keep = {self.indices.tolist()}); "
                "run with keep='all' or a list of indices that includes it"
            )
        k, n = int(where[0]), int(self.n_valid[b])

        def cut(x: np.ndarray | None) -> np.ndarray | None:
            return None if x is None else x[k, :n]

        law = self.switching_law
        return SimulationResult(
            t=self.t[:n], q=cut(self.q), v=cut(self.v), a=cut(self.a), tau=cut(self.tau),  # type: ignore[arg-type]
            q_ref=cut(self.q_ref), v_ref=cut(self.v_ref), a_ref=cut(self.a_ref), e=cut(self.e),  # type: ignore[arg-type]
            s=cut(self.s), success=bool(self.success[b]), message=self.message[b],
            tau_cmd=cut(self.tau_cmd), tau_ext=cut(self.tau_ext), controller=self.controller,
            integrator=self.integrator, dt=self.dt, control_dt=self.control_dt,
            joint_names=self.joint_names, tau_friction=cut(self.tau_friction),
            q_measured=cut(self.q_measured), v_measured=cut(self.v_measured),
            events=self.events[b] if self.events else (),
            switching_law=None if law is None else SwitchingLaw(
                law.switching, law.lam[b], law.k[b], law.phi[b]),
            delay=self.delay,
            configuration=None if self.configuration is self.q else cut(self.configuration),
            position_units=self.position_units, velocity_units=self.velocity_units,
            effort_units=self.effort_units,
        )  # fmt: skip

    def __repr__(self) -> str:
        ok = int(np.count_nonzero(self.success))
        return (
            f"BatchResult(rollouts={self.n_rollouts}, kept={len(self.indices)}, "
            f"samples={len(self.t)}, succeeded={ok}/{self.n_rollouts}, "
            f"controller={self.controller!r}, integrator={self.integrator!r}, dt={self.dt:g})"
        )
