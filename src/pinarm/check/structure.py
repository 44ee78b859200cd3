"""Structure: joint limits, velocity and effort limits, joint axes, mimic ranges (from the file)."""

from __future__ import annotations

import math

import numpy as np

from pinarm.check.result import Check
from pinarm.check.source import MOVABLE, Facts, JointFacts

AXIS_TOL = 1e-3
"""How far from 1 a joint axis's length may be (Pinocchio normalizes it silently)."""
MIMIC_TOL = 1e-6
"""[rad or m]: how far a mimic follower may leave its own limits over its leader's range."""


def structure_checks(facts: Facts) -> list[Check]:
    """Every structure check on every movable joint of the file."""
    out: list[Check] = []
    moving = [j for j in facts.joints.values() if j.kind in MOVABLE]
    limited = [j for j in moving if j.limit is not None]
    all_zero = {
        k: bool(limited) and all(not (j.limit[k] > 0) for j in limited if j.limit is not None)
        for k in (2, 3)
    }
    for j in moving:
        out.append(_range(j))
        out.extend(_rates(j, all_zero))
        out.append(_axis(j))
        if j.mimic is not None:
            out.append(_mimic(j, facts))
    return out


def _range(j: JointFacts) -> Check:
    name = "joint.limits"
    if j.kind == "continuous":
        return Check(name, j.name, "pass", None, None, "continuous joint: no position limits")
    if j.limit is None:
        return Check(
            name,
            j.name,
            "fail",
            None,
            None,
            f"the {j.kind} joint has no <limit>: give it lower and upper limits, or make it "
            "continuous if it turns without end",
        )
    lower, upper = j.limit[0], j.limit[1]
    if math.isnan(lower) or math.isnan(upper):
        lower = 0.0 if math.isnan(lower) else lower
        upper = 0.0 if math.isnan(upper) else upper
    width = upper - lower
    unit = "m" if j.kind == "prismatic" else "rad"
    if width < 0:
        return Check(
            name,
            j.name,
            "warn",
            width,
            0.0,
            f"the limits are inverted (lower {lower:g} > upper {upper:g} {unit}): pinarm, like "
            "pybullet, reads them as no limit; if the joint has a range, swap lower and upper",
        )
    if width == 0:
        return Check(
            name,
            j.name,
            "warn",
            width,
            0.0,
            f"the limits have zero width (lower = upper = {lower:g} {unit}): the joint cannot "
            "move; give its real range, or make it fixed",
        )
    return Check(name, j.name, "pass", width, 0.0, f"range {width:.4g} {unit}")


def _rates(j: JointFacts, all_zero: dict[int, bool]) -> list[Check]:
    out = []
    for k, what, unit in ((2, "effort", "N·m"), (3, "velocity", "rad/s")):
        if j.kind == "prismatic":
            unit = "N" if k == 2 else "m/s"
        name = f"joint.{what}"
        value = j.limit[k] if j.limit is not None else math.nan
        if math.isnan(value):
            out.append(
                Check(
                    name,
                    j.name,
                    "warn",
                    None,
                    0.0,
                    f"no {what} limit in the file: add <limit {what}=...> in {unit} "
                    "(controllers and the actuation check need it)",
                )
            )
        elif value < 0:
            out.append(
                Check(
                    name,
                    j.name,
                    "fail",
                    value,
                    0.0,
                    f"the {what} limit is negative ({value:g} {unit}): give its real {what} limit",
                )
            )
        elif value == 0 and not all_zero[k]:
            out.append(
                Check(
                    name,
                    j.name,
                    "warn",
                    value,
                    0.0,
                    f"the {what} limit is 0 {unit}, where other joints have one > 0 (a passive "
                    f"joint, or a missing value?): give this joint its real {what} limit",
                )
            )
        elif value == 0:
            out.append(
                Check(
                    name,
                    j.name,
                    "warn",
                    value,
                    0.0,
                    f"{what} limit 0 on every joint: the file does not give one (0 is read as "
                    f"unspecified); add the real {what} limits in {unit}",
                )
            )
        else:
            out.append(Check(name, j.name, "pass", value, 0.0, f"{what} limit {value:g} {unit}"))
    return out


def _axis(j: JointFacts) -> Check:
    length = float(np.linalg.norm(j.axis))
    off = abs(length - 1.0)
    if off > AXIS_TOL:
        return Check(
            "joint.axis",
            j.name,
            "fail",
            length,
            1.0,
            f"the axis {np.round(j.axis, 6).tolist()} has length {length:.6g}, not 1: Pinocchio "
            "normalizes it, other tools may scale the motion by it; write a unit vector",
        )
    return Check("joint.axis", j.name, "pass", length, 1.0, "unit axis")


def _mimic(j: JointFacts, facts: Facts) -> Check:
    assert j.mimic is not None
    leader_name, r, offset = j.mimic
    leader = facts.joints.get(leader_name)
    name = "joint.mimic"
    if leader is None or leader.limit is None or j.limit is None or j.kind == "continuous":
        return Check(
            name, j.name, "pass", None, None, f"follows {leader_name} (no limits to compare)"
        )
    lo, hi = leader.limit[0], leader.limit[1]
    if leader.kind == "continuous" or not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        return Check(name, j.name, "pass", None, None, f"follows {leader_name} (leader unlimited)")
    ends = sorted((r * lo + offset, r * hi + offset))
    flo, fhi = j.limit[0], j.limit[1]
    beyond = max(flo - ends[0], ends[1] - fhi, 0.0)
    if beyond > MIMIC_TOL:
        return Check(
            name,
            j.name,
            "fail",
            beyond,
            MIMIC_TOL,
            f"following {leader_name} (q = {r:g} q_leader + {offset:g}) over its range "
            f"[{lo:g}, {hi:g}] takes it to [{ends[0]:g}, {ends[1]:g}], beyond its own limits "
            f"[{flo:g}, {fhi:g}] by {beyond:.3g}: fix the multiplier, the offset or the limits",
        )
    return Check(
        name, j.name, "pass", beyond, MIMIC_TOL, f"stays within its limits following {leader_name}"
    )
