""":class:`FunctionController`: a plain function ``f(t, q, v, ref) -> tau`` as a controller."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from pinarm.controllers.interface import Controller
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample


class FunctionController(Controller):
    """Adapt ``fn(t, q, v, ref) -> tau`` (and an optional ``fn.reset()``) to a :class:`Controller`.

    :func:`pinarm.simulate` wraps any callable controller that is not a :class:`Controller` in
    one: a plain function, or an object with ``__call__(t, q, v, ref)`` and ``reset()``.

    Every call passes the :class:`~pinarm.RefSample` ``ref = (q_d, qd_d, qdd_d)`` (a tuple, with
    the fields ``ref.q``, ``ref.v`` and ``ref.a``) and turns the returned torque into a float64
    array (a list or an int array is fine). ``q``, ``v`` and the reference arrays are the
    simulator's own: read them, do not modify them.

    Args:
        fn: the control law, ``fn(t [s], q (nq,), v (nv,), (q_d, qd_d, qdd_d)) -> tau (nv,)``
            [N·m]; if it has a ``reset()`` method, :meth:`reset` calls it.
        name: a label for plots and reports; default the function's (or class's) name.
    """

    def __init__(self, fn: Callable[..., Any], name: str | None = None) -> None:
        if not callable(fn):
            raise ConfigurationError(
                f"controller: expected a function (t, q, v, ref) -> tau, got {type(fn).__name__}"
            )
        super().__init__()
        self.fn = fn
        reset = getattr(fn, "reset", None)
        self._reset = reset if callable(reset) else None
        self.name = name or getattr(fn, "__name__", None) or type(fn).__name__

    def reset(self) -> None:
        """Call the wrapped object's ``reset()``, if it has one."""
        super().reset()
        if self._reset is not None:
            self._reset()

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """``fn(t, q, v, ref)`` as a float64 array."""
        return np.asarray(self.fn(t, q, v, ref), dtype=np.float64)

    def __repr__(self) -> str:
        return f"FunctionController({self.fn!r})"
