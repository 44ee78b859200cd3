"""The control laws of :func:`~pinarm.simulation.batch.simulate_batch`, vectorised over rollouts.

Each law repeats, row by row, the arithmetic of its controller's ``compute`` (same operations in
the same order, so each rollout gets the numbers :func:`pinarm.simulate` gets). Gains are arrays
of shape (B, nv), one row per rollout; the model-based laws evaluate M̂ q̈_cmd + ĥ for the whole
batch in one ``pinocchio.rneaInParallel`` call.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MethodType

import numpy as np
import pinocchio as pin

from pinarm.controllers.base import Controller
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.pid import PID
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.controllers.spec import row_gains
from pinarm.controllers.zero import ZeroTorque

GAIN_NAMES: dict[type[Controller], tuple[str, ...]] = {
    cls: tuple(spec.name for spec in cls.GAINS)
    for cls in (PID, SlidingMode, ComputedTorquePD, ZeroTorque)
}
"""The controllers this module vectorises (their gains are their ``GAINS``)."""


class BatchLaw:
    """A control law for B rollouts: ``compute(t, q, v, qd, vd, ad) -> tau`` of shape (B, nv).

    The reference arrays are (nv,) when every rollout shares the reference, else (B, nv).
    Attributes ``s`` (the sliding variable, (B, nv), or ``None``) and ``has_s`` follow
    :attr:`pinarm.Controller.s`. :meth:`select` keeps the rows of the rollouts still running.
    """

    has_s = False

    def __init__(self, gains: dict[str, np.ndarray]) -> None:
        self.gains = gains
        self.s: np.ndarray | None = None

    def compute(
        self, t: float, q: np.ndarray, v: np.ndarray, qd: np.ndarray, vd: np.ndarray,
        ad: np.ndarray,
    ) -> np.ndarray:  # fmt: skip
        raise NotImplementedError

    def select(self, keep: np.ndarray) -> None:
        """Keep only the rows ``keep`` (a boolean mask over the current rows)."""
        self.gains = {name: g[keep] for name, g in self.gains.items()}


class ZeroLaw(BatchLaw):
    """τ = 0."""

    def compute(self, t, q, v, qd, vd, ad):  # type: ignore[no-untyped-def]
        return np.zeros(v.shape)


class PIDLaw(BatchLaw):
    """:class:`~pinarm.PID` with anti-windup, one integral per rollout."""

    def __init__(
        self, gains: dict[str, np.ndarray], *, on_error: bool, limit: np.ndarray | None,
        anti_windup: bool, rows: int,
    ) -> None:  # fmt: skip
        super().__init__(gains)
        self.on_error = on_error
        self.limit = limit if anti_windup else None
        self.integral = np.zeros((rows, gains["kp"].shape[1]))
        self.t_last: float | None = None

    def compute(self, t, q, v, qd, vd, ad):  # type: ignore[no-untyped-def]
        g = self.gains
        e = qd - q
        dt = 0.0 if self.t_last is None else t - self.t_last
        self.t_last = t
        integral = self.integral
        new = integral + e * dt
        rate = vd - v if self.on_error else -v
        tau_pd = g["kp"] * e + g["kd"] * rate
        tau = tau_pd + g["ki"] * new
        limit = self.limit
        if limit is not None:
            wind = (np.abs(tau) > limit) & (e * tau > 0.0)
            if wind.any():
                new = np.where(wind, integral, new)
                tau = tau_pd + g["ki"] * new
        self.integral = new
        return tau

    def select(self, keep: np.ndarray) -> None:
        super().select(keep)
        self.integral = self.integral[keep]


class ModelLaw(BatchLaw):
    """A law that ends in τ = RNEA(q, v, a) on the controller's model arm."""

    def __init__(self, gains: dict[str, np.ndarray], model: pin.Model, threads: int) -> None:
        super().__init__(gains)
        self.model = model
        self.data = model.createData()
        self.threads = threads
        self.pool = pin.ModelPool(model, threads)

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        n = q.shape[0]
        if n == 1:
            return np.asarray(pin.rnea(self.model, self.data, q[0], v[0], a[0]))[None, :]
        out = pin.rneaInParallel(min(self.threads, n), self.pool, q.T, v.T, a.T)
        return np.asarray(out).T


class SlidingModeLaw(ModelLaw):
    """:class:`~pinarm.SlidingMode`: τ = M̂ (q̈_d − Λ ė − K φ(s)) + ĥ."""

    has_s = True

    def __init__(
        self, gains: dict[str, np.ndarray], model: pin.Model, threads: int, switching: str
    ) -> None:
        super().__init__(gains, model, threads)
        self._inv_phi = 1.0 / gains["phi"]
        # SlidingMode's own switching functions, reading this law's (B, nv) 1/Φ
        self.phi_fn: Callable[[np.ndarray], np.ndarray] = MethodType(
            getattr(SlidingMode, f"_{switching}"), self
        )

    def compute(self, t, q, v, qd, vd, ad):  # type: ignore[no-untyped-def]
        g = self.gains
        e = q - qd
        ed = v - vd
        lam = g["lam"]
        s = ed + lam * e
        self.s = s
        a = ad - lam * ed - g["k"] * self.phi_fn(s)
        return self.rnea(q, v, a)

    def select(self, keep: np.ndarray) -> None:
        super().select(keep)
        self._inv_phi = self._inv_phi[keep]


class ComputedTorqueLaw(ModelLaw):
    """:class:`~pinarm.ComputedTorquePD`: τ = M̂ (q̈_d − K_d ė − K_p e) + ĥ."""

    def compute(self, t, q, v, qd, vd, ad):  # type: ignore[no-untyped-def]
        g = self.gains
        a = ad - g["kd"] * (v - vd) - g["kp"] * (q - qd)
        return self.rnea(q, v, a)


def batch_gains(
    controller: Controller, gains: Mapping[str, object] | None, rows: int
) -> dict[str, np.ndarray]:
    """The template's gains as (B, nv) arrays, with ``gains`` overriding them per rollout (the
    controller's ``GAINS`` and :func:`pinarm.controllers.spec.row_gains`)."""
    nv = int(controller.nv)  # type: ignore[arg-type]
    specs = type(controller).GAINS
    nominal = {s.name: np.broadcast_to(getattr(controller, s.name), (s.size(nv),)) for s in specs}
    return row_gains(type(controller).__name__, specs, nominal, gains, rows, nv)  # type: ignore[arg-type]


def make_law(
    controller: Controller, gains: dict[str, np.ndarray], limit: np.ndarray | None, threads: int
) -> BatchLaw:
    """The vectorised law of a bound controller of one of the kinds in :data:`GAIN_NAMES`."""
    rows = next(iter(gains.values())).shape[0] if gains else 0
    if isinstance(controller, PID):
        return PIDLaw(
            gains, on_error=controller.derivative == "error", limit=limit,
            anti_windup=controller.anti_windup, rows=rows,
        )  # fmt: skip
    if isinstance(controller, SlidingMode):
        return SlidingModeLaw(gains, controller.model, threads, controller.switching)
    if isinstance(controller, ComputedTorquePD):
        return ComputedTorqueLaw(gains, controller.model, threads)
    return ZeroLaw(gains)


def with_gains(controller: Controller, row: Mapping[str, np.ndarray]) -> Controller:
    """A new controller like ``controller`` with the gains ``row`` (each of shape (nv,))."""
    return controller.with_gains(row) if row else controller
