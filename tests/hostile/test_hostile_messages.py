"""Messages built from hostile text stay one short line, in linear time; tree walks terminate."""

from __future__ import annotations

import time

from pinarm.arm import guard
from pinarm.cli import MAX_MESSAGE, one_line
from pinarm.errors import MAX_MESSAGE as MAX_ERROR
from pinarm.errors import URDFError, short


def test_error_message_is_one_bounded_line() -> None:
    err = URDFError("arm.urdf", "the child link 'x' does not exist", f"link '{'a' * 10**6}\n'")
    text = str(err)
    assert "\n" not in text and len(text) <= MAX_ERROR + 3
    assert text.startswith("arm.urdf: link 'aaaa") and text.endswith("does not exist")


def test_shortening_is_fast_on_pathological_text() -> None:
    for text in ("'" + "a" * 2_000_000, ("'" + "a" * 10_000) * 200, '"x" ' * 500_000):
        start = time.perf_counter()
        assert len(short(text)) <= MAX_ERROR + 3
        assert time.perf_counter() - start < 0.5


def test_cli_line_keeps_its_start_and_its_fix() -> None:
    line = one_line("what is wrong: " + "detail " * 200 + "; do this to fix it")
    assert len(line) <= MAX_MESSAGE and "\n" not in line
    assert line.startswith("what is wrong") and line.endswith("do this to fix it")


def test_tree_depth_terminates_on_cycles() -> None:
    assert guard.tree_depth({"a": "b", "b": "c", "c": "a"}) >= 3
    assert guard.tree_depth({"b": "a", "c": "b", "d": "b"}) == 2
    assert guard.tree_depth({}) == 0
