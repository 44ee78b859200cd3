"""pinarm: a robot arm's rigid-body dynamics to load, check, control, measure and watch."""

from pinarm import metrics
from pinarm.arm import Arm
from pinarm.errors import (
    ConfigurationError,
    FrameNotFound,
    MeshNotFoundWarning,
    NonFiniteError,
    PinarmError,
    PinarmWarning,
    ShapeError,
    UnknownRobotError,
    URDFError,
)
from pinarm.loading import load_arm
from pinarm.robots import robot_names

__version__ = "0.1.0"

__all__ = [
    "Arm",
    "ConfigurationError",
    "FrameNotFound",
    "MeshNotFoundWarning",
    "NonFiniteError",
    "PinarmError",
    "PinarmWarning",
    "ShapeError",
    "URDFError",
    "UnknownRobotError",
    "load_arm",
    "metrics",
    "robot_names",
]
