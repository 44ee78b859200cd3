"""Metrics of a run: step-response characteristics, tracking errors, torque effort and chattering.

- :func:`step_info`: rise time, settling time, overshoot, … of a step from y0 to y_final, with
  python-control's (and MATLAB's) definitions.
- :func:`rms_error`, :func:`max_error`, :func:`iae`, :func:`ise`, :func:`tracking_metrics`: an
  error signal e(t).
- :func:`peak_torque`, :func:`rms_torque`, :func:`chattering_index`: a torque τ(t).
- :func:`verdict`: a run's outcome in words (settled, limits hit, saturation, sampled stability).
- :func:`to_jsonable`: any of the results (or nested dicts of them) as JSON-ready values, NaN as
  ``None``.
"""

from pinarm.metrics.jsonable import to_jsonable
from pinarm.metrics.step import StepInfo, step_info
from pinarm.metrics.torque import ChatteringIndex, chattering_index, peak_torque, rms_torque
from pinarm.metrics.tracking import (
    TrackingMetrics,
    iae,
    ise,
    max_error,
    rms_error,
    tracking_metrics,
)
from pinarm.metrics.verdict import Verdict, verdict

__all__ = [
    "ChatteringIndex",
    "StepInfo",
    "TrackingMetrics",
    "Verdict",
    "chattering_index",
    "iae",
    "ise",
    "max_error",
    "peak_torque",
    "rms_error",
    "rms_torque",
    "step_info",
    "to_jsonable",
    "tracking_metrics",
    "verdict",
]
