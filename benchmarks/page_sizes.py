"""Recording page sizes: this checkout against a baseline commit, the same pages in the same run.

Writes each page with ``pinarm animate`` twice: once with this checkout's ``src`` and once with
the baseline's (``git archive BASELINE src`` into a temporary folder), and prints the sizes [MB]
and their ratio. The pages: the default one (the paper's arm, SMC, pick-and-place, 9 s), the same
for 10 s, one UR5 run, and a PID-vs-SMC comparison of each arm. Targets (issue 12): the 10 s page
of the paper's arm ≤ 0.9 MB, one UR5 run ≤ 1.5 MB.

Run: ``.venv/bin/python benchmarks/page_sizes.py [--baseline REV]`` (default 1904121, the commit
before the compressed pages).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGES = {
    "paper arm, default (9 s)": [],
    "paper arm, 10 s": ["--duration", "10"],
    "UR5, one run": ["--arm", "ur5"],
    "paper arm, PID vs SMC": ["--compare", "pid,smc"],
    "UR5, PID vs SMC": ["--arm", "ur5", "--compare", "pid,smc"],
}
TARGETS = {"paper arm, 10 s": 0.9, "UR5, one run": 1.5}


def sizes(src: Path, folder: Path) -> dict[str, int]:
    """Each page's size [bytes], written by ``pinarm animate`` run from ``src``."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = {}
    for i, (name, flags) in enumerate(PAGES.items()):
        page = folder / f"page{i}.html"
        run = subprocess.run(
            [sys.executable, "-m", "pinarm.cli", "animate", *flags, "--out", str(page), "--force"],
            env=env,
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            raise SystemExit(f"pinarm animate {' '.join(flags)} failed ({src}):\n{run.stderr}")
        out[name] = page.stat().st_size
    return out


def baseline_src(rev: str, folder: Path) -> Path:
    """The baseline commit's ``src`` folder (and ``urdf``, which it finds next to it), extracted
    into ``folder``."""
    archive = folder / "baseline.tar"
    subprocess.run(
        ["git", "-C", str(ROOT), "archive", "-o", str(archive), rev, "src", "urdf"], check=True
    )
    with tarfile.open(archive) as tar:
        tar.extractall(folder, filter="data")
    return folder / "src"


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", default="1904121", help="git revision to compare with")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "before").mkdir()
        (folder / "after").mkdir()
        before = sizes(baseline_src(args.baseline, folder / "before"), folder / "before")
        after = sizes(ROOT / "src", folder / "after")
    print(f"{'page':26s}{'before [MB]':>12s}{'after [MB]':>12s}{'ratio':>8s}{'target':>9s}")
    for name in PAGES:
        target = f"≤ {TARGETS[name]:g}" if name in TARGETS else ""
        b, a = before[name] / 1e6, after[name] / 1e6
        print(f"{name:26s}{b:12.3f}{a:12.3f}{a / b:8.2f}{target:>9s}")


if __name__ == "__main__":
    main()
