"""The sections of the study's config that are not experiments: arm, simulation, design, poses, the
gains (pid, smc, ctc) and output. See :mod:`pinarm.study.config` for what they mean together."""

from __future__ import annotations

import math
from dataclasses import dataclass

from pinarm.controllers.factory import gain_specs
from pinarm.errors import ConfigurationError
from pinarm.study.config.fields import Checked, Vec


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


def _gains(settings: Checked, kind: str) -> None:
    """Check the gains of a controller section by the kind's declaration (its ``GAINS``)."""
    for spec in gain_specs(kind):
        settings._vector(
            spec.name, minimum=spec.low, positive=spec.positive, broadcast=True, optional=True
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
        _gains(self, "pid")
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
        _gains(self, "smc")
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
        _gains(self, "ctc")


@dataclass(frozen=True)
class OutputSettings(Checked):
    """What ``pinarm compare`` writes besides the report, metrics and figures (no effect on numbers).

    Attributes:
        animations: also write the experiments' animations (self-contained HTML pages of the arm
            moving, linked from the report; see :mod:`pinarm.study.report.animations`).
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
