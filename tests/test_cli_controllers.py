"""``pinarm simulate --controller super-twisting|integral-smc``, their gain flags, and gain flags
that the chosen controller does not take (an error, not silently ignored)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pinarm.cli import main


def _run(tmp_path: Path, *args: str) -> dict:
    out = tmp_path / "run"
    assert main(["simulate", *args, "--duration", "2", "--out", str(out)]) == 0
    with open(out / "metrics.json", encoding="utf-8") as fh:
        return json.load(fh)  # type: ignore[no-any-return]


def test_super_twisting_takes_k1_and_k2(tmp_path: Path) -> None:
    m = _run(tmp_path, "--controller", "super-twisting", "--k1", "8", "--k2", "30,60")
    setup = m["setup"]
    assert setup["controller_name"] == "super-twisting SMC"
    assert setup["gains"]["k1"] == 8.0 and setup["gains"]["k2"] == [30.0, 60.0]
    assert setup["gain_rule"]["given"] == ["k1", "k2"]
    assert m["success"] is True and max(m["tracking"]["rms"]) < 0.5


def test_integral_smc_takes_ki_and_switching(tmp_path: Path) -> None:
    m = _run(tmp_path, "--controller", "integral-smc", "--ki", "16", "--switching", "tanh")
    gains = m["setup"]["gains"]
    assert gains["ki"] == 16.0 and gains["switching"] == "tanh" and set(gains) >= {"lam", "k"}
    assert m["setup"]["controller_name"] == "integral SMC (tanh)"
    assert m["success"] is True


def test_the_default_options_are_still_recorded(tmp_path: Path) -> None:
    """Without --switching / --derivative, metrics.json still names the library's defaults."""
    assert _run(tmp_path, "--controller", "smc")["setup"]["gains"]["switching"] == "sat"
    assert _run(tmp_path, "--controller", "pid")["setup"]["gains"]["derivative"] == "measurement"


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--controller", "pid", "--k1", "3"], "--k1: not used by --controller pid"),
        (["--controller", "ctc", "--switching", "tanh"], "--switching: not used by"),
        (["--controller", "smc", "--k1", "3", "--k2", "4"], "--k1, --k2: not used by"),
        (["--controller", "super-twisting", "--phi", "0.1"], "options are --lam, --k1, --k2"),
        (["--controller", "integral-smc", "--derivative", "error"], "--derivative: not used"),
        (["--controller", "none", "--kp", "1"], "whose options are none"),
    ],
)
def test_a_gain_flag_the_controller_does_not_take_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], words: str
) -> None:
    assert main(["simulate", *args, "--duration", "0.01", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err
