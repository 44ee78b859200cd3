"""References: analytic derivatives, boundary conditions, waypoints, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm import PickAndPlace, Quintic, Sinusoid, Step
from pinarm.errors import ConfigurationError, PinarmError, ShapeError

H = 1e-5


def _finite_difference(ref: pinarm.Reference, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of q_d and qd_d at t."""
    (qp, vp, _), (qm, vm, _) = ref(t + H), ref(t - H)
    return (qp - qm) / (2 * H), (vp - vm) / (2 * H)


SMOOTH = {
    "sinusoid": Sinusoid([0.4, 0.2], [0.5, 1.3], offset=[0.1, -0.2], phase=[0.3, 1.0]),
    "quintic": Quintic([0.0, 0.5], [1.0, -0.5], duration=2.0, t0=0.5),
    "pick_and_place": PickAndPlace([[0.0, 0.0], [0.8, 0.4], [-0.6, 0.9]], 1.5, 0.5),
}


@pytest.mark.parametrize("name", list(SMOOTH))
def test_derivatives_match_finite_differences(name: str) -> None:
    """The returned velocity and acceleration are the time derivatives of position and velocity."""
    ref = SMOOTH[name]
    for t in np.linspace(0.05, 5.95, 37):
        _, qd, qdd = ref(t)
        dq, dv = _finite_difference(ref, t)
        np.testing.assert_allclose(qd, dq, atol=1e-7, err_msg=f"t = {t}")
        np.testing.assert_allclose(qdd, dv, atol=1e-5, err_msg=f"t = {t}")


def test_sinusoid_formula() -> None:
    """A sinusoid is offset + A sin(2π f t + φ), per joint, with scalars broadcast."""
    ref = Sinusoid([0.5, 1.0], 2.0, offset=0.25, phase=0.1)
    t = 0.37
    expected = 0.25 + np.array([0.5, 1.0]) * np.sin(2 * np.pi * 2.0 * t + 0.1)
    np.testing.assert_allclose(ref(t)[0], expected, rtol=1e-14)
    assert ref.n == 2
    assert Sinusoid(0.5, 1.0, n=3).n == 3


def test_quintic_boundary_conditions() -> None:
    """A quintic starts and ends at its poses with zero velocity and acceleration, and holds outside."""
    start, goal = np.array([0.2, -1.0, 3.0]), np.array([1.2, 0.5, -1.0])
    ref = Quintic(start, goal, duration=1.5, t0=0.25)
    for t, pose in ((0.25, start), (1.75, goal), (-3.0, start), (10.0, goal)):
        q, qd, qdd = ref(t)
        np.testing.assert_allclose(q, pose, atol=1e-14)
        np.testing.assert_allclose(qd, 0.0, atol=1e-14)
        np.testing.assert_allclose(qdd, 0.0, atol=1e-14)
    for t in (0.25 + 1e-9, 1.75 - 1e-9):
        np.testing.assert_allclose(ref(t)[1], 0.0, atol=1e-6)
    np.testing.assert_allclose(ref(1.0)[0], (start + goal) / 2, atol=1e-14)
    peak_speed = 1.875 * (goal - start) / 1.5  # 15/8 Δ/T at the midpoint
    np.testing.assert_allclose(ref(1.0)[1], peak_speed, rtol=1e-12)


def test_pick_and_place_passes_through_its_poses() -> None:
    """Pick and place reaches pick, then place, then home, at rest, and dwells at each."""
    home, pick, place = [0.0, 0.1], [0.9, -0.4], [-0.7, 0.6]
    ref = PickAndPlace({"home": home, "pick": pick, "place": place}, move_time=2.0, dwell_time=1.0)
    np.testing.assert_allclose(ref.arrival_times, [2.0, 5.0, 8.0])
    assert ref.duration == 8.0
    assert ref.names == ("home", "pick", "place")
    for t_arrive, pose in zip(ref.arrival_times, (pick, place, home), strict=True):
        for t in (t_arrive, t_arrive + 0.5, t_arrive + 1.0 - 1e-9):
            q, qd, _qdd = ref(t)
            np.testing.assert_allclose(q, pose, atol=1e-12)
            np.testing.assert_allclose(qd, 0.0, atol=1e-6)
    np.testing.assert_allclose(ref(0.0)[0], home)
    np.testing.assert_allclose(ref(100.0)[0], home)
    np.testing.assert_allclose(ref.start, home)


def test_step_holds_initial_then_target() -> None:
    """A step holds its initial pose before t0 and its target after, with zero derivatives."""
    ref = Step([1.0, 2.0], t0=0.5, initial=[0.1, 0.2])
    np.testing.assert_array_equal(ref(0.49)[0], [0.1, 0.2])
    np.testing.assert_array_equal(ref(0.5)[0], [1.0, 2.0])
    assert not ref(3.0)[1].any() and not ref(3.0)[2].any()
    np.testing.assert_array_equal(ref.start, [0.1, 0.2])
    np.testing.assert_array_equal(Step([1.0, 2.0]).start, [0.0, 0.0])


def test_returned_arrays_are_read_only() -> None:
    """Arrays a reference may hand out again cannot be modified by the caller."""
    q, _, _ = Step([1.0, 2.0])(0.0)
    with pytest.raises(ValueError):
        q[0] = 5.0


@pytest.mark.parametrize(
    ("build", "error", "words"),
    [
        (lambda: Quintic([0, 0], [1, 1], duration=0.0), ConfigurationError, "duration"),
        (lambda: Quintic([0, 0], [1, 1, 1], duration=1.0), ShapeError, "goal"),
        (lambda: Sinusoid([1, 1], -1.0), ConfigurationError, "frequency"),
        (lambda: Sinusoid([1, np.nan], 1.0), ConfigurationError, "amplitude"),
        (lambda: Step([[1.0, 2.0]]), ShapeError, "target"),
        (lambda: PickAndPlace([[0.0, 0.0]], 1.0, 1.0), ConfigurationError, "poses"),
        (lambda: PickAndPlace([[0, 0], [1, 1]], 1.0, -1.0), ConfigurationError, "dwell_time"),
        (lambda: PickAndPlace([[0, 0], [1, 1]], 0.0, 1.0), ConfigurationError, "move_time"),
    ],
)
def test_bad_input_raises(build: object, error: type[PinarmError], words: str) -> None:
    """Every bad reference parameter raises the matching PinarmError naming the parameter."""
    with pytest.raises(error, match=words):
        build()  # type: ignore[operator]
