"""``pinarm simulate``: one closed-loop experiment on any arm, with plots and metrics.json.

Defaults: the arm starts at rest at its neutral pose; the step target (and the pick pose) is the
neutral pose + 0.5 rad on even joints and − 0.5 rad on odd ones, kept inside the joint limits
(10 % of the range from each end); the place pose mirrors it. Gains come from one bandwidth ω
(``--bandwidth``, see :mod:`pinarm.controllers.gains`); any gain given explicitly wins.
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from pinarm._validate import output_folder
from pinarm.errors import ConfigurationError

REFERENCES = ("step", "sine", "pick-place")


def numbers(text: str) -> float | list[float]:
    """Parse ``"1.5"`` or a per-joint ``"1,2,3"``."""
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number or numbers separated by commas, got {text!r}"
        ) from None
    return values[0] if len(values) == 1 else values


def plain(text: str) -> str:
    """Docstring text without its reST markup (``x`` and :mod:`x` become x), for ``--help``."""
    text = re.sub(r":\w+:`~?([^`]+)`", r"\1", text)
    return text.replace("``", "")


def add(sub: Any) -> None:
    """Register ``pinarm simulate``."""
    from pinarm.controllers.factory import KINDS
    from pinarm.controllers.gains import DEFAULT_BANDWIDTH
    from pinarm.simulation.simulate import INTEGRATOR_ALIASES, INTEGRATORS

    lines = (__doc__ or "").splitlines()
    p = sub.add_parser(
        "simulate",
        help="run one closed-loop experiment on an arm; write plots and metrics.json",
        description=plain(lines[0] + " " + " ".join(lines[2:])),
    )
    p.add_argument(
        "--arm",
        default=None,
        metavar="SOURCE",
        help="URDF file or robot name (default: the paper's arm)",
    )
    p.add_argument(
        "--package-dir",
        action="append",
        default=None,
        metavar="DIR",
        help="folder for package:// meshes (repeatable)",
    )
    p.add_argument(
        "--gravity",
        type=float,
        default=9.81,
        help="gravity [m/s²] (default 9.81; the paper uses 9.8)",
    )
    p.add_argument(
        "--controller",
        choices=KINDS,
        default="smc",
        help="pid, smc (sliding mode), ctc (computed torque PD) or none (default smc)",
    )
    p.add_argument(
        "--reference", choices=REFERENCES, default="step", help="the task (default step)"
    )
    p.add_argument(
        "--duration",
        type=float,
        default=None,
        help="[s] (default 5; pick-place: its length + 1); the run ends at the last multiple of "
        "dt that is <= duration",
    )
    p.add_argument("--dt", type=float, default=1e-3, help="integration step [s] (default 1e-3)")
    p.add_argument(
        "--control-dt",
        type=float,
        default=None,
        help="control period [s], a multiple of dt (default dt)",
    )
    p.add_argument(
        "--integrator",
        choices=(*INTEGRATORS, *INTEGRATOR_ALIASES),
        default="rk4",
        help="rk4 (default), euler (semi-implicit Euler, also called semi-implicit or "
        "semi-implicit-euler) or adaptive (scipy's RK45)",
    )
    g = p.add_argument_group("poses and references (angles in rad, one number or one per joint)")
    g.add_argument("--start", type=numbers, default=None, help="initial pose (default neutral)")
    g.add_argument("--target", type=numbers, default=None, help="step target / pick pose")
    g.add_argument("--place", type=numbers, default=None, help="place pose (pick-place)")
    g.add_argument(
        "--amplitude", type=numbers, default=0.3, help="sine amplitude [rad] (default 0.3)"
    )
    g.add_argument(
        "--frequency", type=numbers, default=0.5, help="sine frequency [Hz] (default 0.5)"
    )
    g.add_argument("--move-time", type=float, default=2.0, help="pick-place move [s] (default 2)")
    g.add_argument("--dwell-time", type=float, default=1.0, help="pick-place dwell [s] (default 1)")
    c = p.add_argument_group("gains (one number or one per joint; defaults from --bandwidth)")
    c.add_argument(
        "--bandwidth",
        type=float,
        default=DEFAULT_BANDWIDTH,
        help=f"ω [rad/s] (default {DEFAULT_BANDWIDTH:g})",
    )
    for name, what in (
        ("kp", "PID / CTC proportional"),
        ("ki", "PID integral"),
        ("kd", "PID / CTC derivative"),
        ("lam", "SMC Λ [1/s]"),
        ("k", "SMC K [rad/s²]"),
        ("phi", "SMC Φ [rad/s]"),
    ):
        c.add_argument(f"--{name}", type=numbers, default=None, help=what)
    c.add_argument(
        "--switching",
        choices=("sign", "sat", "tanh"),
        default="sat",
        help="SMC switching (default sat)",
    )
    c.add_argument(
        "--derivative",
        choices=("measurement", "error"),
        default="measurement",
        help="PID damping term",
    )
    p.add_argument(
        "--torque-limit",
        default=None,
        metavar="N·m|urdf",
        help="clip |τ| per joint: numbers or 'urdf'",
    )
    p.add_argument(
        "--payload",
        type=float,
        default=0.0,
        help="a mass [kg] at the end effector that the controller does not know",
    )
    p.add_argument(
        "--transient",
        type=float,
        default=None,
        help="tracking metrics also after this time [s], 0 <= transient < duration (default 1, "
        "skipped for runs of 1 s or less)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("out/simulate"),
        help="output folder (default out/simulate)",
    )
    p.set_defaults(run=run)


def _pose(arm: Any, value: Any, default: np.ndarray, name: str) -> np.ndarray:
    if value is None:
        return default
    arr = (
        np.broadcast_to(np.asarray(value, dtype=float), (arm.nv,))
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if arr.shape != (arm.nv,):
        raise ConfigurationError(
            f"--{name}: expected 1 or {arm.nv} numbers (one per joint), got {arr.size}"
        )
    return np.array(arr)


def _inside_limits(arm: Any, pose: np.ndarray) -> np.ndarray:
    if arm.nq != arm.nv:
        return pose
    lo, hi = arm.lower, arm.upper
    span = np.where(np.isfinite(hi - lo), hi - lo, np.inf)
    margin = np.where(np.isfinite(span), 0.1 * span, 0.0)
    return np.clip(
        pose,
        np.where(np.isfinite(lo), lo + margin, -np.inf),
        np.where(np.isfinite(hi), hi - margin, np.inf),
    )


def build_reference(arm: Any, args: argparse.Namespace) -> tuple[Any, np.ndarray]:
    """The reference and the start pose (angles) of the experiment."""
    from pinarm.references import PickAndPlace, Sinusoid, Step

    start = _pose(arm, args.start, np.zeros(arm.nv), "start")
    swing = 0.5 * np.where(np.arange(arm.nv) % 2 == 0, 1.0, -1.0)
    target = _pose(arm, args.target, _inside_limits(arm, start + swing), "target")
    if args.reference == "step":
        return Step(target, initial=start), start
    if args.reference == "sine":
        amp = np.broadcast_to(np.asarray(args.amplitude, dtype=float), (arm.nv,))
        return Sinusoid(amp, args.frequency, offset=start), start
    place = _pose(arm, args.place, _inside_limits(arm, start - swing), "place")
    poses = {"home": start, "pick": target, "place": place}
    return PickAndPlace(poses, args.move_time, args.dwell_time), start


def run(args: argparse.Namespace) -> int:
    """Run the experiment, write the plots and metrics.json, print a summary."""
    from pinarm.arm.load import load_arm
    from pinarm.controllers.factory import default_gains, make_controller
    from pinarm.simulation import simulate
    from pinarm.simulation.report import experiment_metrics, print_summary, write_plots

    output_folder(args.out)
    model_arm = load_arm(args.arm, package_dirs=args.package_dir, gravity=args.gravity)
    plant = model_arm.with_payload(args.payload) if args.payload else model_arm
    reference, start = build_reference(model_arm, args)
    gains = default_gains(model_arm, args.controller, args.bandwidth, rule="bandwidth")
    for name in gains:
        value = getattr(args, name, None)
        if value is not None:
            _check_gain_size(model_arm, value, name)
            gains[name] = value
    extra = {"switching": args.switching} if args.controller == "smc" else {}
    extra = {"derivative": args.derivative} if args.controller == "pid" else extra
    controller = make_controller(args.controller, model_arm, **gains, **extra)
    duration = args.duration
    if duration is None:
        duration = reference.duration + 1.0 if args.reference == "pick-place" else 5.0
    transient = 1.0 if args.transient is None else args.transient
    if args.transient is not None and not 0.0 <= transient < duration:
        raise ConfigurationError(
            f"--transient: must be >= 0 s and shorter than the duration {duration:g} s, "
            f"got {transient:g} s"
        )
    limit = args.torque_limit
    if limit is not None and limit != "urdf":
        try:
            limit = numbers(limit)
        except argparse.ArgumentTypeError as err:
            raise ConfigurationError(f"--torque-limit: {err}; or 'urdf'") from None
    result = simulate(
        plant,
        controller,
        reference,
        duration,
        dt=args.dt,
        q0=start,
        integrator=args.integrator,
        control_dt=args.control_dt,
        torque_limit=limit,
    )
    metrics = experiment_metrics(result, reference, start, transient)
    metrics["setup"] = {
        "arm": model_arm.name,
        "source": str(model_arm.urdf_path),
        "gravity": args.gravity,
        "payload": args.payload,
        "controller": args.controller,
        "controller_name": controller.name,
        "gains": gains | extra,
        "reference": repr(reference),
        "start": start.tolist(),
        "duration": duration,
        "dt": args.dt,
        "control_dt": result.control_dt,
        "integrator": result.integrator,
        "torque_limit": limit,
    }
    with open(args.out / "metrics.json", "w", encoding="utf-8") as fh:
        json.dump(metrics, fh, indent=2, allow_nan=False)
    write_plots(result, args.out, f"{model_arm.name}: {controller.name}, {args.reference}")
    print_summary(result, metrics, args.out)
    return 0 if result.success else 1


def _check_gain_size(arm: Any, value: float | list[float], name: str) -> None:
    """A per-joint gain must have one entry per joint of the arm."""
    if isinstance(value, list) and len(value) != arm.nv:
        raise ConfigurationError(
            f"--{name}: has {len(value)} entries, but the arm {arm.name!r} has {arm.nv} joints; "
            f"give 1 number or {arm.nv} (one per joint)"
        )
