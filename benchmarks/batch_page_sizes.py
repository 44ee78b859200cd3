"""Sizes of the many-rollout pages (issue 22): record_batch ghosts and an explorable sweep.html.

Prints, in one run:

- UR5, CTC-PD, 10 s at 30 frames/s: one rollout's ``pinarm.viz.record`` page (the baseline) and
  ``record_batch`` pages of 16, 32 and 64 ghosts, and 64 ghosts at 60 frames/s; sizes [MB], the
  ratio to the one-rollout page, and the growth (fixed + per ghost + per ghost-frame). Target:
  64 ghosts ≤ 3 MB.
- the paper's arm: a 1,002-rollout ``pinarm sweep`` (PID, SMC, CTC × 334 payload/mass draws,
  4 s) with ``--record 4`` (12 embedded rollouts): sweep.html's size [MB]. Target ≤ 2 MB.

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/batch_page_sizes.py [--quick]`` (``--quick``:
the UR5 part only).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import pinarm
from pinarm.viz import record, record_batch

SWEEP = """
[arm]
robot = "paper"
[task]
reference = "step"
start = [-1.5708, 0.0]
target = [-0.6, 1.2]
duration = 4.0
[controllers]
kinds = ["pid", "smc", "ctc"]
[space]
method = "lhs"
n = 334
seed = 0
[space.params]
payload = { uniform = [0.0, 1.0], step = 0.05 }
mass_scale = { uniform = [0.8, 1.2], step = 0.02 }
"""


def mb(text: str) -> float:
    return len(text.encode("utf-8")) / 1e6


def ur5_pages() -> None:
    arm = pinarm.load_arm("ur5")
    rng = np.random.default_rng(0)
    q0 = np.full(arm.nv, 0.3)
    step = pinarm.Step(q0 + 0.8, initial=q0)
    ctc = pinarm.ComputedTorquePD(arm, kp=25.0, kd=10.0)
    starts = q0 + 0.1 * rng.standard_normal((64, arm.nv))
    result = pinarm.simulate_batch(
        arm, ctc, step, 10.0, q0=starts, keep="all", dt=2e-3, num_threads=1
    )
    one = pinarm.simulate(arm, ctc, step, 10.0, q0=starts[0], dt=2e-3)
    base = mb(record(arm, one).html())
    print(f"UR5, CTC-PD, 10 s at 30 fps; baseline: one rollout's record page {base:.2f} MB")
    rows = []
    for n, fps in ((16, 30.0), (32, 30.0), (64, 30.0), (64, 60.0)):
        rec = record_batch(arm, result, rollouts=range(n), fps=fps)
        size = mb(rec.html())
        rows.append((n, rec.frames, size))
        print(f"  {n:3d} ghosts, {rec.frames} frames: {size:.2f} MB ({size / base:.2f}× baseline)")
    (n1, f1, s1), _, (n3, _, s3), (_, f4, s4) = rows
    per_ghost = (s3 - s1) / (n3 - n1)
    per_ghost_frame = (s4 - s3) / (n3 * (f4 - f1))
    fixed = s3 - n3 * per_ghost
    print(
        f"  growth: {fixed:.2f} MB (viewer and meshes, once) + {1e3 * per_ghost:.1f} kB per ghost "
        f"at {f1} frames; doubling the frames (60 fps) adds {1e6 * per_ghost_frame:.0f} B per "
        f"ghost-frame (smooth poses deflate well); target 64 ghosts at 30 fps <= 3 MB: "
        f"{'met' if s3 <= 3.0 else 'MISSED'}"
    )


def sweep_page() -> None:
    with tempfile.TemporaryDirectory() as folder:
        config = Path(folder) / "sweep.toml"
        config.write_text(SWEEP, encoding="utf-8")
        out = Path(folder) / "out"
        run = subprocess.run(
            [sys.executable, "-m", "pinarm.cli", "sweep", "--config", str(config), "--out",
             str(out), "--threads", "1", "--record", "4"],
            capture_output=True, text=True,
        )  # fmt: skip
        if run.returncode != 0:
            raise SystemExit(run.stderr)
        size = (out / "sweep.html").stat().st_size / 1e6
        print(
            f"paper arm sweep, 1002 rollouts, 12 embedded: sweep.html {size:.2f} MB; target <= 2 "
            f"MB: {'met' if size <= 2.0 else 'MISSED'}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="the UR5 pages only")
    args = parser.parse_args()
    ur5_pages()
    if not args.quick:
        sweep_page()


if __name__ == "__main__":
    main()
