"""``pinarm info``: an arm's joints, links, masses, and M and g at the neutral configuration."""

from __future__ import annotations

import argparse
import json

from pinarm.arm.load import load_arm
from pinarm.cli._shared import add_load_flags, default_of, load
from pinarm.errors import PinarmError


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``pinarm info``."""
    p = sub.add_parser(
        "info",
        help="print an arm's joints, links, masses, and M and g at the neutral configuration",
        description="Print an arm: joints (type, axis, limits), links with masses, total mass, "
        "nq/nv, gravity, and M(q) and g(q) at the neutral configuration.",
    )
    p.add_argument(
        "arm",
        metavar="SOURCE",
        nargs="?",
        default=default_of(load_arm, "source"),
        help="a URDF file or a robot name (default: the paper's two-link arm)",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_load_flags(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Print the arm's summary, as text or JSON."""
    from pinarm.arm.describe import arm_summary, format_summary

    arm = load(args)
    summary = arm_summary(arm)
    if args.json:
        try:  # JSON has no NaN or Infinity: never print them as if it had
            text = json.dumps(summary, indent=2, allow_nan=False)
        except ValueError:
            raise PinarmError(
                "the arm's summary holds a number that is not finite (NaN or infinity), which "
                "JSON cannot carry; check the URDF's masses, lengths and --gravity"
            ) from None
        print(text)
    else:
        print(format_summary(summary))
    return 0
