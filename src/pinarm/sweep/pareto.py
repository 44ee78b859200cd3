"""The Pareto front: the rows no other row beats in every objective (all minimised)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


def pareto_mask(values: npt.ArrayLike) -> np.ndarray:
    """Which rows of ``values`` (n, m) are non-dominated, minimising every column.

    A row dominates another if it is no worse in every column and better in one. Rows with a NaN
    are never on the front; equal rows are all kept.

    Examples:
        >>> from pinarm.sweep import pareto_mask
        >>> pareto_mask([[1.0, 4.0], [2.0, 2.0], [3.0, 3.0], [4.0, 1.0]]).tolist()
        [True, True, False, True]
    """
    v = np.atleast_2d(np.asarray(values, dtype=float))
    finite = np.isfinite(v).all(axis=1)
    front = finite.copy()
    order = np.flatnonzero(finite)
    for i in order:
        if not front[i]:
            continue
        others = v[front]
        dominated = np.all(others <= v[i], axis=1) & np.any(others < v[i], axis=1)
        if dominated.any():
            front[i] = False
    return front
