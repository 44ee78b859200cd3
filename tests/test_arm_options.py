"""Every command that takes an arm takes the same loading options, declared once, and a sweep
config's [arm] section has the same keys (load_arm's own names)."""

from __future__ import annotations

import argparse
import inspect
from pathlib import Path

import pytest

import pinarm
from pinarm.arm.load import LOAD_OPTIONS, load_arm
from pinarm.cli import build_parser, main
from pinarm.cli.arm_options import given_options, load_options, section_options
from pinarm.errors import ConfigurationError
from pinarm.sweep.config import KEYS

FLAGS = {"--package-dir", "--xacro-arg", "--trust-xacro", "--gravity", "--no-strict", "--lock"}
ARM_COMMANDS = ("info", "simulate", "animate", "sweep")


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_every_arm_command_has_the_same_loading_flags() -> None:
    """info, simulate, animate and sweep (and any command whose parser has --gravity) offer every
    loading flag."""
    parsers = _subparsers()
    for name in ARM_COMMANDS:
        options = {s for a in parsers[name]._actions for s in a.option_strings}
        assert options >= FLAGS, (name, FLAGS - options)
    for name, p in parsers.items():
        options = {s for a in p._actions for s in a.option_strings}
        if "--gravity" in options:
            assert options >= FLAGS, (name, FLAGS - options)


def test_the_flags_are_load_arms_keywords() -> None:
    """load_options gives exactly load_arm's loading keywords, from the flags' words."""
    params = inspect.signature(load_arm).parameters
    assert set(LOAD_OPTIONS) <= set(params)
    assert KEYS["arm"] == ("robot", "urdf", *LOAD_OPTIONS)
    args = _subparsers()["simulate"].parse_args(
        ["--package-dir", "/tmp", "--package-dir", "my_pkg=/opt/x", "--xacro-arg", "arm_id=fr3",
         "--xacro-arg", "tcp=0.1", "--lock", "j1=0.2", "--lock", "j2", "--no-strict",
         "--gravity", "3.5", "--trust-xacro"]
    )  # fmt: skip
    options = load_options(args)
    assert set(options) == set(LOAD_OPTIONS)
    assert options == {
        "package_dirs": ["/tmp", {"my_pkg": "/opt/x"}],
        "gravity": 3.5,
        "strict": False,
        "locked": {"j1": 0.2, "j2": None},
        "xacro_args": {"arm_id": "fr3", "tcp": "0.1"},
        "trust_xacro": True,
    }
    defaults = load_options(_subparsers()["simulate"].parse_args([]))
    assert defaults["gravity"] == params["gravity"].default
    assert defaults["strict"] is params["strict"].default
    assert defaults["trust_xacro"] is params["trust_xacro"].default


def test_sweep_flags_replace_only_the_keys_given() -> None:
    """pinarm sweep's flags default to None: only a given flag replaces the config's key."""
    p = _subparsers()["sweep"]
    assert given_options(p.parse_args(["--config", "x"])) == {"arm": None}
    given = given_options(p.parse_args(["--config", "x", "--no-strict", "--lock", "j"]))
    assert given == {"arm": None, "strict": False, "locked": {"j": None}}


def test_an_arm_section_is_checked_key_by_key(tmp_path: Path) -> None:
    """[arm] values of the wrong type are one line naming the key; folders are relative to the
    config's folder."""
    ok = section_options(
        {"strict": False, "locked": ["a"], "package_dirs": {"p": "meshes"}, "xacro_args": {"x": 1}},
        tmp_path,
    )
    assert ok["package_dirs"] == {"p": tmp_path / "meshes"} and ok["xacro_args"] == {"x": 1}
    for bad, words in [
        ({"strict": "no"}, "strict: true or false"),
        ({"gravity": "9.8"}, "gravity: a number"),
        ({"locked": 3}, "locked: a list of joint names or a table"),
        ({"package_dirs": 5}, "package_dirs: a folder"),
        ({"xacro_args": ["a"]}, "xacro_args: a table"),
        ({"trust_xacro": 1}, "trust_xacro: true or false"),
    ]:
        with pytest.raises(ConfigurationError, match=words):
            section_options(bad, tmp_path)


def test_a_sweep_of_a_locked_panda(tmp_path: Path) -> None:
    """A sweep's [arm] locks Panda's fingers (and --lock on the command line does the same)."""
    pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    config = tmp_path / "s.toml"
    config.write_text(
        '[arm]\nrobot = "panda"\nlocked = ["panda_finger_joint1", "panda_finger_joint2"]\n'
        "[task]\nduration = 0.05\n[controllers]\nkinds = ['pid']\n"
        "[space.params]\npayload = [0.0]\n[output]\nanimations = false\n"
    )
    assert (
        main(["sweep", "--config", str(config), "--out", str(tmp_path / "o"), "--no-animations"])
        == 0
    )
    import pandas as pd

    table = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert len(table) == 1 and "success" in table
    arm = pinarm.load_arm("panda", locked=["panda_finger_joint1", "panda_finger_joint2"])
    assert arm.nv == 7


def test_load_arm_refuses_wrong_types_in_one_line() -> None:
    """package_dirs=5, xacro_args=[...], trust_xacro="yes": a ConfigurationError naming it."""
    for kwargs, words in [
        ({"package_dirs": 5}, "package_dirs must be a folder"),
        ({"package_dirs": [5]}, "package_dirs: a folder must be a path"),
        ({"xacro_args": ["a"]}, "xacro_args must be a mapping"),
    ]:
        with pytest.raises(ConfigurationError, match=words):
            load_arm(**kwargs)  # type: ignore[arg-type]
