"""The closed-loop simulator: :func:`simulate` and its :class:`SimulationResult`, the plant's
:class:`Friction` and :class:`Sensor`; B rollouts at once with :func:`simulate_batch` and its
:class:`BatchResult` (``simulate`` is ``simulate_batch`` at B = 1: one loop)."""

from pinarm.simulation.batch import simulate_batch
from pinarm.simulation.plant import Event, Friction
from pinarm.simulation.result import BatchResult, SimulationResult
from pinarm.simulation.sensing import Sensor
from pinarm.simulation.simulate import simulate

__all__ = [
    "BatchResult",
    "Event",
    "Friction",
    "Sensor",
    "SimulationResult",
    "simulate",
    "simulate_batch",
]
