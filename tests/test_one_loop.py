"""One loop: simulate and every rollout of simulate_batch equal the baseline's simulate (f9b2c64,
before the two simulators were merged) to 1e-10, over every controller kind × four arms × the
plant options (see tests/baseline17/README.md for the fixture and how it was made)."""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pinarm

HERE = Path(__file__).resolve().parent / "baseline17"
sys.path.insert(0, str(HERE))
from cases import arrays, cases, options, reference, start_pose  # noqa: E402

TOL = 1e-10
FIXTURE = np.load(HERE / "simulate_f9b2c64.npz")
CASES = dict(cases())


def assert_matches(name: str, result: pinarm.SimulationResult) -> None:
    """``result`` equals the baseline's run of case ``name`` in every stored array."""
    got = arrays(result)
    stored = {k.rsplit("/", 1)[1] for k in FIXTURE.files if k.startswith(name + "/")}
    assert set(got) | {"message", "events"} == stored, name
    for field, value in got.items():
        np.testing.assert_allclose(
            value, FIXTURE[f"{name}/{field}"], TOL, TOL, err_msg=f"{name} {field}"
        )
    assert result.message == str(FIXTURE[f"{name}/message"]), name
    events = np.array([(e.t, e.joint, e.kind, e.value) for e in result.events], dtype=object)
    np.testing.assert_array_equal(events.astype(str), FIXTURE[f"{name}/events"], err_msg=name)


@pytest.mark.parametrize("name", sorted(CASES))
def test_simulate_equals_the_baseline(name: str) -> None:
    """simulate (= simulate_batch at B = 1) gives the baseline simulate's numbers, message and
    events for every controller kind, arm and plant option."""
    assert_matches(name, pinarm.simulate(**CASES[name]))


def _batch_of(name: str, rows: int = 3) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """simulate_batch's arguments: row 0 is case ``name``; rows 1.. draw their own start, velocity,
    reference and plant options (per-rollout lists), as separate simulate cases."""
    base = CASES[name]
    arm = base["arm"]
    option = name.rsplit("/", 1)[1]
    singles = [base]
    for b in range(1, rows):
        rng = np.random.default_rng([b, len(name)])
        start = start_pose(arm, rng)
        kind = name.split("/")[1]
        ref = base["reference"] if kind == "osc" else reference(arm, kind, start, rng)
        q0 = base["q0"] if kind == "osc" else start
        one = dict(base, q0=q0, v0=rng.uniform(-0.2, 0.2, arm.nv), reference=ref)
        one.update(options(option, arm, rng))
        singles.append(one)
    batch = {k: v for k, v in base.items() if k not in ("q0", "v0", "reference")}
    batch["q0"] = np.array([s["q0"] for s in singles])
    batch["v0"] = np.array([s["v0"] for s in singles])
    batch["reference"] = [s["reference"] for s in singles]
    for key in ("friction", "disturbance"):
        if key in base:
            batch[key] = [s[key] for s in singles]
    if "sensor" in base:
        batch["sensor"] = [s["sensor"] for s in singles]
    if "torque_limit" in base:
        batch["torque_limit"] = np.array([s["torque_limit"] for s in singles])
    return batch, singles


@pytest.mark.parametrize("name", sorted(CASES)[::2])
def test_every_rollout_of_a_batch_equals_simulate(name: str) -> None:
    """A batch of three rollouts with per-rollout starts, references, friction, sensors (seeds),
    disturbances and torque limits: rollout 0 is the baseline's run, each rollout equals its own
    simulate, and ``batch[b]`` shares the batch's arrays (no copy)."""
    kwargs, singles = _batch_of(name)
    batch = pinarm.simulate_batch(**kwargs)
    assert_matches(name, batch[0])
    for b in (1, 2):
        run = pinarm.simulate(**singles[b])
        got, want = arrays(batch[b]), arrays(run)
        assert got.keys() == want.keys()
        for field in got:
            np.testing.assert_allclose(got[field], want[field], TOL, TOL, err_msg=f"{b} {field}")
        assert batch[b].message == run.message and batch[b].events == run.events
    view = batch.rollout(1)
    assert np.shares_memory(view.q, batch.q) and np.shares_memory(view.v, batch.v)


def test_batch_of_one_arm_over_options_steps_together() -> None:
    """Rollouts of the paper's arm with per-rollout gains run vectorised and equal simulate with
    those gains, bit for bit without transcendental functions (PID, SMC with sat)."""
    groups: dict[str, list[str]] = defaultdict(list)
    for name in CASES:
        arm, kind, option = name.split("/")
        if arm == "paper" and kind in ("pid", "smc-sat") and option in ("ideal", "torque_limit"):
            groups[kind].append(name)
    for kind, names in groups.items():
        kwargs, singles = _batch_of(names[0], rows=4)
        gain = "kp" if kind == "pid" else "k"
        values = np.array([5.0, 10.0, 20.0, 40.0])
        batch = pinarm.simulate_batch(**kwargs, gains={gain: values})
        template = kwargs["controller"]
        for b in range(4):
            if kind == "pid":
                ctl = pinarm.PID(kp=values[b], ki=template.ki, kd=template.kd)
            else:
                ctl = pinarm.SlidingMode(template.model_arm, lam=template.lam, k=values[b],
                                         phi=template.phi, switching="sat")  # fmt: skip
            run = pinarm.simulate(**dict(singles[b], controller=ctl))
            np.testing.assert_array_equal(batch[b].q, run.q)
            np.testing.assert_array_equal(batch[b].tau, run.tau)


def test_sensor_seeds_give_each_rollout_its_own_noise(paper_arm) -> None:
    """seeds=[...] makes rollout b's noise simulate's with Sensor(seed=seeds[b])."""
    sensor = pinarm.Sensor(noise=1e-3, seed=0)
    pid = pinarm.PID(kp=100.0, ki=0.0, kd=20.0)
    step = pinarm.Step([0.3, 0.2])
    q0 = np.zeros((3, 2))
    batch = pinarm.simulate_batch(paper_arm, pid, step, 0.05, q0=q0, sensor=sensor, seeds=[4, 5, 6])
    for b, seed in enumerate((4, 5, 6)):
        run = pinarm.simulate(paper_arm, pid, step, 0.05, q0=q0[b],
                              sensor=pinarm.Sensor(noise=1e-3, seed=seed))  # fmt: skip
        np.testing.assert_array_equal(batch[b].q_measured, run.q_measured)
    assert not np.allclose(batch[0].q_measured, batch[1].q_measured)


def test_rollout_of_a_trajectory_not_kept_is_refused(paper_arm) -> None:
    """batch[b] of a rollout whose trajectory was not kept: one line naming keep."""
    batch = pinarm.simulate_batch(paper_arm, pinarm.ZeroTorque(), None, 0.01, q0=np.zeros((3, 2)),
                                  keep=[1])  # fmt: skip
    assert batch[1].q.shape == (11, 2)
    with pytest.raises(IndexError, match="rollout 0: its trajectory was not kept"):
        batch.rollout(0)
    with pytest.raises(IndexError, match=r"expected an index in 0..2"):
        batch[3]


def test_default_threads_is_one_unless_the_environment_says(monkeypatch) -> None:
    """One plant thread by default (OpenMP's spin collapses a busy machine); PINARM_NUM_THREADS
    sets it, capped at OpenMP's maximum, and a bad value is one clear line."""
    from pinarm.simulation.batch import default_threads

    monkeypatch.delenv("PINARM_NUM_THREADS", raising=False)
    assert default_threads() == 1
    monkeypatch.setenv("PINARM_NUM_THREADS", "1")
    assert default_threads() == 1
    monkeypatch.setenv("PINARM_NUM_THREADS", "two")
    with pytest.raises(pinarm.ConfigurationError, match="PINARM_NUM_THREADS: expected a thread"):
        default_threads()


def test_grouped_and_single_plants_step_in_one_batch(paper_arm) -> None:
    """Rows sharing a plant run in one parallel call, a plant of its own by the one-row kernel,
    both in the same batch (with friction and stops): every rollout equals its simulate."""
    heavy, light = paper_arm.with_payload(1.0), paper_arm.with_payload(0.2)
    plants = [heavy, light, heavy, paper_arm.with_payload(0.5), light, heavy]
    rng = np.random.default_rng(7)
    q0 = rng.uniform(-0.5, 0.5, (6, 2))
    v0 = rng.uniform(-0.3, 0.3, (6, 2))
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2, switching="tanh")
    step = pinarm.Step([0.6, -0.4])
    kw = {"friction": pinarm.Friction(0.1, 0.2), "joint_limits": True, "control_dt": 2e-3}
    batch = pinarm.simulate_batch(paper_arm, smc, step, 0.08, q0=q0, v0=v0, plants=plants, **kw)
    for b in range(6):
        run = pinarm.simulate(plants[b], smc, step, 0.08, q0=q0[b], v0=v0[b], **kw)
        got, want = arrays(batch[b]), arrays(run)
        for field in want:
            np.testing.assert_allclose(
                got[field], want[field], 1e-10, 1e-10, err_msg=f"{b} {field}"
            )


def test_a_rollout_that_blows_up_inside_a_control_period_fails_alone(paper_arm) -> None:
    """With the torque held over 5 steps, a rollout that diverges mid-period stops where
    simulate stops it (message, valid samples, last state), and the other rows go on."""
    q0 = np.zeros((20, 2))
    pid = pinarm.PID(kp=50.0, ki=0.0, kd=5.0)
    step = pinarm.Step([0.5, 0.2])
    kp = np.full(20, 60.0)
    kp[[3, 11]] = [1e12, 3e11]
    batch = pinarm.simulate_batch(paper_arm, pid, step, 0.5, q0=q0, dt=0.01, control_dt=0.05,
                                  gains={"kp": kp})  # fmt: skip
    assert (~batch.success).sum() == 2 and not batch.success[[3, 11]].any()
    for b in (3, 11, 0):
        one = pinarm.PID(kp=kp[b], ki=0.0, kd=5.0)
        run = pinarm.simulate(paper_arm, one, step, 0.5, q0=q0[b], dt=0.01, control_dt=0.05)
        assert batch[b].message == run.message and batch.n_valid[b] == len(run.t)
        np.testing.assert_allclose(batch[b].q, run.q, 1e-10, 1e-10)
        np.testing.assert_allclose(batch.final_q[b], run.q[-1], 1e-10, 1e-10)
