"""pinarm sweep: a TOML config to results.parquet / .csv / sweep.html; bad configs are one line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pinarm.cli import main
from pinarm.study.config.toml import read_toml
from pinarm.sweep.config import check_config

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "sweeps"

SMALL = """
[task]
reference = "step"
start = [-1.5708, 0.0]
target = [-0.6, 1.2]
duration = 0.5
[controllers]
kinds = ["pid", "smc"]
[space]
n = 3
seed = 0
[space.params]
payload = { uniform = [0.0, 1.0], step = 0.5 }
"""


def test_a_sweep_writes_every_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """results.parquet, results.csv, sweep.html (its data and the embedded rollouts), the PNGs,
    config.toml; the printed summary counts finished and settled rollouts."""
    import pandas as pd

    config = tmp_path / "sweep.toml"
    config.write_text(SMALL, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", "--config", str(config), "--out", str(out)]) == 0
    for name in ("results.parquet", "results.csv", "sweep.html", "config.toml", "success.png"):
        assert (out / name).is_file(), name
    table = pd.read_parquet(out / "results.parquet")
    assert len(table) == 6 and set(table["controller"]) == {"pid", "smc"}
    assert {"payload", "settling_time", "overshoot", "peak_torque", "success"} <= set(table)
    page = (out / "sweep.html").read_text(encoding="utf-8")
    assert 'id="pinarm-sweep-data"' in page and 'id="sweep-view"' in page and "srcdoc=" in page
    assert (out / "config.toml").read_text(encoding="utf-8") == SMALL
    printed = capsys.readouterr().out
    assert "6 rollouts" in printed and "% success" not in printed
    assert "SMC (sat): 3 rollouts: 3 finished, " in printed and "never settled" in printed


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("[spase]\n", "unknown section [spase]"),
        ("[space]\nmethod = 'lhs'\n", "has no [space.params]"),
        ("[space.params]\npayload = { uniform = [2.0, 1.0] }\n", "empty or inverted"),
        ("[space]\nn = 3\n[space.params]\npayload = { uniform = [0.0, 1.0] }\n", "need a seed"),
        ("[space.params]\nspeed = [1.0]\n", "unknown parameter 'speed'"),
        ("[sweep]\nmetrics = ['wobble']\n[space.params]\nk = [1.0]\n", "unknown metric"),
        ("[search.pid]\nbounds = { kp = [1, 2] }\n", "either objective or target"),
    ],
)
def test_a_bad_config_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, words: str
) -> None:
    """Each mistake gives exit status 2 and one line on stderr that names it."""
    config = tmp_path / "bad.toml"
    config.write_text(text, encoding="utf-8")
    assert main(["sweep", "--config", str(config), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and "\n" not in err, err


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_the_example_configs_are_valid(path: Path) -> None:
    """Every example config passes the checks and builds its jobs (nothing is run)."""
    from pinarm.cli._sweep_jobs import build_jobs

    jobs = build_jobs(check_config(read_toml(path), source=str(path)), path.parent)
    assert jobs and all(job.size > 0 for job in jobs)
    assert np.all([job.task.duration > 0 for job in jobs])
