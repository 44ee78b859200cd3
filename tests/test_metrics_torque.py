"""Torque metrics: peak, RMS and the chattering index on signals with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pinarm.errors import ConfigurationError
from pinarm.metrics import chattering_index, peak_torque, rms_torque

FS = 1000.0  # sampling rate of the test signals [Hz]


def _time(duration: float) -> np.ndarray:
    return np.arange(round(duration * FS) + 1) / FS


def test_peak_and_rms_torque_of_an_offset_sine() -> None:
    """τ = c + A sin over whole periods has peak |c| + A and RMS sqrt(c² + A²/2)."""
    t = _time(2.0)
    tau = -1.5 + 2.0 * np.sin(2 * math.pi * 2.0 * t)
    assert float(peak_torque(t, tau)) == pytest.approx(3.5, rel=1e-12)
    assert float(rms_torque(t, tau)) == pytest.approx(math.sqrt(1.5**2 + 2.0**2 / 2), rel=1e-12)


def test_smooth_sine_below_the_cutoff_has_no_high_frequency_share() -> None:
    """A 2 Hz sine has total variation 4·A·f per second and ~0 power above 10 Hz.

    Over a window that is not a whole number of periods, the kink where the DFT's periodic
    extension joins the ends leaks a little power upwards (about 5e-7 here), hence the bound 1e-5.
    """
    t = _time(3.0)
    amplitude, f = 1.7, 2.0
    result = chattering_index(t, amplitude * np.sin(2 * math.pi * f * t + 0.3) + 4.0)
    assert float(result.high_frequency_share) < 1e-5
    t_whole = _time(2.0)
    whole = chattering_index(t_whole, amplitude * np.sin(2 * math.pi * f * t_whole))
    assert float(whole.total_variation_rate) == pytest.approx(4 * amplitude * f, rel=1e-9)


def test_sine_above_the_cutoff_has_all_its_power_above_it() -> None:
    """A 60 Hz sine on a slow ramp has a high-frequency share of ~1 with a 10 Hz cut-off."""
    t = _time(2.0)
    result = chattering_index(t, 3.0 * t + 0.2 * np.sin(2 * math.pi * 60.0 * t))
    assert float(result.high_frequency_share) == pytest.approx(1.0, abs=1e-6)


def test_share_of_a_slow_plus_fast_sine_is_the_fast_power_fraction() -> None:
    """For A cos(2π·1·t) + B cos(2π·50·t), the share above 10 Hz is B²/(A² + B²)."""
    t = _time(4.0)
    centered = t - t.mean()
    a, b = 2.0, 0.5
    tau = a * np.cos(2 * math.pi * centered) + b * np.cos(2 * math.pi * 50.0 * centered)
    share = float(chattering_index(t, tau, cutoff=10.0).high_frequency_share)
    assert share == pytest.approx(b**2 / (a**2 + b**2), rel=1e-3)


def test_square_wave_variation_and_share() -> None:
    """A ±A square wave of 5 Hz has variation 2·A per switch (10 per second) and share 1 − 8/π²."""
    t = _time(2.0)
    amplitude = 0.8
    tau = amplitude * np.sign(np.sin(2 * math.pi * 5.0 * t + 0.1))
    result = chattering_index(t, tau, cutoff=10.0)
    assert float(result.total_variation_rate) == pytest.approx(2 * amplitude * 10.0, rel=1e-12)
    assert float(result.high_frequency_share) == pytest.approx(1 - 8 / math.pi**2, abs=1e-2)
    assert result.cutoff == 10.0


def test_constant_and_zero_torques_do_not_chatter() -> None:
    """A constant or zero torque has zero total variation and zero high-frequency share."""
    t = _time(1.0)
    for tau in (np.full(t.size, 9.81), np.zeros(t.size)):
        result = chattering_index(t, tau)
        assert float(result.total_variation_rate) == 0.0
        assert float(result.high_frequency_share) == 0.0


def test_per_joint_chattering_and_window() -> None:
    """An (N, 2) torque gives per-joint arrays; an early burst of switching shows, after= drops it."""
    t = _time(2.0)
    smooth = np.sin(2 * math.pi * t)
    burst = np.where(t < 0.5, np.sign(np.sin(2 * math.pi * 100.0 * t + 0.1)), 0.0) + smooth
    full = chattering_index(t, np.column_stack([smooth, burst]))
    assert full.high_frequency_share.shape == (2,)
    assert full.high_frequency_share[1] > 0.3 > 1e-5 > full.high_frequency_share[0]
    assert full.total_variation_rate[1] > 10 * full.total_variation_rate[0]
    result = chattering_index(t, np.column_stack([smooth, burst]), after=0.5)
    np.testing.assert_allclose(result.total_variation_rate[1], result.total_variation_rate[0])
    np.testing.assert_allclose(result.high_frequency_share[1], result.high_frequency_share[0])
    assert result.as_dict()["after"] == 0.5


def test_nonuniform_sampling_raises() -> None:
    """Nonuniformly sampled torque raises a ConfigurationError that says how to resample."""
    t = np.sort(np.random.default_rng(0).uniform(0.0, 1.0, 100))
    with pytest.raises(ConfigurationError, match=r"uniformly sampled.*np\.interp"):
        chattering_index(t, np.sin(t))


@pytest.mark.parametrize("cutoff", [0.0, -1.0, 500.0, 800.0])
def test_cutoff_outside_zero_to_nyquist_raises(cutoff: float) -> None:
    """A cut-off at or beyond the Nyquist frequency, or not positive, raises a ConfigurationError."""
    t = _time(1.0)
    with pytest.raises(ConfigurationError, match="cutoff: must be in"):
        chattering_index(t, np.sin(t), cutoff=cutoff)


def test_too_short_window_raises() -> None:
    """A window of fewer than four samples raises a ConfigurationError."""
    t = _time(1.0)
    with pytest.raises(ConfigurationError, match="at least 4 are needed"):
        chattering_index(t, np.sin(t), after=0.998)
