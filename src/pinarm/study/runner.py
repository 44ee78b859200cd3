"""Run the whole study: every experiment on the paper's arm, in order, with optional progress."""

from __future__ import annotations

import time
from dataclasses import dataclass

from pinarm.arm.load import load_arm
from pinarm.study.config import StudyConfig
from pinarm.study.config_io import default_config
from pinarm.study.design import GainDesign, design_gains
from pinarm.study.experiments import (
    Chattering,
    Fairness,
    Progress,
    Regulation,
    Robustness,
    Tracking,
    Uncompensated,
    run_chattering,
    run_fairness,
    run_regulation,
    run_robustness,
    run_tracking,
    run_uncompensated,
)

RUNS = 1 + 3 + 3 + 3 + 3 + 3
"""The number of simulations of a study (for progress counters)."""


@dataclass(frozen=True)
class StudyResults:
    """Everything ``pinarm compare`` measured.

    Attributes:
        config: the settings of the run.
        design: what the gain-design rules give for this config (to show whether the gains are
            the rules' or were set by hand).
        uncompensated, regulation, tracking, chattering, robustness, fairness: experiments A–E.
        elapsed: wall-clock time of the simulations [s].
    """

    config: StudyConfig
    design: GainDesign
    uncompensated: Uncompensated
    regulation: Regulation
    tracking: Tracking
    chattering: Chattering
    robustness: Robustness
    fairness: Fairness
    elapsed: float


def run_study(
    config: StudyConfig | None = None, *, progress: Progress | None = None
) -> StudyResults:
    """Run experiments A–E.

    Args:
        config: the settings; default :func:`~pinarm.study.default_config`.
        progress: called with a short text after every simulation (e.g. to print progress).
    """
    start = time.perf_counter()
    arm = load_arm(gravity=config.arm.gravity if config is not None else 9.8)
    if config is None:
        config = default_config(arm)
    design = design_gains(arm, config.design, config.poses, config.simulation.control_period)
    return StudyResults(
        config=config,
        design=design,
        uncompensated=run_uncompensated(config, arm, progress),
        regulation=run_regulation(config, arm, progress),
        tracking=run_tracking(config, arm, progress),
        chattering=run_chattering(config, arm, progress),
        robustness=run_robustness(config, arm, progress),
        fairness=run_fairness(config, arm, progress),
        elapsed=time.perf_counter() - start,
    )
