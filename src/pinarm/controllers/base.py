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

This module is the import path of the interface; the classes live in
:mod:`pinarm.controllers.interface` (:class:`Controller`) and
:mod:`pinarm.controllers.model_based` (:class:`ModelBasedController`, :data:`PARALLEL_ROWS`).
"""

from pinarm.controllers.interface import Controller
from pinarm.controllers.interface import _nominal as _nominal
from pinarm.controllers.model_based import PARALLEL_ROWS, ModelBasedController
from pinarm.controllers.spec import GainSpec

__all__ = ["PARALLEL_ROWS", "Controller", "GainSpec", "ModelBasedController"]
