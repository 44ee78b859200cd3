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
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import broadcast, gain
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError

VELOCITIES = ("true", "filtered")

MAX_DELAY = 100_000
"""The longest delay [control periods]: the sensor holds that many measurements per rollout."""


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
        if d > MAX_DELAY:
            raise ConfigurationError(
                f"Sensor delay: {int(d)} control periods is more than {MAX_DELAY} "
                "(pinarm.simulation.sensing.MAX_DELAY); the sensor would hold that many "
                "measurements"
            )
        object.__setattr__(self, "delay", int(d))
        if not isinstance(self.velocity, str) or self.velocity not in VELOCITIES:
            raise ConfigurationError(
                f"Sensor velocity: expected one of {', '.join(map(repr, VELOCITIES))}, "
                f"got {self.velocity!r}"
            )
        seed = self.seed
        if seed is not None and (
            isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0
        ):
            raise ConfigurationError(
                f"Sensor seed: expected a whole number >= 0 or None, got {seed!r}"
            )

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


class Measurement:
    """A :class:`Sensor` running on one arm with control period ``period`` [s]: call it with the
    true (q, v) at every control update to get what the controller sees."""

    def __init__(self, sensor: Sensor, arm: Arm, period: float) -> None:
        nv = arm.nv
        self.model = arm.model
        self.euclid = arm.nq == arm.nv
        self.sigma = broadcast(gain(sensor.noise, "Sensor noise"), nv, "Sensor noise")
        step = broadcast(gain(sensor.quantization, "Sensor quantization"), nv, "quantization")
        if step.any() and not self.euclid:
            raise ConfigurationError(
                "Sensor quantization: not supported on an arm with continuous joints (nq != nv); "
                "leave quantization=0"
            )
        self.step = np.where(step > 0, step, 1.0)
        self.quantize = bool(step.any())
        self.noisy = bool(self.sigma.any())
        self.rng = np.random.default_rng(sensor.seed)
        self.filtered = sensor.velocity == "filtered"
        self.period = period
        self.alpha = period / (period + 1.0 / (2.0 * math.pi * sensor.cutoff))
        self.delay = sensor.delay
        self.buffer: deque[tuple[np.ndarray, np.ndarray]] = deque(maxlen=sensor.delay + 1)
        self.last: np.ndarray | None = None
        self.v_f = np.zeros(nv)

    def __call__(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The (q_m, v_m) the controller sees at this update (copies)."""
        qm = q
        if self.noisy:
            n = self.sigma * self.rng.standard_normal(self.sigma.shape[0])
            qm = q + n if self.euclid else np.array(pin.integrate(self.model, q, n))
        if self.quantize:
            qm = self.step * np.round(qm / self.step)
        qm = np.array(qm, dtype=float)
        if self.filtered:
            if self.last is None:
                self.v_f = np.array(v, dtype=float)
            else:
                dq = qm - self.last if self.euclid else pin.difference(self.model, self.last, qm)
                self.v_f = self.v_f + self.alpha * (dq / self.period - self.v_f)
            self.last = qm
            vm = self.v_f.copy()
        else:
            vm = np.array(v, dtype=float)
        if not self.buffer:
            self.buffer.extend([(qm, vm)] * self.delay)
        self.buffer.append((qm, vm))
        return self.buffer[0]
