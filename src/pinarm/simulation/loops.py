"""The simulator's loops: fixed-step RK4 and semi-implicit Euler, and solve_ivp per sample.

Everything is checked before these run (see :mod:`pinarm.simulation.simulate`); the loops call
Pinocchio directly and the controller's fast path, and write into preallocated arrays.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from pinarm.arm.mimic import forward_dynamics
from pinarm.controllers.base import Controller
from pinarm.references.base import RefSample
from pinarm.simulation.plant import FrictionLaw, Stops
from pinarm.simulation.sensing import Measurement

VELOCITY_BOUND = 1e6
"""A joint speed beyond this [rad/s or m/s] counts as a blow-up and stops the run."""

ABA_CONVENTION = pin.Convention.WORLD
"""The convention of the fixed-step loops' ABA: the one ``pin.abaInParallel`` uses, so that
:func:`pinarm.simulate_batch` reproduces :func:`pinarm.simulate` to the last bit."""

ADAPTIVE_BUDGET = 2000
"""``"adaptive"`` may evaluate the dynamics this many times per sample on average (a smooth run
takes ~10-50) plus 100,000; beyond it the run stops (stiff: gains far too high for the arm)."""


@dataclass
class Plan:
    """A checked run: what :func:`pinarm.simulate` hands to the loops."""

    model: pin.Model
    controller: Controller
    reference: Callable[[float], RefSample]
    n_steps: int
    dt: float
    ratio: int
    q0: np.ndarray
    v0: np.ndarray
    limit: np.ndarray | None
    disturbance: Any
    integrator: str
    rtol: float = 1e-9
    atol: float = 1e-9
    friction: FrictionLaw | None = None
    stops: Stops | None = None
    sensor: Measurement | None = None


class Failure(NamedTuple):
    """Where a run stopped: the time of the bad state, its velocity and the plant torque, and
    what stopped it when that was not the state (a bad output, the adaptive budget)."""

    t: float
    v: np.ndarray
    tau: np.ndarray
    reason: str = ""


Outcome = tuple[int, Failure | None]
"""How many samples are valid, and the failure that stopped the run (``None`` if none)."""


@dataclass
class Record:
    """Preallocated output arrays, N = n_steps + 1 rows."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray
    s: np.ndarray
    tau_cmd: np.ndarray | None
    tau_ext: np.ndarray | None
    tau_f: np.ndarray | None = None
    q_meas: np.ndarray | None = None
    v_meas: np.ndarray | None = None


def run_fixed(p: Plan, r: Record) -> Outcome:
    """Integrate with RK4 or semi-implicit Euler; returns the valid sample count and any failure.

    RK4 on the configuration manifold: the stages and the update move from q along
    ``pin.integrate`` (plain addition when nq == nv), which is exact RK4 in the joint angles
    for revolute, prismatic and continuous joints. Semi-implicit Euler updates v first, then q
    with the new v.
    """
    model, controller, reference = p.model, p.controller, p.reference
    data = model.createData()
    aba, integrate = forward_dynamics(model, ABA_CONVENTION), pin.integrate
    compute = controller.compute
    euclid = model.nq == model.nv
    rk4 = p.integrator == "rk4"
    nv, dt, n_steps, ratio = int(model.nv), p.dt, p.n_steps, p.ratio
    h = np.full(nv, dt)
    h2, h6 = h / 2.0, h / 6.0
    limit, dist = p.limit, p.disturbance
    low = None if limit is None else -limit
    fric, stops, sense = p.friction, p.stops, p.sensor
    f_, qm_, vm_ = r.tau_f, r.q_meas, r.v_meas
    t_, q_, v_, a_, tau_ = r.t, r.q, r.v, r.a, r.tau
    qr_, vr_, ar_, s_, cmd_, ext_ = r.q_ref, r.v_ref, r.a_ref, r.s, r.tau_cmd, r.tau_ext
    bound2 = VELOCITY_BOUND * VELOCITY_BOUND
    q, v = p.q0.copy(), p.v0.copy()
    tau = np.zeros(nv)
    s_cur = None
    np.multiply(np.arange(n_steps + 1), dt, out=t_)
    for i in range(n_steps + 1):
        t = i * dt
        ref = reference(t)
        qr_[i], vr_[i], ar_[i] = ref
        if i % ratio == 0:
            if sense is None:
                u = compute(t, q, v, ref)
            else:
                qm, vm = sense(q, v)
                u = compute(t, qm, vm, ref)
            if low is None:
                tau = u
            else:
                cmd_[i] = u  # type: ignore[index]
                tau = np.minimum(np.maximum(u, low), limit)  # type: ignore[arg-type]
            s_cur = controller.s
        elif cmd_ is not None:
            cmd_[i] = cmd_[i - 1]
        if s_cur is not None:
            s_[i] = s_cur
        if sense is not None:
            qm_[i], vm_[i] = qm, vm  # type: ignore[index]
        tau_[i] = tau
        if dist is None:
            tau_p = tau
        else:
            ext = dist(t)
            ext_[i] = ext  # type: ignore[index]
            tau_p = tau + ext
        q_[i] = q
        v_[i] = v
        if fric is None:
            k1 = aba(model, data, q, v, tau_p)
        else:
            f_[i] = tf = fric(v)  # type: ignore[index]
            k1 = aba(model, data, q, v, tau_p + tf)
        a_[i] = k1
        if i == n_steps:
            break
        if rk4:
            x = h2 * v
            q2 = q + x if euclid else integrate(model, q, x)
            v2 = v + h2 * k1
            k2 = aba(model, data, q2, v2, tau_p if fric is None else tau_p + fric(v2))
            x = h2 * v2
            q3 = q + x if euclid else integrate(model, q, x)
            v3 = v + h2 * k2
            k3 = aba(model, data, q3, v3, tau_p if fric is None else tau_p + fric(v3))
            x = h * v3
            q4 = q + x if euclid else integrate(model, q, x)
            v4 = v + h * k3
            k4 = aba(model, data, q4, v4, tau_p if fric is None else tau_p + fric(v4))
            x = h6 * (v + 2.0 * (v2 + v3) + v4)
            q = q + x if euclid else integrate(model, q, x)
            v = v + h6 * (k1 + 2.0 * (k2 + k3) + k4)
        else:
            v = v + h * k1
            x = h * v
            q = q + x if euclid else integrate(model, q, x)
        if stops is not None:
            q, v = stops(i + 1, q, v)
        if not v.dot(v) < bound2:
            return _valid(r, i + 1), Failure((i + 1) * dt, v, np.asarray(tau_p, dtype=float))
    return n_steps + 1, None


def run_adaptive(p: Plan, r: Record) -> Outcome:
    """scipy's ``solve_ivp`` (RK45) over every sample interval with the torque held.

    The state is (δ, v) with q = integrate(q_i, δ), so δ' = v exactly for revolute,
    prismatic and continuous joints. Returns like :func:`run_fixed`.
    """
    from scipy.integrate import solve_ivp

    model, controller, reference = p.model, p.controller, p.reference
    data = model.createData()
    aba = forward_dynamics(model)
    nv, dt = int(model.nv), p.dt
    euclid = model.nq == model.nv
    q, v = p.q0.copy(), p.v0.copy()
    tau = np.zeros(nv)
    s_cur = None
    bound2 = VELOCITY_BOUND * VELOCITY_BOUND
    fric = p.friction
    budget = [100_000]
    for i in range(p.n_steps + 1):
        t = i * dt
        ref = reference(t)
        r.q_ref[i], r.v_ref[i], r.a_ref[i] = ref
        if i % p.ratio == 0:
            qm, vm = (q, v) if p.sensor is None else p.sensor(q, v)
            u = np.array(controller.compute(t, qm, vm, ref))
            tau = u if p.limit is None else np.clip(u, -p.limit, p.limit)
            if r.tau_cmd is not None:
                r.tau_cmd[i] = u
            s_cur = controller.s
        elif r.tau_cmd is not None:
            r.tau_cmd[i] = r.tau_cmd[i - 1]
        if s_cur is not None:
            r.s[i] = s_cur
        if r.q_meas is not None:
            r.q_meas[i], r.v_meas[i] = qm, vm  # type: ignore[index]
        tau_p = tau
        if p.disturbance is not None:
            ext = np.asarray(p.disturbance(t), dtype=float)
            r.tau_ext[i] = ext  # type: ignore[index]
            tau_p = tau + ext
        r.t[i], r.q[i], r.v[i], r.tau[i] = t, q, v, tau
        if fric is not None:
            r.tau_f[i] = fric(v)  # type: ignore[index]
        r.a[i] = aba(model, data, q, v, tau_p if fric is None else tau_p + r.tau_f[i])  # type: ignore[index]
        if i == p.n_steps:
            break
        if not (np.isfinite(tau_p).all() and np.isfinite(r.a[i]).all()):  # solve_ivp would hang
            return _valid(r, i + 1), Failure(t, v, np.asarray(tau_p, dtype=float))
        qi = q
        budget[0] += ADAPTIVE_BUDGET

        def rhs(_t: float, y: np.ndarray, qi: np.ndarray = qi, tau_p: np.ndarray = tau_p) -> Any:
            budget[0] -= 1
            if budget[0] < 0:
                raise _OverBudget(_t)
            qs = qi + y[:nv] if euclid else pin.integrate(model, qi, y[:nv])
            vs = y[nv:]
            tp = tau_p if fric is None else tau_p + fric(vs)
            return np.concatenate((vs, aba(model, data, qs, vs, tp)))

        try:
            sol = solve_ivp(
                rhs, (t, t + dt), np.concatenate((np.zeros(nv), v)), rtol=p.rtol, atol=p.atol
            )
        except _OverBudget as over:
            why = (
                f"the adaptive integrator ran out of its budget of dynamics evaluations at "
                f"t = {over.t:g} s (the system is stiff: gains far too high?); use rk4, smaller dt"
            )
            return _valid(r, i + 1), Failure(over.t, v, tau_p, why)
        y = sol.y[:, -1]
        q = qi + y[:nv] if euclid else np.array(pin.integrate(model, qi, y[:nv]))
        v = y[nv:].copy()
        if p.stops is not None:
            q, v = p.stops(i + 1, q, v)
        if not (sol.success and v.dot(v) < bound2):
            return _valid(r, i + 1), Failure(float(sol.t[-1]), v, tau_p)
    return p.n_steps + 1, None


class _OverBudget(Exception):
    def __init__(self, t: float) -> None:
        self.t = t


def _valid(r: Record, n: int) -> int:
    """Drop trailing samples whose torque or acceleration is not finite."""
    while n > 0 and not (np.isfinite(r.tau[n - 1]).all() and np.isfinite(r.a[n - 1]).all()):
        n -= 1
    return n
