"""Shared by the metrics: input checks (time vector, signal, time window) and the basic reductions."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError


def time_vector(t: npt.ArrayLike, *, min_samples: int = 2) -> np.ndarray:
    """Return ``t`` as a finite, strictly increasing float vector, or raise a :class:`PinarmError`."""
    arr = np.asarray(t, dtype=np.float64)
    if arr.ndim != 1:
        raise ShapeError("t", (max(arr.size, min_samples),), arr.shape)
    if arr.size < min_samples:
        raise ConfigurationError(
            f"t: needs at least {min_samples} samples, got {arr.size}; give a longer time series"
        )
    if not np.isfinite(arr).all():
        raise NonFiniteError("t")
    steps = np.diff(arr)
    if (steps <= 0).any():
        k = int(np.argmax(steps <= 0))
        raise ConfigurationError(
            f"t: must be strictly increasing, but t[{k + 1}] = {arr[k + 1]:g} <= t[{k}] = {arr[k]:g}"
        )
    return arr


def sampled(x: npt.ArrayLike, n_samples: int, name: str) -> np.ndarray:
    """Return ``x`` as a finite float array of shape (N,) or (N, n) with N = ``n_samples``."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim not in (1, 2) or arr.shape[0] != n_samples:
        expected = (n_samples, *arr.shape[1:2])
        raise ShapeError(name, expected, arr.shape)
    if not np.isfinite(arr).all():
        raise NonFiniteError(name)
    return arr


def series(
    t: npt.ArrayLike, x: npt.ArrayLike, name: str, *, min_samples: int = 2
) -> tuple[np.ndarray, np.ndarray]:
    """Check a time vector and a signal sampled on it; return both as float arrays."""
    t_arr = time_vector(t, min_samples=min_samples)
    return t_arr, sampled(x, t_arr.size, name)


def window(
    t: np.ndarray, x: np.ndarray, after: float, *, min_samples: int = 2
) -> tuple[np.ndarray, np.ndarray]:
    """Keep the samples with ``t >= after``; raise if fewer than ``min_samples`` remain."""
    after = float(after)
    if not np.isfinite(after):
        raise NonFiniteError("after")
    keep = t >= after
    count = int(keep.sum())
    if count < min_samples:
        end = f"which ends at {t[-1]:g} s" if t.size else "which is empty"
        raise ConfigurationError(
            f"after: {after:g} s leaves {count} sample(s) of t ({end}), "
            f"at least {min_samples} are needed; choose an earlier time"
        )
    return t[keep], x[keep]


def trapezoid(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Trapezoid-rule integral of ``x`` over ``t`` along the first axis (per column)."""
    dt = np.diff(t).reshape((-1,) + (1,) * (x.ndim - 1))
    return np.asarray(0.5 * ((x[1:] + x[:-1]) * dt).sum(axis=0))


def windowed(
    t: npt.ArrayLike, x: npt.ArrayLike, after: float, name: str, *, min_samples: int = 2
) -> tuple[np.ndarray, np.ndarray]:
    """Check ``t`` and the signal ``x`` (called ``name``) and keep the samples with ``t >= after``."""
    t_arr, x_arr = series(t, x, name, min_samples=1)
    return window(t_arr, x_arr, after, min_samples=min_samples)


def rms(t: npt.ArrayLike, x: npt.ArrayLike, after: float, name: str) -> np.ndarray:
    """Time-weighted RMS per column, sqrt(∫ x² dt / duration) over ``t >= after``."""
    t_w, x_w = windowed(t, x, after, name)
    return np.asarray(np.sqrt(trapezoid(t_w, x_w**2) / (t_w[-1] - t_w[0])))


def max_abs(t: npt.ArrayLike, x: npt.ArrayLike, after: float, name: str) -> np.ndarray:
    """Largest |x_k| per column over the samples with ``t >= after``."""
    _, x_w = windowed(t, x, after, name, min_samples=1)
    return np.asarray(np.abs(x_w).max(axis=0))
