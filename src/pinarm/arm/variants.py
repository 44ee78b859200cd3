"""The model edits behind :class:`~pinarm.arm.Arm`'s variants for model mismatch.

:meth:`Arm.with_payload <pinarm.arm.Arm.with_payload>` and
:meth:`Arm.with_scaled_masses <pinarm.arm.Arm.with_scaled_masses>` call these functions and wrap
the edited model in a new ``Arm``. Each returns a new Pinocchio model and the matching
``link_masses`` table; the model it is given is left unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from pinarm._validate import number, per_joint
from pinarm.errors import ConfigurationError


def payload_mass(mass: float) -> float:
    """``mass`` [kg] as a float, refused unless finite and ≥ 0."""
    mass = number(mass, "payload mass", "kg")
    if not np.isfinite(mass) or mass < 0:
        raise ConfigurationError(f"payload mass must be a finite number >= 0 kg, got {mass}")
    return mass


def add_payload(
    model: pin.Model, link_masses: Mapping[str, float], frame_id: int, mass: float
) -> tuple[pin.Model, dict[str, float]]:
    """A copy of ``model`` carrying a point mass at the origin of frame ``frame_id``.

    Args:
        model: the arm's model.
        link_masses: the arm's link masses [kg], by link name.
        frame_id: the index of the frame in ``model.frames``.
        mass: the payload [kg], checked by :func:`payload_mass`.

    Returns:
        The new model, and ``link_masses`` with ``mass`` added to the entry
        ``"payload at FRAME"``.
    """
    model = pin.Model(model)
    frame = model.frames[frame_id]
    payload = pin.Inertia(mass, np.array(frame.placement.translation), np.zeros((3, 3)))
    model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + payload
    key = f"payload at {frame.name}"
    return model, {**link_masses, key: link_masses.get(key, 0.0) + mass}


def scale_masses(
    model: pin.Model,
    link_masses: Mapping[str, float],
    frame_ids: Mapping[str, int],
    scale: float | Sequence[float] | np.ndarray,
) -> tuple[pin.Model, dict[str, float]]:
    """A copy of ``model`` whose moving bodies' masses and inertias are multiplied by ``scale``.

    Args:
        model: the arm's model.
        link_masses: the arm's link masses [kg], by link name; a link fixed to the world (or not
            a frame of the model) keeps its mass.
        frame_ids: the index of each frame in ``model.frames``, by name.
        scale: one factor for every body, or one per joint (shape (njoints,)), each ≥ 0.

    Returns:
        The new model and the scaled ``link_masses``.
    """
    factors = per_joint(scale, model.njoints - 1, "scale")
    model = pin.Model(model)
    for i, s in enumerate(factors, start=1):
        inertia = model.inertias[i]
        model.inertias[i] = pin.Inertia(
            inertia.mass * s, np.array(inertia.lever), np.array(inertia.inertia) * s
        )
    masses = {}
    for link, m in link_masses.items():
        joint = model.frames[frame_ids[link]].parentJoint if link in frame_ids else 0
        masses[link] = m * float(factors[joint - 1]) if joint > 0 else m
    return model, masses
