"""Thin adapters from simulation results to :mod:`pinarm.metrics`, per joint and per time window."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pinarm import metrics


@dataclass(frozen=True)
class StepFigures:
    """One step's response characteristics, per joint.

    Attributes:
        settling_time: time from the step to entering the band for good [s]; NaN if never.
        overshoot: peak beyond the target as a percent of the step size [%].
        rise_time: 10–90 % rise time [s]; NaN if never.
        steady_state_error: the last sample minus the target, the sign of e = q − q_d [rad].
        undershoot: how far the response first goes the wrong way (away from the target), as a
            percent of the step size [%]; 0 if it never does.
    """

    settling_time: np.ndarray
    overshoot: np.ndarray
    rise_time: np.ndarray
    steady_state_error: np.ndarray
    undershoot: np.ndarray


def window(t: np.ndarray, start: float, stop: float = np.inf) -> np.ndarray:
    """A boolean mask of the samples with start ≤ t < stop (half a sample of slack) [s]."""
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0
    return (t >= start - 0.5 * dt) & (t < stop - 0.5 * dt)


def step_figures(
    t: np.ndarray,
    q: np.ndarray,
    start: float,
    stop: float,
    y0: np.ndarray,
    y_final: np.ndarray,
    band: float,
) -> StepFigures:
    """Step response characteristics of every joint for a step at ``start``, measured until ``stop``.

    Args:
        t: sample times, shape (N,) [s].
        q: joint positions, shape (N, nv) [rad].
        start: the step's time [s]; times are measured from it.
        stop: the end of the window [s].
        y0: the configuration the step starts from [rad].
        y_final: the step's target [rad].
        band: the settling band as a fraction of the step size.

    A joint whose target equals its start has no step: its figures are NaN.
    """
    m = window(t, start, stop)
    tt = t[m] - start
    out = np.full((5, q.shape[1]), np.nan)
    for j in range(q.shape[1]):
        if y_final[j] == y0[j]:
            continue  # no step on this joint: no percentage of it is defined
        info = metrics.step_info(tt, q[m, j], float(y0[j]), float(y_final[j]), settling_band=band)
        assert isinstance(info, metrics.StepInfo)
        out[:, j] = (
            info.settling_time,
            info.overshoot,
            info.rise_time,
            info.steady_state_error,
            info.undershoot,
        )
    return StepFigures(*out)


def rms_error(t: np.ndarray, e: np.ndarray, after: float = 0.0) -> np.ndarray:
    """RMS of each joint's error from ``after`` on, shape (nv,) [rad]."""
    return np.atleast_1d(np.asarray(metrics.rms_error(t, e, after=after), dtype=float))


def max_error(t: np.ndarray, e: np.ndarray, after: float = 0.0) -> np.ndarray:
    """Largest |error| of each joint from ``after`` on, shape (nv,) [rad]."""
    return np.atleast_1d(np.asarray(metrics.max_error(t, e, after=after), dtype=float))


def peak_torque(t: np.ndarray, tau: np.ndarray, after: float = 0.0) -> np.ndarray:
    """Largest |τ| of each joint from ``after`` on, shape (nv,) [N·m]."""
    return np.atleast_1d(np.asarray(metrics.peak_torque(t, tau, after=after), dtype=float))


def chattering(
    t: np.ndarray, tau: np.ndarray, cutoff: float, after: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The chattering index of each joint's torque from ``after`` on.

    Returns:
        (total variation of τ per second [N·m/s], share of τ's power above ``cutoff`` [-]).
    """
    index = metrics.chattering_index(t, tau, cutoff=cutoff, after=after)
    return (
        np.atleast_1d(np.asarray(index.total_variation_rate, dtype=float)),
        np.atleast_1d(np.asarray(index.high_frequency_share, dtype=float)),
    )
