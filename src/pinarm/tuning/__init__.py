"""Gain tuning, one home: gains from a step-response spec, and a CMA-ES search over a box of gains.

- :mod:`pinarm.tuning.design`: :func:`pid_from_spec`, :func:`smc_from_spec`, :func:`ctc_from_spec`
  and :func:`gains_from_spec` search the design rules of :mod:`pinarm.controllers.gains` for gains
  that meet a settling time and an overshoot in simulation. ``pinarm.design`` is this module under
  its earlier name (``pinarm.design.pid_from_spec`` keeps working).
- :mod:`pinarm.tuning.search`: :func:`~pinarm.tuning.search.search_gains`, CMA-ES over a box of
  gains, each generation one sweep (needs ``pinarm[sweep]``; imported on first use, since it
  loads :mod:`pinarm.sweep`).

The package sits above the simulator and the sweeps, below the study and the CLI.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pinarm.tuning.design import (
    InfeasibleSpecError,
    SpecDesign,
    ctc_from_spec,
    gains_from_spec,
    pid_from_spec,
    smc_from_spec,
)

if TYPE_CHECKING:
    from pinarm.tuning.search import SearchResult, search_gains

__all__ = [
    "InfeasibleSpecError",
    "SearchResult",
    "SpecDesign",
    "ctc_from_spec",
    "gains_from_spec",
    "pid_from_spec",
    "search_gains",
    "smc_from_spec",
]


def __getattr__(name: str) -> object:
    if name in ("SearchResult", "search_gains", "search"):
        import importlib

        search = importlib.import_module("pinarm.tuning.search")
        return search if name == "search" else getattr(search, name)
    raise AttributeError(f"module 'pinarm.tuning' has no attribute {name!r}")
