"""The :class:`ModelBasedController` base class: a controller that evaluates a model arm
(RNEA on rows of rollouts, gravity) with its own Pinocchio data."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.arm.mimic import has_mimic
from pinarm.controllers.interface import Controller
from pinarm.errors import ConfigurationError

__all__ = ["PARALLEL_ROWS", "ModelBasedController"]

PARALLEL_ROWS = 4
"""From this many rows on, :meth:`ModelBasedController.inverse_dynamics` calls
``pinocchio.rneaInParallel``; below, a loop of ``rnea``. Measured by
benchmarks/bench_controllers.py (one thread, 2026-12-18): the parallel call is 0.7–0.8 × the
loop at one row and 1.4–1.6 × from four rows on (paper's arm, UR5), 3–8 × at 1024."""


class ModelBasedController(Controller):
    """A controller that computes torques on a model arm (which may differ from the plant).

    The model arm fixes the sizes, so the controller is ready after ``__init__``; :meth:`bind`
    checks that the plant has the same ``nq`` and ``nv``. The controller keeps its own
    Pinocchio ``data``, so the model arm can be the plant: subclasses evaluate the model through
    :meth:`inverse_dynamics` and :meth:`gravity`, or call Pinocchio with ``self.model`` and
    ``self.data``.

    Args:
        model_arm: the arm the controller believes it drives.

    Attributes:
        model_arm: the arm the controller believes it drives.
        model: ``model_arm``'s Pinocchio model.
        data: the controller's own Pinocchio data for ``model`` (scratch for every call).
    """

    def __init__(self, model_arm: Arm) -> None:
        if not isinstance(model_arm, Arm):
            raise ConfigurationError(
                f"model_arm: expected a pinarm.Arm (e.g. pinarm.load_arm()), got "
                f"{type(model_arm).__name__}"
            )
        super().__init__(model_arm.nq, model_arm.nv)
        self.model_arm = model_arm
        self.model: pin.Model = model_arm.model
        self.data: pin.Data = self.model.createData()
        self._chart = model_arm if model_arm.nq != model_arm.nv else None
        self._pool: pin.ModelPool | None = None
        # Pinocchio 4.1's *InParallel crash on models with mimic joints: those loop over rows
        self._parallel_ok = not has_mimic(self.model)

    def __getstate__(self) -> dict[str, object]:
        """Pickle without the scratch ``data``, ``model`` and model pool (rebuilt on unpickling
        from the model arm, which pickles; a model with mimic joints cannot be pickled by
        itself)."""
        state = dict(self.__dict__)
        del state["data"], state["model"]
        state["_pool"] = None
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self.model = self.model_arm.model
        self.data = self.model.createData()

    def _fresh(self) -> None:
        self.data = self.model.createData()
        self._pool = None

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """M̂(q) a + ĥ(q, v) of the model arm by RNEA, one row per rollout, shape (rows, nv)
        [N·m] (no checks).

        One row is one ``pinocchio.rnea`` call; more rows are
        ``pinocchio.rneaInParallel`` on :attr:`threads` threads when there are at least
        :data:`PARALLEL_ROWS` of them (and the model has no mimic joint), else a loop of
        ``rnea`` calls: the same algorithm row by row, so every row gets the numbers of one call.

        Args:
            q: configurations, shape (rows, nq).
            v: joint velocities, shape (rows, nv) [rad/s].
            a: joint accelerations, shape (rows, nv) [rad/s²].
        """
        if q.ndim == 1:  # one rollout as 1-D arrays (a ROWS = False subclass)
            return pin.rnea(self.model, self.data, q, v, a)
        return self._rnea(q, v, a)

    def _rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """:meth:`inverse_dynamics` of :attr:`rows` rows (the built-ins' fast path: one row is
        one ``rnea`` of the (nq, 1) column views, no indexing)."""
        model, data = self.model, self.data
        if self.rows == 1:
            return pin.rnea(model, data, q.T, v.T, a.T)[None]
        n = q.shape[0]
        if n >= PARALLEL_ROWS and self._parallel_ok:
            if self._pool is None:
                self._pool = pin.ModelPool(model, self.threads)
            out = np.empty((model.nv, n), order="F")
            pin.rneaInParallel(min(self.threads, n), self._pool, q.T, v.T, a.T, out)
            return out.T
        out = np.empty((n, model.nv))
        for b in range(n):
            out[b] = pin.rnea(model, data, q[b], v[b], a[b])
        return out

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """ĝ(q), the model arm's gravity torque, shape (nv,) [N·m] (no checks)."""
        return pin.computeGeneralizedGravity(self.model, self.data, q)
