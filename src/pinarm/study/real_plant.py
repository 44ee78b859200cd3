"""Experiment F: the paper's controllers on a real-ish plant — joint friction the controllers do
not model, and a controller that measures the state one or two control periods late.

Every controller tracks experiment C's sinusoid (where the joints move, so Coulomb friction acts
all the time) under four conditions: the ideal plant, friction, and friction with each delay of
``[real_plant] delays``. The claim "SMC is robust to friction" is tested: it holds when friction
raises the SMC's (sat) tracking error by less than it raises the PID's, on every joint. The
sliding-mode theory's own condition is reported next to it: the switching gain K must exceed
the friction's acceleration |M⁻¹ τ_f| for the reaching condition to hold.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.controllers.base import Controller
from pinarm.controllers.factory import label, make_controller
from pinarm.metrics import verdict
from pinarm.metrics.verdict import Verdict
from pinarm.references import Sinusoid
from pinarm.simulation import Friction, Sensor, SimulationResult, simulate
from pinarm.study.analysis import measure
from pinarm.study.config import StudyConfig
from pinarm.study.design import StudyGains
from pinarm.study.scenarios import controller_gains

CONTROLLERS = ("pid", "smc-sign", "smc-sat", "smc-tanh", "super-twisting")
"""Experiment F's controllers: the PID, the SMC with each switching function, super-twisting."""


def conditions(config: StudyConfig) -> tuple[str, ...]:
    """The plant conditions of F: ``"ideal"``, ``"friction"``, then ``"delay d"`` (with
    friction) for each delay of the config."""
    return ("ideal", "friction", *(f"delay {d}" for d in config.real_plant.delays))


def condition_label(condition: str, control_dt: float) -> str:
    """A condition's display name, e.g. ``"friction + 2 ms delay (2 periods)"``."""
    if not condition.startswith("delay"):
        return {"ideal": "ideal plant", "friction": "friction"}[condition]
    d = int(condition.split()[1])
    return f"friction + {1e3 * d * control_dt:g} ms delay ({d} period{'s' * (d > 1)})"


def controller_label(key: str) -> str:
    """A controller key's display name, e.g. ``"SMC (sat)"``."""
    if key.startswith("smc-"):
        return label("smc", key[4:])
    return label(key)


@dataclass(frozen=True)
class RealPlant:
    """Experiment F: per condition (:func:`conditions`) and controller (:data:`CONTROLLERS`),
    over the window from ``window_start`` on.

    Attributes:
        runs: the simulations.
        rms: RMS tracking error [rad]; ``max``: max |e| [rad].
        variation: the torque's total variation per second [N·m/s]; ``hf_share``: its power share
            above the cut-off [-] (the chattering index).
        peak: peak |τ| [N·m].
        verdicts: :func:`pinarm.metrics.verdict` of each run.
        friction_accel: max over the window of |M⁻¹ τ_f| per joint for the SMC (sat) under
            friction [rad/s²], the acceleration the switching gain K must dominate.
        k: the SMC's switching gain K [rad/s²].
    """

    runs: dict[str, dict[str, SimulationResult]]
    rms: dict[str, dict[str, np.ndarray]]
    max: dict[str, dict[str, np.ndarray]]
    variation: dict[str, dict[str, np.ndarray]]
    hf_share: dict[str, dict[str, np.ndarray]]
    peak: dict[str, dict[str, np.ndarray]]
    verdicts: dict[str, dict[str, Verdict]]
    friction_accel: np.ndarray
    k: np.ndarray

    def increase(self, key: str, condition: str = "friction") -> np.ndarray:
        """How much ``condition`` raises a controller's RMS error over the ideal plant [rad]."""
        return self.rms[condition][key] - self.rms["ideal"][key]

    def robust_to_friction(self) -> bool:
        """The claim's test: friction raises the SMC's (sat) RMS error less than the PID's, on
        every joint."""
        return bool(np.all(self.increase("smc-sat") < self.increase("pid")))


def _controller(key: str, config: StudyConfig, gains: StudyGains, arm: Arm) -> Controller:
    if key == "super-twisting":
        smc = {name: list(value) for name, value in gains.smc.items()}
        sta = rules.super_twisting_levant(smc, config.design.bandwidth)
        return make_controller("super-twisting", arm, **sta)
    kind, _, switching = key.partition("-")
    return make_controller(kind, arm, **controller_gains(kind, config, gains, switching or None))


def _friction_accel(arm: Arm, run: SimulationResult, after: float) -> np.ndarray:
    """max over every 10th sample from ``after`` on of |M(q)⁻¹ τ_f| [rad/s²]."""
    if run.tau_friction is None:  # zero friction
        return np.zeros(arm.nv)
    rows = np.flatnonzero(run.t >= after)[::10]
    q = run.q if run.configuration is None else run.configuration
    acc = [np.linalg.solve(arm.mass_matrix(q[i]), run.tau_friction[i]) for i in rows]
    return np.max(np.abs(acc), axis=0)


def run_real_plant(
    config: StudyConfig,
    gains: StudyGains,
    arm: Arm,
    progress: Callable[[str], None] | None = None,
) -> RealPlant:
    """Experiment F: every controller of :data:`CONTROLLERS` under every condition."""
    c, tr = config.real_plant, config.tracking
    reference = Sinusoid(tr.amplitude, tr.frequency, offset=tr.offset, phase=tr.phase)
    q0 = np.array(reference(0.0)[0], dtype=float)
    friction = Friction(viscous=c.viscous, coulomb=c.coulomb, v_s=c.v_s)
    keys = ("runs", "rms", "max", "variation", "hf_share", "peak", "verdicts")
    out: dict[str, dict[str, dict[str, Any]]] = {k: {} for k in keys}
    accel = np.zeros(arm.nv)
    for condition in conditions(config):
        for k in keys:
            out[k][condition] = {}
        delay = int(condition.split()[1]) if condition.startswith("delay") else 0
        for key in CONTROLLERS:
            run = simulate(
                arm,
                _controller(key, config, gains, arm),
                reference,
                c.duration,
                dt=c.dt,
                q0=q0,
                v0=np.zeros(arm.nv),
                integrator=config.simulation.integrator,
                control_dt=c.control_dt,
                friction=None if condition == "ideal" else friction,
                sensor=Sensor(delay=delay) if delay else None,
            )
            after = c.window_start
            variation, share = measure.chattering(run.t, run.tau, c.cutoff, after=after)
            out["runs"][condition][key] = run
            out["rms"][condition][key] = measure.rms_error(run.t, run.e, after=after)
            out["max"][condition][key] = measure.max_error(run.t, run.e, after=after)
            out["variation"][condition][key] = variation
            out["hf_share"][condition][key] = share
            out["peak"][condition][key] = measure.peak_torque(run.t, run.tau, after=after)
            out["verdicts"][condition][key] = verdict(run)
            if condition == "friction" and key == "smc-sat":
                accel = _friction_accel(arm, run, after)
            if progress is not None:
                text = condition_label(condition, c.control_dt)
                progress(f"F: {controller_label(key)}, {text}")
    return RealPlant(
        **out,
        friction_accel=accel,
        k=np.broadcast_to(np.asarray(gains.smc["k"], dtype=float), (arm.nv,)).copy(),
    )


def runs_of(config: StudyConfig) -> int:
    """The number of simulations of experiment F (for progress counters)."""
    return len(conditions(config)) * len(CONTROLLERS)
