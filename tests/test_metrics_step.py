"""pinarm.metrics.step_info against python-control's step_info and analytic second-order responses."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

import pinarm
from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError
from pinarm.metrics import StepInfo, step_info

T = np.linspace(0.0, 25.0, 2501)

# Unit-DC-gain systems: under- and overdamped second order, first order, non-minimum phase, third order.
UNIT_GAIN_SYSTEMS = {
    "zeta=0.15": control.tf([4.0], [1.0, 0.6, 4.0]),
    "zeta=0.5": control.tf([4.0], [1.0, 2.0, 4.0]),
    "zeta=0.8": control.tf([9.0], [1.0, 4.8, 9.0]),
    "zeta=1": control.tf([1.0], [1.0, 2.0, 1.0]),
    "zeta=2.5": control.tf([1.0], [1.0, 5.0, 1.0]),
    "first order": control.tf([2.0], [1.0, 2.0]),
    "non-minimum phase": control.tf([-1.0, 1.0], [1.0, 1.0, 1.0]),
    "third order": control.tf([6.0], [1.0, 3.0, 5.0, 6.0]),
}


def _response(name: str) -> tuple[np.ndarray, np.ndarray]:
    t, y = control.step_response(UNIT_GAIN_SYSTEMS[name], T)
    return np.asarray(t), np.asarray(y)


def _assert_matches(info: StepInfo, ref: dict[str, float], step: float, y0: float) -> None:
    """Compare a StepInfo with python-control's dict computed on (y − y0) / step.

    python-control's ``Peak`` is max |signal it was given|, so pinarm's peak is mapped the same way.
    """
    assert info.rise_time == pytest.approx(ref["RiseTime"], rel=1e-12)
    assert info.settling_time == pytest.approx(ref["SettlingTime"], rel=1e-12)
    assert info.peak_time == pytest.approx(ref["PeakTime"], rel=1e-12)
    assert info.overshoot == pytest.approx(ref["Overshoot"], rel=1e-9, abs=1e-12)
    assert info.undershoot == pytest.approx(ref["Undershoot"], rel=1e-9, abs=1e-12)
    assert abs(info.peak - y0) / abs(step) == pytest.approx(ref["Peak"], rel=1e-12)


@pytest.mark.parametrize("name", sorted(UNIT_GAIN_SYSTEMS))
def test_matches_python_control_for_a_unit_step_from_zero(name: str) -> None:
    """Stepped from 0 to 1, every field equals python-control's step_info on the same samples."""
    t, y = _response(name)
    _assert_matches(step_info(t, y, 0.0, 1.0), control.step_info(y, T=t, yfinal=1.0), 1.0, 0.0)


def test_matches_python_control_for_a_non_unit_final_value() -> None:
    """With y_final = DC gain 2.5 and y0 = 0, the fields equal python-control's with yfinal=2.5."""
    sys = control.tf([5.0], [1.0, 1.0, 2.0])
    t, y = control.step_response(sys, T)
    ref = control.step_info(y, T=t, yfinal=2.5)
    assert ref["Overshoot"] > 10.0
    _assert_matches(step_info(t, y, 0.0, 2.5), ref, 1.0, 0.0)


@pytest.mark.parametrize("name", ["zeta=0.15", "zeta=0.8", "zeta=2.5", "non-minimum phase"])
def test_matches_python_control_for_a_negative_step_from_zero(name: str) -> None:
    """A negative step (0 → −2) gives python-control's figures on the same negative signal."""
    t, y = _response(name)
    ref = control.step_info(-2.0 * y, T=t, yfinal=-2.0)
    info = step_info(t, -2.0 * y, 0.0, -2.0)
    _assert_matches(info, ref, 1.0, 0.0)
    assert info.peak < 0


@pytest.mark.parametrize("name", ["zeta=0.15", "zeta=0.5", "zeta=1", "non-minimum phase"])
@pytest.mark.parametrize(("y0", "y_final"), [(0.3, 2.0), (1.0, -0.5), (-2.0, -3.5)])
def test_shifted_and_scaled_step_matches_python_control_on_the_normalized_signal(
    name: str, y0: float, y_final: float
) -> None:
    """A step y0 → y_final on a shifted time axis equals python-control on (y − y0)/(y_final − y0)."""
    t, yn = _response(name)
    t = t + 3.0
    y = y0 + (y_final - y0) * yn
    normalized = (y - y0) / (y_final - y0)
    ref = control.step_info(normalized, T=t, yfinal=1.0)
    _assert_matches(step_info(t, y, y0, y_final), ref, y_final - y0, y0)


@pytest.mark.parametrize(
    ("name", "y_final"), [("zeta=0.5", 0.8), ("zeta=2.5", 1.25), ("zeta=1", -1.0)]
)
def test_steady_state_error_has_the_sign_of_e(name: str, y_final: float) -> None:
    """steady_state_error = y[-1] − y_final, the sign of e = q − q_d: positive past the target.

    python-control's ``SteadyStateValue`` (no ``yfinal`` given) is the response's last value, so
    the expected error is that minus the target, computed without pinarm.
    """
    t, y = _response(name)
    expected = control.step_info(y, T=t)["SteadyStateValue"] - y_final
    info = step_info(t, y, 0.0, y_final)
    assert isinstance(info, StepInfo)
    assert info.steady_state_error == pytest.approx(expected, rel=1e-12)
    assert np.sign(info.steady_state_error) == np.sign(y[-1] - y_final)


def test_per_joint_response_gives_one_step_info_per_column() -> None:
    """An (N, 2) response with per-joint y0 and y_final gives the two single-joint results."""
    t, a = _response("zeta=0.15")
    _, b = _response("zeta=2.5")
    y = np.column_stack([0.5 + 1.5 * a, -1.0 * b])
    infos = step_info(t, y, [0.5, 0.0], [2.0, -1.0])
    assert isinstance(infos, tuple)
    assert infos == (step_info(t, y[:, 0], 0.5, 2.0), step_info(t, y[:, 1], 0.0, -1.0))
    assert infos[0].overshoot == pytest.approx(control.step_info(a, T=t, yfinal=1.0)["Overshoot"])


def _second_order(zeta: float, wn: float, t: np.ndarray | float) -> np.ndarray:
    """The exact unit step response of wn² / (s² + 2 ζ wn s + wn²), 0 < ζ < 1."""
    wd = wn * math.sqrt(1.0 - zeta**2)
    decay = np.exp(-zeta * wn * np.asarray(t))
    return np.asarray(
        1.0 - decay * (np.cos(wd * t) + zeta / math.sqrt(1.0 - zeta**2) * np.sin(wd * t))
    )


def _last_band_exit(zeta: float, wn: float, band: float) -> float:
    """Time the analytic response leaves the band for the last time, from its envelope and roots.

    The error's extrema are at t_k = kπ/ωd with |e(t_k)| = exp(−ζ ωn t_k); after the last extremum
    above the band, |e| falls monotonically to its next zero, where brentq finds the band's edge.
    """
    wd = wn * math.sqrt(1.0 - zeta**2)
    k = math.floor(-math.log(band) / (zeta * wn) * wd / math.pi)
    t_k = k * math.pi / wd
    t_zero = t_k + (math.pi / 2 + math.atan(zeta / math.sqrt(1 - zeta**2))) / wd
    return float(brentq(lambda s: abs(_second_order(zeta, wn, s) - 1.0) - band, t_k, t_zero))


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.6])
def test_analytic_underdamped_second_order(zeta: float) -> None:
    """For the exact ζ < 1 response, overshoot is e^(−ζπ/√(1−ζ²)), peak at π/ωd, 2 % exit within a sample."""
    wn, dt = 2.0, 1e-4
    t = np.arange(0.0, 8.0 / (zeta * wn), dt) + 0.3 * dt
    info = step_info(t, _second_order(zeta, wn, t), 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert info.overshoot == pytest.approx(
        100.0 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), abs=1e-5
    )
    assert abs(info.peak_time - math.pi / (wn * math.sqrt(1 - zeta**2))) <= dt / 2
    exit_time = _last_band_exit(zeta, wn, 0.02)
    assert exit_time < info.settling_time <= exit_time + dt
    r10 = brentq(lambda s: _second_order(zeta, wn, s) - 0.1, 0.0, info.peak_time)
    r90 = brentq(lambda s: _second_order(zeta, wn, s) - 0.9, 0.0, info.peak_time)
    assert abs(info.rise_time - (r90 - r10)) < dt
    assert info.undershoot == 0.0


def test_analytic_critically_damped_second_order() -> None:
    """For 1 − e^(−ωt)(1 + ωt), overshoot is 0 and rise and 2 % settling times are the roots' within a sample."""
    w, dt = 3.0, 1e-4
    t = np.arange(0.0, 5.0, dt)

    def y(s: float | np.ndarray) -> np.ndarray:
        return np.asarray(1.0 - np.exp(-w * s) * (1.0 + w * s))

    info = step_info(t, y(t), 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert info.overshoot == 0.0
    settle = brentq(lambda s: 1.0 - y(s) - 0.02, 0.0, 5.0)
    assert settle < info.settling_time <= settle + dt
    rise = brentq(lambda s: y(s) - 0.9, 0.0, 5.0) - brentq(lambda s: y(s) - 0.1, 0.0, 5.0)
    assert abs(info.rise_time - rise) < dt


def test_settling_band_is_relative_to_the_step_size() -> None:
    """A 5 % band around y_final, for a step from y0 = 10 to 12, is ±0.1 in y's units."""
    t = np.arange(6.0)
    y = np.array([10.0, 12.5, 11.85, 12.11, 12.09, 11.95])
    info = step_info(t, y, 10.0, 12.0, settling_band=0.05)
    assert isinstance(info, StepInfo)
    assert info.settling_time == 4.0
    assert info.overshoot == pytest.approx(25.0)
    assert info.steady_state_error == pytest.approx(-0.05)  # ends at 11.95, short of 12: e < 0


def test_sample_on_the_band_edge_counts_as_outside() -> None:
    """A sample exactly on the band's edge is outside it, as in python-control."""
    t = np.arange(5.0)
    y = np.array([0.0, 0.5, 1.25, 1.0, 1.0])
    info = step_info(t, y, 0.0, 1.0, settling_band=0.25)
    ref = control.step_info(y, T=t, yfinal=1.0, SettlingTimeThreshold=0.25)
    assert isinstance(info, StepInfo)
    assert info.settling_time == ref["SettlingTime"] == 3.0


def test_never_settling_response_gives_nan() -> None:
    """An undamped oscillation that ends outside the band has a NaN settling time."""
    t = np.linspace(0.0, 20.0, 2001)
    y = 1.0 - np.cos(t)
    info = step_info(t, y, 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert math.isnan(info.settling_time)
    assert math.isnan(control.step_info(y, T=t, yfinal=1.0)["SettlingTime"])
    assert info.overshoot == pytest.approx(100.0, rel=1e-4)


def test_response_that_never_reaches_ninety_percent_has_nan_rise_and_settling_time() -> None:
    """A ramp that stops at 50 % of the step has NaN rise and settling times and a −50 % error."""
    t = np.linspace(0.0, 5.0, 51)
    info = step_info(t, t / 10.0, 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert math.isnan(info.rise_time)
    assert math.isnan(info.settling_time)
    assert info.steady_state_error == pytest.approx(-0.5)  # y[-1] − y_final = 0.5 − 1


def test_response_already_settled_is_settled_at_the_first_sample() -> None:
    """A response inside the band from the start settles at t[0], as in python-control."""
    t = np.linspace(2.0, 4.0, 21)
    y = np.full(t.size, 1.01)
    info = step_info(t, y, 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert info.settling_time == control.step_info(y, T=t, yfinal=1.0)["SettlingTime"] == 2.0


def test_zero_step_raises() -> None:
    """A step of size zero raises a ConfigurationError that names the joint."""
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ConfigurationError, match="y0 and y_final are equal"):
        step_info(t, np.ones(11), 1.0, 1.0)
    with pytest.raises(ConfigurationError, match="joint 1"):
        step_info(t, np.ones((11, 2)), [0.0, 1.0], [1.0, 1.0])


@pytest.mark.parametrize(
    ("t", "y", "y0", "y_final", "error", "message"),
    [
        ([0.0, 1.0, 1.0], [0.0, 1.0, 1.0], 0.0, 1.0, ConfigurationError, "strictly increasing"),
        (
            [0.0, 1.0, 2.0],
            [0.0, 1.0],
            0.0,
            1.0,
            ShapeError,
            r"y: expected shape \(3,\), got \(2,\)",
        ),
        ([0.0, 1.0], [0.0, math.nan], 0.0, 1.0, NonFiniteError, "y: holds NaN"),
        ([0.0, math.inf], [0.0, 1.0], 0.0, 1.0, NonFiniteError, "t: holds NaN"),
        ([[0.0, 1.0]], [0.0, 1.0], 0.0, 1.0, ShapeError, "t: expected shape"),
        ([0.0], [0.0], 0.0, 1.0, ConfigurationError, "at least 2 samples"),
        (
            [0.0, 1.0],
            [[0.0, 0], [1, 1]],
            [0.0, 0, 0],
            1.0,
            ShapeError,
            r"y0: expected shape \(2,\)",
        ),
        ([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], 1.0, ShapeError, r"y0: expected shape \(\)"),
        ([0.0, 1.0], [0.0, 1.0], 0.0, math.nan, NonFiniteError, "y_final"),
        ([0.0, 1.0], np.zeros((2, 1, 1)), 0.0, 1.0, ShapeError, "y: expected shape"),
    ],
)
def test_bad_inputs_raise(
    t: object, y: object, y0: object, y_final: object, error: type, message: str
) -> None:
    """Malformed times, responses or step ends raise the matching PinarmError with a clear message."""
    with pytest.raises(error, match=message):
        step_info(t, y, y0, y_final)  # type: ignore[arg-type]


@pytest.mark.parametrize("band", [0.0, 1.0, -0.02])
def test_bad_settling_band_raises(band: float) -> None:
    """A settling band outside (0, 1) raises a ConfigurationError."""
    with pytest.raises(ConfigurationError, match="settling_band"):
        step_info([0.0, 1.0], [0.0, 1.0], 0.0, 1.0, settling_band=band)


def test_bad_rise_limits_raise() -> None:
    """Rise limits that are not 0 <= lower < upper <= 1 raise a ConfigurationError."""
    with pytest.raises(ConfigurationError, match="rise_limits"):
        step_info([0.0, 1.0], [0.0, 1.0], 0.0, 1.0, rise_limits=(0.9, 0.1))


def test_steady_state_error_is_the_last_sample_of_the_simulators_e(paper_arm: pinarm.Arm) -> None:
    """On a run of the paper's arm, steady_state_error equals SimulationResult.e[-1] = q − q_d.

    A PD without gravity compensation sags below a raised target, so the error is nonzero (and
    negative on joint 1: gravity pulls the arm down, short of the target).
    """
    target = np.array([0.6, 0.3])
    run = pinarm.simulate(paper_arm, pinarm.PID(40.0, 0.0, 10.0), pinarm.Step(target), 3.0)
    infos = step_info(run.t, run.q, run.q[0], target)
    assert isinstance(infos, tuple)
    got = np.array([info.steady_state_error for info in infos])
    np.testing.assert_allclose(got, run.e[-1], rtol=1e-12, atol=1e-15)
    assert got[0] < -1e-3
