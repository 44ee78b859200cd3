"""``pinarm info``: an arm's joints, links, masses, and M and g at the neutral configuration."""

from __future__ import annotations

import argparse
import json
from typing import Any


def add(sub: Any) -> None:
    p = sub.add_parser(
        "info",
        help="print an arm's joints, links, masses, and M and g at the neutral configuration",
        description="Print an arm: joints (type, axis, limits), links with masses, total mass, "
        "nq/nv, gravity, and M(q) and g(q) at the neutral configuration.",
    )
    p.add_argument(
        "source",
        nargs="?",
        default=None,
        help="a URDF file or a robot name (default: the paper's two-link arm)",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--gravity", type=float, default=9.81, help="gravity [m/s²] (default 9.81)")
    p.add_argument(
        "--package-dir",
        action="append",
        default=None,
        metavar="DIR",
        help="a folder to resolve package:// mesh paths in (repeatable)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from pinarm.arm.describe import arm_summary, format_summary
    from pinarm.arm.load import load_arm

    arm = load_arm(args.source, package_dirs=args.package_dir, gravity=args.gravity)
    summary = arm_summary(arm)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_summary(summary))
    return 0
