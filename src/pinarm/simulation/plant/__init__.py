"""The plant: its model beyond the ideal arm (friction, armature, joint stops) and its stepping.

:mod:`~pinarm.simulation.plant.model` holds the options :func:`pinarm.simulate` takes
(:class:`Friction`, the stops' :class:`Event`); :mod:`~pinarm.simulation.plant.seam` the
interface of a plant stepper, and :mod:`~pinarm.simulation.plant.numpy_stepper` its reference
implementation (the tests' oracle) and :mod:`~pinarm.simulation.plant.compiled` the compiled one
(the extension ``pinarm._stepper``), the default wherever it is built.
"""

import os

from pinarm.errors import ConfigurationError
from pinarm.simulation.plant import compiled
from pinarm.simulation.plant.compiled import CompiledStepper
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

STEPPERS: dict[str, type] = {"numpy": NumpyStepper, "compiled": CompiledStepper}
"""The plant steppers by name."""


BACKEND: str | None = os.environ.get("PINARM_BACKEND") or None
"""The stepper :func:`make_stepper` picks when asked for none (``None``: :func:`default_backend`);
from the environment variable ``PINARM_BACKEND`` at import. The tests and benchmarks set it to
``"numpy"`` to run the reference stepper."""


def default_backend() -> str:
    """:data:`BACKEND` when set, else ``"compiled"`` where the extension is built (every pip
    install), else ``"numpy"`` (a bare source checkout on ``PYTHONPATH``)."""
    if BACKEND is not None:
        return BACKEND
    return "compiled" if compiled.available() else "numpy"


def make_stepper(plant: PlantRows, backend: str | None = None) -> Stepper:
    """The stepper ``backend`` (``"compiled"``, ``"numpy"``; ``None``: :func:`default_backend`)
    for ``plant``."""
    name = default_backend() if backend is None else backend
    if name not in STEPPERS:
        raise ConfigurationError(
            f"backend: expected one of {sorted(STEPPERS)} or None, got {backend!r}"
        )
    stepper: Stepper = STEPPERS[name](plant)
    return stepper


__all__ = [
    "STEPPERS",
    "VELOCITY_BOUND",
    "CompiledStepper",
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
    "default_backend",
    "make_stepper",
    "plant_model",
    "resolve_friction",
    "urdf_dynamics",
]
