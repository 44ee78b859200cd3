"""The :class:`Identification` that :func:`pinarm.identify` returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.errors import ShapeError
from pinarm.identify.base import BaseMap
from pinarm.identify.consistent import min_eigenvalues
from pinarm.identify.data import Samples
from pinarm.identify.regressor import Regressor, body_links


@dataclass(frozen=True)
class Estimate:
    """What the estimation computed (the inputs of :class:`Identification`)."""

    regressor: Regressor
    basis: BaseMap
    theta: np.ndarray
    theta_base_wls: np.ndarray
    sigma: np.ndarray
    excited: np.ndarray
    condition_number: float
    method: str
    consistent: bool
    samples: Samples


def identified_arm(arm: Arm, regressor: Regressor, theta: np.ndarray) -> Arm:
    """A copy of ``arm`` with the bodies' parameters of ``theta`` and its friction and
    armature (the terms that were not identified keep the arm's values)."""
    new = arm.copy()
    model = new.model
    for j in range(1, model.njoints):
        model.inertias[j] = pin.Inertia.FromDynamicParameters(theta[10 * (j - 1) : 10 * j])
    new.data = model.createData()
    nv, off = arm.nv, regressor.n_inertial
    for k, term in enumerate(regressor.joint_terms):
        values = np.array(theta[off + k * nv : off + (k + 1) * nv], dtype=float)
        if term == "viscous":
            new.damping = values
            model.damping = values.copy()
        elif term == "coulomb":
            new.friction = values
            model.friction = values.copy()
        elif term == "armature":
            new.armature = values
    masses = dict(arm.link_masses)
    for j, link in enumerate(body_links(arm), start=1):
        masses[link] = float(model.inertias[j].mass)
    new.link_masses = {k: v for k, v in masses.items() if not k.startswith("payload at ")}
    return new


@dataclass(frozen=True, eq=False)
class Identification:
    """An identified model: base parameters with their σ, physical parameters, friction, and
    the arm that carries them.

    Attributes:
        base_parameters: a DataFrame, one row per base parameter: ``name`` (its combination
            of link parameters), ``value``, ``sigma`` (standard error), ``relative_sigma``
            [%], ``excited`` (``False``: the data do not determine it; the value is the
            prior's, consistent mode only). Units: kg, kg·m, kg·m² (rotations) for the link
            parameters, N·m·s/rad, N·m and kg·m² for friction and armature.
        parameters: per link (consistent mode; ``None`` otherwise): ``link``, ``mass`` [kg],
            ``com_x/y/z`` [m] (in the link frame), ``Ixx … Izz`` about the centre of mass
            [kg·m²], ``min_eig_J`` (the pseudo-inertia's smallest eigenvalue, ≥ 0).
        friction: per joint: ``joint``, ``viscous``, ``coulomb``, ``offset``, ``armature``
            (NaN for a term that was not identified).
        arm: an :class:`~pinarm.Arm` with the identified inertias, ``damping`` (viscous),
            ``friction`` (Coulomb) and ``armature``: a plant (``simulate(..., friction="urdf")``
            applies its friction) or a controller's model. The torque offset is not part of it.
        condition_number: of the weighted base regressor (columns as they are).
        method: ``"OLS"`` or ``"WLS …"``, and the consistent step when there is one.
        preprocessing: what was done to the data, step by step.
        residual_rms: per joint, the RMS of measured − predicted torque on the samples used
            [N·m].
        relative_rms: per joint, residual_rms / RMS of the measured torque.
        samples: the number of samples used.
    """

    base_parameters: Any
    parameters: Any
    friction: Any
    arm: Arm
    condition_number: float
    method: str
    preprocessing: tuple[str, ...]
    residual_rms: np.ndarray
    relative_rms: np.ndarray
    samples: int
    _estimate: Estimate = field(repr=False)

    @classmethod
    def from_estimate(cls, est: Estimate) -> Identification:
        """Assemble the result."""
        import pandas as pd

        reg, basis, theta = est.regressor, est.basis, est.theta
        arm = reg.arm
        values = basis.K @ theta
        sigma = np.where(est.excited, est.sigma, np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = 100.0 * sigma / np.abs(values)
        base = pd.DataFrame(
            {
                "name": list(basis.names),
                "value": values,
                "sigma": sigma,
                "relative_sigma": rel,
                "excited": est.excited,
            }
        )
        nv, off = arm.nv, reg.n_inertial
        fr: dict[str, Any] = {"joint": list(arm.joint_names)}
        for term in ("viscous", "coulomb", "offset", "armature"):
            if term in reg.joint_terms:
                k = reg.joint_terms.index(term)
                fr[term] = theta[off + k * nv : off + (k + 1) * nv]
            else:
                fr[term] = np.full(nv, np.nan)
        bodies = arm.model.njoints - 1
        params = None
        if est.consistent:
            rows = []
            eig = min_eigenvalues(theta, bodies)
            for b, link in enumerate(body_links(arm)):
                inertia = pin.Inertia.FromDynamicParameters(theta[10 * b : 10 * b + 10])
                c, ic = np.array(inertia.lever), np.array(inertia.inertia)
                rows.append({"link": link, "mass": inertia.mass, "com_x": c[0], "com_y": c[1],
                             "com_z": c[2], "Ixx": ic[0, 0], "Ixy": ic[0, 1], "Iyy": ic[1, 1],
                             "Ixz": ic[0, 2], "Iyz": ic[1, 2], "Izz": ic[2, 2],
                             "min_eig_J": eig[b]})  # fmt: skip
            params = pd.DataFrame(rows)
        s = est.samples
        pred = (reg.matrix(s.q, s.v, s.a, s.coulomb) @ theta).reshape(s.tau.shape)  # as fitted()
        res = np.sqrt(np.mean((s.tau - pred) ** 2, axis=0))
        scale = np.sqrt(np.mean(s.tau**2, axis=0))
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = np.where(scale > 0, res / scale, np.nan)
        return cls(
            base_parameters=base,
            parameters=params,
            friction=pd.DataFrame(fr),
            arm=identified_arm(arm, reg, theta),
            condition_number=est.condition_number,
            method=est.method,
            preprocessing=s.steps,
            residual_rms=res,
            relative_rms=relative,
            samples=int(s.t.shape[0]),
            _estimate=est,
        )

    @property
    def theta(self) -> np.ndarray:
        """The model's parameters in the regressor's column order (bodies, then friction)."""
        return self._estimate.theta.copy()

    @property
    def names(self) -> tuple[str, ...]:
        """The model's parameter names, in :attr:`theta`'s order."""
        return self._estimate.regressor.names

    def fitted(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The samples the fit used: times (N,) [s], measured and predicted torque (N, nv)."""
        s = self._estimate.samples
        pred = self._estimate.regressor.matrix(s.q, s.v, s.a, s.coulomb) @ self._estimate.theta
        return s.t.copy(), s.tau.copy(), pred.reshape(s.tau.shape)

    def predict(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> np.ndarray:
        """The identified model's torque, shape (N, nv) (or (nv,) for one state) [N·m]:
        inertial terms, friction and the offset.

        Args:
            q: joint positions, shape (N, nv) or (nv,) [rad or m] (angles from neutral).
            v: joint velocities, same shape [rad/s].
            a: joint accelerations, same shape [rad/s²].
        """
        nv = self.arm.nv
        arrays = [np.asarray(x, dtype=float) for x in (q, v, a)]
        single = arrays[0].ndim == 1
        rows = [x.reshape(-1, nv) if x.size % nv == 0 else x for x in arrays]
        for name, x, r in zip(("q", "v", "a"), arrays, rows, strict=True):
            if r.ndim != 2 or r.shape[1] != nv or r.shape[0] != rows[0].shape[0]:
                raise ShapeError(name, (rows[0].shape[0], nv), x.shape)
            if not np.isfinite(r).all():
                raise ShapeError(name, (rows[0].shape[0], nv), x.shape, "finite numbers")
        tau = (self._estimate.regressor.matrix(*rows) @ self._estimate.theta).reshape(-1, nv)
        return tau[0] if single else tau

    def to_urdf(self, path: str | Path) -> Path:
        """Write the arm's URDF with every moving link's ``<inertial>`` and every joint's
        ``<dynamics>`` replaced by the identified values (see :mod:`pinarm.identify.urdf_out`);
        returns the path. With ``consistent=False`` a link may be non-physical (the URDF moved
        by the least change that matches the base parameters); such a file loads with
        ``load_arm(path, strict=False)``."""
        from pinarm.identify.urdf_out import write_urdf

        return write_urdf(self._estimate.regressor.arm, self.arm, Path(path))

    def report(self, folder: str | Path) -> Path:
        """Write ``report.html`` in ``folder``: measured against predicted torque per joint,
        the residuals, and the base parameters with their σ bars; returns its path."""
        from pinarm.identify.report import write_report

        return write_report(self, Path(folder))

    def __repr__(self) -> str:
        return (
            f"Identification({self.arm.name!r}, {len(self.base_parameters)} base parameters, "
            f"{self.samples} samples, cond = {self.condition_number:.3g}, {self.method})"
        )
