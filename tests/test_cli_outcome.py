"""What the CLI says happened: simulate's per-joint summary, its time-series export, animate's
conflicting options and video output."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from pinarm.cli import main
from pinarm.cli.summary import number


def _table(out: str, heading: str) -> list[list[str]]:
    """The rows (cells split on runs of spaces) of the table under ``heading``."""
    lines = out.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith(heading))
    rows = []
    for ln in lines[start + 1 :]:
        if not ln.startswith("  ") or ln.startswith("  wrote"):
            break
        rows.append(ln.split("  ")[1:])
    return [[c.strip() for c in row if c.strip()] for row in rows]


def test_number_prints_round_off_as_zero_and_missing_as_a_dash() -> None:
    """9.59e-13 % is 0; None and NaN are '-' (or the word given); others keep their digits."""
    assert number(9.59e-13, 3, zero_below=5e-3) == "0"
    assert number(-1e-14, 3, zero_below=5e-3) == "0"
    assert number(71.234, 3, zero_below=5e-3) == "71.2"
    assert number(None) == "-" and number(float("nan"), missing="never") == "never"
    assert number(0.000123) == "0.000123"


def test_simulate_step_prints_settling_overshoot_and_peak_torque(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A step's summary gives per joint the settling time and overshoot of metrics.json's
    step_info and the peak |τ| of its torque, at the printed precision; a zero overshoot is 0."""
    out = tmp_path / "run"
    assert main(["simulate", "--controller", "ctc", "--duration", "3", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    m = json.loads((out / "metrics.json").read_text())
    rows = _table(text, "step response")
    assert rows[0] == ["joint", "settling [s]", "overshoot [%]", "peak |τ| [N·m]"]
    for j, row in enumerate(rows[1:]):
        info = m["step_info"][j]
        assert row[0] == m["joints"][j]
        assert float(row[1]) == pytest.approx(info["settling_time"], rel=5e-3)
        assert row[2] == "0" and abs(info["overshoot"]) < 1e-6
        assert float(row[3]) == pytest.approx(m["torque"]["peak"][j], rel=5e-4)


def test_simulate_sine_prints_tracking_after_the_transient(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A sine's summary gives the RMS and max |e| after the transient (metrics.json's)."""
    out = tmp_path / "run"
    argv = ["simulate", "--reference", "sine", "--controller", "pid", "--duration", "2"]
    assert main([*argv, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    m = json.loads((out / "metrics.json").read_text())
    rows = _table(text, "tracking error after the 1 s transient")
    assert rows[0][1:3] == ["RMS e [rad]", "max |e| [rad]"]
    for j, row in enumerate(rows[1:]):
        assert float(row[1]) == pytest.approx(m["tracking_after_transient"]["rms"][j], rel=5e-4)
        assert float(row[2]) == pytest.approx(m["tracking_after_transient"]["max"][j], rel=5e-4)
    assert "settling" not in text


@pytest.mark.parametrize("kind", ["csv", "parquet"])
def test_time_series_export_has_units_and_consistent_signals(tmp_path: Path, kind: str) -> None:
    """--csv/--parquet: t from 0 to the duration every dt; units in every column name;
    e = q − q_ref and, for the SMC, s = ė + Λe with ė = v − v_ref (to the file's precision)."""
    pd = pytest.importorskip("pandas")
    if kind == "parquet":
        pytest.importorskip("pyarrow")
    path = tmp_path / f"series/run.{kind}"
    argv = ["simulate", "--duration", "0.5", "--lam", "5", f"--{kind}", str(path)]
    assert main([*argv, "--out", str(tmp_path / "run")]) == 0
    df = pd.read_csv(path) if kind == "csv" else pd.read_parquet(path)
    assert all(c.endswith("]") and " [" in c for c in df.columns)
    assert list(df.columns[:3]) == ["t [s]", "q_joint1 [rad]", "q_joint2 [rad]"]
    assert {"tau_joint1 [N·m]", "a_ref_joint2 [rad/s²]", "s_joint2 [rad/s]"} <= set(df.columns)
    np.testing.assert_allclose(df["t [s]"], np.arange(501) * 1e-3, atol=1e-12)
    for j in (1, 2):
        e = df[f"q_joint{j} [rad]"] - df[f"q_ref_joint{j} [rad]"]
        np.testing.assert_allclose(df[f"e_joint{j} [rad]"], e, atol=1e-9)
        de = df[f"v_joint{j} [rad/s]"] - df[f"v_ref_joint{j} [rad/s]"]
        s = de + 5.0 * df[f"e_joint{j} [rad]"]
        np.testing.assert_allclose(df[f"s_joint{j} [rad/s]"], s, atol=1e-8)


def test_parquet_without_pyarrow_names_the_extra_before_running(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without pyarrow, --parquet is one error line naming pip install 'pinarm[parquet]', and no
    run is made."""
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    out = tmp_path / "run"
    argv = ["simulate", "--parquet", str(tmp_path / "x.parquet"), "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "pinarm simulate: error: --parquet needs pyarrow, which is not installed: "
        "pip install 'pinarm[parquet]'"
    )
    assert not (out / "metrics.json").exists()


def test_animate_compare_with_controller_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--compare names the controllers; an explicit --controller too (even the default's smc)
    is one error line, exit 2, and nothing is written."""
    out = tmp_path / "x.html"
    for kind in ("pid", "smc"):
        argv = ["animate", "--compare", "pid,smc", "--controller", kind, "--out", str(out)]
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--compare and --controller conflict" in err
    assert not out.exists()


def test_animate_size_without_a_video_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--size with an .html --out would be ignored: it is an error instead."""
    argv = ["animate", "--size", "640x360", "--out", str(tmp_path / "a.html")]
    assert main(argv) == 2
    assert "--size: applies to a video --out" in capsys.readouterr().err


def test_animate_video_out_refuses_a_file_that_is_not_a_video(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An existing notes.mp4 that is not an MP4 is kept unless --force; a bad --size is named."""
    foreign = tmp_path / "notes.mp4"
    foreign.write_text("not a video")
    assert main(["animate", "--duration", "0.2", "--out", str(foreign)]) == 2
    err = capsys.readouterr().err
    assert "is not a .mp4 video; refusing to overwrite it" in err and "--force" in err
    assert foreign.read_text() == "not a video"
    argv = ["animate", "--duration", "0.2", "--size", "big", "--out", str(tmp_path / "v.mp4")]
    assert main(argv) == 2
    assert "size: expected WIDTHxHEIGHT in pixels" in capsys.readouterr().err


@pytest.mark.skipif(shutil.which("chromium") is None, reason="no chromium on PATH")
def test_animate_writes_a_video_of_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--out run.webm films the page: round(duration · fps) + 1 frames of --size."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    pytest.importorskip("playwright")
    out = tmp_path / "run.webm"
    argv = ["animate", "--reference", "step", "--duration", "0.4", "--size", "160x120"]
    assert main([*argv, "--out", str(out)]) == 0
    assert f"wrote {out} (" in capsys.readouterr().out
    count, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert count == 13  # 0.4 s at 30 fps, both ends
    reader = imageio_ffmpeg.read_frames(str(out))
    assert next(reader)["size"] == (160, 120)
    reader.close()
    assert main([*argv, "--out", str(out)]) == 0  # a video pinarm wrote is overwritten


def test_recording_repr_is_one_short_line() -> None:
    """repr(Recording) names its title, arms, duration and size in one line, not its commands."""
    import pinarm
    import pinarm.viz

    arm = pinarm.load_arm()
    result = pinarm.simulate(arm, pinarm.ZeroTorque(), None, duration=1.0)
    text = repr(pinarm.viz.record(arm, result))
    assert "\n" not in text and len(text) < 200
    assert text.startswith(
        "<Recording 'pinarm: two_link': 1 arm(s) [two_link: zero torque], 1.00 s"
    )
