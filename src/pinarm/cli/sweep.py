"""``pinarm sweep``: many rollouts (or a gain search) from a TOML config, to a results folder.

Writes ``results.parquet``, ``results.csv`` (one row per rollout: controller, parameters,
metrics), ``sweep.html`` (self-contained: summary, distributions, success rate, scatter and
Pareto plots, the best and worst rollouts animated), the PNGs, and the config back as
``config.toml``. A progress bar goes to stderr; Ctrl-C writes the chunks that finished.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.cli._shared import out_path, output_folder
from pinarm.cli.arm_options import add_arm_flags, given_options
from pinarm.cli.progress import ProgressBar
from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    import pandas as pd

    from pinarm.cli._sweep_jobs import Job
    from pinarm.sweep.result import SweepResult
    from pinarm.viz.recording import Recording

OUTPUTS = ("results.parquet", "results.csv", "sweep.html", "config.toml")
"""The files every sweep writes, besides the PNGs."""


def add(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register the ``sweep`` subcommand."""
    p = sub.add_parser(
        "sweep",
        help="run many rollouts (Monte-Carlo, grids, gain search) from a TOML config",
        description="Run a sweep of closed-loop rollouts — grids and seeded random or "
        "Latin-hypercube draws over payload, mass scale, initial state and gains — or a CMA-ES "
        "gain search, from a TOML config (examples/sweeps/), and write results.parquet, "
        "results.csv, sweep.html, the PNGs and the config back.",
    )
    p.add_argument("--config", metavar="FILE", required=True, help="the sweep's TOML config")
    p.add_argument(
        "--out",
        metavar="DIR",
        type=out_path,
        default=Path("out/sweep"),
        help="output folder (default out/sweep)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        default=None,
        help="run the chunks on Dask: 'local' (a LocalCluster on 127.0.0.1) or a scheduler "
        "address such as tcp://host:8786; default in-process",
    )
    p.add_argument(
        "--workers",
        metavar="N",
        type=int,
        default=None,
        help="worker processes of --scheduler local (default 2; only with --scheduler local)",
    )
    p.add_argument(
        "--threads",
        metavar="N",
        type=int,
        default=None,
        help="OpenMP threads per batch (default Pinocchio's; 1 is steadier on a busy machine)",
    )
    p.add_argument("--no-animations", action="store_true", help="no animations in sweep.html")
    p.add_argument(
        "--record",
        metavar="N",
        type=_count,
        default=3,
        help="rollouts of each controller embedded in sweep.html as one playable view, picked "
        "by rank of the headline metric: the best, the median and the worst first (default 3; "
        "0 embeds none); a gain search adds its Pareto front",
    )
    add_arm_flags(p, over_config=True)
    p.set_defaults(run=run)


def _count(text: str) -> int:
    """``--record``'s N: a whole number ≥ 0."""
    try:
        n = int(text)
    except ValueError:
        n = -1
    if n < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number of rollouts >= 0, got {text!r}")
    return n


def run(args: argparse.Namespace) -> int:
    """Run the sweep of ``--config``; returns the exit status."""
    from pinarm.cli._sweep_jobs import build_jobs
    from pinarm.study.config.toml import read_toml
    from pinarm.sweep.config import check_config
    from pinarm.sweep.run import Terminated, terminate_as_interrupt

    if args.workers is not None and args.scheduler != "local":
        raise ConfigurationError(
            "--workers: sets the worker processes of --scheduler local; add --scheduler local, "
            "or drop --workers (a remote scheduler has its own workers)"
        )
    path = Path(args.config)
    config = check_config(read_toml(path), source=str(path))
    output = _output_options(config["output"])
    out = Path(args.out)
    output_folder(out)
    jobs = build_jobs(config, path.parent, given_options(args))
    bar = Ticking(ProgressBar(sum(job.size for job in jobs)))
    options = {"scheduler": args.scheduler, "workers": args.workers, "num_threads": args.threads}
    results: list[tuple[Job, SweepResult]] = []
    stopped = ""  # the signal that stopped the sweep
    with terminate_as_interrupt():
        try:
            for job in jobs:
                results.append((job, job.run(progress=bar, **options)))
                bar.next_job(job.size)
        except KeyboardInterrupt as err:
            from pinarm.sweep import SweepInterrupted

            stopped = "SIGTERM" if isinstance(err, Terminated) else "SIGINT"
            if isinstance(err, SweepInterrupted):
                stopped = err.signal
                if len(err.partial):
                    results.append((jobs[len(results)], err.partial))
        finally:
            bar.close()
    status = 143 if stopped == "SIGTERM" else 130
    total = sum(job.size for job in jobs)
    if not results:
        print(f"pinarm sweep: stopped by {stopped} before any chunk finished; nothing written",
              file=sys.stderr)  # fmt: skip
        return status
    interrupted = bool(stopped)
    table = write_results(
        results,
        out,
        path,
        record=0 if args.no_animations or not output["animations"] or interrupted else args.record,
        fps=output["fps"],
        config=config,
    )
    from pinarm.sweep.summary import format_text

    print(f"wrote {out}/: {', '.join(OUTPUTS)}, figures ({len(table)} rollouts)")
    print(format_text([result.summary(job.label) for job, result in results]))
    for job, _ in results:
        if job.found is not None:
            gains = ", ".join(f"{k} = {np.round(v, 4).tolist()}" for k, v in job.best_gains.items())
            print(f"{job.label}: best gains {gains}")
    if interrupted:
        (out / INCOMPLETE).write_text(
            f"pinarm sweep was stopped by {stopped}: {len(table)} of {total} rollouts finished "
            "and are in results.parquet / results.csv; the others did not run.\n",
            encoding="utf-8",
        )
        print(
            f"pinarm sweep: stopped by {stopped}; wrote the {len(table)} of {total} rollouts "
            f"that finished (marked incomplete: {out / INCOMPLETE})",
            file=sys.stderr,
        )
        return status
    (out / INCOMPLETE).unlink(missing_ok=True)
    return 0


class Ticking:
    """A progress bar redrawn at least once a second (its rate and ETA move while a chunk runs),
    from a helper thread, and at every chunk from the sweep."""

    def __init__(self, bar: ProgressBar, period: float = 1.0) -> None:
        import threading

        self.bar, self.period = bar, period
        self.last: tuple[int, int] = (0, 0)
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._tick, daemon=True, name="pinarm-progress")
        self.thread.start()

    def _tick(self) -> None:
        while not self.stop.wait(self.period):
            with self.lock:
                self.bar(*self.last)

    def __call__(self, done: int, total: int) -> None:
        with self.lock:
            self.last = (done, total)
            self.bar(done, total)

    def next_job(self, size: int) -> None:
        with self.lock:
            self.last = (0, self.last[1])
            self.bar.next_job(size)

    def close(self) -> None:
        self.stop.set()
        self.thread.join(2 * self.period)
        with self.lock:
            self.bar.close()


INCOMPLETE = "INCOMPLETE.txt"
"""Written into the output folder when a sweep was stopped (Ctrl-C or SIGTERM): what it holds."""


def _output_options(section: dict[str, Any]) -> dict[str, Any]:
    """``[output]``'s ``animations`` (true or false) and ``fps`` (a number in (0, 240])."""
    animations = section.get("animations", True)
    if not isinstance(animations, bool):
        raise ConfigurationError(f"[output] animations: true or false, got {animations!r}")
    fps = section.get("fps", 30.0)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not 0 < fps <= 240:
        raise ConfigurationError(f"[output] fps: a number in (0, 240] [frames/s], got {fps!r}")
    return {"animations": animations, "fps": float(fps)}


def write_results(
    results: list[tuple[Job, SweepResult]],
    out: Path,
    config_path: Path,
    *,
    record: int,
    fps: float,
    config: dict[str, Any],
) -> pd.DataFrame:
    """Write every file of the sweep into ``out``; returns the combined table.

    Args:
        results: (job, :class:`~pinarm.sweep.SweepResult`) per controller.
        out: the output folder.
        config_path: the config file (copied as ``config.toml``).
        record: rollouts of each controller embedded in ``sweep.html`` (0: none).
        fps: the embedded view's display rate [frames/s].
        config: the checked config.
    """
    import pandas as pd

    from pinarm.sweep import page
    from pinarm.sweep.record import primary_metric
    from pinarm.sweep.result import require

    require("pyarrow")
    frames = []
    for job, result in results:
        frame = result.table
        frame.insert(0, "controller", job.kind)
        frames.append(frame)
    table = pd.concat(frames)
    table.to_parquet(out / "results.parquet")
    table.to_csv(out / "results.csv")
    if config_path.resolve() != (out / "config.toml").resolve():
        shutil.copyfile(config_path, out / "config.toml")
    params = list(dict.fromkeys(p for _, r in results for p in r.params))
    summaries = [result.summary(job.label) for job, result in results]
    page.write_figures(table.reset_index(), params, out, summaries)
    primary = primary_metric(list(table.columns))
    parts = [(job.label, job.kind, result) for job, result in results]
    searched = [job.found is not None for job, _ in results]
    fronts = [
        *page.pareto_fronts(parts, primary, "peak_torque", searched),
        *page.pareto_fronts(parts, primary, "chattering", searched),
    ]
    view, embedded = _view(results, primary, record, fps, fronts) if record else (None, [])
    lines = [
        f"Written by pinarm sweep from {config_path.name}: {len(table)} rollouts of "
        f"{', '.join(job.label for job, _ in results)}; {sum(r.elapsed for _, r in results):.1f} s.",
        "results.parquet and results.csv hold one row per rollout (controller, parameters, metrics); "
        f"the headline metric is {primary}.",
        *[f"{job.label}: {job.describe(result)}" for job, result in results],
    ]
    data = page.explorer_data(parts, embedded, fronts)
    text = page.page("pinarm sweep", lines, summaries, data, view, config_path.read_text("utf-8"))
    (out / "sweep.html").write_text(text, encoding="utf-8")
    return table


MAX_FRONT = 8
"""The most Pareto-front rollouts of a gain search embedded in sweep.html."""


def _view(
    results: list[tuple[Job, SweepResult]],
    metric: str,
    n: int,
    fps: float,
    fronts: list[dict[str, Any]],
) -> tuple[Recording | None, list[tuple[int, int]]]:
    """The embedded view: ``n`` rollouts of each controller by rank of ``metric`` (best, median,
    worst first) and up to :data:`MAX_FRONT` of a search's Pareto front, rerun as one batch
    each and drawn as one :func:`pinarm.viz.batch.record_groups` page."""
    from pinarm.sweep import page
    from pinarm.sweep.record import group_of, notable
    from pinarm.viz.batch import record_groups

    groups, embedded = [], []
    for gi, (job, result) in enumerate(results):
        if result.case is None or len(result) == 0:
            continue
        chosen = notable(result, metric if metric in result.columns else None, n)
        for f in fronts:
            if f["group"] == gi:
                chosen += f["rollouts"][:MAX_FRONT]
        chosen = list(dict.fromkeys(chosen))
        groups.append(group_of(result, chosen, job.label, page.rgb(job.kind)))
        embedded += [(gi, i) for i in chosen]
    if not groups:
        return None, []
    arm = results[0][0].arm  # the arm every job swept (its case.arm)
    title = f"pinarm sweep: {arm.name}, {len(embedded)} embedded rollouts"
    return record_groups(arm, groups, fps=fps, title=title), embedded
