"""Stopping ``pinarm sweep`` (Ctrl-C or a batch system's SIGTERM) keeps what finished: the child
writes the finished rollouts, marks the folder incomplete, exits 130 / 143 and prints pinarm's
lines only (no traceback, no Dask shutdown noise). The child runs under a pseudo-terminal so that
its progress bar is on; the test waits for the bar to count rollouts before it signals."""

from __future__ import annotations

import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

SRC = Path(__file__).resolve().parents[1] / "src"

CONFIG = """
[task]
reference = "step"
start = [-1.5708, 0.0]
target = [-0.6, 1.2]
duration = 1.0
[controllers]
kinds = ["smc"]
[space]
n = 4000
seed = 0
[space.params]
payload = { uniform = [0.0, 1.0] }
"""

BAR = re.compile(rb"\] (\d+)/(\d+) rollouts")


def _run_and_stop(tmp_path: Path, sig: int, extra: list[str], limit: float = 120.0) -> tuple:
    """Start the sweep, wait until its bar counts > 0 rollouts, send ``sig`` to its process group
    (as a terminal does), and return (exit status, everything it printed, rollouts counted)."""
    config = tmp_path / "s.toml"
    config.write_text(CONFIG)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(SRC), OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    primary, secondary = pty.openpty()
    proc = subprocess.Popen(
        [sys.executable, "-m", "pinarm.cli", "sweep", "--config", str(config), "--out", str(out),
         "--threads", "1", *extra],
        stdin=subprocess.DEVNULL, stdout=secondary, stderr=secondary, env=env,
        start_new_session=True,
    )  # fmt: skip
    os.close(secondary)
    printed = b""
    counted = 0
    end = time.monotonic() + limit
    try:
        while time.monotonic() < end:
            ready, _, _ = select.select([primary], [], [], 0.5)
            if ready:
                try:
                    chunk = os.read(primary, 65536)
                except OSError:
                    break
                if not chunk:
                    break
                printed += chunk
                counts = [int(m.group(1)) for m in BAR.finditer(printed)]
                if counts and counts[-1] > 0 and not counted:
                    counted = counts[-1]
                    os.killpg(proc.pid, sig)
            if proc.poll() is not None:
                break
        status = proc.wait(timeout=60)
        while True:  # what it printed after the signal
            ready, _, _ = select.select([primary], [], [], 0.2)
            if not ready:
                break
            try:
                chunk = os.read(primary, 65536)
            except OSError:
                break
            if not chunk:
                break
            printed += chunk
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        os.close(primary)
    return status, printed.decode(errors="replace"), counted, out


SUMMARY_LINE = re.compile(r"^(\S[^:]*: \d+ rollouts\b|  [^:]+ \[[^\]]*\]: )")
"""The lines of the summary ``pinarm sweep`` prints (sweep.summary.format_text): a controller's
``LABEL: N rollouts: ...`` and its indented ``  metric [unit]: ...`` statistics."""


def _pinarms(line: str) -> bool:
    """Whether a printed line is one of pinarm's own (not Dask's, not a traceback's)."""
    return line.startswith(("pinarm", "wrote")) or bool(SUMMARY_LINE.match(line))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "status", "name"), [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "SIGINT")]
)
def test_a_stopped_sweep_writes_what_finished(
    tmp_path: Path, sig: int, status: int, name: str
) -> None:
    """After the bar counted rollouts, the signal: exit status 128 + signal, results with at
    least those rollouts and fewer than all, INCOMPLETE.txt naming the signal, no traceback."""
    import pandas as pd

    code, printed, counted, out = _run_and_stop(tmp_path, sig, [])
    assert counted > 0, printed
    assert code == status, printed
    table = pd.read_parquet(out / "results.parquet")
    assert counted <= len(table) < 4000
    assert name in (out / "INCOMPLETE.txt").read_text()
    assert "Traceback" not in printed, printed
    lines = [ln for ln in re.split(r"[\r\n]+", printed) if ln.strip()]
    assert all(_pinarms(ln) for ln in lines), lines


@pytest.mark.slow
def test_ctrl_c_on_a_local_cluster_prints_pinarms_lines_only(tmp_path: Path) -> None:
    """Ctrl-C to the whole process group (workers included) on --scheduler local: the finished
    chunks are written and nothing but pinarm's lines is printed (no Dask tracebacks)."""
    code, printed, counted, out = _run_and_stop(
        tmp_path, signal.SIGINT, ["--scheduler", "local", "--workers", "2"]
    )
    assert counted > 0, printed
    assert code == 130, printed
    assert (out / "results.parquet").is_file() and (out / "INCOMPLETE.txt").is_file()
    lines = [ln for ln in re.split(r"[\r\n]+", printed) if ln.strip()]
    assert "Traceback" not in printed and all(_pinarms(ln) for ln in lines), lines
