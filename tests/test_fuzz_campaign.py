"""The mutation fuzz campaign (``benchmarks/fuzz_urdf.py``), CI-sized: no crash, hang, raw exception
or silent wrong load among 150 mutants, each loaded in a child process with limits."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "fuzz_urdf.py"


def test_mutation_campaign_finds_nothing() -> None:
    run = subprocess.run(
        [sys.executable, str(SCRIPT), "150", "11"],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    counts = dict(re.findall(r"(\w+)=(\d+)\b", run.stdout.splitlines()[0]))
    assert counts["cases"] == "150"
    for bad in ("crashes", "hangs", "raw_exceptions", "silent_wrong_loads"):
        assert counts[bad] == "0", run.stdout
    assert int(counts["loaded"]) > 0 and int(counts["refused"]) > 0
