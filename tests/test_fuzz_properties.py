"""Property-based fuzzing of :func:`pinarm.load_arm` (through its parser) and of
:func:`pinarm.simulate`'s arguments: any input ends in a correct result or a PinarmError.

A few hundred examples run by default; ``pytest -m fuzz`` runs the long versions. A case that
crashed the process (a C++ abort) would stop the run; the deep-chain crash is covered in child
processes by ``tests/hostile``.
"""

from __future__ import annotations

import math
import warnings
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pinarm
from pinarm.arm import arm_from_document, parse_urdf

QUICK = settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
LONG = settings(max_examples=5000, deadline=None, suppress_health_check=list(HealthCheck))
LONG_SIM = settings(max_examples=2000, deadline=None, suppress_health_check=list(HealthCheck))

HOSTILE_NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(["", "abc", "1 2", "1e308", "-1e308", "1e-320", "0x10", "1_0", "١", "+inf"]),
    st.integers(min_value=-(10**400), max_value=10**400),
)
NAMES = st.one_of(
    st.text(min_size=1, max_size=30).filter(lambda s: "\x00" not in s),
    st.sampled_from(["universe", "root_joint", "link1", "joint1", "base", "tool", " ", "a b"]),
)


def _xml_text(s: str) -> str:
    """``s`` as XML 1.0 allows it in an attribute (control characters dropped)."""
    return "".join(c for c in s if c in "\t\n\r" or (" " <= c <= "\ud7ff") or c >= "\ue000")


@st.composite
def urdfs(draw: st.DrawFn) -> str:
    """A small arm with fuzzed names, numbers and joint types."""
    n = draw(st.integers(min_value=1, max_value=4))
    links = [draw(NAMES) for _ in range(n + 1)]
    parts = ['<robot name="fuzz">']
    for name in links:
        mass, inertia = draw(HOSTILE_NUMBERS), draw(HOSTILE_NUMBERS)
        inertial = draw(st.booleans())
        body = (
            f'<inertial><mass value="{mass}"/><origin xyz="{draw(HOSTILE_NUMBERS)} 0 0"/>'
            f'<inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/>'
            "</inertial>"
            if inertial
            else ""
        )
        parts.append(f"<link name={quoteattr(_xml_text(name))}>{body}</link>")
    for i in range(n):
        kind = draw(
            st.sampled_from(["revolute", "continuous", "prismatic", "fixed", "planar", "x"])
        )
        parent = (
            links[draw(st.integers(min_value=0, max_value=n))] if draw(st.booleans()) else links[i]
        )
        lo, hi = draw(HOSTILE_NUMBERS), draw(HOSTILE_NUMBERS)
        parts.append(
            f"<joint name={quoteattr(_xml_text(draw(NAMES)))} type={quoteattr(kind)}>"
            f"<parent link={quoteattr(_xml_text(parent))}/>"
            f"<child link={quoteattr(_xml_text(links[i + 1]))}/>"
            f'<axis xyz="0 0 {draw(HOSTILE_NUMBERS)}"/>'
            f'<limit lower="{lo}" upper="{hi}" effort="10" velocity="1"/></joint>'
        )
    parts.append("</robot>")
    return "\n".join(parts)


def _check_load(text: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pinarm.PinarmWarning)
        warnings.simplefilter("error", RuntimeWarning)  # no numpy overflow warning may leak
        try:
            arm = arm_from_document(parse_urdf(text))
        except pinarm.PinarmError as err:
            assert "\n" not in str(err)
            return
    # loaded: the model is the URDF's (mass kept) and its dynamics are finite and symmetric
    assert arm.total_mass == pytest.approx(sum(arm.link_masses.values()), rel=1e-9)
    M = arm.mass_matrix(arm.neutral())
    assert np.isfinite(M).all() and np.allclose(np.triu(M), np.tril(M).T)


@QUICK
@given(urdfs())
def test_fuzzed_urdf_loads_correctly_or_raises_a_pinarm_error(text: str) -> None:
    _check_load(text)


@pytest.mark.fuzz
@LONG
@given(urdfs())
def test_fuzzed_urdf_long(text: str) -> None:
    _check_load(text)


TIMES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e308, 1e-320, 5e-324, -1.0, 0.0, 1e-3, 0.02]),
    st.integers(min_value=-5, max_value=10**30),
    st.none(),
)
VECTORS = st.one_of(
    st.none(),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=3),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(["urdf", "x", [1e308, 1e308], [[1.0, 2.0]]]),
)


def _check_simulate(duration, dt, control_dt, integrator, torque_limit, q0, v0) -> None:  # type: ignore[no-untyped-def]
    arm = pinarm.load_arm()
    step = 1e-3 if dt is None else dt  # simulate's default dt when none is given
    steps = (
        duration / step
        if isinstance(duration, (int, float)) and isinstance(step, (int, float)) and step
        else 0
    )
    if isinstance(steps, float) and math.isfinite(steps) and 50 < steps < 5e7:
        duration = 50 * step  # a legitimate but long run: keep the example quick
    kwargs = {"dt": dt} if dt is not None else {}
    pid = pinarm.PID(kp=50.0, kd=10.0, ki=1.0)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)  # no numpy overflow warning may leak
            result = pinarm.simulate(
                arm, pid, pinarm.Step([0.5, 0.2]), duration, q0=q0, v0=v0,
                integrator=integrator, control_dt=control_dt, torque_limit=torque_limit, **kwargs,
            )  # fmt: skip
    except pinarm.PinarmError as err:
        assert "\n" not in str(err)
        return
    n = result.n_samples
    assert result.q.shape == (n, 2)
    assert np.isfinite(result.q).all() and np.isfinite(result.tau).all()
    assert result.success or "t = " in result.message


SIM_ARGS = (
    TIMES,
    TIMES,
    TIMES,
    st.sampled_from(["rk4", "euler", "adaptive", "semi-implicit", "RK4", ""]),
    VECTORS,
    VECTORS,
    VECTORS,
)


@QUICK
@given(st.tuples(*SIM_ARGS))
def test_simulate_arguments_end_in_a_result_or_a_pinarm_error(args: tuple) -> None:  # type: ignore[type-arg]
    _check_simulate(*args)


@pytest.mark.fuzz
@LONG_SIM
@given(st.tuples(*SIM_ARGS))
def test_simulate_arguments_long(args: tuple) -> None:  # type: ignore[type-arg]
    _check_simulate(*args)
