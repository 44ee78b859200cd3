"""Controllers own their batch: every built-in kind computes on rows (B, nv) with per-row state and
per-row gains, and row k of a batch is the one-row controller with row k's gains and state."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

import pinarm
from mixed_arm import write_mixed_arm
from pinarm.controllers import ModelBasedController, RowLoop, as_rows
from pinarm.controllers.base import PARALLEL_ROWS
from pinarm.errors import ConfigurationError, PinarmError, ShapeError
from pinarm.references.base import RefSample
from pinarm.sweep.gains import nominal_gains

POINTS = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8], "place": [-0.5, 0.0, 1.0]}

Make = Callable[[pinarm.Arm], pinarm.Controller]

KINDS: dict[str, Make] = {
    "PID": lambda arm: pinarm.PID(kp=40.0, ki=20.0, kd=5.0),
    "PID (error)": lambda arm: pinarm.PID(kp=30.0, ki=10.0, kd=4.0, derivative="error"),
    "SlidingMode (sat)": lambda arm: pinarm.SlidingMode(arm, lam=5.0, k=8.0, phi=0.3),
    "SlidingMode (sign)": lambda arm: pinarm.SlidingMode(arm, 4.0, 6.0, 0.2, "sign"),
    "SlidingMode (tanh)": lambda arm: pinarm.SlidingMode(arm, 4.0, 6.0, 0.2, "tanh"),
    "SuperTwistingSMC": lambda arm: pinarm.SuperTwistingSMC(arm, lam=5.0, k1=6.0, k2=20.0),
    "IntegralSMC": lambda arm: pinarm.IntegralSMC(arm, lam=10.0, ki=25.0, k=10.0, phi=0.2),
    "IntegralSMC (off surface)": lambda arm: pinarm.IntegralSMC(
        arm, 6.0, 9.0, 5.0, 0.1, "sign", start_on_surface=False
    ),
    "AdaptiveSMC": lambda arm: pinarm.AdaptiveSMC(
        arm, lam=5.0, gamma=20.0, eps=0.05, phi=0.2, k0=1.0, k_min=0.5
    ),
    "ComputedTorquePD": lambda arm: pinarm.ComputedTorquePD(arm, kp=25.0, kd=10.0),
    "ZeroTorque": lambda arm: pinarm.ZeroTorque(),
}


def _osc(arm: pinarm.Arm) -> pinarm.Controller:
    if arm.name == "two_link":
        task = pinarm.CartesianPickAndPlace(arm, "ee", POINTS, 1.0, 0.5, t0=0.01)
    else:
        seed = np.array([0.0, -1.0, 1.5, -0.5, 1.57, 0.0])
        p0 = arm.frame_position(arm.configuration(seed), arm.ee_frame)
        points = p0 + np.array([[0.0, 0.0, 0.0], [0.1, 0.2, -0.3], [-0.2, -0.3, 0.1]])
        task = pinarm.CartesianPickAndPlace(arm, None, points, 1.0, 0.3, seed=seed)
    return pinarm.OperationalSpaceController(arm, task, kp=100.0, kd=20.0, null_kp=25.0)


@pytest.fixture(scope="module")
def mixed(tmp_path_factory: pytest.TempPathFactory) -> pinarm.Arm:
    """Revolute, continuous, prismatic and mimic joints: nq = 4, nv = 3 (the row loop of RNEA)."""
    return pinarm.load_arm(write_mixed_arm(tmp_path_factory.mktemp("mixed")), gravity=9.81)


def _random_gains(ctl: pinarm.Controller, nv: int, rows: int, rng: np.random.Generator) -> dict:
    """Every declared gain, per row: the nominal value times U(0.5, 2); a scalar per rollout
    (rows,) for every other gain."""
    out = {}
    for i, (name, value) in enumerate(nominal_gains(ctl, nv).items()):
        factor = rng.uniform(0.5, 2.0, (rows, 1) if i % 2 else (rows, len(value)))
        out[name] = (value * factor)[:, 0] if i % 2 else value * factor
    return out


def _rows_and_singles(
    arm: pinarm.Arm, make: Make, rows: int, rng: np.random.Generator
) -> tuple[pinarm.Controller, list[pinarm.Controller]]:
    """A controller bound to ``rows`` rollouts with random gains and torque limits, and one
    controller per row built by with_gains and bound with that row's limit."""
    template = make(arm)
    template.bind(arm)
    gains = _random_gains(template, arm.nv, rows, rng)
    limit = rng.uniform(0.5, 8.0, (rows, arm.nv))  # small: the anti-windup acts
    batch = make(arm)
    batch.bind(arm, limit, rows=rows, gains=gains, threads=2)
    singles = []
    for k in range(rows):
        one = template.with_gains(
            {name: np.broadcast_to(g[k], g.shape[1:]) for name, g in gains.items()}
        )
        one.bind(arm, limit[k])
        singles.append(one)
    return batch, singles


def _state(ctl: pinarm.Controller) -> dict[str, np.ndarray | None]:
    return {attr: getattr(ctl, attr) for attr in (*ctl.STATE, "s")}


def _check_sequence(arm: pinarm.Arm, make: Make, rows: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    batch, singles = _rows_and_singles(arm, make, rows, rng)
    angles = np.array([arm.angles(arm.random_configuration(rng)) for _ in range(rows)])
    v = rng.normal(0.0, 0.5, (rows, arm.nv))
    t = 0.0
    for step in range(14):
        q = np.array([arm.configuration(a) for a in angles])
        if step % 3 == 0:  # a shared reference, (nv,)
            ref = RefSample(*rng.normal(0.0, 0.5, (3, arm.nv)))
        else:
            ref = RefSample(*rng.normal(0.0, 0.5, (3, len(q), arm.nv)))
        tau = np.array(batch.compute(t, q, v, ref))
        assert tau.shape == (len(q), arm.nv)
        for k, one in enumerate(singles):
            row = ref if ref.q.ndim == 1 else RefSample(ref.q[k], ref.v[k], ref.a[k])
            tau_k = np.array(one.compute(t, q[k : k + 1], v[k : k + 1], row))
            np.testing.assert_array_equal(tau[k], tau_k[0], err_msg=f"step {step}, row {k}")
            for attr, value in _state(one).items():
                mine = getattr(batch, attr)
                if value is None:
                    assert mine is None, attr
                else:
                    np.testing.assert_array_equal(mine[k], value[0], err_msg=attr)
        if step == 6:  # rollouts end: keep a random half
            keep = rng.random(len(q)) < 0.5
            keep[0] = True
            batch.select(keep)
            singles = [one for one, k in zip(singles, keep, strict=True) if k]
            angles, v = angles[keep], v[keep]
            assert batch.rows == len(singles)
        angles = angles + 0.01 * v + rng.normal(0.0, 0.02, angles.shape)
        v = v + rng.normal(0.0, 0.2, v.shape)
        t += float(rng.choice([0.0, 0.001, 0.002, 0.005]))  # 0: a repeated time


@pytest.mark.parametrize("kind", [*KINDS, "OperationalSpaceController"])
def test_row_k_of_a_batch_is_the_one_row_controller_of_row_k(kind: str, paper_arm, ur5) -> None:
    """Over a random closed-loop-like sequence of calls (shared and per-row references, a repeated
    time, a select), row k's torque, state and s equal those of a one-row controller with row
    k's gains and torque limit, bit for bit; B = 20 ≥ PARALLEL_ROWS uses rneaInParallel, B = 3
    the loop of rnea."""
    make = _osc if kind == "OperationalSpaceController" else KINDS[kind]
    assert PARALLEL_ROWS <= 20
    for arm, rows, seed in ((paper_arm, 20, 0), (ur5, 20, 1), (paper_arm, 3, 2)):
        _check_sequence(arm, make, rows, seed)


@pytest.mark.parametrize("kind", list(KINDS))
def test_rows_on_continuous_prismatic_and_mimic_joints(kind: str, mixed: pinarm.Arm) -> None:
    """The same on an arm with continuous (angles wrapped per row), prismatic and mimic joints."""
    _check_sequence(mixed, KINDS[kind], 20, 3)


def test_the_parallel_and_the_looped_rnea_agree(ur5) -> None:
    """inverse_dynamics of 40 rows (rneaInParallel) equals 40 one-row calls of rnea."""
    rng = np.random.default_rng(4)
    ctc = pinarm.ComputedTorquePD(ur5, 1.0, 1.0)
    ctc.bind(ur5, rows=40, threads=2)
    q = np.array([ur5.random_configuration(rng) for _ in range(40)])
    v, a = rng.normal(size=(2, 40, ur5.nv))
    out = ctc.inverse_dynamics(q, v, a)
    for k in range(40):
        np.testing.assert_array_equal(out[k], ur5.inverse_dynamics(q[k], v[k], a[k]))


@pytest.mark.parametrize("kind", ["PID", "IntegralSMC", "AdaptiveSMC", "SuperTwistingSMC"])
def test_one_rollout_of_simulate_batch_with_gains_equals_simulate(kind: str, paper_arm) -> None:
    """gains= works for every kind (the integral and adaptive SMCs too), and each rollout is
    simulate's run of the controller with that rollout's gains."""
    ctl = KINDS[kind](paper_arm)
    ctl.bind(paper_arm)
    name = ctl.GAINS[0].name
    values = nominal_gains(ctl, 2)[name][0] * np.array([0.5, 1.0, 2.0])
    step = pinarm.Step([0.4, -0.2])
    batch = pinarm.simulate_batch(
        paper_arm, ctl, step, 0.05, q0=np.zeros((3, 2)), gains={name: values}, torque_limit=20.0
    )
    for b in range(3):
        run = pinarm.simulate(paper_arm, ctl.with_gains({name: values[b]}), step, 0.05,
                              torque_limit=20.0)  # fmt: skip
        np.testing.assert_array_equal(batch.final_q[b], run.q[-1])


def test_a_one_row_subclass_runs_on_rows_through_the_row_loop(paper_arm) -> None:
    """A user's subclass that computes one row (ROWS = False, its own 1-D compute) is run on
    rows by RowLoop, one copy per row with its own state; it matches the vectorised PID."""

    class MyPI(pinarm.Controller):
        def __init__(self, kp: float, ki: float) -> None:
            super().__init__()
            self.kp, self.ki = kp, ki

        def reset(self) -> None:
            super().reset()
            self.acc = 0.0
            self.t_last: float | None = None

        def compute(self, t, q, v, ref):  # type: ignore[no-untyped-def]
            e = ref.q - q
            self.acc = self.acc + e * (0.0 if self.t_last is None else t - self.t_last)
            self.t_last = t
            return self.kp * e + self.ki * self.acc

    mine = MyPI(30.0, 10.0)
    assert not mine.ROWS and as_rows(mine) is not mine and isinstance(as_rows(mine), RowLoop)
    pid = pinarm.PID(30.0, 10.0, 0.0, anti_windup=False)
    assert as_rows(pid) is pid
    loop = as_rows(mine)
    loop.bind(paper_arm, rows=4)
    pid.bind(paper_arm, rows=4)
    assert loop.copies[0] is mine  # row 0 is the user's own object
    rng = np.random.default_rng(5)
    ref = RefSample(np.array([0.5, -0.2]), np.zeros(2), np.zeros(2))
    for step in range(5):
        q = rng.normal(size=(loop.rows, 2))
        np.testing.assert_allclose(
            loop.compute(0.01 * step, q, np.zeros_like(q), ref),
            pid.compute(0.01 * step, q, np.zeros_like(q), ref), rtol=1e-14, atol=1e-14,
        )  # fmt: skip
        if step == 2:
            keep = np.array([True, False, True, True])
            loop.select(keep)
            pid.select(keep)
    assert loop.rows == 3 and len(loop.copies) == 3


def test_a_user_subclass_of_a_builtin_keeps_its_one_row_compute(paper_arm) -> None:
    """Overriding compute without saying ROWS makes the subclass one-row (its 1-D code works)."""

    class Clipped(pinarm.PID):
        def compute(self, t, q, v, ref):  # type: ignore[no-untyped-def]
            return np.clip(ref.q - q, -1.0, 1.0)

    assert not Clipped.ROWS and pinarm.PID.ROWS
    r = pinarm.simulate(paper_arm, Clipped(1.0, 0.0, 0.0), pinarm.Step([0.3, 0.1]), 0.02)
    assert r.success and r.tau.shape == (21, 2)


def test_the_checked_call_stays_one_row_and_pickling_keeps_rows(paper_arm) -> None:
    """controller(t, q, v, ref) takes and returns 1-D; a rows-bound controller refuses it and
    pickles (its model pool rebuilt) to the same next torque."""
    import pickle

    smc = pinarm.SlidingMode(paper_arm, 5.0, 8.0, 0.3)
    ref = (np.array([0.5, -0.2]), np.zeros(2), np.zeros(2))
    assert smc(0.0, np.zeros(2), np.zeros(2), ref).shape == (2,)
    smc.bind(paper_arm, rows=20, gains={"k": np.linspace(1.0, 20.0, 20)}, threads=2)
    with pytest.raises(ConfigurationError, match="bound to 20 rollouts; the checked call"):
        smc(0.0, np.zeros(2), np.zeros(2), ref)
    q = np.tile([0.1, 0.2], (20, 1))
    first = smc.compute(0.0, q, np.zeros((20, 2)), RefSample(*ref)).copy()
    again = pickle.loads(pickle.dumps(smc))
    np.testing.assert_array_equal(again.compute(0.0, q, np.zeros((20, 2)), RefSample(*ref)), first)


# -- bad input: one line naming the argument, the rollout and what is expected -------------------

BAD: list[tuple[str, Callable[[pinarm.Arm], object], type[Exception], str]] = [
    (
        "unknown name",
        lambda arm: pinarm.PID(1.0, 1.0, 1.0).bind(arm, rows=3, gains={"lam": [1.0, 2.0, 3.0]}),
        ConfigurationError,
        "gains: PID has no gain 'lam'; its gains are: kp, ki, kd",
    ),
    (
        "unknown name of the integral SMC",
        lambda arm: pinarm.IntegralSMC(arm, 1.0, 1.0, 1.0, 1.0).bind(arm, rows=2, gains={"k1": 1}),
        ConfigurationError,
        "gains: IntegralSMC has no gain 'k1'; its gains are: lam, ki, k, phi",
    ),
    (
        "per-rollout list of the wrong length",
        lambda arm: pinarm.PID(1.0, 1.0, 1.0).bind(arm, rows=4, gains={"kp": [1.0, 2.0, 3.0]}),
        ShapeError,
        r"gains\['kp'\]: expected one value per rollout, shape \(4,\), or one per rollout and "
        r"joint, \(4, 2\); got shape \(3,\)",
    ),
    (
        "wrong shape",
        lambda arm: pinarm.ComputedTorquePD(arm, 1.0, 1.0).bind(
            arm, rows=2, gains={"kd": np.ones((2, 3))}
        ),
        ShapeError,
        r"gains\['kd'\]: expected one value per rollout, shape \(2,\), .* got shape \(2, 3\)",
    ),
    (
        "out of bounds, naming the rollout",
        lambda arm: pinarm.PID(1.0, 1.0, 1.0).bind(arm, rows=3, gains={"kd": [1.0, 2.0, -3.0]}),
        ConfigurationError,
        r"gains\['kd'\]: every entry must be finite and >= 0; rollout 2 has \[-3.0\]",
    ),
    (
        "a positive gain at zero",
        lambda arm: pinarm.SuperTwistingSMC(arm, 1.0, 1.0, 1.0).bind(
            arm, rows=2, gains={"k2": [[1.0, 1.0], [0.0, 1.0]]}
        ),
        ConfigurationError,
        r"gains\['k2'\]: every entry must be finite and > 0; rollout 1 has \[0.0, 1.0\]",
    ),
    (
        "not finite",
        lambda arm: pinarm.AdaptiveSMC(arm, 1.0, 1.0, 1.0, 1.0).bind(
            arm, rows=2, gains={"gamma": [1.0, np.nan]}
        ),
        ConfigurationError,
        r"gains\['gamma'\]: every entry must be finite and > 0; rollout 1 has \[nan\]",
    ),
    (
        "not numbers",
        lambda arm: pinarm.PID(1.0, 1.0, 1.0).bind(arm, rows=2, gains={"kp": ["a", "b"]}),
        ConfigurationError,
        r"gains\['kp'\]: expected numbers, one per rollout \(2\) or per rollout and joint",
    ),
    (
        "torque limits of the wrong rows",
        lambda arm: pinarm.PID(1.0, 1.0, 1.0).bind(arm, np.ones((3, 2)), rows=2),
        ShapeError,
        r"torque_limit \(one row per rollout\): expected shape \(2, 2\), got \(3, 2\)",
    ),
    (
        "rows of a one-row controller",
        lambda arm: pinarm.FunctionController(lambda t, q, v, r: -v).bind(arm, rows=2),
        ConfigurationError,
        "computes one rollout at a time .*RowLoop",
    ),
    (
        "with_gains of an unknown name",
        lambda arm: pinarm.SlidingMode(arm, 1.0, 1.0, 1.0).with_gains({"kp": 1.0}),
        ConfigurationError,
        "gains: SlidingMode has no gain 'kp'; its gains are: lam, k, phi",
    ),
    (
        "with_gains out of bounds",
        lambda arm: pinarm.SlidingMode(arm, 1.0, 1.0, 1.0).with_gains({"phi": 0.0}),
        ConfigurationError,
        r"phi: every entry must be > 0, got 0.0",
    ),
    (
        "a select mask of the wrong length",
        lambda arm: pinarm.ZeroTorque().select(np.ones(3, bool)),
        ShapeError,
        r"keep: expected shape \(1,\), got \(3,\)",
    ),
    (
        "simulate_batch: a per-rollout list of the wrong length",
        lambda arm: pinarm.simulate_batch(
            arm,
            pinarm.IntegralSMC(arm, 1.0, 1.0, 1.0, 1.0),
            None,
            0.01,
            q0=np.zeros((3, 2)),
            gains={"ki": [1.0, 2.0]},
        ),
        ShapeError,
        r"gains\['ki'\]: expected one value per rollout, shape \(3,\)",
    ),
    (
        "the factory: a gain of another kind",
        lambda arm: pinarm.controllers.factory.make_controller("pid", arm, kp=1, ki=1, kd=1, k=1),
        ConfigurationError,
        "controller pid: no gain or option 'k'; it takes kp, ki, kd, derivative, anti_windup",
    ),
]


@pytest.mark.parametrize(("what", "call", "error", "message"), BAD, ids=[b[0] for b in BAD])
def test_bad_gains_give_one_line(what, call, error, message, paper_arm) -> None:
    """Every bad gain input is one pinarm error line saying what is wrong and what is expected."""
    with pytest.raises(error, match=message) as err:
        call(paper_arm)
    assert isinstance(err.value, PinarmError) and "\n" not in str(err.value)


def test_model_based_one_row_subclasses_keep_1d_inverse_dynamics(paper_arm) -> None:
    """ModelBasedController.inverse_dynamics still takes 1-D arrays (a ROWS = False subclass)."""

    class Grav(ModelBasedController):
        def compute(self, t, q, v, ref):  # type: ignore[no-untyped-def]
            return self.inverse_dynamics(q, np.zeros_like(v), np.zeros_like(v))

    q = np.array([0.3, -0.4])
    np.testing.assert_allclose(Grav(paper_arm)(0.0, q, np.zeros(2), (q, q * 0, q * 0)),
                               paper_arm.gravity(q), rtol=1e-12)  # fmt: skip


def test_a_controller_that_cannot_be_copied_is_one_error_line(paper_arm) -> None:
    """RowLoop needs one copy per rollout: an object that refuses deepcopy gives one line."""
    import threading

    class Locked:
        def __init__(self) -> None:
            self.lock = threading.Lock()

        def __call__(self, t, q, v, ref):  # type: ignore[no-untyped-def]
            return -v

        def reset(self) -> None:
            pass

    loop = RowLoop(pinarm.FunctionController(Locked(), name="locked"))
    with pytest.raises(
        ConfigurationError, match="controller 'locked': a batch of it needs one"
    ) as e:
        loop.bind(paper_arm, rows=2)
    assert "\n" not in str(e.value)
