"""What a check finds: :class:`Check` (one finding) and :class:`CheckReport` (all of them).

The JSON form is public interface (``pinarm check --json``)::

    {"arm": str, "file": str | null, "verdict": "pass" | "warn" | "fail",
     "checks": [{"check": str, "element": str | null, "status": "pass" | "warn" | "fail",
                 "value": float | null, "threshold": float | null, "message": str}]}

``element`` is the link or joint name exactly as the file writes it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

Status = Literal["pass", "warn", "fail"]
STATUSES: tuple[Status, ...] = ("pass", "warn", "fail")
"""From best to worst: a report's verdict is its worst status."""


@dataclass(frozen=True)
class Check:
    """One finding of :func:`pinarm.check.check_arm`.

    Attributes:
        check: the check's name, ``family.what`` (``"inertia.density"``).
        element: the link or joint it is about, exactly as the file names it, or ``None`` for
            the whole arm.
        status: ``"pass"``, ``"warn"`` or ``"fail"``.
        value: what was measured (in the unit the message gives), or ``None``.
        threshold: the limit it was compared with, or ``None``.
        message: one line: what was found and, for a warning or a failure, what is probably
            wrong and how to fix it.
    """

    check: str
    element: str | None
    status: Status
    value: float | None
    threshold: float | None
    message: str

    def as_json(self) -> dict[str, Any]:
        """The JSON object of this finding (a value that is not finite becomes ``null``)."""
        return {
            "check": self.check,
            "element": self.element,
            "status": self.status,
            "value": _number(self.value),
            "threshold": _number(self.threshold),
            "message": self.message,
        }


def _number(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def grade(value: float, warn: float, fail: float) -> Status:
    """``"fail"`` when ``value`` > ``fail``, ``"warn"`` when > ``warn``, else ``"pass"``
    (a NaN value fails: it is never below a limit)."""
    if not value <= fail:
        return "fail"
    return "warn" if value > warn else "pass"


@dataclass
class CheckReport:
    """Every finding of one run of :func:`pinarm.check.check_arm`.

    Attributes:
        arm: the arm's name.
        file: the URDF file, or ``None``.
        checks: the findings, in the order they were made.
        skipped: what could not run and why (one line each: a second engine not installed, …).
    """

    arm: str
    file: str | None
    checks: list[Check] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)

    @property
    def verdict(self) -> Status:
        """The worst status of any finding (``"pass"`` for none)."""
        return max((c.status for c in self.checks), key=STATUSES.index, default="pass")

    def failures(self) -> list[Check]:
        """The findings with status ``"fail"``."""
        return [c for c in self.checks if c.status == "fail"]

    def warnings(self) -> list[Check]:
        """The findings with status ``"warn"``."""
        return [c for c in self.checks if c.status == "warn"]

    def flagged(self) -> list[Check]:
        """The findings that are not ``"pass"``, failures first."""
        return self.failures() + self.warnings()

    def extend(self, checks: Iterable[Check]) -> None:
        """Add findings."""
        self.checks.extend(checks)

    def as_json(self) -> dict[str, Any]:
        """The report as the JSON object of ``pinarm check --json``."""
        return {
            "arm": self.arm,
            "file": self.file,
            "verdict": self.verdict,
            "checks": [c.as_json() for c in self.checks],
        }

    def table(self, *, all_checks: bool = False) -> str:
        """The report as a terminal table: the flagged findings (or every one), then a count."""
        rows: Sequence[Check] = self.checks if all_checks else self.flagged()
        lines = [f"pinarm check: {self.arm}" + (f" ({self.file})" if self.file else "")]
        if rows:
            width = max(len(c.check) for c in rows)
            where = max(len(c.element or "-") for c in rows)
            for c in rows:
                lines.append(
                    f"  {c.status.upper():4}  {c.check:{width}}  {c.element or '-':{where}}  "
                    f"{c.message}"
                )
        for line in self.skipped:
            lines.append(f"  SKIP  {line}")
        counts = {s: sum(c.status == s for c in self.checks) for s in STATUSES}
        lines.append(
            f"verdict: {self.verdict} ({counts['pass']} passed, {counts['warn']} warnings, "
            f"{counts['fail']} failures)"
        )
        return "\n".join(lines)
