"""The one controller factory: the kinds ``pinarm`` names, their labels, and their default gains."""

from __future__ import annotations

from typing import Any

import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.controllers.base import Controller
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.integral_smc import IntegralSMC
from pinarm.controllers.pid import PID
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.controllers.super_twisting import SuperTwistingSMC
from pinarm.controllers.zero import ZeroTorque
from pinarm.errors import ConfigurationError

KINDS = ("pid", "smc", "ctc", "none", "super-twisting", "integral-smc")
"""The controller kinds, as ``pinarm simulate --controller`` and the study name them."""

LABELS = {
    "pid": "PID",
    "smc": "SMC",
    "ctc": "CTC-PD",
    "none": "zero torque",
    "super-twisting": "super-twisting SMC",
    "integral-smc": "integral SMC",
}
"""How each kind is named in tables, legends and pages."""


def check_kind(kind: str) -> str:
    """``kind`` if it is one of :data:`KINDS`, else a :class:`ConfigurationError` listing them."""
    if kind not in KINDS:
        raise ConfigurationError(f"controller: expected one of {', '.join(KINDS)}, got {kind!r}")
    return kind


def label(kind: str, switching: str | None = None) -> str:
    """A controller's display name: ``"PID"``, or ``"SMC (sat)"`` with a switching function."""
    name = LABELS[check_kind(kind)]
    return f"{name} ({switching})" if switching else name


def kind_of(name: str) -> str | None:
    """The kind of a controller by its display name (``"SMC (sat)"`` → ``"smc"``, the inverse of
    :func:`label`), or ``None`` for a name that is no kind's."""
    base = name.split(" (", 1)[0]
    return next((kind for kind, text in LABELS.items() if text == base), None)


def make_controller(kind: str, model_arm: Arm, **gains: Any) -> Controller:
    """A controller of ``kind`` with the given gains (``model_arm`` is the model of SMC and CTC).

    Args:
        kind: one of :data:`KINDS`.
        model_arm: the arm the model-based controllers believe in.
        gains: the controller's keyword arguments (``kp``, ``ki``, ``kd`` for the PID; ``lam``,
            ``k``, ``phi``, ``switching`` for the SMC; ``kp``, ``kd`` for CTC; none for ``"none"``;
            ``lam``, ``k1``, ``k2`` for the super-twisting SMC; ``lam``, ``ki``, ``k``, ``phi``,
            ``switching`` for the integral SMC).
    """
    check_kind(kind)
    if kind == "pid":
        return PID(**gains)
    if kind == "smc":
        return SlidingMode(model_arm, **gains)
    if kind == "ctc":
        return ComputedTorquePD(model_arm, **gains)
    if kind == "super-twisting":
        return SuperTwistingSMC(model_arm, **gains)
    if kind == "integral-smc":
        return IntegralSMC(model_arm, **gains)
    return ZeroTorque(**gains)


def default_gains(
    arm: Arm,
    kind: str,
    bandwidth: float = rules.DEFAULT_BANDWIDTH,
    *,
    rule: str = "design",
    largest_step: npt.ArrayLike | None = None,
    control_period: float | None = None,
    spec: rules.DesignSpec = rules.DesignSpec(),  # noqa: B008 (frozen)
) -> dict[str, Any]:
    """The gains of a controller kind for ``arm`` by a named rule of :mod:`pinarm.controllers.gains`.

    Args:
        arm: the arm the gains are for (the controller's model).
        kind: one of :data:`KINDS`.
        bandwidth: ω [rad/s], > 0.
        rule: ``"design"`` (the study's rules) or ``"bandwidth"`` (the SMC without model or task).
        largest_step: the task's largest step per joint [rad] (the design rule's SMC needs it).
        control_period: the controller's period [s] (the design rule's SMC needs it).
        spec: the design rule's bounds for the SMC.

    Returns:
        The controller's keyword arguments, one value per joint.
    """
    check_kind(kind)
    if rule not in rules.RULES:
        raise ConfigurationError(
            f"gain rule: expected one of {', '.join(rules.RULES)}, got {rule!r}"
        )
    if kind == "pid":
        return rules.pid_triple_pole(arm, bandwidth)
    if kind == "ctc":
        return rules.ctc_critical(arm, bandwidth)
    if kind == "none":
        return {}
    if rule == "bandwidth":
        smc = rules.smc_bandwidth(arm, bandwidth)
    elif largest_step is None or control_period is None:
        raise ConfigurationError(
            "the design rule of the SMC needs the task's largest step and the control period"
        )
    else:
        smc = rules.smc_robust(
            arm, bandwidth, largest_step=largest_step, control_period=control_period, spec=spec
        )
    if kind == "super-twisting":
        return rules.super_twisting_levant(smc, bandwidth)
    if kind == "integral-smc":
        return rules.integral_smc_critical(smc, bandwidth)
    return smc
