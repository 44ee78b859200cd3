"""Display frames from a simulation's time base: the configuration at every frame of the video.

A frame ``k`` is shown at display time ``k / fps`` [s] and shows the simulation at
``t[0] + speed · k / fps`` [s]; configurations in between samples are interpolated on the
configuration manifold with ``pinocchio.interpolate`` (linear for revolute and prismatic joints,
along the circle for continuous ones).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import number, sampled, time_vector
from pinarm.errors import ConfigurationError, ShapeError

FPS_RANGE = (30.0, 60.0)

MAX_FRAMES = 100_000
"""The most frames a recording may have (55 min at 30 frames/s)."""


def check_rate(fps: float, speed: float) -> tuple[float, float]:
    """Validate the display rate [frames/s] (30–60) and the speed factor (> 0)."""
    fps = number(fps, "fps", "frames/s")
    speed = number(speed, "speed")
    lo, hi = FPS_RANGE
    if not lo <= fps <= hi:
        raise ConfigurationError(
            f"fps: expected a display rate from {lo:g} to {hi:g} frames/s, got {fps:g}"
        )
    if not np.isfinite(speed) or speed <= 0:
        raise ConfigurationError(f"speed: expected a factor > 0 (1 is real time), got {speed:g}")
    return fps, speed


def trajectory(
    t: npt.ArrayLike, q: npt.ArrayLike, nq: int, name: str = "q"
) -> tuple[np.ndarray, np.ndarray]:
    """Check a time base (strictly increasing, finite) and configurations of shape (N, nq)."""
    t = time_vector(t, min_samples=1)
    q = np.asarray(q, dtype=float)
    if q.ndim == 1 and nq == 1:
        q = q[:, None]
    if q.shape != (t.size, nq):
        raise ShapeError(name, (t.size, nq), q.shape)
    return t, sampled(q, t.size, name)


def frame_times(t0: float, t1: float, fps: float, speed: float) -> np.ndarray:
    """The simulation time of every display frame from ``t0`` to ``t1`` [s] (the last one is t1).

    Raises:
        ConfigurationError: more than :data:`MAX_FRAMES` frames, before any is made.
    """
    frames = float(np.ceil((t1 - t0) / speed * fps - 1e-9)) + 1.0  # inf past float range
    if not frames <= MAX_FRAMES:
        raise ConfigurationError(
            f"the recording would have {frames:.3g} frames ({(t1 - t0) / speed:.3g} s of display "
            f"at speed {speed:g}), more than the {MAX_FRAMES} a page may hold (each takes memory "
            "for every link); raise speed or record a shorter span"
        )
    count = int(frames)
    return np.minimum(t0 + speed * np.arange(count) / fps, t1)


def interpolate(model: pin.Model, t: np.ndarray, q: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The configuration at each of ``times`` [s], interpolated between the samples ``(t, q)``;
    held at the first and last sample outside their span."""
    out = np.empty((times.size, q.shape[1]))
    if t.size == 1:
        out[:] = q[0]
        return out
    idx = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 2)
    alpha = np.clip((times - t[idx]) / (t[idx + 1] - t[idx]), 0.0, 1.0)
    for k, (i, a) in enumerate(zip(idx, alpha, strict=True)):
        out[k] = pin.interpolate(model, q[i], q[i + 1], float(a))
    return out
