"""The paper's study, rebuilt: PID vs sliding mode control on its two-link arm (``pinarm compare``).

>>> from pinarm import study
>>> config = study.default_config()            # every default; no gain set
>>> results = study.run_study(config)  # experiments A–E, ~15 s  # doctest: +SKIP
>>> paths = study.write_outputs(results, "out/compare")  # report, PNGs  # doctest: +SKIP
>>> # ... and the animation pages of study.ANIMATIONS, unless config.output.animations is False

:func:`compare` does the last two steps at once; :func:`load_config` and :func:`save_config` read
and write the TOML config that ``pinarm compare --config`` accepts. ``results.gains`` holds the
gains the run used (the config's where it sets one, the design rules' elsewhere); the experiments'
results are keyed by controller kind (``results.regulation.steps["smc"]``), and
``results.label(kind)`` is a kind's name in tables and legends.

The other public names are the pieces notebook 02 builds its walk through the study from: the
figures (:data:`FIGURES`), the report's blocks and Markdown (:class:`Bullets`, :class:`TableBlock`,
:func:`to_markdown`, :func:`format_value`), the claims (:func:`claim_bullets`), the paper's
Table 2 (:data:`PAPER_TABLE2`), the step figures and predictions (:func:`step_figures`,
:func:`pid_step`, :func:`smc_step`) and the controllers' keyword arguments
(:func:`controller_gains`, with :func:`pinarm.controllers.factory.make_controller`, and
:func:`sim_options`).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pinarm.study.analysis.measure import step_figures
    from pinarm.study.analysis.predictions import pid_step, smc_step
    from pinarm.study.config import StudyConfig
    from pinarm.study.config.toml import (
        config_from_dict,
        config_to_dict,
        default_config,
        load_config,
        save_config,
    )
    from pinarm.study.design import GainDesign, StudyGains, design_gains, gains_used
    from pinarm.study.experiments import Progress
    from pinarm.study.paper import TABLE2 as PAPER_TABLE2
    from pinarm.study.report.animations import ANIMATIONS, AnimationFile
    from pinarm.study.report.blocks import Bullets, TableBlock
    from pinarm.study.report.claims import claim_bullets
    from pinarm.study.report.figures import FIGURES
    from pinarm.study.report.render import to_markdown
    from pinarm.study.report.table import format_value
    from pinarm.study.report.tables import build_tables, metrics_document, table2
    from pinarm.study.report.write import OUTPUTS, write_outputs
    from pinarm.study.runner import RUNS, StudyResults, run_study
    from pinarm.study.scenarios import controller_gains, sim_options

_LAZY: dict[str, tuple[str, str]] = {
    "ANIMATIONS": ("pinarm.study.report.animations", "ANIMATIONS"),
    "AnimationFile": ("pinarm.study.report.animations", "AnimationFile"),
    "Bullets": ("pinarm.study.report.blocks", "Bullets"),
    "FIGURES": ("pinarm.study.report.figures", "FIGURES"),
    "GainDesign": ("pinarm.study.design", "GainDesign"),
    "OUTPUTS": ("pinarm.study.report.write", "OUTPUTS"),
    "PAPER_TABLE2": ("pinarm.study.paper", "TABLE2"),
    "Progress": ("pinarm.study.experiments", "Progress"),
    "RUNS": ("pinarm.study.runner", "RUNS"),
    "StudyConfig": ("pinarm.study.config", "StudyConfig"),
    "StudyGains": ("pinarm.study.design", "StudyGains"),
    "StudyResults": ("pinarm.study.runner", "StudyResults"),
    "TableBlock": ("pinarm.study.report.blocks", "TableBlock"),
    "build_tables": ("pinarm.study.report.tables", "build_tables"),
    "claim_bullets": ("pinarm.study.report.claims", "claim_bullets"),
    "config_from_dict": ("pinarm.study.config.toml", "config_from_dict"),
    "config_to_dict": ("pinarm.study.config.toml", "config_to_dict"),
    "controller_gains": ("pinarm.study.scenarios", "controller_gains"),
    "default_config": ("pinarm.study.config.toml", "default_config"),
    "design_gains": ("pinarm.study.design", "design_gains"),
    "format_value": ("pinarm.study.report.table", "format_value"),
    "gains_used": ("pinarm.study.design", "gains_used"),
    "load_config": ("pinarm.study.config.toml", "load_config"),
    "metrics_document": ("pinarm.study.report.tables", "metrics_document"),
    "pid_step": ("pinarm.study.analysis.predictions", "pid_step"),
    "run_study": ("pinarm.study.runner", "run_study"),
    "save_config": ("pinarm.study.config.toml", "save_config"),
    "sim_options": ("pinarm.study.scenarios", "sim_options"),
    "smc_step": ("pinarm.study.analysis.predictions", "smc_step"),
    "step_figures": ("pinarm.study.analysis.measure", "step_figures"),
    "table2": ("pinarm.study.report.tables", "table2"),
    "to_markdown": ("pinarm.study.report.render", "to_markdown"),
    "write_outputs": ("pinarm.study.report.write", "write_outputs"),
}
"""Public name → (module, name): imported on first use, so that reading a config
(``pinarm compare --config``) does not first load the runner, the report and matplotlib."""


def __getattr__(name: str) -> Any:
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'pinarm.study' has no attribute {name!r}") from None
    import importlib

    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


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
    from pinarm.study.report.write import write_outputs
    from pinarm.study.runner import run_study

    results = run_study(config, progress=progress)
    write_outputs(results, out)
    return results


__all__ = [
    "ANIMATIONS",
    "FIGURES",
    "OUTPUTS",
    "PAPER_TABLE2",
    "RUNS",
    "AnimationFile",
    "Bullets",
    "GainDesign",
    "StudyConfig",
    "StudyGains",
    "StudyResults",
    "TableBlock",
    "build_tables",
    "claim_bullets",
    "compare",
    "config_from_dict",
    "config_to_dict",
    "controller_gains",
    "default_config",
    "design_gains",
    "format_value",
    "gains_used",
    "load_config",
    "metrics_document",
    "pid_step",
    "run_study",
    "save_config",
    "sim_options",
    "smc_step",
    "step_figures",
    "table2",
    "to_markdown",
    "write_outputs",
]
