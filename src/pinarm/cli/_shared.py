"""What the subcommands share: their parser, the controller and gain flags, and ``--out``.

The arm's loading options live in :mod:`pinarm.cli.arm_options`, the task in
:mod:`pinarm.cli.task`. Every ``default=`` of a flag is read from the library (a function's signature or a module
constant), so the CLI never re-declares one. The arm's gravity is :func:`~pinarm.load_arm`'s
default; a command that reproduces the paper's study (``pinarm animate`` with no options) takes the
study's instead (:class:`pinarm.study.config.ArmSettings`), read only when that command runs or
shows its help, because importing the study costs about a second.
"""

from __future__ import annotations

import argparse
import inspect
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from pinarm._validate import positive_time
from pinarm.cli.arm_options import (  # noqa: F401  (re-exported while the branches merge)
    STUDY_GRAVITY,
    Deferred,
    add_arm_flags,
    add_load_flags,
    load,
    load_options,
    parse_lock,
    study_gravity,
)
from pinarm.cli.task import (  # noqa: F401  (re-exported while the branches merge)
    DEFAULT_DURATION,
    MAX_POSE,
    REFERENCES,
    SETTLE_TIME,
    SWING,
    Task,
    add_task_flags,
    build_task,
)
from pinarm.controllers import PID, SlidingMode
from pinarm.controllers import gains as rules
from pinarm.controllers.factory import KINDS, default_gains, gain_flags, gain_specs, options
from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    from pinarm.arm import Arm


def default_of(function: Callable[..., Any], name: str) -> Any:
    """The default value of ``function``'s parameter ``name`` (what a flag of that name offers)."""
    return inspect.signature(function).parameters[name].default


class CommandParser(argparse.ArgumentParser):
    """A subcommand's parser: it blames an unknown option on itself (``pinarm simulate: error:
    unrecognized arguments: --foo``, exit 2) and reads :class:`Deferred` defaults."""

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        parsed, extras = super().parse_known_args(args, namespace)
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        if getattr(parsed, "argv_of_command", None) is None:  # the innermost parser's: --config
            parsed.argv_of_command = list(args) if args is not None else None
        for name, value in vars(parsed).items():
            if isinstance(value, Deferred):
                setattr(parsed, name, value.read())
        return parsed, extras

    def error(self, message: str) -> NoReturn:
        """One line on stderr and exit 2 (argparse would print the whole usage first)."""
        self.exit(2, f"{self.prog}: error: {message}\n")

    def format_help(self) -> str:
        for action in self._actions:
            if isinstance(action.default, Deferred):
                action.default = action.default.read()
        return super().format_help()


# -- what the library says in Python words, in the CLI's words ---------------------------------

CLI_WORDS = (
    ("package_dirs=[...]", "--package-dir DIR"),
    ("package_dirs: ", "--package-dir: "),
    ("load it with strict=False", "load it with --no-strict"),
    ("(strict=False)", "(--no-strict)"),
    ("locked: ", "--lock: "),
    ("trust_xacro=True", "--trust-xacro"),
    ("xacro_args=", "--xacro-arg "),
)
"""(Python argument, CLI flag) pairs: the loader's messages name its arguments, the CLI its flags."""


def speak_cli(message: str) -> str:
    """A library message (warning or error) with its Python arguments named as the CLI's flags."""
    for python, flag in CLI_WORDS:
        message = message.replace(python, flag)
    return message


# -- flags -----------------------------------------------------------------------------------------


class Given(argparse.Action):
    """Store a flag's value and remember that it was given: its ``dest`` joins ``args.given``
    (so a command can tell an explicit ``--controller smc`` from the default)."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        setattr(namespace, self.dest, values)
        namespace.given = {*getattr(namespace, "given", ()), self.dest}


def add_controller_flag(p: argparse.ArgumentParser) -> None:
    """``--controller``, one of the factory's kinds (default the sliding mode, the paper's)."""
    p.add_argument(
        "--controller",
        action=Given,
        choices=KINDS,
        default="smc",
        help="pid, smc (sliding mode), ctc (computed torque PD), none, super-twisting (second-"
        "order SMC) or integral-smc (default %(default)s)",
    )


def add_gain_flags(p: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """``--bandwidth``, ``--gain-rule`` and the design rule's bounds; returns their group."""
    spec = rules.DesignSpec()
    c = p.add_argument_group(
        "gains (one number or one per joint; default: by --gain-rule from --bandwidth)"
    )
    c.add_argument(
        "--bandwidth",
        type=float,
        default=default_of(default_gains, "bandwidth"),
        help="ω [rad/s] (default %(default)g)",
    )
    c.add_argument(
        "--gain-rule",
        choices=rules.RULES,
        default=default_of(default_gains, "rule"),
        help="design (the study's rules) or bandwidth (the SMC from ω alone; the PID and CTC "
        "are the same by both) (default %(default)s)",
    )
    c.add_argument(
        "--payload-bound",
        type=float,
        default=spec.payload_bound,
        help="the unknown payload the design rule's SMC covers [kg] (default %(default)g)",
    )
    c.add_argument(
        "--disturbance-bound",
        type=parse_numbers,
        default=spec.disturbance_bound,
        help="the unknown joint torque the design rule's SMC covers [N·m] (default %(default)s)",
    )
    return c


def task_gains(
    arm: Arm, kind: str, task: Task, args: argparse.Namespace, control_period: float
) -> dict[str, Any]:
    """The gains of ``kind`` for ``task`` by the flags' rule (:func:`default_gains`)."""
    bounds = {"--payload-bound": args.payload_bound, "--disturbance-bound": args.disturbance_bound}
    for flag, value in bounds.items():
        if isinstance(value, list):
            check_per_joint(arm, value, flag)
        if min(value if isinstance(value, list) else [value]) < 0:
            raise ConfigurationError(f"{flag}: must be >= 0, got {value}")
    if getattr(args, "control_dt", None) is None:  # the period is --dt: say so if it is bad
        positive_time(control_period, "--dt")
    if control_period > task.duration:  # the design rules would overflow (simulate checks > 0)
        raise ConfigurationError(
            f"--control-dt: must be at most the run's duration {task.duration:g} s, "
            f"got {control_period:g} s"
        )
    bound = args.disturbance_bound
    spec = rules.DesignSpec(
        payload_bound=args.payload_bound,
        disturbance_bound=tuple(bound) if isinstance(bound, list) else bound,
    )
    return default_gains(
        arm,
        kind,
        args.bandwidth,
        rule=args.gain_rule,
        largest_step=task.largest_step,
        control_period=control_period,
        spec=spec,
    )


GAIN_FLAGS = gain_flags()
"""The explicit gain flags (``--kp`` …): every kind's declared gains (:func:`gain_flags`); each
belongs to the kinds that declare it."""

OPTION_FLAGS = {
    flag: tuple(kind for kind in KINDS if flag in options(kind))
    for flag in ("switching", "derivative")
}
"""The non-numeric controller flags and the kinds whose constructors take them."""


def explicit_gains(
    arm: Arm, kind: str, gains: dict[str, Any], args: argparse.Namespace
) -> tuple[list[str], dict[str, Any]]:
    """Put the gains given by flags into ``gains``; return their names and the kind's options.

    A gain flag the controller ``kind`` does not take (``--k1`` for the PID, ``--switching`` for
    the CTC, …) is a :class:`ConfigurationError`, not silently ignored.
    """
    declared = [spec.name for spec in gain_specs(kind)]
    unused = [f for f in (*GAIN_FLAGS, *OPTION_FLAGS) if getattr(args, f, None) is not None]
    unused = [f for f in unused if f not in declared and kind not in OPTION_FLAGS.get(f, ())]
    if unused:
        takes = [*declared, *(f for f, kinds in OPTION_FLAGS.items() if kind in kinds)]
        flags = ", ".join(f"--{f}" for f in unused)
        raise ConfigurationError(
            f"{flags}: not used by --controller {kind}, whose options are "
            f"{', '.join(f'--{f}' for f in takes) or 'none'}; drop {flags} or choose the "
            f"controller that takes {'them' if len(unused) > 1 else 'it'}"
        )
    given = []
    for name in declared:
        value = getattr(args, name, None)
        if value is not None:
            check_per_joint(arm, value, f"--{name}")
            gains[name] = value
            given.append(name)
    options = {f: getattr(args, f, None) for f, kinds in OPTION_FLAGS.items() if kind in kinds}
    return given, {f: option_default(f) if v is None else v for f, v in options.items()}


def option_default(flag: str) -> str:
    """The library's default of ``--switching`` (the SMC's) or ``--derivative`` (the PID's)."""
    return str(default_of(PID if flag == "derivative" else SlidingMode, flag))


def parse_numbers(text: str) -> float | list[float]:
    """Parse ``"1.5"`` or a per-joint ``"1,2,3"``."""
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number or numbers separated by commas, got {text!r}"
        ) from None
    return values[0] if len(values) == 1 else values


def check_per_joint(arm: Arm, value: float | list[float], flag: str) -> None:
    """A per-joint value must have one entry per joint of the arm."""
    if isinstance(value, list) and len(value) != arm.nv:
        raise ConfigurationError(
            f"{flag}: has {len(value)} entries, but the arm {arm.name!r} has {arm.nv} joints; "
            f"give 1 number or {arm.nv} (one per joint)"
        )


def out_path(text: str) -> Path:
    """``--out``'s type: a path, not empty (``Path("")`` would be the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a path, got an empty string")
    return Path(text)


def output_folder(out: Path) -> None:
    """Create a command's output folder up front; a file in the way, a symbolic link or no
    permission is a user error (:class:`ConfigurationError`), raised before any work is done."""
    if out.is_symlink():
        raise ConfigurationError(
            f"--out: {out} is a symbolic link; give the folder it points to, {out.resolve()}"
        )
    if out.exists() and not out.is_dir():
        raise ConfigurationError(f"--out: {out} is a file, not a folder; give a folder to write to")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigurationError(
            f"--out: cannot create the folder {out} ({err.strerror or err}); give a writable folder"
        ) from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ConfigurationError(f"--out: cannot write to the folder {out}; give a writable folder")
