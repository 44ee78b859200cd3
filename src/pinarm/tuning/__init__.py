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

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING

from pinarm.tuning.design import (
    InfeasibleSpecError,
    SpecCheck,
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
    "SpecCheck",
    "SpecDesign",
    "ctc_from_spec",
    "gains_from_spec",
    "pid_from_spec",
    "search_gains",
    "smc_from_spec",
]


EARLIER_NAMES = {"pinarm.sweep.search": "pinarm.tuning.search"}
"""Modules of this package by the names they had before it (scripts import them so)."""


class EarlierNames(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds a module of :data:`EARLIER_NAMES` under its earlier name: ``import
    pinarm.sweep.search`` gives :mod:`pinarm.tuning.search` itself (``pinarm/__init__.py``
    installs it on ``sys.meta_path``)."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in EARLIER_NAMES:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        return importlib.import_module(EARLIER_NAMES[spec.name])

    def exec_module(self, module: ModuleType) -> None:
        """Nothing to run: the module was imported under its own name."""


def __getattr__(name: str) -> object:
    if name in ("SearchResult", "search_gains", "search"):
        search = importlib.import_module("pinarm.tuning.search")
        return search if name == "search" else getattr(search, name)
    raise AttributeError(f"module 'pinarm.tuning' has no attribute {name!r}")
