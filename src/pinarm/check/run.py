""":func:`check_arm`: every check on one arm, into one :class:`~pinarm.check.result.CheckReport`."""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from typing import Any

from pinarm.arm import Arm, load_arm
from pinarm.check.actuation import actuation_checks
from pinarm.check.dynamics import State, dynamics_checks, sample_states
from pinarm.check.inertial import inertial_checks
from pinarm.check.result import Check, CheckReport
from pinarm.check.source import read_facts
from pinarm.check.structure import structure_checks
from pinarm.errors import ConfigurationError, PinarmError, URDFError

SAMPLES = 16
"""The default number of random states of the dynamics checks."""
ENGINES = ("mujoco",)
"""The second engines ``against`` accepts."""


def check_arm(
    arm: Arm | str | os.PathLike[str] | None,
    *,
    samples: int = SAMPLES,
    seed: int = 0,
    payload: float = 0.0,
    against: str | None = None,
    **load_options: Any,
) -> CheckReport:
    """Check an arm's model: structure, inertial plausibility, dynamics, actuation, and
    optionally a second engine.

    Args:
        arm: an :class:`~pinarm.Arm`, or what :func:`pinarm.load_arm` takes (a URDF file, a
            robot name, ``None`` for the paper's arm). A file that the strict loader refuses for
            a non-physical inertia is loaded again with ``strict=False`` and checked, the refusal
            reported as the failed check ``load.strict``.
        samples: the number of random states (within the limits) of the dynamics checks.
        seed: the seed of those states.
        payload: a point mass at the end effector for the actuation check [kg].
        against: ``"mujoco"`` to compare with MuJoCo's URDF compiler (``pip install
            'pinarm[mujoco]'``), or ``None``.
        **load_options: :func:`pinarm.load_arm`'s keywords (``package_dirs``, ``strict``,
            ``locked``, ``gravity``), when ``arm`` is not an :class:`~pinarm.Arm`.

    Returns:
        The :class:`~pinarm.check.result.CheckReport`.

    Raises:
        URDFError: the file cannot be loaded at all (a check needs a model).
        ConfigurationError: bad ``samples``, ``payload`` or ``against``.
    """
    samples, payload = _options(samples, payload, against)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigurationError(f"seed must be a whole number >= 0, got {seed!r}")
    loaded: list[Check] = []
    if not isinstance(arm, Arm):
        source, strict = arm, bool(load_options.pop("strict", True))
        arm, loaded = load_for_check(
            lambda s: load_arm(source, strict=s, **load_options), strict=strict
        )
    report = CheckReport(arm.name, str(arm.urdf_path) if arm.urdf_path else None, loaded)
    facts = read_facts(arm)
    if facts is None:
        report.skipped.append("structure and inertial checks: the arm has no URDF text")
    else:
        _guarded(report, "structure", lambda: structure_checks(facts))
        _guarded(report, "inertial", lambda: inertial_checks(facts))
    states: list[State] = []

    def sample() -> list[Check]:
        states.extend(sample_states(arm, samples, seed))
        return []

    _guarded(report, "states", sample)
    if states:
        _guarded(report, "dynamics", lambda: dynamics_checks(arm, states))
    _guarded(report, "actuation", lambda: actuation_checks(arm, samples, seed, payload))
    if against is not None and states:
        from pinarm.check.second_engine import mujoco_checks

        _guarded(report, "second engine", lambda: mujoco_checks(arm, states, report.skipped))
    return report


def _options(samples: Any, payload: Any, against: Any) -> tuple[int, float]:
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= 100_000:
        raise ConfigurationError(
            f"samples must be a whole number from 1 to 100000, got {samples!r}"
        )
    try:
        mass = float(payload)
    except (TypeError, ValueError):
        mass = float("nan")
    if not 0 <= mass < 1e6:
        raise ConfigurationError(f"payload must be a mass >= 0 kg, got {payload!r}")
    if against is not None and against not in ENGINES:
        raise ConfigurationError(
            f"against: unknown engine {against!r}; the second engines are: {', '.join(ENGINES)}"
        )
    return samples, mass


def _guarded(report: CheckReport, what: str, run: Callable[[], list[Check]]) -> None:
    """Run one family of checks; an error in it is reported as a failed check, the rest run."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            report.extend(run())
    except PinarmError as err:
        report.checks.append(
            Check(
                f"{what.replace(' ', '_')}.error",
                None,
                "fail",
                None,
                None,
                f"{what} checks stopped: {err}",
            )
        )
    except Exception as err:  # Pinocchio's RuntimeError, numpy's LinAlgError on NaN, ...
        report.checks.append(
            Check(
                f"{what.replace(' ', '_')}.error",
                None,
                "fail",
                None,
                None,
                f"{what} checks stopped: {type(err).__name__}: {err}; the model's numbers are "
                "not usable (NaN, overflow)",
            )
        )


def load_for_check(load: Callable[[bool], Arm], strict: bool = True) -> tuple[Arm, list[Check]]:
    """Load an arm for checking with ``load(strict)``: what the strict loader refuses is loaded
    again with ``strict=False``, the refusal reported as a failed ``load.strict`` check, and the
    loader's warnings become ``load.warning`` findings."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            arm = load(strict)
            refused = None
        except URDFError as err:
            if not strict:
                raise
            refused = err
            try:
                arm = load(False)
            except PinarmError:
                raise err from None
    found = []
    if refused is not None:
        found.append(
            Check(
                "load.strict",
                _element(refused),
                "fail",
                None,
                None,
                f"the strict loader refuses the file: {refused.problem}",
            )
        )
    for w in caught:
        text = " ".join(str(w.message).split())
        if "strict=False" in text or "loaded as written" in text:
            continue  # the non-strict reload repeats the refusal above
        found.append(Check("load.warning", None, "warn", None, None, text))
    return arm, found


def _element(err: URDFError) -> str | None:
    where = getattr(err, "element", None) or ""
    name = str(where).split("'")
    return name[1] if len(name) >= 3 else None
