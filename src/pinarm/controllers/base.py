"""The :class:`Controller` interface: ``controller(t, q, v, ref) -> tau``, with ``reset()``.

A controller is called with the time, the measured state and the reference sample
``ref = (q_d, qd_d, qdd_d)`` of that time, and returns the joint torque. Two entry points:

- ``controller(t, q, v, ref)`` checks its inputs and returns a fresh array: for use by hand.
- ``controller.compute(t, q, v, q_d, qd_d, qdd_d)`` is the fast path :func:`pinarm.simulate`
  calls every control step: no checks, and the result may be an internal buffer that the next
  call overwrites.

A subclass implements either: ``compute`` (then ``__call__`` checks the inputs and calls it), or
its own ``__call__(t, q, v, ref)`` (then ``compute`` calls it); a subclass with neither cannot
be instantiated. Functions and objects that are not Controllers are wrapped by
:class:`~pinarm.controllers.FunctionController`.

Before a run, :func:`pinarm.simulate` calls :meth:`Controller.bind` once with the plant and the
actuators' torque limit: the controller checks its sizes against the arm and learns the limit
(the :class:`~pinarm.PID` uses it for integral anti-windup). Then it calls :meth:`reset`.

Joint errors are tangent vectors: for an arm with ``nq == nv`` they are plain differences
``q − q_d``; for an arm with continuous joints (``nq != nv``) the controller maps the reference
angles to a configuration, ``q_d ↦ integrate(neutral, q_d)``, and takes Pinocchio's
``difference``, which wraps angles to (−π, π].
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import vector
from pinarm.errors import ConfigurationError, ShapeError

if TYPE_CHECKING:
    from pinarm.arm import Arm


class Controller:
    """Base class of the controllers: sizes, binding to an arm, input checks, joint errors.

    Attributes:
        name: a short label for plots and reports.
        nq: the configuration size the controller works with (``None`` until known).
        nv: the number of degrees of freedom (``None`` until known).
        s: the sliding variable of the last call, shape (nv,), for controllers that have one;
            ``None`` otherwise.
        torque_limit: the actuators' limit given to :meth:`bind`, shape (nv,) [N·m], or ``None``.
    """

    name: str = "controller"

    def __new__(cls, *args: Any, **kwargs: Any) -> Controller:
        if cls.compute is Controller.compute and cls.__call__ is Controller.__call__:
            raise TypeError(
                f"{cls.__name__} is a Controller without a control law: implement "
                "compute(self, t, q, v, q_d, qd_d, qdd_d) -> tau (the fast path) or "
                "__call__(self, t, q, v, ref) -> tau"
            )
        return super().__new__(cls)

    def __init__(self, nq: int | None = None, nv: int | None = None) -> None:
        self.nq = nq
        self.nv = nv
        self._fixed = {"nv": nv, "nq": nq}
        self.s: np.ndarray | None = None
        self.torque_limit: np.ndarray | None = None
        self._model: Any = None
        self._neutral: np.ndarray | None = None
        self._ready = False

    # -- sizes and binding ----------------------------------------------------------------------

    def bind(self, arm: Arm, torque_limit: npt.ArrayLike | None = None) -> None:
        """Prepare the controller to drive ``arm``: check sizes, learn the torque limit.

        Args:
            arm: the plant.
            torque_limit: the per-joint limit |τ_i| ≤ limit_i the simulator clips to, shape
                (nv,) [N·m], or ``None`` for unlimited actuators.

        Raises:
            ShapeError: the controller was built for another number of joints.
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
        self._prepare(arm.model)

    def _prepare(self, model: Any) -> None:
        """Fix the sizes from ``model`` and set up the joint-error chart and the buffers."""
        self.nq, self.nv = int(model.nq), int(model.nv)
        if self.nq != self.nv:
            self._model = model
            self._neutral = np.array(pin.neutral(model))
        else:
            self._model, self._neutral = None, None
        self._setup(self.nv)
        self._ready = True

    def _setup(self, nv: int) -> None:
        """Hook: broadcast the gains to ``nv`` joints and allocate buffers."""

    def reset(self) -> None:
        """Clear the internal state (integral, last time, sliding variable)."""
        self.s = None

    # -- evaluation -----------------------------------------------------------------------------

    def __call__(
        self,
        t: float,
        q: npt.ArrayLike,
        v: npt.ArrayLike,
        ref: tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike],
    ) -> np.ndarray:
        """The joint torque for the state (q, v) and the reference sample at time t.

        Args:
            t: time [s].
            q: configuration, shape (nq,) [rad or m].
            v: joint velocity, shape (nv,) [rad/s].
            ref: ``(q_d, qd_d, qdd_d)``, each of shape (nv,).

        Returns:
            τ, shape (nv,) [N·m], a fresh array.
        """
        if not self._ready:
            if self.nv is None and np.ndim(q) != 1:
                raise ConfigurationError(
                    f"q: expected a 1-D array of joint positions, got shape {np.shape(q)}"
                )
            n = self.nv if self.nv is not None else int(np.shape(q)[0])
            self.nq = self.nv = n
            self._setup(n)
            self._ready = True
        assert self.nq is not None and self.nv is not None
        q = vector(q, self.nq, "q")
        v = vector(v, self.nv, "v")
        if not isinstance(ref, (tuple, list)) or len(ref) != 3:
            raise ConfigurationError("ref: expected the tuple (q_d, qd_d, qdd_d) of a reference")
        q_d = vector(ref[0], self.nv, "q_d")
        qd_d = vector(ref[1], self.nv, "qd_d")
        qdd_d = vector(ref[2], self.nv, "qdd_d")
        return np.array(self.compute(float(t), q, v, q_d, qd_d, qdd_d))

    def compute(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        q_d: np.ndarray,
        qd_d: np.ndarray,
        qdd_d: np.ndarray,
    ) -> np.ndarray:
        """The fast path: τ without input checks.

        Args:
            t: time [s].
            q: configuration, float64 of shape (nq,).
            v: joint velocity, shape (nv,) [rad/s].
            q_d: desired position, shape (nv,) (read-only; do not modify).
            qd_d: desired velocity, shape (nv,).
            qdd_d: desired acceleration, shape (nv,).

        Returns:
            τ, a float64 numpy array of shape (nv,) [N·m]; it may be an internal buffer that the
            next call overwrites (:func:`pinarm.simulate` checks the type and shape once before
            the run). The default calls a subclass's own ``__call__(t, q, v, ref)``.
        """
        return np.asarray(self(t, q, v, (q_d, qd_d, qdd_d)), dtype=np.float64)

    def error(self, q: np.ndarray, q_d: np.ndarray) -> np.ndarray:
        """The position error e = q ⊖ q_d, shape (nv,): ``q − q_d``, or Pinocchio's
        ``difference`` for an arm with continuous joints (angles wrapped to (−π, π])."""
        if self._model is None:
            return q - q_d
        return np.asarray(
            pin.difference(self._model, pin.integrate(self._model, self._neutral, q_d), q)
        )

    def __repr__(self) -> str:
        return f"{type(self).__name__}(nv={self.nv})"


def gains(value: npt.ArrayLike, name: str, *, positive: bool = False) -> np.ndarray:
    """A gain as a float array of ndim 0 (scalar) or 1 (per joint), checked ≥ 0 (or > 0)."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(f"{name}: expected a number or one number per joint") from err
    if arr.ndim > 1:
        raise ShapeError(name, (arr.shape[0],), arr.shape)
    if not np.isfinite(arr).all():
        raise ConfigurationError(f"{name}: every entry must be a finite number, got {arr.tolist()}")
    bound = "> 0" if positive else ">= 0"
    if (arr <= 0).any() if positive else (arr < 0).any():
        raise ConfigurationError(f"{name}: every entry must be {bound}, got {arr.tolist()}")
    return arr


def gain_size(*arrays: tuple[str, np.ndarray]) -> int | None:
    """The joint count shared by the per-joint gains, ``None`` if all are scalars."""
    n: int | None = None
    first = ""
    for name, arr in arrays:
        if arr.ndim == 1:
            if n is None:
                n, first = arr.shape[0], name
            elif arr.shape[0] != n:
                raise ShapeError(
                    f"{name} (per-joint gains must agree, {first} has {n})", (n,), arr.shape
                )
    return n


def broadcast(arr: np.ndarray, n: int, name: str) -> np.ndarray:
    """A gain broadcast to shape (n,); a per-joint gain of the wrong size is a ShapeError."""
    if arr.ndim == 1 and arr.shape[0] != n:
        raise ShapeError(name, (n,), arr.shape)
    return np.broadcast_to(arr, (n,)).copy()


class ModelBasedController(Controller):
    """A controller that computes torques on a model arm (which may differ from the plant).

    The model arm fixes the sizes; :meth:`bind` checks that the plant has the same ``nq`` and
    ``nv``. The controller keeps its own Pinocchio ``Data``, so the model arm can be the plant.

    Attributes:
        model_arm: the arm the controller believes it drives.
    """

    def __init__(self, model_arm: Arm) -> None:
        from pinarm.arm import Arm

        if not isinstance(model_arm, Arm):
            raise ConfigurationError(
                f"model_arm: expected a pinarm.Arm (e.g. pinarm.load_arm()), got "
                f"{type(model_arm).__name__}"
            )
        super().__init__(model_arm.nq, model_arm.nv)
        self.model_arm = model_arm
        self._pin_model = model_arm.model
        self._pin_data = model_arm.model.createData()

    def _finish_init(self) -> None:
        """Set up sizes and buffers from the model arm (call at the end of ``__init__``)."""
        self._prepare(self._pin_model)
