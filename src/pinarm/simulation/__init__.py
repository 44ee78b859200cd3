"""The closed-loop simulator: :func:`simulate` and its :class:`SimulationResult`, and the plant's
:class:`Friction` and :class:`Sensor`."""

from pinarm.simulation.plant import Event, Friction
from pinarm.simulation.result import SimulationResult
from pinarm.simulation.sensing import Sensor
from pinarm.simulation.simulate import simulate

__all__ = ["Event", "Friction", "Sensor", "SimulationResult", "simulate"]
