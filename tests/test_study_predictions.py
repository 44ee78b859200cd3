"""The simple-model predictions that Table 2 is checked against, checked themselves."""

from __future__ import annotations

import control
import numpy as np
import pytest

from pinarm.study import pid_step, smc_step


@pytest.mark.parametrize(("J", "w"), [(2.12, 5.0), (0.32, 3.0)])
def test_pid_prediction_matches_python_control(J, w):
    """The PID's double-integrator step response has python-control's settling time and overshoot."""
    kp, ki, kd = 3 * J * w**2, J * w**3, 3 * J * w
    settling, overshoot = pid_step(J, kp, ki, kd, horizon=20.0, band=0.02)
    t = np.linspace(0.0, 20.0, 20001)
    response = control.step_response(control.tf([kp, ki], [J, kd, kp, ki]), T=t)
    info = control.step_info(response.outputs, T=t, SettlingTimeThreshold=0.02)
    assert settling == pytest.approx(info["SettlingTime"], rel=1e-2)
    assert overshoot == pytest.approx(info["Overshoot"], rel=1e-2)


def test_smc_prediction_follows_the_reaching_and_sliding_phases():
    """Ideal sliding with a thin layer settles when e^(−Λ(t − t_r)) of the remaining error enters
    the band, t_r = (Λ|Δ| − Φ)/K being the reaching time; it never overshoots."""
    lam, k, phi, step = 4.0, 50.0, 1e-4, 1.0
    settling, overshoot = smc_step(lam, k, phi, step, horizon=5.0, band=0.02)
    t_r = (lam * step - phi) / k
    # During reaching s falls linearly from Λ|Δ| to 0, and e follows ė = s − Λe (closed form).
    e_r = np.exp(-lam * t_r) * (-step) + _reaching_error(lam, k, step, t_r)
    expected = t_r + np.log(abs(e_r) / (0.02 * step)) / lam
    assert overshoot == 0.0
    assert settling == pytest.approx(expected, rel=1e-2)


def _reaching_error(lam: float, k: float, step: float, t_r: float) -> float:
    # ∫0^t_r e^(−Λ(t_r − τ)) s(τ) dτ with s(τ) = −(Λ step − K τ)
    a = lam * step
    integral = (a / lam) * (1 - np.exp(-lam * t_r)) - k * (
        t_r / lam - (1 - np.exp(-lam * t_r)) / lam**2
    )
    return -float(integral)
