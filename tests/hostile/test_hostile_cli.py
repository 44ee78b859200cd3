"""Hostile command lines, run in a child process with a memory limit and a timeout: each one exits
with status 2 and one line on stderr of at most ~300 characters — never a crash, a hang, an
"internal error" or a traceback."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from corpus import chain, tool_arm
from sandbox import SRC, run_cases

MAX_LINE = 300

RUN = """
import contextlib, io, json
from pinarm.cli import main
out, err = io.StringIO(), io.StringIO()
with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
    try:
        status = main({argv!r})
    except SystemExit as exit:  # argparse's own errors
        status = exit.code
result = json.dumps([status, err.getvalue()])
"""


def _argvs(folder: Path) -> dict[str, list[str]]:
    (folder / "deep.urdf").write_text(chain(5000, movable=1))
    (folder / "universe.urdf").write_text(tool_arm(tool_joint="universe"))
    os.mkfifo(folder / "fifo")
    (folder / "latin1.toml").write_bytes("[arm]\n# café\n".encode("latin-1"))
    (folder / "nested.toml").write_bytes(b"[arm]\ngravity = " + b"[" * 5000 + b"]" * 5000)
    (folder / "int400.toml").write_bytes(b"[arm]\ngravity = 1" + b"0" * 400)
    (folder / "cdt.toml").write_bytes(b"[simulation]\ncontrol_dt = 1e308\n")
    (folder / "elsewhere").mkdir()
    (folder / "link").symlink_to(folder / "elsewhere")
    out = str(folder / "out")
    sim = ["simulate", "--out", out, "--duration", "0.01"]
    return {
        "info_deep_chain": ["info", str(folder / "deep.urdf")],
        "info_universe": ["info", str(folder / "universe.urdf")],
        "info_fifo": ["info", str(folder / "fifo")],
        "info_device": ["info", "/dev/zero"],
        "info_gravity_1e200": ["info", "--gravity", "1e200", "--json"],
        "info_gravity_nan": ["info", "--gravity", "nan"],
        "info_name_too_long": ["info", "x" * 5000 + ".urdf"],
        "simulate_duration_1e308": [*sim, "--duration", "1e308"],
        "simulate_dt_1e-320": [*sim, "--dt", "1e-320"],
        "simulate_control_dt_1e308": [*sim, "--control-dt", "1e308"],
        "simulate_target_1e308": [*sim, "--target", "1e308"],
        "simulate_out_empty": ["simulate", "--out", ""],
        "simulate_out_symlink": ["simulate", "--out", str(folder / "link"), "--duration", "0.01"],
        "compare_config_fifo": ["compare", "--config", str(folder / "fifo"), "--out", out],
        "compare_config_latin1": ["compare", "--config", str(folder / "latin1.toml")],
        "compare_config_nested": ["compare", "--config", str(folder / "nested.toml")],
        "compare_config_int400": ["compare", "--config", str(folder / "int400.toml")],
        "compare_config_control_dt": ["compare", "--config", str(folder / "cdt.toml")],
        "compare_out_empty": ["compare", "--out", ""],
        "unknown_command": ["bogus"],
        "unknown_option": ["info", "--bogus"],
    }


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("hostile_cli")
    cases = {name: RUN.format(argv=argv) for name, argv in _argvs(folder).items()}
    return run_cases(cases, cwd=folder)


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "case" in metafunc.fixturenames:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            metafunc.parametrize("case", sorted(_argvs(Path(tmp))))


def test_bad_command_is_one_short_line_and_exit_2(outcomes: dict[str, Any], case: str) -> None:
    result = outcomes[case]
    assert result["outcome"] == "ok", result  # main() returned: no crash, hang or raw exception
    status, stderr = json.loads(eval(result["result"]))  # the repr of a JSON string
    lines = stderr.strip().splitlines()
    assert status == 2, stderr
    assert len(lines) == 1, stderr
    assert "error:" in lines[-1] and "internal error" not in stderr, stderr
    assert len(lines[-1]) <= MAX_LINE, lines[-1]


def test_closed_pipe_exits_quietly() -> None:
    """`pinarm info --json | head -c 1`: no "cannot write: Broken pipe", status 141 (SIGPIPE)."""
    env = dict(os.environ, PYTHONPATH=str(SRC))
    child = subprocess.Popen(
        [sys.executable, "-m", "pinarm.cli", "info", "panda", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    assert child.stdout is not None and child.stderr is not None
    child.stdout.read(1)
    child.stdout.close()
    status = child.wait(timeout=120)
    stderr = child.stderr.read().decode()
    assert status in (0, 141), stderr  # 0 when the whole output fitted the pipe before it closed
    assert stderr == "", stderr
