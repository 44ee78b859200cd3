"""The arm's loading options, declared once for every command that takes an arm.

:func:`add_arm_flags` (``--arm SOURCE`` and the rest) or :func:`add_load_flags` (for a command that
takes SOURCE positionally) add ``--package-dir DIR`` / ``--package-dir PKG=DIR``, ``--xacro-arg
NAME=VALUE``, ``--trust-xacro``, ``--gravity``, ``--no-strict`` and ``--lock NAME[=VALUE]``;
:func:`load_options` turns them into :func:`~pinarm.load_arm`'s keyword arguments, and
:func:`section_options` does the same for a config file's ``[arm]`` section, whose keys are
load_arm's own names (:data:`~pinarm.arm.load.LOAD_OPTIONS`).
"""

from __future__ import annotations

import argparse
import inspect
import re
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from pinarm.arm import Arm
from pinarm.arm.load import LOAD_OPTIONS, load_arm
from pinarm.errors import ConfigurationError


def _default(name: str) -> object:
    return inspect.signature(load_arm).parameters[name].default


class Deferred:
    """A flag's default that costs an import, read when the command runs or shows its help."""

    def __init__(self, read: Callable[[], object], what: str) -> None:
        self.read = read
        self.what = what

    def __str__(self) -> str:
        return self.what


def study_gravity() -> float:
    """The paper's gravity [m/s²], as the study's configuration sets it."""
    from pinarm.study.config import ArmSettings

    return float(ArmSettings().gravity)


STUDY_GRAVITY = Deferred(study_gravity, "the study's gravity")
"""The default of ``--gravity`` for commands that reproduce the study."""


def add_arm_flags(
    p: argparse.ArgumentParser, *, study: bool = False, over_config: bool = False
) -> None:
    """``--arm`` and the loading options (:func:`add_load_flags`); ``study``: the default gravity
    is the study's instead of :func:`~pinarm.load_arm`'s; ``over_config``: as
    :func:`add_load_flags`'s."""
    p.add_argument(
        "--arm",
        default=None if over_config else _default("source"),
        metavar="SOURCE",
        help="URDF or xacro file, or robot name (default: "
        + ("the config's [arm]" if over_config else "the paper's arm")
        + ")",
    )
    add_load_flags(p, study=study, over_config=over_config)


def add_load_flags(
    p: argparse.ArgumentParser, *, study: bool = False, over_config: bool = False
) -> None:
    """``--package-dir``, ``--xacro-arg``, ``--trust-xacro``, ``--gravity``, ``--no-strict`` and
    ``--lock``, for a command that names its arm otherwise. With ``over_config`` every default
    is ``None`` (a flag replaces the config file's key of that name only when given; see
    :func:`given_options`)."""
    unset = over_config
    g = p.add_argument_group(
        "loading the arm" + (" (each replaces the config's key)" if unset else "")
    )
    g.add_argument(
        "--package-dir",
        action="append",
        type=parse_package_dir,
        default=None,
        metavar="DIR|PKG=DIR",
        help="a folder to find ROS packages in, or the folder of package PKG (repeatable); "
        "searched before anything else",
    )
    g.add_argument(
        "--xacro-arg",
        action="append",
        type=parse_xacro_arg,
        default=None,
        metavar="NAME=VALUE",
        help="an argument of a .xacro file, for its $(arg NAME) and $(env NAME) (repeatable)",
    )
    g.add_argument(
        "--trust-xacro",
        action="store_const",
        const=True,
        default=None if unset else _default("trust_xacro"),
        help="expand a .xacro file with the full xacro package, which can run any Python code "
        "and read any file: only for files you trust (default: pinarm's safe evaluator)",
    )
    g.add_argument(
        "--gravity",
        type=float,
        default=None if unset else STUDY_GRAVITY if study else _default("gravity"),
        help="gravity [m/s²] (default "
        + ("the config's" if unset else f"%(default)s, {'the study' if study else 'load_arm'}'s")
        + ")",
    )
    g.add_argument(
        "--no-strict",
        dest="strict",
        action="store_const",
        const=False,
        default=None if unset else _default("strict"),
        help="load a URDF whose inertias are non-physical (triangle inequality, slightly "
        "negative moments) with a warning instead of refusing it; malformed visuals are skipped",
    )
    g.add_argument(
        "--lock",
        action="append",
        type=parse_lock,
        default=None,
        metavar="NAME[=VALUE]",
        help="weld a joint at VALUE [rad or m] (default: its neutral position), repeatable; "
        "e.g. --lock panda_finger_joint1=0.02",
    )


def load_options(args: argparse.Namespace) -> dict[str, Any]:
    """:func:`~pinarm.load_arm`'s keyword arguments from the flags of :func:`add_load_flags`."""
    dirs: list[str] = []
    packages: dict[str, str] = {}
    for entry in getattr(args, "package_dir", None) or []:
        if isinstance(entry, tuple):
            packages[entry[0]] = entry[1]
        else:
            dirs.append(entry)
    return {
        "package_dirs": [*dirs, packages] if packages else (dirs or None),
        "gravity": args.gravity,
        "strict": args.strict,
        "locked": dict(getattr(args, "lock", None) or []),
        "xacro_args": dict(getattr(args, "xacro_arg", None) or []),
        "trust_xacro": bool(getattr(args, "trust_xacro", False)),
    }


def given_options(args: argparse.Namespace) -> dict[str, Any]:
    """The loading options given on the command line (flags of ``over_config``), ``--arm`` as
    ``arm``: what replaces a config file's ``[arm]`` keys."""
    options = {**load_options(args), "trust_xacro": getattr(args, "trust_xacro", None)}
    given = {k: v for k, v in options.items() if v is not None and v != {}}
    return {"arm": getattr(args, "arm", None), **given}


def load(args: argparse.Namespace) -> Arm:
    """The arm the flags name (``--arm`` or a SOURCE argument, and the loading options)."""
    return load_arm(args.arm, **load_options(args))


def section_options(
    section: Mapping[str, Any], folder: Path, where: str = "[arm]"
) -> dict[str, Any]:
    """:func:`~pinarm.load_arm`'s keyword arguments from a config's ``[arm]`` section (keys
    :data:`~pinarm.arm.load.LOAD_OPTIONS`); relative folders are read from ``folder``, the
    config file's. A value of the wrong type is a :class:`ConfigurationError` naming the key."""
    out: dict[str, Any] = {}
    for key in LOAD_OPTIONS:
        if key not in section:
            continue
        value = section[key]
        if key == "package_dirs":
            value = _section_dirs(value, folder, where)
        elif key == "locked":
            if isinstance(value, list):
                if not all(isinstance(v, str) for v in value):
                    raise ConfigurationError(
                        f"{where} locked: a list of joint names, got {value!r}"
                    )
                value = list(value)
            elif not isinstance(value, Mapping):
                raise ConfigurationError(
                    f"{where} locked: a list of joint names or a table NAME = VALUE, got {value!r}"
                )
        elif key == "xacro_args":
            if not isinstance(value, Mapping) or not all(
                isinstance(v, (str, int, float, bool)) for v in value.values()
            ):
                raise ConfigurationError(
                    f"{where} xacro_args: a table NAME = VALUE of strings or numbers, got {value!r}"
                )
            value = {str(k): v for k, v in value.items()}
        elif key in ("strict", "trust_xacro"):
            if not isinstance(value, bool):
                raise ConfigurationError(f"{where} {key}: true or false, got {value!r}")
        elif key == "gravity":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigurationError(f"{where} gravity: a number [m/s²], got {value!r}")
        out[key] = value
    return out


def _section_dirs(value: object, folder: Path, where: str) -> list[Path] | dict[str, Path]:
    def path(v: object) -> Path:
        if not isinstance(v, str) or not v.strip():
            raise ConfigurationError(f"{where} package_dirs: a folder path, got {v!r}")
        p = Path(v).expanduser()
        return p if p.is_absolute() else folder / p

    if isinstance(value, str):
        return [path(value)]
    if isinstance(value, list):
        return [path(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): path(v) for k, v in value.items()}
    raise ConfigurationError(
        f"{where} package_dirs: a folder, a list of folders or a table PKG = folder, got {value!r}"
    )


_PACKAGE = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")
"""A ROS package name (what may stand left of ``=`` in ``--package-dir PKG=DIR``)."""


def parse_package_dir(text: str) -> str | tuple[str, str]:
    """Parse ``--package-dir DIR`` (a str) or ``--package-dir PKG=DIR`` (a pair); a folder
    whose own name holds ``=`` is taken as DIR when it exists."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected DIR or PKG=DIR, got an empty string")
    name, sep, folder = text.partition("=")
    if not sep or Path(text).expanduser().is_dir():
        return text
    if not _PACKAGE.match(name) or not folder.strip():
        raise argparse.ArgumentTypeError(
            f"expected DIR or PKG=DIR with PKG a package name (letters, digits, _ and -), "
            f"got {text!r}"
        )
    return name, folder


def parse_xacro_arg(text: str) -> tuple[str, str]:
    """Parse ``--xacro-arg NAME=VALUE``."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    return name.strip(), value


def parse_lock(text: str) -> tuple[str, float | None]:
    """Parse ``--lock NAME`` or ``--lock NAME=VALUE``."""
    name, sep, value = text.partition("=")
    if not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME or NAME=VALUE, got {text!r}")
    if not sep:
        return name.strip(), None
    try:
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with VALUE a number [rad or m], got {text!r}"
        ) from None
