"""The closed-loop simulator: :func:`simulate` and its :class:`SimulationResult`."""

from pinarm.simulation.result import SimulationResult
from pinarm.simulation.simulate import simulate

__all__ = ["SimulationResult", "simulate"]
