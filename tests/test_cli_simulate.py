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
    assert m["setup"]["gains"] == {"kp": [w * w] * 2, "kd": [2 * w] * 2}
    t_settle = brentq(lambda t: (1 + w * t) * math.exp(-w * t) - 0.02, 0.1, 5.0)
    for info in m["step_info"]:
        assert info["overshoot"] == pytest.approx(0.0, abs=1e-6)
        assert info["settling_time"] == pytest.approx(t_settle, abs=3e-3)
    assert m["tracking"]["max"] == pytest.approx([0.5, 0.5])  # the initial step of ±0.5 rad


def test_explicit_gains_override_the_defaults(tmp_path: Path) -> None:
    """Gains given on the command line reach the controller; the others keep the named rule's."""
    m = _run(
        tmp_path, "--controller", "smc", "--lam", "3", "--k", "2,4", "--reference", "sine",
        "--duration", "0.5", "--switching", "tanh", "--gain-rule", "bandwidth",
    )  # fmt: skip
    gains = m["setup"]["gains"]
    assert gains["lam"] == 3.0 and gains["k"] == [2.0, 4.0] and gains["switching"] == "tanh"
    assert gains["phi"] == pytest.approx([25.0 / 25.0] * 2)  # the rule's Φ = ω²/(5ω), ω = 5
    assert m["setup"]["gain_rule"] == {"rule": "bandwidth", "bandwidth": 5.0, "given": ["lam", "k"]}
    assert m["setup"]["controller_name"] == "SMC (tanh)"


def _paper_arm_extremes(g: float, payload: float, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """From the closed-form model (not Pinocchio): J_i = max M_ii and F_i = max |M⁻¹ Δg| +
    |M⁻¹| d over the 73 × 73 grid on [−π, π]², Δg the gravity of a point payload at the tip."""
    from pinarm import analytic

    arm = analytic.TwoLinkParameters(g=g)
    loaded = analytic.TwoLinkParameters(g=g, m2=arm.m2 + payload, lc2=arm.l2)
    axis = np.linspace(-np.pi, np.pi, 73)
    inertia, uncertainty = np.zeros(2), np.zeros(2)
    for q in ((a, b) for a in axis for b in axis):
        m_inv = np.linalg.inv(analytic.mass_matrix(q, arm))
        inertia = np.maximum(inertia, np.diag(analytic.mass_matrix(q, arm)))
        dg = analytic.gravity(q, loaded) - analytic.gravity(q, arm)
        uncertainty = np.maximum(uncertainty, np.abs(m_inv @ dg) + np.abs(m_inv) @ d)
    return inertia, uncertainty


def test_default_gains_follow_the_design_rules(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """By default the gains are the study's design rules, checked against the closed-form arm:
    PID K_p = 3Jω², K_i = Jω³, K_d = 3Jω with J = max M_ii; SMC Λ = ω, K = F + Λ|Δq|/t_r,
    Φ = K T_c / r; the summary prints them."""
    from pinarm.controllers.gains import DesignSpec

    w, dt, spec = 4.0, 2e-3, DesignSpec()
    d = np.full(2, spec.disturbance_bound)
    inertia, uncertainty = _paper_arm_extremes(9.81, spec.payload_bound, d)
    assert inertia == pytest.approx([2.12, 0.32])  # (m1 + m2) l1² + m2 l2² + 2 m2 l1 l2, m2 l2²
    common = ["--bandwidth", str(w), "--duration", "0.05", "--transient", "0"]
    pid = _run(tmp_path, "--controller", "pid", *common)["setup"]
    assert pid["gain_rule"] == {"rule": "design", "bandwidth": w, "given": []}
    expected = {"kp": 3 * inertia * w**2, "ki": inertia * w**3, "kd": 3 * inertia * w}
    for name, value in expected.items():
        assert pid["gains"][name] == pytest.approx(value, rel=1e-5), name
    assert "gains by the design rule, ω = 4 rad/s" in capsys.readouterr().out
    smc = _run(tmp_path, "--controller", "smc", "--dt", str(dt), *common)["setup"]["gains"]
    k = uncertainty + w * 0.5 / spec.reaching_time  # the default step: ±0.5 rad
    assert smc["lam"] == [w, w]
    assert smc["k"] == pytest.approx(k, rel=1e-5)
    assert smc["phi"] == pytest.approx(k * dt / spec.layer_rate, rel=1e-5)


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
        (["--reference", "sine", "--amplitude", "1,2,3"], "--amplitude: expected 1 or 2 numbers"),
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


def test_a_run_that_blows_up_at_once_reports_and_still_writes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A first-step blow-up exits 1, prints the FAILED message with time and joint, writes metrics."""
    out = tmp_path / "run"
    args = ["simulate", "--controller", "pid", "--kp", "1e12", "--duration", "0.05"]
    assert main([*args, "--out", str(out)]) == 1
    text = capsys.readouterr()
    assert "FAILED" in text.out and "t = " in text.out and "joint" in text.out
    assert "np.float64" not in text.out + text.err
    with open(out / "metrics.json", encoding="utf-8") as fh:
        m = json.load(fh)
    assert m["success"] is False and "blew up" in m["message"]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--kp", "1,2,3", "--controller", "pid"], "--kp: has 3 entries, but the arm"),
        (["--disturbance-bound", "1,2,3"], "--disturbance-bound: has 3 entries, but the arm"),
        (["--payload-bound", "-1"], "--payload-bound: must be >= 0"),
        (["--transient", "100"], "--transient"),
        (["--transient", "-1"], "--transient"),
        (["--dt", "1e-9", "--duration", "1e9"], "EiB of memory"),
    ],
)
def test_inconsistent_options_are_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], words: str
) -> None:
    """Gains of the wrong size, a transient outside the run and a huge run are one-line errors."""
    full = ["--duration", "0.5", *args] if "--duration" not in args else args
    assert main(["simulate", *full, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err


def test_an_output_path_that_is_a_file_is_a_user_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--out naming a file, or a folder below a file, exits 2 with one line, before any run."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for out in (blocker, blocker / "sub"):
        assert main(["simulate", "--duration", "0.01", "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "--out" in err and "internal" not in err
    assert blocker.read_text() == "x"


def test_os_errors_are_user_errors(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """An OSError that escapes a command is one line naming the file and exit 2, not a bug report
    (the file may have been read or written: the line does not guess which)."""
    import pinarm.cli.simulate

    def refuse(_args: object) -> int:
        raise PermissionError(13, "Permission denied", "/nowhere/metrics.json")

    monkeypatch.setattr(pinarm.cli.simulate, "run", refuse)
    assert main(["simulate"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "pinarm simulate: error: /nowhere/metrics.json: Permission denied"


def test_semi_implicit_integrator_name_and_plain_help(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--integrator semi-implicit runs euler, and --help shows no reST markup."""
    m = _run(tmp_path, "--integrator", "semi-implicit", "--duration", "0.05", "--transient", "0")
    assert m["setup"]["integrator"] == "euler"
    capsys.readouterr()
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    help_text = capsys.readouterr().out
    assert "semi-implicit" in help_text and "pinarm.controllers.gains" in help_text
    assert "``" not in help_text and ":mod:" not in help_text


def test_the_console_table_aligns_long_joint_names(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With UR5's long joint names every row of each table (gains, then the step response) has
    its columns at the header's places."""
    out = tmp_path / "ur5"
    args = ["simulate", "--arm", "ur5", "--duration", "0.02", "--transient", "0", "--out", str(out)]
    assert main(args) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("  ")][:-1]
    assert len(lines) == 14 and "shoulder_lift_joint" in lines[2]
    for table, word in ((lines[:7], "lam"), (lines[7:], "settling")):
        assert word in table[0]
        assert len({len(ln) for ln in table}) == 1  # right-aligned columns end together
        first_col_end = table[0].index(word) - 1
        assert all(2 + len(ln.split()[0]) < first_col_end for ln in table[1:])  # names fit
