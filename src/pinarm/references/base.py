"""The :class:`Reference` interface: a desired joint trajectory with analytic derivatives."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from pinarm._validate import shared_size
from pinarm.errors import ConfigurationError


class RefSample(NamedTuple):
    """One sample of a reference: what a controller is asked to track at one time.

    A tuple still, so ``q_d, qd_d, qdd_d = ref`` unpacks it.

    Attributes:
        q: desired position q_d, shape (n,) [rad or m].
        v: desired velocity q̇_d, shape (n,) [rad/s or m/s].
        a: desired acceleration q̈_d, shape (n,) [rad/s² or m/s²].
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray


class Reference(ABC):
    """A desired joint trajectory ``t -> RefSample(q_d, qd_d, qdd_d)``.

    The three arrays have shape (n,), one entry per degree of freedom: positions [rad or m],
    velocities [rad/s or m/s] and accelerations [rad/s² or m/s²], with analytic derivatives. For an
    arm whose configuration has more entries than its velocity (continuous joints, ``nq != nv``),
    ``q_d`` holds one angle per degree of freedom, measured from the neutral configuration.

    The returned arrays may be shared between calls and are read-only; copy them to modify them.

    Attributes:
        n: the number of degrees of freedom the reference is written for.
    """

    n: int

    @abstractmethod
    def __call__(self, t: float) -> RefSample:
        """The desired position, velocity and acceleration at time ``t`` [s]."""

    @property
    def start(self) -> np.ndarray:
        """Where the reference is just before t = 0, shape (n,).

        :func:`pinarm.simulate` starts the arm there (at rest) when no ``q0`` is given. It is
        ``q_d(0)`` for a continuous reference and the pose held before the step for a
        :class:`~pinarm.Step`.
        """
        return self(0.0)[0].copy()

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n={self.n})"


def common_size(arrays: dict[str, np.ndarray], n: int | None = None) -> int:
    """The joint count shared by a reference's parameters (scalars broadcast; 1 when all are
    scalars and ``n`` is not given); see :func:`pinarm._validate.shared_size`."""
    size = shared_size(arrays, n)
    if size is None:
        return 1
    if size < 1:
        raise ConfigurationError(f"a reference needs at least one joint, got n = {size}")
    return int(size)


def frozen(x: np.ndarray) -> np.ndarray:
    """``x`` marked read-only (the reference may hand the same array out again)."""
    x.flags.writeable = False
    return x
