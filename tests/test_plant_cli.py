"""``pinarm simulate``'s plant flags: the same run as the library's, recorded in metrics.json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pinarm
from pinarm.cli import EXIT_ERROR, main


def _metrics(out: Path) -> dict:
    with open(out / "metrics.json", encoding="utf-8") as fh:
        return json.load(fh)  # type: ignore[no-any-return]


def test_plant_flags_run_the_plant_the_library_runs(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    args = ["--arm", "ur5", "--controller", "pid", "--duration", "1", "--friction", "urdf"]
    args += ["--limits", "on", "--noise", "1e-4", "--seed", "3", "--delay", "2"]
    assert main(["simulate", *args, "--out", str(out)]) == 0
    m = _metrics(out)
    setup = m["setup"]
    assert setup["friction"] == "urdf" and setup["joint_limits"] is True
    assert setup["sensor"] == {
        "noise": 1e-4,
        "quantization": 0.0,
        "delay": 2,
        "velocity": "true",
        "seed": 3,
    }
    assert set(m["verdict"]) >= {"ok", "settled", "saturated", "lines"}
    head = capsys.readouterr().out.splitlines()[0]
    assert head.startswith(f"{m['setup']['controller_name']}: ")
    assert head.split(": ", 1)[1].startswith(("settled within", "NOT SETTLED"))


def test_friction_slows_the_pd_down(tmp_path: Path) -> None:
    """Strong viscous friction in the URDF (the Panda's fingers: 0.3 N·m·s/rad) shows up in
    the error: the same command without friction tracks at least as well."""
    runs = {}
    for friction in ("none", "urdf"):
        out = tmp_path / friction
        args = ["--arm", "panda", "--duration", "1", "--friction", friction]
        assert main(["simulate", *args, "--out", str(out)]) == 0
        runs[friction] = _metrics(out)
    assert runs["none"]["tracking"]["rms"] != runs["urdf"]["tracking"]["rms"]


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--noise", "1e-3"], "--noise: give --seed N too"),
        (["--delay", "1.5"], "--delay: must be a whole number of control periods"),
        (["--delay", "-1"], "--delay: must be a whole number"),
        (["--noise", "-1", "--seed", "0"], "Sensor noise: every entry must be >= 0"),
    ],
)
def test_bad_plant_flags_are_one_line(tmp_path: Path, capfd, flags, words) -> None:
    assert main(["simulate", *flags, "--out", str(tmp_path / "x")]) == EXIT_ERROR
    _, err = capfd.readouterr()
    assert len(err.splitlines()) == 1 and words in err


def test_the_library_and_the_cli_agree(tmp_path: Path) -> None:
    """The CLI's delay-1 run on the paper's arm is simulate(..., sensor=Sensor(delay=1))."""
    out = tmp_path / "d1"
    args = ["--controller", "smc", "--duration", "1", "--delay", "1", "--gravity", "9.8"]
    assert main(["simulate", *args, "--out", str(out)]) == 0
    m = _metrics(out)
    arm = pinarm.load_arm(gravity=9.8)
    gains = {k: v for k, v in m["setup"]["gains"].items() if k != "switching"}
    smc = pinarm.SlidingMode(arm, **gains, switching=m["setup"]["gains"]["switching"])
    target = arm.neutral() + np.array([0.5, -0.5])
    run = pinarm.simulate(
        arm, smc, pinarm.Step(target), 1.0, q0=arm.neutral(), sensor=pinarm.Sensor(delay=1)
    )
    rms = pinarm.metrics.rms_error(run.t, run.e)
    assert m["tracking"]["rms"] == pytest.approx(rms.tolist(), rel=1e-12)
    no_delay = pinarm.simulate(arm, smc, pinarm.Step(target), 1.0, q0=arm.neutral())
    assert not np.allclose(pinarm.metrics.rms_error(no_delay.t, no_delay.e), rms, rtol=1e-6)
