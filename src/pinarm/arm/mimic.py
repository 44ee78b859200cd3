"""Mimic joints: a joint that follows its leader, q_m = r·q_leader + offset, and no own freedom.

Pinocchio 4.1 builds such a model (``buildModelFromXML(..., mimic=True)``): nv counts only the
independent joints, and its CRBA, RNEA, generalized gravity and forward kinematics give the
projected dynamics (M = Gᵀ M_full G, τ = Gᵀ τ_full, with G the constant Jacobian of the full
coordinates in the independent ones). Its ABA, energies and Coriolis matrix do not support mimic
joints (or, for the Coriolis matrix, return one with C v ≠ h − g), so :class:`Mimic` computes
them: forward dynamics by solving M a = τ − h (:func:`forward_dynamics`), and C = Gᵀ C_full G from
the full model (``mimic=False``) at the matching full state.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.errors import URDFWarning

MIMIC = "JointModelMimic"


def has_mimic(model: pin.Model) -> bool:
    """Whether ``model`` has a mimic joint."""
    return any(j.shortname() == MIMIC for j in model.joints)


def mimic_joints(root: etree._Element) -> dict[str, tuple[str, float, float]]:
    """Every joint with a ``<mimic>`` whose leader exists: name → (leader, multiplier, offset)."""
    names = {j.get("name") for j in root.findall("joint")}
    out: dict[str, tuple[str, float, float]] = {}
    for joint in root.findall("joint"):
        mimic = joint.find("mimic")
        if mimic is not None and mimic.get("joint") in names:
            r = float(mimic.get("multiplier") or 1.0)
            out[joint.get("name", "")] = (
                mimic.get("joint", ""),
                r,
                float(mimic.get("offset") or 0.0),
            )
    return out


def lock_followers(
    locked: dict[str, float | None], mimics: dict[str, tuple[str, float, float]], path: str
) -> dict[str, float | None]:
    """``locked`` with every mimic joint whose leader is locked locked too, at r·q_leader +
    offset, for an arm built without mimic joints (some mimic pair is locked), where a mimic
    pair left free moves as two independent joints (a :class:`~pinarm.errors.URDFWarning`
    says so). When no mimic pair is locked, the mimic model itself is reduced instead."""
    out = dict(locked)
    for name, (leader, r, offset) in mimics.items():
        if leader in locked and name not in locked:
            out[name] = r * (locked[leader] or 0.0) + offset
        elif leader not in locked and name not in locked:
            warnings.warn(
                f"{path}: joint '{name}': its <mimic> of {leader!r} is not honoured when other "
                "joints are locked; it moves as an independent joint (lock it too, or lock none)",
                URDFWarning,
                stacklevel=4,
            )
    return out


ForwardDynamics = Callable[[pin.Model, pin.Data, np.ndarray, np.ndarray, np.ndarray], np.ndarray]
"""``aba(model, data, q, v, tau) -> a``: Pinocchio's ABA, or its stand-in for a mimic model."""


def forward_dynamics(model: pin.Model, convention: object = None) -> ForwardDynamics:
    """``aba(model, data, q, v, tau)`` for ``model``: Pinocchio's ABA (in ``convention`` when
    given), or for a model with mimic joints M(q)⁻¹ (τ − h(q, v)) from CRBA and RNEA."""
    if not has_mimic(model):
        return pin.aba if convention is None else functools.partial(pin.aba, convention=convention)

    def aba(
        m: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> np.ndarray:
        M = pin.crba(m, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        return np.linalg.solve(M, tau - pin.nonLinearEffects(m, data, q, v))

    return aba


@dataclass
class Mimic:
    """The full model of an arm with mimic joints and the map from its independent coordinates.

    Attributes:
        full: the model with every joint independent (``mimic=False``).
        G: ∂v_full/∂v, shape (full.nv, nv).
        followers: (full q index, leader's q index in the reduced configuration, multiplier,
            offset) per mimic joint.
        copies: (full q slice, reduced q slice) per independent joint.
    """

    full: pin.Model
    G: np.ndarray
    followers: list[tuple[int, int, float, float]]
    copies: list[tuple[slice, slice]]

    @classmethod
    def build(
        cls, model: pin.Model, full: pin.Model, mimics: dict[str, tuple[str, float, float]]
    ) -> Mimic:
        """The map between ``model`` (mimic joints) and ``full`` (the same joints, independent)."""
        G = np.zeros((full.nv, model.nv))
        followers: list[tuple[int, int, float, float]] = []
        copies: list[tuple[slice, slice]] = []
        for name in model.names[1:]:
            fj = full.joints[full.getJointId(name)]
            if name in mimics:
                leader, r, offset = mimics[name]
                lj = model.joints[model.getJointId(leader)]
                G[fj.idx_v, lj.idx_v] = r
                followers.append((fj.idx_q, lj.idx_q, r, offset))
            else:
                j = model.joints[model.getJointId(name)]
                G[fj.idx_v : fj.idx_v + fj.nv, j.idx_v : j.idx_v + j.nv] = np.eye(j.nv)
                copies.append((slice(fj.idx_q, fj.idx_q + fj.nq), slice(j.idx_q, j.idx_q + j.nq)))
        return cls(full, G, followers, copies)

    def full_configuration(self, q: np.ndarray) -> np.ndarray:
        """The full model's configuration of the reduced configuration ``q``."""
        qf = np.array(pin.neutral(self.full))
        for full_slice, own in self.copies:
            qf[full_slice] = q[own]
        for fq, lq, r, offset in self.followers:
            qf[fq] = r * q[lq] + offset
        return qf

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C = Gᵀ C_full(q_full, G v) G, shape (nv, nv)."""
        data = self.full.createData()
        C = pin.computeCoriolisMatrix(self.full, data, self.full_configuration(q), self.G @ v)
        return np.asarray(self.G.T @ C @ self.G)

    def potential_energy(self, q: np.ndarray) -> float:
        """The full model's potential energy at the matching configuration [J]."""
        data = self.full.createData()
        return float(pin.computePotentialEnergy(self.full, data, self.full_configuration(q)))

    def mimic_model(self, mimics: dict[str, tuple[str, float, float]]) -> pin.Model:
        """The model with mimic joints, rebuilt from :attr:`full` (Pinocchio 4.1 cannot unpickle
        a model with mimic joints: its crba then crashes)."""
        model = self.full
        for name, (leader, r, offset) in mimics.items():
            if model.existJointName(name) and model.existJointName(leader):
                model = pin.transformJointIntoMimic(
                    model, model.getJointId(leader), model.getJointId(name), r, offset
                )
        return model

    def with_inertias(self, model: pin.Model) -> Mimic:
        """This map for a variant of the model (payload, scaled masses): its inertias copied."""
        full = pin.Model(self.full)
        for i, name in enumerate(model.names):
            if i > 0:
                full.inertias[full.getJointId(name)] = model.inertias[i]
        return Mimic(full, self.G, self.followers, self.copies)
