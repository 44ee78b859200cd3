"""The cases of the one-loop regression: every controller kind × four arms × the plant options.

This module runs on two versions of pinarm: the baseline commit f9b2c64 (two simulators, before
issue 17), whose :func:`pinarm.simulate` produced ``simulate_f9b2c64.npz`` through
``make_fixture.py``, and today's, whose ``simulate`` and ``simulate_batch`` the test compares with
it. It uses only the public API both versions share.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

import pinarm

DT, DURATION = 1e-3, 0.06
ARMS = ("paper", "ur5", "panda", "mixed")
KINDS = ("pid", "smc-sat", "smc-tanh", "ctc", "zero", "integral-smc", "super-twisting",
         "adaptive-smc", "osc", "function")  # fmt: skip
OPTIONS = ("ideal", "friction", "joint_limits", "sensor", "disturbance", "torque_limit",
           "control_dt", "euler", "all")  # fmt: skip
FIELDS = ("q", "v", "a", "tau", "q_ref", "e")
EVERY = 10
"""The fixture keeps every 10th sample and the last (the state carries every earlier one)."""


def load(name: str) -> pinarm.Arm:
    """The arm ``name``: the paper's two-link arm, UR5, the full Panda (with its mimic finger),
    or ``tests/mixed_arm.py``'s arm (continuous, prismatic and mimic joints)."""
    if name == "paper":
        return pinarm.load_arm(gravity=9.8)
    if name == "mixed":
        import sys

        sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
        from mixed_arm import write_mixed_arm

        folder = Path(tempfile.mkdtemp(prefix="pinarm-mixed-"))
        return pinarm.load_arm(write_mixed_arm(folder))
    return pinarm.load_arm(name, gravity=9.8)


def controller(kind: str, arm: pinarm.Arm, rng: np.random.Generator) -> Any:
    """A controller of ``kind`` with random gains (drawn from ``rng``)."""
    nv = arm.nv
    w = rng.uniform(4.0, 8.0)
    if kind == "pid":
        return pinarm.PID(kp=w * w, ki=rng.uniform(0, 5), kd=2 * w)
    if kind.startswith("smc-"):
        return pinarm.SlidingMode(arm, lam=w, k=rng.uniform(5, 20), phi=0.2, switching=kind[4:])
    if kind == "ctc":
        return pinarm.ComputedTorquePD(arm, kp=w * w, kd=2 * w)
    if kind == "zero":
        return pinarm.ZeroTorque()
    if kind == "integral-smc":
        return pinarm.IntegralSMC(arm, lam=w, ki=rng.uniform(1, 5), k=10.0, phi=0.2)
    if kind == "super-twisting":
        return pinarm.SuperTwistingSMC(arm, lam=w, k1=rng.uniform(2, 6), k2=rng.uniform(2, 6))
    if kind == "adaptive-smc":
        return pinarm.AdaptiveSMC(arm, lam=w, gamma=20.0, eps=0.05, phi=0.2, k0=1.0)
    if kind == "function":
        kp, kd = np.full(nv, w * w), np.full(nv, 2 * w)

        def law(t: float, q: np.ndarray, v: np.ndarray, ref: Any) -> np.ndarray:
            return kp * (ref[0] - q[:nv]) - kd * v  # nq = nv on the arms it runs on

        return law
    raise AssertionError(kind)


def reference(arm: pinarm.Arm, kind: str, start: np.ndarray, rng: np.random.Generator) -> Any:
    if kind == "osc":
        ee = arm.end_effector_position(arm.configuration(start))
        points = [ee, ee + rng.uniform(-0.03, 0.03, 3)]
        return pinarm.CartesianPickAndPlace(arm, None, points, 0.04, 0.01, seed=start)
    lo, hi = arm.joint_limits()
    target = np.clip(start + rng.uniform(-0.3, 0.3, arm.nv), lo + 0.01, hi - 0.01)
    return pinarm.Step(target, initial=start)


def start_pose(arm: pinarm.Arm, rng: np.random.Generator) -> np.ndarray:
    lo, hi = arm.joint_limits()
    lo, hi = np.maximum(lo, -2.5), np.minimum(hi, 2.5)
    return lo + (hi - lo) * rng.uniform(0.3, 0.7, arm.nv)


def options(option: str, arm: pinarm.Arm, rng: np.random.Generator) -> dict[str, Any]:
    """The keyword arguments of simulate for a plant option."""
    nv = arm.nv
    friction = {"friction": pinarm.Friction(viscous=rng.uniform(0.05, 0.2), coulomb=0.1,
                                            armature=rng.uniform(0, 0.05))}  # fmt: skip
    sensor = {"sensor": pinarm.Sensor(noise=1e-4, quantization=0.0 if arm.nq != nv else 1e-4,
                                      delay=1, velocity="filtered", seed=int(rng.integers(1e6)))}  # fmt: skip
    amp, freq = rng.uniform(0.1, 1.0, nv), rng.uniform(1, 5)

    def disturbance(t: float) -> np.ndarray:
        return amp * np.sin(2 * np.pi * freq * t)

    pick = {
        "ideal": {},
        "friction": friction,
        "joint_limits": {"joint_limits": True},
        "sensor": sensor,
        "disturbance": {"disturbance": disturbance},
        "torque_limit": {"torque_limit": rng.uniform(1.0, 5.0, nv)},
        "control_dt": {"control_dt": 3 * DT},
        "euler": {"integrator": "euler"},
    }
    if option == "all":
        out: dict[str, Any] = {}
        for name in ("friction", "joint_limits", "sensor", "disturbance", "torque_limit"):
            out.update(pick[name])
        out["control_dt"] = 2 * DT
        return out
    return pick[option]


def cases() -> Iterator[tuple[str, dict[str, Any]]]:
    """(name, simulate's arguments) of every case, the same on every run."""
    arms = {name: load(name) for name in ARMS}
    for a, name in enumerate(ARMS):
        arm = arms[name]
        for c, kind in enumerate(KINDS):
            if kind == "function" and arm.nq != arm.nv:
                continue
            if kind == "osc" and name in ("paper", "mixed"):
                continue  # a 3-D task needs 3 joints; the mixed arm's tip is its mimic twin
            for o, option in enumerate(OPTIONS):
                # every kind with every option on the paper's arm; elsewhere a rotating third
                if name != "paper" and (c + o + a) % 3:
                    continue
                rng = np.random.default_rng([a, c, o])
                start = start_pose(arm, rng)
                ctl = controller("pid" if kind == "osc" else kind, arm, rng)
                ref = reference(arm, kind, start, rng)
                if kind == "osc":
                    ctl = pinarm.OperationalSpaceController(arm, ref, kp=100.0, kd=20.0)
                kwargs = dict(arm=arm, controller=ctl, reference=ref, duration=DURATION, dt=DT,
                              q0=start, v0=rng.uniform(-0.2, 0.2, arm.nv))  # fmt: skip
                kwargs.update(options(option, arm, rng))
                yield f"{name}/{kind}/{option}", kwargs


def arrays(result: Any) -> dict[str, np.ndarray]:
    """The compared arrays of a SimulationResult: every 10th sample and the last."""
    n = len(result.t)
    rows = np.unique(np.r_[np.arange(0, n, EVERY), n - 1]) if n else np.arange(0)
    names = [*FIELDS, "s", "tau_cmd", "tau_ext", "tau_friction", "q_measured", "v_measured"]
    if result.configuration is not result.q and result.configuration.shape != result.q.shape:
        names.append("configuration")
    out = {"n": np.array(n)}
    for f in names:
        if getattr(result, f) is not None:
            out[f] = np.asarray(getattr(result, f))[rows]
    return out
