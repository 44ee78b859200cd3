"""Sweeps: thousands of closed-loop rollouts as batches, their metrics as a table, gain search.

The package is callable: ``pinarm.sweep(arm, controller, reference, duration, ...)`` is
:func:`sweep` (``pinarm.sweep.sweep``), and ``pinarm.sweep.Space`` etc. are its pieces.

>>> import pinarm
>>> from pinarm.sweep import Grid, Space, Uniform, sweep
>>> arm = pinarm.load_arm()
>>> smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
>>> space = Space({"k": Grid([10.0, 20.0]), "payload": Uniform(0.0, 1.0)}, n=2, seed=0)
>>> result = sweep(arm, smc, pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0]), 1.0,
...                q0=[-1.5708, 0.0], space=space, metrics=["peak_torque"])
>>> result.table[["k", "payload", "peak_torque"]].shape
(4, 3)
"""

import sys
import types
from typing import Any

from pinarm.sweep.metrics import METRICS, batch_metrics, step_response
from pinarm.sweep.pareto import pareto_mask
from pinarm.sweep.result import SweepResult
from pinarm.sweep.run import SweepInterrupted, sweep
from pinarm.sweep.space import Grid, LogUniform, Normal, Space, Uniform

__all__ = [
    "METRICS",
    "Grid",
    "LogUniform",
    "Normal",
    "Space",
    "SweepInterrupted",
    "SweepResult",
    "Uniform",
    "batch_metrics",
    "pareto_mask",
    "step_response",
    "sweep",
]


class _CallableModule(types.ModuleType):
    """``pinarm.sweep`` itself: calling the package runs :func:`sweep`."""

    def __call__(self, *args: Any, **kwargs: Any) -> SweepResult:
        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
