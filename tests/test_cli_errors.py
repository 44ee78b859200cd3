"""``pinarm info`` on a bad file prints one line on stderr and exits with status 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from bad_urdfs import BAD_URDFS, BadURDF
from pinarm.cli import EXIT_ERROR, main


def one_error_line(err: str, source: str) -> str:
    """The single line of ``err``, checked to be pinarm's error line about ``source``."""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("pinarm info: error: ")
    assert source in lines[0]
    return lines[0]


@pytest.mark.parametrize("bad", BAD_URDFS, ids=[b.id for b in BAD_URDFS])
def test_bad_file_one_line_exit_2(
    bad: BadURDF, tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """On a broken URDF the CLI prints nothing on stdout, one line on stderr (no C++ output), exits 2."""
    path = tmp_path / f"{bad.id}.urdf"
    path.write_text(bad.text)
    assert main(["info", str(path)]) == EXIT_ERROR
    out, err = capfd.readouterr()
    assert out == ""
    assert bad.fix in one_error_line(err, str(path))


@pytest.mark.parametrize("source", ["nope.urdf", "ur55", "."])
def test_bad_source_one_line_exit_2(source: str, capfd: pytest.CaptureFixture[str]) -> None:
    """A missing file, an unknown robot name or a folder: one line on stderr, exit status 2."""
    assert main(["info", source]) == EXIT_ERROR
    out, err = capfd.readouterr()
    assert out == ""
    one_error_line(err, source.rstrip("."))


def test_console_script_on_a_bad_file(tmp_path: Path) -> None:
    """The installed ``pinarm`` console script exits 2 with one line on stderr for a broken file."""
    script = Path(sys.executable).parent / "pinarm"
    assert script.is_file(), f"{script}: the console script is not installed; run make venv"
    bad = next(b for b in BAD_URDFS if b.id == "entity_expansion_bomb")
    path = tmp_path / "bomb.urdf"
    path.write_text(bad.text)
    run = subprocess.run(
        [str(script), "info", str(path)], capture_output=True, text=True, timeout=60, check=False
    )
    assert run.returncode == EXIT_ERROR
    assert run.stdout == ""
    one_error_line(run.stderr, str(path))


def test_main_leaves_the_process_settings_alone() -> None:
    """Calling the CLI from Python restores numpy's print options and the warning formatter."""
    import warnings

    import numpy as np

    from pinarm.cli import main

    before_fmt, before_np = warnings.formatwarning, np.get_printoptions()
    assert main(["info"]) == 0
    assert warnings.formatwarning is before_fmt
    assert np.get_printoptions() == before_np


def test_empty_source_is_a_clear_error(capsys) -> None:
    """An empty SOURCE is refused with a message that says what to give instead."""
    from pinarm.cli import main

    assert main(["info", ""]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "source is empty" in err[0]
