""":class:`FunctionReference`: a plain function ``ref(t) -> (q_d, qd_d, qdd_d)`` as a reference."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from pinarm._validate import vector
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference, RefSample

_PARTS = ("q_d", "qd_d", "qdd_d")


class FunctionReference(Reference):
    """Adapt ``fn(t) -> (q_d, qd_d, qdd_d)`` to a :class:`Reference`.

    :func:`pinarm.simulate` wraps any callable reference that is not a :class:`Reference` in
    one. ``fn(0.0)`` is called once here: it must return three finite vectors of the same size
    n, which fixes :attr:`n` (or is checked against ``n``). Later calls turn the three parts into
    float64 arrays; their shapes are not checked again.

    Args:
        fn: the trajectory, ``fn(t [s]) -> (q_d [rad], qd_d [rad/s], qdd_d [rad/s²])``.
        n: the expected number of degrees of freedom; default the size of ``fn(0.0)``.

    Raises:
        ConfigurationError: ``fn`` is not callable or does not return three vectors.
        ShapeError: the three vectors do not have ``n`` entries.
    """

    def __init__(self, fn: Callable[[float], Any], n: int | None = None) -> None:
        if not callable(fn):
            raise ConfigurationError(
                f"reference: expected a function t -> (q_d, qd_d, qdd_d), got {type(fn).__name__}"
            )
        sample = fn(0.0)
        if not isinstance(sample, (tuple, list)) or len(sample) != 3:
            raise ConfigurationError(
                "reference(0.0): expected the tuple (q_d, qd_d, qdd_d) of three vectors, got "
                f"{type(sample).__name__}"
            )
        size = np.shape(sample[0])
        if n is None and len(size) != 1:
            raise ShapeError("reference(0.0)[0] (q_d)", (max(int(np.size(sample[0])), 1),), size)
        self.n = int(size[0]) if n is None else int(n)
        for part, value in zip(_PARTS, sample, strict=True):
            vector(value, self.n, f"reference(0.0): {part}")
        self.fn = fn

    def __call__(self, t: float) -> RefSample:
        """``fn(t)`` as a :class:`RefSample` of three float64 arrays."""
        q_d, qd_d, qdd_d = self.fn(t)
        f64 = np.float64
        return RefSample(
            np.asarray(q_d, dtype=f64),
            np.asarray(qd_d, dtype=f64),
            np.asarray(qdd_d, dtype=f64),
        )

    def __repr__(self) -> str:
        return f"FunctionReference({self.fn!r}, n={self.n})"
