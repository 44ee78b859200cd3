"""Identification: inertial parameters and friction from recorded motion, and the excitation
that records it.

The package is callable: ``pinarm.identify(arm, data, ...)`` is :func:`identify`
(``pinarm.identify.identify``); :class:`Excitation` (also ``pinarm.Excitation``) is the
optimised trajectory to record.

>>> import pinarm
>>> arm = pinarm.load_arm()
>>> run = pinarm.simulate(arm, pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0),
...                       pinarm.Sinusoid([1.0, 0.8], [0.3, 0.5]), 10.0, dt=2e-3)
>>> ident = pinarm.identify(arm, run, friction="none")
>>> ident.base_parameters["name"].tolist()[:3]
['link1.mx + link2.m', 'link1.mz', 'link1.Iyy + link2.m']
>>> bool(abs(ident.base_parameters["value"][0] - 1.0) < 1e-9)  # m1 l1 + m2 l1 = 0.5 + 0.5
True
"""

import sys
import types
from typing import Any

from pinarm.identify.estimate import identify
from pinarm.identify.excitation import Excitation
from pinarm.identify.result import Identification

__all__ = ["Excitation", "Identification", "identify"]


class _CallableModule(types.ModuleType):
    """``pinarm.identify`` itself: calling the package runs :func:`identify`."""

    def __call__(self, *args: Any, **kwargs: Any) -> Identification:
        return identify(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
