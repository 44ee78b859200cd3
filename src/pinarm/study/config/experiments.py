"""The settings of the experiments A–F and of the step-response metrics."""

from __future__ import annotations

from dataclasses import dataclass

from pinarm.controllers.factory import gain_specs
from pinarm.errors import ConfigurationError
from pinarm.metrics.step import SETTLING_BAND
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
class RealPlantSettings(Checked):
    """Experiment F: experiment C's sinusoid on a plant with joint friction, with the controller
    measuring the state 0, 1, … control periods late; PID and the SMC with sign, sat, tanh
    and super-twisting.

    Attributes:
        viscous: viscous friction b per joint [N·m·s/rad], ≥ 0.
        coulomb: Coulomb friction F_c per joint [N·m], ≥ 0.
        v_s: the smoothing speed of the Coulomb term, τ_f = −b q̇ − F_c tanh(q̇/v_s) [rad/s].
        delays: the measurement delays run with friction, whole control periods ≥ 1.
        duration: simulated time [s].
        dt: integration step [s].
        control_dt: the controller's period, a whole multiple of ``dt`` [s].
        window_start: errors, chattering and peak torque are measured from this time on [s].
        cutoff: frequency above which torque power counts as chattering [Hz].
    """

    viscous: Vec = (0.3, 0.15)
    coulomb: Vec = (0.5, 0.25)
    v_s: float = 0.01
    delays: tuple[int, ...] = (1, 2)
    duration: float = 4.0
    dt: float = 5e-4
    control_dt: float = 1e-3
    window_start: float = 2.0
    cutoff: float = 50.0

    def __post_init__(self) -> None:
        self._vector("viscous", minimum=0.0)
        self._vector("coulomb", minimum=0.0)
        for name in ("v_s", "duration", "dt", "control_dt", "cutoff"):
            self._number(name, positive=True)
        self._number("window_start", minimum=0.0)
        self._multiple("control_dt", "dt")
        delays = self.delays
        if isinstance(delays, (str, bytes)) or not hasattr(delays, "__len__"):
            raise ConfigurationError(f"delays: expected a list of whole numbers, got {delays!r}")
        if any(isinstance(d, bool) or not isinstance(d, int) or d < 1 for d in delays):
            raise ConfigurationError(
                f"delays: every entry must be a whole number of control periods >= 1, "
                f"got {list(delays)}"
            )
        self._set("delays", tuple(delays))
        if self.window_start >= self.duration:
            raise ConfigurationError(
                f"window_start: must be shorter than duration ({self.duration:g} s), "
                f"got {self.window_start:g}"
            )


@dataclass(frozen=True)
class IdentificationSettings(Checked):
    """Experiment G: the controllers' URDF is wrong (masses ±30 %), the plant carries an unknown
    payload and friction; an excitation run is identified, then CTC with the wrong and the
    identified model and the SMC track the same sinusoid (:mod:`pinarm.study.identification`).

    Attributes:
        enabled: run experiment G.
        mass_error: the wrong URDF's relative mass error, applied +, −, +, … per body, in [0, 1).
        payload: the true plant's unknown payload at the end effector [kg], ≥ 0.
        viscous, coulomb: the true plant's friction, every joint [N·m·s/rad, N·m], ≥ 0.
        noise: σ of the position noise the controller and the record see [rad], ≥ 0.
        excitation_duration: the excitation run [s].
        period, harmonics: the excitation's Fourier series: period [s], harmonics ≥ 2.
        duration: the tracking task [s]; ``window_start``: its transient, left out [s].
        omega: the CTC's bandwidth ω [rad/s] (kp = ω², kd = 2ω).
        lam, k, phi: the SMC's Λ [1/s], K [rad/s²], Φ [rad/s] (switching "sat").
        dt: the integration step [s].
        seed: the noise's and the excitation's seed.
    """

    enabled: bool = True
    mass_error: float = 0.3
    payload: float = 0.3
    viscous: float = 0.1
    coulomb: float = 0.2
    noise: float = 1e-4
    excitation_duration: float = 12.0
    period: float = 6.0
    harmonics: int = 4
    duration: float = 4.0
    window_start: float = 1.5
    omega: float = 10.0
    lam: float = 5.0
    k: float = 20.0
    phi: float = 0.2
    dt: float = 1e-3
    seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ConfigurationError(f"enabled: expected true or false, got {self.enabled!r}")
        smc = tuple(spec.name for spec in gain_specs("smc"))  # lam, k, phi: the SMC of G
        for name in ("excitation_duration", "period", "duration", "omega", *smc, "dt"):
            self._number(name, positive=True)
        for name in ("payload", "viscous", "coulomb", "noise", "window_start"):
            self._number(name, minimum=0.0)
        self._number("mass_error", minimum=0.0)
        if not self.mass_error < 1.0:
            raise ConfigurationError(f"mass_error: must be below 1, got {self.mass_error:g}")
        for name in ("harmonics", "seed"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int)
                or value < (2 if name == "harmonics" else 0)
            ):
                raise ConfigurationError(
                    f"{name}: expected a whole number >= {2 if name == 'harmonics' else 0}, got {value!r}"
                )
        if self.window_start >= self.duration:
            raise ConfigurationError(
                f"window_start: must be shorter than duration ({self.duration:g} s), "
                f"got {self.window_start:g}"
            )


@dataclass(frozen=True)
class MetricsSettings(Checked):
    """How step responses are measured.

    Attributes:
        settling_band: the settling band as a fraction of the step size (0.02 = 2 %), in (0, 1) [-].
    """

    settling_band: float = SETTLING_BAND

    def __post_init__(self) -> None:
        self._number("settling_band", positive=True)
        if not self.settling_band < 1.0:
            raise ConfigurationError(
                f"settling_band: must be a fraction of the step in (0, 1), got {self.settling_band:g}"
            )
