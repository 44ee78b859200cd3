"""Step-response characteristics: python-control's ``step_info`` for a step from y0 to y_final."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError
from pinarm.metrics._signals import series
from pinarm.metrics.jsonable import to_jsonable


@dataclass(frozen=True)
class StepInfo:
    """Characteristics of one sampled step response (one joint).

    Times are read on the given time axis, as python-control and MATLAB do: for a step applied at
    ``t_s`` rather than at ``t[0] = 0``, subtract ``t_s`` from ``settling_time`` and ``peak_time``
    (or pass ``t - t_s``). Percentages are relative to the step size ``|y_final - y0|``.

    Attributes:
        rise_time: time from the first sample at or beyond 10 % of the step to the first sample at
            or beyond 90 % [s], no interpolation; NaN if the response never reaches 90 % (or 10 %).
        settling_time: time of the first sample after the last one outside the band
            ``|y - y_final| < settling_band * |y_final - y0|`` [s] (a sample on the band's edge is
            outside); ``t[0]`` if no sample is outside; NaN if the last sample is outside (the
            response never settles).
        overshoot: how far the response goes beyond ``y_final``, in percent of the step [%]; 0 if
            it never does.
        undershoot: how far the response goes from ``y0`` the wrong way (away from ``y_final``), in
            percent of the step [%]; 0 if it never does.
        peak: the response's value at the sample farthest from ``y0`` (the first one if several)
            [unit of y].
        peak_time: the time of that sample [s].
        steady_state_error: ``y[-1] - y_final``, the last sample minus the target [unit of y]:
            the sign of the tracking error e = q − q_d (``SimulationResult.e``), so positive when
            the response ends beyond the target and negative when it stops short.
    """

    rise_time: float
    settling_time: float
    overshoot: float
    undershoot: float
    peak: float
    peak_time: float
    steady_state_error: float

    UNITS: ClassVar[Mapping[str, str]] = MappingProxyType(
        {
            "rise_time": "s",
            "settling_time": "s",
            "overshoot": "%",
            "undershoot": "%",
            "peak": "unit of y",
            "peak_time": "s",
            "steady_state_error": "unit of y",
        }
    )

    def as_dict(self) -> dict[str, float | None]:
        """Return the fields as a JSON-ready dict (NaN becomes ``None``); units are in ``UNITS``."""
        result: dict[str, float | None] = to_jsonable(
            {f.name: getattr(self, f.name) for f in fields(self)}
        )
        return result


def _endpoint(value: npt.ArrayLike, n: int | None, name: str) -> np.ndarray:
    """Return y0 or y_final as a float vector of n entries (a scalar is broadcast), or one entry."""
    arr = np.asarray(value, dtype=np.float64)
    size = 1 if n is None else n
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    elif n is None or arr.shape != (n,):
        raise ShapeError(name, () if n is None else (n,), arr.shape)
    if not np.isfinite(arr).all():
        raise NonFiniteError(name)
    return arr


SETTLING_BAND = 0.02
"""The settling band's half-width, a fraction of the step |y_final − y0|: python-control's,
MATLAB's and the study's 2 %. The one default of :func:`step_info`, :func:`step_response`, the
sweeps, the gain design and the study."""


def characteristics(
    t: np.ndarray, yn: np.ndarray, band: float = SETTLING_BAND,
    rise_limits: tuple[float, float] = (0.1, 0.9),
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The step-response definitions on normalized responses (0 → 1), vectorised.

    The one definition (python-control's ``step_info``): rise time from the first sample at or
    beyond ``rise_limits[0]`` to the first at or beyond ``rise_limits[1]`` (NaN if never);
    settling time at the first sample after the last one outside the band ``|ỹ − 1| < band``
    (``t[0]`` if none is outside, NaN if the last is); overshoot and undershoot in percent.

    Args:
        t: sample times, shape (N,) [s].
        yn: normalized responses (y − y0) / (y_final − y0), shape (N, ...): time first.
        band: the settling band's half-width [-].
        rise_limits: the rise time's lower and upper fractions [-].

    Returns:
        ``(rise_time, settling_time, overshoot, undershoot, peak_index)``, each of shape
        ``yn.shape[1:]`` ([s], [s], [%], [%], int).
    """
    n = t.size
    lower, upper = yn >= rise_limits[0], yn >= rise_limits[1]
    first_low, first_up = np.argmax(lower, axis=0), np.argmax(upper, axis=0)
    rise = np.where(upper.any(axis=0), t[first_up] - t[first_low], np.nan)
    outside = np.abs(yn - 1.0) >= band
    last = n - 1 - np.argmax(outside[::-1], axis=0)
    settled = np.where(outside.any(axis=0), last + 1, 0)
    settling = np.where(settled < n, t[np.minimum(settled, n - 1)], np.nan)
    beyond = yn.max(axis=0) - 1.0
    wrong_way = yn.min(axis=0)
    overshoot = np.where(beyond > 0, 100.0 * beyond, 0.0)
    undershoot = np.where(wrong_way < 0, -100.0 * wrong_way, 0.0)
    return rise, settling, overshoot, undershoot, np.argmax(np.abs(yn), axis=0)


def step_response(
    t: npt.ArrayLike, y: npt.ArrayLike, y0: npt.ArrayLike, y_final: npt.ArrayLike,
    band: float = SETTLING_BAND,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Settling time and overshoot of B step responses at once, as :func:`step_info` defines
    them (no input checks: for callers that checked their arrays, e.g. the sweeps).

    Args:
        t: sample times from the step on, shape (N,) [s].
        y: responses, shape (B, N, nv).
        y0: the values before the step, shape (B, nv).
        y_final: the targets, shape (B, nv).
        band: the settling band's half-width, a fraction of |y_final − y0|.

    Returns:
        ``(settling_time, overshoot, moving)``, each (B, nv) ([s], [%], bool): ``moving`` is
        False for a joint without a step (y_final == y0), whose two values are meaningless.
    """
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    y0, y_final = np.asarray(y0, dtype=float), np.asarray(y_final, dtype=float)
    size = y_final - y0
    moving = size != 0
    yn = (y - y0[:, None, :]) / np.where(moving, size, 1.0)[:, None, :]
    _, settling, overshoot, _, _ = characteristics(t, yn.transpose(1, 0, 2), band)
    return settling, overshoot, moving


def _one_joint(
    t: np.ndarray,
    y: np.ndarray,
    y0: float,
    y_final: float,
    settling_band: float,
    rise_limits: tuple[float, float],
) -> StepInfo:
    """Step characteristics of one response, computed on the normalized response (0 → 1)."""
    rise, settling, overshoot, undershoot, peak = characteristics(
        t, (y - y0) / (y_final - y0), settling_band, rise_limits
    )
    peak_index = int(peak)
    return StepInfo(
        rise_time=float(rise),
        settling_time=float(settling),
        overshoot=float(overshoot),
        undershoot=float(undershoot),
        peak=float(y[peak_index]),
        peak_time=float(t[peak_index]),
        steady_state_error=float(y[-1] - y_final),
    )


def step_info(
    t: npt.ArrayLike,
    y: npt.ArrayLike,
    y0: npt.ArrayLike,
    y_final: npt.ArrayLike,
    settling_band: float = SETTLING_BAND,
    *,
    rise_limits: tuple[float, float] = (0.1, 0.9),
) -> StepInfo | tuple[StepInfo, ...]:
    r"""Rise time, settling time, overshoot, undershoot, peak and steady-state error of a step.

    The definitions are those of python-control's ``step_info`` (and MATLAB's ``stepinfo``), applied
    to the normalized response

    .. math:: \tilde y(t) = \frac{y(t) - y_0}{y_{final} - y_0},

    which goes from 0 to 1 whatever the step's start and sign: for ``y0 = 0`` they coincide with
    ``control.step_info(y, T=t, yfinal=y_final)``, and in general every percentage and time equals
    python-control's on :math:`\tilde y` with ``yfinal=1`` (``peak`` is the value of y itself, at the
    sample where python-control's peak of :math:`|\tilde y|` is). See :class:`StepInfo` for each
    field.

    Args:
        t: sample times [s], shape (N,), finite and strictly increasing.
        y: the response, shape (N,) for one joint or (N, n) for n joints [any unit, e.g. rad].
        y0: the value before the step: a scalar, or for an (N, n) response a scalar or shape (n,).
        y_final: the target value, shaped like ``y0``.
        settling_band: half-width of the settling band, as a fraction of the step size
            ``|y_final - y0|`` [-], in (0, 1); 0.02 is the common 2 % criterion.
        rise_limits: the rise time runs from the first sample at ``rise_limits[0]`` of the step to
            the first at ``rise_limits[1]`` [-], with 0 <= lower < upper <= 1.

    Returns:
        A :class:`StepInfo` for a response of shape (N,); a tuple of n :class:`StepInfo`, one per
        column (joint), for a response of shape (N, n).

    Raises:
        ShapeError: ``t`` is not 1-D, ``y`` does not have N rows, or ``y0`` / ``y_final`` do not
            match the number of joints.
        NonFiniteError: an input holds NaN or infinity.
        ConfigurationError: ``t`` is not strictly increasing or has fewer than 2 samples, the
            band or the rise limits are out of range, or a step has size zero (``y0 == y_final``:
            no percentage of it is defined, so pinarm refuses rather than return NaN).

    Examples:
        A step from 0 to 1 that peaks at 1.2 after 2 s and stays within ±5 % from 3 s on:

        >>> from pinarm import metrics
        >>> t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]  # [s]
        >>> y = [0.0, 0.5, 1.2, 0.97, 1.01, 0.99]  # [rad]
        >>> info = metrics.step_info(t, y, y0=0.0, y_final=1.0, settling_band=0.05)
        >>> info.rise_time, info.settling_time, round(info.overshoot, 6), info.peak_time
        (1.0, 3.0, 20.0, 2.0)
        >>> round(info.steady_state_error, 6)  # y[-1] - y_final: it stops short, as e < 0 would
        -0.01
    """
    t_arr, y_arr = series(t, y, "y")
    band = float(settling_band)
    if not 0.0 < band < 1.0:
        raise ConfigurationError(f"settling_band: must be in (0, 1), e.g. 0.02, got {band!r}")
    low, high = (float(v) for v in rise_limits)
    if not 0.0 <= low < high <= 1.0:
        raise ConfigurationError(
            f"rise_limits: need 0 <= lower < upper <= 1, e.g. (0.1, 0.9), got {rise_limits!r}"
        )
    n = None if y_arr.ndim == 1 else y_arr.shape[1]
    start = _endpoint(y0, n, "y0")
    final = _endpoint(y_final, n, "y_final")
    zero = np.flatnonzero(final == start)
    if zero.size:
        which = "" if n is None else f" for joint {int(zero[0])}"
        raise ConfigurationError(
            f"y0 and y_final are equal ({float(start[zero[0]])!r}){which}: a step of size zero "
            "has no rise time, overshoot or settling band; measure it with max_error instead"
        )
    columns = y_arr.reshape(t_arr.size, -1)
    infos = tuple(
        _one_joint(t_arr, columns[:, j], start[j], final[j], band, (low, high))
        for j in range(columns.shape[1])
    )
    return infos[0] if n is None else infos
