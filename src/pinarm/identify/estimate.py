""":func:`identify`: inertial parameters and friction from recorded motion, by least squares."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError, MissingDependencyError
from pinarm.identify import consistent as lmi
from pinarm.identify._threads import one_blas_thread
from pinarm.identify.base import BaseMap, base_map
from pinarm.identify.data import prepare, read, still_joints
from pinarm.identify.regressor import V_S, Regressor, friction_terms
from pinarm.identify.result import Estimate, Identification

EXCITED_TOL = 1e-6
"""A base parameter whose column the data leave inside the others' span to this relative level
(the pivot of the column-normalised regressor) is not excited."""


ZERO_COLUMN = 1e-9
"""A base column whose norm is below this fraction of the largest is zero in the data (e.g.
the friction of a joint that never moves)."""


def identify(
    arm: Arm,
    data: Any,
    *,
    friction: str | None = "viscous+coulomb",
    armature: bool = False,
    consistent: bool = True,
    weights: str | npt.ArrayLike | None = None,
    cutoff: float | None = None,
    trim: float | None = None,
    decimate: int | None = None,
) -> Identification:
    """Identify ``arm``'s inertial parameters and joint friction from a recorded motion.

    The model is τ = Y(q, q̇, q̈) θ (:mod:`pinarm.identify.regressor`): Pinocchio's joint-torque
    regressor (10 parameters per body) plus the chosen friction and armature columns, reduced to
    its base parameters (:mod:`pinarm.identify.base`). Ordinary least squares first, then
    weighted least squares with each joint's rows weighted by 1/σ_j, σ_j its OLS residual's
    standard deviation (Gautier 1997); the covariance σ²(WᵀW)⁻¹ gives each base parameter's σ.

    Args:
        arm: the arm: its kinematics define the model, its URDF inertias and ``<dynamics>``
            are the prior (``consistent=True``) and the start of the search.
        data: a :class:`~pinarm.SimulationResult`, a pandas DataFrame, or the path of a CSV or
            Parquet file with the columns of ``pinarm simulate --csv`` (see
            :mod:`pinarm.identify.data`).
        friction: the friction terms, joined by ``+``: ``viscous``, ``coulomb``, ``offset``;
            ``"none"`` for none.
        armature: identify each joint's armature (rotor inertia) too.
        consistent: constrain every body's pseudo-inertia to be positive semidefinite (and
            friction, armature ≥ 0), the URDF's values as the prior for what the data do not
            determine (:mod:`pinarm.identify.consistent`). ``False``: plain WLS; ``.arm`` then
            carries the URDF's parameters moved by the least change that matches the estimate.
        weights: ``None`` for WLS weights from the OLS residuals, ``"ols"`` for none, or one
            weight per joint (nv,), multiplying that joint's rows (1/σ of its torque noise).
        cutoff: the zero-phase low-pass cutoff [Hz] on q and τ (and q̇, q̈ when given); default
            10 Hz when q̇ and q̈ must be derived from q, no filter when the data give them.
        trim: time cut at each end [s]; default 2 / cutoff when filtering, else 0.
        decimate: keep every n-th sample; default so that the rate stays ≥ 10 × cutoff.

    Returns:
        The :class:`~pinarm.identify.Identification`.

    Raises:
        ConfigurationError: too few samples, NaN, missing or misnamed columns, a joint count
            that does not match the arm, joints that never move or parameters the data do not
            excite (named), a bad option.
        MissingDependencyError: pandas (or pyarrow for Parquet) is not installed.
    """
    if not isinstance(arm, Arm):
        raise ConfigurationError(f"arm: expected a pinarm.Arm, got {type(arm).__name__}")
    if arm.mimic_joints:
        raise ConfigurationError(
            f"arm: {arm.name!r} has mimic joints ({', '.join(arm.mimic_joints)}); identification "
            f"of coupled joints is not supported (lock them with locked=...)"
        )
    if not isinstance(consistent, bool) or not isinstance(armature, bool):
        raise ConfigurationError("consistent and armature: expected True or False")
    try:
        import pandas  # noqa: F401
    except ImportError:
        raise MissingDependencyError(
            "identify", "pandas", "pip install 'pinarm[identify]'"
        ) from None
    regressor = Regressor(arm, friction_terms(friction), armature)
    with one_blas_thread():
        return _identify(regressor, data, consistent, weights, cutoff, trim, decimate)


def _identify(
    regressor: Regressor,
    data: Any,
    consistent: bool,
    weights: str | npt.ArrayLike | None,
    cutoff: float | None,
    trim: float | None,
    decimate: int | None,
) -> Identification:
    arm = regressor.arm
    record = read(data, arm)
    still = still_joints(record, arm)
    samples = prepare(record, cutoff, trim, decimate, V_S)
    basis = base_map(regressor)
    nv, n = arm.nv, samples.t.shape[0]
    W3 = regressor.matrix(samples.q, samples.v, samples.a, samples.coulomb).reshape(n, nv, -1)
    gram = Gram(W3, samples.tau)
    ind = basis.independent
    excited = _excited(gram.G.sum(axis=0)[np.ix_(ind, ind)])
    if still or not excited.all():
        names = [basis.names[i] for i in np.flatnonzero(~excited)]
        why = (f" because joint{'s' * (len(still) > 1)} {', '.join(map(repr, still))} never "
               f"move{'s' * (len(still) == 1)}") if still else " (the motion does not excite them)"  # fmt: skip
        if still or not consistent:
            listed = "; ".join(names[:3]) + (f"; … ({len(names)} in all)" if len(names) > 3 else "")
            fix = "" if still else ", or use consistent=True to keep the URDF values for them"
            raise ConfigurationError(
                f"data: the base parameters {listed or '(none)'} cannot be identified{why}; "
                f"record a motion that moves every joint (pinarm excite){fix}"
            )
    if n * nv <= 2 * basis.rank:
        raise ConfigurationError(
            f"data: too few samples ({n} × {nv} torques) for {basis.rank} base parameters; "
            f"record a longer run"
        )
    joint_w, method = _weights(weights, gram, ind, nv, n)
    H, g = gram.normal(joint_w, ind)
    theta_b = _solve_spd(H, g)
    res = samples.tau - W3[:, :, ind] @ theta_b
    dof = max(n * nv - basis.rank, 1)
    s2 = float(np.sum((res * joint_w) ** 2)) / dof
    cov = s2 * np.linalg.pinv(H) * _correlation_time(res)
    sigma = np.sqrt(np.maximum(np.diag(cov), 0.0))
    prior = regressor.prior()
    theta = _nearest(prior, basis, theta_b)
    bodies = arm.model.njoints - 1
    if consistent:
        nonneg = np.array([t != "offset" for t in regressor.joint_terms for _ in range(nv)], bool)
        Hf, gf = gram.normal(joint_w, None)
        theta = lmi.solve(Hf, gf, prior, bodies, nonneg, theta)
        method += " + physically consistent (pseudo-inertias PSD: ADMM)"
    eig = np.linalg.eigvalsh(H)
    estimate = Estimate(
        regressor=regressor,
        basis=basis,
        theta=theta,
        theta_base_wls=theta_b,
        sigma=sigma,
        excited=excited,
        condition_number=float(np.sqrt(eig[-1] / eig[0])) if eig[0] > 0 else float("inf"),
        method=method,
        consistent=consistent,
        samples=samples,
    )
    return Identification.from_estimate(estimate)


class Gram:
    """Per joint j, the normal-equation blocks of its rows: G_j = W_jᵀ W_j, c_j = W_jᵀ τ_j and
    τ_jᵀ τ_j, so that any per-joint weighting is a weighted sum (no second pass over the data).
    """

    def __init__(self, W3: np.ndarray, tau: np.ndarray) -> None:
        self.G = np.einsum("njp,njq->jpq", W3, W3, optimize=True)
        self.c = np.einsum("njp,nj->jp", W3, tau, optimize=True)
        self.yy = np.einsum("nj,nj->j", tau, tau)

    def normal(self, w: np.ndarray, ind: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """WᵀΛ²W and WᵀΛ²τ with joint weights ``w``, over the columns ``ind`` (all: None)."""
        w2 = w**2
        H, g = np.einsum("j,jpq->pq", w2, self.G), w2 @ self.c
        if ind is None:
            return H, g
        return H[np.ix_(ind, ind)], g[ind]

    def residual2(self, theta: np.ndarray, ind: np.ndarray) -> np.ndarray:
        """Each joint's ‖τ_j − W_j θ‖² for base parameters ``theta``."""
        G, c = self.G[:, ind][:, :, ind], self.c[:, ind]
        r2 = self.yy - 2 * c @ theta + np.einsum("p,jpq,q->j", theta, G, theta)
        return np.maximum(r2, 0.0)


def _solve_spd(H: np.ndarray, g: np.ndarray) -> np.ndarray:
    """H⁻¹ g for a symmetric positive (semi)definite H, Jacobi-scaled for accuracy."""
    d = np.sqrt(np.maximum(np.diag(H), 1e-300))
    Hs = H / d[:, None] / d[None, :]
    x, *_ = np.linalg.lstsq(Hs, g / d, rcond=1e-14)
    return np.asarray(x / d)


def _correlation_time(res: np.ndarray, max_lag: int = 100) -> float:
    """The variance inflation of correlated residuals: 1 + 2 Σ_k ρ_k, the autocorrelations
    summed up to the first one ≤ 0 (filtered data leave neighbouring samples correlated, so
    the independent samples are fewer than the rows), averaged over the joints; ≥ 1."""
    factors = []
    for r in res.T:
        r = r - r.mean()
        var = float(r @ r)
        if var <= 0:
            continue
        total = 1.0
        for k in range(1, min(max_lag, r.size - 1)):
            rho = float(r[:-k] @ r[k:]) / var
            if rho <= 0:
                break
            total += 2 * rho
        factors.append(total)
    return max(1.0, float(np.mean(factors))) if factors else 1.0


def _excited(H: np.ndarray) -> np.ndarray:
    """Which base columns the data excite: the pivots of the unpivoted Cholesky (= QR) of the
    column-normalised normal matrix, a pivot below :data:`EXCITED_TOL` marking a column the
    data cannot tell from the columns before it."""
    d = np.sqrt(np.maximum(np.diag(H), 0.0))
    ok = d > ZERO_COLUMN * (float(d.max()) if d.size else 0.0)  # a column of rounding noise
    Hs = H / np.where(ok, d, 1.0)[:, None] / np.where(ok, d, 1.0)[None, :]
    p = H.shape[0]
    L = np.zeros((p, p))
    excited = np.zeros(p, dtype=bool)
    for k in range(p):
        pivot2 = Hs[k, k] - L[k, :k] @ L[k, :k]
        if not ok[k] or pivot2 <= EXCITED_TOL**2:
            continue
        excited[k] = True
        L[k, k] = np.sqrt(pivot2)
        L[k + 1 :, k] = (Hs[k + 1 :, k] - L[k + 1 :, :k] @ L[k, :k]) / L[k, k]
    return excited


def _weights(
    weights: str | npt.ArrayLike | None, gram: Gram, ind: np.ndarray, nv: int, n: int
) -> tuple[np.ndarray, str]:
    """The per-joint weights and the method's name."""
    if isinstance(weights, str):
        if weights != "ols":
            raise ConfigurationError(
                f"weights: expected None, 'ols' or one number per joint, got {weights!r}"
            )
        return np.ones(nv), "OLS"
    if weights is not None:
        w = np.asarray(weights, dtype=float).reshape(-1)
        if w.shape != (nv,) or not np.isfinite(w).all() or (w <= 0).any():
            raise ConfigurationError(
                f"weights: expected {nv} positive numbers (one per joint), "
                f"got {np.asarray(weights).tolist()}"
            )
        return w, "WLS (given weights)"
    H, g = gram.normal(np.ones(nv), ind)
    theta = _solve_spd(H, g)
    dof = max(n - len(ind) / nv, 1.0)
    sd = np.sqrt(gram.residual2(theta, ind) / dof)
    floor = 1e-9 * max(float(np.sqrt(gram.yy.max() / n)), 1e-300)
    return 1.0 / np.maximum(sd, floor), "WLS (weights 1/σ_j from the OLS residuals)"


def _nearest(prior: np.ndarray, basis: BaseMap, theta_b: np.ndarray) -> np.ndarray:
    """The model parameters closest to ``prior`` with base parameters ``theta_b``."""
    K = basis.K
    delta, *_ = np.linalg.lstsq(K, theta_b - K @ prior, rcond=None)
    return prior + delta
