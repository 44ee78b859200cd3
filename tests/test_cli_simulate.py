"""``pinarm simulate``: files written, metrics that match closed forms, gains, and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from pinarm.cli import main


def _run(tmp_path: Path, *args: str) -> dict:
    out = tmp_path / "run"
    assert main(["simulate", *args, "--out", str(out)]) == 0
    for name in ("metrics.json", "tracking.png", "error.png", "torque.png"):
        assert (out / name).stat().st_size > 0, name
    with open(out / "metrics.json", encoding="utf-8") as fh:
        return json.load(fh)  # type: ignore[no-any-return]


def test_ctc_step_settles_like_a_critically_damped_system(tmp_path: Path) -> None:
    """CTC with the default ω gives no overshoot and the 2 % settling time of (1 + ωt) e^(−ωt)."""
    w = 4.0
    m = _run(
        tmp_path,
        "--controller",
        "ctc",
        "--bandwidth",
        str(w),
        "--duration",
        "3",
        "--gravity",
        "9.8",
    )
    assert m["success"] is True
    assert m["setup"]["gains"] == {"kp": w * w, "kd": 2 * w}
    t_settle = brentq(lambda t: (1 + w * t) * math.exp(-w * t) - 0.02, 0.1, 5.0)
    for info in m["step_info"]:
        assert info["overshoot"] == pytest.approx(0.0, abs=1e-6)
        assert info["settling_time"] == pytest.approx(t_settle, abs=3e-3)
    assert m["tracking"]["max"] == pytest.approx([0.5, 0.5])  # the initial step of ±0.5 rad


def test_explicit_gains_override_the_defaults(tmp_path: Path) -> None:
    """Gains given on the command line reach the controller; the others keep their defaults."""
    m = _run(
        tmp_path, "--controller", "smc", "--lam", "3", "--k", "2,4", "--reference", "sine",
        "--duration", "0.5", "--switching", "tanh",
    )  # fmt: skip
    gains = m["setup"]["gains"]
    assert gains["lam"] == 3.0 and gains["k"] == [2.0, 4.0] and gains["switching"] == "tanh"
    assert gains["phi"] == pytest.approx(25.0 / 25.0)  # default Φ = ω²/(5ω) with ω = 5
    assert m["setup"]["controller_name"] == "SMC (tanh)"


def test_torque_limit_and_payload_are_applied(tmp_path: Path) -> None:
    """With a torque limit the reported peak torque never exceeds it, payload or not."""
    m = _run(
        tmp_path, "--controller", "pid", "--reference", "pick-place", "--move-time", "0.3",
        "--dwell-time", "0.1", "--torque-limit", "5,2", "--payload", "0.2",
    )  # fmt: skip
    assert m["setup"]["duration"] == pytest.approx(3 * 0.4 - 0.1 + 1.0)
    assert np.all(np.array(m["torque"]["peak"]) <= [5.0, 2.0])
    assert "chattering" in m["torque"] and "step_info" not in m


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--target", "1,2,3"], "--target: expected 1 or 2 numbers"),
        (["--dt", "0"], "dt: must be a finite time > 0"),
        (["--phi", "0"], "phi"),
        (["--torque-limit", "lots"], "--torque-limit"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], words: str
) -> None:
    """Bad options end with exit status 2 and one line on stderr that says what is wrong."""
    assert main(["simulate", *args, "--duration", "0.01", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err
