"""The example scripts run as a user would run them, and show what they say they show."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pinarm

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def _load(name: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_example_runs(script: Path, tmp_path: Path) -> None:
    """``python examples/NAME.py OUT`` exits 0 from a folder outside the checkout."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "out")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip(), "an example prints what it shows"


def test_custom_controller_cancels_gravity(paper_arm: pinarm.Arm) -> None:
    """The example's gravity-compensated PD holds a step with no steady-state error, no integral."""
    example = _load("custom_controller")
    arm = paper_arm
    target = np.array([0.7, -0.4])
    controller = example.GravityCompensatedPD(arm, kp=60.0, kd=15.0)
    result = pinarm.simulate(arm, controller, pinarm.Step(target), duration=6.0, q0=[0.0, 0.0])
    np.testing.assert_allclose(result.q[-1], target, atol=1e-8)


def test_ur5_example_writes_its_figure(tmp_path: Path) -> None:
    """The UR5 example writes its error and torque figure as a PNG."""
    _load("ur5_tracking").main(tmp_path)
    png = tmp_path / "ur5_tracking.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
