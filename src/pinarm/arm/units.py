"""The units of each joint's position, velocity and effort, from its type.

A revolute or continuous joint moves by an angle [rad] under a torque [N·m]; a prismatic joint by
a displacement [m] under a force [N]. :func:`joint_kinds` reads each velocity entry's kind from a
Pinocchio model; :func:`units` gives the unit of a quantity per entry.
"""

from __future__ import annotations

from collections.abc import Sequence

import pinocchio as pin

UNITS: dict[str, dict[str, str]] = {
    "rotation": {
        "position": "rad",
        "velocity": "rad/s",
        "acceleration": "rad/s²",
        "effort": "N·m",
    },
    "translation": {"position": "m", "velocity": "m/s", "acceleration": "m/s²", "effort": "N"},
}
"""The unit of each quantity, for a rotating (revolute, continuous) and a sliding joint."""

STANDARD_GRAVITY = 9.81
"""The gravity an arm is loaded with unless told otherwise [m/s²] (:func:`pinarm.load_arm`'s
default; the paper's 9.8 is :data:`pinarm.analytic.PAPER`'s ``g``, the study's default)."""


PRISMATIC = frozenset({"JointModelPX", "JointModelPY", "JointModelPZ"})


def joint_kinds(model: pin.Model) -> tuple[str, ...]:
    """``"rotation"`` or ``"translation"`` for each velocity entry of ``model``, shape (nv,)."""
    kinds: list[str] = []
    for joint in model.joints[1:]:
        name = str(joint.shortname())
        kind = "translation" if name in PRISMATIC or "Prismatic" in name else "rotation"
        kinds.extend([kind] * joint.nv)
    return tuple(kinds)


def units(kinds: Sequence[str], quantity: str) -> tuple[str, ...]:
    """The unit of ``quantity`` (``"position"``, ``"velocity"``, ``"acceleration"``,
    ``"effort"``) for each entry of ``kinds``."""
    return tuple(UNITS[k][quantity] for k in kinds)


def common(values: Sequence[str]) -> str:
    """The one unit shared by every joint, or ``"a or b"`` when they differ (for one label)."""
    distinct = list(dict.fromkeys(values))
    return " or ".join(distinct) if distinct else ""
