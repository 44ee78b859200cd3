"""The settings of the experiments A–E and of the step-response metrics."""

from __future__ import annotations

from dataclasses import dataclass

from pinarm.errors import ConfigurationError
from pinarm.study.config.fields import Checked, Vec


@dataclass(frozen=True)
class UncompensatedSettings(Checked):
    """Experiment A: the arm without control (zero torque), released from a raised pose.

    Attributes:
        q0: the initial configuration [rad].
        duration: simulated time [s].
    """

    q0: Vec = (0.8, 0.4)
    duration: float = 10.0

    def __post_init__(self) -> None:
        self._vector("q0")
        self._number("duration", positive=True)


@dataclass(frozen=True)
class RegulationSettings(Checked):
    """Experiment B: step from rest to pick, then from pick to place.

    Attributes:
        move_duration: the time given to each step before the next target is set [s].
    """

    move_duration: float = 10.0

    def __post_init__(self) -> None:
        self._number("move_duration", positive=True)


@dataclass(frozen=True)
class TrackingSettings(Checked):
    """Experiment C: sinusoidal tracking q_d = offset + amplitude·sin(2π f t + phase).

    The arm starts at rest at ``offset``, so the run begins with a velocity error.

    Attributes:
        amplitude: [rad].
        frequency: [Hz].
        offset: [rad].
        phase: [rad].
        duration: simulated time [s].
        transient: RMS and max errors are measured after this time [s].
    """

    amplitude: Vec = (0.5, 0.5)
    frequency: Vec = (0.5, 0.5)
    offset: Vec = (-0.5, 0.8)
    phase: Vec = (0.0, 0.0)
    duration: float = 10.0
    transient: float = 2.0

    def __post_init__(self) -> None:
        self._vector("amplitude", minimum=0.0)
        self._vector("frequency", minimum=0.0)
        self._vector("offset")
        self._vector("phase")
        self._number("duration", positive=True)
        self._number("transient", minimum=0.0)
        if self.transient >= self.duration:
            raise ConfigurationError(
                f"transient: must be shorter than duration ({self.duration:g} s), "
                f"got {self.transient:g}"
            )


@dataclass(frozen=True)
class ChatteringSettings(Checked):
    """Experiment D: the SMC with sign, sat and tanh switching on the rest → pick step.

    Attributes:
        duration: simulated time [s].
        dt: integration step, finer than the control period so the plant is resolved [s].
        control_dt: the digital controller's period (torque held in between), a whole multiple of
            ``dt`` [s].
        window_start: the chattering index is measured from this time on (the sliding phase) [s].
        cutoff: frequency above which torque power counts as chattering [Hz].
    """

    duration: float = 3.0
    dt: float = 2e-4
    control_dt: float = 1e-3
    window_start: float = 1.0
    cutoff: float = 50.0

    def __post_init__(self) -> None:
        for name in ("duration", "dt", "control_dt", "cutoff"):
            self._number(name, positive=True)
        self._number("window_start", minimum=0.0)
        self._multiple("control_dt", "dt")
        if self.window_start >= self.duration:
            raise ConfigurationError(
                f"window_start: must be shorter than duration ({self.duration:g} s), "
                f"got {self.window_start:g}"
            )


@dataclass(frozen=True)
class RobustnessSettings(Checked):
    """Experiment E1: rest → pick with an unknown payload and a step disturbance torque.

    Attributes:
        payload: point mass at the end effector that the controllers' model lacks [kg].
        disturbance: external joint torque applied from ``disturbance_time`` on [N·m].
        disturbance_time: when the disturbance starts, 0 < disturbance_time < duration (the
            step is measured before it) [s].
        duration: simulated time [s].
    """

    payload: float = 0.25
    disturbance: Vec = (1.0, 0.5)
    disturbance_time: float = 5.0
    duration: float = 10.0

    def __post_init__(self) -> None:
        self._number("payload", minimum=0.0)
        self._vector("disturbance")
        self._number("disturbance_time", positive=True)
        self._number("duration", positive=True)
        if self.disturbance_time >= self.duration:
            raise ConfigurationError(
                f"disturbance_time: must be shorter than duration ({self.duration:g} s), "
                f"got {self.disturbance_time:g}"
            )


@dataclass(frozen=True)
class FairnessSettings(Checked):
    """Experiment E2: rest → pick with every controller under the same torque limit.

    Attributes:
        torque_limit: per-joint |τ| bound, > 0; one number means the same for both joints; ``None``:
            the design rule's (``[design] torque_factor`` × the largest gravity torque) [N·m].
        duration: simulated time [s].
    """

    torque_limit: Vec | None = None
    duration: float = 10.0

    def __post_init__(self) -> None:
        self._vector("torque_limit", positive=True, broadcast=True, optional=True)
        self._number("duration", positive=True)


@dataclass(frozen=True)
class MetricsSettings(Checked):
    """How step responses are measured.

    Attributes:
        settling_band: the settling band as a fraction of the step size (0.02 = 2 %), in (0, 1) [-].
    """

    settling_band: float = 0.02

    def __post_init__(self) -> None:
        self._number("settling_band", positive=True)
        if not self.settling_band < 1.0:
            raise ConfigurationError(
                f"settling_band: must be a fraction of the step in (0, 1), got {self.settling_band:g}"
            )
