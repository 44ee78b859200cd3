"""A description of an arm, as a JSON-ready dict and as text (``pinarm info``)."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm.arm import Arm
from pinarm.arm.units import UNITS, common


def arm_summary(arm: Arm) -> dict[str, Any]:
    """Joints, links, masses, sizes, gravity, and M and g at the neutral configuration.

    Units: lengths [m], masses [kg]; each joint's position, velocity and effort in its own units
    (``rad``, ``rad/s``, ``N·m`` for revolute and continuous joints, ``m``, ``m/s``, ``N`` for
    prismatic ones; ``units`` per joint); M [kg·m², kg·m or kg by joint pair]. ``neutral`` is
    the neutral pose as joint positions (nv,), ``configuration`` as Pinocchio's vector (nq,).
    """
    q0 = arm.neutral()
    kinds = iter(arm.joint_kinds)
    joints = []
    for name, joint in zip(arm.model.names[1:], arm.model.joints[1:], strict=True):
        if joint.nv == 0:  # a mimic joint: it follows its leader
            continue
        jtype, axis = arm.joint_axes.get(name, (str(joint.shortname()), (float("nan"),) * 3))
        sq = slice(joint.idx_q, joint.idx_q + joint.nq)
        sv = slice(joint.idx_v, joint.idx_v + joint.nv)
        joints.append(
            {
                "name": name,
                "type": jtype,
                "axis": list(axis),
                "lower": None
                if jtype == "continuous"
                else _finite_or_none(arm.model.lowerPositionLimit[sq]),
                "upper": None
                if jtype == "continuous"
                else _finite_or_none(arm.model.upperPositionLimit[sq]),
                "effort": _finite_or_none(arm.model.effortLimit[sv]),
                "velocity": _finite_or_none(arm.model.velocityLimit[sv]),
                "damping": _finite_or_none(arm.damping[sv]),
                "friction": _finite_or_none(arm.friction[sv]),
                "armature": _finite_or_none(arm.armature[sv]),
                "nq": int(joint.nq),
                "nv": int(joint.nv),
                "units": dict(UNITS[next(kinds)]) if joint.nv == 1 else None,
            }
        )
    root = arm.model.frames[1].name if len(arm.model.frames) > 1 else "universe"
    return {
        "name": arm.name,
        "urdf": str(arm.urdf_path) if arm.urdf_path else None,
        "nq": arm.nq,
        "nv": arm.nv,
        "gravity": arm.gravity_magnitude,
        "total_mass": arm.total_mass,
        "moving_mass": arm.moving_mass,
        "ee_frame": arm.ee_frame,
        "base": {"root_link": root, "fixed": True},
        "joints": joints,
        "links": [{"name": k, "mass": v} for k, v in arm.link_masses.items()],
        "mimic": [
            {"name": k, "leader": leader, "multiplier": r, "offset": o}
            for k, (leader, r, o) in arm.mimic_joints.items()
        ],
        "locked": [
            {"name": k, "position": x, "unit": _position_unit(arm, k)}
            for k, x in arm.locked_joints.items()
        ],
        "neutral": arm.angles(q0).tolist(),
        "configuration": q0.tolist(),
        "mass_matrix": arm.mass_matrix(q0).tolist(),
        "gravity_torque": arm.gravity(q0).tolist(),
        "end_effector": arm.end_effector_position(q0).tolist(),
        "units": {
            "length": "m",
            "angle": "rad",
            "mass": "kg",
            "gravity": "m/s^2",
            "position": list(arm.position_units),
            "torque": [u.replace("·", "*") for u in arm.effort_units],
            "mass_matrix": "kg*m^2, kg*m or kg (rotation-rotation, mixed, translation pairs)",
            "effort": [u.replace("·", "*") for u in arm.effort_units],
            "velocity": list(arm.velocity_units),
        },
        "pinocchio": pin.__version__,
    }


def _finite_or_none(values: npt.ArrayLike) -> list[float | None] | float | None:
    out = [float(x) if np.isfinite(x) else None for x in np.asarray(values, dtype=float)]
    return out[0] if len(out) == 1 else out


def _fmt(x: object) -> str:
    if x is None:
        return "-"
    if isinstance(x, list):
        return "[" + ", ".join(_fmt(v) for v in x) + "]"
    return f"{x:.4g}"


def format_summary(s: dict[str, Any]) -> str:
    """The summary as aligned text for a terminal."""
    lines = [
        f"{s['name']}  ({s['urdf'] or 'built in memory'})",
        f"  dof: nq = {s['nq']}, nv = {s['nv']}    total mass: {s['total_mass']:.4g} kg "
        f"(moving: {s['moving_mass']:.4g} kg)    "
        f"gravity: {s['gravity']:g} m/s² along -z    end effector: {s['ee_frame']}",
        f"  fixed base: the root link {s['base']['root_link']!r} is bolted to the world",
        "",
        "joints",
    ]
    armature = any(j.get("armature") for j in s["joints"])
    header = ("name", "type", "axis", "lower", "upper", "effort", "velocity", "damping",
              "friction", *(("armature",) if armature else ()), "units")  # fmt: skip
    rows = [header] + [
        (
            j["name"],
            j["type"],
            " ".join(f"{a:g}" for a in j["axis"]),
            _fmt(j["lower"]),
            _fmt(j["upper"]),
            _fmt(j["effort"]),
            _fmt(j["velocity"]),
            _fmt(j.get("damping")),
            _fmt(j.get("friction")),
            *((_fmt(j.get("armature")),) if armature else ()),
            _units(j["units"]),
        )
        for j in s["joints"]
    ]
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    for r in rows:
        lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    lines.append(
        "  (units: of lower/upper, effort and velocity; damping in effort·s per position unit "
        "and friction in the effort unit, from <dynamics>: the simulator applies them with "
        "--friction urdf)"
    )
    for m in s.get("mimic", []):
        lines.append(
            f"  {m['name']} follows {m['leader']}: q = {m['multiplier']:g} · q_{m['leader']} "
            f"+ {m['offset']:g} (mimic; no coordinate of its own)"
        )
    for k in s.get("locked", []):
        lines.append(
            f"  {k['name']} is locked at {k['position']:.4g} {k['unit']} (welded: no coordinate "
            "of its own)"
        )
    lines += ["", "links"]
    width = max([len(k["name"]) for k in s["links"]] + [4])
    for link in s["links"]:
        lines.append(f"  {link['name'].ljust(width)}  {link['mass']:.4g} kg")
    q0 = np.array(s["neutral"])
    position = common(s["units"]["position"])
    effort = common([u.replace("*", "·") for u in s["units"]["effort"]])
    inertia = "kg·m²" if position == "rad" else "kg" if position == "m" else "kg·m², kg·m, kg"
    with np.printoptions(precision=5, suppress=True, linewidth=100):
        lines += [
            "",
            f"at the neutral pose q0 = {_shown(q0)} [{position}]:",
            f"  M(q0) [{inertia}] =",
            *("    " + line for line in str(_shown(s["mass_matrix"])).splitlines()),
            f"  g(q0) [{effort}]   = {_shown(s['gravity_torque'])}",
            f"  end effector  = {_shown(s['end_effector'])} m",
        ]
    return "\n".join(lines)


def _shown(values: object, digits: int = 5) -> np.ndarray:
    """``values`` as printed at ``digits`` decimals, with what rounds to zero shown as 0, not -0."""
    a = np.asarray(values, dtype=float)
    return np.where(np.abs(a) < 0.5 * 10.0**-digits, 0.0, a)


def _position_unit(arm: Arm, joint: str) -> str:
    """A joint's position unit from its URDF type (a locked joint is in no per-entry list)."""
    kind = "translation" if arm.joint_axes.get(joint, ("",))[0] == "prismatic" else "rotation"
    return UNITS[kind]["position"]


def _units(units: dict[str, str] | None) -> str:
    if units is None:
        return "-"
    return f"{units['position']}, {units['effort']}, {units['velocity']}"
