"""The Arm's methods check their inputs (wrong sizes and non-finite values raise a PinarmError),
and its chart maps configurations and joint coordinates both ways."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pinarm
from pinarm import ConfigurationError, FrameNotFound, NonFiniteError, ShapeError
from pinarm.arm import default_urdf


@pytest.fixture(scope="module")
def arm() -> pinarm.Arm:
    """The paper's arm."""
    return pinarm.load_arm()


# method name -> the names of its vector arguments (q has nq entries, the others nv)
METHODS: dict[str, tuple[str, ...]] = {
    "mass_matrix": ("q",),
    "bias": ("q", "v"),
    "gravity": ("q",),
    "coriolis_matrix": ("q", "v"),
    "inverse_dynamics": ("q", "v", "a"),
    "forward_dynamics": ("q", "v", "tau"),
    "kinetic_energy": ("q", "v"),
    "potential_energy": ("q",),
    "end_effector_position": ("q",),
}
CASES = [(m, i) for m, names in METHODS.items() for i in range(len(names))]


def call(arm: pinarm.Arm, method: str, replace: int, value: Any) -> Any:
    """Call ``method`` with valid arguments except argument ``replace``, which is ``value``."""
    args: list[Any] = [np.full(arm.nq if n == "q" else arm.nv, 0.1) for n in METHODS[method]]
    args[replace] = value
    fn: Callable[..., Any] = getattr(arm, method)
    return fn(*args)


@pytest.mark.parametrize(("method", "index"), CASES)
def test_wrong_length_names_the_expected_shape(arm: pinarm.Arm, method: str, index: int) -> None:
    """A vector of the wrong length raises ShapeError naming the argument and its expected shape."""
    name = METHODS[method][index]
    with pytest.raises(ShapeError) as info:
        call(arm, method, index, np.zeros(3))
    assert str(info.value) == f"{name}: expected shape (2,), got (3,)"
    assert (info.value.name, info.value.expected, info.value.got) == (name, (2,), (3,))


@pytest.mark.parametrize(("method", "index"), CASES)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_names_the_argument(
    arm: pinarm.Arm, method: str, index: int, bad: float
) -> None:
    """A NaN or infinite entry raises NonFiniteError naming the argument."""
    with pytest.raises(NonFiniteError, match=f"^{METHODS[method][index]}: holds NaN or infinity"):
        call(arm, method, index, np.array([0.0, bad]))


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([[0.0, 0.0]], r"q: expected shape \(2,\), got \(1, 2\)"),
        (0.5, r"q: expected shape \(2,\), got \(\)"),
        (["a", "b"], r"q: expected shape \(2,\) of numbers, got \['a', 'b'\]"),
        (np.array([1j, 0]), r"q: expected shape \(2,\) of real numbers, got complex values"),
    ],
)
def test_not_a_vector_of_numbers(arm: pinarm.Arm, value: Any, message: str) -> None:
    """A matrix, a scalar, text or complex numbers where q belongs raise ShapeError saying so."""
    with pytest.raises(ShapeError, match=message):
        arm.mass_matrix(value)


def test_lists_and_other_dtypes_are_accepted(arm: pinarm.Arm) -> None:
    """A list, an int array or a float32 array gives the same result as the float64 array."""
    expected = arm.mass_matrix(np.array([0.0, 1.0]))
    for q in ([0, 1], np.array([0, 1]), np.array([0, 1], dtype=np.float32)):
        np.testing.assert_array_equal(arm.mass_matrix(q), expected)


def test_overflowing_finite_input_is_accepted(arm: pinarm.Arm) -> None:
    """Huge but finite entries (whose sum overflows) are not mistaken for infinity."""
    assert np.isfinite(arm.gravity(np.array([1.5e308, 1.5e308]))).all()


def test_results_are_fresh_arrays(arm: pinarm.Arm) -> None:
    """A returned array is not changed by later calls (it does not alias Pinocchio's data)."""
    q1, q2 = np.array([0.1, 0.2]), np.array([1.0, -1.0])
    v, t = np.array([0.3, -0.4]), np.array([1.0, 2.0])
    calls = [
        lambda q: arm.mass_matrix(q),
        lambda q: arm.bias(q, v),
        lambda q: arm.gravity(q),
        lambda q: arm.coriolis_matrix(q, v),
        lambda q: arm.inverse_dynamics(q, v, t),
        lambda q: arm.forward_dynamics(q, v, t),
        lambda q: arm.end_effector_position(q),
    ]
    for fn in calls:
        first = fn(q1)
        kept = first.copy()
        assert not np.array_equal(fn(q2), kept)
        np.testing.assert_array_equal(first, kept)


def test_mass_matrix_exactly_symmetric() -> None:
    """``mass_matrix`` is exactly symmetric on UR5 and Panda (Pinocchio fills the lower triangle)."""
    rng = np.random.default_rng(5)
    for name in ("ur5", "panda"):
        arm = pinarm.load_arm(name)
        for _ in range(10):
            M = arm.mass_matrix(arm.random_configuration(rng))
            np.testing.assert_array_equal(M, M.T)


def test_unknown_frame_lists_the_frames(arm: pinarm.Arm) -> None:
    """An unknown frame raises FrameNotFound listing the frames that exist."""
    with pytest.raises(FrameNotFound) as info:
        arm.frame_position(arm.neutral(), "gripper")
    assert "'gripper'" in str(info.value)
    for frame in ("link1", "link2", "ee"):
        assert frame in str(info.value)


@pytest.mark.parametrize("mass", [-1.0, float("nan")])
def test_bad_payload(arm: pinarm.Arm, mass: float) -> None:
    """A negative or NaN payload mass raises ConfigurationError."""
    with pytest.raises(ConfigurationError, match="payload mass must be a finite number >= 0 kg"):
        arm.with_payload(mass)


def test_bad_mass_scale(arm: pinarm.Arm) -> None:
    """A mass scale of the wrong length or negative raises a PinarmError naming ``scale``."""
    with pytest.raises(ShapeError, match=r"scale: expected shape \(2,\)"):
        arm.with_scaled_masses([1.0, 1.0, 1.0])
    with pytest.raises(ConfigurationError, match="scale: every entry must be >= 0"):
        arm.with_scaled_masses(-1.0)


def test_a_repeated_frame_name_resolves_to_the_body_frame() -> None:
    """Where a link and a joint share a name (Z1's gripperStator), the name means the link."""
    import pinocchio as pin

    arm = pinarm.load_arm("z1")
    names = [f.name for f in arm.model.frames]
    assert names.count("gripperStator") == 2
    frame = arm.model.frames[arm.frame_id("gripperStator")]
    assert frame.type == pin.FrameType.BODY


def test_link_masses_follow_payload_and_scaling() -> None:
    """link_masses lists the payload and the scaled masses, and always sums to total_mass."""
    arm = pinarm.load_arm()
    heavy = arm.with_payload(1.5).with_payload(0.5)
    assert heavy.link_masses["payload at ee"] == 2.0
    scaled = arm.with_scaled_masses([2.0, 0.5])
    assert scaled.link_masses["link1"] == 1.0 and scaled.link_masses["link2"] == 0.25
    for a in (arm, heavy, scaled, scaled.with_payload(0.3)):
        assert sum(a.link_masses.values()) == pytest.approx(a.total_mass, abs=1e-12)


def test_scale_of_the_wrong_type_is_a_clear_error() -> None:
    """A mapping given as scale is refused with a message naming the parameter."""
    with pytest.raises(ConfigurationError, match="scale: expected a number or one number per"):
        pinarm.load_arm().with_scaled_masses({"link1": 2.0})  # type: ignore[arg-type]


def test_frame_must_be_a_name() -> None:
    """frame_position takes frame names; an index is refused with the list of names."""
    arm = pinarm.load_arm()
    with pytest.raises(ConfigurationError, match="expected a frame name"):
        arm.frame_position([0.0, 0.0], 3)  # type: ignore[arg-type]


def test_package_dirs_may_be_one_folder(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A single folder given as package_dirs is one folder, not a sequence of characters."""
    arm = pinarm.load_arm("ur5", package_dirs=str(tmp_path))
    assert arm.nv == 6


def _variant_of_the_paper_arm(tmp_path: Path, old: str, new: str) -> pinarm.Arm:
    """The paper's arm with ``old`` replaced by ``new`` in its URDF."""
    path = tmp_path / "two_link_variant.urdf"
    path.write_text(default_urdf().read_text().replace(old, new))
    return pinarm.load_arm(path)


def test_the_chart_of_continuous_joints(tmp_path: Path) -> None:
    """For continuous joints (nq = 4, nv = 2) configuration() gives (cos θ, sin θ) pairs, angles()
    inverts it, and joint_error() wraps the difference to (−π, π]."""
    arm = _variant_of_the_paper_arm(tmp_path, 'type="revolute"', 'type="continuous"')
    assert (arm.nq, arm.nv) == (4, 2)
    a = np.array([0.3, -2.0])
    q = arm.configuration(a)
    np.testing.assert_allclose(q, [np.cos(0.3), np.sin(0.3), np.cos(-2.0), np.sin(-2.0)])
    np.testing.assert_allclose(arm.angles(q), a, atol=1e-12)
    near_pi = arm.configuration([np.pi - 0.1, 0.0])
    np.testing.assert_allclose(arm.joint_error(near_pi, [-np.pi + 0.1, 0.0]), [-0.2, 0.0])
    np.testing.assert_allclose(arm.joint_error(near_pi, near_pi), [0.0, 0.0], atol=1e-12)


def test_joint_error_of_stacked_rows_is_the_error_of_each_row(tmp_path: Path) -> None:
    """joint_error() of (N, nq) configurations and (N, nv) references equals the row-by-row errors,
    for continuous (nq ≠ nv) and revolute (nq = nv) joints alike."""
    rng = np.random.default_rng(1)
    for arm in (
        _variant_of_the_paper_arm(tmp_path, 'type="revolute"', 'type="continuous"'),
        pinarm.load_arm(),
    ):
        q = np.array([arm.random_configuration(rng) for _ in range(5)])
        q_d = rng.uniform(-np.pi, np.pi, (5, arm.nv))
        rows = [arm.joint_error(qi, qdi) for qi, qdi in zip(q, q_d, strict=True)]
        np.testing.assert_allclose(arm.joint_error(q, q_d), rows, atol=1e-12)
        assert arm.joint_error(q[:0], q_d[:0]).shape == (0, arm.nv)


def test_tangent_limits_are_the_urdf_limits_clipped_to_pi(tmp_path: Path) -> None:
    """tangent_limits() are the URDF's joint limits within [−π, π], and [−π, π] without limits."""
    limited = _variant_of_the_paper_arm(
        tmp_path, 'lower="-3.141592653589793" upper=', 'lower="-1.0" upper='
    )
    lo, hi = limited.tangent_limits()
    np.testing.assert_array_equal(lo, [-1.0, -1.0])
    np.testing.assert_array_equal(hi, [np.pi, np.pi])
    free = _variant_of_the_paper_arm(tmp_path, 'type="revolute"', 'type="continuous"')
    lo, hi = free.tangent_limits()
    np.testing.assert_array_equal(lo, [-np.pi, -np.pi])
    np.testing.assert_array_equal(hi, [np.pi, np.pi])
