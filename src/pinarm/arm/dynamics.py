"""The dynamics terms and the frame kinematics of an :class:`~pinarm.arm.Arm` (a base class of it).

M(q) by CRBA, h(q, v) and τ by RNEA, g(q), C(q, v), the acceleration by ABA, the energies, and
frame positions by forward kinematics. Each method takes a configuration (nq,) or joint positions
(nv,), checks its inputs and returns a fresh array (see :class:`~pinarm.arm.Arm`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import finite_result, vector

if TYPE_CHECKING:
    from pinarm.arm.mimic import Mimic


class DynamicsTerms:
    """The dynamics terms and frame kinematics, as :class:`~pinarm.arm.Arm`'s methods.

    :class:`~pinarm.arm.Arm` provides the model, its data and the configuration chart that the
    methods use.
    """

    model: pin.Model
    data: pin.Data
    nv: int
    _mimic: Mimic | None
    _aba: Callable[[pin.Model, pin.Data, np.ndarray, np.ndarray, np.ndarray], np.ndarray]
    _ee_id: int

    if TYPE_CHECKING:

        def as_configuration(self, q: npt.ArrayLike) -> np.ndarray: ...

        def frame_id(self, frame: str) -> int: ...

    # -- dynamics terms -------------------------------------------------------------------------

    def mass_matrix(self, q: npt.ArrayLike) -> np.ndarray:
        """The joint-space inertia matrix M(q) by CRBA: symmetric positive definite, (nv, nv).

        Args:
            q: configuration (nq,) or joint positions (nv,) [rad or m].

        Returns:
            M(q) [kg·m² for revolute joints].

        Examples:
            The paper's arm (m1 = m2 = 0.5 kg at the tips of l1 = 1 m, l2 = 0.8 m) stretched
            out: M11 = m1 l1² + m2 (l1 + l2)², M12 = m2 (l2² + l1 l2), M22 = m2 l2².

            >>> import pinarm
            >>> pinarm.load_arm().mass_matrix([0.0, 0.0]).round(4).tolist()
            [[2.12, 0.72], [0.72, 0.32]]
        """
        # Pinocchio's binding fills the lower triangle, which the C++ CRBA leaves untouched
        return finite_result(pin.crba(self.model, self.data, self.as_configuration(q)), "M(q)")

    def bias(self, q: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """The bias torque h(q, v) = C(q, v) v + g(q), by RNEA at zero acceleration, shape (nv,).

        Args:
            q: configuration (nq,) or joint positions (nv,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].

        Returns:
            h [N·m].
        """
        q = self.as_configuration(q)
        v = vector(v, self.nv, "v")
        return finite_result(pin.nonLinearEffects(self.model, self.data, q, v), "h(q, v)")

    def gravity(self, q: npt.ArrayLike) -> np.ndarray:
        """The generalized gravity torque g(q) = ∂P/∂q, shape (nv,) [N·m].

        Examples:
            The paper's arm stretched out: g1 = (m1 l1 + m2 (l1 + l2)) g, g2 = m2 l2 g; both
            halve when it is raised by 60°.

            >>> import math, pinarm
            >>> arm = pinarm.load_arm(gravity=9.8)
            >>> arm.gravity([0.0, 0.0]).round(4).tolist()
            [13.72, 3.92]
            >>> arm.gravity([math.pi / 3, 0.0]).round(4).tolist()
            [6.86, 1.96]
        """
        q = self.as_configuration(q)
        return finite_result(pin.computeGeneralizedGravity(self.model, self.data, q), "g(q)")

    def coriolis_matrix(self, q: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """The Coriolis matrix C(q, v), shape (nv, nv), with Ṁ − 2C skew-symmetric.

        ``C(q, v) @ v`` is the Coriolis and centrifugal torque [N·m].
        """
        q = self.as_configuration(q)
        v = vector(v, self.nv, "v")
        if self._mimic is not None:
            return finite_result(self._mimic.coriolis_matrix(q, v), "C(q, v)")
        return finite_result(pin.computeCoriolisMatrix(self.model, self.data, q, v), "C(q, v)")

    def inverse_dynamics(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> np.ndarray:
        """The torque τ = M(q) a + C(q, v) v + g(q) by RNEA, shape (nv,) [N·m].

        Args:
            q: configuration (nq,) or joint positions (nv,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].
            a: joint acceleration, shape (nv,) [rad/s²].
        """
        q = self.as_configuration(q)
        v = vector(v, self.nv, "v")
        a = vector(a, self.nv, "a")
        return finite_result(pin.rnea(self.model, self.data, q, v, a), "tau")

    def forward_dynamics(
        self, q: npt.ArrayLike, v: npt.ArrayLike, tau: npt.ArrayLike
    ) -> np.ndarray:
        """The acceleration a = M(q)⁻¹ (τ − C(q, v) v − g(q)) by ABA, shape (nv,) [rad/s²].

        Args:
            q: configuration (nq,) or joint positions (nv,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].
            tau: joint torque, shape (nv,) [N·m].
        """
        q = self.as_configuration(q)
        v = vector(v, self.nv, "v")
        tau = vector(tau, self.nv, "tau")
        return finite_result(np.asarray(self._aba(self.model, self.data, q, v, tau)), "a")

    def kinetic_energy(self, q: npt.ArrayLike, v: npt.ArrayLike) -> float:
        """The kinetic energy ½ vᵀ M(q) v [J]."""
        q = self.as_configuration(q)
        v = vector(v, self.nv, "v")
        if self._mimic is not None:
            energy = np.array([0.5 * float(v @ self.mass_matrix(q) @ v)])
        else:
            energy = np.array([pin.computeKineticEnergy(self.model, self.data, q, v)])
        return float(finite_result(energy, "kinetic energy")[0])

    def potential_energy(self, q: npt.ArrayLike) -> float:
        """The gravitational potential energy Σ mᵢ g zᵢ [J], zero at height z = 0."""
        q = self.as_configuration(q)
        if self._mimic is not None:
            return self._mimic.potential_energy(q)
        return float(pin.computePotentialEnergy(self.model, self.data, q))

    # -- kinematics -----------------------------------------------------------------------------

    def frame_position(self, q: npt.ArrayLike, frame: str) -> np.ndarray:
        """The position of a frame's origin in the world, shape (3,) [m]."""
        fid = self.frame_id(frame)
        return self._frame_position(self.as_configuration(q), fid)

    def end_effector_position(self, q: npt.ArrayLike) -> np.ndarray:
        """The position of the end-effector frame (``ee_frame``) in the world, shape (3,) [m]."""
        return self._frame_position(self.as_configuration(q), self._ee_id)

    def _frame_position(self, q: np.ndarray, fid: int) -> np.ndarray:
        pin.forwardKinematics(self.model, self.data, q)
        return np.array(pin.updateFramePlacement(self.model, self.data, fid).translation)
