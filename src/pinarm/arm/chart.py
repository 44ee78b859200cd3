"""How an :class:`~pinarm.arm.Arm` addresses its Pinocchio model: joint coordinates and frames.

The joint-coordinate chart maps configurations (nq) ↔ joint coordinates (nv). A revolute or
prismatic joint has one configuration entry and one velocity entry; a continuous joint has two
configuration entries (cos θ, sin θ) and one velocity entry. These functions map between a
configuration ``q`` (nq,) and its joint coordinates, measured from the neutral pose (nv,), with
Pinocchio's ``integrate`` and ``difference``; for nq = nv they are the identity. They are what
:meth:`Arm.angles <pinarm.arm.Arm.angles>`, :meth:`~pinarm.arm.Arm.configuration`,
:meth:`~pinarm.arm.Arm.joint_error` and :meth:`~pinarm.arm.Arm.tangent_limits` do.
:func:`frame_index` and :func:`default_ee_frame` name the frames :meth:`~pinarm.arm.Arm.frame_id`
looks up.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin


def angles(model: pin.Model, q: npt.ArrayLike) -> np.ndarray:
    """Joint coordinates of a configuration ``q`` (nq,), measured from the neutral pose (nv,)."""
    q = np.asarray(q, dtype=np.float64)
    if model.nq == model.nv:
        return q.copy()
    return np.array(pin.difference(model, pin.neutral(model), q))


def trajectory_angles(model: pin.Model, rows: npt.ArrayLike) -> np.ndarray:
    """Joint coordinates of configurations (N, nq) → (N, nv), continuous joints unwrapped."""
    q = np.asarray(rows, dtype=np.float64)
    if model.nq == model.nv:
        return q.copy()
    out = np.array([angles(model, qi) for qi in q]).reshape(len(q), model.nv)
    for joint in model.joints[1:]:
        if joint.nq == 2 and joint.nv == 1:  # a continuous joint: (cos θ, sin θ) → θ
            out[:, joint.idx_v] = np.unwrap(out[:, joint.idx_v])
    return out


def configuration(model: pin.Model, coordinates: npt.ArrayLike) -> np.ndarray:
    """The configuration (nq,) of joint coordinates (nv,) measured from the neutral pose."""
    a = np.asarray(coordinates, dtype=np.float64)
    if model.nq == model.nv:
        return a.copy()
    return np.array(pin.integrate(model, pin.neutral(model), a))


def joint_error(model: pin.Model, q: npt.ArrayLike, q_d: npt.ArrayLike) -> np.ndarray:
    """e = q ⊖ q_d (nv,), or one row per row of ``q`` (N, nq) → (N, nv).

    ``q_d`` is a configuration (nq,) or joint coordinates (nv,), or a stack of either.
    """
    q = np.asarray(q, dtype=np.float64)
    q_d = np.asarray(q_d, dtype=np.float64)
    if model.nq == model.nv:
        return q - q_d
    if q.ndim == 2:
        rows = [joint_error(model, qi, qdi) for qi, qdi in zip(q, q_d, strict=True)]
        return np.array(rows).reshape(len(q), model.nv)
    if q_d.shape == (model.nv,):
        q_d = configuration(model, q_d)
    return np.array(pin.difference(model, q_d, q))


def joint_limits(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """The position limits in joint coordinates, (nv,) each; ±inf where a joint has none
    (continuous joints, and limits that read as none)."""
    lo = np.full(model.nv, -np.inf)
    hi = np.full(model.nv, np.inf)
    for joint in model.joints[1:]:
        if joint.nq == joint.nv:
            sl_q = slice(joint.idx_q, joint.idx_q + joint.nq)
            sl_v = slice(joint.idx_v, joint.idx_v + joint.nv)
            lo[sl_v] = model.lowerPositionLimit[sl_q]
            hi[sl_v] = model.upperPositionLimit[sl_q]
    return lo, hi


def tangent_limits(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """The joint limits clipped to [−π, π] in joint coordinates, (nv,) each; [−π, π] where a
    joint has no limits (continuous joints); the limits themselves where they lie wholly outside
    [−π, π] (a revolute joint limited to [4, 5] rad)."""
    jl, ju = joint_limits(model)
    lo, hi = np.maximum(jl, -np.pi), np.minimum(ju, np.pi)
    outside = lo > hi  # limits wholly outside [−π, π]: keep them as they are
    return np.where(outside, jl, lo), np.where(outside, ju, hi)


def frame_index(model: pin.Model) -> dict[str, int]:
    """Frame name to index; where a name repeats (a link and a joint), the first body frame wins."""
    index: dict[str, int] = {}
    bodies: set[str] = set()
    for i, frame in enumerate(model.frames):
        if frame.type == pin.FrameType.BODY and frame.name not in bodies:
            index[frame.name] = i
            bodies.add(frame.name)
        else:
            index.setdefault(frame.name, i)
    return index


def default_ee_frame(model: pin.Model) -> str:
    """The frame furthest down the last joint's chain: the last frame attached to the last joint."""
    last_joint = model.njoints - 1
    candidates = [f.name for f in model.frames if f.parentJoint == last_joint]
    return candidates[-1] if candidates else model.frames[len(model.frames) - 1].name
