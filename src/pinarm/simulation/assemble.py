"""The one result assembly: the loop's record and outcome → a :class:`BatchResult` (whose
``result[b]`` is rollout b's :class:`SimulationResult`, views of the same arrays)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.simulation.plant import VELOCITY_BOUND
from pinarm.simulation.result import BatchResult, SwitchingLaw
from pinarm.simulation.step import Failure, Outcome, Plan, Record


def assemble(
    arm: Arm, controller: Controller, p: Plan, r: Record, out: Outcome, indices: np.ndarray,
    integrator: str, table: Mapping[str, np.ndarray], sensing: Any,
) -> BatchResult:  # fmt: skip
    """The :class:`BatchResult` of a finished loop."""
    rows = len(p.q0)
    n_total = p.n_steps + 1
    kept = len(indices)
    nv = arm.nv

    def traj(x: np.ndarray | None) -> np.ndarray | None:
        return None if x is None else x.transpose(1, 0, 2)

    configuration = traj(r.q)
    assert configuration is not None
    if p.ref_index is None:
        shape = (kept, n_total, nv)
        q_ref, v_ref, a_ref = (np.broadcast_to(x, shape) for x in (r.q_ref, r.v_ref, r.a_ref))
    else:
        q_ref, v_ref, a_ref = traj(r.q_ref), traj(r.v_ref), traj(r.a_ref)  # type: ignore[assignment]
    if arm.nq == arm.nv:
        q = configuration
        e = q - q_ref
    else:
        q = np.full((kept, n_total, nv), np.nan)
        e = np.full((kept, n_total, nv), np.nan)
        for k, b in enumerate(indices.tolist()):
            n = int(out.n_valid[b])
            if n:
                q[k, :n] = arm.trajectory_angles(configuration[k, :n])
                e[k, :n] = arm.joint_error(configuration[k, :n], q_ref[k, :n])
    q_meas = traj(r.q_meas)
    if q_meas is not None and arm.nq != arm.nv:
        angles = np.full((kept, n_total, nv), np.nan)
        for k, b in enumerate(indices.tolist()):
            n = int(out.n_valid[b])
            if n:
                angles[k, :n] = arm.trajectory_angles(q_meas[k, :n])
        q_meas = angles
    if arm.nq == arm.nv:
        final_q = out.final_q.copy()
    else:  # a kept rollout's unwrapped angles; the others' continuous joints in (−π, π]
        final_q = np.array([arm.angles(x) for x in out.final_q]).reshape(rows, nv)
        for k, b in enumerate(indices.tolist()):
            if out.n_valid[b]:
                final_q[b] = q[k, int(out.n_valid[b]) - 1]
    has_s = p.controller.s is not None
    done = f"reached t = {p.n_steps * p.dt:g} s"
    messages = tuple(
        done
        if b not in out.failures
        else failure_message(arm, out.failures[b], int(n), p.dt * max(int(n) - 1, 0))
        for b, n in enumerate(out.n_valid.tolist())
    )
    times = np.full(rows, np.nan)
    for b, f in out.failures.items():
        times[b] = f.t
    sensor = None if sensing is None else sensing[0][0]
    return BatchResult(
        t=r.t, q=q, v=traj(r.v), tau=traj(r.tau), q_ref=q_ref, v_ref=v_ref, e=e,  # type: ignore[arg-type]
        s=traj(r.s) if has_s else None, success=np.array([b not in out.failures for b in range(rows)]),
        message=messages, failure_time=times, indices=indices, final_q=final_q,
        final_v=out.final_v.copy(), n_valid=out.n_valid.copy(), controller=controller.name,
        integrator=integrator, dt=p.dt, control_dt=p.dt * p.ratio, joint_names=arm.joint_names,
        configuration=configuration, a=traj(r.a), a_ref=a_ref, tau_cmd=traj(r.tau_cmd),
        tau_ext=traj(r.tau_ext), tau_friction=traj(r.tau_f), q_measured=q_meas,
        v_measured=traj(r.v_meas), events=tuple(tuple(x) for x in out.events),
        switching_law=switching_law(controller, table, rows),
        delay=0 if sensor is None else sensor.delay, position_units=arm.position_units,
        velocity_units=arm.velocity_units, effort_units=arm.effort_units,
    )  # fmt: skip


def switching_law(
    controller: Controller, table: Mapping[str, np.ndarray], rows: int
) -> SwitchingLaw | None:
    """The sliding-mode law of the paper's SMC, per row (the verdict's sampled-stability check)."""
    if type(controller) is not SlidingMode:
        return None
    c = controller

    def row(name: str) -> np.ndarray:
        value = table.get(name, getattr(c, name))
        return np.array(np.broadcast_to(value, (rows, len(c.lam))))

    return SwitchingLaw(c.switching, row("lam"), row("k"), row("phi"))


def failure_message(arm: Arm, f: Failure, n_valid: int, t_last: float) -> str:
    """One line: what stopped a rollout, when, on which joint."""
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
