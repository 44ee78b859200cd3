r"""Every rule that chooses a controller's gains, by name, side by side.

All rules start from one error bandwidth ω [rad/s], shared by the controllers so that differences
between them come from their structure, not from one of them being given larger gains.
``pinarm simulate``, ``pinarm animate`` and ``pinarm compare`` use the ``"design"`` rules by default,
so they give the same gains for the same arm, bandwidth and task; ``--gain-rule bandwidth`` names the
older, model-free choice for the SMC.

**PID** — :func:`pid_triple_pole` (both rules; used by every command and the study): each joint is
treated as a double integrator :math:`J_i \ddot q_i = \tau_i` with :math:`J_i = \max_q M_{ii}(q)`,
the worst-case inertia over the workspace (:func:`workspace_poses`); gravity and coupling are left to
the loop as disturbances. A triple closed-loop pole at −ω gives
:math:`J s^3 + K_d s^2 + K_p s + K_i = J (s + \omega)^3`:

.. math:: K_d = 3 J \omega,\qquad K_p = 3 J \omega^2,\qquad K_i = J \omega^3.

**PID with a pole ratio** — :func:`pid_pole_ratio` (used by :func:`pinarm.tuning.design.pid_from_spec`
to trade overshoot for speed): a double pole at −ω and the third at −αω,
:math:`J (s + \omega)^2 (s + \alpha\omega)`, so
:math:`K_d = (2 + \alpha) J \omega,\ K_p = (1 + 2\alpha) J \omega^2,\ K_i = \alpha J \omega^3`;
α = 1 is the triple pole.

**SMC, design rule** — :func:`smc_robust` (used by ``pinarm compare``, and by ``pinarm simulate``
and ``animate`` by default): Λ = ω; the switching gain :math:`K_i = F_i + \eta_i` covers the
acceleration error :math:`F_i = \max_q |(\hat M^{-1}(\Delta g + d))_i|` that an unknown payload (its
gravity :math:`\Delta g`) and a disturbance torque :math:`|d_j| \le d_{max,j}` can cause, plus a
reaching margin :math:`\eta_i = \Lambda_i |\Delta q_i|_{max} / t_r`, so that the boundary layer is
reached within :math:`t_r` from the largest step even at the bound; :math:`\Phi_i = K_i T_c / r`,
so that the sampled layer dynamics :math:`s_{k+1} = (1 - T_c K/\Phi)\, s_k` stay smooth.

**SMC, bandwidth rule** — :func:`smc_bandwidth` (``--gain-rule bandwidth``): Λ = ω, K = ω² · 1 rad
(an error of about 1 rad reaches the layer in about 1/ω s), Φ = K / (5Λ) (inside the layer s decays
five times faster than e on the surface). No model, no task.

**Computed-torque PD** — :func:`ctc_critical` (both rules): a critically damped double pole at −ω,
:math:`K_p = \omega^2,\ K_d = 2\omega`.
**Super-twisting SMC** — :func:`super_twisting_levant` (either rule, from that rule's SMC gains):
the same Λ; the bound on the rate of the acceleration error is :math:`L_i = \omega K_i`, the SMC's
switching gain (what it would cover) changing at the loop's bandwidth; then Levant's (2003)
recommended pair :math:`k_1 = 1.5 \sqrt{L},\ k_2 = 1.1 L`.

**Integral SMC** — :func:`integral_smc_critical` (either rule, from that rule's SMC gains): the
surface's error dynamics :math:`\ddot e + \Lambda \dot e + K_i e = 0` get the computed-torque PD's
critically damped double pole at −ω, :math:`\Lambda = 2\omega,\ K_i = \omega^2`; K and Φ are the
SMC's.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError

RULES = ("design", "bandwidth")
"""The named gain rules (``pinarm simulate --gain-rule``)."""

DEFAULT_BANDWIDTH = 5.0
"""ω [rad/s] when none is given."""

GRID_POINTS = 73
"""Samples per joint of the workspace grid of an arm with one or two joints (5° apart on [−π, π])."""

RANDOM_POSES = 512
"""Random poses (seed 0) that stand for the workspace of an arm with more than two joints."""

Gains = dict[str, list[float]]
"""A controller's keyword arguments: one value per joint."""


@dataclass(frozen=True)
class DesignSpec:
    """The inputs of the design rule for the SMC (:func:`smc_robust`) beyond ω.

    Attributes:
        reaching_time: t_r, the time to reach the boundary layer from the largest step [s].
        payload_bound: the largest unknown payload K must cover [kg].
        disturbance_bound: the largest unknown joint torque K must cover, one number or one per
            joint [N·m].
        layer_rate: r, the boundary layer's bandwidth K/Φ times the control period [-].
    """

    reaching_time: float = 0.5
    payload_bound: float = 0.25
    disturbance_bound: float | tuple[float, ...] = 1.0
    layer_rate: float = 0.1


def check_bandwidth(bandwidth: float) -> float:
    """ω as a float, checked finite and > 0."""
    w = float(bandwidth)
    if not (np.isfinite(w) and w > 0):
        raise ConfigurationError(f"bandwidth: must be a finite ω > 0 rad/s, got {bandwidth}")
    return w


def workspace_poses(arm: Arm) -> np.ndarray:
    """The configurations the rules take maxima over, shape (P, nq).

    One or two joints: every combination of :data:`GRID_POINTS` values per joint over its range
    (the joint limits, clipped to [−π, π]; [−π, π] for a joint without limits). More joints: the
    neutral pose and :data:`RANDOM_POSES` random poses within the limits (seed 0).
    """
    lo, hi = arm.tangent_limits()
    if arm.nv <= 2:
        axes = [np.linspace(a, b, GRID_POINTS) for a, b in zip(lo, hi, strict=True)]
        angles = np.array(list(itertools.product(*axes)))
    else:
        rng = np.random.default_rng(0)
        angles = np.vstack([np.zeros(arm.nv), rng.uniform(lo, hi, size=(RANDOM_POSES, arm.nv))])
    return np.array([arm.configuration(a) for a in angles])


def largest_inertia(arm: Arm, poses: np.ndarray | None = None) -> np.ndarray:
    """J_i = max over the workspace of M_ii(q), shape (nv,) [kg·m² or kg]."""
    poses = workspace_poses(arm) if poses is None else poses
    return np.max([np.diag(arm.mass_matrix(q)) for q in poses], axis=0)


def pid_triple_pole(
    arm: Arm,
    bandwidth: float,
    poses: np.ndarray | None = None,
    *,
    inertia: np.ndarray | None = None,
) -> Gains:
    """The PID's gains: a triple pole at −ω on the worst-case inertia (the module docstring);
    ``inertia`` is J when already computed (:func:`largest_inertia`)."""
    w = check_bandwidth(bandwidth)
    j = largest_inertia(arm, poses) if inertia is None else inertia
    return {"kp": _list(3 * j * w**2), "ki": _list(j * w**3), "kd": _list(3 * j * w)}


def pid_pole_ratio(
    arm: Arm, bandwidth: float, ratio: float, *, inertia: np.ndarray | None = None
) -> Gains:
    """The PID's gains for poles −ω, −ω, −αω on the worst-case inertia (the module docstring);
    ``ratio`` is α > 0 (1: :func:`pid_triple_pole`)."""
    w = check_bandwidth(bandwidth)
    if not (np.isfinite(ratio) and ratio > 0):
        raise ConfigurationError(f"ratio: the third pole's ratio α must be > 0, got {ratio}")
    j = largest_inertia(arm) if inertia is None else inertia
    return {
        "kp": _list((1 + 2 * ratio) * j * w**2),
        "ki": _list(ratio * j * w**3),
        "kd": _list((2 + ratio) * j * w),
    }


def ctc_critical(arm: Arm, bandwidth: float) -> Gains:
    """The computed-torque PD's gains: K_p = ω², K_d = 2ω on every joint."""
    w = check_bandwidth(bandwidth)
    return {"kp": [w * w] * arm.nv, "kd": [2.0 * w] * arm.nv}


def smc_bandwidth(arm: Arm, bandwidth: float) -> Gains:
    """The SMC's gains by the bandwidth rule: Λ = ω, K = ω², Φ = K / (5ω)."""
    w = check_bandwidth(bandwidth)
    k = w * w
    return {"lam": [w] * arm.nv, "k": [k] * arm.nv, "phi": [k / (5.0 * w)] * arm.nv}


def smc_uncertainty(
    arm: Arm, spec: DesignSpec, poses: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """F_i, the acceleration error the SMC must overcome [rad/s²], and max |g_i| [N·m], both
    maxima over the workspace, shape (nv,)."""
    poses = workspace_poses(arm) if poses is None else poses
    loaded = arm.with_payload(spec.payload_bound)
    d = np.broadcast_to(np.asarray(spec.disturbance_bound, dtype=float), (arm.nv,))
    uncertainty = np.zeros(arm.nv)
    max_gravity = np.zeros(arm.nv)
    for q in poses:
        g = arm.gravity(q)
        m_inv = np.linalg.inv(arm.mass_matrix(q))
        worst = np.abs(m_inv @ (loaded.gravity(q) - g)) + np.abs(m_inv) @ d
        uncertainty = np.maximum(uncertainty, worst)
        max_gravity = np.maximum(max_gravity, np.abs(g))
    return uncertainty, max_gravity


def reaching_margin(
    lam: npt.ArrayLike, largest_step: npt.ArrayLike, reaching_time: float
) -> np.ndarray:
    """η_i = Λ_i |Δq_i|_max / t_r, the design rule's reaching margin [rad/s²] (:func:`smc_robust`)."""
    steps = np.abs(np.asarray(largest_step, dtype=float))
    return np.asarray(lam, dtype=float) * steps / reaching_time


def smc_robust(
    arm: Arm,
    bandwidth: float,
    *,
    largest_step: npt.ArrayLike,
    control_period: float,
    spec: DesignSpec = DesignSpec(),
    uncertainty: np.ndarray | None = None,
) -> Gains:
    """The SMC's gains by the design rule (the module docstring).

    Args:
        arm: the controller's model.
        bandwidth: ω [rad/s].
        largest_step: |Δq|_max, the largest step of the task per joint [rad].
        control_period: T_c, the controller's period [s].
        spec: payload and disturbance bounds, reaching time and layer rate.
        uncertainty: F_i when already computed (:func:`smc_uncertainty`).
    """
    w = check_bandwidth(bandwidth)
    if uncertainty is None:
        uncertainty, _ = smc_uncertainty(arm, spec)
    lam = np.full(arm.nv, w)
    k = uncertainty + reaching_margin(lam, largest_step, spec.reaching_time)
    phi = np.maximum(k * control_period / spec.layer_rate, 1e-9)
    return {"lam": _list(lam), "k": _list(k), "phi": _list(phi)}


def super_twisting_levant(smc: Gains, bandwidth: float) -> Gains:
    """The super-twisting SMC's gains from an SMC's (:func:`smc_robust` or :func:`smc_bandwidth`):
    Λ kept, L = ω K, k1 = 1.5 √L, k2 = 1.1 L (the module docstring)."""
    w = check_bandwidth(bandwidth)
    lip = w * np.asarray(smc["k"], dtype=float)
    return {"lam": list(smc["lam"]), "k1": _list(1.5 * np.sqrt(lip)), "k2": _list(1.1 * lip)}


def integral_smc_critical(smc: Gains, bandwidth: float) -> Gains:
    """The integral SMC's gains from an SMC's: Λ = 2ω, K_i = ω², K and Φ kept."""
    w = check_bandwidth(bandwidth)
    n = len(smc["lam"])
    return {"lam": [2.0 * w] * n, "ki": [w * w] * n, "k": list(smc["k"]), "phi": list(smc["phi"])}


def rounded(x: npt.ArrayLike) -> tuple[float, ...]:
    """Per-joint values rounded to 6 significant digits (a readable config, the same physics)."""
    return tuple(float(f"{v:.6g}") for v in np.ravel(x))


def _list(x: np.ndarray) -> list[float]:
    return list(rounded(x))
