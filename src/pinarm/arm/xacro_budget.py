"""The limits of a safe xacro expansion (:class:`XacroLimits`, adjustable through
``pinarm.arm.xacro_limits``) and what one expansion has spent (:class:`Budget`)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, TypeAlias

from pinarm.errors import XacroLimitError


@dataclass
class XacroLimits:
    """The limits of a safe xacro expansion (adjust ``pinarm.arm.xacro_limits``'s attributes).

    Attributes:
        max_seconds: the longest expansion [s].
        max_bytes: the largest expanded document [bytes of text, elements and attributes].
        max_depth: the deepest nesting of macro calls, includes and property look-ups.
        max_files: the most files (includes and YAML) read.
        max_items: the longest list, string, range or YAML document an expression makes.
        max_int_bits: the largest integer an expression makes [bits].
        max_yaml_values: the most values a YAML file read by ``load_yaml`` holds (an alias
            counts each time it is used, so a "billion laughs" file stops at once).
    """

    max_seconds: float = 5.0
    max_bytes: int = 32 * 2**20
    max_depth: int = 64
    max_files: int = 500
    max_items: int = 1_000_000
    max_int_bits: int = 4096
    max_yaml_values: int = 100_000


xacro_limits = XacroLimits()
"""The limits in force."""


class Budget:
    """What one expansion has spent: time, output size, depth and files (checked on each step)."""

    def __init__(self, path: str, limits: XacroLimits | None = None) -> None:
        self.path = path
        self.limits = limits if limits is not None else xacro_limits
        self.deadline = time.monotonic() + self.limits.max_seconds
        self.size = 0
        self.depth = 0
        self.files = 0
        self.steps = 0

    def step(self, n: int = 1) -> None:
        """Count ``n`` steps of work; past the deadline, a :class:`XacroLimitError`."""
        self.steps += n
        if self.steps & 255 == 0 and time.monotonic() > self.deadline:
            self.fail("max_seconds", f"took longer than {self.limits.max_seconds:g} s")

    def grow(self, n: int) -> None:
        """Count ``n`` bytes of output."""
        self.size += n
        self.step()
        if self.size > self.limits.max_bytes:
            self.fail("max_bytes", f"expands to more than {self.limits.max_bytes} bytes")

    def enter(self, what: str) -> None:
        """One level deeper (a macro call, an include, a property look-up)."""
        self.depth += 1
        if self.depth > self.limits.max_depth:
            self.fail("max_depth", f"nests deeper than {self.limits.max_depth} levels ({what})")

    def leave(self) -> None:
        self.depth -= 1

    def items(self, n: int, what: str) -> None:
        """A value of ``n`` items (characters, elements) is about to be made."""
        self.step()
        if n > self.limits.max_items:
            self.fail(
                "max_items", f"{what} would have {n} items, more than {self.limits.max_items}"
            )

    def bits(self, n: int, what: str) -> None:
        if n > self.limits.max_int_bits:
            self.fail(
                "max_int_bits", f"{what} would have {n} bits, more than {self.limits.max_int_bits}"
            )

    def fail(self, limit: str, problem: str) -> None:
        raise XacroLimitError(
            self.path,
            f"the xacro {problem}: refused (pinarm.arm.xacro_limits.{limit}; raise it only for a "
            "file you trust, or load it with trust_xacro=True)",
            limit=limit,
        )


Value: TypeAlias = Any
"""A value of a xacro expression: an int, float, str, bool or ``None``; a list, tuple, dict or
:class:`NameSpace` of values; a ``slice`` or ``range``; a callable
(:class:`~pinarm.arm.xacro_functions.Function`, :class:`~pinarm.arm.xacro_eval.Method`); or what a
YAML file holds. The evaluator applies Python's own operators to these and lets Python refuse a
wrong mix at run time (``"a" - 1``), so no static type narrower than this can be written for them:
this alias is the one place that says so."""


class NameSpace(dict[str, Value]):
    """A dict whose keys are reachable as attributes in an expression (``math.pi``, ``ns.x``,
    a YAML mapping's ``cfg.link.mass``)."""
