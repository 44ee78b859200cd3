"""``pinarm animate``: simulate, then write the animation as one self-contained HTML page.

With no options: the paper's arm (with the study's gravity), the pick-and-place task with the sliding
mode controller, gains by the study's design rules, written to ``out/animate.html``. ``--compare
pid,smc`` runs several controllers on the same task and shows them side by side; ``--live`` plays in
a meshcat viewer on 127.0.0.1 until Enter is pressed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from pinarm.cli._shared import (
    Deferred,
    add_arm_flags,
    add_controller_flag,
    add_gain_flags,
    add_task_flags,
    build_task,
    default_of,
    load,
    out_path,
    task_gains,
)
from pinarm.errors import ConfigurationError, PinarmError


def add(sub: Any) -> None:
    """Register ``pinarm animate``."""
    p = sub.add_parser(
        "animate",
        help="simulate and write the arm's animation as a self-contained HTML page",
        description=" ".join(__doc__.split("\n\n")[1].split()),
    )
    add_arm_flags(p, study=True)
    add_controller_flag(p)
    add_task_flags(p, reference="pick-place")
    p.add_argument(
        "--compare",
        default=None,
        metavar="KINDS",
        help="comma-separated controllers to show side by side, e.g. pid,smc",
    )
    for flag, what in (("fps", "display rate, 30–60"), ("speed", "1 = real time")):
        p.add_argument(
            f"--{flag}",
            type=float,
            default=_record_default(flag),
            help=f"{what} (default %(default)s)",
        )
    p.add_argument("--live", action="store_true", help="also play in a live viewer on 127.0.0.1")
    p.add_argument(
        "--out",
        type=out_path,
        default=Path("out/animate.html"),
        help="the page to write, a .html file (default out/animate.html)",
    )
    p.add_argument(
        "--force", action="store_true", help="overwrite --out even if it is not a pinarm page"
    )
    add_gain_flags(p)
    p.set_defaults(run=run)


def _record_default(name: str) -> Deferred:
    """The default of :func:`pinarm.viz.record`'s ``name`` (read when needed: meshcat is slow
    to import)."""

    def read() -> Any:
        from pinarm import viz

        return default_of(viz.record, name)

    return Deferred(read, "viz.record's")


def check_out(path: Path, *, force: bool = False) -> None:
    """Refuse an ``--out`` that is not a ``.html``/``.htm`` name, is a folder, or is an existing
    file that is not a page pinarm wrote (unless ``force``)."""
    from pinarm.viz.html import is_pinarm_page

    if path.suffix.lower() not in (".html", ".htm"):
        raise ConfigurationError(f"--out: expected a .html file name, got {str(path)!r}")
    if path.is_dir():
        raise ConfigurationError(f"--out: {path} is a folder; give a .html file name")
    if path.is_symlink() and not force:
        raise ConfigurationError(
            f"--out: {path} is a symbolic link (to {path.resolve()}); refusing to write through "
            "it (give the real path, or pass --force)"
        )
    if path.exists() and not force and not is_pinarm_page(path):
        raise ConfigurationError(
            f"--out: {path} exists and is not a page pinarm wrote; refusing to overwrite it "
            "(choose another name, or pass --force)"
        )


def _kinds(args: argparse.Namespace) -> list[str]:
    from pinarm.controllers.factory import KINDS

    if args.compare is None:
        return [args.controller]
    kinds = [k.strip().lower() for k in args.compare.split(",") if k.strip()]
    bad = [k for k in kinds if k not in KINDS]
    if bad or not kinds:
        raise ConfigurationError(
            f"--compare: expected controllers from {', '.join(KINDS)} separated by commas, "
            f"got {args.compare!r}"
        )
    return kinds


def simulate_runs(args: argparse.Namespace) -> tuple[Any, list[tuple[str, Any]]]:
    """Load the arm and simulate the task once per controller kind; returns (arm, [(kind, result)])."""
    from pinarm.controllers.factory import make_controller
    from pinarm.simulation import simulate

    kinds = _kinds(args)
    arm = load(args)
    task = build_task(arm, args.reference, duration=args.duration)
    dt = default_of(simulate, "dt")
    runs = []
    for kind in kinds:
        controller = make_controller(kind, arm, **task_gains(arm, kind, task, args, dt))
        runs.append((kind, simulate(arm, controller, task.reference, task.duration, q0=task.start)))
    return arm, runs


def run(args: argparse.Namespace) -> int:
    """Simulate, record, write the page (and play it live with ``--live``)."""
    from pinarm import viz
    from pinarm.controllers.factory import label
    from pinarm.style import CONTROLLER_COLORS

    check_out(args.out, force=args.force)
    arm, runs = simulate_runs(args)
    if len(runs) == 1:
        kind, result = runs[0]
        title = f"{arm.name}: {result.controller}, {args.reference}"
        rec = viz.record(arm, result, fps=args.fps, speed=args.speed, title=title)
    else:
        labelled = [(arm, result, result.controller) for _, result in runs]
        title = f"{arm.name}, {args.reference}: " + " vs ".join(label(k) for k, _ in runs)
        colors = [
            CONTROLLER_COLORS[kind] for kind, _ in runs
        ]  # the study's figures' colors (pinarm.style)
        rec = viz.record_comparison(
            labelled, fps=args.fps, speed=args.speed, title=title, colors=colors
        )
    try:
        path = rec.save(args.out)
    except OSError as err:
        raise PinarmError(f"--out: cannot write {args.out}: {err.strerror or err}") from err
    size = path.stat().st_size
    print(f"wrote {path} ({size / 1e6:.2f} MB, {rec.duration:.1f} s at {rec.fps:g} fps)")
    for kind, result in runs:
        if not result.success:
            print(f"  {kind}: {result.message}", file=sys.stderr)
    if args.live:
        with viz.live(rec) as viewer:
            print(f"live viewer: {viewer.url} (press Enter to stop)")
            sys.stdin.readline()
    return 0 if all(result.success for _, result in runs) else 1
