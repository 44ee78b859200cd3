"""The study's settings: a frozen dataclass tree of every gain, pose, target, time step and duration.

One :class:`StudyConfig` fixes a run of ``pinarm compare`` completely: the same config gives the same
numbers. Every section validates its values when it is built and raises a
:class:`~pinarm.errors.ConfigurationError` naming the key. Per-joint values are tuples of two floats
(joint 1, joint 2); a gain (``pid``, ``smc``, ``ctc``) or the torque limit may also be one number,
used for both joints. Angles are in [rad], times in [s], torques in [N·m].

The gains (``kp``, ``ki``, ``kd`` of ``pid``; ``lam``, ``k``, ``phi`` of ``smc``; ``kp``, ``kd`` of
``ctc``) and the fairness ``torque_limit`` are ``None`` unless set: :func:`pinarm.study.run_study`
then derives them from :class:`DesignSettings` (and the poses, the arm and the control period) by
the rules of :mod:`pinarm.study.design`, so that editing ``[design]`` changes them. A gain that is
set is used as given. :class:`pinarm.study.StudyResults` holds the gains a run used.

Gravity: the study runs the paper's arm at the paper's g = 9.8 m/s² (``[arm] gravity``, the one
place the study's value is written; every command that reproduces the study takes it from here).
Every other arm gets :func:`pinarm.load_arm`'s default, the standard 9.81 m/s².
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pinarm.controllers.factory import gain_specs
from pinarm.study.config.experiments import (
    ChatteringSettings,
    FairnessSettings,
    MetricsSettings,
    RealPlantSettings,
    RegulationSettings,
    RobustnessSettings,
    TrackingSettings,
    UncompensatedSettings,
)
from pinarm.study.config.sections import (
    MIN_STEP,
    ArmSettings,
    CTCSettings,
    DesignSettings,
    OutputSettings,
    PIDSettings,
    PoseSettings,
    SimulationSettings,
    SMCSettings,
)


@dataclass(frozen=True)
class StudyConfig:
    """Every setting of ``pinarm compare``: ``StudyConfig()`` (or
    :func:`pinarm.study.default_config`) is the default, :func:`pinarm.study.load_config` reads one."""

    pid: PIDSettings = field(default_factory=PIDSettings)
    smc: SMCSettings = field(default_factory=SMCSettings)
    ctc: CTCSettings = field(default_factory=CTCSettings)
    fairness: FairnessSettings = field(default_factory=FairnessSettings)
    arm: ArmSettings = field(default_factory=ArmSettings)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    design: DesignSettings = field(default_factory=DesignSettings)
    poses: PoseSettings = field(default_factory=PoseSettings)
    uncompensated: UncompensatedSettings = field(default_factory=UncompensatedSettings)
    regulation: RegulationSettings = field(default_factory=RegulationSettings)
    tracking: TrackingSettings = field(default_factory=TrackingSettings)
    chattering: ChatteringSettings = field(default_factory=ChatteringSettings)
    robustness: RobustnessSettings = field(default_factory=RobustnessSettings)
    real_plant: RealPlantSettings = field(default_factory=RealPlantSettings)
    metrics: MetricsSettings = field(default_factory=MetricsSettings)
    output: OutputSettings = field(default_factory=OutputSettings)


DERIVED = {
    **{kind: tuple(spec.name for spec in gain_specs(kind)) for kind in ("pid", "smc", "ctc")},
    "fairness": ("torque_limit",),
}
"""The keys that are ``None`` unless set: the runner derives them by the design rules."""


SECTIONS: dict[str, type] = {
    "arm": ArmSettings,
    "simulation": SimulationSettings,
    "design": DesignSettings,
    "poses": PoseSettings,
    "pid": PIDSettings,
    "smc": SMCSettings,
    "ctc": CTCSettings,
    "uncompensated": UncompensatedSettings,
    "regulation": RegulationSettings,
    "tracking": TrackingSettings,
    "chattering": ChatteringSettings,
    "robustness": RobustnessSettings,
    "fairness": FairnessSettings,
    "real_plant": RealPlantSettings,
    "metrics": MetricsSettings,
    "output": OutputSettings,
}
"""Each section's settings class, in the order of a written ``config.toml``."""

SECTION_ORDER = tuple(SECTIONS)
"""The order of the sections in a written ``config.toml``."""

__all__ = [
    "DERIVED",
    "MIN_STEP",
    "SECTIONS",
    "SECTION_ORDER",
    "ArmSettings",
    "CTCSettings",
    "ChatteringSettings",
    "DesignSettings",
    "FairnessSettings",
    "MetricsSettings",
    "OutputSettings",
    "PIDSettings",
    "PoseSettings",
    "RealPlantSettings",
    "RegulationSettings",
    "RobustnessSettings",
    "SMCSettings",
    "SimulationSettings",
    "StudyConfig",
    "TrackingSettings",
    "UncompensatedSettings",
]
