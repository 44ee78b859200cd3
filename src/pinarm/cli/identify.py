"""``pinarm identify ARM --data FILE --out DIR``: identify the arm from a recorded run and write
``identified.urdf``, ``parameters.csv`` (the base parameters with σ) and ``report.html``."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from pinarm.cli._shared import add_load_flags, default_of, load, out_path, output_folder
from pinarm.cli.excite import add_arm_source

OUTPUTS = ("identified.urdf", "parameters.csv", "report.html")
"""The files ``pinarm identify`` writes in ``--out``."""


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``pinarm identify``."""
    from pinarm.identify.estimate import identify

    p = sub.add_parser(
        "identify",
        help="identify inertial parameters and friction from a recorded run (CSV/Parquet)",
        description="Fit the arm's base parameters and joint friction to a recorded run (the "
        "columns of `pinarm simulate --csv`: t [s], q_JOINT, tau_JOINT, optionally v_JOINT and "
        "a_JOINT) and write identified.urdf, parameters.csv and report.html in --out.",
    )
    add_arm_source(p)
    p.add_argument("--data", type=Path, required=True, metavar="FILE", help="the recorded run")
    p.add_argument("--out", type=out_path, required=True, metavar="DIR", help="the folder to write")
    p.add_argument("--friction", default=default_of(identify, "friction"),
                   help="friction terms joined by + from viscous, coulomb, offset, or none "
                        "(default %(default)s)")  # fmt: skip
    p.add_argument("--armature", action="store_true", help="identify the joints' armature too")
    p.add_argument("--no-consistent", dest="consistent", action="store_false",
                   default=default_of(identify, "consistent"),
                   help="plain weighted least squares, without the physical-consistency "
                        "constraints")  # fmt: skip
    p.add_argument("--cutoff", type=float, default=None,
                   help="low-pass cutoff [Hz] (default 10 when q̇, q̈ are derived, else none)")  # fmt: skip
    add_load_flags(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Identify, then write the three files (nothing is written when identification fails)."""
    from pinarm.errors import ConfigurationError
    from pinarm.identify.estimate import identify

    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise ConfigurationError(f"--out: {out} is a file, not a folder; give a folder to write to")
    arm = load(args)
    ident = identify(
        arm,
        args.data,
        friction=args.friction,
        armature=args.armature,
        consistent=args.consistent,
        cutoff=args.cutoff,
    )
    if arm.urdf_path is None:
        raise ConfigurationError("the arm has no URDF file to rewrite; give a URDF file as ARM")
    output_folder(out)
    urdf = ident.to_urdf(out / OUTPUTS[0])
    tmp = out / f".{OUTPUTS[1]}.part"
    ident.base_parameters.to_csv(tmp, index=False)
    os.replace(tmp, out / OUTPUTS[1])
    report = ident.report(out)
    rms = ", ".join(f"{100 * r:.2f} %" for r in ident.relative_rms)
    print(f"{ident}\nrelative residual RMS per joint: {rms}")
    print(f"wrote {urdf}, {out / OUTPUTS[1]}, {report}")
    return 0
