"""Validated frozen dataclasses: the checks every settings section shares."""

from __future__ import annotations

import math

from pinarm.errors import ConfigurationError

NJOINTS = 2
"""The paper's arm has two joints; every per-joint setting has this many entries."""

Vec = tuple[float, ...]
"""A per-joint setting: (joint 1, joint 2)."""


class Checked:
    """Mixin: typed, validated fields for frozen dataclasses (lists become tuples of floats)."""

    def _set(self, name: str, value: object) -> None:
        object.__setattr__(self, name, value)

    def _number(self, name: str, *, positive: bool = False, minimum: float | None = None) -> None:
        x = _as_float(getattr(self, name), name)
        if positive and not x > 0:
            raise ConfigurationError(f"{name}: must be > 0, got {x:g}")
        if minimum is not None and x < minimum:
            raise ConfigurationError(f"{name}: must be >= {minimum:g}, got {x:g}")
        self._set(name, x)

    def _flag(self, name: str) -> None:
        value = getattr(self, name)
        if not isinstance(value, bool):
            raise ConfigurationError(f"{name}: expected true or false, got {value!r}")

    def _optional(self, name: str) -> None:
        if getattr(self, name) is not None:
            self._number(name, positive=True)

    def _vector(
        self,
        name: str,
        *,
        minimum: float | None = None,
        positive: bool = False,
        broadcast: bool = False,
        optional: bool = False,
    ) -> None:
        value = getattr(self, name)
        if optional and value is None:
            return  # left to the design rules
        if broadcast and isinstance(value, (int, float)) and not isinstance(value, bool):
            value = (value,) * NJOINTS  # one number for every joint
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
            raise ConfigurationError(
                f"{name}: expected a list of {NJOINTS} numbers (one per joint), got {value!r}"
            )
        if len(value) != NJOINTS:
            raise ConfigurationError(
                f"{name}: expected {NJOINTS} numbers (one per joint), got {len(value)}"
            )
        xs = tuple(_as_float(x, name) for x in value)
        if positive and any(not x > 0 for x in xs):
            raise ConfigurationError(f"{name}: every entry must be > 0, got {list(xs)}")
        if minimum is not None and any(x < minimum for x in xs):
            raise ConfigurationError(f"{name}: every entry must be >= {minimum:g}, got {list(xs)}")
        self._set(name, xs)

    def _multiple(self, name: str, base: str) -> None:
        """Check that ``name`` is a whole multiple (≥ 1) of ``base`` (both already numbers)."""
        value, unit = getattr(self, name), getattr(self, base)
        ratio = value / unit
        if not ratio < 2.0**53:  # round() would overflow
            raise ConfigurationError(
                f"{name}: {value:g} s is {ratio:.3g} times {base} = {unit:g} s; give a shorter period"
            )
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * max(ratio, 1.0):
            raise ConfigurationError(
                f"{name}: must be a whole multiple of {base} = {unit:g} s, got {value:g} s "
                f"(= {ratio:.6g} {base})"
            )

    def _choice(self, name: str, options: tuple[str, ...]) -> None:
        value = getattr(self, name)
        if value not in options:
            raise ConfigurationError(
                f"{name}: expected one of {', '.join(map(repr, options))}, got {value!r}"
            )


def _as_float(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigurationError(f"{name}: expected a number, got {value!r}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise ConfigurationError(f"{name}: must be a finite number, got {value!s:.30}")
    if abs(x) > MAX_NUMBER:
        raise ConfigurationError(
            f"{name}: {x:g} is beyond ±{MAX_NUMBER:g}, the largest magnitude a setting may have"
        )
    return x


MAX_NUMBER = 1e12
"""The largest magnitude of a number in the study's settings: far beyond any gain, angle or time
the study uses, and small enough that its arithmetic and plots stay finite."""
