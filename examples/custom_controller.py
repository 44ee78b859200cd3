"""Write a controller of your own against pinarm's interface, and compare it with the PID.

A controller subclasses :class:`pinarm.Controller` and implements
``compute(t, q, v, q_d, qd_d, qdd_d) -> tau``; :func:`pinarm.simulate` binds it to the plant
(``bind(arm, torque_limit)``, which fixes its size) and calls ``compute`` every control step.
This one is a PD with gravity compensation from a model arm:

    τ = Kp (q_d − q) + Kd (q̇_d − q̇) + ĝ(q)

Run: ``python examples/custom_controller.py``
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.metrics import step_info


class GravityCompensatedPD(pinarm.Controller):
    """PD feedback plus the model's gravity torque (no integral: gravity is cancelled instead)."""

    name = "PD + gravity compensation"

    def __init__(self, model_arm: pinarm.Arm, kp: float, kd: float) -> None:
        super().__init__(nq=model_arm.nq, nv=model_arm.nv)
        self.model_arm = model_arm
        self.kp, self.kd = float(kp), float(kd)

    def compute(self, t, q, v, q_d, qd_d, qdd_d):  # type: ignore[no-untyped-def]
        """τ = Kp (q_d − q) + Kd (q̇_d − q̇) + ĝ(q), shape (nv,) [N·m]."""
        gravity = pin.computeGeneralizedGravity(self.model_arm.model, self.model_arm.data, q)
        return self.kp * (q_d - q) + self.kd * (qd_d - v) + gravity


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
