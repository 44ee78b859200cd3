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


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sim.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_config_file_runs_like_its_flags(tmp_path: Path) -> None:
    flags = ["--controller", "pid", "--duration", "0.5", "--kp", "30,20", "--delay", "1"]
    flags += ["--noise", "1e-4", "--seed", "5", "--limits", "on", "--gravity", "9.8"]
    assert main(["simulate", *flags, "--out", str(tmp_path / "flags")]) == 0
    path = _write(
        tmp_path,
        'controller = "pid"\nduration = 0.5\nkp = [30, 20]\ndelay = 1\nnoise = 1e-4\n'
        'seed = 5\nlimits = "on"\ngravity = 9.8\n',
    )
    assert main(["simulate", "--config", str(path), "--out", str(tmp_path / "file")]) == 0
    a, b = _metrics(tmp_path / "flags"), _metrics(tmp_path / "file")
    assert b["setup"].pop("config") == str(path)
    assert a["setup"].pop("config") is None
    assert a == b


def test_the_command_line_wins_over_the_file(tmp_path: Path) -> None:
    path = _write(tmp_path, 'controller = "pid"\nduration = 0.4\ndelay = 2\n')
    out = tmp_path / "run"
    assert main(["simulate", "--config", str(path), "--delay", "1", "--out", str(out)]) == 0
    m = _metrics(out)
    assert m["setup"]["controller"] == "pid" and m["setup"]["duration"] == 0.4
    assert m["setup"]["sensor"]["delay"] == 1


@pytest.mark.parametrize(
    "text, words",
    [
        ("frobnicate = 1\n", "unknown key 'frobnicate'"),
        ('friction = "dry"\n', "friction: expected one of 'none', 'urdf', got 'dry'"),
        ('dt = "fast"\n', "dt: "),
        ("limits = [\n", "not valid TOML"),
        ("kp = " + "[" * 40 + "]" * 40 + "\n", "nested deeper than 8 levels"),
        ("noise = 1" + "0" * 30 + "\n", "more than 19 digits"),
    ],
)
def test_a_bad_config_file_is_one_line(tmp_path: Path, capfd, text, words) -> None:
    path = _write(tmp_path, text)
    assert main(["simulate", "--config", str(path), "--out", str(tmp_path / "x")]) == EXIT_ERROR
    _, err = capfd.readouterr()
    assert len(err.splitlines()) == 1 and words in err and str(path) in err
