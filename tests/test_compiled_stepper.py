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
from pinarm.errors import ConfigurationError, ShapeError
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


def test_a_blow_up_ends_where_the_numpy_stepper_ends_it(
    paper_arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A rollout driven unstable (a PID far too stiff for dt) fails at the same sample, with the
    same last valid state, as with the numpy stepper; the stable rollouts beside it go on."""
    arm = paper_arm
    q0 = np.tile([-1.0, 0.5], (3, 1))
    kp = np.array([[100.0], [1e9], [300.0]]) * np.ones((3, 2))
    ctl = pinarm.PID(kp=100.0, ki=0.0, kd=10.0)
    step = pinarm.Step([-0.5, 0.2], initial=[-1.0, 0.5])
    opts = dict(q0=q0, dt=5e-3, gains={"kp": kp})
    ref = _run(monkeypatch, "numpy", arm, ctl, step, 1.0, **opts)
    got = _run(monkeypatch, "compiled", arm, ctl, step, 1.0, **opts)
    assert list(got.success) == [True, False, True]
    _same_runs(ref, got)
    np.testing.assert_array_equal(got.failure_time, ref.failure_time)


def _energy(arm: pinarm.Arm, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.array(
        [arm.kinetic_energy(qi, vi) + arm.potential_energy(qi) for qi, vi in zip(q, v, strict=True)]
    )


@pytest.mark.parametrize(("integrator", "order"), [("rk4", 4), ("euler", 1)])
def test_energy_is_conserved_to_the_integrators_order(
    paper_arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch, integrator: str, order: int
) -> None:
    """A passive frictionless arm (zero torque) keeps its energy (the arm's own kinetic plus
    potential energy, computed apart from the stepper): the largest drift over 1 s shrinks by
    about 2^order when dt halves (RK4: 16, semi-implicit Euler: 2)."""
    arm = paper_arm
    q0 = np.array([[0.3, -0.4]])
    drift = []
    for dt in (4e-3, 2e-3):
        res = _run(monkeypatch, "compiled", arm, pinarm.ZeroTorque(), None, 1.0, q0=q0, dt=dt,
                   v0=[[1.0, -2.0]], integrator=integrator)  # fmt: skip
        e = _energy(arm, res.configuration[0], res.v[0])
        drift.append(np.abs(e - e[0]).max())
    ratio = drift[0] / drift[1]
    assert 2**order * 0.6 < ratio < 2**order * 1.6, (drift, ratio)
    assert drift[1] < (1e-5 if order == 4 else 0.2) * (1 + abs(e[0]))


def test_rows_do_not_depend_on_the_thread_count(ur5: pinarm.Arm) -> None:
    """64 rows with 64 distinct plants give bit-identical samples on 1 and on 2 threads."""
    rng = np.random.default_rng(3)
    b = 64
    plant1 = _plant(ur5, b, rng, plants=b, friction=True, threads=1)
    plant2 = PlantRows(plant1.models, plant1.group, "rk4", plant1.dt, plant1.friction, None, 2)
    q, v = _states(ur5, b, rng)
    tau = rng.normal(0.0, 5.0, (b, ur5.nv))
    one = _interval(compiled.CompiledStepper(plant1), q, v, tau, None, 5, True, True)
    two = _interval(compiled.CompiledStepper(plant2), q, v, tau, None, 5, True, True)
    for x, y in zip(one[1:], two[1:], strict=True):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(one[0].q, two[0].q)


def test_rows_dropped_after_a_failure_keep_their_own_plants(ur5: pinarm.Arm) -> None:
    """After set_rows (rows dropped), each remaining row still steps on its own plant and
    friction: the same numbers as the numpy stepper given the same rows."""
    rng = np.random.default_rng(5)
    b = 6
    plant = _plant(ur5, b, rng, plants=b, friction=True)
    keep = np.array([0, 2, 5])
    q, v = _states(ur5, 3, rng)
    tau = rng.normal(0.0, 5.0, (3, ur5.nv))
    out = []
    for stepper in (NumpyStepper(plant), compiled.CompiledStepper(plant)):
        stepper.set_rows(keep)
        out.append(_interval(stepper, q, v, tau, None, 3, True, True))
    for x, y in zip(out[0][1:], out[1][1:], strict=True):
        _same(y, x, TOL_STEP)


def _bad_plant(arm: pinarm.Arm, mixed: pinarm.Arm, what: str) -> PlantRows:
    base = dict(models=(arm.model,), group=np.zeros(2, dtype=np.intp), integrator="rk4",
                dt=1e-3, friction=None, stops=None, threads=1)  # fmt: skip
    if what == "sizes":
        base["models"] = (arm.model, mixed.model)
        base["group"] = np.array([0, 1])
    elif what == "group":
        base["group"] = np.array([0, 1])
    elif what == "empty":
        base["group"] = np.zeros(0, dtype=np.intp)
    elif what == "threads":
        base["threads"] = 0
    elif what == "dt":
        base["dt"] = float("nan")
    elif what == "friction":
        base["friction"] = FrictionRows(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2)))
    elif what == "stops":
        base["stops"] = StopRows(np.array([-1.0, -1.0]), np.array([1.0, 1.0]), np.array([0, 7]))
    elif what == "integrator":
        base["integrator"] = "adaptive"
    return PlantRows(**base)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("what", "words"),
    [
        ("sizes", "every row's plant must be the same arm"),
        ("group", "every entry must index plant.models"),
        ("empty", "B = 0"),
        ("threads", "plant.threads: expected a count >= 1"),
        ("dt", "plant.dt: expected a finite step > 0"),
        ("friction", "v_s finite and > 0"),
        ("stops", "stops.v_index"),
        ("integrator", "plant.integrator"),
    ],
)
def test_a_bad_plant_is_refused_before_the_extension_runs(
    paper_arm: pinarm.Arm, mixed: pinarm.Arm, what: str, words: str
) -> None:
    """Models of different sizes, rows pointing at no model, B = 0, no threads, a bad dt, bad
    friction or stops: a named one-line error, before any C++ runs."""
    with pytest.raises(ConfigurationError, match=words):
        compiled.CompiledStepper(_bad_plant(paper_arm, mixed, what))


def test_bad_arrays_get_named_errors(paper_arm: pinarm.Arm) -> None:
    """Arrays of the wrong shape, a missing friction output, a bad n or bad rows: named errors."""
    rng = np.random.default_rng(1)
    plant = _plant(paper_arm, 2, rng, friction=True)
    s = compiled.CompiledStepper(plant)
    q, v, tau = np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2))
    Q, V, A, F = (np.empty((3, 2, 2)) for _ in range(4))
    with pytest.raises(ShapeError, match="q"):
        s.step_interval(np.zeros((3, 2)), v, tau, None, 3, True, Q, V, A, F)
    with pytest.raises(ShapeError, match="A"):
        s.step_interval(q, v, tau, None, 3, True, Q, V, np.empty((2, 2, 2)), F)
    with pytest.raises(ConfigurationError, match="F: the plant has friction"):
        s.step_interval(q, v, tau, None, 3, True, Q, V, A, None)
    with pytest.raises(ConfigurationError, match="n: expected a sample count >= 1"):
        s.step_interval(q, v, tau, None, 0, True, Q[:0], V[:0], A[:0], F[:0])
    with pytest.raises(ConfigurationError, match="set_rows"):
        s.set_rows(np.array([1, 0]))
    with pytest.raises(ConfigurationError, match="set_rows"):
        s.set_rows(np.array([0, 2]))


def test_the_extension_itself_refuses_bad_arrays(paper_arm: pinarm.Arm) -> None:
    """Called directly (past the Python checks), the extension raises on bad shapes, indices and
    objects instead of reading or writing out of bounds."""
    ext = compiled._stepper
    with pytest.raises(TypeError):
        ext.Plants([object()], 1, True, 1e-3, 1e12)
    with pytest.raises(ValueError):
        ext.Plants([paper_arm.model], 1, True, float("nan"), 1e12)
    plants = ext.Plants([paper_arm.model], 1, True, 1e-3, 1e12)
    z = np.zeros
    with pytest.raises(ValueError):
        plants.configure(np.array([0, 3]), None, None, None, None, None, None)
    with pytest.raises(ValueError):
        plants.configure(z(2, dtype=np.int64), z((2, 2)), None, None, None, None, None)
    with pytest.raises(ValueError):
        lo, hi = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
        plants.configure(z(2, dtype=np.int64), None, None, None, lo, hi, np.array([0, 9]))
    with pytest.raises(ValueError):  # stepping before any rows are configured
        plants.step(z((2, 2)), z((2, 2)), z((2, 2)), None, 1, True, z((1, 2, 2)), z((1, 2, 2)),
                    z((1, 2, 2)), None, None, None, z((2, 2)), z((2, 2)), z(2, dtype=np.int64), 1)  # fmt: skip
    plants.configure(z(2, dtype=np.int64), None, None, None, None, None, None)
    good = dict(q=z((2, 2)), v=z((2, 2)), tau=z((2, 2)), ext=None, n=1, advance=True,
                Q=z((1, 2, 2)), V=z((1, 2, 2)), A=z((1, 2, 2)), F=None, hit=None, hit_v=None,
                q_end=z((2, 2)), v_end=z((2, 2)), failed=z(2, dtype=np.int64), threads=1)  # fmt: skip
    plants.step(**good)
    for key, bad in [("q", z((3, 2))), ("Q", z((2, 2, 2))), ("n", 0), ("ext", z((1, 2, 5))),
                     ("F", z((1, 2, 2))), ("hit", z((1, 2, 2), dtype=np.int8)),
                     ("failed", z(3, dtype=np.int64))]:  # fmt: skip
        with pytest.raises((ValueError, TypeError)):
            plants.step(**{**good, key: bad})


def test_a_huge_batch_is_refused_up_front(paper_arm: pinarm.Arm) -> None:
    """A batch whose trajectories would not fit in memory is refused before anything runs."""
    q0 = np.zeros((2000, 2))
    with pytest.raises(ConfigurationError, match=r"memory|GiB|fit"):
        pinarm.simulate_batch(paper_arm, pinarm.ZeroTorque(), None, 1000.0, q0=q0)


@pytest.mark.parametrize("name", ["paper_arm", "panda"])
def test_the_adaptive_integrator_calls_the_compiled_dynamics(
    request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    """integrator="adaptive" keeps scipy's solve_ivp and evaluates the compiled forward dynamics
    (counted), giving the run of Pinocchio's bindings to 1e-10."""
    arm = _arms(request, name)
    q0 = np.tile(arm.neutral(), (2, 1))
    ctl = make_controller("smc", arm, **default_gains(arm, "smc", rule="bandwidth"))
    step = pinarm.Step(arm.angles(q0[0]) + 0.1, initial=arm.angles(q0[0]))
    opts = dict(q0=q0, dt=5e-3, integrator="adaptive", plants=[arm, arm.with_payload(0.3)],
                friction=pinarm.Friction(viscous=0.1))  # fmt: skip
    ref = _run(monkeypatch, "numpy", arm, ctl, step, 0.1, **opts)
    calls = []
    original = compiled.CompiledStepper.forward_dynamics

    def counted(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append(1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(compiled.CompiledStepper, "forward_dynamics", counted)
    got = _run(monkeypatch, "compiled", arm, ctl, step, 0.1, **opts)
    assert len(calls) > 40
    _same_runs(ref, got)
