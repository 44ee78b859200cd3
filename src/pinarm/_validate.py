"""Cheap input checks shared by the arm, the controllers and the simulator."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError


def vector(x: npt.ArrayLike, n: int, name: str) -> np.ndarray:
    """Return ``x`` as a finite float vector of shape (n,), or raise a :class:`PinarmError`.

    The fast path (an ndarray of float64 already of the right shape) costs about half a
    microsecond: one Python sum detects NaN and infinity (a finite vector whose sum overflows to
    infinity falls through to the exact check).
    """
    if type(x) is not np.ndarray or x.dtype is not _FLOAT64:
        x = _as_float_array(x, n, name)
    if x.shape != (n,):
        raise ShapeError(name, (n,), x.shape)
    if not math.isfinite(sum(x.tolist())) and not np.isfinite(x).all():
        raise NonFiniteError(name)
    return x


_FLOAT64 = np.dtype(np.float64)


def _as_float_array(x: npt.ArrayLike, n: int, name: str) -> np.ndarray:
    if np.iscomplexobj(x):
        raise ShapeError(name, (n,), np.shape(x), "real numbers, got complex values")
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ShapeError(
            name, (n,), np.shape(np.asarray(x, dtype=object)), f"numbers, got {x!r:.80}"
        ) from err


def per_joint(value: npt.ArrayLike, n: int, name: str, *, positive: bool = False) -> np.ndarray:
    """Broadcast a scalar or a per-joint array to a non-negative vector of shape (n,).

    Args:
        value: a scalar or an array of shape (n,).
        n: the number of joints.
        name: the parameter's name, for error messages.
        positive: require every entry > 0 instead of >= 0.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(
            f"{name}: expected a number or one number per joint ({n}), got {type(value).__name__}"
        ) from err
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    arr = vector(arr, n, name).copy()
    if positive and (arr <= 0).any():
        raise ConfigurationError(f"{name}: every entry must be > 0, got {arr.tolist()}")
    if (arr < 0).any():
        raise ConfigurationError(f"{name}: every entry must be >= 0, got {arr.tolist()}")
    return arr
