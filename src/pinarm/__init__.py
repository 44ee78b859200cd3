"""pinarm: a robot arm's rigid-body dynamics to load, check, control, measure and watch."""

from pinarm import metrics
from pinarm.arm import Arm
from pinarm.controllers import PID, ComputedTorquePD, Controller, SlidingMode, ZeroTorque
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
from pinarm.references import PickAndPlace, Quintic, Reference, Sinusoid, Step
from pinarm.robots import robot_names
from pinarm.simulation import SimulationResult, simulate

__version__ = "0.1.0"

__all__ = [  # noqa: RUF022 (plain sorted(), as tests/test_smoke.py checks)
    "Arm",
    "ComputedTorquePD",
    "ConfigurationError",
    "Controller",
    "FrameNotFound",
    "MeshNotFoundWarning",
    "NonFiniteError",
    "PID",
    "PickAndPlace",
    "PinarmError",
    "PinarmWarning",
    "Quintic",
    "Reference",
    "ShapeError",
    "SimulationResult",
    "Sinusoid",
    "SlidingMode",
    "Step",
    "URDFError",
    "UnknownRobotError",
    "ZeroTorque",
    "load_arm",
    "metrics",
    "robot_names",
    "simulate",
]
