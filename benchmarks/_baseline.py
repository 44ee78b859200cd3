"""Run a benchmark's worker on another source tree (the baseline) in a child process.

``PYTHONPATH`` points the child's ``import pinarm`` at ``src``; the worker prints one JSON line.
The default baseline is the commit before issue 17 (two simulators), checked out with
``git worktree add /tmp/base17 f9b2c64``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

DEFAULT = Path("/tmp/base17/src")
HERE_SRC = Path(__file__).resolve().parents[1] / "src"


def resolve(path: str | None) -> Path | None:
    """The baseline's ``src`` folder, or ``None`` (with a note) when there is none."""
    src = Path(path) if path else DEFAULT
    if (src / "pinarm" / "__init__.py").is_file():
        return src
    print(f"(no baseline at {src}: git worktree add /tmp/base17 f9b2c64, or --baseline SRC)")
    return None


def run(script: str, args: list[str], src: Path | None) -> dict[str, Any]:
    """``python script *args`` with ``import pinarm`` from ``src`` (``None``: this tree)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(src if src is not None else HERE_SRC)
    done = subprocess.run(
        [sys.executable, script, *args], env=env, capture_output=True, text=True, check=True
    )
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return result
