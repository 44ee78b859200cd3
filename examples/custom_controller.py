"""Write a controller of your own against pinarm's interface, and compare it with the PID.

A controller subclasses :class:`pinarm.Controller` (or, when it uses a model of the arm,
:class:`pinarm.controllers.ModelBasedController`) and implements one method,
``compute(t, q, v, ref) -> tau``, where ``ref`` holds the desired position ``ref.q``, velocity
``ref.v`` and acceleration ``ref.a``. :func:`pinarm.simulate` binds it to the plant
(``bind(arm, torque_limit)``) and calls ``compute`` every control step. This one is a PD with
gravity compensation from a model arm:

    τ = Kp (q_d − q) + Kd (q̇_d − q̇) + ĝ(q)

It computes one rollout (1-D arrays); :func:`pinarm.simulate_batch` runs such a controller on a
batch one row at a time (:class:`pinarm.controllers.RowLoop`). A class that sets ``ROWS = True``
computes on rows instead, q of shape (B, nq) and τ (B, nv), as the built-in controllers do.

Run: ``python examples/custom_controller.py``
"""

from __future__ import annotations

import numpy as np

import pinarm
from pinarm.controllers import ModelBasedController
from pinarm.metrics import step_info


class GravityCompensatedPD(ModelBasedController):
    """PD feedback plus the model's gravity torque (no integral: gravity is cancelled instead)."""

    name = "PD + gravity compensation"

    def __init__(self, model_arm: pinarm.Arm, kp: float, kd: float) -> None:
        super().__init__(model_arm)
        self.kp, self.kd = float(kp), float(kd)

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: pinarm.RefSample) -> np.ndarray:
        """τ = Kp (q_d − q) + Kd (q̇_d − q̇) + ĝ(q), shape (nv,) [N·m]."""
        # self.gravity(q) evaluates the model arm with the controller's own Pinocchio data
        return self.kp * (ref.q - q) + self.kd * (ref.v - v) + self.gravity(q)


def main() -> None:
    arm = pinarm.load_arm(gravity=9.8)
    start, target = np.array([-np.pi / 2, 0.0]), np.array([np.pi / 4, np.pi / 3])
    reference = pinarm.Step(target, initial=start)
    controllers = [
        GravityCompensatedPD(arm, kp=60.0, kd=15.0),
        pinarm.PID(kp=60.0, ki=40.0, kd=15.0),
    ]
    print(f"step from {start.round(3).tolist()} to {target.round(3).tolist()} rad, 8 s")
    for controller in controllers:
        result = pinarm.simulate(arm, controller, reference, duration=8.0, q0=start)
        info = step_info(result.t, result.q, start, target)
        settle = ", ".join(f"{i.settling_time:.2f}" for i in info)
        over = ", ".join(f"{i.overshoot:.1f}" for i in info)
        final = np.abs(result.e[-1]).max()
        print(
            f"  {controller.name:28s} settling time [s]: {settle:12s} overshoot [%]: {over:12s}"
            f" final |e|: {final:.1e} rad"
        )


if __name__ == "__main__":
    main()
