"""The one naming of a run's table columns: ``SIGNAL_JOINT [UNIT]`` (``q_joint1 [rad]``), as
``pinarm simulate --csv/--parquet`` writes them and :func:`pinarm.identify` and
``pinarm excite`` read and write them."""

from __future__ import annotations

import re

TIME = "t [s]"
"""The time column [s]."""

_HEADER = re.compile(r"^\s*(?P<key>.*?)\s*(?:\[(?P<unit>[^\[\]]*)\])?\s*$")


def column(signal: str, joint: str, unit: str) -> str:
    """The column of ``signal`` (``q``, ``v``, ``a``, ``tau``, ``q_ref``, ...) at ``joint``:
    ``f"{signal}_{joint} [{unit}]"``."""
    return f"{signal}_{joint} [{unit}]"


def split_header(header: str) -> tuple[str, str | None]:
    """A column header as (key, unit): ``"q_joint1 [rad]"`` → ``("q_joint1", "rad")``; a header
    without ``[unit]`` has unit ``None``."""
    match = _HEADER.match(str(header))
    assert match is not None  # the pattern matches every string
    return match["key"], match["unit"]
