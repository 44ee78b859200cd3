"""Base parameters: the combinations of the model's parameters that the torques determine.

Many columns of the regressor are zero (a body's motion about a fixed axis cannot show every
inertia) or combinations of others, for every motion of the arm. QR of the regressor at random
states (Gautier 1990), column by column in the model's order, separates r independent columns Y₁ from the rest,
Y₂ = Y₁ β, so that Y θ = Y₁ (θ₁ + β θ₂): the r base parameters θ_b = θ₁ + β θ₂, each named by
its combination (``link2.Iyy + 0.64·link2.m``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import qr

from pinarm.identify.regressor import Regressor

RANK_TOL = 1e-8
"""A pivot |R_kk| below this fraction of |R_00| is a structural zero (rounding, not physics)."""

NAME_TOL = 1e-9
"""A coefficient of β below this is left out of a base parameter's name (and is rounding)."""


@dataclass(frozen=True)
class BaseMap:
    """θ_b = K θ: which columns are independent and how the others fold into them.

    Attributes:
        names: each base parameter's combination of model parameters.
        independent: the indices of the independent columns (into the model's parameters).
        K: the map from the model's parameters to the base parameters, shape (r, p).
    """

    names: tuple[str, ...]
    independent: np.ndarray
    K: np.ndarray

    @property
    def rank(self) -> int:
        """r, the number of base parameters."""
        return len(self.names)


def random_states(
    regressor: Regressor, rng: np.random.Generator, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` random (q, q̇, q̈) within the arm's tangent limits, shape (n, nv) each."""
    lo, hi = regressor.arm.tangent_limits()
    nv = regressor.arm.nv
    return rng.uniform(lo, hi, (n, nv)), rng.normal(0, 1, (n, nv)), rng.normal(0, 1, (n, nv))


def base_map(regressor: Regressor, seed: int = 0) -> BaseMap:
    """The base parameters of ``regressor``'s model, from its regressor at random states."""
    names = regressor.names
    p = len(names)
    n = max(40, 4 * p // max(regressor.arm.nv, 1))
    W = regressor.matrix(*random_states(regressor, np.random.default_rng(seed), n))
    scale = np.linalg.norm(W, axis=0)
    scale[scale == 0] = 1.0
    Ws = W / scale
    # QR without pivoting, in the model's column order: column k is independent when it is not
    # in the span of the columns before it (so a later link's parameters fold into an earlier
    # link's, as in Khalil's regrouping)
    R = qr(Ws, mode="r")[0]
    diag = np.abs(np.diag(R))
    top = float(diag.max()) if diag.size else 0.0
    independent = diag > RANK_TOL * top if top > 0 else np.zeros(p, dtype=bool)
    ind, dep = np.flatnonzero(independent), np.flatnonzero(~independent)
    r = ind.size
    if dep.size:
        B = np.linalg.lstsq(Ws[:, ind], Ws[:, dep], rcond=None)[0]
        beta = B * scale[dep][None, :] / scale[ind][:, None]
    else:
        beta = np.zeros((r, 0))
    beta[np.abs(beta) < NAME_TOL] = 0.0
    K = np.zeros((r, p))
    K[np.arange(r), ind] = 1.0
    K[:, dep] = beta
    labels = tuple(_combination(names, int(i), dep, row) for i, row in zip(ind, beta, strict=True))
    return BaseMap(labels, ind, K)


def _combination(names: tuple[str, ...], i: int, dep: np.ndarray, row: np.ndarray) -> str:
    text = names[i]
    for j in np.argsort(dep):  # the folded-in parameters in column order
        c = float(row[j])
        if c == 0.0:
            continue
        sign = "−" if c < 0 else "+"
        coef = "" if abs(abs(c) - 1.0) < 1e-9 else f"{abs(c):.6g}·"
        text += f" {sign} {coef}{names[int(dep[j])]}"
    return text
