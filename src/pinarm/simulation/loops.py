"""``integrator="adaptive"``: scipy's ``solve_ivp`` per sample interval, one rollout at a time.

The fixed-step integrators are the one loop of :mod:`pinarm.simulation.step`; this one is the
cross-check, too slow for a batch (each rollout needs its own step sizes), so it steps one row
of the same plan into the same record.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.arm.mimic import forward_dynamics
from pinarm.controllers.base import Controller
from pinarm.references.base import RefSample
from pinarm.simulation.plant import VELOCITY_BOUND, Stops
from pinarm.simulation.sensing import Measurement
from pinarm.simulation.step import Failure, Outcome, Plan, Record, blank

ADAPTIVE_BUDGET = 2000
"""``"adaptive"`` may evaluate the dynamics this many times per sample on average (a smooth run
takes ~10-50) plus 100,000; beyond it the run stops (stiff: gains far too high for the arm)."""


def run_adaptive(
    arm: Arm, p: Plan, r: Record, out: Outcome, b: int, controller: Controller, rtol: float,
    atol: float,
) -> None:  # fmt: skip
    """Rollout ``b`` of ``p`` with RK45 over every sample interval, the torque held."""
    from scipy.integrate import solve_ivp

    stepper: Any = p.stepper
    g = int(stepper.plant.group[b])
    model = stepper.plant.models[g]
    # the plant stepper's own forward dynamics (the compiled one's), else Pinocchio's bindings
    compiled_fd = getattr(stepper, "forward_dynamics", None)
    if compiled_fd is None:
        data, fd = model.createData(), forward_dynamics(model)

        def aba(q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
            return fd(model, data, q, v, tau)
    else:

        def aba(q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
            return compiled_fd(b, q, v, tau)

    nv, dt = int(model.nv), p.dt
    euclid = model.nq == model.nv
    fr = stepper.plant.friction
    fric = None
    if fr is not None:
        nb, nfc, inv = -fr.viscous[b], -fr.coulomb[b], 1.0 / fr.v_s[b]

        def fric(x: np.ndarray) -> np.ndarray:
            return nb * x + nfc * np.tanh(x * inv)

    k = int(p.record[b])
    stops = Stops(arm, p.q0[b], dt) if p.stops is not None else None
    sense = p.sensor
    if sense is not None:  # this row's own measurement
        sense = _one_row(sense, b)
    limit = None if p.limit is None else (p.limit if p.limit.ndim == 1 else p.limit[b])
    dist = p.disturbance
    if dist is not None and not callable(dist):
        dist = dist[b]
    ref_fn = p.references[0 if p.ref_index is None else int(p.ref_index[b])]
    shared = p.ref_index is None
    q, v = p.q0[b].copy(), p.v0[b].copy()
    tau = np.zeros(nv)
    s_cur = None
    bound2 = VELOCITY_BOUND * VELOCITY_BOUND
    budget = [100_000]
    keep = k >= 0
    qm = vm = None
    for i in range(p.n_steps + 1):
        t = i * dt
        ref = ref_fn(t)
        if keep and not shared:
            r.q_ref[i, k], r.v_ref[i, k], r.a_ref[i, k] = ref
        elif shared and b == 0:
            r.q_ref[i], r.v_ref[i], r.a_ref[i] = ref
        if i % p.ratio == 0:
            if sense is None:
                qm, vm = q, v
            else:
                qm2, vm2 = sense(q[None], v[None])
                qm, vm = qm2[0], vm2[0]
            u = np.array(controller.compute(t, qm, vm, RefSample(*ref)))
            tau = u if limit is None else np.clip(u, -limit, limit)
            if keep and r.tau_cmd is not None:
                r.tau_cmd[i, k] = u
            s_cur = controller.s
        elif keep and r.tau_cmd is not None:
            r.tau_cmd[i, k] = r.tau_cmd[i - 1, k]
        tau_p = tau
        if dist is not None:
            ext = np.asarray(dist(t), dtype=float)
            if keep:
                r.tau_ext[i, k] = ext  # type: ignore[index]
            tau_p = tau + ext
        tf = None if fric is None else fric(v)
        a = aba(q, v, tau_p if tf is None else tau_p + tf)
        if keep:
            r.q[i, k], r.v[i, k], r.tau[i, k], r.a[i, k] = q, v, tau, a
            if s_cur is not None:
                r.s[i, k] = s_cur
            if r.q_meas is not None:
                r.q_meas[i, k], r.v_meas[i, k] = qm, vm  # type: ignore[index]
            if tf is not None:
                r.tau_f[i, k] = tf  # type: ignore[index]
        out.final_q[b], out.final_v[b] = q, v
        if i == p.n_steps:
            break
        if not (np.isfinite(tau_p).all() and np.isfinite(a).all()):  # solve_ivp would hang
            _fail(p, r, out, b, i, Failure(t, v, np.asarray(tau_p, dtype=float)))
            return
        qi = q
        budget[0] += ADAPTIVE_BUDGET

        def rhs(
            _t: float, y: np.ndarray, qi: np.ndarray = qi, tau_p: np.ndarray = tau_p
        ) -> np.ndarray:
            budget[0] -= 1
            if budget[0] < 0:
                raise _OverBudget(_t)
            qs = qi + y[:nv] if euclid else pin.integrate(model, qi, y[:nv])
            vs = y[nv:]
            tp = tau_p if fric is None else tau_p + fric(vs)
            return np.concatenate((vs, aba(qs, vs, tp)))

        try:
            sol = solve_ivp(
                rhs, (t, t + dt), np.concatenate((np.zeros(nv), v)), rtol=rtol, atol=atol
            )
        except _OverBudget as over:
            why = (
                f"the adaptive integrator ran out of its budget of dynamics evaluations at "
                f"t = {over.t:g} s (the system is stiff: gains far too high?); use rk4, smaller dt"
            )
            _fail(p, r, out, b, i + 1, Failure(over.t, v, tau_p, why))
            return
        y = sol.y[:, -1]
        q = qi + y[:nv] if euclid else np.array(pin.integrate(model, qi, y[:nv]))
        v = y[nv:].copy()
        if stops is not None:
            q, v = stops(i + 1, q, v)
            out.events[b] = list(stops.events)
        if not (sol.success and v.dot(v) < bound2):
            _fail(p, r, out, b, i + 1, Failure(float(sol.t[-1]), v, tau_p))
            return


def _fail(p: Plan, r: Record, out: Outcome, b: int, n: int, failure: Failure) -> None:
    """Rollout b stopped: valid samples (those with a finite torque and acceleration) up to n."""
    k = int(p.record[b])
    if k >= 0:
        while n > 0 and not (
            np.isfinite(r.tau[n - 1, k]).all() and np.isfinite(r.a[n - 1, k]).all()
        ):
            n -= 1
        blank(r, k, n, p.ref_index is None)
    out.n_valid[b] = n
    out.failures[b] = failure


def _one_row(sense: Measurement, b: int) -> Measurement:
    """Row b of a measurement, alone (its own generator, filter and delay line)."""
    import copy

    one = copy.copy(sense)
    one.rows = np.array([b])
    one.buffer = type(sense.buffer)(maxlen=sense.buffer.maxlen)
    one.v_f = sense.v_f[b : b + 1].copy()
    one.last = None
    return one


class _OverBudget(Exception):
    def __init__(self, t: float) -> None:
        self.t = t
