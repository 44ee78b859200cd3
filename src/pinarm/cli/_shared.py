"""What the subcommands share: their parser, the arm and gain flags, ``--out``, and the task.

Every ``default=`` of a flag is read from the library (a function's signature or a module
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
from typing import Any, NamedTuple, NoReturn

import numpy as np

from pinarm._validate import positive_time
from pinarm.arm.load import load_arm
from pinarm.controllers import PID, SlidingMode
from pinarm.controllers import gains as rules
from pinarm.controllers.factory import KINDS, default_gains, gain_flags, gain_specs, options
from pinarm.errors import ConfigurationError
from pinarm.references import PickAndPlace, Sinusoid, Step


def default_of(function: Callable[..., Any], name: str) -> Any:
    """The default value of ``function``'s parameter ``name`` (what a flag of that name offers)."""
    return inspect.signature(function).parameters[name].default


class Deferred:
    """A flag's default that costs an import, read when the command runs or shows its help."""

    def __init__(self, read: Callable[[], Any], what: str) -> None:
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
)
"""(Python argument, CLI flag) pairs: the loader's messages name its arguments, the CLI its flags."""


def speak_cli(message: str) -> str:
    """A library message (warning or error) with its Python arguments named as the CLI's flags."""
    for python, flag in CLI_WORDS:
        message = message.replace(python, flag)
    return message


# -- flags -----------------------------------------------------------------------------------------


def add_arm_flags(p: argparse.ArgumentParser, *, study: bool = False) -> None:
    """``--arm``, ``--package-dir`` and ``--gravity`` (default :func:`~pinarm.load_arm`'s, or
    with ``study`` the study's)."""
    p.add_argument(
        "--arm",
        default=default_of(load_arm, "source"),
        metavar="SOURCE",
        help="URDF file or robot name (default: the paper's arm)",
    )
    add_load_flags(p, study=study)


def add_load_flags(p: argparse.ArgumentParser, *, study: bool = False) -> None:
    """``--package-dir``, ``--gravity``, ``--no-strict`` and ``--lock``, for a command that names
    its arm otherwise."""
    p.add_argument(
        "--package-dir",
        action="append",
        default=None,
        metavar="DIR",
        help="a folder to resolve package:// mesh paths in (repeatable)",
    )
    p.add_argument(
        "--gravity",
        type=float,
        default=STUDY_GRAVITY if study else default_of(load_arm, "gravity"),
        help=f"gravity [m/s²] (default %(default)s, {'the study' if study else 'load_arm'}'s)",
    )
    p.add_argument(
        "--no-strict",
        dest="strict",
        action="store_false",
        default=default_of(load_arm, "strict"),
        help="load a URDF whose inertias are non-physical (triangle inequality, slightly "
        "negative moments) with a warning instead of refusing it; malformed visuals are skipped",
    )
    p.add_argument(
        "--lock",
        action="append",
        type=parse_lock,
        default=None,
        metavar="NAME[=VALUE]",
        help="weld a joint at VALUE [rad or m] (default: its neutral position), repeatable; "
        "e.g. --lock panda_finger_joint1=0.02",
    )


def load(args: argparse.Namespace) -> Any:
    """The arm the flags name (``--arm`` or ``pinarm info``'s SOURCE, ``--package-dir``,
    ``--gravity``, ``--no-strict``, ``--lock``)."""
    return load_arm(
        args.arm,
        package_dirs=args.package_dir,
        gravity=args.gravity,
        strict=args.strict,
        locked=dict(args.lock or []),
    )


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


def add_task_flags(p: argparse.ArgumentParser, *, reference: str) -> None:
    """``--reference`` (default ``reference``) and ``--duration`` (:func:`build_task`'s rule)."""
    p.add_argument(
        "--reference", choices=REFERENCES, default=reference, help="the task (default %(default)s)"
    )
    p.add_argument(
        "--duration",
        type=float,
        default=default_of(build_task, "duration"),
        help=f"[s] (default {DEFAULT_DURATION:g}; pick-place: its length + {SETTLE_TIME:g}); the "
        "run ends at the last multiple of dt that is <= duration",
    )


def task_gains(
    arm: Any, kind: str, task: Task, args: argparse.Namespace, control_period: float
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
    arm: Any, kind: str, gains: dict[str, Any], args: argparse.Namespace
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


def check_per_joint(arm: Any, value: float | list[float], flag: str) -> None:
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


# -- the task ------------------------------------------------------------------------------------

REFERENCES = ("step", "sine", "pick-place")
"""The tasks (``--reference``)."""

DEFAULT_DURATION = 5.0
"""The run's length [s] when none is given, except for pick-and-place."""

SETTLE_TIME = 1.0
"""Pick-and-place runs this long [s] after the task ends when no duration is given."""

SWING = 0.5
"""The default step [rad, or m for a prismatic joint]: + on even joints, − on odd ones (then
kept inside the limits)."""


class Task(NamedTuple):
    """An experiment's task: what to track, from where, for how long, and its largest step.

    Attributes:
        reference: the desired trajectory.
        start: the angles the arm starts from at rest [rad], shape (nv,).
        duration: the run's length [s].
        largest_step: the largest step per joint the controller must make [rad], shape (nv,):
            step: target − start; sine: its amplitude; pick-and-place: its largest leg.
    """

    reference: Step | Sinusoid | PickAndPlace
    start: np.ndarray
    duration: float
    largest_step: np.ndarray


def build_task(
    arm: Any,
    reference_kind: str,
    *,
    start: float | list[float] | None = None,
    target: float | list[float] | None = None,
    place: float | list[float] | None = None,
    amplitude: float | list[float] = 0.3,
    frequency: float | list[float] = 0.5,
    move_time: float = 2.0,
    dwell_time: float = 1.0,
    duration: float | None = None,
) -> Task:
    """The task of ``pinarm simulate`` and ``pinarm animate`` (the defaults of their flags).

    The arm starts at rest at ``start`` (default neutral, a joint whose neutral position is
    outside its limits moved 10 % of its range inside them; a ``start`` outside the limits is
    refused, naming the joint); the step target (and the pick pose) is ``start`` + :data:`SWING`
    on even joints and − :data:`SWING` on odd ones, kept 10 % of the range inside the limits
    (:meth:`~pinarm.Arm.joint_limits`); the place pose mirrors it. Poses are joint positions
    [rad or m per joint].

    Args:
        arm: the arm.
        reference_kind: one of :data:`REFERENCES`.
        start, target, place: poses [rad], one number or one per joint (``--start`` …).
        amplitude, frequency: the sine's [rad] and [Hz], one number or one per joint.
        move_time, dwell_time: pick-and-place's move and dwell [s].
        duration: the run's length [s]; default :data:`DEFAULT_DURATION`, or for pick-and-place
            the task's length + :data:`SETTLE_TIME`.
    """
    if reference_kind not in REFERENCES:
        raise ConfigurationError(
            f"--reference: expected one of {', '.join(REFERENCES)}, got {reference_kind!r}"
        )
    home = _check_inside_limits(arm, _pose(arm, start, _default_start(arm), "start"), "start")
    swing = SWING * np.where(np.arange(arm.nv) % 2 == 0, 1.0, -1.0)
    pick = _pose(arm, target, _inside_limits(arm, home + swing), "target")
    reference: Step | Sinusoid | PickAndPlace
    if reference_kind == "step":
        reference, steps = Step(pick, initial=home), [pick - home]
    elif reference_kind == "sine":
        amp = _pose(arm, amplitude, home, "amplitude")
        reference, steps = Sinusoid(amp, frequency, offset=home), [amp]
    else:
        drop = _pose(arm, place, _inside_limits(arm, home - swing), "place")
        poses = {"home": home, "pick": pick, "place": drop}
        reference = PickAndPlace(poses, move_time, dwell_time)
        steps = [pick - home, drop - pick, home - drop]
        if duration is None:
            duration = reference.duration + SETTLE_TIME
    if duration is None:
        duration = DEFAULT_DURATION
    return Task(reference, home, float(duration), np.max(np.abs(steps), axis=0))


def _pose(arm: Any, value: Any, default: np.ndarray, name: str) -> np.ndarray:
    if value is None:
        return default
    arr = np.asarray(value, dtype=float)
    arr = np.broadcast_to(arr, (arm.nv,)) if arr.ndim == 0 else arr
    if arr.shape != (arm.nv,):
        raise ConfigurationError(
            f"--{name}: expected 1 or {arm.nv} numbers (one per joint), got {arr.size}"
        )
    if not (np.abs(arr) <= MAX_POSE).all():
        raise ConfigurationError(
            f"--{name}: every entry must be a finite number within ±{MAX_POSE:g} [rad or m], "
            f"got {arr.tolist()}"
        )
    return np.array(arr)


MAX_POSE = 1e6
"""The largest magnitude of a pose, amplitude or step given on the command line [rad or m]: the
gain rules, the metrics and the plots stay finite well beyond any real joint's range."""


def _inside_limits(arm: Any, pose: np.ndarray) -> np.ndarray:
    """``pose`` clipped to 10 % of each joint's range inside its limits (joints without limits
    are left as they are)."""
    lo, hi = arm.joint_limits()
    span = hi - lo
    margin = np.where(np.isfinite(span), 0.1 * span, 0.0)
    return np.clip(pose, lo + margin, hi - margin)


def _default_start(arm: Any) -> np.ndarray:
    """The neutral pose, with each joint whose neutral position lies outside its limits moved
    10 % of its range inside them (Kinova's neutral pose is outside the limits of 3 joints)."""
    lo, hi = arm.joint_limits()
    neutral = np.zeros(arm.nv)
    outside = (neutral < lo) | (neutral > hi)
    return np.where(outside, _inside_limits(arm, neutral), neutral)


def _check_inside_limits(arm: Any, pose: np.ndarray, name: str) -> np.ndarray:
    """Refuse a pose the user gave that lies outside a joint's limits, naming the joint."""
    lo, hi = arm.joint_limits()
    for j in np.flatnonzero((pose < lo) | (pose > hi)):
        unit = arm.position_units[j]
        raise ConfigurationError(
            f"--{name}: joint {arm.joint_names[j]!r} at {pose[j]:g} {unit} is outside its limits "
            f"[{lo[j]:g}, {hi[j]:g}] {unit}; give a position inside them"
        )
    return pose
