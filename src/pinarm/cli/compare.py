"""``pinarm compare``: the paper's study (experiments A–E) and its report folder."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from pinarm.cli._shared import out_path, output_folder
from pinarm.cli.progress import ProgressBar


def add_compare(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register the ``compare`` subcommand."""
    p = sub.add_parser(
        "compare",
        help="run the paper's PID vs SMC study and write its report (the main job)",
        description="Run the paper's experiments on its two-link arm — uncompensated arm, "
        "pick-and-place steps (Table 2), sinusoidal tracking, chattering, robustness and "
        "fairness — and write report.md, report.html, metrics.json, config.toml, one PNG "
        "per figure and an animation page (HTML) per experiment A, B, C and E1, linked from "
        "the report.",
    )
    p.add_argument(
        "--config",
        metavar="FILE",
        default=None,
        help="a TOML config (e.g. a config.toml written by an earlier run); keys left out keep "
        "their defaults",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        type=out_path,
        default="out/compare",
        help="output folder (default out/compare)",
    )
    p.add_argument(
        "--no-animations",
        action="store_true",
        help="write no animation pages (overrides [output] animations of the config)",
    )
    p.add_argument(
        "--table2-inversion",
        action="store_true",
        help="add a report section: the PID and SMC gains that come closest to the paper's "
        "Table 2, found by a CMA-ES gain search (adds about a minute)",
    )
    p.set_defaults(run=run_compare)


def run_compare(args: argparse.Namespace) -> int:
    """Run the study with the parsed arguments; returns the exit status."""
    from pinarm import study
    from pinarm.study.paper import table2_text
    from pinarm.study.real_plant import runs_of

    config = study.load_config(args.config) if args.config else study.default_config()
    if args.no_animations:
        config = replace(config, output=replace(config.output, animations=False))
    output_folder(Path(args.out))
    progress = ProgressBar(study.RUNS + runs_of(config), "pinarm compare", "runs")
    results = study.run_study(config, progress=progress.step)
    extra = []
    if args.table2_inversion:
        from pinarm.study.inversion import inversion_blocks, invert_table2

        extra = inversion_blocks(invert_table2(results), results)
    paths = study.write_outputs(results, args.out, extra=extra)
    t2 = study.table2(results)
    pages = [name for name in study.ANIMATIONS if name in paths]
    animations = f", animations: {', '.join(pages)}" if pages else ""
    print(
        f"wrote {args.out}/: report.html, report.md, metrics.json, config.toml, figures{animations}"
    )
    for key in ("pid", "smc"):
        row = t2[key]
        print(
            f"Table 2, {key.upper()}: settling {_fmt(row['settling_time'])} s, "
            f"overshoot {_fmt(row['overshoot'])} %"
        )
    print(f"(paper: {table2_text()})")
    sys.stdout.flush()
    return 0


def _fmt(values: list[float | None]) -> str:
    return " / ".join("never" if v is None else f"{v:.3g}" for v in values)
