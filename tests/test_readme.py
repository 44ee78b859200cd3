"""Every snippet and command in the README runs, so the README cannot drift from the code."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
BIN = Path(sys.executable).parent


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def _commands() -> list[str]:
    lines = [ln.split("#", 1)[0].strip() for block in _blocks("bash") for ln in block.splitlines()]
    return [ln for ln in lines if ln]


def test_readme_has_the_two_commands_first() -> None:
    """The first code block holds `make demo` and `make test`, in that order."""
    first = _commands()[:2]
    assert first == ["make demo", "make test"]


def test_python_snippets_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's Python blocks, run in order in one namespace, raise nothing."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace: dict[str, object] = {"__name__": "__readme__"}
    blocks = _blocks("python")
    assert blocks
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
    assert (tmp_path / "out" / "smc_step.html").stat().st_size > 0


@pytest.mark.parametrize("command", _commands(), ids=lambda c: c[:40])
def test_command_runs(command: str, tmp_path: Path) -> None:
    """Every shell command in the README exits 0 (make targets: they exist and dry-run)."""
    argv = shlex.split(command)
    env = {**os.environ, "MPLBACKEND": "Agg", "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"}
    if argv[0] == "make":
        # `make test` and `make demo` are what CI and the user run; inside the suite they would
        # recurse, so each target is checked to exist and to expand (their pinarm commands run
        # below, from the README's command list).
        proc = subprocess.run(
            ["make", "-n", *argv[1:]], cwd=ROOT, env=env, capture_output=True, text=True, timeout=60
        )
    else:
        if argv[0] == "python":
            argv[0] = sys.executable
            argv = [str(ROOT / a) if a.endswith(".py") else a for a in argv]
        if argv[0] == "pinarm":
            argv[0] = str(BIN / "pinarm")
        proc = subprocess.run(
            argv, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
        )
    assert proc.returncode == 0, proc.stderr[-2000:]
