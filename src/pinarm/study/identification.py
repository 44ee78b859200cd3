"""Experiment G: the loop closed by identification.

The paper's premise is model mismatch. Here the controllers' model is a wrong URDF — every
moving body's mass and inertia off by ±30 % (alternating +, −) — and the true plant carries an
unknown payload and joint friction. An optimised excitation (:class:`pinarm.Excitation`) is run
on the true plant by a CTC built on the wrong model, with sensor noise; :func:`pinarm.identify`
fits the model to that record; then the same tracking task is run by

- CTC with the wrong model,
- CTC with the identified model (``Identification.arm``),
- the SMC (sat) with the wrong model (the paper's robust answer to the mismatch),

and the tracking error and torque are compared side by side. The identification's own figures
(torque prediction error at random states against the true plant) are reported with them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers import ComputedTorquePD, SlidingMode
from pinarm.identify import Excitation, Identification, identify
from pinarm.identify.base import random_states
from pinarm.references import Sinusoid
from pinarm.references.base import Reference
from pinarm.simulation import Friction, Sensor, SimulationResult, simulate
from pinarm.study.config import IdentificationSettings

CONTROLLERS = ("ctc-wrong", "ctc-identified", "smc-wrong")
"""Experiment G's runs, in the order they are shown."""

LABELS = {
    "ctc-wrong": "CTC, wrong model",
    "ctc-identified": "CTC, identified model",
    "smc-wrong": "SMC (sat), wrong model",
}


@dataclass(frozen=True)
class ClosedLoop:
    """Experiment G's result.

    Attributes:
        arm: the arm's name.
        identification: the :class:`~pinarm.identify.Identification`.
        prediction_error: the identified model's torque error at random states against the
            true plant, relative RMS [-]; ``wrong_error`` the same for the wrong model.
        runs: the tracking runs, by :data:`CONTROLLERS` key.
        rms: RMS tracking error per joint after ``window_start`` [rad].
        peak: peak |τ| per joint after ``window_start`` [N·m].
        rms_torque: RMS torque per joint after ``window_start`` [N·m].
    """

    arm: str
    identification: Identification
    prediction_error: float
    wrong_error: float
    runs: dict[str, SimulationResult]
    rms: dict[str, np.ndarray]
    peak: dict[str, np.ndarray]
    rms_torque: dict[str, np.ndarray]


def wrong_model(arm: Arm, error: float) -> Arm:
    """``arm`` with every moving body's mass and inertia scaled by 1 + error, 1 − error, …"""
    bodies = arm.model.njoints - 1
    return arm.with_scaled_masses([1 + error if b % 2 == 0 else 1 - error for b in range(bodies)])


def _task(arm: Arm) -> Reference:
    lo, hi = arm.tangent_limits()
    mid = 0.5 * (lo + hi)
    amp = np.minimum(0.5, 0.25 * (hi - lo))
    return Sinusoid(amp, 0.5, offset=mid, phase=np.linspace(0, np.pi / 2, arm.nv))


def _relative_error(model: Any, truth: Arm, s: IdentificationSettings) -> float:
    """Relative RMS of ``model``'s torque (a callable (q, v, a) -> τ rows) against the true
    plant's (RNEA + friction) at 300 random states."""
    from pinarm.identify.regressor import Regressor

    q, v, a = random_states(Regressor(truth, (), False), np.random.default_rng(s.seed), 300)
    law = Friction(viscous=s.viscous, coulomb=s.coulomb)
    true = np.array([truth.inverse_dynamics(*r) for r in zip(q, v, a, strict=True)])
    true += s.viscous * v + s.coulomb * np.tanh(v / law.v_s)
    pred = model(q, v, a)
    return float(np.sqrt(np.mean((pred - true) ** 2) / np.mean(true**2)))


def run_closed_loop(
    arm: Arm,
    settings: IdentificationSettings | None = None,
    progress: Callable[[str], None] | None = None,
) -> ClosedLoop:
    """Experiment G on ``arm`` (the true arm's URDF; the wrong one is derived from it), with
    the study's ``[identification]`` settings (default: :class:`IdentificationSettings`)."""
    s = settings or IdentificationSettings()
    truth = arm.with_payload(s.payload)
    wrong = wrong_model(arm, s.mass_error)
    friction = Friction(viscous=s.viscous, coulomb=s.coulomb)
    sensor = Sensor(noise=s.noise, seed=s.seed) if s.noise else None
    excite = Excitation(wrong, period=s.period, harmonics=s.harmonics, restarts=6, iterations=10,
                        seed=s.seed)  # fmt: skip
    ctc_gains = {"kp": s.omega**2, "kd": 2 * s.omega}
    record = simulate(truth, ComputedTorquePD(wrong, **ctc_gains), excite, s.excitation_duration,
                      dt=s.dt, friction=friction, sensor=sensor)  # fmt: skip
    if progress is not None:
        progress(f"G: excitation run on {arm.name} ({s.excitation_duration:g} s)")
    ident = identify(wrong, record)
    if progress is not None:
        progress(f"G: identified {len(ident.base_parameters)} base parameters")

    def wrong_torque(q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return np.array([wrong.inverse_dynamics(*r) for r in zip(q, v, a, strict=True)])

    task = _task(arm)
    controllers = {
        "ctc-wrong": ComputedTorquePD(wrong, **ctc_gains),
        "ctc-identified": ComputedTorquePD(ident.arm, **ctc_gains),
        "smc-wrong": SlidingMode(wrong, lam=s.lam, k=s.k, phi=s.phi, switching="sat"),
    }
    runs, rms, peak, rms_tau = {}, {}, {}, {}
    for key, controller in controllers.items():
        run = simulate(truth, controller, task, s.duration, dt=s.dt, friction=friction,
                       sensor=sensor)  # fmt: skip
        after = run.t >= s.window_start
        runs[key] = run
        rms[key] = np.sqrt(np.mean(run.e[after] ** 2, axis=0))
        peak[key] = np.abs(run.tau[after]).max(axis=0)
        rms_tau[key] = np.sqrt(np.mean(run.tau[after] ** 2, axis=0))
        if progress is not None:
            progress(f"G: {LABELS[key]}")
    return ClosedLoop(
        arm=arm.name,
        identification=ident,
        prediction_error=_relative_error(ident.predict, truth, s),
        wrong_error=_relative_error(wrong_torque, truth, s),
        runs=runs,
        rms=rms,
        peak=peak,
        rms_torque=rms_tau,
    )


def summary_rows(result: ClosedLoop) -> list[dict[str, Any]]:
    """One row per run and joint: RMS error [rad], peak and RMS torque [N·m]."""
    rows = []
    names = result.runs[CONTROLLERS[0]].joint_names
    for key in CONTROLLERS:
        for j, joint in enumerate(names):
            rows.append({"controller": LABELS[key], "joint": joint,
                         "rms_error": float(result.rms[key][j]),
                         "peak_torque": float(result.peak[key][j]),
                         "rms_torque": float(result.rms_torque[key][j])})  # fmt: skip
    return rows
