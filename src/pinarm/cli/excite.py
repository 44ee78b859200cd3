"""``pinarm excite ARM --duration S --out traj.csv``: an optimised excitation trajectory
(:class:`pinarm.Excitation`) as CSV, to run on the arm and record for ``pinarm identify``."""

from __future__ import annotations

import argparse

from pinarm.arm.load import load_arm
from pinarm.cli._shared import add_load_flags, default_of, load, out_path


def add_arm_source(p: argparse.ArgumentParser) -> None:
    """The positional ``ARM`` of ``pinarm excite`` and ``pinarm identify``."""
    p.add_argument(
        "arm",
        metavar="ARM",
        nargs="?",
        default=default_of(load_arm, "source"),
        help="a URDF file or a robot name (default: the paper's two-link arm)",
    )


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``pinarm excite``."""
    from pinarm.identify.excitation import Excitation

    p = sub.add_parser(
        "excite",
        help="write an excitation trajectory for identification (a Fourier series) as CSV",
        description="Optimise a finite Fourier series (Swevers 1997) for the condition number of "
        "the arm's base regressor within its position, velocity and acceleration limits, and "
        "write it as CSV: t [s], then q_ref_JOINT, v_ref_JOINT, a_ref_JOINT per joint.",
    )
    add_arm_source(p)
    p.add_argument(
        "--duration", type=float, default=60.0, help="length of the file [s] (default 60)"
    )
    p.add_argument("--out", type=out_path, required=True, metavar="FILE", help="the CSV to write")
    p.add_argument("--dt", type=float, default=1e-3, help="sample period [s] (default 0.001)")
    p.add_argument("--period", type=float, default=default_of(Excitation, "period"),
                   help="the series' period [s] (default %(default)s; the file repeats it)")  # fmt: skip
    p.add_argument("--harmonics", type=int, default=default_of(Excitation, "harmonics"),
                   help="harmonics of 1/period (default %(default)s)")  # fmt: skip
    p.add_argument("--speed", type=float, default=default_of(Excitation, "speed"),
                   help="fraction of each URDF velocity limit to use (default %(default)s)")  # fmt: skip
    p.add_argument("--acceleration", type=float, default=default_of(Excitation, "acceleration"),
                   help="acceleration limit [rad/s²] (default %(default)s)")  # fmt: skip
    p.add_argument("--friction", default=default_of(Excitation, "friction"),
                   help="friction terms to excite, joined by + (default %(default)s)")  # fmt: skip
    p.add_argument("--seed", type=int, default=default_of(Excitation, "seed"),
                   help="seed of the random starts (default %(default)s)")  # fmt: skip
    add_load_flags(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Optimise the excitation and write the CSV."""
    from pinarm.errors import ConfigurationError
    from pinarm.identify.excitation import Excitation

    if args.out.is_dir():
        raise ConfigurationError(f"--out: {args.out} is a folder; give a file name (traj.csv)")
    arm = load(args)
    ex = Excitation(
        arm,
        period=args.period,
        harmonics=args.harmonics,
        speed=args.speed,
        acceleration=args.acceleration,
        friction=args.friction,
        seed=args.seed,
    )
    out = ex.to_csv(args.out, duration=args.duration, dt=args.dt)
    print(
        f"{out}: {args.duration:g} s at {1 / args.dt:g} Hz, period {ex.period:g} s, "
        f"{ex.harmonics} harmonics; condition number of the base regressor {ex.condition_number:.4g}"
    )
    return 0
