"""Adapters between controllers that compute one row and callers that pass rows (and back).

- :class:`RowLoop` runs a controller that computes one rollout (``ROWS = False``: a user's
  subclass, a :class:`~pinarm.controllers.FunctionController`) on rows, one bound copy per row.
  It is slower than a vectorised controller: one Python call per rollout and control step.
- :class:`OneRow` runs a rows controller for a caller that passes 1-D arrays (one rollout).
- :func:`as_rows` is the controller itself when it computes on rows, else a :class:`RowLoop`.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.controllers.interface import Controller, _nominal
from pinarm.controllers.spec import row_gains
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample

__all__ = ["OneRow", "RowLoop", "as_rows"]


def as_rows(controller: Controller) -> Controller:
    """``controller`` when it computes on rows (``ROWS``), else a :class:`RowLoop` of it."""
    return controller if controller.ROWS else RowLoop(controller)


class RowLoop(Controller):
    """A controller that computes one rollout, run on rows: one bound copy per row.

    Row 0 is the wrapped controller itself (so one rollout leaves its state where
    :func:`pinarm.simulate` always left it); the other rows are deep copies that share the
    wrapped controller's arms and Pinocchio models. Per-rollout ``gains`` (for a class that
    declares ``GAINS``) make each row a :meth:`~Controller.with_gains` copy. A plain function
    inside a :class:`~pinarm.controllers.FunctionController` is shared by the rows (Python does
    not copy functions): keep its state in an object with ``__call__`` and ``reset()``, which is
    copied.

    Args:
        controller: the controller, ``ROWS = False``.

    Attributes:
        inner: the wrapped controller.
        copies: the bound controller of every row.
    """

    ROWS = True

    def __init__(self, controller: Controller) -> None:
        super().__init__(controller.nq, controller.nv)
        self.inner = controller
        self.name = controller.name
        self.copies: list[Controller] = [controller]

    def bind(
        self,
        arm: Arm,
        torque_limit: npt.ArrayLike | None = None,
        *,
        rows: int = 1,
        gains: Mapping[str, npt.ArrayLike] | None = None,
        threads: int = 1,
    ) -> None:
        """Bind one copy of the wrapped controller per row (see :meth:`Controller.bind`)."""
        super().bind(arm, torque_limit, rows=rows, threads=threads)
        inner = self.inner
        table: dict[str, np.ndarray] = {}
        if gains:
            nominal = {spec.name: _nominal(inner, spec, arm.nv) for spec in inner.GAINS}
            table = row_gains(type(inner).__name__, inner.GAINS, nominal, gains, rows, arm.nv)
        shared = _shared(inner)
        copies = []
        for b in range(rows):
            if table:
                ctl = inner.with_gains({name: g[b] for name, g in table.items()})
            else:
                ctl = inner if b == 0 else _copy(inner, shared)
            limit = self.torque_limit
            ctl.bind(arm, None if limit is None else (limit if limit.ndim == 1 else limit[b]))
            copies.append(ctl)
        self.copies = copies
        self.reset()

    def set_rows(self, rows: int, gains: Mapping[str, npt.ArrayLike] | None = None) -> None:
        """The row count; the copies are built, bound and reset by :meth:`bind` (a reset here
        would reach the wrapped controller before its ``bind``)."""
        self.rows = rows
        Controller.reset(self)

    def reset(self) -> None:
        """Reset every row's copy."""
        super().reset()
        for ctl in self.copies:
            ctl.reset()

    def select(self, keep: npt.ArrayLike) -> None:
        """Keep only the copies of the rows ``keep``."""
        mask = np.asarray(keep, dtype=bool)
        super().select(mask)
        self.copies = [c for c, k in zip(self.copies, mask, strict=True) if k]

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """Every row's copy on its row, τ of shape (rows, nv); :attr:`s` stacks their s."""
        out = np.empty((len(self.copies), v.shape[1]))
        shared = ref.q.ndim == 1
        nv = v.shape[1]
        for b, ctl in enumerate(self.copies):
            sample = ref if shared else RefSample(ref.q[b], ref.v[b], ref.a[b])
            tau = ctl.compute(t, q[b], v[b], sample)
            if np.shape(tau) != (nv,):  # numpy would broadcast a scalar (or None's NaN) silently
                raise ValueError(f"rollout {b}: returned shape {np.shape(tau)}, expected ({nv},)")
            out[b] = tau
        first = self.copies[0].s if self.copies else None
        self.s = None if first is None else np.array([c.s for c in self.copies])
        return out

    def __repr__(self) -> str:
        return f"RowLoop({self.inner!r})"


class OneRow(Controller):
    """A rows controller for a caller that passes one rollout as 1-D arrays (``compute(t, q
    (nq,), v (nv,), ref) -> τ (nv,)``); :attr:`s` is row 0's.

    Args:
        controller: a bound rows controller with one row.

    Attributes:
        inner: the wrapped controller.
    """

    def __init__(self, controller: Controller) -> None:
        super().__init__(controller.nq, controller.nv)
        self.inner = controller
        self.name = controller.name

    def reset(self) -> None:
        """Reset the wrapped controller."""
        self.inner.reset()
        self.s = None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """The wrapped controller on the one row ``q[None]``, τ of shape (nv,)."""
        inner = self.inner
        tau = inner.compute(t, q[None], v[None], ref)[0]
        s = inner.s
        self.s = None if s is None else s[0]
        return tau

    def __repr__(self) -> str:
        return f"OneRow({self.inner!r})"


def _shared(controller: Controller, depth: int = 2) -> dict[int, object]:
    """A deepcopy memo that shares the arms and Pinocchio models of ``controller`` (and of the
    controllers it holds, ``depth`` levels down): the copies read them, never write them."""
    memo: dict[int, object] = {}
    for value in vars(controller).values():
        if isinstance(value, (Arm, pin.Model, pin.GeometryModel)):
            memo[id(value)] = value
        elif isinstance(value, Controller) and depth > 0:
            memo.update(_shared(value, depth - 1))
    return memo


def _copy(controller: Controller, shared: dict[int, object]) -> Controller:
    """A deep copy of ``controller`` sharing ``shared``, or one error line saying why not."""
    try:
        return copy.deepcopy(controller, dict(shared))
    except Exception as err:  # any failure of a user's object to copy
        raise ConfigurationError(
            f"controller {controller.name!r}: a batch of it needs one copy per rollout, but "
            f"copy.deepcopy failed ({type(err).__name__}: {err}); make it copyable, or let it "
            "compute on rows (ROWS = True)"
        ) from err
