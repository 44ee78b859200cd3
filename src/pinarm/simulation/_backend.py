"""The stepping seam of :func:`~pinarm.simulation.batch.simulate_batch`: a plan in, arrays out.

:func:`run_numpy` steps every rollout of a :class:`BatchPlan` together: the plant through
``pinocchio.abaInParallel`` on one ``ModelPool`` per distinct plant (the rows are sorted so that
each plant's rollouts are one contiguous block), the control law vectorised in numpy
(:mod:`~pinarm.simulation.batch_laws`). It repeats :func:`pinarm.simulation.loops.run_fixed`
operation for operation. A compiled backend that loops over per-rollout models would take the
same plan and return the same :class:`BatchOutput`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinarm.references.base import RefSample
from pinarm.simulation.batch_laws import BatchLaw
from pinarm.simulation.loops import VELOCITY_BOUND, Failure

WORLD = pin.Convention.WORLD
"""The convention ``abaInParallel`` uses; a single-rollout group calls ``pin.aba`` with it too."""


@dataclass(frozen=True)
class BatchPlan:
    """A checked batch, rows in plant order (row r is rollout ``order[r]`` of the caller).

    Attributes:
        models: one Pinocchio model per distinct plant.
        group: the plant of every row, (B,) int, non-decreasing.
        law: the vectorised control law, its rows in the same order.
        references: the distinct reference samplers.
        ref_index: the reference of every row, (B,) int, or ``None`` when all share one.
        q0: initial configurations, (B, nq); v0: initial velocities, (B, nv).
        n_steps, dt, ratio, integrator, limit: as in :class:`pinarm.simulation.loops.Plan`.
        record: each row's position in the recorded arrays, (B,) int, −1 for not recorded.
        n_record: how many rollouts are recorded.
        threads: the OpenMP threads of a parallel call (the pools' size).
    """

    models: tuple[pin.Model, ...]
    group: np.ndarray
    law: BatchLaw
    references: tuple[Callable[[float], RefSample], ...]
    ref_index: np.ndarray | None
    q0: np.ndarray
    v0: np.ndarray
    n_steps: int
    dt: float
    ratio: int
    integrator: str
    limit: np.ndarray | None
    record: np.ndarray
    n_record: int
    threads: int


@dataclass
class BatchOutput:
    """What a backend returns; rows as in the plan, recorded arrays (N, n_record, ·).

    ``q_ref``/``v_ref`` are (N, nv) when every rollout shares the reference. ``n_valid`` counts
    each row's valid samples; ``failures`` maps a failed row to where it stopped; ``final_q`` and
    ``final_v`` are each row's last valid state.
    """

    t: np.ndarray
    q: np.ndarray | None
    v: np.ndarray | None
    tau: np.ndarray | None
    q_ref: np.ndarray | None
    v_ref: np.ndarray | None
    s: np.ndarray | None
    n_valid: np.ndarray
    failures: dict[int, Failure]
    final_q: np.ndarray
    final_v: np.ndarray


ROWS_PER_THREAD = 16
"""A plant block of fewer rows than this per thread runs on fewer threads (an OpenMP team's
fork and join costs about as much as a few ABA calls)."""


class _Plant:
    """ABA for the active rows: one ``abaInParallel`` call per plant block of several rows,
    one ``pin.aba`` per single-row block (a Monte-Carlo whose plants all differ)."""

    def __init__(self, models: tuple[pin.Model, ...], group: np.ndarray, threads: int) -> None:
        self.models = models
        self.threads = threads
        self.datas = [m.createData() for m in models]
        self.pools: dict[int, pin.ModelPool] = {}
        self.set_rows(group)

    def set_rows(self, group: np.ndarray) -> None:
        """The active rows' plants (non-decreasing): blocks of rows sharing a plant."""
        ids = np.arange(len(self.models))
        starts = np.searchsorted(group, ids, "left")
        stops = np.searchsorted(group, ids, "right")
        self.blocks: list[tuple[int, int, pin.ModelPool, int]] = []
        self.singles: list[tuple[int, pin.Model, pin.Data]] = []
        for g, a, b in zip(ids.tolist(), starts.tolist(), stops.tolist(), strict=True):
            if b - a == 1:
                self.singles.append((a, self.models[g], self.datas[g]))
            elif b > a:
                if g not in self.pools:
                    self.pools[g] = pin.ModelPool(self.models[g], self.threads)
                nt = max(1, min(self.threads, (b - a) // ROWS_PER_THREAD))
                self.blocks.append((a, b, self.pools[g], nt))
        self.whole = len(self.blocks) == 1 and not self.singles

    def __call__(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        parallel = pin.abaInParallel
        if self.whole:
            _, _, pool, nt = self.blocks[0]
            return np.asarray(parallel(nt, pool, q.T, v.T, tau.T)).T
        out = np.empty(v.shape)
        for a, b, pool, nt in self.blocks:
            parallel(nt, pool, q[a:b].T, v[a:b].T, tau[a:b].T, out[a:b].T)
        aba = pin.aba
        for a, model, data in self.singles:
            out[a] = aba(model, data, q[a], v[a], tau[a], WORLD)
        return out


def run_numpy(p: BatchPlan) -> BatchOutput:
    """Step every rollout of ``p`` together (RK4 or semi-implicit Euler, zero-order hold)."""
    rows, nq = p.q0.shape
    nv = p.v0.shape[1]
    n, k = p.n_steps + 1, p.n_record
    plant = _Plant(p.models, p.group, p.threads)
    law, limit = p.law, p.limit
    low = None if limit is None else -limit
    shared_ref = p.ref_index is None
    rk4 = p.integrator == "rk4"
    dt, ratio = p.dt, p.ratio
    h = np.full(nv, dt)
    h2, h6 = h / 2.0, h / 6.0
    bound2 = VELOCITY_BOUND * VELOCITY_BOUND

    def buf(width: int, m: int = k) -> np.ndarray | None:
        return np.full((n, m, width), np.nan) if k else None

    t_ = np.multiply(np.arange(n), dt)
    q_, v_, tau_ = buf(nq), buf(nv), buf(nv)
    s_ = buf(nv) if law.has_s else None
    if shared_ref:
        qr_, vr_ = (np.empty((n, nv)), np.empty((n, nv))) if k else (None, None)
    else:
        qr_, vr_ = buf(nv), buf(nv)
    active = np.arange(rows)  # plan row of each current row
    ref_index = p.ref_index
    dest = p.record
    identity = k == rows and bool((dest == active).all())
    sel = dest >= 0
    n_valid = np.full(rows, n)
    final_q, final_v = np.empty((rows, nq)), np.empty((rows, nv))
    failures: dict[int, Failure] = {}
    q, v = p.q0.copy(), p.v0.copy()
    q_prev, v_prev = q, v
    tau = np.zeros((rows, nv))
    s_cur: np.ndarray | None = None
    for i in range(n):
        t = i * dt
        if shared_ref:
            qd, vd, ad = p.references[0](t)
            if qr_ is not None:
                qr_[i], vr_[i] = qd, vd  # type: ignore[index]
        else:
            samples = [r(t) for r in p.references]
            qd, vd, ad = (np.stack([x[j] for x in samples])[ref_index] for j in range(3))
        if i % ratio == 0:
            u = law.compute(t, q, v, qd, vd, ad)
            tau = u if low is None else np.minimum(np.maximum(u, low), limit)  # type: ignore[arg-type]
            s_cur = law.s
        if k:
            if identity:
                q_[i], v_[i], tau_[i] = q, v, tau  # type: ignore[index]
                if s_ is not None:
                    s_[i] = s_cur
                if not shared_ref:
                    qr_[i], vr_[i] = qd, vd  # type: ignore[index]
            else:
                d = dest[sel]
                q_[i, d], v_[i, d], tau_[i, d] = q[sel], v[sel], tau[sel]  # type: ignore[index]
                if s_ is not None:
                    s_[i, d] = s_cur[sel]  # type: ignore[index]
                if not shared_ref:
                    qr_[i, d], vr_[i, d] = qd[sel], vd[sel]  # type: ignore[index]
        k1 = plant(q, v, tau)
        if i == n - 1:
            break
        if rk4:
            q2 = q + h2 * v
            v2 = v + h2 * k1
            k2 = plant(q2, v2, tau)
            q3 = q + h2 * v2
            v3 = v + h2 * k2
            k3 = plant(q3, v3, tau)
            q4 = q + h * v3
            v4 = v + h * k3
            k4 = plant(q4, v4, tau)
            q_new = q + h6 * (v + 2.0 * (v2 + v3) + v4)
            v_new = v + h6 * (k1 + 2.0 * (k2 + k3) + k4)
        else:
            v_new = v + h * k1
            q_new = q + h * v_new
        ok = np.einsum("ij,ij->i", v_new, v_new) < bound2
        if not ok.all():
            for r in np.flatnonzero(~ok):
                row = int(active[r])
                tau_r = tau[r]
                last_ok = bool(np.isfinite(tau_r).all() and np.isfinite(k1[r]).all())
                n_valid[row] = i + 1 if last_ok else i
                src_q, src_v = (q, v) if last_ok else (q_prev, v_prev)
                final_q[row], final_v[row] = src_q[r], src_v[r]
                failures[row] = Failure((i + 1) * dt, v_new[r].copy(), tau_r.copy())
                if k and p.record[row] >= 0:
                    for arr in (q_, v_, tau_, s_, *(() if shared_ref else (qr_, vr_))):
                        if arr is not None:
                            arr[n_valid[row] :, p.record[row]] = np.nan
            active = active[ok]
            if not len(active):
                break
            q_new, v_new, q, v, tau = q_new[ok], v_new[ok], q[ok], v[ok], tau[ok]
            if s_cur is not None:
                s_cur = s_cur[ok]
            law.select(ok)
            if ref_index is not None:
                ref_index = ref_index[ok]
            plant.set_rows(p.group[active])
            dest = p.record[active]
            sel = dest >= 0
            identity = False
        q_prev, v_prev = q, v
        q, v = q_new, v_new
    if len(active):
        final_q[active], final_v[active] = q, v
    return BatchOutput(
        t=t_, q=q_, v=v_, tau=tau_, q_ref=qr_, v_ref=vr_, s=s_, n_valid=n_valid,
        failures=failures, final_q=final_q, final_v=final_v,
    )  # fmt: skip
