"""A finite Fourier series per joint (Swevers et al. 1997): the periodic excitation trajectory of
identification (:class:`pinarm.Excitation` optimises its coefficients)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm._validate import positive_time
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference, RefSample


class FourierSeries(Reference):
    """``q_i(t) = q0_i + Σ_l (a_il / (ω l)) sin(ω l t) − (b_il / (ω l)) cos(ω l t)``.

    .. math::

        q_i(t) = q_{0,i} + \\sum_{l=1}^{L} \\frac{a_{il}}{\\omega_f l} \\sin(\\omega_f l t)
                 - \\frac{b_{il}}{\\omega_f l} \\cos(\\omega_f l t), \\qquad
        \\omega_f = 2 \\pi / T

    with analytic velocity and acceleration; the trajectory repeats every period T.

    Args:
        q0: the offset per joint, shape (n,) [rad or m].
        a: the sine coefficients, shape (n, L) [rad/s or m/s].
        b: the cosine coefficients, shape (n, L) [rad/s or m/s].
        period: T [s], > 0.
    """

    def __init__(
        self, q0: npt.ArrayLike, a: npt.ArrayLike, b: npt.ArrayLike, period: float
    ) -> None:
        q0 = np.atleast_1d(np.asarray(q0, dtype=float))
        a, b = np.atleast_2d(np.asarray(a, dtype=float)), np.atleast_2d(np.asarray(b, dtype=float))
        if q0.ndim != 1 or a.shape[0] != q0.shape[0] or a.shape != b.shape:
            raise ShapeError("Fourier coefficients a and b", (q0.shape[0], a.shape[-1]), b.shape)
        if not (np.isfinite(q0).all() and np.isfinite(a).all() and np.isfinite(b).all()):
            raise ConfigurationError("FourierSeries: q0, a and b must be finite numbers")
        self.n = int(q0.shape[0])
        self.q0, self.a, self.b = q0, a, b
        self.period = positive_time(period, "period")
        self.omega = 2.0 * np.pi / self.period
        self._wl = self.omega * np.arange(1, a.shape[1] + 1)

    @property
    def harmonics(self) -> int:
        """L, the number of harmonics."""
        return int(self.a.shape[1])

    def sample(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q̇, q̈ at the times ``t`` (shape (N,)), each shape (N, n)."""
        arg = np.multiply.outer(np.asarray(t, dtype=float).ravel(), self._wl)  # (N, L)
        sin, cos = np.sin(arg), np.cos(arg)
        q = self.q0 + (sin @ (self.a / self._wl).T) - (cos @ (self.b / self._wl).T)
        v = cos @ self.a.T + sin @ self.b.T
        acc = -(sin @ (self.a * self._wl).T) + cos @ (self.b * self._wl).T
        return q, v, acc

    def __call__(self, t: float) -> RefSample:
        """``(q_d, qd_d, qdd_d)`` at time ``t`` [s]."""
        q, v, a = self.sample(np.array([t]))
        return RefSample(q[0], v[0], a[0])

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(n={self.n}, harmonics={self.harmonics}, period={self.period:g})"
        )
