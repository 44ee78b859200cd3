"""Joint-torque controllers: ``compute(t, q, v, ref) -> tau`` for a :class:`~pinarm.RefSample`
``ref``, with ``bind``, ``setup`` and ``reset``."""

from pinarm.controllers.adaptive_smc import AdaptiveSMC
from pinarm.controllers.base import Controller, GainSpec, ModelBasedController
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.function import FunctionController
from pinarm.controllers.integral_smc import IntegralSMC
from pinarm.controllers.operational_space import OperationalSpaceController
from pinarm.controllers.pid import PID
from pinarm.controllers.row_loop import OneRow, RowLoop, as_rows
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.controllers.super_twisting import SuperTwistingSMC
from pinarm.controllers.zero import ZeroTorque

__all__ = [  # noqa: RUF022 (plain sorted())
    "AdaptiveSMC",
    "ComputedTorquePD",
    "Controller",
    "FunctionController",
    "GainSpec",
    "IntegralSMC",
    "ModelBasedController",
    "OneRow",
    "OperationalSpaceController",
    "PID",
    "RowLoop",
    "SlidingMode",
    "SuperTwistingSMC",
    "ZeroTorque",
    "as_rows",
]
