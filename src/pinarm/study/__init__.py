"""The paper's study, rebuilt: PID vs sliding mode control on its two-link arm (``pinarm compare``).

>>> from pinarm import study
>>> config = study.default_config()            # gains from the design rules
>>> results = study.run_study(config)  # experiments A–E, ~15 s  # doctest: +SKIP
>>> paths = study.write_outputs(results, "out/compare")  # report, PNGs  # doctest: +SKIP
>>> # ... and the animation pages of study.ANIMATIONS, unless config.output.animations is False

:func:`compare` does the last two steps at once; :func:`load_config` and :func:`save_config` read
and write the TOML config that ``pinarm compare --config`` accepts.
"""

from __future__ import annotations

from pathlib import Path

from pinarm.study.animations import ANIMATIONS, AnimationFile
from pinarm.study.config import StudyConfig
from pinarm.study.config_io import (
    config_from_dict,
    config_to_dict,
    default_config,
    load_config,
    save_config,
)
from pinarm.study.design import GainDesign, design_gains
from pinarm.study.experiments import Progress
from pinarm.study.report import OUTPUTS, write_outputs
from pinarm.study.runner import RUNS, StudyResults, run_study
from pinarm.study.summary import build_tables, metrics_document, table2


def compare(
    config: StudyConfig | None = None,
    out: str | Path = "out/compare",
    *,
    progress: Progress | None = None,
) -> StudyResults:
    """Run the whole study and write its report folder.

    Args:
        config: the settings; default :func:`default_config`.
        out: the folder to write ``report.md``, ``report.html``, ``metrics.json``,
            ``config.toml``, the PNGs and (with ``[output] animations``) the animation pages into.
        progress: called with a short text after every simulation.
    """
    results = run_study(config, progress=progress)
    write_outputs(results, out)
    return results


__all__ = [
    "ANIMATIONS",
    "OUTPUTS",
    "RUNS",
    "AnimationFile",
    "GainDesign",
    "StudyConfig",
    "StudyResults",
    "build_tables",
    "compare",
    "config_from_dict",
    "config_to_dict",
    "default_config",
    "design_gains",
    "load_config",
    "metrics_document",
    "run_study",
    "save_config",
    "table2",
    "write_outputs",
]
