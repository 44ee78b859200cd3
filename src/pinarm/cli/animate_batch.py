"""``pinarm animate --batch RESULT_DIR``: a saved sweep's rollouts, watched in one page.

Reads the folder ``pinarm sweep`` wrote (``config.toml`` and ``results.parquet``), picks rollouts
of each controller (``--rollouts I,J,…``, or by default the best, the median and the worst by the
headline metric), reruns them from the config as one batch per controller and writes one
:func:`pinarm.viz.batch.record_groups` page: ghosts, envelopes and the list of their parameters
and metrics as the table holds them.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from pinarm.errors import ConfigurationError

FILES = ("config.toml", "results.parquet")
"""What ``--batch`` reads from the folder."""


def parse_rollouts(text: str) -> list[int]:
    """``--rollouts``: rollout indices separated by commas, e.g. ``3,17,42``."""
    try:
        out = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        out = []
    if not out or min(out) < 0:
        raise argparse.ArgumentTypeError(
            f"expected rollout indices >= 0 separated by commas (e.g. 3,17,42), got {text!r}"
        )
    return out


def saved_results(folder: Path) -> tuple[list[Any], list[Any]]:
    """The jobs of the folder's config and each one's rows of ``results.parquet`` as a
    :class:`~pinarm.sweep.SweepResult` whose case reruns them."""
    from pinarm.cli._sweep_jobs import build_jobs
    from pinarm.study.config.toml import read_toml
    from pinarm.sweep.config import check_config
    from pinarm.sweep.metrics import METRICS
    from pinarm.sweep.result import SweepResult, require
    from pinarm.sweep.run import prepare
    from pinarm.sweep.space import split_name

    if not folder.is_dir():
        raise ConfigurationError(f"--batch: {folder} is not a folder (give a pinarm sweep --out)")
    for name in FILES:
        if not (folder / name).is_file():
            raise ConfigurationError(
                f"--batch: {folder} has no {name}; give the folder pinarm sweep --out wrote"
            )
    pandas = require("pandas")
    require("pyarrow")
    config = check_config(read_toml(folder / "config.toml"), source=str(folder / "config.toml"))
    try:
        table = pandas.read_parquet(folder / "results.parquet")
    except Exception as err:  # pyarrow's errors have no common base; say which file
        raise ConfigurationError(
            f"--batch: cannot read {folder / 'results.parquet'}: {err}"
        ) from err
    if "controller" not in table.columns:
        raise ConfigurationError(f"--batch: {folder / 'results.parquet'} has no controller column")
    jobs, results = [], []
    for job in build_jobs(config, folder):
        part = table[table["controller"] == job.kind]
        if part.empty:
            continue
        options = {k: v for k, v in job.options.items()
                   if k in ("dt", "integrator", "control_dt", "torque_limit", "metrics")}  # fmt: skip
        case = prepare(job.arm, job.controller, job.task.reference, job.task.duration,
                       q0=job.task.start, **options)  # fmt: skip
        columns = {"index": part.index.to_numpy()}
        names = [c for c in part.columns if c not in ("controller", "message")]
        columns |= {c: part[c].to_numpy() for c in names if not part[c].isna().all()}
        metrics = tuple(c for c in columns if split_name(c)[0] in METRICS)
        params = tuple(c for c in columns if c != "index" and c not in metrics)
        jobs.append(job)
        results.append(SweepResult(columns=columns, params=params, metric_names=metrics, case=case))
    if not jobs:
        raise ConfigurationError(
            f"--batch: {folder / 'results.parquet'} has no rollout of the config's controllers"
        )
    return jobs, results


def run(args: argparse.Namespace) -> int:
    """Write the page of ``--batch``'s rollouts to ``--out``."""
    from pinarm.sweep import page
    from pinarm.sweep.record import group_of, notable
    from pinarm.viz.batch import record_groups

    folder = Path(args.batch)
    jobs, results = saved_results(folder)
    groups = []
    for job, result in zip(jobs, results, strict=True):
        known = set(np.asarray(result.columns["index"]).tolist())
        if args.rollouts is not None:
            chosen = [i for i in args.rollouts if i in known]
            if not chosen:
                continue
        else:
            chosen = notable(result)
        groups.append(group_of(result, chosen, job.label, page.rgb(job.kind)))
    if not groups:
        raise ConfigurationError(
            f"--rollouts: none of {args.rollouts} is in {folder / 'results.parquet'}"
        )
    arm = results[0].case.arm
    count = sum(len(g.shown) for g in groups)
    title = f"pinarm sweep {folder.name}: {arm.name}, {count} rollouts (rerun from config.toml)"
    rec = record_groups(arm, groups, fps=args.fps, speed=args.speed, title=title)
    try:
        path = rec.save(args.out)
    except OSError as err:
        raise ConfigurationError(f"--out: cannot write {args.out}: {err.strerror or err}") from err
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB, {count} rollouts of "
          f"{', '.join(g.label for g in groups)}, {rec.duration:.1f} s at {rec.fps:g} fps)")  # fmt: skip
    return 0
