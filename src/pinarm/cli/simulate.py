"""``pinarm simulate``: one closed-loop experiment on any arm, with plots and metrics.json.

Defaults: the arm starts at rest at its neutral pose; the step target (and the pick pose) is the
neutral pose + 0.5 rad on even joints and − 0.5 rad on odd ones, kept inside the joint limits
(10 % of the range from each end); the place pose mirrors it. Gains come from one bandwidth ω
(``--bandwidth``) by the study's design rules, or by the rule ``--gain-rule`` names (see
:mod:`pinarm.controllers.gains`); any gain given explicitly wins.
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinarm.cli._shared import (
    GAIN_FLAGS,
    add_arm_flags,
    add_controller_flag,
    add_gain_flags,
    add_task_flags,
    build_task,
    default_of,
    explicit_gains,
    load,
    option_default,
    out_path,
    output_folder,
    parse_numbers,
    task_gains,
)
from pinarm.cli.config_file import add_config_flag, apply_config
from pinarm.cli.plant import add_plant_flags, plant_options, plant_setup, verdict_lines
from pinarm.cli.summary import number, print_outcome, print_table
from pinarm.controllers.factory import gain_help
from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    from pinarm.simulation.result import SimulationResult

TRANSIENT = 1.0
"""Tracking metrics are also reported after this time [s] when the run is longer."""


def plain(text: str) -> str:
    """Docstring text without its reST markup (``x`` and :mod:`x` become x), for ``--help``."""
    text = re.sub(r":\w+:`~?([^`]+)`", r"\1", text)
    return text.replace("``", "")


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``pinarm simulate``."""
    from pinarm.controllers.sliding_mode import SWITCHING
    from pinarm.simulation import simulate
    from pinarm.simulation.simulate import INTEGRATOR_ALIASES, INTEGRATORS

    lines = (__doc__ or "").splitlines()
    p = sub.add_parser(
        "simulate",
        help="run one closed-loop experiment on an arm; write plots and metrics.json",
        description=plain(lines[0] + " " + " ".join(lines[2:])),
    )
    add_arm_flags(p)
    add_controller_flag(p)
    add_task_flags(p, reference="step")
    p.add_argument(
        "--dt",
        type=float,
        default=default_of(simulate, "dt"),
        help="integration step [s] (default %(default)g)",
    )
    p.add_argument(
        "--control-dt",
        type=float,
        default=default_of(simulate, "control_dt"),
        help="control period [s], a multiple of dt (default dt)",
    )
    p.add_argument(
        "--integrator",
        choices=(*INTEGRATORS, *INTEGRATOR_ALIASES),
        default=default_of(simulate, "integrator"),
        help="rk4 (default), euler (semi-implicit Euler, also called semi-implicit or "
        "semi-implicit-euler) or adaptive (scipy's RK45)",
    )
    g = p.add_argument_group(
        "poses and references (joint positions in each joint's unit, rad or m; one number or one "
        "per joint)"
    )
    g.add_argument(
        "--start", type=parse_numbers, default=None, help="initial pose (default neutral)"
    )
    g.add_argument("--target", type=parse_numbers, default=None, help="step target / pick pose")
    g.add_argument("--place", type=parse_numbers, default=None, help="place pose (pick-place)")
    for flag, kind, what in (
        ("amplitude", parse_numbers, "sine amplitude [rad or m]"),
        ("frequency", parse_numbers, "sine frequency [Hz]"),
        ("move-time", float, "pick-place move [s]"),
        ("dwell-time", float, "pick-place dwell [s]"),
    ):
        default = default_of(build_task, flag.replace("-", "_"))
        g.add_argument(
            f"--{flag}", type=kind, default=default, help=f"{what} (default %(default)g)"
        )
    c = add_gain_flags(p)
    for name in GAIN_FLAGS:
        c.add_argument(f"--{name}", type=parse_numbers, default=None, help=gain_help(name))
    c.add_argument(
        "--switching",
        choices=SWITCHING,
        default=None,
        help=f"SMC / integral-smc switching (default {option_default('switching')})",
    )
    c.add_argument(
        "--derivative",
        choices=("measurement", "error"),
        default=None,
        help=f"PID damping term (default {option_default('derivative')})",
    )
    p.add_argument(
        "--torque-limit",
        default=default_of(simulate, "torque_limit"),
        metavar="N·m|urdf",
        help="clip |τ| per joint: numbers or 'urdf'",
    )
    add_plant_flags(p)
    add_config_flag(p)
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
        help=f"tracking metrics also after this time [s], 0 <= transient < duration (default "
        f"{TRANSIENT:g}, skipped for runs of {TRANSIENT:g} s or less)",
    )
    p.add_argument(
        "--out",
        type=out_path,
        default=Path("out/simulate"),
        help="output folder (default out/simulate)",
    )
    p.add_argument(
        "--csv",
        type=Path,
        default=None,
        metavar="PATH",
        help="also write the time series (t, q, v, τ, references, e, s; units in the header) as CSV",
    )
    p.add_argument(
        "--parquet",
        type=Path,
        default=None,
        metavar="PATH",
        help="the same as a Parquet file (needs pyarrow: pip install 'pinarm[parquet]')",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the experiment, write the plots and metrics.json, print a summary."""
    from pinarm.cli.export import check_parquet, write_csv, write_parquet
    from pinarm.controllers.factory import make_controller
    from pinarm.metrics import verdict
    from pinarm.metrics.of_run import experiment_metrics
    from pinarm.plots import write_plots
    from pinarm.references import Step
    from pinarm.simulation import simulate

    args = apply_config(args)
    output_folder(args.out)
    if args.parquet is not None:
        check_parquet()
    model_arm = load(args)
    plant = model_arm.with_payload(args.payload) if args.payload else model_arm
    task = build_task(
        model_arm,
        args.reference,
        start=args.start,
        target=args.target,
        place=args.place,
        amplitude=args.amplitude,
        frequency=args.frequency,
        move_time=args.move_time,
        dwell_time=args.dwell_time,
        duration=args.duration,
    )
    control_period = args.dt if args.control_dt is None else args.control_dt
    gains = task_gains(model_arm, args.controller, task, args, control_period)
    given, extra = explicit_gains(model_arm, args.controller, gains, args)
    controller = make_controller(args.controller, model_arm, **gains, **extra)
    duration = task.duration
    transient = TRANSIENT if args.transient is None else args.transient
    if args.transient is not None and not 0.0 <= transient < duration:
        raise ConfigurationError(
            f"--transient: must be >= 0 s and shorter than the duration {duration:g} s, "
            f"got {transient:g} s"
        )
    limit = args.torque_limit
    if limit is not None and limit != "urdf":
        try:
            limit = parse_numbers(limit)
        except argparse.ArgumentTypeError as err:
            raise ConfigurationError(f"--torque-limit: {err}; or 'urdf'") from None
    plant_kw = plant_options(args)
    result = simulate(
        plant,
        controller,
        task.reference,
        duration,
        dt=args.dt,
        q0=task.start,
        integrator=args.integrator,
        control_dt=args.control_dt,
        torque_limit=limit,
        **plant_kw,
    )
    target = task.reference.target if isinstance(task.reference, Step) else None
    metrics = experiment_metrics(result, transient, start=task.start, step_target=target)
    metrics["setup"] = (
        {
            "arm": model_arm.name,
            "source": str(model_arm.urdf_path),
            "gravity": args.gravity,
            "payload": args.payload,
            "controller": args.controller,
            "controller_name": controller.name,
            "gains": gains | extra,
            "gain_rule": {"rule": args.gain_rule, "bandwidth": args.bandwidth, "given": given},
            "reference": repr(task.reference),
            "start": task.start.tolist(),
            "duration": duration,
            "dt": args.dt,
            "control_dt": result.control_dt,
            "integrator": result.integrator,
            "torque_limit": limit,
        }
        | plant_setup(plant_kw)
        | {"config": None if args.config is None else str(args.config)}
    )
    metrics["verdict"] = verdict(result).as_dict()
    with open(args.out / "metrics.json", "w", encoding="utf-8") as fh:
        json.dump(metrics, fh, indent=2, allow_nan=False)
    write_plots(result, args.out, f"{model_arm.name}: {controller.name}, {args.reference}")
    print_summary(result, metrics, args.out)
    if args.csv is not None:
        print(f"  wrote {write_csv(result, plant, args.csv)}")
    if args.parquet is not None:
        print(f"  wrote {write_parquet(result, plant, args.parquet)}")
    return 0 if result.success else 1


def print_summary(result: SimulationResult, metrics: dict[str, Any], out: Path) -> None:
    """The console summary: the verdict and the gain rule, the gains used per joint, then what
    happened per joint (:func:`pinarm.cli.summary.print_outcome`)."""
    print("\n".join(verdict_lines(result)))
    setup = metrics["setup"]
    rule = setup["gain_rule"]
    given = f"; given: {', '.join(rule['given'])}" if rule["given"] else ""
    print(f"gains by the {rule['rule']} rule, ω = {rule['bandwidth']:g} rad/s{given}")
    names = metrics["joints"]
    gains = {k: v for k, v in setup["gains"].items() if not isinstance(v, str)}
    columns = {k: v if isinstance(v, list) else [v] * len(names) for k, v in gains.items()}
    if columns:
        print_table(names, {k: [number(x) for x in v] for k, v in columns.items()})
    print_outcome(metrics)
    print(f"  wrote {out}/metrics.json, tracking.png, error.png, torque.png")
