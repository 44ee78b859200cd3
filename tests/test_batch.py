"""simulate_batch: every rollout equals pinarm.simulate of the same case (to 1e-10)."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

import pinarm
from pinarm.controllers.factory import default_gains
from pinarm.sweep.gains import with_gains

TOL = 1e-10


def assert_rollout_matches(batch, k, run):
    """Row k of the batch's trajectories is ``run`` sample for sample (NaN after its end)."""
    n = len(run.t)
    np.testing.assert_array_equal(batch.t[:n], run.t)
    for name in ("q", "v", "q_ref", "v_ref", "e"):
        np.testing.assert_allclose(
            getattr(batch, name)[k, :n], getattr(run, name), 0, TOL, err_msg=name
        )
    np.testing.assert_allclose(batch.tau[k, :n], run.tau, TOL, TOL, err_msg="tau")
    if run.s is None:
        assert batch.s is None
    else:
        np.testing.assert_allclose(batch.s[k, :n], run.s, TOL, TOL, err_msg="s")
    assert np.isnan(batch.q[k, n:]).all()


def check_batch(arm, controller, reference, duration, q0, v0=None, gains=None, plants=None, **kw):
    """Run the batch, then each rollout through simulate, and compare everything."""
    batch = pinarm.simulate_batch(
        arm, controller, reference, duration, q0=q0, v0=v0, gains=gains, plants=plants, **kw
    )
    rows = len(q0)
    assert batch.q.shape == (rows, len(batch.t), arm.nv)
    sim_kw = {
        k: x
        for k, x in kw.items()
        if k in ("dt", "integrator", "control_dt", "torque_limit", "friction")
    }
    for b in range(rows):
        row = {
            k: np.broadcast_to(np.asarray(g, float)[b], (arm.nv,)) for k, g in (gains or {}).items()
        }
        ctl = with_gains(controller, row)
        ref = reference[b] if isinstance(reference, list) else reference
        plant = arm if plants is None else plants[b]
        run = pinarm.simulate(
            plant, ctl, ref, duration, q0=q0[b], v0=None if v0 is None else v0[b], **sim_kw
        )
        assert batch.success[b] == run.success
        assert batch.message[b] == run.message
        assert batch.n_valid[b] == len(run.t)
        np.testing.assert_allclose(batch.final_q[b], run.q[-1], 0, TOL)
        np.testing.assert_allclose(batch.final_v[b], run.v[-1], 0, TOL)
        assert_rollout_matches(batch, b, run)
    return batch


def random_case(arm, rows, seed):
    rng = np.random.default_rng(seed)
    lo, hi = arm.tangent_limits()
    q0 = rng.uniform(lo, hi, (rows, arm.nv)) * 0.5
    v0 = rng.normal(0, 0.3, (rows, arm.nv))
    target = q0[0] + rng.uniform(-0.3, 0.3, arm.nv)
    return q0, v0, pinarm.Step(target, initial=q0[0]), rng


CONTROLLERS = {
    "pid": lambda arm: pinarm.PID(**default_gains(arm, "pid")),
    "pid-error": lambda arm: pinarm.PID(**default_gains(arm, "pid"), derivative="error"),
    "smc-sat": lambda arm: pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat"),
    "smc-sign": lambda arm: pinarm.SlidingMode(arm, lam=4.0, k=5.0, phi=0.1, switching="sign"),
    "smc-tanh": lambda arm: pinarm.SlidingMode(arm, lam=6.0, k=15.0, phi=0.3, switching="tanh"),
    "ctc": lambda arm: pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0),
    "zero": lambda arm: pinarm.ZeroTorque(),
}


@pytest.fixture(scope="module")
def panda_arm() -> pinarm.Arm:
    """Panda's 7-DoF arm, fingers locked: no mimic joint, so it is stepped as a batch (the full
    Panda's mimic finger runs one simulate per rollout)."""
    return pinarm.load_arm("panda_arm")


@pytest.mark.parametrize("kind", CONTROLLERS)
@pytest.mark.parametrize("arm_name", ["paper_arm", "ur5", "panda", "panda_arm"])
def test_every_rollout_equals_simulate(request, arm_name, kind):
    """Random start states and per-rollout gains: each rollout is simulate's run of its case."""
    arm = request.getfixturevalue(arm_name)
    q0, v0, step, rng = random_case(arm, 4, seed=zlib.crc32(f"{arm_name}-{kind}".encode()))
    controller = CONTROLLERS[kind](arm)
    pid = default_gains(arm, "pid")
    base = {"pid": {"kp": pid["kp"], "kd": pid["kd"]}, "pid-error": {"ki": pid["ki"]}, "smc-sat": {"k": 20.0,
            "phi": 0.2}, "smc-sign": {"lam": 4.0}, "smc-tanh": {"k": 15.0}, "ctc": {"kp": 100.0},
            "zero": {}}[kind]  # fmt: skip
    gains = {n: rng.uniform(0.5, 1.5, (4, arm.nv)) * g for n, g in base.items()}
    check_batch(arm, controller, step, 0.3, q0, v0, gains=gains)


@pytest.mark.parametrize("integrator", ["rk4", "euler"])
def test_torque_limit_and_zero_order_hold(paper_arm, integrator):
    """The clipped torque, held for a control period of 5 steps, and PID anti-windup."""
    q0, v0, step, _ = random_case(paper_arm, 5, seed=3)
    pid = pinarm.PID(kp=400.0, ki=200.0, kd=10.0)
    gains = {"kp": np.linspace(100.0, 600.0, 5)}
    check_batch(paper_arm, pid, step, 0.5, q0, v0, gains=gains, integrator=integrator,
                control_dt=5e-3, torque_limit=[8.0, 3.0], dt=1e-3, num_threads=2)  # fmt: skip


def test_per_rollout_plants_and_references(paper_arm):
    """Payloads repeated across rollouts share a pool (two OpenMP threads); each rollout follows
    its own reference."""
    rows = 6
    q0, v0, _, _ = random_case(paper_arm, rows, seed=5)
    light, heavy = paper_arm.with_payload(0.2), paper_arm.with_payload(1.0)
    plants = [light, heavy, paper_arm.with_payload(0.2), heavy, paper_arm, light]
    refs = [
        pinarm.Sinusoid(amplitude=0.2 * (b + 1), frequency=0.5, offset=q0[b]) for b in range(rows)
    ]
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    check_batch(paper_arm, smc, refs, 0.2, q0, v0, plants=plants, num_threads=2)


def test_all_distinct_plants_ur5(ur5):
    """Every rollout on its own plant (a Monte-Carlo over the mass scale) still equals simulate."""
    q0, v0, step, rng = random_case(ur5, 3, seed=11)
    plants = [ur5.with_scaled_masses(s) for s in rng.uniform(0.8, 1.2, 3)]
    ctc = pinarm.ComputedTorquePD(ur5, kp=100.0, kd=20.0)
    check_batch(ur5, ctc, step, 0.3, q0, v0, plants=plants)


def test_a_diverging_rollout_fails_alone(paper_arm):
    """A rollout with an absurd gain blows up; its message names time and joint, others go on."""
    q0 = np.zeros((3, 2))
    step = pinarm.Step([0.5, 0.2], initial=[0.0, 0.0])
    pid = pinarm.PID(kp=50.0, ki=0.0, kd=5.0)
    batch = check_batch(paper_arm, pid, step, 1.0, q0, gains={"kp": [50.0, 1e12, 80.0]}, dt=0.01)
    assert batch.success.tolist() == [True, False, True]
    assert "blew up" in batch.message[1] and np.isfinite(batch.failure_time[1])
    assert np.isnan(batch.failure_time[[0, 2]]).all()


def test_function_controller_runs_per_rollout(paper_arm):
    """A plain function controller falls back to one simulate per rollout, with equal results."""

    def law(t, q, v, ref):
        return 30.0 * (ref.q - q) - 5.0 * v

    q0, v0, step, _ = random_case(paper_arm, 3, seed=2)
    check_batch(paper_arm, law, step, 0.3, q0, v0)


def test_keep_final_and_indices(paper_arm):
    """keep='final' records no trajectory; a list keeps those rollouts only; finals always."""
    q0, v0, step, _ = random_case(paper_arm, 5, seed=8)
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    full = pinarm.simulate_batch(paper_arm, smc, step, 0.2, q0=q0, v0=v0)
    final = pinarm.simulate_batch(paper_arm, smc, step, 0.2, q0=q0, v0=v0, keep="final")
    some = pinarm.simulate_batch(paper_arm, smc, step, 0.2, q0=q0, v0=v0, keep=[4, 1])
    assert final.q.shape == (0, 201, 2) and final.indices.size == 0
    np.testing.assert_array_equal(final.final_q, full.final_q)
    np.testing.assert_array_equal(some.indices, [1, 4])
    np.testing.assert_array_equal(some.q, full.q[[1, 4]])
    np.testing.assert_array_equal(full.final_q, full.q[:, -1])
    assert not full.q.flags.writeable and "rollouts=5" in repr(full)


def test_bad_input(paper_arm):
    """Unknown gains, wrong shapes, per-rollout lists of the wrong length and plants with other
    joints: one clear error naming the argument."""
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    step = pinarm.Step([0.1, 0.1])
    q0 = np.zeros((2, 2))
    run = pinarm.simulate_batch
    with pytest.raises(
        pinarm.ConfigurationError, match="has no gain 'kp'; its gains are: lam, k, phi"
    ):
        run(paper_arm, smc, step, 0.1, q0=q0, gains={"kp": [1.0, 2.0]})
    with pytest.raises(pinarm.ShapeError, match=r"seeds .*expected shape \(2,\), got \(3,\)"):
        run(paper_arm, smc, step, 0.1, q0=q0, sensor=pinarm.Sensor(noise=1e-3), seeds=[1, 2, 3])
    with pytest.raises(pinarm.ShapeError, match=r"friction \(one per rollout\)"):
        run(paper_arm, smc, step, 0.1, q0=q0, friction=[pinarm.Friction(0.1)])
    with pytest.raises(pinarm.ShapeError, match=r"torque_limit \(one row per rollout\)"):
        run(paper_arm, smc, step, 0.1, q0=q0, torque_limit=np.ones((3, 2)))
    with pytest.raises(pinarm.ConfigurationError, match="torque_limit: rollout 1"):
        run(paper_arm, smc, step, 0.1, q0=q0, torque_limit=[[1.0, 1.0], [1.0, -1.0]])
    with pytest.raises(pinarm.ConfigurationError, match="disturbance: rollout 0"):
        run(paper_arm, smc, step, 0.1, q0=q0, disturbance=[lambda t: [0.0], lambda t: [0, 0]])
    with pytest.raises(pinarm.ShapeError, match="q0"):
        run(paper_arm, smc, step, 0.1, q0=np.zeros(2))
    with pytest.raises(pinarm.ShapeError, match="gains"):
        run(paper_arm, smc, step, 0.1, q0=q0, gains={"k": [1.0, 2.0, 3.0]})
    with pytest.raises(pinarm.ConfigurationError, match=r"gains\['phi'\]: every entry must be"):
        run(paper_arm, smc, step, 0.1, q0=q0, gains={"phi": [0.1, 0.0]})
    with pytest.raises(pinarm.ConfigurationError, match="same joints"):
        run(paper_arm, smc, step, 0.1, q0=q0, plants=[paper_arm, pinarm.load_arm("ur5")])
    with pytest.raises(pinarm.ConfigurationError, match="keep"):
        run(paper_arm, smc, step, 0.1, q0=q0, keep=[0, 5])
