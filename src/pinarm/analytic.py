r"""The two-link planar arm's Euler–Lagrange model in closed form, independent of Pinocchio.

The arm moves in a vertical plane. Angle :math:`\theta_1` is link 1's angle from the horizontal,
:math:`\theta_2` is link 2's angle relative to link 1, both positive counterclockwise (raising the
arm against gravity). Link *i* has length :math:`l_i`, mass :math:`m_i` at distance
:math:`l_{ci}` from its joint and rotational inertia :math:`I_i` about its centre of mass. The paper's
arm (Table 1) has point masses at the distal ends: :math:`l_{ci} = l_i`, :math:`I_i = 0`.

Kinematics (the paper's eqs. 1–3, corrected):

.. math::

    x_1 = l_{c1} c_1,\quad y_1 = l_{c1} s_1,\quad
    x_2 = l_1 c_1 + l_{c2} c_{12},\quad y_2 = l_1 s_1 + l_{c2} s_{12}

and the equation of motion :math:`\tau = M(q)\ddot q + C(q,\dot q)\dot q + g(q)` with

.. math::

    M_{11} &= m_1 l_{c1}^2 + m_2 (l_1^2 + l_{c2}^2 + 2 l_1 l_{c2} c_2) + I_1 + I_2 \\
    M_{12} &= M_{21} = m_2 (l_{c2}^2 + l_1 l_{c2} c_2) + I_2,\qquad M_{22} = m_2 l_{c2}^2 + I_2 \\
    C &= h \begin{bmatrix} \dot\theta_2 & \dot\theta_1 + \dot\theta_2 \\ -\dot\theta_1 & 0
         \end{bmatrix},\qquad h = -m_2 l_1 l_{c2} s_2 \\
    g_1 &= (m_1 l_{c1} + m_2 l_1)\, g\, c_1 + m_2 l_{c2}\, g\, c_{12},\qquad
    g_2 = m_2 l_{c2}\, g\, c_{12}

where C comes from the Christoffel symbols of M, so that :math:`\dot M - 2C` is skew-symmetric.

The paper prints several of these terms wrongly (eq. 3, M11, M12, C11, C21, g and eqs. 17/21).
The errata and their corrections are listed once, in :data:`pinarm.study.paper.MODEL_ERRATA`;
the equations above are the corrected ones.

:func:`paper_printed_terms` evaluates the printed equations literally, so that the size of each error
can be shown as numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt


@dataclass(frozen=True)
class TwoLinkParameters:
    """Physical parameters of the two-link arm.

    Attributes:
        m1: mass of link 1 [kg].
        m2: mass of link 2 [kg].
        l1: length of link 1 [m].
        l2: length of link 2 [m].
        g: gravity [m/s²].
        lc1: distance from joint 1 to link 1's centre of mass [m]; default ``l1``.
        lc2: distance from joint 2 to link 2's centre of mass [m]; default ``l2``.
        I1: link 1's rotational inertia about its centre of mass [kg·m²].
        I2: link 2's rotational inertia about its centre of mass [kg·m²].
    """

    m1: float = 0.5
    m2: float = 0.5
    l1: float = 1.0
    l2: float = 0.8
    g: float = 9.8
    lc1: float | None = None
    lc2: float | None = None
    I1: float = 0.0
    I2: float = 0.0

    @property
    def c1(self) -> float:
        """Centre-of-mass distance of link 1 [m]."""
        return self.l1 if self.lc1 is None else self.lc1

    @property
    def c2(self) -> float:
        """Centre-of-mass distance of link 2 [m]."""
        return self.l2 if self.lc2 is None else self.lc2


PAPER = TwoLinkParameters()
"""Table 1 of the paper: m1 = m2 = 0.5 kg, l1 = 1 m, l2 = 0.8 m, g = 9.8 m/s², point masses."""


def _qv(q: npt.ArrayLike, v: npt.ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
    qa = np.asarray(q, dtype=float).reshape(2)
    va = np.zeros(2) if v is None else np.asarray(v, dtype=float).reshape(2)
    return qa, va


def mass_matrix(q: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> np.ndarray:
    """M(q), shape (2, 2) [kg·m²]."""
    qa, _ = _qv(q)
    c2 = np.cos(qa[1])
    m11 = p.m1 * p.c1**2 + p.m2 * (p.l1**2 + p.c2**2 + 2 * p.l1 * p.c2 * c2) + p.I1 + p.I2
    m12 = p.m2 * (p.c2**2 + p.l1 * p.c2 * c2) + p.I2
    m22 = p.m2 * p.c2**2 + p.I2
    return np.array([[m11, m12], [m12, m22]])


def coriolis_matrix(q: npt.ArrayLike, v: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> np.ndarray:
    """C(q, q̇) from the Christoffel symbols of M, shape (2, 2); C q̇ is in [N·m]."""
    qa, va = _qv(q, v)
    h = -p.m2 * p.l1 * p.c2 * np.sin(qa[1])
    return np.array([[h * va[1], h * (va[0] + va[1])], [-h * va[0], 0.0]])


def gravity(q: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> np.ndarray:
    """g(q) = ∂P/∂q, shape (2,) [N·m]."""
    qa, _ = _qv(q)
    c1, c12 = np.cos(qa[0]), np.cos(qa[0] + qa[1])
    g2 = p.m2 * p.c2 * p.g * c12
    return np.array([(p.m1 * p.c1 + p.m2 * p.l1) * p.g * c1 + g2, g2])


def inverse_dynamics(
    q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, p: TwoLinkParameters = PAPER
) -> np.ndarray:
    """τ = M(q) q̈ + C(q, q̇) q̇ + g(q), shape (2,) [N·m]."""
    qa, va = _qv(q, v)
    return (
        mass_matrix(qa, p) @ np.asarray(a, float) + coriolis_matrix(qa, va, p) @ va + gravity(qa, p)
    )


def forward_dynamics(
    q: npt.ArrayLike, v: npt.ArrayLike, tau: npt.ArrayLike, p: TwoLinkParameters = PAPER
) -> np.ndarray:
    """q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)), shape (2,) [rad/s²]."""
    qa, va = _qv(q, v)
    rhs = np.asarray(tau, float) - coriolis_matrix(qa, va, p) @ va - gravity(qa, p)
    return np.linalg.solve(mass_matrix(qa, p), rhs)


def positions(q: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> np.ndarray:
    """Positions of the elbow and the tip in the arm's plane, shape (2, 2): rows (x, y) [m].

    Row 0 is the end of link 1 (the elbow), row 1 the end of link 2 (the end effector).
    """
    qa, _ = _qv(q)
    elbow = p.l1 * np.array([np.cos(qa[0]), np.sin(qa[0])])
    tip = elbow + p.l2 * np.array([np.cos(qa[0] + qa[1]), np.sin(qa[0] + qa[1])])
    return np.array([elbow, tip])


def kinetic_energy(q: npt.ArrayLike, v: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> float:
    """½ q̇ᵀ M(q) q̇ [J]."""
    qa, va = _qv(q, v)
    return float(0.5 * va @ mass_matrix(qa, p) @ va)


def potential_energy(q: npt.ArrayLike, p: TwoLinkParameters = PAPER) -> float:
    """Σ mᵢ g yᵢ [J], zero with both links horizontal."""
    qa, _ = _qv(q)
    y1 = p.c1 * np.sin(qa[0])
    y2 = p.l1 * np.sin(qa[0]) + p.c2 * np.sin(qa[0] + qa[1])
    return float(p.g * (p.m1 * y1 + p.m2 * y2))


def paper_printed_terms(
    q: npt.ArrayLike, v: npt.ArrayLike, p: TwoLinkParameters = PAPER, l3: float = 0.0
) -> dict[str, np.ndarray]:
    """The paper's section II equations evaluated exactly as printed, typos included.

    Args:
        q: joint angles (θ1, θ2) [rad].
        v: joint velocities [rad/s] (the printed C uses angles where velocities belong).
        p: parameters.
        l3: the undefined length in the second printed M12 [m].

    Returns:
        ``"y2"`` (eq. 3), ``"M"`` (with the first printed M12), ``"M12_second"``,
        ``"C"`` (the printed vector C11, C21), ``"g"`` (with −sin).
    """
    qa, _ = _qv(q, v)
    t1, t2 = qa
    m1, m2, l1, l2 = p.m1, p.m2, p.l1, p.l2
    m11 = m2 * (l1**2 + 2 * l1 * p.c2 * np.cos(t2) + l2**2) + m1 * l1**2
    m12 = m2 * l1 * l2 * np.cos(t2) + m2 * l2**2
    return {
        "y2": np.array(l1 * np.sin(t2) + l2 * np.sin(t1 + t2)),
        "M": np.array([[m11, m12], [m12, m2 * l2**2]]),
        "M12_second": np.array(m2 * l1 * l2 * np.cos(t2) + m2 * l3),
        "C": np.array(
            [m2 * l1 * l2 * np.sin(t2) * (2 * t1 + t2) * t2, m2 * l1 * l2 * t1**2 * np.sin(t2)]
        ),
        "g": np.array(
            [
                -(m1 + m2) * p.g * l1 * np.sin(t1) - m2 * p.g * l2 * np.sin(t1 + t2),
                -m2 * p.g * l2 * np.sin(t1 + t2),
            ]
        ),
    }
