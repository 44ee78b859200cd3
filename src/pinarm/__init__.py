"""pinarm: a robot arm's rigid-body dynamics to load, check, control, measure and watch."""

import sys

from pinarm import metrics, tuning
from pinarm._version import __version__ as __version__
from pinarm.arm import Arm, load_arm, robot_names
from pinarm.controllers import (
    PID,
    AdaptiveSMC,
    ComputedTorquePD,
    Controller,
    FunctionController,
    IntegralSMC,
    OperationalSpaceController,
    SlidingMode,
    SuperTwistingSMC,
    ZeroTorque,
)
from pinarm.errors import (
    ConfigurationError,
    FrameNotFound,
    MeshLoadWarning,
    MeshNotFoundWarning,
    NonFiniteError,
    PhysicsWarning,
    PinarmError,
    PinarmWarning,
    ShapeError,
    UnknownRobotError,
    URDFError,
    URDFWarning,
)
from pinarm.references import (
    CartesianPickAndPlace,
    FunctionReference,
    PickAndPlace,
    Quintic,
    Reference,
    RefSample,
    Sinusoid,
    Step,
)
from pinarm.simulation import (
    BatchResult,
    Friction,
    Sensor,
    SimulationResult,
    simulate,
    simulate_batch,
)

design = tuning.design
"""``pinarm.design`` is :mod:`pinarm.tuning.design` under its earlier name (gains from a spec)."""
sys.modules[f"{__name__}.design"] = design  # ``import pinarm.design`` finds it too

_LAZY = ("analytic", "study", "sweep", "viz")
"""Subpackages imported on first use (``pinarm.viz`` loads meshcat, ``pinarm.study`` matplotlib;
``pinarm.sweep`` is also callable: ``pinarm.sweep(...)`` is :func:`pinarm.sweep.sweep`)."""


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        return importlib.import_module(f"pinarm.{name}")
    raise AttributeError(f"module 'pinarm' has no attribute {name!r}")


__all__ = [  # noqa: RUF022 (plain sorted(), as tests/test_smoke.py checks)
    "AdaptiveSMC",
    "Arm",
    "BatchResult",
    "CartesianPickAndPlace",
    "ComputedTorquePD",
    "ConfigurationError",
    "Controller",
    "FrameNotFound",
    "Friction",
    "FunctionController",
    "FunctionReference",
    "IntegralSMC",
    "MeshLoadWarning",
    "MeshNotFoundWarning",
    "NonFiniteError",
    "OperationalSpaceController",
    "PID",
    "PhysicsWarning",
    "PickAndPlace",
    "PinarmError",
    "PinarmWarning",
    "Quintic",
    "RefSample",
    "Reference",
    "Sensor",
    "ShapeError",
    "SimulationResult",
    "Sinusoid",
    "SlidingMode",
    "Step",
    "SuperTwistingSMC",
    "URDFError",
    "URDFWarning",
    "UnknownRobotError",
    "ZeroTorque",
    "design",
    "load_arm",
    "metrics",
    "robot_names",
    "simulate",
    "simulate_batch",
    "sweep",
    "tuning",
]
