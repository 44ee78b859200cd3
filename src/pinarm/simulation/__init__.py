"""The closed-loop simulator: :func:`simulate` and its :class:`SimulationResult`; B rollouts at
once with :func:`simulate_batch` and its :class:`BatchResult`."""

from pinarm.simulation.batch import simulate_batch
from pinarm.simulation.batch_result import BatchResult
from pinarm.simulation.result import SimulationResult
from pinarm.simulation.simulate import simulate

__all__ = ["BatchResult", "SimulationResult", "simulate", "simulate_batch"]
