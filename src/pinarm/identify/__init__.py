"""Identification: inertial parameters and friction from recorded motion (:func:`identify`)."""

from pinarm.identify.estimate import identify
from pinarm.identify.result import Identification

__all__ = ["Identification", "identify"]
