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
import time
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from pinarm.cli._shared import out_path, output_folder
from pinarm.cli.arm_options import add_arm_flags, given_options
from pinarm.errors import ConfigurationError

OUTPUTS = ("results.parquet", "results.csv", "sweep.html", "config.toml")
"""The files every sweep writes, besides the PNGs."""


def add(sub: Any) -> None:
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
    add_arm_flags(p, over_config=True)
    p.set_defaults(run=run)


class ProgressBar:
    """``[#####-----] 1200/5000 rollouts, 850/s, ETA 4 s`` on a terminal, redrawn in place."""

    def __init__(self, total: int, stream: TextIO | None = None) -> None:
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty()
        self.base = 0
        self.start = time.perf_counter()

    def __call__(self, done: int, _total: int) -> None:
        if not self.enabled:
            return
        n = self.base + done
        rate = n / max(time.perf_counter() - self.start, 1e-9)
        eta = (self.total - n) / rate if rate > 0 else float("inf")
        filled = int(30 * n / max(self.total, 1))
        bar = "#" * filled + "-" * (30 - filled)
        print(
            f"\rpinarm sweep: [{bar}] {n}/{self.total} rollouts, {rate:.0f}/s, ETA {eta:.0f} s ",
            end="",
            file=self.stream,
            flush=True,
        )

    def next_job(self, size: int) -> None:
        """A job of ``size`` rollouts finished: later counts start after it."""
        self.base += size

    def close(self) -> None:
        if self.enabled:
            print(file=self.stream, flush=True)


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
    results: list[tuple[Any, Any]] = []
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
        animations=output["animations"] and not args.no_animations and not interrupted,
        fps=output["fps"],
        config=config,
    )
    ok = 100 * float(np.mean(table["success"])) if len(table) else float("nan")
    print(
        f"wrote {out}/: {', '.join(OUTPUTS)}, figures ({len(table)} rollouts, {ok:.1f} % success)"
    )
    for job, result in results:
        if job.found is not None:
            gains = ", ".join(
                f"{k} = {np.round(v, 4).tolist()}" for k, v in result.best_gains.items()
            )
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

    def __init__(self, bar: Any, period: float = 1.0) -> None:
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
    results: list[tuple[Any, Any]],
    out: Path,
    config_path: Path,
    *,
    animations: bool,
    fps: float,
    config: dict[str, Any],
) -> Any:
    """Write every file of the sweep into ``out``; returns the combined table."""
    import pandas as pd

    from pinarm.sweep import page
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
    figures = page.write_figures(table.reset_index(), params, out)
    primary = page.primary_metric(list(table.columns))
    movies = _animations(results, primary, fps) if animations else []
    lines = [
        f"Written by pinarm sweep from {config_path.name}: {len(table)} rollouts of "
        f"{', '.join(job.label for job, _ in results)}; {sum(r.elapsed for _, r in results):.1f} s.",
        "results.parquet and results.csv hold one row per rollout (controller, parameters, metrics); "
        f"the headline metric is {primary}.",
        *[f"{job.label}: {job.describe(result)}" for job, result in results],
    ]
    text = page.page("pinarm sweep", lines, table, figures, movies, config_path.read_text("utf-8"))
    (out / "sweep.html").write_text(text, encoding="utf-8")
    return table


def _animations(results: list[tuple[Any, Any]], metric: str, fps: float) -> list[tuple[str, str]]:
    """The best and worst rollout of each job by ``metric`` (or the first headline metric with a
    finite value), side by side, as viz pages."""
    import pinarm.viz
    from pinarm.sweep import page

    movies = []
    for job, result in results:
        finite = [
            m for m in (metric, *page.PRIMARY)
            if np.isfinite(np.asarray(result.columns.get(m, []), dtype=float)).any()
        ]  # fmt: skip
        if not finite or result.case is None:
            continue
        chosen = finite[0]
        values = np.asarray(result.columns[chosen], dtype=float)
        best = result.best(chosen)
        index = np.asarray(result.columns["index"])
        failed = ~np.asarray(result.columns["success"], dtype=bool)
        # the worst: a rollout that blew up, else one that never met the metric, else the largest
        bad = failed if failed.any() else ~np.isfinite(values)
        worst = int(index[np.flatnonzero(bad)[0]] if bad.any() else index[np.nanargmax(values)])
        runs = []
        for name, i in (("best", best), ("worst", worst)):
            run = result.rerun(i)
            row = result.row(i)
            plant = result.case.plants_of({k: np.array([row[k]]) for k in result.params})
            arm = result.case.arm if plant is None else plant[0]
            runs.append((arm, run, f"{job.label} {name}: rollout {i}, {chosen} {row[chosen]:.3g}"))
        rec = pinarm.viz.record_comparison(runs, fps=fps)
        movies.append((f"{job.label}: best and worst rollout by {chosen}", rec.html()))
    return movies
