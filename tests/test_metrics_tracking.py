"""Tracking metrics (RMS, max, IAE, ISE) against closed-form integrals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError
from pinarm.metrics import iae, ise, max_error, rms_error, tracking_metrics


def test_rms_of_a_sine_over_whole_periods_is_amplitude_over_root_two() -> None:
    """A·sin(2π f t) over three whole periods has RMS A/√2."""
    t = np.linspace(0.0, 3.0 / 1.5, 1201)
    e = 0.7 * np.sin(2 * math.pi * 1.5 * t)
    assert float(rms_error(t, e)) == pytest.approx(0.7 / math.sqrt(2.0), rel=1e-12)


def test_rms_is_time_weighted_on_nonuniform_samples() -> None:
    """On randomly spaced samples of A·sin, the RMS over whole periods is still A/√2 to O(h²)."""
    rng = np.random.default_rng(3)
    t = np.sort(np.concatenate([[0.0, 2.0], rng.uniform(0.0, 2.0, 20000)]))
    e = 1.3 * np.sin(2 * math.pi * t)
    assert float(rms_error(t, e)) == pytest.approx(1.3 / math.sqrt(2.0), rel=1e-5)


@pytest.mark.parametrize("a", [0.5, 2.0, 7.0])
def test_iae_and_ise_of_a_decaying_exponential(a: float) -> None:
    """For e = −e^(−at) on [0, T], IAE = (1 − e^(−aT))/a and ISE = (1 − e^(−2aT))/(2a).

    The trapezoid rule's relative error is about (2a h)²/12 < 2e-7 for these rates and h = 1e-4.
    """
    big_t = 3.0
    t = np.linspace(0.0, big_t, 30001)
    e = -np.exp(-a * t)
    assert float(iae(t, e)) == pytest.approx((1 - math.exp(-a * big_t)) / a, rel=1e-6)
    assert float(ise(t, e)) == pytest.approx((1 - math.exp(-2 * a * big_t)) / (2 * a), rel=1e-6)


def test_after_restricts_every_metric_to_the_late_window() -> None:
    """With after = 1, e = e^(−t) gives max e^(−1) and IAE e^(−1) − e^(−T), ignoring an early spike."""
    t = np.linspace(0.0, 4.0, 40001)
    e = np.exp(-t)
    e[100] = 50.0  # a spike at t = 0.01 s, inside the transient
    assert float(max_error(t, e, after=1.0)) == pytest.approx(math.exp(-1.0), rel=1e-12)
    assert float(max_error(t, e)) == 50.0
    assert float(iae(t, e, after=1.0)) == pytest.approx(math.exp(-1.0) - math.exp(-4.0), rel=1e-7)
    rms = math.sqrt((math.exp(-2.0) - math.exp(-8.0)) / 2.0 / 3.0)
    assert float(rms_error(t, e, after=1.0)) == pytest.approx(rms, rel=1e-7)


def test_per_joint_errors_give_per_joint_arrays() -> None:
    """An (N, 2) error gives arrays of shape (2,) equal to the single-column results."""
    t = np.linspace(0.0, 2.0, 401)
    e = np.column_stack([np.sin(math.pi * t), 0.1 * t])
    for metric in (rms_error, max_error, iae, ise):
        value = metric(t, e, 0.5)
        assert value.shape == (2,)
        columns = [float(metric(t, e[:, 0], 0.5)), float(metric(t, e[:, 1], 0.5))]
        np.testing.assert_allclose(value, columns, rtol=1e-14)
    assert float(max_error(t, e[:, 1])) == pytest.approx(0.2)


def test_tracking_metrics_bundles_the_four_metrics() -> None:
    """tracking_metrics holds the same RMS, max, IAE and ISE as the separate functions."""
    t = np.linspace(0.0, 1.0, 101)
    e = np.column_stack([t**2, -t])
    result = tracking_metrics(t, e, after=0.2)
    for field, metric in [("rms", rms_error), ("max", max_error), ("iae", iae), ("ise", ise)]:
        np.testing.assert_array_equal(getattr(result, field), metric(t, e, 0.2))
    assert result.as_dict()["max"] == pytest.approx([1.0, 1.0])
    assert result.after == 0.2


def test_after_past_the_end_raises() -> None:
    """A window that keeps too few samples raises a ConfigurationError saying so."""
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ConfigurationError, match="leaves 1 sample"):
        rms_error(t, t, after=1.0)
    with pytest.raises(ConfigurationError, match="leaves 0 sample"):
        max_error(t, t, after=2.0)
    assert float(max_error(t, t, after=1.0)) == 1.0


def test_bad_error_signals_raise() -> None:
    """A wrong length, NaN or a decreasing time vector raise PinarmErrors."""
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(ShapeError, match=r"e: expected shape \(5, 2\), got \(4, 2\)"):
        iae(t, np.zeros((4, 2)))
    with pytest.raises(NonFiniteError, match="e: holds NaN"):
        ise(t, [0.0, 1.0, math.nan, 0.0, 0.0])
    with pytest.raises(ConfigurationError, match="strictly increasing"):
        rms_error(t[::-1], np.zeros(5))
    with pytest.raises(NonFiniteError, match="after"):
        max_error(t, np.zeros(5), after=math.nan)


def test_window_and_order_messages_print_plain_numbers() -> None:
    """Error messages show times as plain numbers (1, 0.5), never as np.float64(...) reprs."""
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(
        ConfigurationError, match=r"after: 1 s leaves 1 sample\(s\) of t \(which ends at 1 s\)"
    ):
        rms_error(t, t, after=np.float64(1.0))
    with pytest.raises(ConfigurationError, match=r"t\[2\] = 0.5 <= t\[1\] = 0.5"):
        rms_error([0.0, 0.5, 0.5], [0.0, 0.0, 0.0])
