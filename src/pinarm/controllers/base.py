"""The :class:`Controller` interface: ``compute(t, q, v, ref) -> tau`` on rows of rollouts, with
``bind``, ``setup``, ``reset`` and ``select``, and the gains declared once in ``GAINS``.

A controller is given the time, the measured state and the reference sample
``ref = RefSample(q, v, a)`` of that time (desired position, velocity and acceleration), and returns
the joint torque. Two entry points:

- ``controller(t, q, v, ref)`` checks its inputs and returns a fresh array: for use by hand.
- ``controller.compute(t, q, v, ref)`` is the fast path the simulator calls every control step:
  no checks, and the result may be an internal buffer that the next call overwrites. A built-in
  controller (``ROWS = True``) computes on rows, one per rollout: q of shape (B, nq), v (B, nv),
  the reference's fields (B, nv) or (nv,) when every rollout shares it, τ (B, nv); its state
  (integrals, adaptive gains, the held s) has one row per rollout, and so may its gains.

**Gains, declared once.** Each class lists its gains in ``GAINS`` (:class:`GainSpec`: name,
shape, bounds, unit, label). :meth:`~Controller.bind` takes per-rollout values of them
(``gains={"kp": [...]}``, one value or one row per rollout) into :attr:`~Controller.row_gains`;
the constructor's attributes (``pid.kp``) keep the nominal values. The factory, the CLI's flags,
the sweep spaces and the gain search read ``GAINS``.

**One row at a time.** A subclass that leaves ``ROWS = False`` implements ``compute`` for one
rollout (1-D arrays), as before; the simulator runs a batch of it through
:class:`~pinarm.controllers.RowLoop`, one bound copy per rollout (slower: a Python call per
rollout and control step).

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

import copy
import inspect
from abc import ABCMeta, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm._validate import vector
from pinarm.arm import Arm
from pinarm.arm.mimic import has_mimic
from pinarm.controllers.spec import GainSpec, check_names, row_gains
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import RefSample

__all__ = ["Controller", "GainSpec", "ModelBasedController"]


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


PARALLEL_ROWS = 4
"""From this many rows on, :meth:`ModelBasedController.inverse_dynamics` calls
``pinocchio.rneaInParallel``; below, a loop of ``rnea``. Measured by
benchmarks/bench_controllers.py (one thread, 2026-12-18): the parallel call is 0.7–0.8 × the
loop at one row and 1.4–1.6 × from four rows on (paper's arm, UR5), 3–8 × at 1024."""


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
