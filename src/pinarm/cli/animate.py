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
    Given,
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
from pinarm.cli.progress import ProgressBar
from pinarm.errors import ConfigurationError, PinarmError


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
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
        help="the page to write, a .html file (default out/animate.html); or a video, .mp4, "
        ".webm or .gif, filmed from the page by headless Chromium at --fps (needs chromium and "
        "pip install 'pinarm[video]')",
    )
    p.add_argument(
        "--size",
        action=Given,
        default="1280x720",
        metavar="WxH",
        help="a video's width and height in pixels (default %(default)s)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="overwrite --out even if it is not a pinarm page (or, for a video, not a video)",
    )
    p.add_argument(
        "--batch",
        metavar="RESULT_DIR",
        default=None,
        help="view a saved sweep's rollouts instead: the folder pinarm sweep --out wrote; its "
        "rollouts are rerun from its config.toml and drawn as ghosts in one page",
    )
    p.add_argument(
        "--rollouts",
        metavar="I,J,...",
        type=_rollouts,
        default=None,
        help="with --batch: the rollout indices to draw (of every controller that has them); "
        "default the best, the median and the worst of each controller",
    )
    add_gain_flags(p)
    p.set_defaults(run=run)


def _rollouts(text: str) -> list[int]:
    from pinarm.cli.animate_batch import parse_rollouts

    return parse_rollouts(text)


def _record_default(name: str) -> Deferred:
    """The default of :func:`pinarm.viz.record`'s ``name`` (read when needed: meshcat is slow
    to import)."""

    def read() -> Any:
        from pinarm import viz

        return default_of(viz.record, name)

    return Deferred(read, "viz.record's")


VIDEOS = (".mp4", ".webm", ".gif")
"""The ``--out`` suffixes that write a video instead of a page."""


def is_video(path: Path) -> bool:
    """Whether ``--out`` names a video (by its suffix, :data:`VIDEOS`)."""
    return path.suffix.lower() in VIDEOS


def check_out(path: Path, *, force: bool = False) -> None:
    """Refuse an ``--out`` that is not a ``.html``/``.htm`` (or video) name, is a folder, or is
    an existing file that is not a page pinarm wrote, or not a video of its type (unless
    ``force``)."""
    from pinarm.viz.html import is_pinarm_page

    if path.suffix.lower() not in (".html", ".htm", *VIDEOS):
        raise ConfigurationError(
            f"--out: expected a .html file name (or {', '.join(VIDEOS)} for a video), "
            f"got {str(path)!r}"
        )
    if path.is_dir():
        raise ConfigurationError(f"--out: {path} is a folder; give a .html file name")
    if path.is_symlink() and not force:
        raise ConfigurationError(
            f"--out: {path} is a symbolic link (to {path.resolve()}); refusing to write through "
            "it (give the real path, or pass --force)"
        )
    if is_video(path):
        from pinarm.viz.video import is_video_file

        if path.exists() and not force and not is_video_file(path):
            raise ConfigurationError(
                f"--out: {path} exists and is not a {path.suffix.lower()} video; refusing to "
                "overwrite it (choose another name, or pass --force)"
            )
        return
    if path.exists() and not force and not is_pinarm_page(path):
        raise ConfigurationError(
            f"--out: {path} exists and is not a page pinarm wrote; refusing to overwrite it "
            "(choose another name, or pass --force)"
        )


def _kinds(args: argparse.Namespace) -> list[str]:
    from pinarm.controllers.factory import KINDS

    if args.compare is None:
        return [args.controller]
    if "controller" in getattr(args, "given", ()):
        raise ConfigurationError(
            f"--compare and --controller conflict: --compare {args.compare} names the controllers "
            "to show; drop --controller (or drop --compare to show one)"
        )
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


def _run_batch(args: argparse.Namespace) -> int:
    """``--batch``: refuse the options that make no sense with it, then write its page."""
    from pinarm.cli import animate_batch

    if args.batch is None:
        raise ConfigurationError("--rollouts: applies to --batch RESULT_DIR only")
    given = set(getattr(args, "given", ()))
    clashes = [flag for flag, on in (("--compare", args.compare is not None), ("--live", args.live),
               ("--controller", "controller" in given)) if on]  # fmt: skip
    if clashes or is_video(args.out):
        what = ", ".join(clashes) or f"a video --out ({args.out.name})"
        raise ConfigurationError(
            f"--batch: the rollouts and their controllers come from the sweep's folder; drop {what}"
        )
    return animate_batch.run(args)


def run(args: argparse.Namespace) -> int:
    """Simulate, record, write the page (and play it live with ``--live``)."""
    from pinarm import viz
    from pinarm.controllers.factory import label

    check_out(args.out, force=args.force)
    if args.batch is not None or args.rollouts is not None:
        return _run_batch(args)
    video = is_video(args.out)
    if "size" in getattr(args, "given", ()) and not video:
        raise ConfigurationError(
            f"--size: applies to a video --out ({', '.join(VIDEOS)}), not {args.out.name!r}"
        )
    if video:
        from pinarm.viz.video import check_browser, parse_size, require, writable_folder

        size = parse_size(args.size)
        writable_folder(args.out.parent)
        check_browser(require()[1])  # before the runs: what to install, a browser that fails
    arm, runs = simulate_runs(args)
    if len(runs) == 1:
        kind, result = runs[0]
        title = f"{arm.name}: {result.controller}, {args.reference}"
        rec = viz.record(arm, result, fps=args.fps, speed=args.speed, title=title)
    else:
        labelled = [(arm, result, result.controller) for _, result in runs]
        title = f"{arm.name}, {args.reference}: " + " vs ".join(label(k) for k, _ in runs)
        # each run in its controller's color in the study's figures (pinarm.style)
        rec = viz.record_comparison(labelled, fps=args.fps, speed=args.speed, title=title)
    try:
        if video:
            print(f"filming {args.out.name}: {rec.duration:.1f} s at {rec.fps:g} fps …", flush=True)
            from pinarm.viz.video import save_video

            bar = ProgressBar(0, "pinarm animate", "frames")
            try:
                path = save_video(rec, args.out, fps=rec.fps, size=size, progress=bar)
            finally:
                bar.close()
        else:
            path = rec.save(args.out)
    except OSError as err:
        raise PinarmError(f"--out: cannot write {args.out}: {err.strerror or err}") from err
    mb = path.stat().st_size / 1e6
    what = f"{size[0]}×{size[1]}, " if video else ""
    print(f"wrote {path} ({mb:.2f} MB, {what}{rec.duration:.1f} s at {rec.fps:g} fps)")
    for kind, result in runs:
        if not result.success:
            print(f"  {kind}: {result.message}", file=sys.stderr)
    if args.live:
        with viz.live(rec) as viewer:
            print(f"live viewer: {viewer.url} (press Enter to stop)")
            sys.stdin.readline()
    return 0 if all(result.success for _, result in runs) else 1
