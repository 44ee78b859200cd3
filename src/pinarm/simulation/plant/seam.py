"""The plant seam: what the one loop (:mod:`pinarm.simulation.step`) asks of a plant stepper.

The loop owns time, the controller, the reference, the sensor, the disturbance's sampling, the
recording and the failures; a stepper owns only the plant's arithmetic. Between two control
updates the torque is held, so the loop hands the stepper a whole control interval of ``n``
samples at once:

.. math::

    \\ddot q_j = \\mathrm{ABA}\\big(q_j, \\dot q_j,\\ \\tau + \\tau_{ext,j} + \\tau_f(\\dot q_j)\\big)

integrated by RK4 (friction at every stage, the configuration moved along ``pin.integrate``)
or semi-implicit Euler, then clamped at the joint stops. :class:`NumpyStepper` (in
:mod:`pinarm.simulation.plant.numpy_stepper`) is the reference implementation and the tests'
oracle; a compiled stepper takes the same :class:`PlantRows` and answers
:meth:`Stepper.step_interval` with the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np
import pinocchio as pin

VELOCITY_BOUND = 1e6
"""A joint speed beyond this [rad/s or m/s] counts as a blow-up and stops the rollout."""


@dataclass(frozen=True)
class FrictionRows:
    """Joint friction per row, τ_f(q̇) = −b q̇ − F_c tanh(q̇ / v_s); each array (B, nv).

    Attributes:
        viscous: b [N·m·s/rad], ≥ 0.
        coulomb: F_c [N·m], ≥ 0.
        v_s: the smoothing speed [rad/s], > 0.
    """

    viscous: np.ndarray
    coulomb: np.ndarray
    v_s: np.ndarray


@dataclass(frozen=True)
class StopRows:
    """The joint stops (the same for every row: they are the arm's), per configuration entry.

    After every step, q is clamped to [lower, upper] and the velocity of a clamped coordinate
    that points out of the range is set to 0 (a perfectly inelastic stop).

    Attributes:
        lower: (nq,), −inf where a coordinate has no stop.
        upper: (nq,), +inf where a coordinate has no stop.
        v_index: (nq,) intp, the velocity entry of each limited coordinate, −1 for none.
    """

    lower: np.ndarray
    upper: np.ndarray
    v_index: np.ndarray


@dataclass(frozen=True)
class PlantRows:
    """Everything a stepper needs about the plants of B rows, fixed for a run.

    Attributes:
        models: the distinct plant models (armature included), one per group.
        group: (B,) intp, the model of each row.
        integrator: ``"rk4"`` or ``"euler"`` (semi-implicit: v first, then q with the new v).
        dt: the integration step [s].
        friction: τ_f per row, or ``None`` for none.
        stops: the joint stops, or ``None`` for none.
        threads: how many threads the stepper may use over rows.
    """

    models: tuple[pin.Model, ...]
    group: np.ndarray
    integrator: str
    dt: float
    friction: FrictionRows | None = None
    stops: StopRows | None = None
    threads: int = 1


class Interval(NamedTuple):
    """What :meth:`Stepper.step_interval` returns.

    Attributes:
        q: (b, nq) the state after the interval's last step (the next interval's sample 0);
            with ``advance=False``, the state of the last sample.
        v: (b, nv) likewise.
        failed: ``None`` when no row blew up, else (b,) intp: 0 for a row that did not, j ≥ 1
            for a row whose state after step j (sample j) is non-finite or has a speed beyond
            :data:`VELOCITY_BOUND`; that state is written (``Q[j]``/``V[j]``, or ``q``/``v`` when
            j = n) and the row is not stepped further (its later samples are unspecified).
        hits: (k, 3) intp rows ``(j, row, iq)``: configuration entry iq of row ``row`` was
            clamped at sample j ≥ 1 (every clamp, not only the first of a contact).
        hit_v: (k,) the clamped joint's velocity before the reset [rad/s or m/s].
    """

    q: np.ndarray
    v: np.ndarray
    failed: np.ndarray | None
    hits: np.ndarray
    hit_v: np.ndarray


class Stepper(Protocol):
    """A plant stepper: built once per run from a :class:`PlantRows`."""

    def set_rows(self, rows: np.ndarray) -> None:
        """The rows still running, (b,) intp, increasing, indices into ``PlantRows.group``
        (after failures); the next calls' arrays have these b rows, in this order."""

    def step_interval(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        ext: np.ndarray | None,
        n: int,
        advance: bool,
        Q: np.ndarray,
        V: np.ndarray,
        A: np.ndarray,
        F: np.ndarray | None,
        at: int = 0,
    ) -> Interval:
        """Step the active rows through one control interval of ``n`` samples.

        Args:
            q: (b, nq) configurations at sample 0 (float64, C order; not modified).
            v: (b, nv) velocities at sample 0.
            tau: (b, nv) the held actuator torque [N·m] (already clipped).
            ext: (n, b, nv) the disturbance at each sample, held over its step, or ``None``.
            n: samples in the interval, ≥ 1.
            advance: take n steps (``True``) or n − 1 (the run's final sample is the last).
            Q: (≥ at + n, b, nq) out: the configuration at each sample (Q[at] = q).
            V: (n, b, nv) out: the velocity at each sample.
            A: (n, b, nv) out: ABA at each sample's state, with the plant torque
                τ + τ_ext,j + τ_f(v_j).
            F: (n, b, nv) out: τ_f(v_j), or ``None`` (required when the plant has friction).
            at: sample j goes to ``Q[at + j]`` (and V, A, F): the caller may pass its whole
                (N, b, ·) record and the interval's first sample.

        Returns:
            The :class:`Interval`.
        """
        ...
