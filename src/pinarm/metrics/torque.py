r"""Control-effort metrics of a joint torque τ(t): peak, RMS and a chattering index.

Like the tracking metrics, every function takes the sample times ``t`` (N,) and the torque ``tau``
(N,) or (N, n), keeps the samples with ``t >= after``, and returns one value per column (arrays of
shape ``tau.shape[1:]``).

The chattering index has two parts, for the M samples :math:`\tau_0 \dots \tau_{M-1}` of the window
(times :math:`t_0 \dots t_{M-1}`):

- **total variation rate** [N·m/s], how much the torque moves per second:

  .. math:: \mathrm{TV} = \frac{1}{t_{M-1} - t_0} \sum_{k=0}^{M-2} |\tau_{k+1} - \tau_k|,

  e.g. 4·A·f for A·sin(2π f t) over whole periods, 2·A per switch for a ±A square wave;

- **high-frequency share** [-], the fraction of the torque's fluctuation power above the cut-off
  frequency :math:`f_c`. The samples must be uniformly spaced (step h; pinarm refuses otherwise
  rather than resample, because interpolation would itself filter the switching). Let

  .. math::

      d_k = \tau_k - \tau_0 - (\tau_{M-1} - \tau_0)\,\frac{k}{M-1} - c, \qquad
      X_m = \sum_{k=0}^{M-1} d_k\, e^{-2\pi i k m / M} \text{ at } f_m = \frac{m}{M h},

  with :math:`c` the mean of the rest, i.e. the torque minus the straight line through its first
  and last samples, minus the mean. Removing that line takes out a slow drift (gravity
  compensation during a move) and makes the periodic extension that the DFT assumes continuous, so
  a smooth torque leaks little power above :math:`f_c` (1e-7 to 2e-6 for sines and smooth steps of
  a few seconds at 1 kHz, with a 10 Hz cut-off); no window is applied, so every
  sample weighs the same (a burst of switching counts as much at the window's ends as in the
  middle). Then, over the two-sided spectrum,

  .. math:: \mathrm{share} = \frac{\sum_{|f_m| > f_c} |X_m|^2}{\sum_m |X_m|^2}.

  It is ~0 for a smooth torque below :math:`f_c`, ~1 for switching far above it, and
  1 − 8/π² ≈ 0.19 for a square wave of fundamental between f_c/3 and f_c. A torque that is a
  straight line to round-off (e.g. constant, or zero) has share 0.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError
from pinarm.metrics._signals import max_abs, rms, windowed
from pinarm.metrics.jsonable import to_jsonable

UNIFORM_RTOL = 1e-6
"""Largest relative deviation of a time step from the mean step for ``t`` to count as uniform."""


def peak_torque(t: npt.ArrayLike, tau: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Largest absolute torque, max_k |τ_k| over ``t >= after``.

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        tau: joint torques, shape (N,) or (N, n) [N·m].
        after: start of the window [s].

    Returns:
        The peak per joint, shape ``tau.shape[1:]`` [N·m].

    Examples:
        >>> from pinarm import metrics
        >>> metrics.peak_torque([0.0, 1.0, 2.0], [[1.0, -3.0], [-2.0, 0.5], [0.0, 1.0]]).tolist()
        [2.0, 3.0]
        >>> float(metrics.peak_torque([0.0, 1.0, 2.0], [1.0, -2.0, 0.5], after=2.0))  # t >= 2 s
        0.5
    """
    return max_abs(t, tau, after, "tau")


def rms_torque(t: npt.ArrayLike, tau: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Time-weighted RMS torque, sqrt(∫ τ² dt / duration) over ``t >= after`` (trapezoid rule).

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        tau: joint torques, shape (N,) or (N, n) [N·m].
        after: start of the window [s].

    Returns:
        The RMS per joint, shape ``tau.shape[1:]`` [N·m].

    Examples:
        A constant 3 N·m, and one period of 2 sin(2π t), whose RMS is 2/√2:

        >>> import numpy as np
        >>> from pinarm import metrics
        >>> t = np.linspace(0.0, 1.0, 1001)  # [s]
        >>> tau = np.column_stack([np.full(t.size, 3.0), 2.0 * np.sin(2 * np.pi * t)])  # [N·m]
        >>> metrics.rms_torque(t, tau).round(6).tolist()  # 2/√2 = 1.414214
        [3.0, 1.414214]
    """
    return rms(t, tau, after, "tau")


@dataclass(frozen=True)
class ChatteringIndex:
    """How much a torque chatters; both parts are defined in :mod:`pinarm.metrics.torque`.

    Attributes:
        total_variation_rate: Σ|τ_{k+1} − τ_k| / duration, per joint [N·m/s].
        high_frequency_share: fraction of the detrended torque's power above ``cutoff``, per
            joint [-], in [0, 1].
        cutoff: the cut-off frequency [Hz].
        after: start of the window the index was computed over [s].
    """

    total_variation_rate: np.ndarray
    high_frequency_share: np.ndarray
    cutoff: float
    after: float

    UNITS: ClassVar[Mapping[str, str]] = MappingProxyType(
        {"total_variation_rate": "N*m/s", "high_frequency_share": "1", "cutoff": "Hz", "after": "s"}
    )

    def as_dict(self) -> dict[str, Any]:
        """Return the fields as a JSON-ready dict (lists of floats, NaN as ``None``)."""
        result: dict[str, Any] = to_jsonable({f.name: getattr(self, f.name) for f in fields(self)})
        return result


def _uniform_step(t: np.ndarray) -> float:
    """The time step of uniformly sampled ``t``, or a ConfigurationError saying how to resample."""
    h = float(t[-1] - t[0]) / (t.size - 1)
    steps = np.diff(t)
    if np.abs(steps - h).max() > UNIFORM_RTOL * h:
        raise ConfigurationError(
            f"t: the high-frequency share needs uniformly sampled torque, but the time steps range "
            f"from {steps.min()!r} to {steps.max()!r} s; resample first, e.g. "
            "t_u = np.linspace(t[0], t[-1], len(t)) and np.interp(t_u, t, tau_j) per joint"
        )
    return h


def _high_frequency_share(tau: np.ndarray, h: float, cutoff: float) -> np.ndarray:
    """Share of the power above ``cutoff`` per column of (M, n) ``tau``, as the module defines it."""
    m = tau.shape[0]
    ramp = np.linspace(0.0, 1.0, m)[:, None]
    detrended = tau - tau[0] - (tau[-1] - tau[0]) * ramp
    detrended -= detrended.mean(axis=0)
    spectrum = np.abs(np.fft.rfft(detrended, axis=0)) ** 2
    weight = np.full(spectrum.shape[0], 2.0)
    weight[0] = 1.0
    if m % 2 == 0:
        weight[-1] = 1.0
    power = weight[:, None] * spectrum
    above = np.fft.rfftfreq(m, d=h) > cutoff
    flat = np.abs(detrended).max(axis=0) <= 1e-12 * np.abs(tau).max(axis=0)
    share = power[above].sum(axis=0) / np.where(flat, 1.0, power.sum(axis=0))
    return np.where(flat, 0.0, share)


def chattering_index(
    t: npt.ArrayLike, tau: npt.ArrayLike, cutoff: float = 10.0, after: float = 0.0
) -> ChatteringIndex:
    """Total variation rate and high-frequency share of a torque (defined in the module docstring).

    Used to compare SMC switching functions (sign vs sat vs tanh): chattering shows as a large
    total variation per second and a large share of power above ``cutoff``.

    Args:
        t: uniformly spaced sample times [s], shape (N,), strictly increasing.
        tau: joint torques, shape (N,) or (N, n) [N·m].
        cutoff: the cut-off frequency f_c [Hz], > 0 and below the Nyquist frequency 1/(2h).
        after: start of the window [s], e.g. to leave out the reaching phase.

    Returns:
        A :class:`ChatteringIndex` with arrays of shape ``tau.shape[1:]``.

    Raises:
        ConfigurationError: fewer than 4 samples in the window, nonuniform sampling, or a cut-off
            outside (0, Nyquist).

    Examples:
        A torque that switches ±1 N·m at every 10 ms sample, and a smooth 1 Hz sine of 1 N·m:

        >>> import numpy as np
        >>> from pinarm import metrics
        >>> t = np.linspace(0.0, 1.0, 101)  # [s], h = 0.01 s
        >>> switching = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)  # [N·m]
        >>> tau = np.column_stack([switching, np.sin(2 * np.pi * t)])  # [N·m]
        >>> index = metrics.chattering_index(t, tau, cutoff=10.0)
        >>> index.total_variation_rate.round(6).tolist()  # 100 jumps of 2 N·m; 4·A·f = 4 for the sine
        [200.0, 4.0]
        >>> index.high_frequency_share.round(3).tolist()  # power above 10 Hz: nearly all, and none
        [0.998, 0.0]
    """
    t_w, tau_w = windowed(t, tau, after, "tau", min_samples=4)
    h = _uniform_step(t_w)
    f_c = float(cutoff)
    nyquist = 0.5 / h
    if not 0.0 < f_c < nyquist:
        raise ConfigurationError(
            f"cutoff: must be in (0, {nyquist!r}) Hz (the Nyquist frequency of the sampling), got "
            f"{cutoff!r}"
        )
    columns = tau_w.reshape(t_w.size, -1)
    variation = np.abs(np.diff(columns, axis=0)).sum(axis=0) / (t_w[-1] - t_w[0])
    share = _high_frequency_share(columns, h, f_c)
    shape = tau_w.shape[1:]
    return ChatteringIndex(
        total_variation_rate=variation.reshape(shape),
        high_frequency_share=share.reshape(shape),
        cutoff=f_c,
        after=float(after),
    )
