"""A second engine: the same file through MuJoCo's own URDF compiler, at the same states.

Joints are matched by name. The file is given to MuJoCo as Pinocchio read it (mesh paths resolved)
without its shapes (MuJoCo reads no Collada, and the dynamics do not need them), with damping,
armature and constraints switched off in MuJoCo, so that M(q), g(q) and RNEA's τ are the rigid-body
terms of both. A difference that one of MuJoCo's import rules explains (mimic joints dropped, links
on fixed joints merged with a rotated inertia) is a warning naming the rule; an unexplained one
fails. ``pip install 'pinarm[mujoco]'``.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.arm import Arm
from pinarm.check.dynamics import State
from pinarm.check.geometry import placement
from pinarm.check.result import Check, Status
from pinarm.check.source import urdf_text

TOLERANCE = (1e-6, 1e-3)
"""Relative difference of M, g and τ (pass below the first; above the second a real difference)."""


def mujoco_checks(arm: Arm, states: list[State], skipped: list[str]) -> list[Check]:
    """M, g and τ of MuJoCo's model of the file against the arm's, at ``states``."""
    try:
        import mujoco
    except ImportError:
        skipped.append(
            "second engine: MuJoCo is not installed (pip install 'pinarm[mujoco]'); its "
            "comparison did not run"
        )
        return []
    xml = urdf_text(arm)
    if xml is None:
        skipped.append("second engine: the arm has no URDF text to give MuJoCo")
        return []
    locked = locked_positions(arm)
    model, problem = _compile(mujoco, xml, fuse=True, locked=locked)
    if model is None:
        return [
            Check(
                "mujoco.load",
                None,
                "warn",
                None,
                None,
                f"MuJoCo's URDF compiler refuses the file: {problem}; nothing compared",
            )
        ]
    out: list[Check] = []
    followers = {n for n in arm.mimic_joints}
    names = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)}
    extra = sorted(names - set(arm.joint_names) - followers)
    missing = sorted(set(arm.joint_names) - names)
    if missing or extra:
        skipped.append(
            "second engine: the joints differ by name (pinarm only: "
            f"{', '.join(missing) or 'none'}; MuJoCo only: {', '.join(extra) or 'none'}, "
            "not compared"
        )
        return out
    if followers:
        out.append(
            Check(
                "mujoco.mimic",
                ", ".join(sorted(followers)),
                "warn",
                float(len(followers)),
                0.0,
                "MuJoCo's URDF compiler drops <mimic>: its model moves these joints freely; "
                "compared through the mimic map (q_f = r q_leader + o)",
            )
        )
    diff = _difference(mujoco, model, arm, states)
    if arm.mimic_joints:
        del diff["tau"]
        skipped.append(
            "second engine: RNEA's τ not compared (MuJoCo's model has no mimic constraint, so "
            "its velocity terms differ by construction)"
        )
    if max(diff.values()) > TOLERANCE[0]:
        unfused, _ = _compile(mujoco, xml, fuse=False, locked=locked)
        if (
            unfused is not None
            and max(_difference(mujoco, unfused, arm, states).values()) <= TOLERANCE[0]
        ):
            cause = (
                "MuJoCo merges links on fixed joints into their parent (fusestatic) and the "
                "merged inertia differs (a rotated <inertial> on a fixed child); with "
                'fusestatic="false" the two engines agree'
            )
            for term, value in diff.items():
                out.append(_term(term, value, cause, "warn"))
            return out
    for term, value in diff.items():
        out.append(_term(term, value, _cause(arm), "fail"))
    return out


def _term(term: str, value: float, cause: str, status_if_off: Status) -> Check:
    status: Status = "pass" if value <= TOLERANCE[0] else status_if_off
    text = {"M": "M(q)", "g": "g(q)", "tau": "RNEA's τ"}[term]
    message = f"{text}: MuJoCo and Pinocchio agree to {value:.2g} (relative)"
    if status != "pass":
        message = f"{text} differs from MuJoCo's by {value:.3g} (relative): {cause}"
    return Check(f"mujoco.{term}", None, status, value, TOLERANCE[0], message)


def _cause(arm: Arm) -> str:
    if np.any(arm.armature):
        return "the file's armature, which pinarm's terms exclude and MuJoCo may read"
    return "no import rule explains it: report it with the file"


@contextlib.contextmanager
def _quiet_c_output() -> Iterator[None]:
    """File descriptors 1 and 2 sent to /dev/null (MuJoCo's compiler prints its warnings from C),
    restored afterwards."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = []
    try:
        for fd in (1, 2):
            saved.append((fd, os.dup(fd)))
    except OSError:  # no such descriptor: nothing to quiet
        pass
    try:
        with open(os.devnull, "wb") as null:
            for fd, _ in saved:
                os.dup2(null.fileno(), fd)
        yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)


def locked_positions(arm: Arm) -> dict[str, float]:
    """The joints the arm was loaded with locked, and the position each is welded at."""
    loader = arm._geometry_loader  # GeometryBuilder keeps the full model and the welded q
    full, q = getattr(loader, "full", None), getattr(loader, "lock_q", None)
    out: dict[str, float] = {}
    if full is None or q is None:
        return out
    for jid in getattr(loader, "lock_ids", []):
        joint = full.joints[jid]
        if joint.nq == 2:  # continuous: (cos θ, sin θ)
            value = math.atan2(q[joint.idx_q + 1], q[joint.idx_q])
        else:
            value = float(q[joint.idx_q])
        out[str(full.names[jid])] = value
    return out


def _weld(root: etree._Element, locked: dict[str, float]) -> None:
    """Turn each locked joint of the file into a fixed joint at its welded position."""
    for joint in root.findall("joint"):
        name = joint.get("name", "")
        if name not in locked:
            continue
        R, p = placement(joint.find("origin"))
        axis = np.array(
            [
                float(x)
                for x in (
                    joint.find("axis").get("xyz") if joint.find("axis") is not None else "1 0 0"
                ).split()
            ]
        )
        axis = axis / np.linalg.norm(axis)
        if joint.get("type") == "prismatic":
            p = p + R @ axis * locked[name]
        else:
            R = R @ np.asarray(pin.AngleAxis(locked[name], axis).matrix())
        origin = joint.find("origin")
        if origin is None:
            origin = etree.SubElement(joint, "origin")
        origin.set("xyz", " ".join(repr(float(x)) for x in p))
        origin.set("rpy", " ".join(repr(float(x)) for x in pin.rpy.matrixToRpy(R)))
        joint.set("type", "fixed")
        for tag in ("axis", "limit", "mimic", "dynamics"):
            for el in joint.findall(tag):
                joint.remove(el)


def _compile(
    mujoco: Any, xml: str, *, fuse: bool, locked: dict[str, float] | None = None
) -> tuple[Any, str]:
    root = etree.fromstring(xml.encode(), etree.XMLParser(resolve_entities=False, no_network=True))
    _weld(root, locked or {})
    for tag in ("visual", "collision"):
        for el in list(root.iter(tag)):
            el.getparent().remove(el)
    for el in list(root.iter("mujoco")):
        el.getparent().remove(el)
    extension = etree.SubElement(root, "mujoco")
    etree.SubElement(
        extension, "compiler", fusestatic="true" if fuse else "false", balanceinertia="false"
    )
    try:
        with _quiet_c_output():
            model = mujoco.MjModel.from_xml_string(etree.tostring(root, encoding="unicode"))
    except Exception as err:  # MuJoCo's ValueError carries its compiler's message
        return None, " ".join(str(err).split())[:200]
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return model, ""


def _full_mass(mujoco: Any, model: Any, data: Any, out: np.ndarray) -> None:
    """MuJoCo's dense M (``mj_fullM``'s signature changed in MuJoCo 3.3: data, not ``qM``)."""
    try:
        mujoco.mj_fullM(model, data, out)
    except TypeError:
        mujoco.mj_fullM(model, out, data.qM)


def _difference(mujoco: Any, model: Any, arm: Arm, states: list[State]) -> dict[str, float]:
    """The largest relative differences of M, g and τ over the states."""
    data = mujoco.MjData(model)
    model.opt.gravity[:] = arm.model.gravity.linear
    index = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j): j for j in range(model.njnt)}
    G = np.zeros((model.nv, arm.nv))  # MuJoCo's velocity from pinarm's
    offset = np.zeros(model.nv)
    for i, name in enumerate(arm.joint_names):
        G[model.jnt_dofadr[index[name]], i] = 1.0
    for name, (leader, r, o) in arm.mimic_joints.items():
        if name in index and leader in arm.joint_names:
            G[model.jnt_dofadr[index[name]], arm.joint_names.index(leader)] = r
            offset[model.jnt_dofadr[index[name]]] = o
    worst = {"M": 0.0, "g": 0.0, "tau": 0.0}
    rng = np.random.default_rng(7)
    for s in states:
        x = arm.angles(s.q)
        data.qpos[:] = 0.0
        for j in range(model.njnt):  # hinge and slide joints: qpos and qvel share an index
            data.qpos[model.jnt_qposadr[j]] = (G @ x + offset)[model.jnt_dofadr[j]]
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        _full_mass(mujoco, model, data, full)
        M_mj = G.T @ full @ G
        g_mj = G.T @ data.qfrc_bias
        M, g = arm.mass_matrix(s.q), arm.gravity(s.q)
        worst["M"] = max(worst["M"], float(np.abs(M_mj - M).max() / np.abs(M).max()))
        worst["g"] = max(worst["g"], float(np.abs(g_mj - g).max() / max(np.abs(g).max(), 1e-9)))
        if not arm.mimic_joints:  # a mimic pair's velocity terms need the constraint's
            a = rng.uniform(-1, 1, arm.nv)
            data.qvel[:] = G @ s.v
            data.qacc[:] = G @ a
            mujoco.mj_inverse(model, data)
            tau = arm.inverse_dynamics(s.q, s.v, a)
            tau_mj = G.T @ data.qfrc_inverse
            worst["tau"] = max(
                worst["tau"], float(np.abs(tau_mj - tau).max() / max(np.abs(tau).max(), 1e-9))
            )
    return worst
