"""Run the whole study: every experiment on the paper's arm, in order, with optional progress."""

from __future__ import annotations

import time
from dataclasses import dataclass

from pinarm.arm import Arm
from pinarm.arm.load import load_arm
from pinarm.controllers.factory import label
from pinarm.study.analysis.predictions import StepPrediction, predicted_steps
from pinarm.study.config import StudyConfig
from pinarm.study.design import GainDesign, StudyGains, design_gains, gains_used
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
from pinarm.study.identification import ClosedLoop, run_closed_loop
from pinarm.study.real_plant import RealPlant, run_real_plant

RUNS = 1 + 3 + 3 + 3 + 3 + 3
"""The number of simulations of experiments A–E (for progress counters; F adds
:func:`~pinarm.study.real_plant.runs_of`)."""


@dataclass(frozen=True)
class StudyResults:
    """Everything ``pinarm compare`` measured.

    The experiments' results are keyed by controller kind (``"pid"``, ``"smc"``, ``"ctc"``;
    experiment D by switching function); :meth:`label` gives a kind's name in tables and legends.

    Attributes:
        config: the settings of the run, as given (gains it leaves unset stay ``None``).
        arm: the simulated arm, loaded once (the paper's arm at ``config.arm.gravity``); the
            controllers' model in every experiment.
        design: what the gain-design rules give for this config.
        gains: the gains the run used: the config's where it sets them, else the rules'.
        predicted: what the simple models predict for the first move of B, by kind (``"pid"``,
            ``"smc"``), with the gains used.
        uncompensated, regulation, tracking, chattering, robustness, fairness: experiments A–E.
        real_plant: experiment F (friction and measurement delay).
        identification: experiment G (identification and the loop closed), or ``None`` when
            ``[identification] enabled = false``.
        elapsed: wall-clock time of the simulations [s].
    """

    config: StudyConfig
    arm: Arm
    design: GainDesign
    gains: StudyGains
    predicted: dict[str, StepPrediction]
    uncompensated: Uncompensated
    regulation: Regulation
    tracking: Tracking
    chattering: Chattering
    robustness: Robustness
    fairness: Fairness
    real_plant: RealPlant
    elapsed: float
    identification: ClosedLoop | None = None

    def label(self, kind: str) -> str:
        """A controller kind's display name, e.g. ``"PID"`` or ``"SMC (sat)"``."""
        return label(kind, self.config.smc.switching if kind == "smc" else None)


def run_study(
    config: StudyConfig | None = None, *, progress: Progress | None = None
) -> StudyResults:
    """Run experiments A–G, with the gains the config sets and the design rules' for the others.

    Args:
        config: the settings; default :func:`~pinarm.study.default_config`.
        progress: called with a short text after every simulation (e.g. to print progress).
    """
    start = time.perf_counter()
    config = StudyConfig() if config is None else config
    arm = load_arm(gravity=config.arm.gravity)
    design = design_gains(arm, config.design, config.poses, config.simulation.control_period)
    gains = gains_used(config, design)
    uncompensated = run_uncompensated(config, arm, progress)
    regulation = run_regulation(config, gains, arm, progress)
    tracking = run_tracking(config, gains, arm, progress)
    chattering = run_chattering(config, gains, arm, progress)
    robustness = run_robustness(config, gains, arm, progress)
    fairness = run_fairness(config, gains, arm, progress)
    real_plant = run_real_plant(config, gains, arm, progress)
    ident = config.identification
    closed = run_closed_loop(arm, ident, progress) if ident.enabled else None
    elapsed = time.perf_counter() - start
    move = regulation.moves[0]
    predicted = predicted_steps(
        gains,
        design,
        config.pid.derivative,
        move.start,
        move.target,
        move.t1,
        config.metrics.settling_band,
    )
    return StudyResults(
        config=config,
        arm=arm,
        design=design,
        gains=gains,
        predicted=predicted,
        uncompensated=uncompensated,
        regulation=regulation,
        tracking=tracking,
        chattering=chattering,
        robustness=robustness,
        fairness=fairness,
        real_plant=real_plant,
        elapsed=elapsed,
        identification=closed,
    )
