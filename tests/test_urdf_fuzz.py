"""Random mutations of the paper's URDF never raise anything but a PinarmError, nor crash."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

FUZZER = Path(__file__).with_name("fuzz_urdf.py")


def test_mutated_urdfs_raise_only_pinarm_errors(tmp_path: Path) -> None:
    """200 mutants (fixed seed), loaded in a child process so a C++ abort would show: each loads or
    raises a PinarmError, and none makes Pinocchio's parser print on stderr."""
    run = subprocess.run(
        [sys.executable, str(FUZZER), "200", "2024", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stderr == ""
    counts = re.fullmatch(r"loaded=(\d+) refused=(\d+)\n", run.stdout)
    assert counts is not None, run.stdout
    loaded, refused = (int(x) for x in counts.groups())
    assert loaded + refused == 200
    assert loaded > 0 and refused > 0  # the mutations are neither all harmless nor all fatal
