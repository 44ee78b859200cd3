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

import numpy as np
from scipy import integrate, signal

from pinarm.study.measure import step_figures

SAMPLES = 20001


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
    """Settling time [s] and overshoot [%] of a step of ``step`` [rad] under ideal sliding."""

    def rhs(_: float, x: np.ndarray) -> list[float]:
        e, s = x
        return [s - lam * e, -k * float(np.clip(s / phi, -1.0, 1.0))]

    t = np.linspace(0.0, horizon, SAMPLES)
    sol = integrate.solve_ivp(
        rhs, (0.0, horizon), [-step, -lam * step], t_eval=t, rtol=1e-10, atol=1e-12,
        max_step=min(phi / max(k, 1e-12), horizon / 100),
    )  # fmt: skip
    y = step + sol.y[0]
    figures = step_figures(t, y[:, None], 0.0, np.inf, np.zeros(1), np.array([step]), band)
    return float(figures.settling_time[0]), float(figures.overshoot[0])
