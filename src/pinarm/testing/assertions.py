"""Assertions about an arm's model for a user's own pytest suite, in ``numpy.testing``'s style.

Each raises :class:`AssertionError` with a message that says which link or joint, which entry,
which configuration and by how much::

    from pinarm.testing import assert_dynamics_consistent, assert_same_dynamics
    def test_my_arm(pinarm_arm):
        assert_dynamics_consistent(pinarm_arm)

Joints are matched by name between two arms, so a URDF and its xacro, or a file and an edited
copy, compare even when their joints come in another order.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.check.dynamics import dynamics_checks, sample_states
from pinarm.check.inertial import inertial_checks
from pinarm.check.result import Check
from pinarm.check.source import read_facts
from pinarm.check.structure import structure_checks
from pinarm.errors import ConfigurationError

SAMPLES = 16
"""The default number of random states (uniform within the joint limits, seeded)."""


def _raise(header: str, found: Sequence[Check]) -> None:
    lines = [header, f"{len(found)} finding(s):"]
    for c in found:
        where = f" [{c.element}]" if c.element else ""
        size = ""
        if c.value is not None and c.threshold is not None:
            size = f" (value {c.value:.6g}, limit {c.threshold:.6g})"
        lines.append(f"  {c.status} {c.check}{where}{size}: {c.message}")
    raise AssertionError("\n".join(lines))


def assert_dynamics_consistent(
    arm: Arm, *, samples: int = SAMPLES, seed: int = 0, allow_warnings: bool = True
) -> None:
    """Assert that the arm's dynamics terms satisfy the rigid-body identities at random states:
    M symmetric positive definite, Ṁ − 2C skew-symmetric, RNEA(ABA(τ)) = τ, CRBA = RNEA's
    columns, g = ∂V/∂q, and a passive run's energy kept.

    Args:
        arm: the arm (as loaded: locked joints and mimic joints included).
        samples: random states within the limits.
        seed: their seed.
        allow_warnings: with ``False`` a warning (an ill-conditioned M, a slow energy drift)
            fails too.
    """
    found = [
        c
        for c in dynamics_checks(arm, sample_states(arm, samples, seed))
        if c.status == "fail" or (c.status == "warn" and not allow_warnings)
    ]
    if found:
        _raise(f"Dynamics of arm {arm.name!r} are not consistent", found)


def assert_inertias_plausible(arm: Arm, *, allow_warnings: bool = True) -> None:
    """Assert that every link's mass and inertia are plausible (positive definite, triangle
    inequality, density, against the link's geometry, centre of mass inside it) and that the
    joints' limits and axes are sound.

    Raises:
        AssertionError: a finding failed (or warned, with ``allow_warnings=False``).
        ConfigurationError: the arm has no URDF text to read the links from.
    """
    facts = read_facts(arm)
    if facts is None:
        raise ConfigurationError(
            f"arm {arm.name!r} was not loaded from a URDF: load it with pinarm.load_arm"
        )
    found = [
        c
        for c in [*structure_checks(facts), *inertial_checks(facts)]
        if c.status == "fail" or (c.status == "warn" and not allow_warnings)
    ]
    if found:
        _raise(f"Inertias of arm {arm.name!r} are not plausible", found)


def _states(arm: Arm, samples: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Joint positions (nv,) within the limits and velocities in ±1 rad/s."""
    rng = np.random.default_rng(seed)
    lo, hi = arm.tangent_limits()
    return [(rng.uniform(lo, hi), rng.uniform(-1, 1, arm.nv)) for _ in range(samples)]


def _compare(
    what: str,
    names: Sequence[str],
    x: np.ndarray,
    expected: np.ndarray,
    actual: np.ndarray,
    rtol: float,
    atol: float,
    labels: tuple[str, str],
) -> str | None:
    """A numpy.testing-style line for the worst entry outside ``atol + rtol |expected|``."""
    expected, actual = np.asarray(expected, float), np.asarray(actual, float)
    if expected.shape != actual.shape:
        return f"{what}: shape {actual.shape} ({labels[1]}) against {expected.shape} ({labels[0]})"
    excess = np.abs(actual - expected) - (atol + rtol * np.abs(expected))
    if not (excess > 0).any() and np.isfinite(actual).all():
        return None
    excess = np.where(np.isfinite(excess), excess, np.inf)
    k = np.unravel_index(int(np.argmax(excess)), excess.shape)
    entry = ", ".join(names[int(i)] for i in k)
    bad = int((excess > 0).sum())
    return (
        f"{what}[{entry}] at q = {np.round(x, 4).tolist()}: {labels[0]} {expected[k]:.9g}, "
        f"{labels[1]} {actual[k]:.9g} (difference {abs(actual[k] - expected[k]):.3g}; "
        f"rtol={rtol:g}, atol={atol:g}; {bad} of {excess.size} entries off)"
    )


def assert_same_dynamics(
    arm_a: Arm,
    arm_b: Arm,
    *,
    samples: int = SAMPLES,
    seed: int = 0,
    rtol: float = 1e-7,
    atol: float = 1e-9,
) -> None:
    """Assert that two arms have the same M(q), g(q) and h(q, v) with joints matched by name
    (a URDF against its xacro, a file against an edited copy).

    Args:
        arm_a, arm_b: the arms; their moving joints must have the same names.
        samples, seed: the random states, drawn within ``arm_a``'s limits.
        rtol, atol: as ``numpy.testing.assert_allclose``'s [kg·m², N·m].
    """
    if set(arm_a.joint_names) != set(arm_b.joint_names):
        only_a = sorted(set(arm_a.joint_names) - set(arm_b.joint_names))
        only_b = sorted(set(arm_b.joint_names) - set(arm_a.joint_names))
        raise AssertionError(
            f"Arms {arm_a.name!r} and {arm_b.name!r} have different joints: only in the first "
            f"{only_a}, only in the second {only_b}"
        )
    order = [arm_b.joint_names.index(n) for n in arm_a.joint_names]  # b's index of a's joint
    names = arm_a.joint_names
    problems = []
    for x, v in _states(arm_a, samples, seed):
        xb, vb = np.empty(arm_b.nv), np.empty(arm_b.nv)
        xb[order], vb[order] = x, v
        back = np.ix_(order, order)
        pairs = (
            ("M", arm_a.mass_matrix(x), arm_b.mass_matrix(xb)[back]),
            ("g", arm_a.gravity(x), arm_b.gravity(xb)[order]),
            ("h", arm_a.bias(x, v), arm_b.bias(xb, vb)[order]),
        )
        for what, ea, eb in pairs:
            line = _compare(what, names, x, ea, eb, rtol, atol, ("first", "second"))
            if line is not None:
                problems.append(line)
        if problems:
            break
    if problems:
        raise AssertionError(
            f"Arms {arm_a.name!r} and {arm_b.name!r} differ\n" + "\n".join(problems)
        )


MatrixOf = Callable[[np.ndarray], npt.ArrayLike]
VectorOf = Callable[[np.ndarray, np.ndarray], npt.ArrayLike]


def assert_matches_closed_form(
    arm: Arm,
    *,
    M: MatrixOf | None = None,
    h: VectorOf | None = None,
    g: MatrixOf | None = None,
    samples: int = SAMPLES,
    seed: int = 0,
    rtol: float = 1e-7,
    atol: float = 1e-9,
) -> None:
    """Assert that the arm's terms match a user's own equations at random states.

    Args:
        arm: the arm.
        M: ``M(q) -> (nv, nv)`` [kg·m²], of the joint positions q (nv,) from the neutral pose
            (:meth:`~pinarm.Arm.angles`).
        h: ``h(q, v) -> (nv,)`` = C(q, v) v + g(q) [N·m].
        g: ``g(q) -> (nv,)`` [N·m].
        samples, seed, rtol, atol: as :func:`assert_same_dynamics`'s.
    """
    if M is None and h is None and g is None:
        raise ConfigurationError("give at least one of M=, h= or g= (functions of q, or q and v)")
    names = arm.joint_names
    labels = ("closed form", "arm")
    for x, v in _states(arm, samples, seed):
        pairs = []
        if M is not None:
            pairs.append(("M", np.asarray(M(x), dtype=float), arm.mass_matrix(x)))
        if g is not None:
            pairs.append(("g", np.asarray(g(x), dtype=float), arm.gravity(x)))
        if h is not None:
            pairs.append(("h", np.asarray(h(x, v), dtype=float), arm.bias(x, v)))
        problems = [_compare(w, names, x, e, a, rtol, atol, labels) for w, e, a in pairs]
        found = [p for p in problems if p is not None]
        if found:
            raise AssertionError(
                f"Arm {arm.name!r} does not match the closed form\n" + "\n".join(found)
            )
