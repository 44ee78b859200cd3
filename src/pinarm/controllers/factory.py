"""The one controller factory: the kinds ``pinarm`` names, their classes, labels and default gains.

A kind's gains are its class's ``GAINS`` (:func:`gain_specs`); the CLI's gain flags
(:func:`gain_flags`) and the sweep read them from here.
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers import gains as rules
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.integral_smc import IntegralSMC
from pinarm.controllers.interface import Controller
from pinarm.controllers.model_based import ModelBasedController
from pinarm.controllers.pid import PID
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.controllers.spec import GainSpec
from pinarm.controllers.super_twisting import SuperTwistingSMC
from pinarm.controllers.zero import ZeroTorque
from pinarm.errors import ConfigurationError

CLASSES: dict[str, type[Controller]] = {
    "pid": PID,
    "smc": SlidingMode,
    "ctc": ComputedTorquePD,
    "none": ZeroTorque,
    "super-twisting": SuperTwistingSMC,
    "integral-smc": IntegralSMC,
}
"""The class of every controller kind."""

KINDS = tuple(CLASSES)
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


def gain_specs(kind: str) -> tuple[GainSpec, ...]:
    """The gains of a controller kind: its class's ``GAINS``."""
    return CLASSES[check_kind(kind)].GAINS


def options(kind: str) -> tuple[str, ...]:
    """The keyword arguments of a kind's constructor that are not gains (``switching``, …)."""
    cls = CLASSES[check_kind(kind)]
    names = {spec.name for spec in cls.GAINS} | {"self", "model_arm"}
    return tuple(p for p in inspect.signature(cls.__init__).parameters if p not in names)


def gain_flags() -> tuple[str, ...]:
    """Every gain name of every kind, once, in the kinds' order (the CLI's ``--kp`` …)."""
    names = [spec.name for kind in KINDS for spec in gain_specs(kind)]
    return tuple(dict.fromkeys(names))


def gain_help(name: str) -> str:
    """What the gain ``name`` is for the kinds that have it, kinds that share a meaning together:
    ``"PID: proportional gain [N·m/rad]; CTC-PD: proportional gain K_p [1/s²]"``."""
    meanings: dict[tuple[str, str], list[str]] = {}
    for kind in KINDS:
        for spec in gain_specs(kind):
            if spec.name == name:
                meanings.setdefault((spec.label, spec.unit), []).append(LABELS[kind])
    return "; ".join(
        f"{' / '.join(kinds)}: {label} [{unit}]" for (label, unit), kinds in meanings.items()
    )


def make_controller(kind: str, model_arm: Arm, **gains: Any) -> Controller:
    """A controller of ``kind`` with the given gains (``model_arm`` is the model of the
    model-based kinds).

    Args:
        kind: one of :data:`KINDS`.
        model_arm: the arm the model-based controllers believe in.
        gains: the kind's gains (:func:`gain_specs`) and options (:func:`options`, e.g.
            ``switching``) by name.

    Raises:
        ConfigurationError: a name that is neither a gain nor an option of the kind.
    """
    cls = CLASSES[check_kind(kind)]
    known = (*(spec.name for spec in cls.GAINS), *options(kind))
    unknown = sorted(set(gains) - set(known))
    if unknown:
        raise ConfigurationError(
            f"controller {kind}: no gain or option {', '.join(map(repr, unknown))}; it takes "
            f"{', '.join(known) or 'none'}"
        )
    if issubclass(cls, ModelBasedController):
        return cls(model_arm, **gains)
    return cls(**gains)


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
