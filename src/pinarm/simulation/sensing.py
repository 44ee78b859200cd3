"""What the controller measures: encoder noise and quantisation, a pure delay, and velocity.

At every control update k (period T = ``control_dt``) the sensor reads the true state and the
controller gets

.. math::

    q_m[k] = \\Delta \\,\\mathrm{round}\\big((q[k] + n[k]) / \\Delta\\big), \\quad
    n[k] \\sim \\mathcal N(0, \\sigma^2)

delayed by d updates: the controller at update k sees the measurement of update k − d (the first
measurement for k < d). The velocity is the true q̇ (``velocity="true"``, not noisy), or the
finite difference of q_m through a first-order low-pass (``velocity="filtered"``):

.. math::

    v_m[k] = v_m[k-1] + \\alpha\\,\\big((q_m[k] - q_m[k-1]) / T - v_m[k-1]\\big), \\quad
    \\alpha = \\frac{T}{T + 1 / (2\\pi f_c)}

starting from the true start velocity. Angles of continuous joints are handled in the tangent
space (noise added by ``pin.integrate``, differences by ``pin.difference``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import broadcast, gain
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError

VELOCITIES = ("true", "filtered")


@dataclass(frozen=True)
class Sensor:
    """The measurement the controller gets, for :func:`pinarm.simulate`'s ``sensor``.

    Every effect is off by default (see :mod:`pinarm.simulation.sensing` for the model).

    Args:
        noise: σ of the Gaussian position noise, a number or one per joint [rad], ≥ 0.
        quantization: the encoder's resolution Δ, a number or one per joint [rad], ≥ 0
            (0: none).
        delay: d, a pure delay of whole control periods, ≥ 0.
        velocity: ``"true"`` (the exact q̇) or ``"filtered"`` (a low-passed finite difference of
            the measured positions).
        cutoff: the low-pass cutoff f_c of ``"filtered"`` [Hz], > 0.
        seed: the noise generator's seed; ``None`` draws fresh entropy (a run that cannot be
            repeated: :meth:`require_seed` refuses it where reproducibility is asked).

    Examples:
        >>> import pinarm
        >>> pinarm.Sensor(noise=1e-4, delay=1, seed=0).delay
        1
    """

    noise: npt.ArrayLike = 0.0
    quantization: npt.ArrayLike = 0.0
    delay: int = 0
    velocity: str = "true"
    cutoff: float = 100.0
    seed: int | None = None

    def __post_init__(self) -> None:
        gain(self.noise, "Sensor noise")
        gain(self.quantization, "Sensor quantization")
        gain(self.cutoff, "Sensor cutoff", positive=True)
        d = self.delay
        whole = isinstance(d, (int, np.integer)) or (isinstance(d, float) and d.is_integer())
        if isinstance(d, bool) or not whole or d < 0:
            raise ConfigurationError(
                f"Sensor delay: must be a whole number of control periods >= 0, got {d!r}; "
                "to delay by a time, choose control_dt so that it is a multiple of it"
            )
        object.__setattr__(self, "delay", int(d))
        if self.velocity not in VELOCITIES:
            raise ConfigurationError(
                f"Sensor velocity: expected one of {', '.join(map(repr, VELOCITIES))}, "
                f"got {self.velocity!r}"
            )
        if self.seed is not None and not isinstance(self.seed, (int, np.integer)):
            raise ConfigurationError(f"Sensor seed: expected an int or None, got {self.seed!r}")

    @property
    def noisy(self) -> bool:
        """Whether the measurement has random noise."""
        return bool(np.any(np.asarray(self.noise) > 0))

    def require_seed(self, where: str = "sensor") -> None:
        """Refuse a noisy sensor without a seed, where a run must be reproducible.

        Raises:
            ConfigurationError: ``noise`` > 0 and ``seed`` is ``None``.
        """
        if self.noisy and self.seed is None:
            raise ConfigurationError(
                f"{where}: noise without a seed cannot be reproduced; give a seed "
                "(pinarm.Sensor(..., seed=0))"
            )


NOISE_CHUNK = 256
"""Control updates of noise drawn at once per row (the same stream as one draw per update)."""


class Measurement:
    """:class:`Sensor` s running on B rows of one arm with control period ``period`` [s]: call
    it with the true (q, v), (b, nq) and (b, nv), at every control update to get what the
    controllers see. Row b is what one sensor ``sensors[b]`` gives alone: each row has its own
    generator, seeded with ``seeds[b]`` (default: the sensor's seed), drawn ``updates`` control
    updates at a time (at most :data:`NOISE_CHUNK`)."""

    def __init__(
        self, sensors: Sequence[Sensor], arm: Arm, period: float,
        seeds: Sequence[int | None] | None = None, updates: int = NOISE_CHUNK,
    ) -> None:  # fmt: skip
        nv = arm.nv
        first = sensors[0]
        for b, other in enumerate(sensors):
            for name in ("delay", "velocity", "cutoff"):
                if getattr(other, name) != getattr(first, name):
                    raise ConfigurationError(
                        f"sensor: rollout {b} has {name} = {getattr(other, name)!r}, rollout 0 "
                        f"{getattr(first, name)!r}; the sensors of a batch may differ only in "
                        "noise, quantization and seed"
                    )
        self.model = arm.model
        self.euclid = arm.nq == arm.nv
        self.sigma = np.array([broadcast(gain(x.noise, "Sensor noise"), nv, "Sensor noise")
                               for x in sensors])  # fmt: skip
        step = np.array([broadcast(gain(x.quantization, "Sensor quantization"), nv,
                                   "quantization") for x in sensors])  # fmt: skip
        if step.any() and not self.euclid:
            raise ConfigurationError(
                "Sensor quantization: not supported on an arm with continuous joints (nq != nv); "
                "leave quantization=0"
            )
        self.step = np.where(step > 0, step, 1.0)
        self.quantize = bool(step.any())
        self.noisy_rows = np.flatnonzero(self.sigma.any(axis=1))
        self.noisy = bool(self.noisy_rows.size)
        seeds = [x.seed for x in sensors] if seeds is None else list(seeds)
        self.rngs = [np.random.default_rng(seed) for seed in seeds]
        self.chunk = max(1, min(NOISE_CHUNK, updates))
        self.draws = np.zeros((len(sensors), self.chunk, nv))
        self.k = self.chunk
        self.filtered = first.velocity == "filtered"
        self.period = period
        self.alpha = period / (period + 1.0 / (2.0 * math.pi * first.cutoff))
        self.delay = first.delay
        self.buffer: deque[tuple[np.ndarray, np.ndarray]] = deque(maxlen=first.delay + 1)
        self.last: np.ndarray | None = None
        self.v_f = np.zeros((len(sensors), nv))
        self.rows = np.arange(len(sensors))

    def _noise(self) -> np.ndarray:
        """This update's standard normal draws, (b, nv) (zero on rows without noise)."""
        if self.k == self.chunk:
            alive = set(self.rows.tolist())
            for b in self.noisy_rows.tolist():
                if b in alive:
                    self.draws[b] = self.rngs[b].standard_normal(self.draws.shape[1:])
            self.k = 0
        out = self.draws[self.rows, self.k]
        self.k += 1
        return out

    def select(self, keep: np.ndarray) -> None:
        """Keep only the rows ``keep`` (a boolean mask over the current rows)."""
        self.rows = self.rows[keep]
        self.v_f = self.v_f[keep]
        if self.last is not None:
            self.last = self.last[keep]
        self.buffer = deque(((q[keep], v[keep]) for q, v in self.buffer), self.buffer.maxlen)

    def __call__(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The (q_m, v_m) the controllers see at this update, (b, nq) and (b, nv) (copies)."""
        qm = q
        if self.noisy:
            n = self.sigma[self.rows] * self._noise()
            if self.euclid:
                qm = q + n
            else:
                qm = np.array([pin.integrate(self.model, q[r], n[r]) for r in range(len(q))])
        if self.quantize:
            step = self.step[self.rows]
            qm = step * np.round(qm / step)
        qm = np.array(qm, dtype=float)
        if self.filtered:
            if self.last is None:
                self.v_f = np.array(v, dtype=float)
            else:
                if self.euclid:
                    dq = qm - self.last
                else:
                    dq = np.array([pin.difference(self.model, self.last[r], qm[r])
                                   for r in range(len(qm))])  # fmt: skip
                self.v_f = self.v_f + self.alpha * (dq / self.period - self.v_f)
            self.last = qm
            vm = self.v_f.copy()
        else:
            vm = np.array(v, dtype=float)
        if not self.buffer:
            self.buffer.extend([(qm, vm)] * self.delay)
        self.buffer.append((qm, vm))
        return self.buffer[0]
