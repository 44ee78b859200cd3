"""How a sweep cuts its rollouts into chunks: their order (:class:`Plan`: rollouts that share a
plant together) and their default size (:class:`Sizer`, from the chunks measured so far)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from pinarm.sweep.distributed import Task
from pinarm.sweep.space import PLANT_PARAMETERS, split_name

CHUNK_SECONDS = 1.0
"""How long a default chunk should take [s], when its fixed cost allows (see :class:`Sizer`):
an interrupt keeps all but the chunk running, and the progress bar moves with every chunk."""

OVERHEAD = 4.0
"""A default chunk is at least this many times its fixed cost (the per-step loop, the same for
1 rollout or 1000): batching keeps at least 80 % of its throughput."""

FIRST_CHUNK = 4
"""The rollouts of the first default chunk, which starts the measurement of the chunk cost."""


class Sizer:
    """Default chunk sizes from the chunks measured so far: a chunk of b rollouts takes
    T(b) = a + c·b (a: the per-step loop, shared by the batch; c: per rollout), fitted from the
    smallest and the largest chunk run; the next chunk takes about :data:`CHUNK_SECONDS`, or
    :data:`OVERHEAD` × a when that is longer, at most ``cap`` rollouts."""

    def __init__(self, cap: int) -> None:
        self.cap = cap
        self.samples: list[tuple[int, float]] = []

    def first(self) -> int:
        return min(FIRST_CHUNK, self.cap)

    def add(self, size: int, seconds: float) -> None:
        self.samples.append((size, max(seconds, 1e-9)))

    def next(self) -> int:
        (b1, t1), (b2, t2) = min(self.samples), max(self.samples)
        if b2 == b1:  # one size so far: take all the cost as per rollout, grow at least 4x
            return self._clamp(max(4 * b2, CHUNK_SECONDS * b2 / t2))
        c = (t2 - t1) / (b2 - b1)
        if c <= 0:  # the fixed cost hides the rest: grow
            return self._clamp(2 * b2)
        a = max(t1 - c * b1, 0.0)
        return self._clamp(max((CHUNK_SECONDS - a) / c, OVERHEAD * a / c))

    @property
    def chunk_seconds(self) -> float:
        """The longest chunk measured [s]."""
        return max(t for _, t in self.samples)

    def _clamp(self, size: float) -> int:
        return int(max(1, min(self.cap, size)))


class Plan:
    """The rollouts in chunk order (rollouts that share a plant together, sorted by the plant's
    parameters); :meth:`task` cuts a chunk from it."""

    def __init__(self, columns: Mapping[str, np.ndarray], keep: tuple[int, ...]) -> None:
        plant_keys = [k for k in columns if split_name(k)[0] in (*PLANT_PARAMETERS, "plant")]
        self.order = (
            np.lexsort([np.asarray(columns[k]) for k in reversed(plant_keys)])
            if plant_keys
            else np.arange(len(columns["index"]))
        )
        self.columns = columns
        self.params = [k for k in columns if k != "index"]
        self.wanted = set(keep)

    def task(self, lo: int, hi: int) -> Task:
        """The chunk of the rollouts at positions ``lo`` to ``hi`` (in chunk order)."""
        idx = self.order[lo:hi]
        return (
            np.asarray(self.columns["index"])[idx],
            {k: np.asarray(self.columns[k])[idx] for k in self.params},
            tuple(int(i) for i in idx if int(i) in self.wanted),
        )
