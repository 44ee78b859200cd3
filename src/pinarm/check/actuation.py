"""Actuation: the gravity torque over the workspace (and with a payload) against each effort limit."""

from __future__ import annotations

import math

import numpy as np

from pinarm.arm import Arm
from pinarm.check.result import Check, grade

EFFORT_SHARE = (0.8, 1.0)
"""The largest gravity torque as a share of the effort limit (warn, fail): above 1 the joint
cannot hold the arm still."""
POSES_PER_SAMPLE = 8
"""Gravity is cheap: the workspace is sampled this many times more densely than the dynamics."""


def actuation_checks(arm: Arm, samples: int, seed: int, payload: float = 0.0) -> list[Check]:
    """One finding per joint: max |g_i(q)| over random poses within the limits, against its
    effort limit (with ``payload`` [kg] at the end effector)."""
    loaded = arm.with_payload(payload) if payload > 0 else arm
    rng = np.random.default_rng(seed + 1)
    poses = [arm.neutral()] + [
        arm.random_configuration(rng) for _ in range(max(1, samples) * POSES_PER_SAMPLE)
    ]
    torques = np.abs(np.array([loaded.gravity(q) for q in poses]))
    worst = torques.argmax(axis=0)
    limit = arm.effort_limit
    carried = f" carrying {payload:g} kg at {arm.ee_frame}" if payload > 0 else ""
    out = []
    for i, name in enumerate(arm.joint_names):
        unit = arm.effort_units[i]
        peak = float(torques[worst[i], i])
        if not (math.isfinite(limit[i]) and limit[i] > 0):
            out.append(
                Check(
                    "actuation.gravity",
                    name,
                    "pass",
                    peak,
                    None,
                    f"gravity needs up to {peak:.4g} {unit}{carried}; no effort limit to compare",
                )
            )
            continue
        share = peak / float(limit[i])
        status = grade(share, *EFFORT_SHARE)
        message = (
            f"gravity needs up to {peak:.4g} {unit}{carried}, {share:.0%} of its effort limit "
            f"{limit[i]:.4g} {unit}"
        )
        if status != "pass":
            q = np.round(arm.angles(poses[worst[i]]), 3).tolist()
            message += (
                f" (at q = {q}): the joint cannot hold the arm"
                if status == "fail"
                else f" (at q = {q}): little is left to move the arm"
            ) + "; check the effort limit's units and the masses it carries"
        out.append(
            Check(
                "actuation.gravity",
                name,
                status,
                share,
                EFFORT_SHARE[1] if status == "fail" else EFFORT_SHARE[0],
                message,
            )
        )
    return out
