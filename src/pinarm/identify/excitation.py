""":class:`Excitation`: a finite Fourier series optimised for identification (Swevers et al. 1997).

Each joint follows :class:`~pinarm.references.FourierSeries` with L harmonics of the base
frequency 1/T. The coefficients are constrained so that the trajectory starts (and, being
periodic, ends) at rest: q̇(0) = Σ_l a_l = 0 and q̈(0) = ω Σ_l l b_l = 0. For given
coefficients each joint's amplitude is scaled to the largest that keeps it inside its position
range (centred in it), under its velocity limit and under its acceleration limit (all three
scale linearly with the coefficients), so every candidate is feasible. The coefficients minimise
the condition number of the base regressor (:mod:`pinarm.identify.base`) stacked over the period:
random starts, then scipy's L-BFGS-B from the best.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from pinarm._validate import positive_time
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.identify._threads import one_blas_thread
from pinarm.identify.base import base_map
from pinarm.identify.regressor import Regressor, friction_terms
from pinarm.references.fourier import FourierSeries
from pinarm.simulation.columns import TIME, column

DEFAULT_VELOCITY = 1.0
"""The velocity limit [rad/s or m/s] of a joint whose URDF gives none (0 or infinite)."""

DEFAULT_ACCELERATION = 5.0
"""The acceleration limit [rad/s² or m/s²] by default (URDF has no acceleration limits)."""

SAMPLES_PER_PERIOD = 100
"""The states at which the regressor's condition number is evaluated, evenly over a period."""

DENSE_SAMPLES = 2000
"""The times at which the limits are checked over a period (a harmonic of L ≤ 20 has ≥ 100)."""


class Excitation(FourierSeries):
    """An optimised excitation trajectory for :func:`pinarm.identify`: a reference for
    :func:`pinarm.simulate` and a CSV to run on a real arm.

    Args:
        arm: the arm (its kinematics, limits and base parameters).
        period: T, the period of the series [s]; the trajectory repeats every T.
        harmonics: L, the number of harmonics (≥ 2; the highest frequency is L / T).
        friction: the friction terms of the model to excite (as :func:`pinarm.identify`).
        armature: excite the armature column too.
        speed: the fraction of each joint's URDF velocity limit to use, in (0, 1].
        acceleration: the acceleration limit, a number or one per joint [rad/s²], > 0.
        margin: the fraction of each joint's position range (``arm.tangent_limits()``, clipped
            to ±π) to use, in (0, 1].
        restarts: random starts before the local search.
        iterations: the local search's iterations.
        seed: the random starts' seed.

    Attributes:
        condition_number: the base regressor's condition number over one period at the
            optimum (columns as they are).
        velocity_limit, acceleration_limit: the limits used, shape (nv,).
        lower, upper: the position range used, shape (nv,).

    Examples:
        >>> import pinarm
        >>> arm = pinarm.load_arm()
        >>> ex = pinarm.Excitation(arm, period=5.0, harmonics=3, restarts=2, iterations=5)
        >>> ex(0.0).v.round(12).tolist()  # it starts at rest
        [0.0, 0.0]
    """

    def __init__(
        self,
        arm: Arm,
        *,
        period: float = 10.0,
        harmonics: int = 5,
        friction: str | None = "viscous+coulomb",
        armature: bool = False,
        speed: float = 0.5,
        acceleration: npt.ArrayLike = DEFAULT_ACCELERATION,
        margin: float = 0.8,
        restarts: int = 20,
        iterations: int = 60,
        seed: int = 0,
    ) -> None:
        if not isinstance(arm, Arm):
            raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
        period = positive_time(period, "period")
        if not isinstance(harmonics, int) or harmonics < 2:
            raise ConfigurationError(f"harmonics: expected a whole number >= 2, got {harmonics!r}")
        for name, value in (("speed", speed), ("margin", margin)):
            if not (isinstance(value, (int, float)) and 0 < value <= 1):
                raise ConfigurationError(f"{name}: expected a number in (0, 1], got {value!r}")
        nv = arm.nv
        acc = np.broadcast_to(np.asarray(acceleration, dtype=float), (nv,)).copy()
        if not (np.isfinite(acc).all() and (acc > 0).all()):
            raise ConfigurationError(f"acceleration: expected positive numbers, got {acc.tolist()}")
        vel = arm.velocity_limit
        vel = np.where(np.isfinite(vel) & (vel > 0), vel, DEFAULT_VELOCITY) * speed
        lo, hi = arm.tangent_limits()
        mid, half = 0.5 * (lo + hi), 0.5 * margin * (hi - lo)
        self.velocity_limit, self.acceleration_limit = vel, acc
        self.joint_names = arm.joint_names
        self._units = tuple(
            zip(arm.position_units, arm.velocity_units, arm.acceleration_units, strict=True)
        )
        self.lower, self.upper = mid - half, mid + half
        regressor = Regressor(arm, friction_terms(friction), armature)
        basis = base_map(regressor)
        t = np.arange(SAMPLES_PER_PERIOD) * period / SAMPLES_PER_PERIOD
        dense = np.arange(DENSE_SAMPLES) * period / DENSE_SAMPLES  # for the limits
        L = harmonics

        def series(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            a_rest, b_rest = x.reshape(2, nv, L - 1)
            ls = np.arange(2, L + 1)
            a = np.column_stack([-a_rest.sum(axis=1), a_rest])
            b = np.column_stack([-(b_rest * ls).sum(axis=1), b_rest])
            ref = FourierSeries(np.zeros(nv), a, b, period)
            q, v, acc_t = ref.sample(dense)
            span = 0.5 * (q.max(axis=0) - q.min(axis=0))
            centre = 0.5 * (q.max(axis=0) + q.min(axis=0))
            with np.errstate(divide="ignore", invalid="ignore"):
                s = np.nanmin(
                    np.vstack([half / span, vel / np.abs(v).max(axis=0),
                               acc / np.abs(acc_t).max(axis=0)]), axis=0)  # fmt: skip
            s = np.where(np.isfinite(s), s * (1.0 - 1e-3), 0.0)  # the grid may miss a peak
            return a * s[:, None], b * s[:, None], mid - s * centre

        def cost(x: np.ndarray) -> float:
            a, b, q0 = series(x)
            q, v, acc_t = FourierSeries(q0, a, b, period).sample(t)
            W = regressor.matrix(q, v, acc_t)[:, basis.independent]
            eig = np.linalg.eigvalsh(W.T @ W)  # cond(W)² = λmax / λmin of the Gram matrix
            return float(0.5 * np.log(eig[-1] / eig[0])) if eig[0] > 0 else 1e3

        rng = np.random.default_rng(seed)
        starts = [rng.normal(0.0, 1.0, 2 * nv * (L - 1)) for _ in range(max(1, int(restarts)))]
        with one_blas_thread():
            costs = [cost(x) for x in starts]
            best = starts[int(np.argmin(costs))]
            if iterations > 0:
                fit = minimize(cost, best, method="L-BFGS-B", options={"maxiter": int(iterations)})
                if fit.fun <= min(costs):
                    best = fit.x
            a, b, q0 = series(best)
            self.condition_number = float(np.exp(cost(best)))
        super().__init__(q0, a, b, period)

    def to_csv(self, path: str | Path, duration: float | None = None, dt: float = 1e-3) -> Path:
        """Write the trajectory sampled every ``dt`` [s] for ``duration`` [s] (default one
        period) as CSV: ``t [s]``, then per joint ``q_ref_JOINT``, ``v_ref_JOINT``,
        ``a_ref_JOINT`` with units (the column names of ``pinarm simulate --csv``).

        Args:
            path: the file to write.
            duration: how long [s]; default one period.
            dt: the sample period [s].
        """
        duration = self.period if duration is None else positive_time(duration, "duration")
        dt = positive_time(dt, "dt")
        n = int(np.floor(duration / dt + 1e-9)) + 1
        t = np.arange(n) * dt
        q, v, a = self.sample(t)
        names, unit = self.joint_names, self._units
        header = [TIME]
        cols = [t]
        for k, (signal, x) in enumerate((("q_ref", q), ("v_ref", v), ("a_ref", a))):
            for i, name in enumerate(names):
                header.append(column(signal, name, unit[i][k]))
                cols.append(x[:, i])
        out = Path(path)
        if out.is_dir():
            raise ConfigurationError(f"--out: {out} is a folder; give a file name (traj.csv)")
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_name(f".{out.name}.part")
        np.savetxt(tmp, np.column_stack(cols), fmt="%.10g", delimiter=",",
                   header=",".join(header), comments="", encoding="utf-8")  # fmt: skip
        tmp.replace(out)
        return out
