"""Hostile arguments to simulate, the arm, the recorder and the study's config reader, each run in
a child process with a memory limit and a timeout: every one ends in a result, a PinarmError, or a
run with ``success=False`` and a message naming the time and the culprit — never a crash, a hang
or a raw exception."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
from sandbox import run_cases

SETUP = """
import numpy as np
arm = pinarm.load_arm()
step = pinarm.Step([0.5, 0.2])
zero = lambda t, q, v, ref: np.zeros(2)
def late(good, bad, t0=0.005):
    return lambda *a: good(*a) if a[0] < t0 else bad(*a)
"""

RUNS = {
    # (code, expected outcome, text the message or the result must hold)
    "duration_1e308": ("pinarm.simulate(arm, zero, step, duration=1e308)", "error", "samples"),
    "dt_1e-320": ("pinarm.simulate(arm, zero, step, duration=1, dt=1e-320)", "error", "memory"),
    "control_dt_1e308": (
        "pinarm.simulate(arm, zero, step, duration=1, control_dt=1e308)",
        "error",
        "control_dt",
    ),
    "memory_of_a_run": (
        "pinarm.simulate(arm, zero, step, duration=4e4, dt=1e-3)",
        "error",
        "GiB of memory",
    ),
    "torque_limit_inf": (
        "result = pinarm.simulate(arm, zero, step, duration=0.01, torque_limit=np.inf).success",
        "ok",
        "True",
    ),
    "torque_limit_inf_one_joint": (
        "result = pinarm.simulate(arm, zero, step, duration=0.01, torque_limit=[np.inf, 1]).success",
        "ok",
        "True",
    ),
    "controller_none_later": (
        "r = pinarm.simulate(arm, late(zero, lambda *a: None), step, duration=0.01)\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "t = 0.005 s the controller",
    ),
    "controller_shape_later": (
        "r = pinarm.simulate(arm, late(zero, lambda *a: np.zeros(3)), step, duration=0.01)\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: at t = 0.005 s the controller",
    ),
    "reference_none_later": (
        "ok = lambda t: (np.zeros(2), np.zeros(2), np.zeros(2))\n"
        "r = pinarm.simulate(arm, zero, late(ok, lambda t: None), duration=0.01)\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: at t = 0.005 s the reference",
    ),
    "reference_nan_later": (
        "ok = lambda t: (np.zeros(2), np.zeros(2), np.zeros(2))\n"
        "bad = lambda t: (np.full(2, np.nan), np.zeros(2), np.zeros(2))\n"
        "r = pinarm.simulate(arm, zero, late(ok, bad), duration=0.01)\n"
        "result = f'{r.success}: {r.message} {np.isfinite(r.q_ref).all()}'",
        "ok",
        "False: at t = 0.005 s the reference became NaN",
    ),
    "disturbance_text_later": (
        "d = late(lambda t: np.zeros(2), lambda t: 'x')\n"
        "r = pinarm.simulate(arm, zero, step, duration=0.01, disturbance=d)\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: at t = 0.005 s the disturbance",
    ),
    "disturbance_shape_later_adaptive": (
        "d = late(lambda t: np.zeros(2), lambda t: np.zeros(5))\n"
        "r = pinarm.simulate(arm, zero, step, duration=0.01, disturbance=d, integrator='adaptive')\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: at t = 0.005 s the disturbance",
    ),
    "adaptive_nan_torque": (
        "bad = late(zero, lambda *a: np.full(2, np.nan))\n"
        "r = pinarm.simulate(arm, bad, step, duration=0.02, integrator='adaptive')\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: the torque on joint",
    ),
    "adaptive_gains_1e12": (
        "pid = pinarm.PID(kp=1e12, kd=1e12, ki=0)\n"
        "r = pinarm.simulate(arm, pid, step, duration=1.0, integrator='adaptive')\n"
        "result = f'{r.success}: {r.message}'",
        "ok",
        "False: ",
    ),
    "random_configuration_limits_beyond_pi": (
        "txt = open(pinarm.arm.default_urdf()).read()\n"
        "import re\n"
        'txt = re.sub(r\'lower="[^"]*"\', \'lower="4"\', txt)\n'
        'txt = re.sub(r\'upper="[^"]*"\', \'upper="5"\', txt)\n'
        "a = pinarm.arm.arm_from_document(pinarm.arm.parse_urdf(txt))\n"
        "q = a.random_configuration(np.random.default_rng(0))\n"
        "result = bool(((q >= 4) & (q <= 5)).all())",
        "ok",
        "True",
    ),
    "gravity_1e200": ("pinarm.load_arm(gravity=1e200)", "error", "gravity"),
    "forward_dynamics_1e300": (
        "arm.forward_dynamics([1e300] * 2, [1e300] * 2, [1e300] * 2)",
        "error",
        "overflowed",
    ),
    "kinetic_energy_1e300": ("arm.kinetic_energy([0, 0], [1e300] * 2)", "error", "overflowed"),
    "record_speed_1e-6": (
        "r = pinarm.simulate(arm, zero, step, duration=0.1)\n"
        "import pinarm.viz\npinarm.viz.record(arm, r, speed=1e-6)",
        "error",
        "frames",
    ),
    "record_span_1e9": (
        "import pinarm.viz\npinarm.viz.record(arm, [0.0, 1e9], np.zeros((2, 2)))",
        "error",
        "frames",
    ),
}


def _configs(folder: Path) -> dict[str, tuple[str, str, str]]:
    texts: dict[str, bytes] = {
        "latin1": "[arm]\n# café\ngravity = 9.8\n".encode("latin-1"),
        "utf16": "[arm]\ngravity = 9.8\n".encode("utf-16"),
        "nested_5000": b"[arm]\ngravity = " + b"[" * 5000 + b"]" * 5000 + b"\n",
        "int_400_digits": b"[arm]\ngravity = 1" + b"0" * 400 + b"\n",
        "control_dt_1e308": b"[simulation]\ncontrol_dt = 1e308\n",
        "target_1e308": b"[poses]\npick = [1e308, 0.0]\n",
        "not_toml": b"[arm\n",
    }
    cases = {}
    for name, data in texts.items():
        path = folder / f"{name}.toml"
        path.write_bytes(data)
        cases[f"config_{name}"] = (f"pinarm.study.load_config({str(path)!r})", "error", "")
    os.mkfifo(folder / "fifo.toml")
    big = folder / "big.toml"
    with big.open("wb") as fh:
        fh.truncate(2**30)
    for name, path in (("fifo", folder / "fifo.toml"), ("device", "/dev/zero"), ("huge", big)):
        cases[f"config_{name}"] = (f"pinarm.study.load_config({str(path)!r})", "error", "")
    return cases


def _cases(folder: Path) -> dict[str, tuple[str, str, str]]:
    cases = {
        name: (SETUP + code, outcome, needle) for name, (code, outcome, needle) in RUNS.items()
    }
    cases.update(_configs(folder))
    return cases


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    cases = _cases(tmp_path_factory.mktemp("hostile_inputs"))
    results = run_cases(
        {name: code for name, (code, _, _) in cases.items()}, preload=("pinarm.study",)
    )
    return {name: (results[name], outcome, needle) for name, (_, outcome, needle) in cases.items()}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "case" in metafunc.fixturenames:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            metafunc.parametrize("case", sorted(_cases(Path(tmp))))


def test_case_ends_in_a_result_or_a_named_error(outcomes: dict[str, Any], case: str) -> None:
    result, outcome, needle = outcomes[case]
    assert result["outcome"] in ("ok", "error"), result  # never a crash, hang or raw exception
    assert result["outcome"] == outcome, result
    assert needle in (result.get("message") or result.get("result") or ""), result
    if outcome == "error":
        assert result["seconds"] < 1.0, result
        assert "\n" not in result["message"] and len(result["message"]) < 400, result
