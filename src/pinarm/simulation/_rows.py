"""The controllers of B rows for the one loop: a controller that computes on rows runs as it
is; any other runs one bound copy per row (a row loop, slower)."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.references.base import RefSample
from pinarm.simulation.batch_laws import GAIN_NAMES, BatchLaw, batch_gains, make_law, with_gains


class LawRows:
    """A vectorised law of :mod:`pinarm.simulation.batch_laws` as a row controller."""

    def __init__(self, law: BatchLaw) -> None:
        self.law = law

    @property
    def s(self) -> np.ndarray | None:
        return self.law.s

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        return self.law.compute(t, q, v, ref[0], ref[1], ref[2])

    def select(self, keep: np.ndarray) -> None:
        self.law.select(keep)


class RowLoop:
    """One controller per row, each computing on 1-D arrays (a user's ``compute``)."""

    def __init__(self, controllers: list[Controller]) -> None:
        self.controllers = controllers
        self.s: np.ndarray | None = None
        self.one = controllers[0] if len(controllers) == 1 else None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        one = self.one
        if one is not None:
            u = one.compute(t, q[0], v[0], ref if ref[0].ndim == 1 else _row(ref, 0))
            s = one.s
            self.s = None if s is None else s[None]
            return u[None]  # type: ignore[no-any-return]
        shared = ref[0].ndim == 1
        out = np.empty(v.shape)
        rows_s = []
        for k, c in enumerate(self.controllers):
            out[k] = c.compute(t, q[k], v[k], ref if shared else _row(ref, k))
            rows_s.append(c.s)
        self.s = None if rows_s[0] is None else np.array(rows_s)
        return out

    def select(self, keep: np.ndarray) -> None:
        self.controllers = [c for c, k in zip(self.controllers, keep.tolist(), strict=True) if k]
        self.one = self.controllers[0] if len(self.controllers) == 1 else None
        if self.s is not None:
            self.s = self.s[keep]


def _row(ref: RefSample, k: int) -> RefSample:
    return RefSample(ref[0][k], ref[1][k], ref[2][k])


def bind_rows(
    controller: Controller, arm: Arm, limit: np.ndarray | None, rows: int,
    gains: Mapping[str, Any] | None, threads: int, *, vectorise: bool,
) -> tuple[Any, dict[str, np.ndarray]]:  # fmt: skip
    """The row controller of ``rows`` rows built from the bound template ``controller``, and the
    per-row gain table (name → (B, nv)) for the result."""
    kind = type(controller)
    if gains and kind not in GAIN_NAMES:
        from pinarm.errors import ConfigurationError

        raise ConfigurationError(
            f"gains: only {', '.join(c.__name__ for c in GAIN_NAMES)} take per-rollout "
            f"gains, not {kind.__name__}"
        )
    table = batch_gains(controller, gains, rows) if kind in GAIN_NAMES else {}
    if vectorise and kind in GAIN_NAMES and rows > 1:
        return LawRows(make_law(controller, table, limit, threads)), table
    copies: list[Controller] = []
    for b in range(rows):
        ctl = with_gains(controller, {k: g[b] for k, g in table.items()}) if gains else controller
        if ctl is controller and rows > 1:
            ctl = copy.deepcopy(controller)
        if ctl is not controller:
            ctl.bind(arm, None if limit is None else (limit if limit.ndim == 1 else limit[b]))
        elif limit is not None and limit.ndim == 2:
            ctl.bind(arm, limit[b])
        ctl.reset()
        copies.append(ctl)
    return RowLoop(copies), table
