"""The batch engine the sweep runs on: :func:`pinarm.simulation.simulate_batch` when present.

Until the batch engine lands, :func:`_loop_batch` (internal, temporary) gives the same
``BatchResult`` fields by looping :func:`pinarm.simulate` over the rollouts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.simulation import simulate
from pinarm.sweep.gains import with_gains


def simulate_batch(
    arm: Arm, controller: Controller, reference: Any, duration: float, **kw: Any
) -> Any:
    """The batch engine's ``simulate_batch`` if there is one, else the internal loop."""
    try:
        from pinarm.simulation import simulate_batch as engine  # type: ignore[attr-defined]
    except ImportError:
        return _loop_batch(arm, controller, reference, duration, **kw)
    return engine(arm, controller, reference, duration, **kw)


def _loop_batch(
    arm: Arm,
    controller: Controller,
    reference: Any,
    duration: float,
    *,
    q0: np.ndarray,
    v0: np.ndarray | None = None,
    plants: Sequence[Arm] | None = None,
    gains: Mapping[str, np.ndarray] | None = None,
    keep: Any = "all",
    **options: Any,
) -> Any:
    b = len(q0)
    runs = []
    for i in range(b):
        mine = {k: np.asarray(v)[i] for k, v in (gains or {}).items()}
        runs.append(
            simulate(
                arm if plants is None else plants[i],
                with_gains(controller, mine),
                reference,
                duration,
                q0=q0[i],
                v0=None if v0 is None else v0[i],
                **options,
            )
        )
    n = max(r.t.size for r in runs)
    t = next(r.t for r in runs if r.t.size == n)

    def stack(name: str) -> np.ndarray:
        out = np.full((b, n, getattr(runs[0], name).shape[1]), np.nan)
        for i, r in enumerate(runs):
            x = getattr(r, name)
            out[i, : x.shape[0]] = x
        return out

    return SimpleNamespace(
        t=t, q=stack("q"), v=stack("v"), tau=stack("tau"), q_ref=stack("q_ref"),
        v_ref=stack("v_ref"), e=stack("e"),
        success=np.array([r.success for r in runs]),
        message=np.array([r.message for r in runs]),
    )  # fmt: skip
