r"""The rules that choose the gains (the paper gives none), from :class:`DesignSettings`.

Each rule is computed once, by name, in :mod:`pinarm.controllers.gains` (the PID's
:func:`~pinarm.controllers.gains.pid_triple_pole`, the SMC's
:func:`~pinarm.controllers.gains.smc_robust`, the computed-torque PD's
:func:`~pinarm.controllers.gains.ctc_critical`, maxima over
:func:`~pinarm.controllers.gains.workspace_poses`); this module feeds them the study's settings,
adds the fairness torque limit and combines the result with the gains a config sets
(:func:`gains_used`).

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

**Torque limit** (fairness experiment, this module's own rule): ``torque_factor`` times the largest gravity torque
:math:`\max_q |g_i(q)|`, the usual actuator sizing with a margin above the static load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.study.config import DesignSettings, PoseSettings, StudyConfig
from pinarm.study.config.fields import Vec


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


def design_gains(
    arm: Arm, design: DesignSettings, poses: PoseSettings, control_period: float
) -> GainDesign:
    """Apply the design rules to an arm, with maxima over
    :func:`pinarm.controllers.gains.workspace_poses` (for the paper's arm, whose joints are limited
    to ±π, a 73 × 73 grid over [−π, π]²).

    Args:
        arm: the nominal arm (the controllers' model).
        design: the rules' inputs.
        poses: the pick-and-place poses (for the largest step).
        control_period: the controller's period T_c [s].
    """
    workspace = rules.workspace_poses(arm)
    spec = rules.DesignSpec(
        reaching_time=design.reaching_time,
        payload_bound=design.payload_bound,
        disturbance_bound=design.disturbance_bound,
        layer_rate=design.layer_rate,
    )
    w = design.bandwidth
    inertia = rules.largest_inertia(arm, workspace)
    uncertainty, max_gravity = rules.smc_uncertainty(arm, spec, workspace)
    steps = np.abs(np.subtract(poses.pick, poses.rest))
    steps = np.maximum(steps, np.abs(np.subtract(poses.place, poses.pick)))
    smc = rules.smc_robust(
        arm,
        w,
        largest_step=steps,
        control_period=control_period,
        spec=spec,
        uncertainty=uncertainty,
    )
    return GainDesign(
        inertia=rules.rounded(inertia),
        max_gravity=rules.rounded(max_gravity),
        uncertainty=rules.rounded(uncertainty),
        margin=rules.rounded(
            rules.reaching_margin(np.full(arm.nv, w), steps, design.reaching_time)
        ),
        largest_step=rules.rounded(steps),
        control_period=float(control_period),
        pid=_vecs(rules.pid_triple_pole(arm, w, inertia=inertia)),
        smc=_vecs(smc),
        ctc=_vecs(rules.ctc_critical(arm, w)),
        torque_limit=rules.rounded(design.torque_factor * max_gravity),
    )


def _vecs(gains: rules.Gains) -> dict[str, Vec]:
    return {key: tuple(values) for key, values in gains.items()}


@dataclass(frozen=True)
class StudyGains:
    """The gains a study runs with: the config's where it sets one, the design rules' elsewhere.

    Attributes:
        pid: kp [N·m/rad], ki [N·m/(rad·s)], kd [N·m·s/rad].
        smc: lam [1/s], k [rad/s²], phi [rad/s].
        ctc: kp [1/s²], kd [1/s].
        torque_limit: the fairness experiment's |τ| bound [N·m].
        set_by_config: the gains the config sets, as ``"section.key"`` (e.g. ``"pid.kp"``); the
            others are the rules'.
    """

    pid: dict[str, Vec]
    smc: dict[str, Vec]
    ctc: dict[str, Vec]
    torque_limit: Vec
    set_by_config: tuple[str, ...]

    def of(self, kind: str) -> dict[str, Vec]:
        """The gains of a controller kind (``"pid"``, ``"smc"``, ``"ctc"``; ``{}`` for others)."""
        return dict({"pid": self.pid, "smc": self.smc, "ctc": self.ctc}.get(kind, {}))


def gains_used(config: StudyConfig, design: GainDesign) -> StudyGains:
    """The gains of a run: each gain the config sets, else the one in ``design``."""
    rule: dict[str, dict[str, Vec]] = {
        "pid": design.pid,
        "smc": design.smc,
        "ctc": design.ctc,
        "fairness": {"torque_limit": design.torque_limit},
    }
    used: dict[str, dict[str, Vec]] = {}
    explicit: list[str] = []
    for section, keys in rule.items():
        used[section] = {}
        for key, value in keys.items():
            given = getattr(getattr(config, section), key)
            used[section][key] = value if given is None else given
            if given is not None:
                explicit.append(f"{section}.{key}")
    return StudyGains(
        pid=used["pid"],
        smc=used["smc"],
        ctc=used["ctc"],
        torque_limit=used["fairness"]["torque_limit"],
        set_by_config=tuple(explicit),
    )
