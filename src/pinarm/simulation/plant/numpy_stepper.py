""":class:`NumpyStepper`: the reference plant stepper (numpy and Pinocchio's Python bindings).

Rows that share a plant model without mimic joints are stepped together, their ABA in one
``pinocchio.abaInParallel`` call per stage; a single row, and every row of a model with mimic
joints (Pinocchio 4.1's ``*InParallel`` crash on them), runs the one-row kernel
:meth:`NumpyStepper._row`, whose arithmetic the vectorised path repeats element for element, so
a row's numbers do not depend on the batch it is in.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from pinarm.arm.mimic import forward_dynamics, has_mimic
from pinarm.simulation.plant.seam import VELOCITY_BOUND, Interval, PlantRows
from pinarm.simulation.plant.stops import (
    NO_HIT_V,
    NO_HITS,
    clamp_row,
    clamp_rows,
    hit_arrays,
    merge,
    stack_hits,
)

WORLD = pin.Convention.WORLD
"""The convention of ``abaInParallel``; the one-row kernel calls ``pin.aba`` with it too."""

ROWS_PER_THREAD = 16
"""A block of fewer rows than this per thread runs on fewer threads (an OpenMP team's fork and
join costs about as much as a few ABA calls)."""

_BOUND2 = VELOCITY_BOUND * VELOCITY_BOUND
_new = tuple.__new__


def _aba(model: pin.Model) -> Any:
    """``aba(model, data, q, v, tau, convention)``: Pinocchio's ABA, or for a model with mimic
    joints M(q)⁻¹ (τ − h(q, v)) (:func:`pinarm.arm.mimic.forward_dynamics`)."""
    if not has_mimic(model):
        return pin.aba  # the convention passed by position: the cheapest call
    mimic = forward_dynamics(model)
    return lambda m, d, q, v, tau, _convention: mimic(m, d, q, v, tau)


class NumpyStepper:
    """The reference :class:`~pinarm.simulation.plant.seam.Stepper`."""

    def __init__(self, plant: PlantRows) -> None:
        self.plant = plant
        models = plant.models
        self.datas = [m.createData() for m in models]
        self.abas = [_aba(m) for m in models]
        self.mimic = [has_mimic(m) for m in models]
        self.pools: dict[int, pin.ModelPool] = {}
        first = models[0]
        self.nq, self.nv = int(first.nq), int(first.nv)
        self.euclid = self.nq == self.nv
        self.rk4 = plant.integrator == "rk4"
        h = np.full(self.nv, plant.dt)
        self.h, self.h2, self.h6 = h, h / 2.0, h / 6.0
        self.two = np.full(self.nv, 2.0)
        nq, nv = self.nq, self.nv
        self.scratch = tuple(np.empty(w) for w in (nv, nv, nq, nq, nq, nv, nv, nv))
        fr = plant.friction
        self._fr_all = None if fr is None else (-fr.viscous, -fr.coulomb, 1.0 / fr.v_s)
        st = plant.stops
        self.lo = None if st is None else st.lower
        self.hi = None if st is None else st.upper
        self.v_index = None if st is None else st.v_index
        self.set_rows(np.arange(len(plant.group), dtype=np.intp))

    # -- rows -------------------------------------------------------------------------------------

    def set_rows(self, rows: np.ndarray) -> None:
        """The active rows: friction rows taken, rows split into vector blocks and single rows."""
        self.rows = rows
        group = self.plant.group[rows]
        all_fr = self._fr_all
        self.fr = None if all_fr is None else tuple(x[rows] for x in all_fr)
        # blocks: (positions in the active rows, or None for all; model index)
        self.blocks: list[tuple[np.ndarray | None, pin.ModelPool, int]] = []
        self.singles: list[int] = []  # positions run by the one-row kernel
        ids = np.unique(group)
        for g in ids.tolist():
            where = np.flatnonzero(group == g)
            if self.mimic[g] or len(where) == 1:
                self.singles.extend(where.tolist())
                continue
            if g not in self.pools:
                self.pools[g] = pin.ModelPool(self.plant.models[g], max(1, self.plant.threads))
            nt = max(1, min(self.plant.threads, len(where) // ROWS_PER_THREAD))
            self.blocks.append((None if len(ids) == 1 else where, self.pools[g], nt))
        self.singles.sort()
        self.contexts = {r: self._context(r) for r in self.singles}
        self.one = len(rows) == 1 and not self.blocks
        # one row: the loop's calls go straight to the kernel (the same arguments)
        self.__dict__.pop("step_interval", None)
        if self.one:
            self.__dict__["step_interval"] = self._row

    # -- the interval -----------------------------------------------------------------------------

    def step_interval(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, ext: np.ndarray | None, n: int,
        advance: bool, Q: np.ndarray, V: np.ndarray, A: np.ndarray, F: np.ndarray | None,
        at: int = 0,
    ) -> Interval:  # fmt: skip
        """See :meth:`pinarm.simulation.plant.seam.Stepper.step_interval`."""
        if self.one:  # a single row: the one-row kernel (set_rows binds it directly)
            return self._row(q, v, tau, ext, n, advance, Q, V, A, F, at)
        if not self.blocks:  # every row by the one-row kernel
            parts = [
                self._row(q, v, tau, ext, n, advance, Q, V, A, F, at, r) for r in range(len(q))
            ]
            return merge(parts, q, v)
        if at:
            Q, V, A = Q[at : at + n], V[at : at + n], A[at : at + n]
            F = None if F is None else F[at : at + n]
        if self.singles:
            return self._mixed(q, v, tau, ext, n, advance, Q, V, A, F)
        return self._vector(q, v, tau, ext, n, advance, Q, V, A, F)

    def _context(self, r: int) -> tuple[Any, ...]:
        """What the one-row kernel needs of row r (at its position among the active rows)."""
        g = int(self.plant.group[self.rows[r]])
        fr = self.fr
        fric = None
        if fr is not None:
            nb, nfc, inv = fr[0][r], fr[1][r], fr[2][r]

            def fric(x: np.ndarray) -> np.ndarray:
                return nb * x + nfc * np.tanh(x * inv)

        return self.plant.models[g], self.datas[g], self.abas[g], fric

    def _row(
        self, q_in: np.ndarray, v_in: np.ndarray, tau_in: np.ndarray, ext: np.ndarray | None,
        n: int, advance: bool, Q: np.ndarray, V: np.ndarray, A: np.ndarray,
        F: np.ndarray | None, at: int = 0, r: int = 0,
    ) -> Interval:  # fmt: skip
        """One row through the interval: ``pinarm.simulate``'s arithmetic, 1-D arrays."""
        model, data, aba, fric = self.contexts[r]
        integrate, euclid, rk4, W = pin.integrate, self.euclid, self.rk4, WORLD
        h, h2, h6 = self.h, self.h2, self.h6
        lo, hi = self.lo, self.hi
        q, v, tau = q_in[r], v_in[r], tau_in[r]
        mul, add, two = np.multiply, np.add, self.two
        x, y, b_q2, b_q3, b_q4, b_v2, b_v3, b_v4 = self.scratch
        steps = n if advance else n - 1
        hits: list[tuple[int, int, int]] | None = None
        hit_v: list[float] = []
        for j in range(n):
            tau_p = tau if ext is None else tau + ext[j, r]
            k = at + j
            Q[k, r] = q
            V[k, r] = v
            if fric is None:
                k1 = aba(model, data, q, v, tau_p, W)
            else:
                F[k, r] = tf = fric(v)  # type: ignore[index]
                k1 = aba(model, data, q, v, tau_p + tf, W)
            A[k, r] = k1
            if j == steps:
                break
            if rk4:  # the scratch buffers take every intermediate; q and v are new arrays
                mul(h2, v, x)
                q2 = add(q, x, b_q2) if euclid else integrate(model, q, x)
                v2 = add(v, mul(h2, k1, b_v2), b_v2)
                k2 = aba(model, data, q2, v2, tau_p if fric is None else tau_p + fric(v2), W)
                mul(h2, v2, x)
                q3 = add(q, x, b_q3) if euclid else integrate(model, q, x)
                v3 = add(v, mul(h2, k2, b_v3), b_v3)
                k3 = aba(model, data, q3, v3, tau_p if fric is None else tau_p + fric(v3), W)
                mul(h, v3, x)
                q4 = add(q, x, b_q4) if euclid else integrate(model, q, x)
                v4 = add(v, mul(h, k3, b_v4), b_v4)
                k4 = aba(model, data, q4, v4, tau_p if fric is None else tau_p + fric(v4), W)
                mul(h6, add(add(v, mul(two, add(v2, v3, y), y), y), v4, y), x)
                q = q + x if euclid else integrate(model, q, x)
                v = v + mul(h6, add(add(k1, mul(two, add(k2, k3, y), y), y), k4, y), y)
            else:
                v = v + h * k1
                q = q + h * v if euclid else integrate(model, q, h * v)
            if lo is not None and ((q > hi).any() or (q < lo).any()):
                if hits is None:
                    hits = []
                q, v = clamp_row(q, v, lo, hi, self.v_index, j + 1, r, hits, hit_v)  # type: ignore[arg-type]
            if not v.dot(v) < _BOUND2:
                if j + 1 < n:
                    Q[at + j + 1, r], V[at + j + 1, r] = q, v
                failed = np.zeros(len(q_in), dtype=np.intp)
                failed[r] = j + 1
                return Interval(q[None], v[None], failed, *hit_arrays(hits, hit_v))
        if hits is None:
            return _new(Interval, (q[None], v[None], None, NO_HITS, NO_HIT_V))
        return Interval(q[None], v[None], None, *hit_arrays(hits, hit_v))

    def _aba(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """ABA of every active row (vector blocks only), (b, nv)."""
        parallel = pin.abaInParallel
        blocks = self.blocks
        if len(blocks) == 1 and blocks[0][0] is None:
            _, pool, nt = blocks[0]
            return np.asarray(parallel(nt, pool, q.T, v.T, tau.T)).T
        out = np.empty(v.shape)
        for where, pool, nt in blocks:
            w = where if where is not None else slice(None)
            out[w] = np.asarray(parallel(nt, pool, q[w].T, v[w].T, tau[w].T)).T
        return out

    def _integrate(self, q: np.ndarray, x: np.ndarray) -> np.ndarray:
        if self.euclid:
            return q + x
        model = self.plant.models[0]
        integrate = pin.integrate
        return np.array([integrate(model, q[r], x[r]) for r in range(len(q))])

    def _vector(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, ext: np.ndarray | None, n: int,
        advance: bool, Q: np.ndarray, V: np.ndarray, A: np.ndarray, F: np.ndarray | None,
    ) -> Interval:  # fmt: skip
        """Every active row in vector blocks: the one-row kernel's arithmetic on (b, ·) arrays."""
        aba, integrate, rk4 = self._aba, self._integrate, self.rk4
        h, h2, h6 = self.h, self.h2, self.h6
        fr = self.fr
        if fr is None:
            fric = None
        else:
            nb, nfc, inv = fr

            def fric(x: np.ndarray) -> np.ndarray:
                return nb * x + nfc * np.tanh(x * inv)

        lo, hi = self.lo, self.hi
        steps = n if advance else n - 1
        hits: list[np.ndarray] = []
        hit_v: list[np.ndarray] = []
        failed: np.ndarray | None = None
        alive: np.ndarray | None = None
        lost: list[tuple[int, np.ndarray, np.ndarray, np.ndarray]] = []
        for j in range(n):
            tau_p = tau if ext is None else tau + ext[j]
            Q[j] = q
            V[j] = v
            if fric is None:
                k1 = aba(q, v, tau_p)
            else:
                F[j] = tf = fric(v)  # type: ignore[index]
                k1 = aba(q, v, tau_p + tf)
            A[j] = k1
            if j == steps:
                break
            if rk4:
                q2 = integrate(q, h2 * v)
                v2 = v + h2 * k1
                k2 = aba(q2, v2, tau_p if fric is None else tau_p + fric(v2))
                q3 = integrate(q, h2 * v2)
                v3 = v + h2 * k2
                k3 = aba(q3, v3, tau_p if fric is None else tau_p + fric(v3))
                q4 = integrate(q, h * v3)
                v4 = v + h * k3
                k4 = aba(q4, v4, tau_p if fric is None else tau_p + fric(v4))
                q_new = integrate(q, h6 * (v + 2.0 * (v2 + v3) + v4))
                v_new = v + h6 * (k1 + 2.0 * (k2 + k3) + k4)
            else:
                v_new = v + h * k1
                q_new = integrate(q, h * v_new)
            if lo is not None:
                up, down = q_new > hi, q_new < lo
                hit = up | down
                if hit.any():
                    vi = self.v_index
                    assert hi is not None and vi is not None
                    q_new, v_new = clamp_rows(q_new, v_new, up, hit, lo, hi, vi, j + 1, hits, hit_v)
            bad = ~(np.einsum("ij,ij->i", v_new, v_new) < _BOUND2)
            if alive is not None:
                bad &= alive
            if bad.any():
                if failed is None:
                    failed = np.zeros(len(q), dtype=np.intp)
                    alive = np.ones(len(q), dtype=bool)
                failed[bad] = j + 1
                alive[bad] = False  # type: ignore[index]
                if j + 1 < n:
                    lost.append((j + 1, bad, q_new[bad], v_new[bad]))
                if not alive.any() or j + 1 == n:  # type: ignore[union-attr]
                    q, v = q_new, v_new
                    break
                # a failed row steps on from its last good state at rest until the loop drops
                # it, so that no NaN reaches Pinocchio; its later samples are unspecified
                q_new = np.where(bad[:, None], q, q_new)
                v_new = np.where(bad[:, None], 0.0, v_new)
            q, v = q_new, v_new
        for j, bad, q_bad, v_bad in lost:  # the failing states, where the seam says they are
            Q[j, bad], V[j, bad] = q_bad, v_bad
        return Interval(q, v, failed, *stack_hits(hits, hit_v))

    def _mixed(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, ext: np.ndarray | None, n: int,
        advance: bool, Q: np.ndarray, V: np.ndarray, A: np.ndarray, F: np.ndarray | None,
    ) -> Interval:  # fmt: skip
        """Vector blocks and single rows: the single rows by the one-row kernel, the rest by
        a stepper restricted to them."""
        singles = np.array(self.singles, dtype=np.intp)
        rest = np.setdiff1d(np.arange(len(q)), singles)
        parts = [self._row(q, v, tau, ext, n, advance, Q, V, A, F, 0, int(r)) for r in singles]
        sub = _Restricted(self, rest)
        Qr, Vr, Ar = Q[:, rest], V[:, rest], A[:, rest]
        Fr = None if F is None else F[:, rest]
        out = sub.step(q[rest], v[rest], tau[rest], None if ext is None else ext[:, rest], n,
                       advance, Qr, Vr, Ar, Fr)  # fmt: skip
        Q[:, rest], V[:, rest], A[:, rest] = Qr, Vr, Ar
        if F is not None:
            F[:, rest] = Fr
        q_end, v_end = np.empty_like(q), np.empty_like(v)
        q_end[rest], v_end[rest] = out.q, out.v
        failed = np.zeros(len(q), dtype=np.intp)
        if out.failed is not None:
            failed[rest] = out.failed
        hits = [out.hits.copy()]
        hits[0][:, 1] = rest[hits[0][:, 1]]
        hit_v = [out.hit_v]
        for r, part in zip(singles.tolist(), parts, strict=True):
            q_end[r], v_end[r] = part.q[0], part.v[0]
            if part.failed is not None:
                failed[r] = part.failed[r]
            hits.append(part.hits)
            hit_v.append(part.hit_v)
        return Interval(
            q_end, v_end, failed if failed.any() else None, *stack_hits(hits, hit_v, sort=True)
        )


class _Restricted:
    """A view of a :class:`NumpyStepper` on some of its active rows (the vector blocks)."""

    def __init__(self, parent: NumpyStepper, positions: np.ndarray) -> None:
        self.parent = parent
        self.positions = positions

    def step(self, *args: object) -> Interval:
        p = self.parent
        saved = (p.rows, p.fr, p.blocks, p.singles, p.contexts, p.one)
        try:
            p.set_rows(p.rows[self.positions])
            return p._vector(*args)  # type: ignore[arg-type]
        finally:
            p.rows, p.fr, p.blocks, p.singles, p.contexts, p.one = saved
