"""Messages built from hostile text stay one short line, in linear time; tree walks terminate."""

from __future__ import annotations

import time

import pinarm.errors
from pinarm.arm import guard
from pinarm.cli import MAX_MESSAGE, one_line
from pinarm.errors import MAX_MESSAGE as MAX_ERROR
from pinarm.errors import URDFError, listing, short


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


def test_cli_line_is_never_cut_in_the_middle() -> None:
    """A long error line keeps every word and number (23.4): only words of more than 60
    characters that are not paths (names read from a file) are shortened."""
    numbers = " ".join(f"{x:.4g}" for x in range(1, 120))
    message = f"what is wrong: the principal moments {numbers} violate the triangle inequality"
    line = one_line(message + "; do this to fix it")
    assert line == message + "; do this to fix it" and len(line) > MAX_MESSAGE
    path = "/tmp/" + "/".join(["a-very-long-folder-name-indeed"] * 6) + "/urdf/robot.urdf"
    name = "n" * 500
    line = one_line(f"{path}: link '{name}': mass 1e+300 " + "word " * 80)
    assert line.startswith(f"{path}: link 'nnn") and "n…nnn" in line and "mass 1e+300 word" in line
    assert len(line) < 1000


def test_long_lists_say_how_many_they_leave_out() -> None:
    """listing() names the first items and counts the rest ("… and N more")."""
    assert listing(range(3)) == "0, 1, 2"
    assert listing(range(20), 4) == "0, 1, 2, 3 … and 16 more"
    err = str(pinarm.errors.UnknownRobotError("nope", [f"robot{i}" for i in range(40)]))
    assert "robot11 … and 28 more" in err and "pinarm.robot_names()" in err


def test_tree_depth_terminates_on_cycles() -> None:
    assert guard.tree_depth({"a": "b", "b": "c", "c": "a"}) >= 3
    assert guard.tree_depth({"b": "a", "c": "b", "d": "b"}) == 2
    assert guard.tree_depth({}) == 0
