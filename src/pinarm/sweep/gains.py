"""The gains a sweep may vary: a controller's declared ``GAINS``, which :func:`pinarm.simulate_batch`
takes per rollout."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from pinarm.controllers.base import Controller

__all__ = ["gain_names", "nominal_gains", "with_gains"]


def gain_names(controller: Controller) -> tuple[str, ...]:
    """The gains of ``controller`` a sweep may vary: its class's ``GAINS``."""
    return tuple(spec.name for spec in type(controller).GAINS)


def nominal_gains(controller: Controller, nv: int) -> dict[str, np.ndarray]:
    """The nominal gains of a controller, shape (size,) each (nv, or 3 per task axis), by name."""
    return {
        spec.name: np.broadcast_to(
            np.asarray(getattr(controller, spec.name), dtype=float), (spec.size(nv),)
        ).copy()
        for spec in type(controller).GAINS
    }


def with_gains(controller: Controller, row: Mapping[str, np.ndarray]) -> Controller:
    """A new controller like ``controller`` with the gains ``row`` (:meth:`Controller.with_gains`);
    ``controller`` itself when ``row`` is empty."""
    return controller.with_gains(row) if row else controller
