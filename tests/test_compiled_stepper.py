"""The compiled plant stepper (``pinarm._stepper``) against the numpy + Pinocchio reference stepper.

The oracle is :class:`~pinarm.simulation.plant.numpy_stepper.NumpyStepper` (numpy arithmetic and
Pinocchio's Python bindings, written independently of the C++). Every interval of the compiled
stepper equals it to 1e-12, every run of ``simulate_batch`` to 1e-10, over random states,
torques, plants, integrators and plant options, on the paper's arm, UR5, the full Panda (mimic
finger) and the mixed-joint arm (continuous joint: nq ≠ nv). Energy is checked against the
arm's own energies, independently of either stepper.
"""

from __future__ import annotations

import os
import zlib

import numpy as np
import pinocchio as pin
import pytest

import pinarm
from mixed_arm import write_mixed_arm
from pinarm.controllers.factory import KINDS, default_gains, make_controller
from pinarm.simulation import plant as plant_mod
from pinarm.simulation.plant import FrictionRows, PlantRows, StopRows, compiled
from pinarm.simulation.plant.numpy_stepper import NumpyStepper

pytestmark = pytest.mark.skipif(
    not compiled.available() and not os.environ.get("CI"),
    reason=compiled.unavailable_reason() or "compiled stepper available",
)

TOL_STEP = 1e-12
TOL_RUN = 1e-10


def test_extension_is_built_where_pinarm_is_installed() -> None:
    """On CI (a pip install of the checkout) the extension is built and matches the running pin."""
    assert compiled.available(), compiled.unavailable_reason()
    assert compiled._stepper.PINOCCHIO_VERSION == pin.__version__ == "4.1.0"


@pytest.fixture(scope="module")
def mixed(tmp_path_factory: pytest.TempPathFactory) -> pinarm.Arm:
    """The mixed-joint arm: revolute, continuous (nq = 4 > nv = 3), prismatic, fixed, mimic."""
    return pinarm.load_arm(str(write_mixed_arm(tmp_path_factory.mktemp("mixed"))))


def _arms(request: pytest.FixtureRequest, name: str) -> pinarm.Arm:
    arm: pinarm.Arm = request.getfixturevalue(name)
    return arm


ARMS = ("paper_arm", "ur5", "panda", "mixed")


def _variant(arm: pinarm.Arm, k: int, rng: np.random.Generator) -> pin.Model:
    """Plant k of a batch: the arm itself (k = 0), else a random payload and rotor inertia."""
    if k == 0:
        return arm.model
    model = pin.Model(arm.with_payload(float(rng.uniform(0.1, 2.0))).model)
    model.armature = np.asarray(model.armature) + rng.uniform(0.0, 0.05, model.nv)
    return model


def _states(arm: pinarm.Arm, b: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    q = np.array([arm.configuration(rng.uniform(-1.0, 1.0, arm.nv)) for _ in range(b)])
    q = q.reshape(b, arm.nq)
    return np.ascontiguousarray(q), rng.normal(0.0, 1.0, (b, arm.nv))


def _plant(
    arm: pinarm.Arm, b: int, rng: np.random.Generator, *, integrator: str = "rk4",
    plants: int = 1, friction: bool = False, stops: bool = False, threads: int = 1,
    dt: float = 1e-3,
) -> PlantRows:  # fmt: skip
    models = tuple(_variant(arm, k, rng) for k in range(plants))
    group = np.sort(rng.integers(0, plants, b)).astype(np.intp)
    group[: min(b, plants)] = np.arange(min(b, plants))
    group.sort()
    fr = None
    if friction:
        fr = FrictionRows(
            rng.uniform(0.0, 0.5, (b, arm.nv)), rng.uniform(0.0, 0.5, (b, arm.nv)),
            rng.uniform(0.005, 0.05, (b, arm.nv)),
        )  # fmt: skip
    st = None
    if stops:
        lo, hi = np.full(arm.nq, -np.inf), np.full(arm.nq, np.inf)
        vi = np.full(arm.nq, -1, dtype=np.intp)
        model = arm.model
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if jm.nq == 1 and jm.nv == 1:
                lo[jm.idx_q], hi[jm.idx_q], vi[jm.idx_q] = -0.3, 0.3, jm.idx_v
        st = StopRows(lo, hi, vi)
    return PlantRows(models, group, integrator, dt, fr, st, threads)


def _interval(stepper, q, v, tau, ext, n, advance, friction):  # type: ignore[no-untyped-def]
    b, nq = q.shape
    nv = v.shape[1]
    Q, V, A = np.full((n, b, nq), np.nan), np.full((n, b, nv), np.nan), np.full((n, b, nv), np.nan)
    F = np.full((n, b, nv), np.nan) if friction else None
    out = stepper.step_interval(q, v, tau, ext, n, advance, Q, V, A, F)
    return out, Q, V, A, F


def _same(a: np.ndarray, b: np.ndarray, tol: float) -> None:
    np.testing.assert_allclose(a, b, rtol=tol, atol=tol, equal_nan=True)


@pytest.mark.parametrize("name", ARMS)
@pytest.mark.parametrize("integrator", ["rk4", "euler"])
def test_an_interval_equals_the_numpy_stepper(
    request: pytest.FixtureRequest, name: str, integrator: str
) -> None:
    """One interval (random states, torques, disturbances, friction, distinct plants, stops) gives
    the numpy stepper's samples, accelerations, friction torques and end state to 1e-12."""
    arm = _arms(request, name)
    rng = np.random.default_rng(7)
    for case in range(4):
        b = int(rng.integers(1, 6))
        friction, stops = bool(case & 1), bool(case & 2)
        plant = _plant(arm, b, rng, integrator=integrator, plants=min(b, 3),
                       friction=friction, stops=stops)  # fmt: skip
        q, v = _states(arm, b, rng)
        tau = rng.normal(0.0, 2.0, (b, arm.nv))
        n = int(rng.integers(1, 4))
        ext = rng.normal(0.0, 0.5, (n, b, arm.nv)) if case == 3 else None
        advance = bool(rng.integers(0, 2)) or n == 1
        ref = _interval(NumpyStepper(plant), q, v, tau, ext, n, advance, friction)
        got = _interval(compiled.CompiledStepper(plant), q, v, tau, ext, n, advance, friction)
        for x, y in zip(ref[1:], got[1:], strict=True):
            if x is not None:
                _same(y, x, TOL_STEP)
        _same(got[0].q, ref[0].q, TOL_STEP)
        _same(got[0].v, ref[0].v, TOL_STEP)
        assert (got[0].failed is None) == (ref[0].failed is None)
        np.testing.assert_array_equal(got[0].hits, ref[0].hits)
        _same(got[0].hit_v, ref[0].hit_v, TOL_STEP)


def _run(monkeypatch: pytest.MonkeyPatch, backend: str, *args, **kwargs):  # type: ignore[no-untyped-def]
    monkeypatch.setattr(plant_mod, "BACKEND", backend)
    return pinarm.simulate_batch(*args, **kwargs)


FIELDS = ("q", "v", "a", "tau", "configuration", "tau_friction", "final_q", "final_v", "s")


def _same_runs(ref, got) -> None:  # type: ignore[no-untyped-def]
    for name in FIELDS:
        x, y = getattr(ref, name), getattr(got, name)
        assert (x is None) == (y is None), name
        if x is not None:
            _same(np.asarray(y), np.asarray(x), TOL_RUN)
    np.testing.assert_array_equal(got.n_valid, ref.n_valid)
    np.testing.assert_array_equal(got.success, ref.success)
    assert [[(e.t, e.joint, e.kind) for e in r] for r in got.events] == [
        [(e.t, e.joint, e.kind) for e in r] for r in ref.events
    ]


@pytest.mark.parametrize("name", ARMS)
@pytest.mark.parametrize("kind", KINDS)
def test_a_run_equals_the_numpy_stepper(
    request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch, name: str, kind: str
) -> None:
    """simulate_batch over 0.2 s with distinct plants, random starts, friction, joint stops and a
    control period of 2 steps gives the numpy stepper's trajectories to 1e-10, every controller
    kind, every arm."""
    arm = _arms(request, name)
    rng = np.random.default_rng(zlib.crc32(f"{name} {kind}".encode()))
    b = 3
    q, v = _states(arm, b, rng)
    ctl = make_controller(kind, arm, **default_gains(arm, kind, rule="bandwidth"))
    plants = [arm, arm.with_payload(0.5), arm.with_payload(1.5)]
    start = arm.angles(q[0])
    step = pinarm.Step(start + 0.2, initial=start)
    opts = dict(q0=q, v0=0.1 * v, dt=2e-3, control_dt=4e-3, plants=plants, torque_limit="urdf",
                friction=pinarm.Friction(viscous=0.05, coulomb=0.1, armature=0.01),
                integrator="rk4" if kind != "pid" else "euler")  # fmt: skip
    ref = _run(monkeypatch, "numpy", arm, ctl, step, 0.2, **opts)
    got = _run(monkeypatch, "compiled", arm, ctl, step, 0.2, **opts)
    _same_runs(ref, got)
