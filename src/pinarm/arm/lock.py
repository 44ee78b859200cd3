"""Locking joints: an arm reduced to the joints that move (Pinocchio's ``buildReducedModel``).

``load_arm(..., locked={"panda_finger_joint1": 0.02, ...})`` or ``locked=["panda_finger_joint1"]``
(at the neutral position) welds each named joint at its value: its child links ride on the parent
as one rigid body, so "Panda without its gripper" is one argument.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from pinarm.errors import ConfigurationError

Locked = Mapping[str, float | None] | Sequence[str]
"""Joints to lock: names (at their neutral position) or names → position [rad or m]."""


def locked_positions(locked: Locked | None) -> dict[str, float | None]:
    """``locked`` as a dict name → position (``None``: the neutral position)."""
    if locked is None:
        return {}
    if isinstance(locked, str):
        locked = [locked]
    if isinstance(locked, Mapping):
        items = dict(locked)
    elif isinstance(locked, (list, tuple, set, frozenset)):
        items = dict.fromkeys(locked)
    else:
        raise ConfigurationError(
            "locked: expected joint names or a mapping {name: position}, "
            f"got {type(locked).__name__}"
        )
    out: dict[str, float | None] = {}
    for name, value in items.items():
        if not isinstance(name, str):
            raise ConfigurationError(f"locked: expected joint names, got {name!r}")
        if value is not None:
            try:
                value = float(value)
            except (TypeError, ValueError) as err:
                raise ConfigurationError(
                    f"locked: joint {name!r}: expected a position [rad or m], got {value!r}"
                ) from err
            if not np.isfinite(value):
                raise ConfigurationError(f"locked: joint {name!r}: the position must be finite")
        out[name] = value
    return out


def reduce(
    model: pin.Model, locked: dict[str, float | None]
) -> tuple[pin.Model, list[int], np.ndarray]:
    """The model with the ``locked`` joints welded at their positions, the locked joints' ids
    and the full configuration they are welded at.

    Raises:
        ConfigurationError: a name that is no moving joint of the model, a joint with more than
            one coordinate, every joint locked, or a position outside the joint's limits.
    """
    names = list(model.names[1:])
    q_ref = pin.neutral(model)
    ids: list[int] = []
    for name, value in locked.items():
        if name not in names:
            raise ConfigurationError(
                f"locked: {name!r} is not a moving joint of the arm; its joints are: "
                f"{', '.join(names)}"
            )
        jid = model.getJointId(name)
        joint = model.joints[jid]
        if value is not None:
            if joint.nv != 1:
                raise ConfigurationError(f"locked: joint {name!r} has {joint.nv} coordinates")
            lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
            if joint.nq == 1 and not lo <= value <= hi:
                raise ConfigurationError(
                    f"locked: joint {name!r} at {value:g} is outside its limits [{lo:g}, {hi:g}]"
                )
            if joint.nq == 2:  # a continuous joint: (cos θ, sin θ)
                q_ref[joint.idx_q : joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                q_ref[joint.idx_q] = value
        ids.append(jid)
    if len(set(ids)) == len(names):
        raise ConfigurationError("locked: every joint is locked; leave at least one free")
    return pin.buildReducedModel(model, ids, q_ref), ids, q_ref


def welded_at(model: pin.Model, ids: Sequence[int], q: np.ndarray) -> dict[str, float]:
    """Each locked joint of ``model`` (by id, as :func:`reduce` returns them) → the position it is
    welded at in the configuration ``q`` [rad or m; a continuous joint's angle]."""
    out: dict[str, float] = {}
    for jid in ids:
        joint = model.joints[jid]
        x = q[joint.idx_q : joint.idx_q + joint.nq]
        out[str(model.names[jid])] = float(np.arctan2(x[1], x[0]) if joint.nq == 2 else x[0])
    return out
