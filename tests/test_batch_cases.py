"""simulate_batch beyond the basic equality: bit-for-bit runs, the per-rollout fallback, memory,
references per rollout, and a pickled batch input."""

from __future__ import annotations

import pickle
import tracemalloc

import numpy as np
import pytest

import pinarm
from pinarm.arm.robots import default_urdf
from pinarm.controllers.factory import default_gains
from test_batch import check_batch, random_case


@pytest.mark.parametrize("arm_name", ["paper_arm", "ur5", "panda"])
def test_bit_for_bit_with_simulate(request, arm_name):
    """Without transcendental functions in the law (SMC with sat, PID, CTC), each rollout is
    simulate's run to the last bit: the same operations, ABA in the same convention."""
    arm = request.getfixturevalue(arm_name)
    q0, v0, step, _ = random_case(arm, 3, seed=4)
    for controller in (
        pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat"),
        pinarm.PID(**default_gains(arm, "pid")),
        pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0),
    ):
        batch = pinarm.simulate_batch(arm, controller, step, 0.2, q0=q0, v0=v0)
        for b in range(3):
            run = pinarm.simulate(arm, controller, step, 0.2, q0=q0[b], v0=v0[b])
            np.testing.assert_array_equal(batch.q[b], run.q)
            np.testing.assert_array_equal(batch.tau[b], run.tau)


def test_continuous_joints_run_per_rollout(tmp_path):
    """An arm with continuous joints (nq = 4, nv = 2) takes the per-rollout path, gains and all."""
    path = tmp_path / "continuous.urdf"
    path.write_text(default_urdf().read_text().replace('type="revolute"', 'type="continuous"'))
    arm = pinarm.load_arm(path)
    assert (arm.nq, arm.nv) == (4, 2)
    angles = np.array([[0.1, -0.2], [3.0, 0.5], [-3.0, 0.0]])
    step = pinarm.Step([0.4, 0.3], initial=[0.0, 0.0])
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    batch = check_batch(arm, smc, step, 0.2, angles, gains={"k": [10.0, 20.0, 30.0]})
    assert batch.q.shape == (3, 201, 2) and batch.final_q.shape == (3, 2)
    assert batch.configuration.shape == (3, 201, 4)
    np.testing.assert_allclose(np.cos(batch.q[..., 0]), batch.configuration[..., 0], atol=1e-12)


def test_keep_final_holds_no_trajectory():
    """keep='final' allocates nothing of size B × N: its peak memory is far below one (B, N, nv)."""
    arm = pinarm.load_arm(gravity=9.8)
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    rows, duration = 64, 2.0
    q0 = np.zeros((rows, 2))
    one_array = rows * (int(duration / 1e-3) + 1) * arm.nv * 8  # 2 MB
    tracemalloc.start()
    batch = pinarm.simulate_batch(arm, smc, pinarm.Step([0.3, 0.2]), duration, q0=q0, keep="final")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert batch.success.all() and batch.q.shape == (0, 2001, 2)
    assert peak < one_array / 8, f"peak {peak} B vs one trajectory array {one_array} B"


def test_too_many_kept_samples_are_refused():
    """Trajectories beyond the memory bound are refused up front, with what to do instead."""
    arm = pinarm.load_arm()
    with pytest.raises(pinarm.ConfigurationError, match="keep='final'"):
        pinarm.simulate_batch(arm, pinarm.ZeroTorque(), None, 1000.0, q0=np.zeros((200, 2)))


def test_references_per_rollout_and_none(paper_arm):
    """A Quintic per rollout, plain functions, and reference=None (each holds its start)."""
    q0, v0, _, _ = random_case(paper_arm, 3, seed=9)
    refs = [pinarm.Quintic(q0[b], q0[b] + 0.3, duration=0.2) for b in range(3)]
    pid = pinarm.PID(kp=80.0, ki=5.0, kd=10.0)
    check_batch(paper_arm, pid, refs, 0.3, q0, v0)
    batch = check_batch(paper_arm, pid, None, 0.2, q0, v0)
    np.testing.assert_array_equal(batch.q_ref[:, 0], q0)

    def wave(t):
        return (np.array([0.1 * np.sin(t), 0.0]), np.array([0.1 * np.cos(t), 0.0]), np.zeros(2))

    check_batch(paper_arm, pid, wave, 0.2, q0, v0)


def test_sliding_variable_held_between_control_updates(ur5):
    """With control_dt = 4 dt the torque and s change only every fourth sample."""
    q0, v0, step, _ = random_case(ur5, 3, seed=6)
    smc = pinarm.SlidingMode(ur5, lam=5.0, k=20.0, phi=0.2, switching="tanh")
    batch = check_batch(ur5, smc, step, 0.2, q0, v0, control_dt=4e-3, torque_limit="urdf")
    np.testing.assert_array_equal(batch.s[:, 1:4], np.repeat(batch.s[:, :1], 3, axis=1))


def test_batch_inputs_survive_pickling(panda):
    """A pickled arm, plants and controller give the same batch (what a process pool runs)."""
    q0, v0, step, _ = random_case(panda, 3, seed=12)
    plants = [panda.with_payload(0.5), panda, panda.with_payload(0.5)]
    smc = pinarm.SlidingMode(panda, lam=5.0, k=20.0, phi=0.2)
    args = (panda, smc, step, plants)
    expected = pinarm.simulate_batch(panda, smc, step, 0.1, q0=q0, v0=v0, plants=plants)
    arm2, smc2, step2, plants2 = pickle.loads(pickle.dumps(args))
    got = pinarm.simulate_batch(arm2, smc2, step2, 0.1, q0=q0, v0=v0, plants=plants2)
    np.testing.assert_array_equal(got.q, expected.q)
    assert pickle.loads(pickle.dumps(got)).message == got.message


def test_one_rollout(ur5):
    """B = 1 (run as simulate) and its keep='final' (stepped as a batch) end in the same state."""
    q0, v0, step, _ = random_case(ur5, 1, seed=13)
    smc = pinarm.SlidingMode(ur5, lam=5.0, k=20.0, phi=0.2)
    batch = check_batch(ur5, smc, step, 0.2, q0, v0, gains={"k": [30.0]})
    final = pinarm.simulate_batch(
        ur5, smc, step, 0.2, q0=q0, v0=v0, gains={"k": [30.0]}, keep="final"
    )
    np.testing.assert_array_equal(final.final_q, batch.final_q)
    assert final.message == batch.message


def test_two_threads_on_a_larger_batch(paper_arm):
    """40 rollouts on two OpenMP threads (both the ABA and the RNEA calls split) equal simulate."""
    q0, v0, step, rng = random_case(paper_arm, 40, seed=21)
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    gains = {"lam": rng.uniform(2.0, 8.0, 40)}
    check_batch(paper_arm, smc, step, 0.05, q0, v0, gains=gains, num_threads=2)
