"""Physically consistent estimates: every body's pseudo-inertia positive semidefinite.

A body's ten parameters π = (m, h, I_o) (mass, first moment h = m c, inertia about the joint frame)
are physically consistent, i.e. some mass density produces them, exactly when its pseudo-inertia

.. math::

    J = \\begin{bmatrix} \\tfrac12 \\mathrm{tr}(I_o)\\,\\mathbb 1 - I_o & h \\\\ h^T & m \\end{bmatrix}

is positive semidefinite (Wensing, Kim & Slotine 2017). The estimate is the convex problem

.. math::

    \\min_\\theta \\|A\\theta - y\\|^2 + \\|D(\\theta - \\theta_{URDF})\\|^2
    \\quad \\text{s.t.}\\quad J_b(\\theta) \\succeq 0 \\ \\forall b, \\quad
    f_v, f_c, J_a \\ge 0

(an LMI), solved here by ADMM (Boyd et al. 2011) with the projection onto the PSD cone (an
eigenvalue clip of each 4×4 J) — numpy only, no convex-solver dependency. The small prior term
D (:data:`PRIOR_WEIGHT`) fixes the directions the data do not see at the URDF's values. The
returned parameters are the projected iterate, so every J is PSD to rounding.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cho_factor, cho_solve

PRIOR_WEIGHT = 1e-3
"""The prior's rows, relative to the data's column norms: small enough to leave what the data
determine (a bias of about PRIOR_WEIGHT² relative), large enough to fix what they do not."""

MAX_ITERATIONS = 10000
"""The most ADMM iterations."""

EIG_FLOOR = 1e-12
"""The result's pseudo-inertia eigenvalues are at least this fraction of tr J (rounding would
otherwise leave −1e-17 where the optimum is on the boundary, e.g. a point mass)."""

TOLERANCE = 1e-9
"""ADMM stops when its primal and dual residuals are below this, relative."""


def pseudo_inertia(pi: np.ndarray) -> np.ndarray:
    """J of a body's ten parameters (Pinocchio's order), shape (4, 4)."""
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = pi
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    J = np.empty((4, 4))
    J[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    J[:3, 3] = J[3, :3] = (hx, hy, hz)
    J[3, 3] = m
    return J


def parameters(J: np.ndarray) -> np.ndarray:
    """The ten parameters of a pseudo-inertia (the inverse of :func:`pseudo_inertia`)."""
    sigma = J[:3, :3]
    inertia = np.trace(sigma) * np.eye(3) - sigma
    return np.array([J[3, 3], *J[:3, 3], inertia[0, 0], inertia[0, 1], inertia[1, 1],
                     inertia[0, 2], inertia[1, 2], inertia[2, 2]])  # fmt: skip


def min_eigenvalues(theta: np.ndarray, bodies: int) -> np.ndarray:
    """The smallest eigenvalue of each body's pseudo-inertia, shape (bodies,) [kg·m²]."""
    return np.array(
        [np.linalg.eigvalsh(pseudo_inertia(theta[10 * b : 10 * b + 10]))[0] for b in range(bodies)]
    )


def _pseudo_map(bodies: int, p: int, nonnegative: np.ndarray) -> np.ndarray:
    """G with G θ = (vec J_1, …, vec J_nb, the parameters that must be ≥ 0)."""
    nb = 10 * bodies
    rows = []
    for b in range(bodies):
        block = np.zeros((16, p))
        for k in range(10):
            e = np.zeros(10)
            e[k] = 1.0
            block[:, 10 * b + k] = pseudo_inertia(e).ravel()
        rows.append(block)
    idx = nb + np.flatnonzero(nonnegative)
    sel = np.zeros((idx.size, p))
    sel[np.arange(idx.size), idx] = 1.0
    return np.vstack([*rows, sel])


def _project(x: np.ndarray, bodies: int) -> np.ndarray:
    """x onto (PSD cone)^bodies × nonnegative orthant."""
    out = x.copy()
    J = x[: 16 * bodies].reshape(bodies, 4, 4)
    J = 0.5 * (J + np.transpose(J, (0, 2, 1)))
    w, V = np.linalg.eigh(J)
    out[: 16 * bodies] = np.einsum("bij,bj,bkj->bik", V, np.maximum(w, 0.0), V).ravel()
    out[16 * bodies :] = np.maximum(x[16 * bodies :], 0.0)
    return out


def solve(
    H0: np.ndarray,
    g0: np.ndarray,
    prior: np.ndarray,
    bodies: int,
    nonnegative: np.ndarray,
    start: np.ndarray,
) -> np.ndarray:
    """argmin ‖A θ − y‖² + prior term over consistent θ (bodies first, 10 each).

    Args:
        H0: AᵀA of the weighted regressor A, shape (p, p).
        g0: Aᵀy of the weighted torques y, shape (p,).
        prior: the URDF's parameters, shape (p,).
        bodies: the number of bodies (the first 10·bodies parameters).
        nonnegative: a mask over the remaining parameters that must stay ≥ 0.
        start: an unconstrained estimate; returned as it is when it is consistent already.
    """
    p, nb = H0.shape[0], 10 * bodies
    if (min_eigenvalues(start, bodies) >= 0).all() and (start[nb:][nonnegative] >= 0).all():
        return start  # the unconstrained optimum is consistent: it is the constrained one too
    col = np.sqrt(np.maximum(np.diag(H0), 0.0))
    col[col == 0] = float(col.max()) if col.size and col.max() > 0 else 1.0
    d2 = (PRIOR_WEIGHT * col) ** 2
    g0 = g0 + d2 * prior
    H0 = H0 + np.diag(d2)
    G = _pseudo_map(bodies, p, nonnegative)
    GtG = G.T @ G
    rho = float(np.trace(H0) / max(np.trace(GtG), 1e-300))
    x = start.copy()
    z = _project(G @ x, bodies)
    u = np.zeros_like(z)
    chol = cho_factor(H0 + rho * GtG)
    for it in range(MAX_ITERATIONS):
        rhs = g0 + rho * G.T @ (z - u)
        x = cho_solve(chol, rhs)
        Gx = G @ x
        z_old = z
        z = _project(Gx + u, bodies)
        u += Gx - z
        primal = float(np.linalg.norm(Gx - z))
        dual = rho * float(np.linalg.norm(G.T @ (z - z_old)))
        p_rel = primal / max(float(np.linalg.norm(Gx)), float(np.linalg.norm(z)), 1e-300)
        d_rel = dual / max(float(np.linalg.norm(g0)), 1e-300)
        if p_rel < TOLERANCE and d_rel < TOLERANCE:
            break
        if it % 50 == 49:  # residual balancing (Boyd et al. 2011, §3.4.1)
            if p_rel > 10 * d_rel:
                rho, u = 2 * rho, u / 2
            elif d_rel > 10 * p_rel:
                rho, u = rho / 2, 2 * u
            else:
                continue
            chol = cho_factor(H0 + rho * GtG)
    # the feasible point: the bodies from the projected J, the rest from x (bounded ones from z)
    theta = x.copy()
    Jz = z[: 16 * bodies].reshape(bodies, 4, 4)
    for b in range(bodies):  # eigenvalues floored at EIG_FLOOR · tr J: PSD after rounding too
        w, V = np.linalg.eigh(0.5 * (Jz[b] + Jz[b].T))
        floor = EIG_FLOOR * max(float(np.trace(Jz[b])), 0.0)
        theta[10 * b : 10 * b + 10] = parameters((V * np.maximum(w, floor)) @ V.T)
    theta[nb:][nonnegative] = z[16 * bodies :]
    return theta
