"""The one loop: B rows of closed loops, stepped together; :func:`pinarm.simulate` is B = 1.

Every control period the loop samples the reference, measures (the sensor), calls the
controllers of all running rows at once, clips their torques and hands the plant stepper
(:mod:`pinarm.simulation.plant`) the whole interval over which the torque is held; then it
records the kept rows, turns the stepper's clamps into joint-limit events and drops the rows
that blew up (each with its time and joint), so the others go on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np

from pinarm.references.base import RefSample
from pinarm.simulation.events import Contacts, limit_events
from pinarm.simulation.plant import Event, Stepper, StopRows
from pinarm.simulation.sensing import Measurement

_new = tuple.__new__


class RowController(Protocol):
    """What the loop needs of the controllers of B rows (:class:`pinarm.Controller` with rows)."""

    s: np.ndarray | None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ for every running row, (b, nv), from q (b, nq), v (b, nv) and the reference
        sample (each field (nv,) when shared, else (b, nv))."""
        ...

    def select(self, keep: np.ndarray) -> None:
        """Keep only the rows ``keep`` (a boolean mask over the running rows)."""


class Failure(NamedTuple):
    """Where a rollout stopped: the time of the bad state, its velocity and the plant torque,
    and what stopped it when that was not the state (a bad output, the adaptive budget)."""

    t: float
    v: np.ndarray
    tau: np.ndarray
    reason: str = ""


@dataclass
class Plan:
    """A checked batch of B rows (what :func:`pinarm.simulate_batch` hands to :func:`run_fixed`).

    Attributes:
        controller: the rows' controllers.
        references: the distinct reference samplers; ``ref_index`` (B,) picks each row's, or
            ``None`` when every row shares ``references[0]``.
        n_steps, dt, ratio: steps, integration step [s], control period in steps.
        q0, v0: start states, (B, nq) and (B, nv).
        limit: the torque limit, (nv,) or (B, nv), or ``None``.
        disturbance: τ_ext(t): one function for every row (→ (nv,)), one per row, or ``None``.
        stepper: the plant stepper; ``friction`` whether the plant has friction.
        stops: the joint stops (for the events), ``vmax`` (nv,) the velocity limits, ``names``
            the joints' names.
        sensor: the rows' measurement, or ``None`` for the exact state.
        record: (B,) intp, each row's place among the kept trajectories, −1 for none.
    """

    controller: RowController
    references: tuple[Callable[[float], RefSample], ...]
    ref_index: np.ndarray | None
    n_steps: int
    dt: float
    ratio: int
    q0: np.ndarray
    v0: np.ndarray
    limit: np.ndarray | None
    disturbance: Callable[[float], Any] | Sequence[Callable[[float], Any]] | None
    stepper: Stepper
    friction: bool
    stops: StopRows | None
    vmax: np.ndarray
    names: tuple[str, ...]
    sensor: Measurement | None
    record: np.ndarray


@dataclass
class Record:
    """The kept rows' trajectories, (N, K, ·) with N = n_steps + 1 (sample-major: a sample of all
    kept rows is one contiguous block); references shared by all rows are (N, nv)."""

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
    tau_f: np.ndarray | None
    q_meas: np.ndarray | None
    v_meas: np.ndarray | None
    has_s: bool = False


@dataclass
class Outcome:
    """Every row's end: valid samples, last valid state, failure and events."""

    n_valid: np.ndarray
    final_q: np.ndarray
    final_v: np.ndarray
    failures: dict[int, Failure] = field(default_factory=dict)
    events: list[list[Event]] = field(default_factory=list)


def allocate(p: Plan, kept: int, nq: int, nv: int, has_s: bool = True) -> Record:
    """The record of ``kept`` rows, NaN-filled (a failed row stays NaN after its end)."""
    n = p.n_steps + 1

    def rows(width: int = nv, shared: bool = False) -> np.ndarray:
        return np.full((n, width) if shared else (n, kept, width), np.nan)

    shared = p.ref_index is None
    return Record(
        t=np.multiply(np.arange(n), p.dt), q=rows(nq), v=rows(), a=rows(), tau=rows(),
        q_ref=rows(shared=shared), v_ref=rows(shared=shared), a_ref=rows(shared=shared),
        s=np.zeros((n, kept, nv)), tau_cmd=rows() if p.limit is not None else None,
        tau_ext=rows() if p.disturbance is not None else None,
        tau_f=rows() if p.friction else None, q_meas=rows(nq) if p.sensor is not None else None,
        v_meas=rows() if p.sensor is not None else None,
    )  # fmt: skip


def run_fixed(p: Plan, r: Record, out: Outcome) -> None:
    """Step every row of ``p`` to the end (or its failure), recording the kept rows in ``r``."""
    rows, nq = p.q0.shape
    nv = p.v0.shape[1]
    n_total, ratio, dt = p.n_steps + 1, p.ratio, p.dt
    controller, stepper, sense = p.controller, p.stepper, p.sensor
    compute = controller.compute
    shared = p.ref_index is None
    reference = p.references[0]
    limit = p.limit
    low = None if limit is None else -limit
    dist = p.disturbance
    dist_rows = dist is not None and not callable(dist)
    active = np.arange(rows)
    ref_index = p.ref_index
    dest = p.record
    whole = r.q.shape[1] == rows and bool((dest == active).all())
    sel = dest >= 0
    d = dest[sel]
    scratch = (
        np.empty((ratio, rows, nq)), np.empty((ratio, rows, nv)), np.empty((ratio, rows, nv)),
        np.empty((ratio, rows, nv)) if p.friction else None,
    )  # fmt: skip
    ext = np.empty((ratio, rows, nv)) if dist is not None else None
    qr_, vr_, ar_, s_, tau_ = r.q_ref, r.v_ref, r.a_ref, r.s, r.tau
    cmd_, ext_, qm_, vm_ = r.tau_cmd, r.tau_ext, r.q_meas, r.v_meas
    contacts = Contacts(rows, nq, p.vmax) if p.stops is not None else None
    q, v = p.q0.copy(), p.v0.copy()
    s_cur = qm = vm = None
    prev: tuple[np.ndarray, np.ndarray] | None = None
    full = (n_total // ratio) * ratio  # intervals from here on are cut short by the end
    stops = p.stops is not None
    ev = (p.stops, dt, p.names, p.vmax)
    one_row = rows == 1
    for i in range(0, n_total, ratio):
        t = i * dt
        if i < full:
            n, advance = ratio, i + ratio < n_total
        else:
            n = n_total - i
            advance = False
        # the reference over the interval; the controller sees its sample at t
        if shared:
            if n == 1:
                ref0 = ref = reference(t)
                qr_[i], vr_[i], ar_[i] = ref
            else:
                for j in range(n):
                    ref = reference((i + j) * dt)
                    qr_[i + j], vr_[i + j], ar_[i + j] = ref
                ref0 = RefSample(qr_[i], vr_[i], ar_[i])
            if one_row:  # (1, nv) like the state: numpy's ops on rows do not broadcast then
                ref0 = _new(RefSample, (ref0[0][None], ref0[1][None], ref0[2][None]))
        else:
            ref0 = _row_refs(p.references, ref_index, t)  # type: ignore[arg-type]
            if n > 1:
                later = [_row_refs(p.references, ref_index, (i + j) * dt) for j in range(1, n)]  # type: ignore[arg-type]
        if sense is None:
            u = compute(t, q, v, ref0)
        else:
            qm, vm = sense(q, v)
            u = compute(t, qm, vm, ref0)
        tau = u if low is None else np.minimum(np.maximum(u, low), limit)  # type: ignore[arg-type]
        s_cur = controller.s
        if dist is not None:
            ext_i = ext[:n, : len(active)]  # type: ignore[index]
            for j in range(n):
                tj = (i + j) * dt
                if dist_rows:
                    ext_i[j] = [dist[int(a)](tj) for a in active]  # type: ignore[index]
                else:
                    ext_i[j] = dist(tj)  # type: ignore[operator]
        else:
            ext_i = None
        if whole:  # the stepper writes straight into the record
            step = stepper.step_interval(q, v, tau, ext_i, n, advance, r.q, r.v, r.a, r.tau_f, at=i)
            if n == 1:
                tau_[i] = tau
                if s_cur is not None:
                    s_[i] = s_cur
                if cmd_ is not None:
                    cmd_[i] = u
                if ext_ is not None:
                    ext_[i] = ext_i[0]  # type: ignore[index]
                if qm_ is not None:
                    qm_[i], vm_[i] = qm, vm  # type: ignore[index]
            else:
                tau_[i : i + n] = tau
                if s_cur is not None:
                    s_[i : i + n] = s_cur
                if cmd_ is not None:
                    cmd_[i : i + n] = u
                if ext_ is not None:
                    ext_[i : i + n] = ext_i
                if qm_ is not None:
                    qm_[i : i + n], vm_[i : i + n] = qm, vm  # type: ignore[index]
            if not shared:
                qr_[i], vr_[i], ar_[i] = ref0
                for j in range(1, n):
                    qr_[i + j], vr_[i + j], ar_[i + j] = later[j - 1]
        else:
            b = len(active)
            Q, V, A = scratch[0][:n, :b], scratch[1][:n, :b], scratch[2][:n, :b]
            F = None if scratch[3] is None else scratch[3][:n, :b]
            step = stepper.step_interval(q, v, tau, ext_i, n, advance, Q, V, A, F)
            if d.size:
                _record(r, i, n, d, sel, Q, V, A, F, tau, s_cur, u, ext_i, qm, vm, ref0,
                        None if shared or n == 1 else later)  # fmt: skip
        q, v, failed = step[0], step[1], step[2]
        if stops:
            if whole:
                limit_events(*ev, i, n, advance, r.q, r.v, i, step, active, contacts, out.events)  # type: ignore[arg-type]
            else:
                limit_events(*ev, i, n, advance, Q, V, 0, step, active, contacts, out.events)  # type: ignore[arg-type]
        if failed is not None and whole:
            Q, V, A = r.q[i : i + n], r.v[i : i + n], r.a[i : i + n]
        if failed is None:
            if not whole:
                prev = (Q[n - 1].copy(), V[n - 1].copy())
            continue
        # rows that blew up: their end, then drop them
        bad: np.ndarray = failed > 0
        for k in np.flatnonzero(bad).tolist():
            j = int(failed[k])
            row = int(active[k])
            tau_p = tau[k] if ext_i is None else tau[k] + ext_i[j - 1, k]
            v_bad = (V[j, k] if j < n else step.v[k]).copy()
            last_ok = bool(np.isfinite(tau_p).all() and np.isfinite(A[j - 1, k]).all())
            n_ok = i + j if last_ok else i + j - 1
            out.n_valid[row] = n_ok
            src = j - 1 if last_ok else j - 2
            if src >= 0:
                out.final_q[row], out.final_v[row] = Q[src, k], V[src, k]
            elif whole and i > 0:  # the sample before this interval, in the record
                out.final_q[row], out.final_v[row] = r.q[i - 1, k], r.v[i - 1, k]
            elif prev is not None:
                out.final_q[row], out.final_v[row] = prev[0][k], prev[1][k]
            out.failures[row] = Failure((i + j) * dt, v_bad, np.asarray(tau_p, dtype=float))
            if dest[row] >= 0:
                blank(r, int(dest[row]), n_ok, shared)
        keep: np.ndarray = ~bad
        prev = (Q[n - 1][keep], V[n - 1][keep])
        active = active[keep]
        if not len(active):
            break
        q, v = q[keep], v[keep]
        controller.select(keep)
        if sense is not None:
            sense.select(keep)
        if ref_index is not None:
            ref_index = ref_index[keep]
        if contacts is not None:
            contacts.select(keep)
        stepper.set_rows(active)
        dest = p.record[active]
        sel = dest >= 0
        d = dest[sel]
        whole = False
    if len(active):
        out.final_q[active], out.final_v[active] = q, v


def _record(
    r: Record, i: int, n: int, d: np.ndarray, sel: np.ndarray, Q: np.ndarray, V: np.ndarray,
    A: np.ndarray, F: np.ndarray | None, tau: np.ndarray, s: np.ndarray | None, u: np.ndarray,
    ext: np.ndarray | None, qm: Any, vm: Any, ref0: RefSample, later: list[RefSample] | None,
) -> None:  # fmt: skip
    """Copy the kept rows ``sel`` of one interval to their places ``d`` in the record."""
    sl = slice(i, i + n)
    r.q[sl, d], r.v[sl, d], r.a[sl, d] = Q[:, sel], V[:, sel], A[:, sel]
    if F is not None:
        r.tau_f[sl, d] = F[:, sel]  # type: ignore[index]
    r.tau[sl, d] = tau[sel]
    if s is not None:
        r.s[sl, d] = s[sel]
    if r.tau_cmd is not None:
        r.tau_cmd[sl, d] = u[sel]
    if r.tau_ext is not None:
        r.tau_ext[sl, d] = ext[:, sel]  # type: ignore[index]
    if r.q_meas is not None:
        r.q_meas[sl, d], r.v_meas[sl, d] = qm[sel], vm[sel]  # type: ignore[index]
    if r.q_ref.ndim == 3:
        r.q_ref[i, d], r.v_ref[i, d], r.a_ref[i, d] = (x[sel] for x in ref0)
        for j in range(1, n):
            r.q_ref[i + j, d], r.v_ref[i + j, d], r.a_ref[i + j, d] = (
                x[sel]
                for x in later[j - 1]  # type: ignore[index]
            )


def _row_refs(
    refs: tuple[Callable[[float], RefSample], ...], index: np.ndarray, t: float
) -> RefSample:
    """Each running row's reference sample at t, fields (b, nv)."""
    samples = [r(t) for r in refs]
    return RefSample(*(np.stack([x[j] for x in samples])[index] for j in range(3)))


def blank(r: Record, k: int, n_ok: int, shared: bool) -> None:
    """NaN after a failed kept row's last valid sample (its reference too, unless shared)."""
    arrays = [r.q, r.v, r.a, r.tau, r.tau_cmd, r.tau_ext, r.tau_f, r.q_meas, r.v_meas]
    if not shared:
        arrays += [r.q_ref, r.v_ref, r.a_ref]
    for x in arrays:
        if x is not None:
            x[n_ok:, k] = np.nan
    r.s[n_ok:, k] = np.nan
