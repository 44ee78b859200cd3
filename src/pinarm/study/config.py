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

import math
from dataclasses import dataclass, field

from pinarm.errors import ConfigurationError
from pinarm.study._checked import Checked, Vec
from pinarm.study.experiment_settings import (
    ChatteringSettings,
    FairnessSettings,
    MetricsSettings,
    RegulationSettings,
    RobustnessSettings,
    TrackingSettings,
    UncompensatedSettings,
)


@dataclass(frozen=True)
class ArmSettings(Checked):
    """The simulated arm: the paper's two-link arm (Table 1).

    Attributes:
        gravity: gravity [m/s²], the paper's (see the module docstring).
    """

    gravity: float = 9.8

    def __post_init__(self) -> None:
        self._number("gravity", minimum=0.0)


@dataclass(frozen=True)
class SimulationSettings(Checked):
    """The integrator shared by experiments A, B, C and E.

    Attributes:
        dt: integration step [s].
        integrator: ``"rk4"``, ``"euler"`` (semi-implicit) or ``"adaptive"`` (scipy's RK45).
        control_dt: control period [s] (torque held in between), a whole multiple of ``dt``;
            ``None`` means ``dt``.
    """

    dt: float = 1e-3
    integrator: str = "rk4"
    control_dt: float | None = None

    def __post_init__(self) -> None:
        self._number("dt", positive=True)
        self._choice("integrator", ("rk4", "euler", "adaptive"))
        self._optional("control_dt")
        if self.control_dt is not None:
            self._multiple("control_dt", "dt")

    @property
    def control_period(self) -> float:
        """The controller's period [s]: ``control_dt`` or, when unset, ``dt``."""
        return self.control_dt if self.control_dt is not None else self.dt


@dataclass(frozen=True)
class DesignSettings(Checked):
    """The inputs of the gain-design rules (see :mod:`pinarm.study.design`).

    Attributes:
        bandwidth: the error bandwidth ω shared by all controllers [rad/s]: the PID's triple pole,
            the SMC's Λ and the computed-torque PD's double pole sit at −ω.
        reaching_time: the SMC reaches its boundary layer within this time from the largest step
            of experiment B, even at the uncertainty bound [s].
        payload_bound: the largest unknown payload the SMC's gain K must cover [kg].
        disturbance_bound: the largest unknown joint torque the SMC's gain K must cover [N·m].
        layer_rate: the boundary layer's bandwidth K/Φ times the control period (≪ 1 keeps the
            sampled loop smooth) [-].
        torque_factor: the fairness torque limit as a multiple of the largest gravity torque [-].
    """

    bandwidth: float = 5.0
    reaching_time: float = 0.5
    payload_bound: float = 0.25
    disturbance_bound: Vec = (1.0, 0.5)
    layer_rate: float = 0.1
    torque_factor: float = 2.0

    def __post_init__(self) -> None:
        self._number("bandwidth", positive=True)
        self._number("reaching_time", positive=True)
        self._number("payload_bound", minimum=0.0)
        self._vector("disturbance_bound", minimum=0.0)
        self._number("layer_rate", positive=True)
        self._number("torque_factor", positive=True)


MIN_STEP = 1e-3
"""The smallest step [rad] each joint must make in rest → pick and pick → place."""


@dataclass(frozen=True)
class PoseSettings(Checked):
    """The joint configurations of the pick-and-place task [rad].

    Attributes:
        rest: the start, hanging straight down (the uncontrolled arm's stable equilibrium).
        pick: the pick pose, the target of the first step.
        place: the place pose, the target of the second step.
    """

    rest: Vec = (-math.pi / 2, 0.0)
    pick: Vec = (-0.6, 1.2)
    place: Vec = (0.5, 0.3)

    def __post_init__(self) -> None:
        for name in ("rest", "pick", "place"):
            self._vector(name)
        for start, target in (("rest", "pick"), ("pick", "place")):
            pairs = zip(getattr(self, start), getattr(self, target), strict=True)
            for j, (a, b) in enumerate(pairs):
                if not abs(b - a) > MIN_STEP:
                    raise ConfigurationError(
                        f"{target}: joint {j + 1} moves by {abs(b - a):g} rad in the step "
                        f"{start} → {target}; every joint of each step must move by more than "
                        f"{MIN_STEP:g} rad (settling time and overshoot are fractions of the step)"
                    )


@dataclass(frozen=True)
class PIDSettings(Checked):
    """Independent-joint PID gains (the paper's eqs. 15–16).

    Attributes:
        kp: proportional gains [N·m/rad]; ``None``: the design rule's.
        ki: integral gains [N·m/(rad·s)]; ``None``: the design rule's.
        kd: derivative gains [N·m·s/rad]; ``None``: the design rule's.
        derivative: ``"measurement"`` (−Kd q̇, the paper's form) or ``"error"`` (Kd ė).
    """

    kp: Vec | None = None
    ki: Vec | None = None
    kd: Vec | None = None
    derivative: str = "measurement"

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            self._vector(name, minimum=0.0, broadcast=True, optional=True)
        self._choice("derivative", ("measurement", "error"))


@dataclass(frozen=True)
class SMCSettings(Checked):
    """Computed-torque sliding mode gains.

    Attributes:
        lam: sliding-surface slopes Λ (error bandwidth) [1/s]; ``None``: the design rule's.
        k: switching gains K [rad/s²]; ``None``: the design rule's.
        phi: boundary-layer widths Φ [rad/s]; ``None``: the design rule's.
        switching: the switching function of experiments B, C and E: ``"sat"``, ``"sign"`` or
            ``"tanh"``.
    """

    lam: Vec | None = None
    k: Vec | None = None
    phi: Vec | None = None
    switching: str = "sat"

    def __post_init__(self) -> None:
        self._vector("lam", minimum=0.0, broadcast=True, optional=True)
        self._vector("k", minimum=0.0, broadcast=True, optional=True)
        self._vector("phi", positive=True, broadcast=True, optional=True)
        self._choice("switching", ("sat", "sign", "tanh"))


@dataclass(frozen=True)
class CTCSettings(Checked):
    """Computed-torque PD gains (the textbook model-based baseline, not in the paper).

    Attributes:
        kp: position gains [1/s²]; ``None``: the design rule's.
        kd: velocity gains [1/s]; ``None``: the design rule's.
    """

    kp: Vec | None = None
    kd: Vec | None = None

    def __post_init__(self) -> None:
        self._vector("kp", minimum=0.0, broadcast=True, optional=True)
        self._vector("kd", minimum=0.0, broadcast=True, optional=True)


@dataclass(frozen=True)
class OutputSettings(Checked):
    """What ``pinarm compare`` writes besides the report, metrics and figures (no effect on numbers).

    Attributes:
        animations: also write the experiments' animations (self-contained HTML pages of the arm
            moving, linked from the report; see :mod:`pinarm.study.animations`).
        fps: the animations' display rate [frames/s], 30–60 (they play in real time).
    """

    animations: bool = True
    fps: float = 30.0

    def __post_init__(self) -> None:
        self._flag("animations")
        self._number("fps")
        if not 30.0 <= self.fps <= 60.0:
            raise ConfigurationError(
                f"fps: expected a display rate from 30 to 60 frames/s, got {self.fps:g}"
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
    metrics: MetricsSettings = field(default_factory=MetricsSettings)
    output: OutputSettings = field(default_factory=OutputSettings)


SECTION_ORDER = (
    "arm",
    "simulation",
    "design",
    "poses",
    "pid",
    "smc",
    "ctc",
    "uncompensated",
    "regulation",
    "tracking",
    "chattering",
    "robustness",
    "fairness",
    "metrics",
    "output",
)
"""The order of the sections in a written ``config.toml``."""

DERIVED = {
    "pid": ("kp", "ki", "kd"),
    "smc": ("lam", "k", "phi"),
    "ctc": ("kp", "kd"),
    "fairness": ("torque_limit",),
}
"""The keys that are ``None`` unless set: the runner derives them by the design rules."""
