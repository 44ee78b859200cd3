"""``--config FILE`` for ``pinarm simulate``: a TOML file of the command's options.

The keys are the flags without ``--`` (``arm = "ur5"``, ``controller = "smc"``,
``friction = "urdf"``, ``noise = 1e-4``, ``kp = [100, 80]``; dashes or underscores); a flag given
on the command line wins over the file. Every value goes through its flag's own parsing and
choices, so a file and a command line are checked alike.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from pinarm._validate import read_toml
from pinarm.errors import ConfigurationError


def add_config_flag(p: argparse.ArgumentParser) -> None:
    """Register ``--config FILE`` (read by :func:`apply_config`)."""
    p.add_argument(
        "--config",
        metavar="FILE",
        type=Path,
        default=None,
        help="a TOML file of this command's options, keys named like the flags "
        '(arm = "ur5", friction = "urdf", noise = 1e-4, kp = [100, 80]); flags given on '
        "the command line win",
    )
    p.set_defaults(parser_of_config=p)


def apply_config(args: argparse.Namespace) -> argparse.Namespace:
    """``args`` with the options of ``args.config`` filled in (the command line's win)."""
    path = getattr(args, "config", None)
    if path is None:
        return args
    parser: argparse.ArgumentParser = args.parser_of_config
    try:
        data = read_toml(path)  # bounded: size, nesting, integers; never blocks on a FIFO
    except ConfigurationError as err:
        raise ConfigurationError(f"--config {err}") from None
    actions = {
        a.dest: a for a in parser._actions if a.option_strings and a.dest not in ("help", "config")
    }
    defaults = {}
    for key, value in data.items():
        dest = key.replace("-", "_")
        if dest not in actions:
            raise ConfigurationError(
                f"--config {path}: unknown key {key!r}; the keys are pinarm simulate's flags "
                f"without '--': {', '.join(sorted(actions))}"
            )
        defaults[dest] = _value(actions[dest], value, f"--config {path}: {key}")
    originals = {dest: actions[dest].default for dest in defaults}
    parser.set_defaults(**defaults)
    try:
        again = parser.parse_args(args.argv_of_command)
    finally:
        parser.set_defaults(**originals)
    for name, value in vars(args).items():  # the main parser's (e.g. ``command``)
        if not hasattr(again, name):
            setattr(again, name, value)
    return again


def _value(action: argparse.Action, value: Any, where: str) -> Any:
    """A TOML value as the flag's parser would read it from the command line."""
    if isinstance(action, argparse._StoreTrueAction):
        if not isinstance(value, bool):
            raise ConfigurationError(f"{where}: expected true or false, got {value!r}")
        return value
    if isinstance(value, (dict, bool)):
        raise ConfigurationError(f"{where}: expected a number, a list or a string, got {value!r}")
    text = ",".join(map(str, value)) if isinstance(value, list) else str(value)
    try:
        out = action.type(text) if callable(action.type) else text
    except (argparse.ArgumentTypeError, TypeError, ValueError) as err:
        raise ConfigurationError(f"{where}: {err}") from None
    if action.choices is not None and out not in action.choices:
        raise ConfigurationError(
            f"{where}: expected one of {', '.join(map(repr, action.choices))}, got {out!r}"
        )
    return out
