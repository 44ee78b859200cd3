"""The :class:`Controller` interface: ``compute(t, q, v, ref) -> tau``, with ``bind``, ``setup``
and ``reset``.

A controller is given the time, the measured state and the reference sample
``ref = RefSample(q, v, a)`` of that time (desired position, velocity and acceleration), and returns
the joint torque. Two entry points:

- ``controller(t, q, v, ref)`` checks its inputs and returns a fresh array: for use by hand.
- ``controller.compute(t, q, v, ref)`` is the fast path :func:`pinarm.simulate` calls every
  control step: no checks, and the result may be an internal buffer that the next call overwrites.

A subclass implements :meth:`~Controller.compute`, the one abstract method. Plain functions
``f(t, q, v, ref) -> tau`` and objects that are not Controllers are adapted by
:class:`~pinarm.controllers.FunctionController`.

The lifecycle has three hooks. Before a run, :func:`pinarm.simulate` calls :meth:`~Controller.bind`
once with the plant and the actuators' torque limit: the controller checks its sizes against the
arm, learns the limit (the :class:`~pinarm.PID` uses it for integral anti-windup) and calls
:meth:`~Controller.setup` with the number of joints; then it calls :meth:`~Controller.reset`.

Joint errors are tangent vectors, :meth:`pinarm.Arm.joint_error`: plain differences ``q − q_d``
for an arm with ``nq == nv``; for an arm with continuous joints (``nq != nv``) the reference angles
are mapped to a configuration and the angle differences wrapped to (−π, π].
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample


class Controller(ABC):
    """Base class of the controllers: sizes, binding to an arm, input checks, joint errors.

    A controller whose parameters fix its size (per-joint gains, a model arm) is ready after
    ``__init__``; one built without a size gets it from :meth:`bind`, or from the first
    checked call.

    Args:
        nq: the configuration size the controller is built for, or ``None`` for any arm.
        nv: the number of degrees of freedom it is built for, or ``None`` for any arm.

    Attributes:
        name: a short label for plots and reports.
        nq: the configuration size the controller works with (``None`` until known).
        nv: the number of degrees of freedom (``None`` until known).
        s: the sliding variable of the last call, shape (nv,), for controllers that have one;
            ``None`` otherwise.
        torque_limit: the actuators' limit given to :meth:`bind`, shape (nv,) [N·m], or ``None``.
    """

    name: str = "controller"

    def __init__(self, nq: int | None = None, nv: int | None = None) -> None:
        self.nq = nq
        self.nv = nv
        self._fixed = {"nv": nv, "nq": nq}
        self.s: np.ndarray | None = None
        self.torque_limit: np.ndarray | None = None
        self._chart: Arm | None = None

    # -- the lifecycle: bind, setup, reset ------------------------------------------------------

    def bind(self, arm: Arm, torque_limit: npt.ArrayLike | None = None) -> None:
        """Prepare the controller to drive ``arm``: check sizes, learn the torque limit, then
        :meth:`setup` for ``arm.nv`` joints.

        Args:
            arm: the plant.
            torque_limit: the per-joint limit |τ_i| ≤ limit_i the simulator clips to, shape
                (nv,) [N·m], or ``None`` for unlimited actuators.

        Raises:
            ConfigurationError: the controller was built for another number of joints.
        """
        for attr, mine in self._fixed.items():
            theirs = getattr(arm, attr)
            if mine is not None and mine != theirs:
                raise ConfigurationError(
                    f"{self.name}: built for {attr} = {mine}, but the arm {arm.name!r} has "
                    f"{attr} = {theirs}; give gains (and a model arm) of the arm's size"
                )
        self.torque_limit = (
            None if torque_limit is None else vector(torque_limit, arm.nv, "torque_limit").copy()
        )
        self.nq, self.nv = arm.nq, arm.nv
        self._chart = arm if arm.nq != arm.nv else None
        self.setup(arm.nv)

    def setup(self, nv: int) -> None:  # noqa: B027 (an optional hook, not abstract)
        """Hook: broadcast the gains to ``nv`` joints and allocate buffers (default: nothing).

        Called by :meth:`bind`, and by the first checked call of a controller built without a
        size.
        """

    def reset(self) -> None:
        """Clear the internal state (integral, last time, sliding variable)."""
        self.s = None

    # -- evaluation -----------------------------------------------------------------------------

    @abstractmethod
    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """The fast path: τ without input checks.

        Args:
            t: time [s].
            q: configuration, float64 of shape (nq,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].
            ref: the reference sample: ``ref.q`` desired position, ``ref.v`` desired velocity,
                ``ref.a`` desired acceleration, each of shape (nv,). The arrays, like ``q`` and
                ``v``, are the caller's: read them, do not modify them.

        Returns:
            τ, a float64 numpy array of shape (nv,) [N·m]; it may be an internal buffer that the
            next call overwrites (:func:`pinarm.simulate` checks the type and shape once before
            the run).
        """

    def __call__(
        self,
        t: float,
        q: npt.ArrayLike,
        v: npt.ArrayLike,
        ref: tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike],
    ) -> np.ndarray:
        """The joint torque for the state (q, v) and the reference sample at time t, checked.

        Args:
            t: time [s].
            q: configuration, shape (nq,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].
            ref: ``(q_d, qd_d, qdd_d)`` (a :class:`~pinarm.RefSample` or any triple), each of
                shape (nv,).

        Returns:
            τ, shape (nv,) [N·m], a fresh array.
        """
        if self.nq is None or self.nv is None:
            if self.nv is None:
                if np.ndim(q) != 1:
                    raise ConfigurationError(
                        f"q: expected a 1-D array of joint positions, got shape {np.shape(q)}"
                    )
                self.nv = int(np.shape(q)[0])
                self.setup(self.nv)
            self.nq = self.nv
        q = vector(q, self.nq, "q")
        v = vector(v, self.nv, "v")
        if not isinstance(ref, (tuple, list)) or len(ref) != 3:
            raise ConfigurationError("ref: expected the tuple (q_d, qd_d, qdd_d) of a reference")
        sample = RefSample(
            vector(ref[0], self.nv, "q_d"),
            vector(ref[1], self.nv, "qd_d"),
            vector(ref[2], self.nv, "qdd_d"),
        )
        return np.array(self.compute(float(t), q, v, sample))

    def error(self, q: np.ndarray, q_d: np.ndarray) -> np.ndarray:
        """The position error e = q ⊖ q_d, shape (nv,): ``q − q_d``, or
        :meth:`pinarm.Arm.joint_error` for an arm with continuous joints (angles wrapped)."""
        chart = self._chart
        return q - q_d if chart is None else chart.joint_error(q, q_d)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(nv={self.nv})"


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

    def __getstate__(self) -> dict[str, object]:
        """Pickle without the scratch ``data`` and ``model`` (both rebuilt on unpickling from the
        model arm, which pickles; a model with mimic joints cannot be pickled by itself)."""
        state = dict(self.__dict__)
        del state["data"], state["model"]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self.model = self.model_arm.model
        self.data = self.model.createData()

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """M̂(q) a + ĥ(q, v) of the model arm in one RNEA call, shape (nv,) [N·m] (no checks).

        Args:
            q: configuration, shape (nq,).
            v: joint velocity, shape (nv,) [rad/s].
            a: joint acceleration, shape (nv,) [rad/s²].
        """
        return pin.rnea(self.model, self.data, q, v, a)

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """ĝ(q), the model arm's gravity torque, shape (nv,) [N·m] (no checks)."""
        return pin.computeGeneralizedGravity(self.model, self.data, q)
