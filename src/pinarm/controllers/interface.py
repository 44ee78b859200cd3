"""The :class:`Controller` base class (see :mod:`pinarm.controllers.base` for the interface:
``compute`` on rows, ``bind``/``setup``/``reset``/``select``, the gains declared in ``GAINS``)."""

from __future__ import annotations

import copy
import inspect
from abc import ABCMeta, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.controllers.spec import GainSpec, check_names, row_gains
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import RefSample

__all__ = ["Controller"]


class _Constructed(ABCMeta):
    """Calls ``_constructed()`` once ``__init__`` (of the most derived class) has returned, so a
    controller sized by its constructor gets its one-row gains and state without every
    subclass's ``__init__`` having to know whether it is the last."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        obj = super().__call__(*args, **kwargs)
        obj._constructed()
        return obj

    @property
    def __signature__(cls) -> inspect.Signature:
        """The constructor's signature (without this, ``inspect.signature(PID)`` would show
        ``__call__``'s ``(*args, **kwargs)``)."""
        sig = inspect.signature(cls.__init__)  # type: ignore[misc]
        return sig.replace(parameters=list(sig.parameters.values())[1:])


class Controller(metaclass=_Constructed):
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
        s: the sliding variable of the last call, shape (rows, nv), for controllers that have
            one; ``None`` otherwise.
        torque_limit: the actuators' limit given to :meth:`bind`, shape (nv,) or (rows, nv)
            [N·m], or ``None``.
        rows: the number of rollouts the controller computes for (1 until :meth:`bind`).
        row_gains: the gains of every rollout by name, shape (rows, nv) each (``ROWS``
            controllers; empty for the others).
    """

    name: str = "controller"
    GAINS: ClassVar[tuple[GainSpec, ...]] = ()
    """The gains, declared once: what ``gains=`` may set per rollout, and the CLI and sweeps."""
    ROWS: ClassVar[bool] = False
    """``True`` when :meth:`compute` works on rows (B, nv); ``False``: on one row (nv,)."""
    STATE: ClassVar[tuple[str, ...]] = ()
    """The attributes holding per-row state, shape (rows, ...), that :meth:`select` keeps."""

    def __init__(self, nq: int | None = None, nv: int | None = None) -> None:
        self.nq = nq
        self.nv = nv
        self._fixed = {"nv": nv, "nq": nq}
        self.s: np.ndarray | None = None
        self.torque_limit: np.ndarray | None = None
        self._chart: Arm | None = None
        self.rows = 1
        self.row_gains: dict[str, np.ndarray] = {}
        self.threads = 1

    def __init_subclass__(cls, **kwargs: Any) -> None:
        """A subclass that writes its own ``compute`` without saying ``ROWS`` computes one row
        (a user's subclass of a built-in controller keeps the 1-D interface it was written for)."""
        super().__init_subclass__(**kwargs)
        if "compute" in cls.__dict__ and "ROWS" not in cls.__dict__:
            cls.ROWS = False

    def _constructed(self) -> None:
        """After ``__init__``: a controller of known size with rows or gains gets one row of
        gains and state."""
        if (self.ROWS or self.GAINS) and self.nv is not None:
            self.set_rows(1)

    # -- the lifecycle: bind, setup, reset, select ----------------------------------------------

    def bind(
        self,
        arm: Arm,
        torque_limit: npt.ArrayLike | None = None,
        *,
        rows: int = 1,
        gains: Mapping[str, npt.ArrayLike] | None = None,
        threads: int = 1,
    ) -> None:
        """Prepare the controller to drive ``rows`` rollouts of ``arm``: check sizes, learn the
        torque limit, :meth:`setup` for ``arm.nv`` joints, build the per-rollout gains and
        :meth:`reset` the state.

        Args:
            arm: the plant.
            torque_limit: the per-joint limit |τ_i| ≤ limit_i the simulator clips to, shape
                (nv,) or (rows, nv) [N·m], or ``None`` for unlimited actuators.
            rows: the number of rollouts :meth:`compute` gets at once.
            gains: per-rollout values of the gains in ``GAINS`` by name, each of shape (rows,)
                (one value per rollout) or (rows, nv); the others keep the nominal values.
            threads: the threads a model-based law may use for a batch (Pinocchio's
                ``*InParallel``).

        Raises:
            ConfigurationError: the controller was built for another number of joints, an
                unknown gain name or a gain out of bounds, or rows > 1 for a controller that
                computes one row (wrap it in :class:`~pinarm.controllers.RowLoop`).
            ShapeError: a torque limit or a gain of the wrong shape.
        """
        rows = int(rows)
        if rows < 1:
            raise ConfigurationError(f"rows: expected a number of rollouts >= 1, got {rows}")
        if not self.ROWS and rows != 1:
            raise ConfigurationError(
                f"{type(self).__name__} computes one rollout at a time (ROWS = False); run "
                f"{rows} rollouts through pinarm.controllers.RowLoop"
            )
        for attr, mine in self._fixed.items():
            theirs = getattr(arm, attr)
            if mine is not None and mine != theirs:
                raise ConfigurationError(
                    f"{self.name}: built for {attr} = {mine}, but the arm {arm.name!r} has "
                    f"{attr} = {theirs}; give gains (and a model arm) of the arm's size"
                )
        self.torque_limit = _limit(torque_limit, arm.nv, rows)
        self.nq, self.nv = arm.nq, arm.nv
        self._chart = arm if arm.nq != arm.nv else None
        self.threads = max(1, int(threads))
        self.setup(arm.nv)
        if not self.ROWS and gains:
            check_names(type(self).__name__, self.GAINS, gains, "gains")
            raise ConfigurationError(
                f"gains: {type(self).__name__} computes one rollout at a time; give per-rollout "
                "gains through pinarm.controllers.RowLoop"
            )
        if self.ROWS or self.GAINS:
            self.set_rows(rows, gains)

    def set_rows(self, rows: int, gains: Mapping[str, npt.ArrayLike] | None = None) -> None:
        """Compute for ``rows`` rollouts with the gains ``gains`` (the others nominal): build
        :attr:`row_gains`, :meth:`derive` and :meth:`reset`."""
        nv = self.nv
        assert nv is not None
        nominal = {spec.name: _nominal(self, spec, nv) for spec in self.GAINS}
        self.row_gains = row_gains(type(self).__name__, self.GAINS, nominal, gains, rows, nv)
        self.rows = rows
        self.derive()
        self.reset()

    def derive(self) -> None:
        """Hook: compute per-row values that follow from :attr:`row_gains` (e.g. 1/Φ)."""

    def select(self, keep: npt.ArrayLike) -> None:
        """Keep only the rollouts ``keep`` (a boolean mask over the current rows): their gains,
        their torque limit and their state.

        Raises:
            ShapeError: a mask of another length.
        """
        mask = np.asarray(keep, dtype=bool)
        if mask.shape != (self.rows,):
            raise ShapeError("keep", (self.rows,), mask.shape)
        self.row_gains = {name: g[mask] for name, g in self.row_gains.items()}
        if self.torque_limit is not None and self.torque_limit.ndim == 2:
            self.torque_limit = self.torque_limit[mask]
        for attr in (*self.STATE, "s"):
            value = getattr(self, attr)
            if isinstance(value, np.ndarray) and value.ndim == 2:
                setattr(self, attr, value[mask])
        self.rows = int(mask.sum())
        self.derive()

    def with_gains(self, gains: Mapping[str, npt.ArrayLike]) -> Controller:
        """A copy of this controller whose nominal gains are ``gains`` (the others kept), one row
        of state, not bound.

        Args:
            gains: values of gains in ``GAINS`` by name, each a scalar or one per joint.

        Raises:
            ConfigurationError: an unknown name or a value out of bounds.
        """
        check_names(type(self).__name__, self.GAINS, gains, "gains")
        clone = copy.copy(self)
        clone._fresh()
        for spec in self.GAINS:
            if spec.name in gains:
                value = spec.parse(gains[spec.name])
                size = None if self.nv is None else spec.size(self.nv)
                if size is not None:
                    value = spec.nominal(value, self.nv)  # type: ignore[arg-type]
                clone._set_nominal(spec.name, value, size)
        if clone.ROWS and clone.nv is not None:
            clone.setup(clone.nv)
            clone.set_rows(1)
        return clone

    def _set_nominal(self, name: str, value: np.ndarray, size: int | None) -> None:
        """Set the nominal gain ``name`` of a copy (a subclass may keep more than the attribute)."""
        setattr(self, name, value)

    def _fresh(self) -> None:
        """Hook of :meth:`with_gains`: give a shallow copy its own scratch (Pinocchio data)."""

    def setup(self, nv: int) -> None:
        """Hook: broadcast the gains to ``nv`` joints and allocate buffers (default: nothing).

        Called by :meth:`bind`, and by the first checked call of a controller built without a
        size.
        """

    def reset(self) -> None:
        """Clear the internal state (integral, last time, sliding variable) of every row."""
        self.s = None

    # -- evaluation -----------------------------------------------------------------------------

    @abstractmethod
    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """The fast path: τ without input checks.

        For a ``ROWS`` controller every array has a leading axis of :attr:`rows` rollouts (the
        shapes below); a controller with ``ROWS = False`` gets and returns one row (no leading
        axis).

        Args:
            t: time [s].
            q: configuration, float64 of shape (rows, nq) [rad or m].
            v: joint velocity, shape (rows, nv) [rad/s].
            ref: the reference sample: ``ref.q`` desired position, ``ref.v`` desired velocity,
                ``ref.a`` desired acceleration, each of shape (rows, nv), or (nv,) when every
                rollout shares the reference. The arrays, like ``q`` and ``v``, are the
                caller's: read them, do not modify them.

        Returns:
            τ, a float64 numpy array of shape (rows, nv) [N·m]; it may be an internal buffer
            that the next call overwrites (the simulator checks the type and shape once before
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

        Raises:
            ConfigurationError: the controller is bound to more than one rollout.
        """
        if self.nq is None or self.nv is None:
            if self.nv is None:
                if np.ndim(q) != 1:
                    raise ConfigurationError(
                        f"q: expected a 1-D array of joint positions, got shape {np.shape(q)}"
                    )
                self.nv = int(np.shape(q)[0])
                self.setup(self.nv)
                if self.ROWS or self.GAINS:
                    self.set_rows(1)
            self.nq = self.nv
        if self.rows != 1:
            raise ConfigurationError(
                f"{self.name}: bound to {self.rows} rollouts; the checked call computes one "
                "(call compute() with rows, or bind(arm) again)"
            )
        q = vector(q, self.nq, "q")
        v = vector(v, self.nv, "v")
        if not isinstance(ref, (tuple, list)) or len(ref) != 3:
            raise ConfigurationError("ref: expected the tuple (q_d, qd_d, qdd_d) of a reference")
        sample = RefSample(
            vector(ref[0], self.nv, "q_d"),
            vector(ref[1], self.nv, "qd_d"),
            vector(ref[2], self.nv, "qdd_d"),
        )
        if not self.ROWS:
            return np.array(self.compute(float(t), q, v, sample))
        return np.array(self.compute(float(t), q[None], v[None], sample)[0])

    def error(self, q: np.ndarray, q_d: np.ndarray) -> np.ndarray:
        """The position error e = q ⊖ q_d, shape of ``q`` minus its configuration axis:
        ``q − q_d``, or :meth:`pinarm.Arm.joint_error` for an arm with continuous joints (angles
        wrapped; ``q_d`` of shape (nv,) is shared by every row of ``q``)."""
        chart = self._chart
        if chart is None:
            return q - q_d
        if q.ndim == 2 and q_d.ndim == 1:
            q_d = np.broadcast_to(q_d, (q.shape[0], q_d.shape[0]))
        return chart.joint_error(q, q_d)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(nv={self.nv})"


def _limit(torque_limit: npt.ArrayLike | None, nv: int, rows: int) -> np.ndarray | None:
    """A torque limit as (nv,), or (rows, nv) for one per rollout."""
    if torque_limit is None:
        return None
    if np.ndim(torque_limit) == 2:
        arr = np.array(torque_limit, dtype=np.float64)
        if arr.shape != (rows, nv):
            raise ShapeError("torque_limit (one row per rollout)", (rows, nv), arr.shape)
        return arr
    return vector(torque_limit, nv, "torque_limit").copy()


def _nominal(controller: Controller, spec: GainSpec, nv: int) -> np.ndarray:
    """The nominal value of gain ``spec`` of ``controller``, shape (size,)."""
    value = np.asarray(getattr(controller, spec.name), dtype=np.float64)
    return np.broadcast_to(value, (spec.size(nv),))
