"""``pinarm check``: an arm's model checked (structure, inertias, dynamics, actuation, MuJoCo)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from pinarm.cli._shared import add_load_flags, load
from pinarm.errors import PinarmError

EXIT_PASS = 0
EXIT_FAIL = 1
"""``pinarm check``'s status with failures (2, an arm that cannot be loaded, is the CLI's error)."""


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``pinarm check``."""
    from pinarm.check.run import ENGINES, SAMPLES

    p = sub.add_parser(
        "check",
        help="check an arm's model: limits, inertias against geometry, dynamics identities, "
        "gravity against effort limits, optionally MuJoCo",
        description="Check an arm's model. Exit status 0 without failure, 1 with failures, "
        "2 when the arm cannot be loaded.",
    )
    p.add_argument("arm", metavar="ARM", help="a URDF file or a robot name")
    p.add_argument("--json", action="store_true", help="print the findings as JSON")
    p.add_argument("--html", metavar="FILE", type=Path, default=None, help="write a 3-D page")
    p.add_argument("--against", choices=ENGINES, default=None, help="compare with a second engine")
    p.add_argument(
        "--samples",
        type=_samples,
        default=SAMPLES,
        metavar="N",
        help="random states of the dynamics checks (default %(default)s)",
    )
    p.add_argument("--seed", type=_seed, default=0, metavar="S", help="their seed (default 0)")
    p.add_argument(
        "--payload",
        type=_payload,
        default=0.0,
        metavar="KG",
        help="a point mass at the end effector for the actuation check [kg]",
    )
    p.add_argument("--all", action="store_true", help="list the passed checks too")
    add_load_flags(p)
    p.set_defaults(run=run)


def _samples(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= 100_000:
        raise argparse.ArgumentTypeError(f"expected a whole number from 1 to 100000, got {text!r}")
    return n


def _seed(text: str) -> int:
    try:
        seed = int(text)
    except ValueError:
        seed = -1
    if seed < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, got {text!r}")
    return seed


def _payload(text: str) -> float:
    try:
        mass = float(text)
    except ValueError:
        mass = float("nan")
    if not 0 <= mass < 1e6:
        raise argparse.ArgumentTypeError(f"expected a mass >= 0 [kg], got {text!r}")
    return mass


def run(args: argparse.Namespace) -> int:
    """Check the arm; print the table or the JSON; 1 if any check failed."""
    from pinarm.check import check_arm, load_for_check

    def load_with(strict: bool) -> Any:
        return load(argparse.Namespace(**{**vars(args), "strict": strict}))

    arm, loaded = load_for_check(load_with, strict=args.strict)
    report = check_arm(
        arm, samples=args.samples, seed=args.seed, payload=args.payload, against=args.against
    )
    report.checks[:0] = loaded
    if args.html is not None:
        from pinarm.check.page import write_page

        write_page(arm, report, args.html)
    if args.json:
        try:
            print(json.dumps(report.as_json(), indent=2, allow_nan=False))
        except ValueError:
            raise PinarmError(
                "a finding holds a number JSON cannot carry; please report it"
            ) from None
    else:
        print(report.table(all_checks=args.all))
        if args.html is not None:
            print(f"page: {args.html}")
    return EXIT_FAIL if report.verdict == "fail" else EXIT_PASS
