r"""Tracking metrics of an error signal e(t): RMS, maximum after a transient, IAE and ISE.

Every function takes the sample times ``t`` (N,) and the error ``e`` (N,) or (N, n), keeps the
samples with ``t >= after``, and returns one value per column: an array of shape ``e.shape[1:]``
(0-d for a single signal, so ``float(...)`` gives the number). Integrals use the trapezoid rule on
the samples, so nonuniform sampling is handled; the RMS is time-weighted the same way:

.. math::

    \mathrm{IAE} = \int |e|\,dt, \qquad \mathrm{ISE} = \int e^2\,dt, \qquad
    \mathrm{RMS} = \sqrt{\mathrm{ISE} / (t_{N} - t_{a})},

with :math:`t_a` the first sample at or after ``after``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from pinarm.metrics._signals import max_abs, rms, trapezoid, windowed
from pinarm.metrics.jsonable import to_jsonable


def ise(t: npt.ArrayLike, e: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Integral of the squared error, ∫ e² dt over ``t >= after`` (trapezoid rule).

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        e: the error, shape (N,) or (N, n) [unit of e, e.g. rad].
        after: start of the window [s]; earlier samples are ignored.

    Returns:
        The ISE per column, shape ``e.shape[1:]`` [unit² · s].
    """
    t_w, e_w = windowed(t, e, after, "e")
    return trapezoid(t_w, e_w**2)


def iae(t: npt.ArrayLike, e: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Integral of the absolute error, ∫ |e| dt over ``t >= after`` (trapezoid rule on |e_k|).

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        e: the error, shape (N,) or (N, n) [unit of e, e.g. rad].
        after: start of the window [s]; earlier samples are ignored.

    Returns:
        The IAE per column, shape ``e.shape[1:]`` [unit · s].
    """
    t_w, e_w = windowed(t, e, after, "e")
    return trapezoid(t_w, np.abs(e_w))


def rms_error(t: npt.ArrayLike, e: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Time-weighted root mean square of the error, sqrt(ISE / duration) over ``t >= after``.

    Over whole periods of A·sin(ωt) this is A/√2; for uniform sampling it is close to the plain
    sample RMS (the two end samples weigh half).

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        e: the error, shape (N,) or (N, n) [unit of e, e.g. rad].
        after: start of the window [s]; earlier samples are ignored.

    Returns:
        The RMS per column, shape ``e.shape[1:]`` [unit of e].
    """
    return rms(t, e, after, "e")


def max_error(t: npt.ArrayLike, e: npt.ArrayLike, after: float = 0.0) -> np.ndarray:
    """Largest absolute error over the samples with ``t >= after``: max_k |e_k|.

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        e: the error, shape (N,) or (N, n) [unit of e, e.g. rad].
        after: start of the window [s], e.g. the end of the transient; earlier samples are ignored.

    Returns:
        The maximum per column, shape ``e.shape[1:]`` [unit of e].
    """
    return max_abs(t, e, after, "e")


@dataclass(frozen=True)
class TrackingMetrics:
    """The four tracking metrics of one error signal, each of shape ``e.shape[1:]`` (per joint).

    Attributes:
        rms: time-weighted RMS error [unit of e].
        max: largest absolute error [unit of e].
        iae: integral of the absolute error [unit · s].
        ise: integral of the squared error [unit² · s].
        after: start of the window the metrics were computed over [s].
    """

    rms: np.ndarray
    max: np.ndarray
    iae: np.ndarray
    ise: np.ndarray
    after: float

    UNITS: ClassVar[Mapping[str, str]] = MappingProxyType(
        {"rms": "unit of e", "max": "unit of e", "iae": "unit*s", "ise": "unit^2*s", "after": "s"}
    )

    def as_dict(self) -> dict[str, Any]:
        """Return the fields as a JSON-ready dict (lists of floats, NaN as ``None``)."""
        result: dict[str, Any] = to_jsonable({f.name: getattr(self, f.name) for f in fields(self)})
        return result


def tracking_metrics(t: npt.ArrayLike, e: npt.ArrayLike, after: float = 0.0) -> TrackingMetrics:
    """RMS, max, IAE and ISE of an error signal over ``t >= after``, in one result.

    Args:
        t: sample times [s], shape (N,), strictly increasing.
        e: the error, shape (N,) or (N, n) [unit of e, e.g. rad].
        after: start of the window [s].

    Returns:
        A :class:`TrackingMetrics`.

    Examples:
        Joint 1's error alternates ±0.1 rad, joint 2's stays at 0.2 rad, for 3 s:

        >>> from pinarm import metrics
        >>> t = [0.0, 1.0, 2.0, 3.0]  # [s]
        >>> e = [[0.1, 0.2], [-0.1, 0.2], [0.1, 0.2], [-0.1, 0.2]]  # e = q - q_d [rad]
        >>> m = metrics.tracking_metrics(t, e)
        >>> m.rms.round(6).tolist(), m.max.tolist(), m.iae.round(6).tolist(), m.ise.round(6).tolist()
        ([0.1, 0.2], [0.1, 0.2], [0.3, 0.6], [0.03, 0.12])
        >>> metrics.tracking_metrics(t, e, after=1.0).iae.round(6).tolist()  # the last 2 s
        [0.2, 0.4]
    """
    return TrackingMetrics(
        rms=rms_error(t, e, after),
        max=max_error(t, e, after),
        iae=iae(t, e, after),
        ise=ise(t, e, after),
        after=float(after),
    )
