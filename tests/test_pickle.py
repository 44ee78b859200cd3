"""Arms and controllers pickle (for process pools and Dask workers) and simulate identically."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import pinarm

ARMS = ["paper_arm", "ur5", "panda"]


def roundtrip(x):
    return pickle.loads(pickle.dumps(x))


def law(t, q, v, ref):
    """A module-level function controller (picklable by reference)."""
    return 20.0 * (ref.q - q) - 4.0 * v


def controllers(arm):
    return [
        pinarm.PID(kp=60.0, ki=10.0, kd=8.0),
        pinarm.PID(kp=60.0, ki=10.0, kd=8.0, derivative="error", anti_windup=False),
        pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat"),
        pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.2, switching="sign"),
        pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.3, switching="tanh"),
        pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0),
        pinarm.ZeroTorque(),
        pinarm.FunctionController(law),
    ]


def run(arm, controller):
    step = pinarm.Step(arm.angles(arm.neutral()) + 0.2)
    return pinarm.simulate(arm, controller, step, 0.2, torque_limit=50.0)


@pytest.mark.parametrize("name", ARMS)
def test_arm_roundtrip_keeps_model_and_variants(request, name):
    """A pickled arm has an equal model, fresh data, and payload / mass-scale variants survive."""
    arm = request.getfixturevalue(name)
    for original in (arm, arm.with_payload(1.5), arm.with_scaled_masses(1.2)):
        copy = roundtrip(original)
        assert copy.model == original.model
        assert copy.data is not original.data and copy.link_masses == original.link_masses
        assert (copy.name, copy.ee_frame, copy.joint_names) == (
            original.name, original.ee_frame, original.joint_names,
        )  # fmt: skip
        q = arm.neutral() + 0.1
        np.testing.assert_array_equal(copy.mass_matrix(q), original.mass_matrix(q))
        np.testing.assert_array_equal(copy.gravity(q), original.gravity(q))


def test_pickled_arm_loads_its_geometry(ur5):
    """The geometry is rebuilt from the URDF text after unpickling (meshes included)."""
    copy = roundtrip(ur5.with_payload(0.5))
    assert copy.visual_model.ngeoms == ur5.visual_model.ngeoms > 0
    assert copy.collision_model.ngeoms == ur5.collision_model.ngeoms


@pytest.mark.parametrize("name", ARMS)
def test_pickled_controllers_simulate_identically(request, name):
    """Every controller kind, pickled and unpickled (with a pickled arm), gives the same run."""
    arm = request.getfixturevalue(name)
    for controller in controllers(arm):
        expected = run(arm, controller)
        arm2, controller2 = roundtrip((arm, controller))
        got = run(arm2, controller2)
        for field in ("q", "v", "tau"):
            np.testing.assert_array_equal(getattr(got, field), getattr(expected, field))


def test_model_based_controller_keeps_its_model_arm(paper_arm):
    """A pickled SMC still believes its own (payload-free) model, and its data is fresh."""
    plant = paper_arm.with_payload(1.0)
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    copy = roundtrip(smc)
    assert copy.model == paper_arm.model and copy.model != plant.model
    assert copy.model is copy.model_arm.model and copy.data is not smc.data
    np.testing.assert_array_equal(run(plant, copy).q, run(plant, smc).q)


def test_a_mimic_arm_pickles_and_runs_in_a_batch(panda) -> None:
    """Panda's second finger mimics the first: Pinocchio 4.1 unpickles such a model into one that
    crashes CRBA, and its *InParallel algorithms crash on it, so pinarm rebuilds the model on
    unpickling and runs such an arm's batch one simulate per rollout. Checked in a child process,
    so that a regression fails this test instead of killing the suite."""
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(
        """
        import pickle, numpy as np, pinarm
        arm = pinarm.load_arm("panda")
        twin = pickle.loads(pickle.dumps(arm))
        smc = pickle.loads(pickle.dumps(pinarm.SlidingMode(arm, lam=5.0, k=5.0, phi=0.2)))
        q = twin.angles(twin.neutral()) + 0.1
        assert np.array_equal(twin.mass_matrix(q), arm.mass_matrix(q))
        step = pinarm.Step(q)
        one = pinarm.simulate(arm, smc, step, 0.05)
        batch = pinarm.simulate_batch(arm, smc, step, 0.05, q0=np.tile(q - 0.1, (2, 1)))
        assert one.success and batch.success.all()
        assert np.abs(batch.q[1] - one.q).max() < 1e-10
        print("ok")
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]
