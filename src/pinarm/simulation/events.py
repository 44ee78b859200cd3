"""The joint-limit events of the one loop, from the plant stepper's clamps and the states."""

from __future__ import annotations

import numpy as np

from pinarm.simulation.plant import Event, StopRows
from pinarm.simulation.plant.seam import Interval


class Contacts:
    """Which stops are pressed and which joints are beyond their velocity limit, per running row
    (an event is recorded when one starts)."""

    def __init__(self, rows: int, nq: int, vmax: np.ndarray) -> None:
        self.pressed = np.zeros((rows, nq), dtype=bool)
        self.fast = np.zeros((rows, len(vmax)), dtype=bool)
        self.any_pressed = self.any_fast = False
        slowest = float(vmax.min()) if len(vmax) else np.inf
        self.vmin2 = slowest * slowest  # |v_j| > vmax_j for some row implies Σ v² > min(vmax)²

    def select(self, keep: np.ndarray) -> None:
        self.pressed, self.fast = self.pressed[keep], self.fast[keep]
        self.any_pressed, self.any_fast = bool(self.pressed.any()), bool(self.fast.any())


def limit_events(
    stops: StopRows, dt: float, names: tuple[str, ...], vmax: np.ndarray, i: int, n: int,
    advance: bool, Q: np.ndarray, V: np.ndarray, at: int, step: Interval, active: np.ndarray,
    c: Contacts, events: list[list[Event]],
) -> None:  # fmt: skip
    """The joint-limit events of the interval of samples i .. i + n − 1: a stop hit when a
    clamp starts, a velocity excess when |q̇| rises above the limit (after every step, as the
    clamp); Q and V hold sample j at ``at + j``."""
    hits, hit_v = step.hits, step.hit_v
    last = n if advance else n - 1
    h = 0
    for j in range(1, last + 1):
        vj = V[at + j] if j < n else step.v
        if len(hits) or c.any_pressed:
            qj = Q[at + j] if j < n else step.q
            now = np.zeros_like(c.pressed)
            while h < len(hits) and hits[h, 0] == j:
                _, k, iq = hits[h]
                now[k, iq] = True
                if not c.pressed[k, iq]:
                    kind = "upper" if qj[k, iq] >= stops.upper[iq] else "lower"
                    iv = int(stops.v_index[iq])
                    events[int(active[k])].append(
                        Event((i + j) * dt, names[iv], kind, float(hit_v[h]))
                    )
                h += 1
            c.pressed, c.any_pressed = now, bool(now.any())
        if c.any_fast or np.vdot(vj, vj) > c.vmin2:
            over = np.abs(vj) > vmax
            for k, iv in zip(*np.nonzero(over & ~c.fast), strict=True):
                events[int(active[k])].append(
                    Event((i + j) * dt, names[iv], "velocity", float(vj[k, iv]))
                )
            c.fast, c.any_fast = over, bool(over.any())
