"""The plant: its model beyond the ideal arm (friction, armature, joint stops) and its stepping.

:mod:`~pinarm.simulation.plant.model` holds the options :func:`pinarm.simulate` takes
(:class:`Friction`, the stops' :class:`Event`); :mod:`~pinarm.simulation.plant.seam` the
interface of a plant stepper, and :mod:`~pinarm.simulation.plant.numpy_stepper` its reference
implementation.
"""

from pinarm.simulation.plant.model import (
    Event,
    Friction,
    FrictionLaw,
    PlantFriction,
    Stops,
    plant_model,
    resolve_friction,
    urdf_dynamics,
)
from pinarm.simulation.plant.numpy_stepper import NumpyStepper
from pinarm.simulation.plant.seam import (
    VELOCITY_BOUND,
    FrictionRows,
    Interval,
    PlantRows,
    Stepper,
    StopRows,
)

STEPPERS = {"numpy": NumpyStepper}
"""The plant steppers by name (a compiled one registers here)."""


def make_stepper(plant: PlantRows, backend: str = "numpy") -> Stepper:
    """The stepper ``backend`` for ``plant``."""
    return STEPPERS[backend](plant)


__all__ = [
    "STEPPERS",
    "VELOCITY_BOUND",
    "Event",
    "Friction",
    "FrictionLaw",
    "FrictionRows",
    "Interval",
    "NumpyStepper",
    "PlantFriction",
    "PlantRows",
    "Stepper",
    "StopRows",
    "Stops",
    "make_stepper",
    "plant_model",
    "resolve_friction",
    "urdf_dynamics",
]
