"""Write the study's outputs: report.md, a self-contained report.html, metrics.json, config.toml,
one PNG per figure and (with ``[output] animations``) the experiments' animation pages."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from pinarm.study.config.toml import save_config
from pinarm.study.report.animations import ANIMATIONS, write_animations
from pinarm.study.report.blocks import Block
from pinarm.study.report.figures import write_figures
from pinarm.study.report.render import to_html, to_markdown
from pinarm.study.report.tables import build_tables, metrics_document
from pinarm.study.report.text import report_blocks
from pinarm.study.runner import StudyResults

OUTPUTS = ("report.md", "report.html", "metrics.json", "config.toml")
"""The files every run writes, besides one PNG per figure and, with ``[output] animations``
(the default), the pages of :data:`~pinarm.study.report.animations.ANIMATIONS`."""


def write_outputs(
    results: StudyResults, out: str | Path, *, extra: Sequence[Block] = ()
) -> dict[str, Path]:
    """Write every output of a study into the folder ``out`` (created if needed); ``extra``
    report blocks go after the gains table (``pinarm compare --table2-inversion``).

    Returns:
        The path of each file written, by name (the names of :data:`OUTPUTS`, the PNGs and the
        animation pages).
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    figures = write_figures(results, folder)
    for stale in ANIMATIONS:  # an earlier run's pages must not outlive the links to them
        (folder / stale).unlink(missing_ok=True)
    animations = write_animations(results, folder) if results.config.output.animations else []
    tables = build_tables(results)
    blocks = report_blocks(
        results, tables, {f.name: f for f in figures}, {a.name: a for a in animations}, extra
    )
    paths = {f.name: f.path for f in figures} | {a.name: a.path for a in animations}
    paths["report.md"] = folder / "report.md"
    paths["report.md"].write_text(to_markdown(blocks), encoding="utf-8")
    paths["report.html"] = folder / "report.html"
    paths["report.html"].write_text(to_html(blocks), encoding="utf-8")
    paths["metrics.json"] = folder / "metrics.json"
    text = json.dumps(metrics_document(results), indent=2, allow_nan=False, ensure_ascii=False)
    paths["metrics.json"].write_text(text + "\n", encoding="utf-8")
    paths["config.toml"] = save_config(results.config, folder / "config.toml", gains=results.gains)
    return paths
