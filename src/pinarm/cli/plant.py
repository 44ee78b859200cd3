"""``pinarm simulate``'s plant flags (friction, joint limits, sensor noise and delay) and the
verdict line of its summary."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    from pinarm.simulation import SimulationResult


def add_plant_flags(p: argparse.ArgumentParser) -> None:
    """Register ``--friction``, ``--limits``, ``--noise``, ``--quantization``, ``--delay``,
    ``--velocity`` and ``--seed``."""
    g = p.add_argument_group("plant and sensing (all off by default)")
    g.add_argument(
        "--friction",
        choices=("none", "urdf"),
        default="none",
        help="joint friction: the URDF's <dynamics damping friction> (urdf) or none",
    )
    g.add_argument(
        "--limits",
        choices=("on", "off"),
        default="off",
        help="joint position stops (exact clamp) and velocity-limit reports",
    )
    g.add_argument("--noise", type=float, default=0.0, metavar="SIGMA", help="σ [rad] of q noise")
    g.add_argument(
        "--quantization", type=float, default=0.0, metavar="RAD", help="encoder resolution [rad]"
    )
    g.add_argument(
        "--delay", type=float, default=0, metavar="N", help="measurement delay [control periods]"
    )
    g.add_argument(
        "--velocity",
        choices=("true", "filtered"),
        default="true",
        help="the controller's velocity: exact, or a filtered finite difference",
    )
    g.add_argument("--seed", type=int, default=None, help="the noise's seed (needed with --noise)")


def plant_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`pinarm.simulate` the plant flags ask for."""
    from pinarm.simulation import Sensor

    options: dict[str, Any] = {
        "friction": None if args.friction == "none" else args.friction,
        "joint_limits": args.limits == "on",
    }
    if args.noise or args.quantization or args.delay or args.velocity != "true":
        if args.noise and args.seed is None:
            raise ConfigurationError(
                "--noise: give --seed N too, so that the run (and its metrics.json) can be "
                "reproduced"
            )
        if not (float(args.delay).is_integer() and args.delay >= 0):
            raise ConfigurationError(
                f"--delay: must be a whole number of control periods >= 0, got {args.delay:g}; "
                "choose --control-dt so that the delay is a multiple of it"
            )
        delay = int(args.delay)
        options["sensor"] = Sensor(
            noise=args.noise,
            quantization=args.quantization,
            delay=delay,
            velocity=args.velocity,
            seed=args.seed,
        )
    return options


def plant_setup(options: dict[str, Any]) -> dict[str, Any]:
    """The plant options as metrics.json's ``setup`` records them."""
    sensor = options.get("sensor")
    return {
        "friction": options["friction"],
        "joint_limits": options["joint_limits"],
        "sensor": None
        if sensor is None
        else {
            "noise": sensor.noise,
            "quantization": sensor.quantization,
            "delay": sensor.delay,
            "velocity": sensor.velocity,
            "seed": sensor.seed,
        },
    }


def verdict_lines(result: SimulationResult) -> list[str]:
    """The summary's verdict: the headline, then one indented line per further finding."""
    from pinarm.metrics import verdict

    lines = verdict(result).lines
    return [f"{result.controller}: {lines[0]} — {result.message}"] + [
        f"  {line}" for line in lines[1:]
    ]
