"""What simple models predict for experiment B, as independent checks of the simulated numbers.

- PID: each joint as the double integrator J ẍ = τ of the design rule, closed by the PID. The
  step response of :math:`(K_p s + K_i) / (J s^3 + K_d s^2 + K_p s + K_i)` (derivative on the
  measurement) ignores gravity and coupling, which the real arm adds. For the design rule's triple
  pole it is the same for every ω after scaling time by 1/ω: 24.9 % overshoot, settling at 7.89/ω.
- SMC with an exact model and continuous control: each joint obeys exactly
  :math:`\\dot s = -K\\,\\mathrm{sat}(s/\\Phi)`, :math:`\\dot e = s - \\Lambda e`, decoupled, whatever
  the arm's inertia.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from scipy import linalg, signal

from pinarm.study.analysis.measure import step_figures
from pinarm.study.design import GainDesign, StudyGains

SAMPLES = 20001


class StepPrediction(NamedTuple):
    """What a simple model predicts for one step, per joint."""

    settling_time: list[float]
    """[s]; NaN if the model never settles within the horizon."""
    overshoot: list[float]
    """[%] of the step."""


def predicted_steps(
    gains: StudyGains,
    design: GainDesign,
    derivative: str,
    start: Sequence[float],
    target: Sequence[float],
    horizon: float,
    band: float,
) -> dict[str, StepPrediction]:
    """The step from ``start`` to ``target`` [rad] as the simple models predict it, by kind:
    ``"pid"`` on the design rule's double integrator (J from ``design``), ``"smc"`` by its ideal
    sliding dynamics, both with the gains a run used; ``horizon`` [s], ``band`` as a fraction."""
    step = np.subtract(target, start)
    p, c = gains.pid, gains.smc
    pid = [
        pid_step(design.inertia[j], p["kp"][j], p["ki"][j], p["kd"][j], horizon, band, derivative)
        for j in range(len(step))
    ]
    smc = [
        smc_step(c["lam"][j], c["k"][j], c["phi"][j], step[j], horizon, band)
        for j in range(len(step))
    ]
    return {
        kind: StepPrediction([x[0] for x in m], [x[1] for x in m])
        for kind, m in (("pid", pid), ("smc", smc))
    }


def pid_step(
    inertia: float,
    kp: float,
    ki: float,
    kd: float,
    horizon: float,
    band: float,
    derivative: str = "measurement",
) -> tuple[float, float]:
    """Settling time [s] and overshoot [%] of a unit step for the PID on J ẍ = τ.

    With ``derivative="error"`` the reference also passes through Kd: numerator Kd s² + Kp s + Ki.
    """
    numerator = [kp, ki] if derivative == "measurement" else [kd, kp, ki]
    system = signal.lti(numerator, [inertia, kd, kp, ki])
    t = np.linspace(0.0, horizon, SAMPLES)
    _, y = signal.step(system, T=t)
    figures = step_figures(t, y[:, None], 0.0, np.inf, np.zeros(1), np.ones(1), band)
    return float(figures.settling_time[0]), float(figures.overshoot[0])


def smc_step(
    lam: float, k: float, phi: float, step: float, horizon: float, band: float
) -> tuple[float, float]:
    """Settling time [s] and overshoot [%] of a step of ``step`` [rad] under ideal sliding.

    The sliding dynamics are piecewise linear: while |s| > Φ (reaching) ṡ = −K sign(s), inside the
    layer ṡ = −(K/Φ) s, and always ė = s − Λe. Each phase is propagated exactly with the matrix
    exponential of the augmented state (e, s, 1), the phase change at t_r = (|s0| − Φ)/K included.
    """
    t = np.linspace(0.0, horizon, SAMPLES)
    h = t[1] - t[0]
    x = np.array([-step, -lam * step, 1.0])
    sigma = float(np.sign(x[1]))
    reaching = np.array([[-lam, 1.0, 0.0], [0.0, 0.0, -k * sigma], [0.0, 0.0, 0.0]])
    layer = np.array([[-lam, 1.0, 0.0], [0.0, -k / phi, 0.0], [0.0, 0.0, 0.0]])
    t_r = max(abs(x[1]) - phi, 0.0) / k if k > 0 else np.inf
    e = np.empty(SAMPLES)
    e[0] = x[0]
    step_reaching, step_layer = linalg.expm(reaching * h), linalg.expm(layer * h)
    for i in range(1, SAMPLES):
        if t[i] <= t_r:
            x = step_reaching @ x
        elif t[i - 1] < t_r:  # the phase changes inside this sample interval
            x = linalg.expm(layer * (t[i] - t_r)) @ linalg.expm(reaching * (t_r - t[i - 1])) @ x
        else:
            x = step_layer @ x
        e[i] = x[0]
    y = step + e
    figures = step_figures(t, y[:, None], 0.0, np.inf, np.zeros(1), np.array([step]), band)
    return float(figures.settling_time[0]), float(figures.overshoot[0])
