"""Shared by the metrics: the time window and the basic reductions (input checks in _validate)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm._validate import sampled, time_vector
from pinarm.errors import ConfigurationError, NonFiniteError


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
