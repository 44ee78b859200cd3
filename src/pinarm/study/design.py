r"""The rules that choose the gains (the paper gives none), from :class:`DesignSettings`.

All controllers share one error bandwidth ω (``design.bandwidth``), so that differences between them
come from their structure, not from one of them being given larger gains.

**PID** (independent joint, model-free): each joint is treated as a double integrator
:math:`J_i \ddot q_i = \tau_i` with :math:`J_i = \max_q M_{ii}(q)`, the worst-case inertia over the
workspace; gravity and coupling are left to the loop as disturbances. A triple closed-loop pole at
−ω gives :math:`J s^3 + K_d s^2 + K_p s + K_i = J (s + \omega)^3`:

.. math:: K_d = 3 J \omega,\qquad K_p = 3 J \omega^2,\qquad K_i = J \omega^3.

**SMC** (computed torque, :math:`\tau = \hat M(\ddot q_d - \Lambda \dot e - K\,\mathrm{sat}(s/\Phi))
+ \hat h`): Λ = ω. The switching gain :math:`K_i = F_i + \eta_i` covers the acceleration error
:math:`F_i = \max_q |(\hat M^{-1}(\Delta g + d))_i|` that an unknown payload (``payload_bound``, its
gravity :math:`\Delta g`) and a disturbance torque (``|d_j| \le`` ``disturbance_bound``) can cause,
plus a reaching margin :math:`\eta_i = \Lambda_i |\Delta q_i|_{max} / t_r`, so that the boundary layer is
reached within ``reaching_time`` from the largest step of experiment B even at the bound
(:math:`\tfrac{d}{dt}|s| \le -\eta`). The boundary layer's bandwidth K/Φ is set by the control
rate: :math:`\Phi_i = K_i T_c / r` with the ``layer_rate`` r, so that the sampled layer dynamics
:math:`s_{k+1} = (1 - T_c K/\Phi)\, s_k` stay smooth.

**Computed-torque PD** (a model-based baseline): a critically damped double pole at −ω,
:math:`K_p = \omega^2,\ K_d = 2\omega`.

**Torque limit** (fairness experiment): ``torque_factor`` times the largest gravity torque
:math:`\max_q |g_i(q)|`, the usual actuator sizing with a margin above the static load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pinarm.arm import Arm
from pinarm.study._checked import Vec
from pinarm.study.config import DesignSettings, PoseSettings

GRID_POINTS = 73
"""Samples per joint of the workspace grid over [−π, π] (5° apart)."""


@dataclass(frozen=True)
class GainDesign:
    """The gains the rules give, and the quantities they were computed from.

    Attributes:
        inertia: J_i = max over the workspace of M_ii(q) [kg·m²].
        max_gravity: max over the workspace of |g_i(q)| [N·m].
        uncertainty: F_i, the bound on the acceleration error the SMC must overcome [rad/s²].
        margin: η_i, the SMC's reaching margin [rad/s²].
        largest_step: the largest joint step of experiment B [rad].
        control_period: T_c, the controller's period used for Φ [s].
        pid: kp [N·m/rad], ki [N·m/(rad·s)], kd [N·m·s/rad].
        smc: lam [1/s], k [rad/s²], phi [rad/s].
        ctc: kp [1/s²], kd [1/s].
        torque_limit: the fairness experiment's |τ| bound [N·m].
    """

    inertia: Vec
    max_gravity: Vec
    uncertainty: Vec
    margin: Vec
    largest_step: Vec
    control_period: float
    pid: dict[str, Vec]
    smc: dict[str, Vec]
    ctc: dict[str, Vec]
    torque_limit: Vec


def workspace_grid(n: int = GRID_POINTS) -> np.ndarray:
    """Every pair of joint angles on an n × n grid over [−π, π]², shape (n², 2) [rad]."""
    axis = np.linspace(-np.pi, np.pi, n)
    q1, q2 = np.meshgrid(axis, axis, indexing="ij")
    return np.column_stack([q1.ravel(), q2.ravel()])


def design_gains(
    arm: Arm, design: DesignSettings, poses: PoseSettings, control_period: float
) -> GainDesign:
    """Apply the design rules of this module to an arm.

    Args:
        arm: the nominal arm (the controllers' model).
        design: the rules' inputs.
        poses: the pick-and-place poses (for the largest step).
        control_period: the controller's period T_c [s].
    """
    grid = workspace_grid()
    loaded = arm.with_payload(design.payload_bound)
    d = np.asarray(design.disturbance_bound)
    inertia = np.zeros(arm.nv)
    max_gravity = np.zeros(arm.nv)
    uncertainty = np.zeros(arm.nv)
    for q in grid:
        M = arm.mass_matrix(q)
        g = arm.gravity(q)
        inertia = np.maximum(inertia, np.diag(M))
        max_gravity = np.maximum(max_gravity, np.abs(g))
        M_inv = np.linalg.inv(M)
        worst = np.abs(M_inv @ (loaded.gravity(q) - g)) + np.abs(M_inv) @ d
        uncertainty = np.maximum(uncertainty, worst)
    w = design.bandwidth
    steps = np.abs(np.subtract(poses.pick, poses.rest))
    steps = np.maximum(steps, np.abs(np.subtract(poses.place, poses.pick)))
    lam = np.full(arm.nv, w)
    margin = lam * steps / design.reaching_time
    k = uncertainty + margin
    phi = np.maximum(k * control_period / design.layer_rate, 1e-9)
    return GainDesign(
        inertia=_vec(inertia),
        max_gravity=_vec(max_gravity),
        uncertainty=_vec(uncertainty),
        margin=_vec(margin),
        largest_step=_vec(steps),
        control_period=float(control_period),
        pid={
            "kp": _vec(3 * inertia * w**2),
            "ki": _vec(inertia * w**3),
            "kd": _vec(3 * inertia * w),
        },
        smc={"lam": _vec(lam), "k": _vec(k), "phi": _vec(phi)},
        ctc={"kp": _vec(np.full(arm.nv, w**2)), "kd": _vec(np.full(arm.nv, 2 * w))},
        torque_limit=_vec(design.torque_factor * max_gravity),
    )


def _vec(x: np.ndarray) -> Vec:
    """Per-joint values rounded to 6 significant digits (a readable config, the same physics)."""
    return tuple(float(f"{v:.6g}") for v in x)
