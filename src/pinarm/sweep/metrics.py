r"""The metrics of a batch of rollouts, vectorised over the batch, equal to :mod:`pinarm.metrics`'.

Every per-joint metric is a column ``name[j]`` (joint j from 0) and an aggregate column ``name``,
the largest over the joints (for ``settling_time``: NaN if a joint never settles; joints without a
step are left out). A failed rollout (its state blew up) has NaN metrics and ``success`` false.

- ``settling_time`` [s], ``overshoot`` [%]: of a step reference, exactly as
  :func:`pinarm.metrics.step_info` defines them (2 % band by default), from the rollout's initial
  angles to the step's target, with times measured from the step's ``t0``;
- ``tracking_rms``, ``max_error`` [rad]: :func:`pinarm.metrics.rms_error`,
  :func:`~pinarm.metrics.max_error` of e = q ⊖ q_d;
- ``peak_torque``, ``rms_torque`` [N·m]: :func:`pinarm.metrics.peak_torque`,
  :func:`~pinarm.metrics.rms_torque`;
- ``chattering`` [N·m/s], ``hf_share`` [-]: the two parts of
  :func:`pinarm.metrics.chattering_index` (total variation rate, high-frequency share), with the
  cut-off of ``pinarm simulate``'s metrics (10 Hz, at most 0.4 / dt);
- ``success``: the rollout reached the end.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pinarm import metrics as single
from pinarm.errors import ConfigurationError
from pinarm.metrics import step
from pinarm.metrics.of_run import CHATTERING_CUTOFF

METRICS: dict[str, str] = {
    "settling_time": "s",
    "overshoot": "%",
    "tracking_rms": "rad",
    "max_error": "rad",
    "peak_torque": "N*m",
    "rms_torque": "N*m",
    "chattering": "N*m/s",
    "hf_share": "1",
    "success": "",
}
"""Every metric a sweep computes, with its unit."""

STEP_METRICS = ("settling_time", "overshoot")
"""The metrics that need a step reference."""

SETTLING_BAND = step.SETTLING_BAND
"""The settling band (:data:`pinarm.metrics.step.SETTLING_BAND`, the one default)."""


def check_metrics(names: Sequence[str] | None, step: bool) -> tuple[str, ...]:
    """The metrics to compute: ``names`` checked, or every one that applies."""
    if names is None:
        return tuple(m for m in METRICS if step or m not in STEP_METRICS)
    out = []
    for name in names:
        if name not in METRICS:
            raise ConfigurationError(
                f"metrics: unknown metric {name!r}; valid metrics: {', '.join(METRICS)}"
            )
        if name in STEP_METRICS and not step:
            raise ConfigurationError(
                f"metrics: {name!r} needs a step reference (pinarm.Step); leave it out"
            )
        out.append(name)
    return tuple(dict.fromkeys([*out, "success"]))


def step_response(
    t: np.ndarray,
    y: np.ndarray,
    y0: np.ndarray,
    y_final: np.ndarray,
    band: float = SETTLING_BAND,
) -> tuple[np.ndarray, np.ndarray]:
    """Settling time and overshoot of B step responses at once: the one definition,
    :func:`pinarm.metrics.step.step_response` (see it for the arguments), with NaN for a joint
    without a step (y_final == y0); a settling time of NaN where the last sample is outside the
    band."""
    settling, overshoot, moving = step.step_response(t, y, y0, y_final, band)
    return np.where(moving, settling, np.nan), np.where(moving, overshoot, np.nan)


def _columns(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(B, N, nv) → (N, B·nv): the single-run metrics reduce every column at once."""
    b, n, nv = x.shape
    return x.transpose(1, 0, 2).reshape(n, b * nv)


def batch_metrics(
    names: Sequence[str],
    t: np.ndarray,
    e: np.ndarray,
    tau: np.ndarray,
    success: np.ndarray,
    *,
    dt: float,
    angles: np.ndarray | None = None,
    y0: np.ndarray | None = None,
    y_final: np.ndarray | None = None,
    t0: float = 0.0,
    band: float = SETTLING_BAND,
) -> dict[str, np.ndarray]:
    """The metric columns of B rollouts (see the module docstring).

    Args:
        names: the metrics (checked by :func:`check_metrics`).
        t: sample times, shape (N,) [s].
        e: tracking errors, shape (B, N, nv) [rad].
        tau: applied torques, shape (B, N, nv) [N·m].
        success: per rollout, shape (B,); a failed rollout's samples are not read.
        dt: the sampling step [s] (for the chattering cut-off).
        angles: joint angles q_ref + e, shape (B, N, nv), for the step metrics.
        y0: initial angles, shape (B, nv), for the step metrics.
        y_final: the step's target, shape (B, nv), for the step metrics.
        t0: the step's time [s].
        band: the settling band.

    Returns:
        Column name → values of shape (B,).
    """
    ok = np.asarray(success, dtype=bool)
    b, _, nv = e.shape
    clean = ok[:, None, None]
    e = np.where(clean, e, 0.0)
    tau = np.where(clean, tau, 0.0)
    per_joint: dict[str, np.ndarray] = {}
    for name in names:
        if name in ("tracking_rms", "max_error", "peak_torque", "rms_torque"):
            fn = {
                "tracking_rms": single.rms_error,
                "max_error": single.max_error,
                "peak_torque": single.peak_torque,
                "rms_torque": single.rms_torque,
            }[name]
            signal = e if name in ("tracking_rms", "max_error") else tau
            per_joint[name] = np.asarray(fn(t, _columns(t, signal))).reshape(b, nv)
        elif name in ("chattering", "hf_share") and t.size >= 4:
            if "chattering" in per_joint and name == "hf_share":
                continue
            cutoff = min(CHATTERING_CUTOFF, 0.4 / dt)
            index = single.chattering_index(t, _columns(t, tau), cutoff=cutoff)
            per_joint["chattering"] = np.asarray(index.total_variation_rate).reshape(b, nv)
            per_joint["hf_share"] = np.asarray(index.high_frequency_share).reshape(b, nv)
        elif name == "settling_time" or (name == "overshoot" and "overshoot" not in per_joint):
            assert angles is not None and y0 is not None and y_final is not None
            keep = t >= t0 - 0.5 * dt
            y = np.where(clean, angles[:, keep], 0.0)
            settling, overshoot = step_response(t[keep] - t0, y, y0, y_final, band)
            per_joint["settling_time"], per_joint["overshoot"] = settling, overshoot
    moving = np.ones((b, nv), dtype=bool) if y0 is None or y_final is None else y_final != y0
    out: dict[str, np.ndarray] = {}
    for name in names:
        if name == "success":
            out["success"] = ok.copy()
            continue
        values = per_joint.get(name, np.full((b, nv), np.nan))
        values = np.where(ok[:, None], values, np.nan)
        out[name] = _aggregate(name, values, moving if name in STEP_METRICS else None)
        for j in range(nv):
            out[f"{name}[{j}]"] = values[:, j]
    return out


def _aggregate(name: str, values: np.ndarray, counted: np.ndarray | None) -> np.ndarray:
    """The largest over the joints (``counted``: only the joints with a step); NaN stays NaN."""
    if counted is not None:
        values = np.where(counted, values, -np.inf)
        nan = np.isnan(values).any(axis=1) | ~counted.any(axis=1)
        return np.where(nan, np.nan, values.max(axis=1))
    with np.errstate(invalid="ignore"):
        return np.asarray(np.max(values, axis=1))
