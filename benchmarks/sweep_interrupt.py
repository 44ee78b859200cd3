"""What an interrupted ``pinarm sweep`` keeps, and how often its progress bar moves.

Runs the README's robustness example (600 rollouts) under a pseudo-terminal (so the bar is on),
records the time of every bar update, sends SIGINT (or ``--signal TERM``) ``--at`` seconds after
the first update, and prints: rollouts kept / total, the exit status, INCOMPLETE.txt, the gaps
between bar updates (median, 90th percentile, largest) and whether anything but pinarm's lines
was printed. The issue's figure before this change: Ctrl-C at 14 s kept 0 rollouts, and the bar
stayed empty for 11 s.

    PYTHONPATH=src python benchmarks/sweep_interrupt.py [--at 14] [--signal INT|TERM]
        [--scheduler local]
"""

from __future__ import annotations

import argparse
import os
import pty
import re
import select
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "examples" / "sweeps" / "robustness_paper_arm.toml"
BAR = re.compile(rb"\] (\d+)/(\d+) rollouts")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--at", type=float, default=14.0, help="seconds after the start [s]")
    parser.add_argument("--signal", choices=("INT", "TERM"), default="INT")
    parser.add_argument("--scheduler", default=None)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        cmd = [sys.executable, "-m", "pinarm.cli", "sweep", "--config", str(CONFIG),
               "--out", str(out), "--threads", "1"]  # fmt: skip
        if args.scheduler:
            cmd += ["--scheduler", args.scheduler]
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), OMP_NUM_THREADS="1")
        primary, secondary = pty.openpty()
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=secondary, stderr=secondary, stdin=subprocess.DEVNULL,
                                env=env, start_new_session=True)  # fmt: skip
        os.close(secondary)
        printed, updates, sent = b"", [], None
        while True:
            ready, _, _ = select.select([primary], [], [], 0.05)
            now = time.monotonic() - start
            if ready:
                try:
                    chunk = os.read(primary, 65536)
                except OSError:
                    break
                if not chunk:
                    break
                printed += chunk
                updates += [(now, int(m.group(1))) for m in BAR.finditer(chunk)]
            if sent is None and now >= args.at:
                os.killpg(proc.pid, getattr(signal, f"SIG{args.signal}"))
                sent = now
            if proc.poll() is not None and not ready:
                break
        status = proc.wait()
        os.close(primary)
        kept = 0
        if (out / "results.parquet").is_file():
            import pandas as pd

            kept = len(pd.read_parquet(out / "results.parquet"))
        incomplete = (out / "INCOMPLETE.txt").read_text().strip() if sent else ""
    text = printed.decode(errors="replace")
    lines = [ln for ln in re.split(r"[\r\n]+", text) if ln.strip()]
    foreign = [ln for ln in lines if not ln.startswith(("pinarm", "wrote"))]
    times = [t for t, _ in updates]
    first = times[0] if times else float("nan")
    before = [t for t in times if sent is None or t <= sent]
    gaps = np.diff(before) if len(before) > 1 else np.array([np.nan])
    print(f"signal SIG{args.signal} at {sent:.1f} s; exit status {status}")
    print(f"rollouts kept: {kept} of 600; {incomplete}")
    print(f"first bar update at {first:.1f} s (startup and the first chunk included)")
    print(
        f"bar updates before the signal: {len(before)}; gap median {np.median(gaps):.2f} s, "
        f"90th percentile {np.percentile(gaps, 90):.2f} s, largest {gaps.max():.2f} s"
    )
    print(f"lines not from pinarm: {len(foreign)}{(': ' + foreign[0][:120]) if foreign else ''}")


if __name__ == "__main__":
    main()
