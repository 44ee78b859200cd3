"""Pick and place: home → pick → place → home as quintic moves with dwells in between."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference, RefSample
from pinarm.references.quintic import Quintic


class PickAndPlace(Reference):
    """Visit poses in order and return to the first, one :class:`Quintic` move per leg.

    Leg k starts at ``t0 + k (move_time + dwell_time)``, lasts ``move_time`` and is followed by
    a dwell of ``dwell_time`` at its goal. With ``poses = (home, pick, place)`` the route is
    home → pick → place → home; after the last leg the reference holds home.

    Args:
        poses: the poses, shape (k, n) with k ≥ 2 [rad or m], or a mapping from names
            (e.g. ``{"home": …, "pick": …, "place": …}``) to poses, visited in insertion order.
        move_time: the duration of every move [s], > 0.
        dwell_time: the time held at each reached pose before the next move [s], ≥ 0.
        t0: when the first move begins [s]; the reference holds the first pose before.

    Attributes:
        poses: the poses, shape (k, n), read-only.
        names: the poses' names (``"pose0"``, … when ``poses`` is not a mapping).
        arrival_times: when each leg reaches its goal [s], shape (k,).
        duration: when the last move ends, back at the first pose [s].
    """

    def __init__(
        self,
        poses: npt.ArrayLike | Mapping[str, npt.ArrayLike],
        move_time: float,
        dwell_time: float,
        *,
        t0: float = 0.0,
    ) -> None:
        names: Sequence[str] | None = None
        values: Any = poses
        if isinstance(poses, Mapping):
            names = [str(k) for k in poses]
            values = list(poses.values())
        try:
            arr = np.array(values, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ConfigurationError(
                "poses: expected k >= 2 poses of n numbers each, shape (k, n)"
            ) from err
        if arr.ndim != 2 or arr.shape[0] < 2:
            raise ConfigurationError(
                f"poses: expected k >= 2 poses of n numbers each, shape (k, n), got {arr.shape}"
            )
        if not np.isfinite(arr).all():
            raise ConfigurationError("poses: every entry must be a finite number")
        if not (math.isfinite(move_time) and move_time > 0):
            raise ConfigurationError(f"move_time: must be a finite time > 0 s, got {move_time}")
        if not (math.isfinite(dwell_time) and dwell_time >= 0):
            raise ConfigurationError(f"dwell_time: must be a finite time >= 0 s, got {dwell_time}")
        self.n = int(arr.shape[1])
        arr.flags.writeable = False
        self.poses = arr
        self.names = tuple(names or (f"pose{i}" for i in range(len(arr))))
        self.move_time = float(move_time)
        self.dwell_time = float(dwell_time)
        self.t0 = float(t0)
        self._period = self.move_time + self.dwell_time
        route = [*range(len(arr)), 0]
        self._legs = [
            Quintic(arr[a], arr[b], self.move_time, self.t0 + k * self._period)
            for k, (a, b) in enumerate(itertools.pairwise(route))
        ]
        starts = self.t0 + self._period * np.arange(len(self._legs))
        self.arrival_times = starts + self.move_time
        self.duration = float(self.arrival_times[-1])

    def __call__(self, t: float) -> RefSample:
        """``(q_d, qd_d, qdd_d)`` at time ``t`` [s]."""
        k = int((t - self.t0) // self._period)
        k = 0 if k < 0 else min(k, len(self._legs) - 1)
        return self._legs[k](t)

    @property
    def start(self) -> np.ndarray:
        """The first pose (home), shape (n,)."""
        return self.poses[0].copy()

    def __repr__(self) -> str:
        return (
            f"PickAndPlace(poses={dict(zip(self.names, self.poses.tolist(), strict=True))}, "
            f"move_time={self.move_time:g}, dwell_time={self.dwell_time:g}, t0={self.t0:g})"
        )
