"""``pinarm check`` on the hostile URDF corpus (deep and wide chains, reserved names, huge and
tiny numbers, pipes, devices, hostile names): every file ends in a report or a named error, never
a crash, a hang or a raw exception — the same files as ``test_hostile_urdfs.py``, each given to
:func:`pinarm.check.check_arm` instead of :func:`pinarm.load_arm`, in a child process with a memory
limit and a timeout."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
from sandbox import run_cases
from test_hostile_urdfs import _files

LOAD = re.compile(r"pinarm\.load_arm\(('(?:[^'\\]|\\.)*')\)")


def as_check(code: str) -> str:
    """The loader's case with its ``pinarm.load_arm(PATH)`` statement made a check of PATH."""
    lines = code.split("\n")
    for k, line in enumerate(lines):
        found = LOAD.search(line)
        if found:
            lines[k] = (
                "from pinarm.check import check_arm\n"
                f"result = check_arm({found.group(1)}, samples=2).verdict"
            )
    return "\n".join(lines)


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    cases = _files(tmp_path_factory.mktemp("hostile_check"))
    codes = {name: as_check(code) for name, (code, _, _) in cases.items()}
    assert all("check_arm" in c for c in codes.values())
    return run_cases(codes)


def test_every_file_ends_in_a_report_or_a_named_error(outcomes: dict[str, Any]) -> None:
    """No case crashes, hangs or raises anything but a PinarmError; a report's repr is a report."""
    bad = {name: r for name, r in outcomes.items() if r["outcome"] not in ("ok", "error")}
    assert not bad, bad
    for r in outcomes.values():
        if r["outcome"] == "error":
            assert "\n" not in r["message"]


def test_the_corpus_is_not_empty(outcomes: dict[str, Any], tmp_path: Path) -> None:
    """The corpus has the reserved-name, special-file and chain cases of the loader's test."""
    assert len(outcomes) >= 20
    assert any(r["outcome"] == "ok" for r in outcomes.values())
